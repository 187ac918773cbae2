"""SapNavConfig: one tree of settings, pydantic models per module, loadable from YAML.

Every paper parameter has a named field with its paper value; where the paper leaves a number
open, the default is chosen and justified in ``docs/configuration.md``.  Later modules add
their own sub-models here so that one YAML file configures a whole run.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from .errors import ConfigError, format_pydantic_error
from .loading import parse_yaml, read_text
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
    """Embodiment and task limits (Habitat ObjectNav defaults; docs/configuration.md)."""

    radius: float = Field(0.18, gt=0.0, lt=1.0)
    height: float = Field(0.88, gt=0.0)
    forward_step: float = Field(0.25, gt=0.0)
    turn_angle_deg: float = Field(30.0, gt=0.0, le=180.0)
    max_steps: int = Field(500, gt=0)
    success_distance: float = Field(0.25, gt=0.0)


class SimConfig(_Section):
    """The embedded simulator."""

    resolution: float = Field(
        0.05, ge=0.01, le=0.5, description="world raster cell size (m); finer would not fit memory"
    )
    render_range: float = Field(12.0, gt=0.5, description="how far RGB rays march (m)")
    odometry_noise: bool = False
    odometry_noise_xy: float = Field(0.01, ge=0.0, description="std of xy noise per move (m)")
    odometry_noise_yaw_deg: float = Field(0.5, ge=0.0, description="std of yaw noise per turn")
    furnishing: Literal["classic", "dense"] = Field(
        "dense",
        description="how the generator furnishes houses given by seed: dense (as full as real "
        "homes, the default) or classic (the sparser houses of earlier records, byte for byte)",
    )


class ObstacleMapConfig(_Section):
    """Obstacle / explored / frontier maps (VLFM-style, adapted to a flat-floored world)."""

    depth_stride: int = Field(4, ge=1, le=32, description="use every n-th depth pixel")
    obstacle_min_height: float = Field(
        0.10, ge=0.0, description="points above this height (m) are obstacles"
    )
    obstacle_max_height: float = Field(
        1.20, gt=0.0, description="points above this height cannot block the agent"
    )
    explored_radius: float | None = Field(
        None, gt=0.0, description="explored-cone radius (m); default: camera max_depth"
    )
    safety_margin: float = Field(
        0.07,
        ge=0.0,
        le=0.5,
        description="navigable space keeps this much more than the agent radius from obstacles",
    )
    frontier_min_cells: int = Field(
        6, ge=1, description="frontiers shorter than this many cells are dropped"
    )
    fill_pockets_m2: float = Field(
        1.5, ge=0.0, description="unexplored pockets smaller than this (m²) count as explored"
    )
    mark_collisions: bool = Field(
        True,
        description="a blocked forward move marks obstacle cells just in front of the agent "
        "(SemExp's collision map), wider on repeated collisions at the same place",
    )
    tight_frontiers: bool = Field(
        True,
        description="when no frontier borders navigable space, look for frontiers on the "
        "navigable layer without the safety margin before calling the map explored",
    )


class ValueMapConfig(_Section):
    """VLFM's value map: cos² confidence over the view cone, confidence-weighted fusion."""

    confidence_floor: float = Field(
        0.35,
        ge=0.0,
        le=1.0,
        description="new values with c_new below this and below c_old are ignored (VLFM)",
    )
    frontier_value_radius: float = Field(0.5, gt=0.0, description="median radius (m)")
    hysteresis: float = Field(0.01, ge=0.0, description="a new frontier must beat the old by")
    prompt: str = Field(
        "Seems like there is a {target} ahead.",
        description="VLFM's image-text prompt; {target} is the granularity's goal text",
    )


class ObjectMapConfig(_Section):
    """Detections → 3-D object candidates."""

    mask_erosion_px: int = Field(2, ge=0, description="erode masks before back-projection")
    cluster_eps: float = Field(0.2, gt=0.0, description="clustering distance (m), as VLFM")
    merge_distance: float = Field(
        0.5, gt=0.0, description="same-label detections closer than this merge (m)"
    )
    min_points: int = Field(5, ge=1, description="fewer 3-D points → detection ignored")
    max_views: int = Field(5, ge=1, description="best views kept per candidate")


