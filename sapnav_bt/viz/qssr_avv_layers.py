"""QSSR and AVV state as rerun archetypes, for :class:`~sapnav_bt.viz.recording.EpisodeRecorder`.

Pure helpers: each takes plain service state (rooms, doors, room memory, the field's argmax,
a ``ViewpointChoice``, AVV's candidate logs) and a ``to_px`` transform (world ``(x, y)`` →
map-image pixels, the recorder's ``_MapFrame.to_px``) and returns rerun archetypes or text.
They never log anything themselves and never touch the simulator, so they are unit-testable
with hand-made objects. Colours are stable: a room's colour depends only on its id, a room
type's only on its index in the vocabulary.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, Protocol

import cv2
import numpy as np
import numpy.typing as npt
import rerun as rr

log = logging.getLogger(__name__)

U8 = npt.NDArray[np.uint8]
F64 = npt.NDArray[np.float64]
Vec2 = tuple[float, float]
ToPx = Callable[[npt.ArrayLike, npt.ArrayLike], F64]

#: 20 well-separated colours (Kelly / Trubetskoy), indexed by room id or room-type index.
PALETTE: tuple[tuple[int, int, int], ...] = (
    (230, 25, 75),
    (60, 180, 75),
    (255, 225, 25),
    (0, 130, 200),
    (245, 130, 48),
    (145, 30, 180),
    (70, 240, 240),
    (240, 50, 230),
    (210, 245, 60),
    (250, 190, 212),
    (0, 128, 128),
    (220, 190, 255),
    (170, 110, 40),
    (255, 250, 200),
    (128, 0, 0),
    (170, 255, 195),
    (128, 128, 0),
    (255, 215, 180),
    (0, 0, 128),
    (128, 128, 128),
)
DOOR_CONFIRMED = (40, 220, 40)
DOOR_UNCONFIRMED = (255, 160, 60)
DROPPED_COLOUR = (150, 150, 150)
V_STAR_COLOUR = (255, 0, 255)
RAY_COLOUR = (255, 255, 0)
_NONE_COLOUR = (0, 0, 0, 0)  # class 0 ("no room" / "unobserved"): transparent
MAX_RAYS = 30
SNAPSHOT_MAX_WIDTH = 960
#: Every room snapshot is letterboxed onto this fixed (width, height) canvas: rerun's viewer
#: decodes an entity's ``EncodedImage`` sequence like a video stream, whose size may not change.
SNAPSHOT_CANVAS = (960, 360)


# -- what the helpers read (structural: the real services, or hand-made test objects) ---------
class RoomInfo(Protocol):
    """The parts of a segmented room (``qssr.segmentation.Room``) drawn here."""

    @property
    def id(self) -> int:
        """Room id (as in the ``room_id`` layer)."""
        ...

    @property
    def centroid(self) -> Any:
        """World ``(x, y)`` of the room's cells' mean."""
        ...


class DoorInfo(Protocol):
    """The parts of a door (``qssr.doors.Door``) drawn here."""

    @property
    def id(self) -> int:
        """Door id."""
        ...

    @property
    def confirmed(self) -> bool:
        """Whether enough observations confirmed it."""
        ...

    def cut_segment(self, extension: float) -> tuple[Vec2, Vec2]:
        """The doorway line, ``width + 2·extension`` long."""
        ...


class ChoiceInfo(Protocol):
    """The parts of ``avv.viewpoints.ViewpointChoice`` drawn here."""

    @property
    def points(self) -> F64:
        """``(N, 2)`` sampled viewpoints (world)."""
        ...

    @property
    def visibility(self) -> F64:
        """``(N,)`` visibility in [0, 1], NaN where dropped before scoring."""
        ...

    @property
    def kept(self) -> npt.NDArray[np.bool_]:
        """``(N,)`` which passed every filter."""
        ...

    @property
    def reasons(self) -> tuple[str, ...]:
        """Why each was dropped (``""`` when kept)."""
        ...

    @property
    def best(self) -> Vec2:
        """``v*`` (world)."""
        ...

    @property
    def best_visibility(self) -> float:
        """Visibility at ``v*``."""
        ...


class CandidateLogInfo(Protocol):
    """The parts of ``avv.service.CandidateLog`` read here."""

    @property
    def scores(self) -> list[int]:
        """Every sufficiency score, in order."""
        ...

    @property
    def verdict(self) -> bool | None:
        """The verification answer (``None`` before verification)."""
        ...

    @property
    def reason(self) -> str:
        """Why it was rejected."""
        ...


# -- colours and labels ------------------------------------------------------------------------
def room_colour(room_id: int) -> tuple[int, int, int]:
    """A room's colour: depends only on its id (the same in every step and run)."""
    return PALETTE[int(room_id) % len(PALETTE)]


