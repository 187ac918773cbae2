"""Real-model backends through transformers and torch (optional extra ``hf``).

- :class:`GroundingDinoDetector` (``Detector``): GroundingDINO boxes, masks from an optional
  :class:`SamMasker` (SAM with box prompts);
- :class:`Places365Encoder` (``SceneEncoder``): a Places365 ResNet in plain torch giving
  per-patch room-type logits over the indoor vocabulary;
- :class:`ClipImageTextScorer` (``ImageTextScorer``): CLIP cosine similarity in [0, 1].

Weights load from local paths (or the local Hugging Face cache) only; see docs/real-models.md.
Importing this package imports neither torch nor transformers: the names below resolve lazily,
so ``import sapnav_bt.perception.hf`` works without the extra installed.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .clip import ClipImageTextScorer
    from .common import (
        ClipScorerConfig,
        GroundingDinoDetectorConfig,
        Places365EncoderConfig,
        SamMaskerConfig,
        check_model_path,
        require_transformers,
        resolve_device,
    )
    from .grounding_dino import GroundingDinoDetector
    from .places365 import Places365Encoder, ResNet
    from .sam import SamMasker

_LAZY = {
    "ClipImageTextScorer": "clip",
    "ClipScorerConfig": "common",
    "GroundingDinoDetectorConfig": "common",
    "Places365EncoderConfig": "common",
    "SamMaskerConfig": "common",
    "check_model_path": "common",
    "require_transformers": "common",
    "resolve_device": "common",
    "GroundingDinoDetector": "grounding_dino",
    "Places365Encoder": "places365",
    "ResNet": "places365",
    "SamMasker": "sam",
}

__all__ = [
    "ClipImageTextScorer",
    "ClipScorerConfig",
    "GroundingDinoDetector",
    "GroundingDinoDetectorConfig",
    "Places365Encoder",
    "Places365EncoderConfig",
    "ResNet",
    "SamMasker",
    "SamMaskerConfig",
    "check_model_path",
    "require_transformers",
    "resolve_device",
]


def __getattr__(name: str) -> Any:
    """Import the submodule that defines ``name`` on first access."""
    if name in _LAZY:
        return getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