class PlannerConfig(_Section):
    """Path planning on the inflated obstacle map and the discrete controller."""

    unknown_cost: float = Field(
        3.0, ge=1.0, description="cost multiplier of crossing unexplored cells"
    )
    turn_threshold_deg: float = Field(
        15.0, gt=0.0, description="turn when the next waypoint is off by more than this"
    )
    lookahead: float = Field(0.5, gt=0.0, description="waypoint look-ahead on the path (m)")
    replan_every: int = Field(
        4,
        ge=1,
        description="reuse a goal's cost field for n steps (always replan after a collision)",
    )
    coarse_corridor: bool = Field(
        False,
        description=(
            "approximate cold planning: coarse waves pick a corridor and the fine wave runs"
            " only inside it (cold plans 3-5x faster on the benchmark house, path lengths"
            " within 2 % of the exact planner's on the test maps; off by default: it changes"
            " paths, and the published results were made without it)"
        ),
    )
    corridor_factor: int = Field(
        4, ge=2, le=16, description="coarse_corridor: coarse cell size in map cells"
    )
    corridor_width_m: float = Field(
        0.6, gt=0.0, description="coarse_corridor: corridor half-width around the coarse path (m)"
    )
    corridor_routes: float = Field(
        0.05,
        ge=0.0,
        description=(
            "coarse_corridor: coarse routes within this fraction (+ two coarse cells) of the"
            " best one join the corridor"
        ),
    )
    corridor_max_routes: int = Field(
        8, ge=0, description="coarse_corridor: at most this many extra routes"
    )
    corridor_slack: float = Field(
        0.1,
        ge=0.0,
        description=(
            "coarse_corridor: fall back to the exact field when the corridor's cost to the start"
            " exceeds the coarse estimate by more than this fraction (+ two coarse cells)"
        ),
    )
    stuck_window: int = Field(12, ge=2, description="steps considered for stuck detection")
    stuck_min_progress: float = Field(
        0.2, ge=0.0, description="less net motion than this (m) over the window = stuck"
    )


class MappingConfig(_Section):
    """All agent-side maps."""

    resolution: float = Field(0.05, gt=0.0, le=0.5, description="map cell size (m)")
    initial_size_m: float = Field(12.0, gt=1.0, description="initial map extent (m)")
    grow_margin_m: float = Field(6.0, ge=0.0, description="extra extent added when growing")
    obstacles: ObstacleMapConfig = ObstacleMapConfig()
    values: ValueMapConfig = ValueMapConfig()
    objects: ObjectMapConfig = ObjectMapConfig()
    planner: PlannerConfig = PlannerConfig()
    approach_distance: float = Field(
        0.8, gt=0.0, description="stop this close to a candidate's footprint (m)"
    )


class QSSRConfig(_Section):
    """Queryable Spatial-Semantic Representation (SAP-Nav S1–S3); choices in the docs."""

    door_window: int = Field(
        10, ge=1, description="m: door projections are accumulated over this many frames"
    )
    door_min_votes: int = Field(
        3, ge=1, description="a door is confirmed once seen in this many frames of the window"
    )
    door_min_score: float = Field(
        0.3, ge=0.0, le=1.0, description="door detections below this are ignored"
    )
    door_merge_distance: float = Field(
        0.6, gt=0.0, description="door observations closer than this (m) are one door"
    )
    door_cut_extension: float = Field(
        0.15, ge=0.0, description="a door's cut line extends this far (m) past its jambs"
    )
    min_room_area_m2: float = Field(
        1.0, ge=0.0, description="smaller segments are merged into a neighbouring room"
    )
    fallback_split_area_m2: float = Field(
        45.0, gt=0.0, description="door-less spaces larger than this are split (watershed)"
    )
    snapshot_frames: int = Field(
        5, ge=1, le=12, description="N_v: frames of a room snapshot (30° apart, stitched)"
    )
    expansion_factor: float = Field(
        1.5, gt=1.0, description="re-snapshot a room whose area grew by this factor"
    )
    expansion_min_m2: float = Field(
        4.0, ge=0.0, description="...and by at least this many square metres"
    )
    field_depth_stride: int = Field(8, ge=1, description="depth subsampling for the Φ update")
    region_min_confidence: float = Field(
        0.5, ge=0.0, le=1.0, description="a region match below this confidence counts as no"
    )
    reject_min_confidence: float = Field(
        0.75,
        ge=0.0,
        le=1.0,
        description="a spatial 'no' at least this confident blacklists the candidate; a less "
        "confident one suspends it until its room's evidence changes",
    )
    max_suspensions: int = Field(
        2,
        ge=0,
        description="how often one candidate may be suspended; the next uncertain 'no' is final",
    )
    park_unsure: bool = Field(
        True,
        description="once a candidate's re-asks are used up, a 'no' still less sure than "
        "reject_min_confidence parks it (skipped, never re-asked) instead of blacklisting it",
    )
    reconsider_at_end: bool = Field(
        True,
        description="when nothing is left to explore, the kept-aside candidate (suspended, "
        "parked or waiting for its room's type) with the least sure spatial 'no' is let "
        "through to verification, one at a time, before the agent gives up",
    )
    region_no_by_coverage: bool = Field(
        True,
        description="weigh a region VQA 'no' by the share of the room V_k shows (a 'no' says "
        "nothing about the unseen part); false: take the model's confidence as it is",
    )
    room_no_by_view: bool = Field(
        True,
        description="a room-type 'no' counts as sure only when a frame of V_k shows the "
        "candidate from within region_view_range_m; else it is weighed like a region 'no' of "
        "half the coverage (the segmented room may still join two rooms whose door is not "
        "confirmed, and the snapshots typed the other one) and the agent goes to look",
    )
    await_room_type: bool = Field(
        True,
        description="a candidate whose room is still untyped after the agent went to it "
        "waits for that room's snapshot (it is skipped meanwhile) instead of being rejected: "
        "nothing spoke against it",
    )
    region_view_range_m: float = Field(
        3.0,
        gt=0.0,
        description="a region 'no' counts as made with the candidate in view only when a "
        "frame of V_k shows it from this close (m): farther, through a doorway, small objects "
        "around it are lost (a 30 cm object spans about 50 px at 3 m, 640 px, 79 deg)",
    )
    coverage_snapshots: int = Field(
        2,
        ge=0,
        description="coverage snapshots per room at most: taken, toward the room's unseen part, "
        "when a region 'no' on a candidate there was suspended for want of coverage",
    )
    coverage_snapshot_min_move_m: float = Field(
        1.0,
        ge=0.0,
        description="a coverage snapshot is taken only this far (m) from every earlier "
        "snapshot of the room (from the same spot it would show the same)",
    )


