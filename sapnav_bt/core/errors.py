"""The one exception hierarchy of sapnav-bt.

Every error says what was wrong, where (a file, a field, a URL) and, where it helps, what to do.
Bad input never silently becomes a default: it raises one of these.
"""

from __future__ import annotations


class SapNavError(Exception):
    """Base class of every error raised on purpose by sapnav-bt."""


class InputError(SapNavError, ValueError):
    """A value handed to the framework is malformed (shape, dtype, range, NaN)."""

    def __init__(self, message: str, *, field: str | None = None) -> None:
        self.field = field
        super().__init__(f"{field}: {message}" if field else message)


class ObservationError(InputError):
    """An observation (RGB, depth, pose) is malformed."""


class ConfigError(SapNavError):
    """A configuration file or value is invalid."""


class FileFormatError(SapNavError):
    """A file could not be read: it names the path and the field inside it."""

    def __init__(self, message: str, *, path: str | None = None, field: str | None = None) -> None:
        self.path = path
        self.field = field
        where = ", ".join(p for p in (path, f"field {field!r}" if field else None) if p)
        super().__init__(f"{where}: {message}" if where else message)


class HouseFileError(FileFormatError):
    """A house file is malformed."""


class EpisodeFileError(FileFormatError):
    """An episode file is malformed."""


class UnknownCategoryError(InputError):
    """A category or room type is not in the vocabulary."""


class SimulationError(SapNavError):
    """The embedded simulator was asked for something impossible (e.g. a pose inside a wall)."""


class PlanningError(SapNavError):
    """A path could not be planned."""


class PerceptionError(SapNavError):
    """A perception model could not answer."""


class ModelServerError(PerceptionError):
    """A model server was unreachable or answered badly after the allowed retries."""


class TreeError(SapNavError):
    """A behaviour tree is malformed or misbehaved (e.g. a tick that produced no action)."""


class RobotError(SapNavError):
    """Talking to a robot (rosbridge, a bag) failed, or its safety layer halted the episode."""


class RobotConnectionError(RobotError):
    """The rosbridge connection is down, or sensor data did not arrive in time."""


class RobotHaltedError(RobotError):
    """The robot was halted by its safety layer (e-stop, stale sensors): the tree stops."""


class MessageError(InputError):
    """A ROS message is malformed (encoding, size, NaN): rejected, never turned into data."""


def format_pydantic_error(exc: Exception) -> str:
    """Render a pydantic ``ValidationError`` as ``loc: message`` lines (one per problem)."""
    errors = getattr(exc, "errors", None)
    if errors is None:
        return str(exc)
    lines = []
    for err in errors():
        loc = ".".join(str(p) for p in err.get("loc", ())) or "<root>"
        lines.append(f"{loc}: {err.get('msg', '')}")
    return "; ".join(lines)


def first_error_field(exc: Exception) -> str | None:
    """The location of the first problem in a pydantic ``ValidationError``, dotted."""
    errors = getattr(exc, "errors", None)
    if errors is None:
        return None
    errs = errors()
    if not errs:
        return None
    return ".".join(str(p) for p in errs[0].get("loc", ())) or None
