"""make_sim_suite: every simulated backend bundled into one PerceptionSuite.

All backends share one :class:`EvidenceCache`, so a view's ground-truth statistics are computed
once however many questions are asked about it.
"""

from __future__ import annotations

from ..protocols import InstructionParser
from ..suite import PerceptionSuite
from .config import SimPerceptionConfig
from .detector import SimDetector
from .evidence import EvidenceCache
from .scene import SimImageTextScorer, SimSceneEncoder
from .vlm import SimRegionMatcher, SimRoomClassifier, SimSufficiencyScorer, SimTargetVerifier


def make_sim_suite(
    profile: str = "realistic",
    config: SimPerceptionConfig | None = None,
    parser: InstructionParser | None = None,
) -> PerceptionSuite:
    """A suite of simulated backends for ``profile`` (or an explicit ``config``).

    ``parser`` answers instruction parsing (not simulated); when ``None`` the rule-based
    parser of ``sapnav_bt.perception.parser`` is used.  Unknown profiles raise ``ConfigError``.
    """
    cfg = config if config is not None else SimPerceptionConfig.profile(profile)
    if parser is None:
        from ..parser import RuleBasedParser  # type: ignore[import-not-found,unused-ignore]

        parser = RuleBasedParser()
    cache = EvidenceCache(cfg.evidence)
    suite = PerceptionSuite(
        detector=SimDetector(cfg, cache),
        room_classifier=SimRoomClassifier(cfg, cache),
        region_matcher=SimRegionMatcher(cfg, cache),
        sufficiency_scorer=SimSufficiencyScorer(cfg, cache),
        verifier=SimTargetVerifier(cfg, cache),
        scene_encoder=SimSceneEncoder(cfg, cache),
        image_text=SimImageTextScorer(cfg, cache),
        parser=parser,
    )
    return suite
