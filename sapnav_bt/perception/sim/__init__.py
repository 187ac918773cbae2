"""Simulated perception: the one agent-facing place allowed to read simulator ground truth.

Backends here read ``Observation.privileged`` (a ``SimPrivileged`` from the embedded
simulator) and answer every perception protocol with a documented, seeded noise model whose
accuracy depends on the evidence actually in view (distance, visible fraction, viewing angle,
room-indicative objects and floor in sight, category confusability).  Parameters live in
:class:`SimPerceptionConfig` with profiles ``perfect``, ``realistic`` (default) and ``hard``;
see ``docs/perception-sim.md``.  Given an observation without ``SimPrivileged`` they raise
``PerceptionError``.
"""

from .config import (
    PROFILES,
    DetectorParams,
    EvidenceParams,
    ImageTextParams,
    RegionMatcherParams,
    RoomClassifierParams,
    SceneEncoderParams,
    SimPerceptionConfig,
    SufficiencyParams,
    VerifierParams,
)
from .detector import SimDetector
from .evidence import (
    EvidenceCache,
    RoomEvidence,
    ViewEvidence,
    compute_evidence,
    load_room_evidence,
    stable_hash,
)
from .factory import make_sim_suite
from .scene import SimImageTextScorer, SimSceneEncoder
from .vlm import SimRegionMatcher, SimRoomClassifier, SimSufficiencyScorer, SimTargetVerifier

__all__ = [
    "PROFILES",
    "DetectorParams",
    "EvidenceCache",
    "EvidenceParams",
    "ImageTextParams",
    "RegionMatcherParams",
    "RoomClassifierParams",
    "RoomEvidence",
    "SceneEncoderParams",
    "SimDetector",
    "SimImageTextScorer",
    "SimPerceptionConfig",
    "SimRegionMatcher",
    "SimRoomClassifier",
    "SimSceneEncoder",
    "SimSufficiencyScorer",
    "SimTargetVerifier",
    "SufficiencyParams",
    "VerifierParams",
    "ViewEvidence",
    "compute_evidence",
    "load_room_evidence",
    "make_sim_suite",
    "stable_hash",
]
