"""The perception suite a run's config asks for (``perception.backend``)."""

from __future__ import annotations

import importlib.util
from dataclasses import replace
from typing import Any

from pydantic import BaseModel, ValidationError

from ..core.config import SapNavConfig
from ..core.errors import ConfigError, format_pydantic_error
from .suite import PerceptionSuite

HF_PARTS = ("detector", "masker", "scene_encoder", "image_text")
"""What ``perception.hf`` may name (the rest of the suite stays simulated)."""


def _validated(model: type[BaseModel], data: Any, where: str) -> Any:
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping of settings, got {type(data).__name__}")
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(f"{where}: {format_pydantic_error(exc)}") from None


def _with_hf(suite: PerceptionSuite, hf: dict[str, Any]) -> PerceptionSuite:
    """``suite`` with the real models ``hf`` names in place of the simulated ones."""
    unknown = sorted(set(hf) - set(HF_PARTS))
    if unknown:
        raise ConfigError(
            f"perception.hf: unknown part(s) {', '.join(unknown)}; choose from "
            f"{', '.join(HF_PARTS)}"
        )
    if not hf:
        raise ConfigError("perception.hf: backend hf needs at least one of " + ", ".join(HF_PARTS))
    if "masker" in hf and "detector" not in hf:
        raise ConfigError("perception.hf.masker: SAM masks the boxes of a detector; add detector")
    missing = [m for m in ("torch", "transformers") if importlib.util.find_spec(m) is None]
    if missing:
        raise ConfigError(
            f"perception.backend hf needs the hf extra ({', '.join(missing)} not installed): "
            "pip install 'sapnav-bt[hf]' (a CPU-only torch: docs/real-models.md)"
        )
    from . import hf as models

    parts: dict[str, Any] = {}
    if "detector" in hf:
        masker = None
        if "masker" in hf:
            masker = models.SamMasker(
                _validated(models.SamMaskerConfig, hf["masker"], "perception.hf.masker")
            )
        parts["detector"] = models.GroundingDinoDetector(
            _validated(
                models.GroundingDinoDetectorConfig, hf["detector"], "perception.hf.detector"
            ),
            masker,
        )
    if "scene_encoder" in hf:
        parts["scene_encoder"] = models.Places365Encoder(
            _validated(
                models.Places365EncoderConfig, hf["scene_encoder"], "perception.hf.scene_encoder"
            )
        )
    if "image_text" in hf:
        parts["image_text"] = models.ClipImageTextScorer(
            _validated(models.ClipScorerConfig, hf["image_text"], "perception.hf.image_text")
        )
    return replace(suite, **parts)


def _with_openai(suite: PerceptionSuite, openai: dict[str, Any]) -> PerceptionSuite:
    """``suite`` with the VLM queries and the parser sent to the OpenAI-compatible endpoint."""
    from .openai import OpenAIConfig, OpenAIVLM

    vlm = OpenAIVLM(_validated(OpenAIConfig, openai, "perception.openai"))
    return replace(
        suite,
        room_classifier=vlm,
        region_matcher=vlm,
        sufficiency_scorer=vlm,
        verifier=vlm,
        parser=vlm,
    )


def make_perception(config: SapNavConfig, profile: str = "realistic") -> PerceptionSuite:
    """The suite of ``perception.backend``; bad settings are a ``ConfigError`` naming the field.

    * ``sim``: the simulated suite of ``profile``;
    * ``openai``: the VLM queries and the parser from the configured OpenAI-compatible
      endpoint; detection, scene encoding and image–text scoring simulated (``profile``);
    * ``hf``: the real models ``perception.hf`` names (GroundingDINO + SAM, Places365, CLIP)
      in place of their simulated counterparts; the VLM queries from ``perception.openai``
      when it is set, else simulated.
    """
    from .sim.factory import make_sim_suite

    suite = make_sim_suite(profile)
    pc = config.perception
    if pc.backend == "sim":
        return suite
    if pc.backend == "hf":
        suite = _with_hf(suite, dict(pc.hf))
        return _with_openai(suite, dict(pc.openai)) if pc.openai else suite
    return _with_openai(suite, dict(pc.openai))
