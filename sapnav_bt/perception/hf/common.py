"""Shared pieces of the real-model backends: configs, device selection, model-path checks.

Nothing here imports transformers at module import time: :func:`require_transformers` does it
on demand, so the package imports without the ``hf`` extra. torch is a core dependency.

Weights are never downloaded at run time. Every model loads from a local directory (or the
local Hugging Face cache) with ``local_files_only=True``; :func:`check_model_path` turns an
absent or incomplete directory into a :class:`~sapnav_bt.core.errors.PerceptionError` that
says which files are missing and how to bring them onto the machine.
"""

from __future__ import annotations

import importlib
import logging
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field

from ...core.errors import PerceptionError, SapNavError

log = logging.getLogger(__name__)

DeviceName = str
"""``"cpu"``, ``"cuda"``, ``"cuda:N"`` or ``"auto"`` (CUDA when available, else CPU)."""

DTypeName = Literal["float32", "float16", "bfloat16"]

_DEVICE_RE = r"^(cpu|auto|cuda(:\d+)?)$"
_REPO_ID_RE = re.compile(r"^[A-Za-z0-9][\w.-]*/[\w.-]+$")

WEIGHT_FILES = (
    "model.safetensors",
    "model.safetensors.index.json",
    "pytorch_model.bin",
    "pytorch_model.bin.index.json",
)
"""Any one of these in a model directory counts as "the weights are there"."""

HF_HINT = (
    "download it on a machine with internet, e.g. "
    "`huggingface-cli download {repo} --local-dir ./{name}`, copy the folder over and point "
    "`model_path` at it; or pre-fill the local Hugging Face cache and pass the repo id "
    "(`{repo}`) with HF_HUB_OFFLINE=1"
)


class _HFBackendConfig(BaseModel):
    """Fields every transformers backend shares."""

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    model_path: str = Field(min_length=1)
    """A local model directory (``config.json`` + weights) or a repo id in the local HF cache."""
    device: DeviceName = Field("auto", pattern=_DEVICE_RE)
    dtype: DTypeName = "float32"


class GroundingDinoDetectorConfig(_HFBackendConfig):
    """GroundingDINO: thresholds as in the GroundingDINO demo (box 0.35, text 0.25)."""

    box_threshold: float = Field(0.35, ge=0.0, le=1.0)
    text_threshold: float = Field(0.25, ge=0.0, le=1.0)
    max_detections: int = Field(100, ge=1)


class SamMaskerConfig(_HFBackendConfig):
    """SAM with box prompts; ``mask_threshold`` binarises the mask logits."""

    mask_threshold: float = 0.0


class ClipScorerConfig(_HFBackendConfig):
    """CLIP image–text scorer; ``prompt_template`` wraps the text (``{}`` is the text)."""

    prompt_template: str = "{}"
    text_cache_size: int = Field(1024, ge=0)


class Places365EncoderConfig(BaseModel):
    """Places365 ResNet scene encoder (plain torch, no torchvision).

    ``weights_path``: the official ``resnet18_places365.pth.tar`` (or resnet50);
    ``categories_path``: the official ``categories_places365.txt``; ``mapping_path``: a YAML
    mapping our room types to Places365 names (default: the packaged one);
    ``expected_categories``: how many lines the categories file must have (``None`` skips the
    check, for tests with a reduced head).
    """

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    weights_path: str = Field(min_length=1)
    categories_path: str = Field(min_length=1)
    mapping_path: str | None = None
    arch: Literal["resnet18", "resnet50"] = "resnet18"
    grid: tuple[int, int] = (3, 4)
    short_side: int = Field(224, ge=32, le=2048)
    device: DeviceName = Field("auto", pattern=_DEVICE_RE)
    expected_categories: int | None = 365

    def model_post_init(self, __context: Any) -> None:
        """Reject an empty patch grid."""
        if self.grid[0] < 1 or self.grid[1] < 1:
            raise ValueError(f"grid {self.grid} must have at least one row and one column")


def require_transformers() -> Any:
    """The ``transformers`` module; a ``SapNavError`` saying how to install it when missing."""
    try:
        return importlib.import_module("transformers")
    except ImportError as exc:
        raise SapNavError(
            f"the transformers backends need the hf extra ({exc}): "
            "install the hf extra: pip install 'sapnav-bt[hf]'"
        ) from exc


