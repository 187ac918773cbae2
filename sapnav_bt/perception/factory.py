"""The perception suite a run's config asks for (``perception.backend``)."""

from __future__ import annotations

from pydantic import ValidationError

from ..core.config import SapNavConfig
from ..core.errors import ConfigError, format_pydantic_error
from .suite import PerceptionSuite


def make_perception(config: SapNavConfig, profile: str = "realistic") -> PerceptionSuite:
    """``sim``: the simulated suite of ``profile``. ``openai``: the VLM queries and the parser
    from the configured OpenAI-compatible endpoint, detection / scene encoding / image–text
    scoring simulated (``profile``). Bad settings are a ``ConfigError`` naming the field."""
    from .sim.factory import make_sim_suite

    sim = make_sim_suite(profile)
    pc = config.perception
    if pc.backend == "sim":
        return sim
    from .openai import OpenAIConfig, OpenAIVLM

    try:
        oc = OpenAIConfig.model_validate(pc.openai)
    except ValidationError as exc:
        raise ConfigError(f"perception.openai: {format_pydantic_error(exc)}") from None
    vlm = OpenAIVLM(oc)
    return PerceptionSuite(
        detector=sim.detector,
        room_classifier=vlm,
        region_matcher=vlm,
        sufficiency_scorer=vlm,
        verifier=vlm,
        scene_encoder=sim.scene_encoder,
        image_text=sim.image_text,
        parser=vlm,
    )
