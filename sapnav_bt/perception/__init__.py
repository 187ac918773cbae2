"""Perception protocols and answer models; backends live in sim/ (simulated), openai/
(OpenAI-compatible VLM) and hf/ (transformers / torch)."""

from .answers import (
    AttributeVerdict,
    CallStats,
    Detection,
    ParsedGoal,
    QueryStats,
    RegionMatch,
    RoomClassification,
    RoomTypeScore,
    SceneLogits,
    Sufficiency,
    Verification,
)
from .protocols import (
    Detector,
    ImageTextScorer,
    InstructionParser,
    RegionMatcher,
    RoomClassifier,
    SceneEncoder,
    SufficiencyScorer,
    TargetVerifier,
)
from .suite import PerceptionSuite

__all__ = [
    "AttributeVerdict",
    "CallStats",
    "Detection",
    "Detector",
    "ImageTextScorer",
    "InstructionParser",
    "ParsedGoal",
    "PerceptionSuite",
    "QueryStats",
    "RegionMatch",
    "RegionMatcher",
    "RoomClassification",
    "RoomClassifier",
    "RoomTypeScore",
    "SceneEncoder",
    "SceneLogits",
    "Sufficiency",
    "SufficiencyScorer",
    "TargetVerifier",
    "Verification",
]