def type_colour(index: int) -> tuple[int, int, int]:
    """A room type's colour, by its index in the vocabulary (distinct for ≤ 20 types)."""
    return PALETTE[int(index) % len(PALETTE)]


def types_text(types: Iterable[str]) -> str:
    """``C_k`` as ``"bedroom+hallway"`` (sorted), or ``"?"`` when unclassified."""
    names = sorted(types)
    return "+".join(names) if names else "?"


def room_label(room_id: int, types: Iterable[str]) -> str:
    """The on-map label of a room: ``"k: bedroom+hallway"`` or ``"k: ?"``."""
    return f"{room_id}: {types_text(types)}"


def visibility_colour(v: float) -> tuple[int, int, int]:
    """Visibility in [0, 1] → red (0) … yellow … green (1); NaN → grey."""
    if not math.isfinite(v):
        return DROPPED_COLOUR
    t = min(max(float(v), 0.0), 1.0)
    return (round(255 * min(1.0, 2.0 * (1.0 - t))), round(255 * min(1.0, 2.0 * t)), 0)


# -- QSSR --------------------------------------------------------------------------------------
def class_image(ids: npt.NDArray[Any]) -> npt.NDArray[Any]:
    """Ids (−1 = none) → class ids ``id + 1`` (0 = none), uint8 when they fit, else uint16."""
    a = np.asarray(ids).astype(np.int64) + 1
    a = np.clip(a, 0, 65535)
    dtype = np.uint8 if a.size == 0 or int(a.max()) < 256 else np.uint16
    return np.ascontiguousarray(a.astype(dtype))


def rooms_context(
    rooms: Sequence[RoomInfo], types_of: Callable[[int], Iterable[str]]
) -> rr.AnnotationContext:
    """Class ``k + 1`` = room ``k`` in its stable colour, labelled ``"room k: C_k"``."""
    infos = [rr.AnnotationInfo(id=0, label="no room", color=_NONE_COLOUR)]
    infos += [
        rr.AnnotationInfo(
            id=r.id + 1, label=f"room {room_label(r.id, types_of(r.id))}", color=room_colour(r.id)
        )
        for r in rooms
    ]
    return rr.AnnotationContext(infos)


def room_label_points(
    rooms: Sequence[RoomInfo], types_of: Callable[[int], Iterable[str]], to_px: ToPx
) -> rr.Points2D:
    """A labelled point at each room's centroid (``"k: bedroom+hallway"`` / ``"k: ?"``)."""
    xy = np.array([[float(r.centroid[0]), float(r.centroid[1])] for r in rooms], dtype=np.float64)
    return rr.Points2D(
        to_px(xy[:, 0], xy[:, 1]),
        labels=[room_label(r.id, types_of(r.id)) for r in rooms],
        colors=[room_colour(r.id) for r in rooms],
        radii=[2.0],
        show_labels=True,
        draw_order=4.0,
    )


def door_strips(doors: Sequence[DoorInfo], to_px: ToPx, extension: float = 0.0) -> rr.LineStrips2D:
    """Every door's doorway segment: confirmed solid green, unconfirmed thin orange."""
    strips = []
    for d in doors:
        (x0, y0), (x1, y1) = d.cut_segment(extension)
        strips.append(to_px([x0, x1], [y0, y1]))
    return rr.LineStrips2D(
        strips,
        colors=[DOOR_CONFIRMED if d.confirmed else DOOR_UNCONFIRMED for d in doors],
        radii=[1.2 if d.confirmed else 0.5 for d in doors],
        labels=[f"door {d.id}" + ("" if d.confirmed else " (unconfirmed)") for d in doors],
        draw_order=4.5,
    )


