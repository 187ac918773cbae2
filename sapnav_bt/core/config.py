"""SapNavConfig: one tree of settings, pydantic models per module, loadable from YAML.

Every paper parameter has a named field with its paper value; where the paper leaves a number
open, the default is chosen and justified in ``docs/configuration.md``.  Later modules add
their own sub-models here so that one YAML file configures a whole run.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from .errors import ConfigError, format_pydantic_error
from .types import Intrinsics


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class CameraConfig(_Section):
    """The RGB-D camera (Habitat ObjectNav HM3D defaults)."""

    width: int = Field(640, gt=0, le=8192)
    height: int = Field(480, gt=0, le=8192)
    hfov_deg: float = Field(79.0, gt=1.0, lt=179.0)
    height_m: float = Field(0.88, gt=0.0, lt=3.0, description="camera height above the floor")
    min_depth: float = Field(0.5, ge=0.0)
    max_depth: float = Field(5.0, gt=0.0)

    @model_validator(mode="after")
    def _depth_range(self) -> CameraConfig:
        if self.max_depth <= self.min_depth:
            raise ValueError("max_depth must exceed min_depth")
        return self

    @property
    def intrinsics(self) -> Intrinsics:
        """The pinhole intrinsics of this camera."""
        return Intrinsics(width=self.width, height=self.height, hfov_deg=self.hfov_deg)


class AgentConfig(_Section):
    """Embodiment and task limits (DESIGN.md section 1)."""

    radius: float = Field(0.18, gt=0.0, lt=1.0)
    height: float = Field(0.88, gt=0.0)
    forward_step: float = Field(0.25, gt=0.0)
    turn_angle_deg: float = Field(30.0, gt=0.0, le=180.0)
    max_steps: int = Field(500, gt=0)
    success_distance: float = Field(0.25, gt=0.0)


class SimConfig(_Section):
    """The embedded simulator."""

    resolution: float = Field(0.05, gt=0.0, le=0.5, description="world raster cell size (m)")
    render_range: float = Field(12.0, gt=0.5, description="how far RGB rays march (m)")
    odometry_noise: bool = False
    odometry_noise_xy: float = Field(0.01, ge=0.0, description="std of xy noise per move (m)")
    odometry_noise_yaw_deg: float = Field(0.5, ge=0.0, description="std of yaw noise per turn")


class SapNavConfig(_Section):
    """All settings of a run."""

    camera: CameraConfig = CameraConfig()
    agent: AgentConfig = AgentConfig()
    sim: SimConfig = SimConfig()

    @classmethod
    def from_yaml(cls, path: str | Path) -> SapNavConfig:
        """Load from a YAML file (``yaml.safe_load``); missing keys keep their defaults."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise ConfigError(f"{p}: cannot read config file: {exc.strerror}") from exc
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise ConfigError(f"{p}: not valid YAML: {exc}") from exc
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise ConfigError(f"{p}: expected a mapping at the top level, got {type(data).__name__}")
        return cls.from_dict(data, source=str(p))

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "<dict>") -> SapNavConfig:
        """Validate a nested dict; errors name the source and the dotted field."""
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise ConfigError(f"{source}: {format_pydantic_error(exc)}") from exc

    def to_yaml(self) -> str:
        """The full configuration as YAML (every default spelled out)."""
        return yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False)