def resolve_device(name: str) -> torch.device:
    """A ``torch.device`` for ``name``; ``PerceptionError`` when CUDA is asked for but absent.

    ``"auto"`` picks ``cuda`` when available and ``cpu`` otherwise; nothing else silently
    falls back, so a misconfigured GPU run fails loudly instead of crawling on the CPU.
    """
    if not re.match(_DEVICE_RE, name):
        raise PerceptionError(f"device {name!r}: expected 'cpu', 'cuda', 'cuda:N' or 'auto'")
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cpu":
        return torch.device("cpu")
    if not torch.cuda.is_available():
        raise PerceptionError(
            f"device {name!r} requested but CUDA is not available on this machine "
            f"(torch {torch.__version__}); use device 'cpu' or 'auto'"
        )
    dev = torch.device(name)
    if dev.index is not None and dev.index >= torch.cuda.device_count():
        raise PerceptionError(
            f"device {name!r} requested but only {torch.cuda.device_count()} CUDA device(s) exist"
        )
    return dev


def resolve_dtype(name: str, device: torch.device) -> torch.dtype:
    """The torch dtype for ``name``; half precision on CPU is allowed but logged."""
    dtypes = {"float32": torch.float32, "float16": torch.float16, "bfloat16": torch.bfloat16}
    if name not in dtypes:
        raise PerceptionError(f"dtype {name!r}: expected one of {sorted(dtypes)}")
    if device.type == "cpu" and name == "float16":
        log.warning("float16 on CPU is slow and some ops lack kernels; prefer float32 or bfloat16")
    return dtypes[name]


def _from_hf_cache(repo_id: str) -> Path | None:
    try:
        hub = importlib.import_module("huggingface_hub")
        return Path(hub.snapshot_download(repo_id, local_files_only=True))
    except Exception as exc:  # any miss (not cached, no hub package) means "not available"
        log.debug("%s is not in the local Hugging Face cache: %s", repo_id, exc)
        return None


def check_model_path(
    path: str,
    what: str,
    files_expected: Sequence[str] = ("config.json",),
    *,
    weights: bool = True,
    repo_hint: str = "IDEA-Research/grounding-dino-tiny",
) -> Path:
    """The local model directory for ``path``, or a ``PerceptionError`` saying what is missing.

    ``path`` is a directory (``config.json`` + weights, as written by ``save_pretrained`` or
    ``huggingface-cli download --local-dir``) or a repo id already in the local HF cache.
    ``files_expected`` must all exist; with ``weights`` one of :data:`WEIGHT_FILES` must too.
    """
    hint = HF_HINT.format(repo=repo_hint, name=repo_hint.split("/")[-1])
    p = Path(path).expanduser()
    if not p.exists() and _REPO_ID_RE.match(path):
        cached = _from_hf_cache(path)
        if cached is None:
            raise PerceptionError(
                f"{what}: {path!r} is neither a local directory nor a repo id in the local "
                f"Hugging Face cache (no download is attempted); {hint}"
            )
        p = cached
    if not p.is_dir():
        state = "is not a directory" if p.exists() else "does not exist"
        raise PerceptionError(f"{what}: model path {str(p)!r} {state}; {hint}")
    missing = [f for f in files_expected if not (p / f).is_file()]
    if weights and not any((p / f).is_file() for f in WEIGHT_FILES):
        missing.append("weights (" + " or ".join(WEIGHT_FILES[::2]) + ")")
    if missing:
        raise PerceptionError(f"{what}: model path {str(p)!r} lacks {', '.join(missing)}; {hint}")
    return p


def load_pretrained(factory: Any, path: Path, what: str, **kwargs: Any) -> Any:
    """``factory.from_pretrained(path, local_files_only=True)``, errors as ``PerceptionError``."""
    try:
        return factory.from_pretrained(str(path), local_files_only=True, **kwargs)
    except (OSError, ValueError, KeyError, TypeError, RuntimeError) as exc:
        raise PerceptionError(f"{what}: could not load {str(path)!r}: {exc}") from exc


def batch_to(batch: Mapping[str, Any], device: torch.device, dtype: torch.dtype) -> dict[str, Any]:
    """Move a processor's tensors to ``device``; floating-point ones are cast to ``dtype``."""
    out: dict[str, Any] = {}
    for k, v in batch.items():
        if isinstance(v, torch.Tensor):
            v = v.to(device=device, dtype=dtype) if v.is_floating_point() else v.to(device)
        out[k] = v
    return out


def to_pil(rgb: Any) -> Any:
    """A PIL image of a uint8 H×W×3 array (unambiguous channel layout for the processors)."""
    image_mod = importlib.import_module("PIL.Image")
    return image_mod.fromarray(np.ascontiguousarray(rgb))