def phi_context(room_types: Sequence[str]) -> rr.AnnotationContext:
    """Class ``i + 1`` = room type ``i`` of the vocabulary (class 0: not observed)."""
    infos = [rr.AnnotationInfo(id=0, label="unobserved", color=_NONE_COLOUR)]
    infos += [
        rr.AnnotationInfo(id=i + 1, label=t, color=type_colour(i)) for i, t in enumerate(room_types)
    ]
    return rr.AnnotationContext(infos)


def stitch_frames(frames: Sequence[npt.NDArray[Any]], max_width: int = SNAPSHOT_MAX_WIDTH) -> U8:
    """RGB frames side by side (all resized to the first one's height), ≤ ``max_width`` wide."""
    if not frames:
        raise ValueError("no frames to stitch")
    h = int(np.asarray(frames[0]).shape[0])
    parts: list[U8] = []
    for f in frames:
        a = np.ascontiguousarray(np.asarray(f)[..., :3], dtype=np.uint8)
        if a.shape[0] != h:
            a = np.asarray(cv2.resize(a, (max(1, round(a.shape[1] * h / a.shape[0])), h)), np.uint8)
        parts.append(a)
    out: U8 = np.concatenate(parts, axis=1)
    if out.shape[1] > max_width:
        scale = max_width / out.shape[1]
        size = (max_width, max(1, round(out.shape[0] * scale)))
        out = np.asarray(cv2.resize(out, size, interpolation=cv2.INTER_AREA), np.uint8)
    return out


def fit_canvas(rgb: U8, canvas: tuple[int, int] = SNAPSHOT_CANVAS) -> U8:
    """``rgb`` scaled down (never up) to fit ``canvas = (width, height)``, on black, top-left.

    So that every image of an entity has the same size whatever the frame count.
    """
    w, h = canvas
    a = np.ascontiguousarray(np.asarray(rgb)[..., :3], dtype=np.uint8)
    scale = min(1.0, w / a.shape[1], h / a.shape[0])
    if scale < 1.0:
        size = (
            max(1, min(w, round(a.shape[1] * scale))),
            max(1, min(h, round(a.shape[0] * scale))),
        )
        a = np.asarray(cv2.resize(a, size, interpolation=cv2.INTER_AREA), np.uint8)
    out: U8 = np.zeros((h, w, 3), dtype=np.uint8)
    out[: a.shape[0], : a.shape[1]] = a
    return out


def jpeg(rgb: U8, quality: int = 75, draw_order: float | None = None) -> rr.EncodedImage:
    """An RGB image as an encoded JPEG archetype."""
    bgr = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR)
    ok, buf = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:  # pragma: no cover - cv2 encodes any uint8 image
        raise RuntimeError("JPEG encoding failed")
    return rr.EncodedImage(contents=buf.tobytes(), media_type="image/jpeg", draw_order=draw_order)


def snapshot_line(room_id: int, reason: str, types: Iterable[str]) -> str:
    """``"room 3: entry snapshot → [bedroom, hallway]"``."""
    return f"room {room_id}: {reason} snapshot → [{', '.join(sorted(types))}]"


# -- AVV ---------------------------------------------------------------------------------------
def viewpoint_points(choice: ChoiceInfo, to_px: ToPx) -> rr.Points2D:
    """All sampled viewpoints: kept ones coloured by visibility, dropped ones small and grey."""
    pts = np.asarray(choice.points, dtype=np.float64).reshape(-1, 2)
    vis = np.asarray(choice.visibility, dtype=np.float64)
    kept = np.asarray(choice.kept, dtype=bool)
    labels, colours, radii = [], [], []
    for i in range(pts.shape[0]):
        v = float(vis[i])
        if kept[i]:
            labels.append(f"{v:.2f}")
            colours.append(visibility_colour(v))
            radii.append(1.8)
        else:
            why = choice.reasons[i] if i < len(choice.reasons) else ""
            labels.append(why or "dropped")
            colours.append(DROPPED_COLOUR)
            radii.append(0.8)
    return rr.Points2D(
        to_px(pts[:, 0], pts[:, 1]), labels=labels, colors=colours, radii=radii, draw_order=10.0
    )


