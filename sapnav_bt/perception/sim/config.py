"""The simulated perception noise model's parameters: one frozen config, three profiles.

Every phenomenon of ``docs/perception-sim.md`` has a named field here.  The values of the
``realistic`` (default) and ``hard`` profiles were fixed from principles (how open-vocabulary
detectors and 7B-class VLMs are reported to fail) *before* any navigation tree was compared;
they must never be tuned to make one tree look good.  ``perfect`` is the noise-free oracle.

Shared curve shapes:

* ``falloff(x; mid, scale) = 1 / (1 + exp((x - mid) / scale))`` — a logistic that is ~1 well
  below ``mid``, 0.5 at ``mid`` and ~0 well above (used for distance).
* ``rise(x; mid, scale) = 1 / (1 + exp(-(x - mid) / scale))`` — its mirror (visible fraction).
* ``lerp(a, b, t) = a + (b - a) · t`` — a probability between a good-view and a poor-view value.
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ...core.errors import ConfigError, format_pydantic_error


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def falloff(x: float, mid: float, scale: float) -> float:
    """Logistic falloff: ~1 below ``mid``, 0.5 at ``mid``, ~0 above (``scale`` > 0)."""
    z = (x - mid) / scale
    if z > 60.0:
        return 0.0
    return 1.0 / (1.0 + math.exp(z))


def rise(x: float, mid: float, scale: float) -> float:
    """Logistic rise: ~0 below ``mid``, 0.5 at ``mid``, ~1 above (``scale`` > 0)."""
    return falloff(-x, -mid, scale)


def lerp(good: float, poor: float, badness: float) -> float:
    """``good + (poor - good) · badness``; ``badness`` in [0, 1] (0 = a perfect view)."""
    return good + (poor - good) * min(1.0, max(0.0, badness))


class EvidenceParams(_Section):
    """How per-view ground-truth statistics are gathered."""

    floor_stride: int = Field(2, ge=1, le=8, description="pixel stride of floor back-projection")
    max_floor_depth: float = Field(
        4.95, gt=0.0, description="floor pixels at or beyond this depth (clipped) are ignored"
    )
    hfov_deg: float = Field(79.0, gt=1.0, lt=179.0, description="the simulator camera's HFOV")
    camera_height: float = Field(0.88, gt=0.0, description="the simulator camera's height (m)")


class DetectorParams(_Section):
    """Open-vocabulary detector (GroundingDINO + SAM class).

    ``recall = r_max · falloff(distance; dist_mid, dist_scale) · rise(vis; vis_mid, vis_scale)
    · rise(log10(pixel fraction); size_mid_log10, size_scale)``, zero below
    ``min_pixel_fraction`` of the image.  The product of the three logistic terms is the
    *evidence* ``e`` in [0, 1].  The size term (small objects are hard at any distance, as
    COCO's AP_small shows) is an addition to the distance and visibility terms.
    """

    r_max: float = Field(0.92, ge=0.0, le=1.0)
    dist_mid: float = Field(4.0, gt=0.0, description="distance (m) of half recall")
    dist_scale: float = Field(0.8, gt=0.0, description="logistic width of the distance falloff")
    vis_mid: float = Field(0.35, description="visible fraction of half recall")
    vis_scale: float = Field(0.1, gt=0.0)
    size_mid_log10: float = Field(
        -3.0, description="log10 of the image fraction of half recall (307 px at 640×480)"
    )
    size_scale: float = Field(0.25, gt=0.0, description="logistic width, in decades")
    min_pixel_fraction: float = Field(
        2.6e-4, ge=0.0, description="smaller masks are never detected (80 px at 640×480)"
    )
    confusion_good: float = Field(0.03, ge=0.0, le=1.0, description="label swap at e = 1")
    confusion_poor: float = Field(0.30, ge=0.0, le=1.0, description="label swap at e = 0")
    fp_good: float = Field(0.02, ge=0.0, le=1.0, description="confusable reported as query, e=1")
    fp_poor: float = Field(0.20, ge=0.0, le=1.0, description="same at e = 0")
    score_sigma: float = Field(0.08, ge=0.0, description="std of the score around r_max · e")
    wrong_label_score_factor: float = Field(
        0.75, ge=0.0, le=1.0, description="score multiplier of confused / false detections"
    )
    mask_noise_px: int = Field(2, ge=0, le=10, description="max erosion/dilation of masks")
    graded: bool = Field(
        True,
        description="text prompts fire with the vocabulary's graded similarity (recall and "
        "score × s); off: a prompt fires fully on what it covers and never on anything else",
    )
    phrase_similarity: float = Field(
        0.7,
        ge=0.0,
        le=1.0,
        description="similarity factor of an out-of-vocabulary phrase on its vocabulary "
        "matches (a narrower, rarer text: the vocabulary's narrower-prompt discount)",
    )


class RoomClassifierParams(_Section):
    """VLM room classification from one or more views.

    ``logit(T) = beta · Σ_obj w(obj, T) · vis(obj) + gamma · F_T + N(0, logit_sigma)``, where
    ``F_T`` is the fraction of the floor of type-``T`` areas in sight that is seen.  With
    probability ``lapse_rate`` the answer is a uniformly random type instead (a VLM's
    evidence-independent slips: hallucination, label-format drift).
    """

    beta: float = Field(1.0, ge=0.0, description="weight of room-indicative objects")
    gamma: float = Field(4.0, ge=0.0, description="weight of the seen floor fraction")
    logit_sigma: float = Field(0.5, ge=0.0, description="model noise on each type's logit")
    label_logit: float = Field(
        3.0,
        description="a type is also named when its noisy logit reaches this (multi-label answer)",
    )
    label_margin: float = Field(
        3.0,
        ge=0.0,
        description="…and is within this many logits of the strongest type (evidence ratio)",
    )
    label_scale: float = Field(
        1.0, gt=0.0, description="logit scale of a named type's stated belief (sigmoid)"
    )
    min_pixel_fraction: float = Field(1.0e-4, ge=0.0, description="smaller objects are ignored")
    lapse_rate: float = Field(0.05, ge=0.0, le=1.0, description="random answer regardless")


class RegionMatcherParams(_Section):
    """VLM region VQA ("does this room have a red armchair?").

    A matching object answers yes with ``r_max · e``, ``e = falloff(d) · rise(vis)``; a
    partially matching (right category, wrong attribute) or confusable object answers yes with
    ``lerp(good, poor, 1 - e)``; otherwise ``fp_base``.  Independent candidates combine as
    ``1 - Π(1 - p_i)``.
    """

    r_max: float = Field(0.93, ge=0.0, le=1.0)
    dist_mid: float = Field(4.5, gt=0.0)
    dist_scale: float = Field(0.8, gt=0.0)
    vis_mid: float = Field(0.25, description="visible fraction of half recall")
    vis_scale: float = Field(0.1, gt=0.0)
    partial_good: float = Field(0.08, ge=0.0, le=1.0)
    partial_poor: float = Field(0.40, ge=0.0, le=1.0)
    confusable_good: float = Field(0.05, ge=0.0, le=1.0)
    confusable_poor: float = Field(0.35, ge=0.0, le=1.0)
    fp_base: float = Field(0.05, ge=0.0, le=1.0)
    min_pixel_fraction: float = Field(1.0e-4, ge=0.0)


class SufficiencyParams(_Section):
    """VLM viewpoint sufficiency (visibility 1–5, perspective 1–5).

    ``q_vis = vis · clip(log(px/px_min) / log(px_good/px_min), 0, 1)``;
    ``q_persp = (0.5 + 0.5 cos(angle))^angle_power · falloff(d; dist_mid, dist_scale)`` (angle to
    the object's front; symmetric objects ignore the angle); score = ``1 + round(4 q)`` then
    ``±1`` with probability ``noise_prob``.
    """

    px_min_fraction: float = Field(3.3e-4, gt=0.0, description="q_vis = 0 at this mask size")
    px_good_fraction: float = Field(0.03, gt=0.0, description="q_vis size factor saturates")
    angle_power: float = Field(1.0, ge=0.0)
    dist_mid: float = Field(3.0, gt=0.0)
    dist_scale: float = Field(0.6, gt=0.0)
    noise_prob: float = Field(0.35, ge=0.0, le=1.0, description="chance of a ±1 error per score")


class AttributeCurve(_Section):
    """Probability of a right attribute verdict: ``lerp(p_max, p_min, 1 - q)``."""

    p_min: float = Field(ge=0.0, le=1.0)
    p_max: float = Field(ge=0.0, le=1.0)


class VerifierParams(_Section):
    """VLM target verification; accuracy rises with the view's true quality ``q``."""

    p_min: float = Field(0.55, ge=0.0, le=1.0, description="right category verdict at q = 0")
    p_max: float = Field(0.97, ge=0.0, le=1.0, description="right category verdict at q = 1")
    confusable_accept_good: float = Field(0.05, ge=0.0, le=1.0)
    confusable_accept_poor: float = Field(0.50, ge=0.0, le=1.0)
    unrelated_accept: float = Field(0.03, ge=0.0, le=1.0)
    no_object_accept: float = Field(0.05, ge=0.0, le=1.0, description="mask on nothing")
    colour: AttributeCurve = AttributeCurve(p_min=0.70, p_max=0.97)
    size: AttributeCurve = AttributeCurve(p_min=0.55, p_max=0.88)
    shape: AttributeCurve = AttributeCurve(p_min=0.55, p_max=0.88)
    material: AttributeCurve = AttributeCurve(p_min=0.50, p_max=0.80)
    relation: AttributeCurve = Field(
        AttributeCurve(p_min=0.60, p_max=0.92),
        description="right relation verdict with its anchor in view, at the view quality of "
        "target and anchor (spatial relations are harder for VLMs than colour)",
    )
    relation_unseen_yes: float = Field(
        0.40, ge=0.0, le=1.0, description="P(yes) for a relation whose anchor is not in view"
    )
    confidence_sigma: float = Field(0.05, ge=0.0)


class SceneEncoderParams(_Section):
    """Places365-style per-patch room-type logits.

    ``logit(p, T) = alpha_obj · Σ_obj frac_px(obj, p) · w(obj, T) + alpha_floor · frac_floor(p,
    T) + N(0, sigma)``.
    """

    grid_rows: int = Field(3, ge=1, le=32)
    grid_cols: int = Field(4, ge=1, le=32)
    alpha_obj: float = Field(3.0, ge=0.0)
    alpha_floor: float = Field(1.5, ge=0.0, description="weak: floors look alike")
    sigma: float = Field(0.9, ge=0.0)


class ImageTextParams(_Section):
    """CLIP/BLIP-style image–text score for the value map.

    Target visible: ``target_base + target_gain · e``; otherwise context
    ``min(context_cap, cooc_gain · Σ_T occ(target, T) v(T) + room_gain · floor_match)``.
    """

    target_base: float = Field(0.55, ge=0.0, le=1.0)
    target_gain: float = Field(0.40, ge=0.0, le=1.0)
    dist_mid: float = Field(4.0, gt=0.0)
    dist_scale: float = Field(0.8, gt=0.0)
    vis_mid: float = Field(0.3, description="visible fraction of half evidence")
    vis_scale: float = Field(0.1, gt=0.0)
    cooc_gain: float = Field(0.35, ge=0.0)
    room_gain: float = Field(0.20, ge=0.0)
    context_cap: float = Field(0.50, ge=0.0, le=1.0)
    base: float = Field(0.05, ge=0.0, le=1.0)
    sigma: float = Field(0.03, ge=0.0)
    min_pixel_fraction: float = Field(1.0e-4, ge=0.0)


_PERFECT: dict[str, Any] = {
    "detector": {
        "r_max": 1.0,
        "dist_mid": 1000.0,
        "dist_scale": 1.0,
        "vis_mid": -1000.0,
        "vis_scale": 1.0,
        "min_pixel_fraction": 0.0,
        "confusion_good": 0.0,
        "confusion_poor": 0.0,
        "fp_good": 0.0,
        "fp_poor": 0.0,
        "score_sigma": 0.0,
        "mask_noise_px": 0,
        "graded": False,
        "phrase_similarity": 1.0,
    },
    "room_classifier": {
        "beta": 20.0,
        "gamma": 40.0,
        "logit_sigma": 0.0,
        "label_logit": 60.0,
        "label_margin": 60.0,
        "lapse_rate": 0.0,
    },
    "region_matcher": {
        "r_max": 1.0,
        "dist_mid": 1000.0,
        "vis_mid": -1000.0,
        "partial_good": 0.0,
        "partial_poor": 0.0,
        "confusable_good": 0.0,
        "confusable_poor": 0.0,
        "fp_base": 0.0,
    },
    "sufficiency": {"noise_prob": 0.0},
    "verifier": {
        "p_min": 1.0,
        "p_max": 1.0,
        "confusable_accept_good": 0.0,
        "confusable_accept_poor": 0.0,
        "unrelated_accept": 0.0,
        "no_object_accept": 0.0,
        "colour": {"p_min": 1.0, "p_max": 1.0},
        "size": {"p_min": 1.0, "p_max": 1.0},
        "shape": {"p_min": 1.0, "p_max": 1.0},
        "material": {"p_min": 1.0, "p_max": 1.0},
        "relation": {"p_min": 1.0, "p_max": 1.0},
        "confidence_sigma": 0.0,
    },
    "scene_encoder": {"alpha_obj": 3.0, "alpha_floor": 20.0, "sigma": 0.0},
    "image_text": {"sigma": 0.0, "dist_mid": 1000.0, "vis_mid": -1000.0},
}

_HARD: dict[str, Any] = {
    "detector": {
        "r_max": 0.85,
        "dist_mid": 3.0,
        "dist_scale": 0.7,
        "vis_mid": 0.45,
        "min_pixel_fraction": 5.0e-4,
        "confusion_good": 0.06,
        "confusion_poor": 0.45,
        "fp_good": 0.05,
        "fp_poor": 0.35,
        "score_sigma": 0.12,
    },
    "room_classifier": {
        "beta": 0.7,
        "gamma": 3.0,
        "logit_sigma": 0.8,
        "lapse_rate": 0.1,
        "label_logit": 2.1,
        "label_margin": 2.1,
    },
    "region_matcher": {
        "r_max": 0.85,
        "dist_mid": 3.5,
        "vis_mid": 0.35,
        "partial_good": 0.15,
        "partial_poor": 0.5,
        "confusable_good": 0.1,
        "confusable_poor": 0.45,
        "fp_base": 0.1,
    },
    "sufficiency": {"noise_prob": 0.6},
    "verifier": {
        "p_min": 0.5,
        "p_max": 0.92,
        "confusable_accept_good": 0.12,
        "confusable_accept_poor": 0.6,
        "unrelated_accept": 0.06,
        "no_object_accept": 0.1,
        "colour": {"p_min": 0.6, "p_max": 0.93},
        "size": {"p_min": 0.5, "p_max": 0.8},
        "shape": {"p_min": 0.5, "p_max": 0.8},
        "material": {"p_min": 0.5, "p_max": 0.72},
        "relation": {"p_min": 0.5, "p_max": 0.85},
    },
    "scene_encoder": {"alpha_floor": 1.0, "sigma": 1.3},
    "image_text": {"sigma": 0.06, "dist_mid": 3.0},
}

PROFILES: dict[str, dict[str, Any]] = {"perfect": _PERFECT, "realistic": {}, "hard": _HARD}
"""Overrides of each profile on top of the field defaults (the defaults are ``realistic``)."""


class SimPerceptionConfig(_Section):
    """All parameters of the simulated perception backends (defaults: ``realistic``)."""

    name: str = "realistic"
    evidence: EvidenceParams = EvidenceParams()
    detector: DetectorParams = DetectorParams()
    room_classifier: RoomClassifierParams = RoomClassifierParams()
    region_matcher: RegionMatcherParams = RegionMatcherParams()
    sufficiency: SufficiencyParams = SufficiencyParams()
    verifier: VerifierParams = VerifierParams()
    scene_encoder: SceneEncoderParams = SceneEncoderParams()
    image_text: ImageTextParams = ImageTextParams()

    @classmethod
    def profile(cls, name: str) -> SimPerceptionConfig:
        """The named profile: ``perfect``, ``realistic`` or ``hard``; else ``ConfigError``."""
        if name not in PROFILES:
            raise ConfigError(
                f"unknown simulated perception profile {name!r}; choose one of "
                f"{', '.join(sorted(PROFILES))}"
            )
        return cls.from_dict({"name": name, **PROFILES[name]}, source=f"profile {name!r}")

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "<dict>") -> SimPerceptionConfig:
        """Validate a nested dict; errors name the source and the dotted field."""
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise ConfigError(f"{source}: {format_pydantic_error(exc)}") from exc