class AVVConfig(_Section):
    """Active Viewpoint Verification; paper values where the paper gives them."""

    tau: int = Field(7, ge=2, le=10, description="sufficiency threshold τ on s ∈ 2..10")
    ring_radii: tuple[float, ...] = Field(
        (0.8, 1.2, 1.6, 2.0, 2.4), min_length=1, description="viewpoint rings (m), as the paper"
    )
    n_theta: int = Field(24, ge=1, description="N_θ angles per ring, as the paper")
    max_repositions: int = Field(3, ge=0, description="repositions before the best-s fallback")
    motion_cost_lambda: float = Field(
        0.0,
        ge=0.0,
        description="extension (off by default): score − λ·path length when choosing v*",
    )
    reposition_max_steps: int = Field(
        60, ge=1, description="give up a reposition that has not arrived after this many steps"
    )
    min_candidate_score: float = Field(
        0.3, ge=0.0, le=1.0, description="detections below this never become candidates"
    )
    redetect_at_viewpoint: bool = Field(
        True,
        description="when a reposition ends facing the candidate and this step's detections "
        "miss it, ask the detector once more for its category on that view and score the view "
        "if a detection fuses into the candidate; otherwise the attempt is lost (counted)",
    )
    project_missed_candidate: bool = Field(
        True,
        description="when no detection covers the candidate in the current view, score and "
        "verify its projected region (its map points through the camera, unoccluded part) "
        "instead of losing the view: the candidate crop the paper's VLM is shown",
    )


class BaselinesConfig(_Section):
    """Settings of the baseline trees, each from its authors' code."""

    vlfm_min_detection_score: float = Field(
        0.4,
        ge=0.0,
        le=1.0,
        description="VLFM's detection threshold for an open-vocabulary detector (its "
        "non_coco_threshold, 0.4; its COCO detector uses 0.8): detections below it are ignored",
    )


class PerceptionConfig(_Section):
    """Which perception backend a run uses (``sapnav run`` / ``sapnav bench``).

    ``sim``: the simulated models (profile from ``--profile``). ``openai``: the VLM queries
    (room classification, region VQA, sufficiency, verification) and the instruction parser
    go to an OpenAI-compatible endpoint described by ``openai`` (the fields of
    ``sapnav_bt.perception.openai.OpenAIConfig``, validated when the run starts); detection,
    the scene encoder and the value map's image–text scorer stay simulated, since the
    embedded simulator has no pixels a real detector was trained on. ``hf``: the real models
    of the ``hf`` extra named in ``hf`` (``detector`` — GroundingDINO, with an optional SAM
    ``masker`` —, ``scene_encoder`` — Places365 —, ``image_text`` — CLIP; each the fields of
    its config in ``sapnav_bt.perception.hf``), loaded from local paths; what ``hf`` does not
    name stays simulated, and the VLM queries go to ``openai`` when it is set, else stay
    simulated (docs/real-models.md).
    """

    backend: Literal["sim", "openai", "hf"] = "sim"
    openai: dict[str, Any] = Field(
        default_factory=dict, description="OpenAIConfig fields (base_url, model, api_key_env…)"
    )
    hf: dict[str, Any] = Field(
        default_factory=dict,
        description="real models for backend hf: detector, masker, scene_encoder, image_text "
        "(each the fields of its sapnav_bt.perception.hf config)",
    )


class SapNavConfig(_Section):
    """All settings of a run."""

    camera: CameraConfig = CameraConfig()
    agent: AgentConfig = AgentConfig()
    sim: SimConfig = SimConfig()
    mapping: MappingConfig = MappingConfig()
    qssr: QSSRConfig = QSSRConfig()
    avv: AVVConfig = AVVConfig()
    baselines: BaselinesConfig = BaselinesConfig()
    perception: PerceptionConfig = PerceptionConfig()

    @classmethod
    def from_yaml(cls, path: str | Path) -> SapNavConfig:
        """Load from a YAML file (``yaml.safe_load``); missing keys keep their defaults."""
        p = Path(path)
        data = parse_yaml(read_text(p, ConfigError), str(p), ConfigError)
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise ConfigError(
                f"{p}: expected a mapping at the top level, got {type(data).__name__}"
            )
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