def v_star_point(choice: ChoiceInfo, to_px: ToPx) -> rr.Points2D:
    """A big marker at ``v*``, labelled with its visibility."""
    bx, by = choice.best
    return rr.Points2D(
        to_px([bx], [by]),
        labels=[f"v* {choice.best_visibility:.2f}"],
        colors=[V_STAR_COLOUR],
        radii=[4.0],
        draw_order=11.0,
    )


def ray_strips(
    best: Vec2,
    footprint_xy: tuple[npt.ArrayLike, npt.ArrayLike],
    to_px: ToPx,
    max_rays: int = MAX_RAYS,
) -> rr.LineStrips2D:
    """Lines from ``v*`` to an evenly spread subsample (≤ ``max_rays``) of footprint cells."""
    xs = np.asarray(footprint_xy[0], dtype=np.float64).ravel()
    ys = np.asarray(footprint_xy[1], dtype=np.float64).ravel()
    if xs.size > max_rays:
        idx = np.linspace(0, xs.size - 1, max_rays).round().astype(np.int64)
        xs, ys = xs[idx], ys[idx]
    origin = to_px([best[0]], [best[1]])[0]
    ends = to_px(xs, ys)
    return rr.LineStrips2D(
        [np.stack([origin, e]) for e in ends], colors=[RAY_COLOUR], radii=[0.3], draw_order=10.5
    )


def sufficiency_line(candidate_id: int, score: int, tau: float) -> str:
    """``"candidate 3: s = 6 < τ 7"`` (or ``≥``)."""
    op = "≥" if score >= tau else "<"
    return f"candidate {candidate_id}: s = {score} {op} τ {tau:g}"


def verdict_line(candidate_id: int, verdict: bool, reason: str) -> str:
    """``"candidate 3: accepted"`` / ``"candidate 3: rejected: not red"``."""
    if verdict:
        return f"candidate {candidate_id}: accepted"
    return f"candidate {candidate_id}: rejected" + (f": {reason}" if reason else "")


def decision_line(candidate_id: int, ok: bool | None, reason: str) -> str:
    """A QSSR spatial-query decision: ``"candidate 3: spatial query ok — reason"``."""
    word = {True: "ok", False: "rejected", None: "undecided"}[ok]
    return f"candidate {candidate_id}: spatial query {word} — {reason}"


class ServiceDiff:
    """What changed in AVV's logs and QSSR's decisions since the last call (text lines)."""

    def __init__(self) -> None:
        self._scores: dict[int, int] = {}
        self._verdicts: dict[int, tuple[bool | None, str]] = {}
        self._decisions: dict[int, tuple[bool | None, str]] = {}

    def avv(
        self, logs: Mapping[int, CandidateLogInfo], tau: float
    ) -> tuple[list[str], list[tuple[int, int]]]:
        """New sufficiency/verdict lines, and the new ``(candidate, score)`` pairs in order."""
        lines: list[str] = []
        scores: list[tuple[int, int]] = []
        for cid, clog in logs.items():
            done = self._scores.get(cid, 0)
            for s in clog.scores[done:]:
                lines.append(sufficiency_line(cid, s, tau))
                scores.append((cid, s))
            self._scores[cid] = len(clog.scores)
            v = (clog.verdict, clog.reason)
            if clog.verdict is not None and self._verdicts.get(cid) != v:
                lines.append(verdict_line(cid, clog.verdict, clog.reason))
            self._verdicts[cid] = v
        return lines, scores

    def qssr(self, decisions: Mapping[int, tuple[bool | None, str]]) -> list[str]:
        """Lines for new or changed spatial-query decisions."""
        lines = []
        for cid, dec in decisions.items():
            if self._decisions.get(cid) != dec:
                lines.append(decision_line(cid, dec[0], dec[1]))
                self._decisions[cid] = dec
        return lines
