"""EpisodeRecorder: one episode as a rerun recording (.rrd), scrubbable step by step.

The recorder is a py_trees post-tick handler of the agent (``recorder.attach(agent)``, as
``sapnav run --record FILE.rrd`` does), or an ``on_step`` callback for
:func:`sapnav_bt.eval.runner.run_episode` (``recorder.log_step``). At every step, on the
``step`` sequence timeline, it logs what the agent saw (camera), what it believes (its *own*
maps, never the simulator's ground truth), what its behaviour tree did (a graph coloured by
status, a text snapshot, the status changes) and a few counters. It reads only the agent
(``NavAgent``), so it works the same for the embedded simulator, Habitat or a robot; it never
imports ``sapnav_bt.sim``.

Entity paths (see ``docs/watching.md``):

* ``camera/rgb`` (JPEG), ``camera/depth`` (uint16 millimetres, PNG, downsampled),
  ``camera/detections`` (boxes labelled ``"label score"``, one stable colour per label);
* ``map/occupancy`` (unknown / explored / navigable / obstacle), ``map/value``,
  ``map/height`` (colourised) as palette images (``SegmentationImage`` + a static
  ``AnnotationContext``), ``map/spec`` (the grid and crop used) — logged on the first step,
  whenever the grid grows and every ``map_every`` steps;
  ``map/frontiers``, ``map/candidates``, ``map/agent``, ``map/heading``, ``map/trajectory``,
  ``map/path`` — every step, in the pixel frame of the last logged map image;
* ``tree/text`` (markdown), ``tree/graph`` (graph nodes + directed edges), ``events`` and
  ``blackboard`` (text logs), ``stats/model_calls``, ``stats/frontiers``,
  ``stats/candidates`` (scalars);
* with a QSSR service: ``map/rooms`` and ``map/phi`` (segmentation images, with their
  annotation contexts), ``map/doors``, ``map/room_labels``, ``snapshots/room_<k>``; with an
  AVV service: ``map/viewpoints``, ``map/v_star``, ``map/rays``, ``avv/sufficiency``,
  ``avv/tau`` — plus their lines in ``events`` (built by :mod:`.qssr_avv_layers`).

Map pixel frame: the map images show a crop (rows ``r0:r1``, columns ``c0:c1``) of the
agent's grid, flipped so +y is up. A world point ``(x, y)`` is drawn at column
``u = (x − origin_x) / res − c0`` and row ``v = (origin_y + r1·res − y) / res`` (so cell
centres land on pixel centres). The grid grows during an episode, which moves its origin;
every overlay is therefore re-logged in the frame of the most recent map image — the whole
trajectory included — so nothing old is drawn in a stale frame.

Why palette images for the maps: the crop widens as the agent explores, so the map images
change size during an episode. Rerun's viewer decodes a sequence of ``EncodedImage`` (PNG,
JPEG) like a video stream, whose coded dimensions may not change ("The video stream codec
details of /map/occupancy changed … This is not supported"); raw images may change size
freely. A palette image (one byte per cell: a class id whose colour the entity's static
``AnnotationContext`` gives) is also the smallest raw form — about a quarter of the PNGs in
the file once rerun's LZ4 chunk compression is applied. ``EncodedImage`` is kept only where
the size never changes: the camera frames, and room snapshots letterboxed onto a fixed
canvas (:func:`~sapnav_bt.viz.qssr_avv_layers.fit_canvas`).

Why these batching choices (``rerun rrd stats`` warns "This recording may be unoptimized"
when a file has many more chunks than its lower bound): a file-only recorder flushes its
chunk batcher by size only (``FILE_BATCHER``: 2 MiB per entity, no time-based flush), so
every entity lands in as few chunks as its bytes allow; the scalar series are buffered and
written with ``send_columns`` (one chunk per series); each entity gets one archetype per
step with the same components every time (an empty batch instead of a ``Clear``, the agent's
heading on its own entity), because rows with different components cannot share a chunk;
the colour legends are logged once, ``static=True``. A recorder that streams to a live
viewer (``spawn=True``) flushes every ``LIVE_FLUSH_S`` seconds instead, so the viewer keeps
up; its file has more, smaller chunks (``rerun rrd optimize`` merges them).
"""

from __future__ import annotations

import logging
import math
import uuid
import zlib
from datetime import timedelta
from pathlib import Path
from types import TracebackType
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt
import rerun as rr
import rerun.blueprint as rrb
import rerun.blueprint.archetypes as rrba

from ..avv.service import AVV
from ..core.errors import InputError
from ..core.grid import GridSpec
from ..core.types import Observation
from ..mapping.frontiers import Frontier
from ..mapping.world import WorldModel
from ..qssr.service import QSSR
from ..trees.agent import NavAgent
from . import qssr_avv_layers as qa
from .tree_display import (
    NodeBox,
    indented_layout,
    status_colour,
    status_map,
    status_markdown,
    tree_to_graph,
)

log = logging.getLogger(__name__)

U8 = npt.NDArray[np.uint8]
F64 = npt.NDArray[np.float64]

#: Blackboard keys whose changes are logged to ``blackboard`` (plus growth of ``events``).
WATCHED_KEYS = ("candidate", "accepted", "frontier", "stop_reason", "goal")

_GREY = (128, 128, 128)
# Occupancy colours: unknown, explored (not navigable), navigable, obstacle.
_OCC_UNKNOWN = (70, 70, 70)
_OCC_EXPLORED = (160, 160, 190)
_OCC_NAVIGABLE = (232, 232, 232)
_OCC_OBSTACLE = (10, 10, 10)
_FRONTIER_COLOUR = (255, 140, 0)
_AGENT_COLOUR = (0, 200, 255)
_TRAJ_COLOUR = (0, 160, 255)
_PATH_COLOUR = (60, 220, 60)
_REPR_MAX = 200

#: Occupancy palette: class id → (label, colour). Class 0 is never drawn.
OCCUPANCY_CLASSES: dict[int, tuple[str, tuple[int, int, int]]] = {
    1: ("unknown", _OCC_UNKNOWN),
    2: ("explored, not navigable", _OCC_EXPLORED),
    3: ("navigable", _OCC_NAVIGABLE),
    4: ("obstacle", _OCC_OBSTACLE),
}
#: Value and height maps: class 1 = unknown (grey), classes 2..255 = ``COLOUR_BINS`` bins of
#: the layer's colour range (the range of the current image is in ``map/spec``).
COLOUR_BINS = 254
#: Batcher of a file-only recorder: flush an entity's rows when they reach 2 MiB (rerun's
#: chunk-size target), never on a timer (a day-long tick), so chunks are as few as possible.
FILE_BATCHER_BYTES = 2 * 1024 * 1024
#: Flush period of a recorder streaming to a live viewer (``spawn=True``), and how many
#: buffered scalar rows it sends at a time, so the viewer's plots keep up.
LIVE_FLUSH_S = 0.5
LIVE_SERIES_ROWS = 10


def label_colour(label: str) -> tuple[int, int, int]:
    """A colour per class label, stable across steps, runs and machines (CRC32 of the label)."""
    return qa.PALETTE[zlib.crc32(label.encode("utf-8")) % len(qa.PALETTE)]


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= _REPR_MAX else text[: _REPR_MAX - 1] + "…"


def _binned(
    values: npt.NDArray[Any], known: npt.NDArray[np.bool_]
) -> tuple[U8, tuple[float, float]]:
    """Known cells → classes ``2..COLOUR_BINS+1`` over their own range, unknown → class 1."""
    out = np.ones(values.shape, dtype=np.uint8)
    if not known.any():
        return out, (0.0, 0.0)
    v = values[known].astype(np.float64)
    lo, hi = float(v.min()), float(v.max())
    scale = (COLOUR_BINS - 1) / (hi - lo) if hi > lo else 0.0
    q = np.clip(np.rint((values.astype(np.float64) - lo) * scale), 0, COLOUR_BINS - 1)
    out[known] = (q[known] + 2).astype(np.uint8)
    return out, (lo, hi)


def colour_legend(name: str, colormap: int) -> rr.AnnotationContext:
    """The static palette of a binned layer: class 1 grey "unknown", 2.. a cv2 colour map."""
    lut = cv2.applyColorMap(
        np.rint(np.linspace(0, 255, COLOUR_BINS)).astype(np.uint8).reshape(-1, 1), colormap
    )[:, 0, ::-1]
    infos = [rr.AnnotationInfo(id=1, label=f"{name}: unknown", color=_OCC_UNKNOWN)]
    infos += [
        rr.AnnotationInfo(
            id=k + 2,
            label=f"{name}: bin {k}/{COLOUR_BINS - 1} of the range in map/spec",
            color=tuple(int(c) for c in lut[k]),
        )
        for k in range(COLOUR_BINS)
    ]
    return rr.AnnotationContext(infos)


def occupancy_legend() -> rr.AnnotationContext:
    """The static palette of ``map/occupancy``."""
    return rr.AnnotationContext(
        [rr.AnnotationInfo(id=k, label=lab, color=c) for k, (lab, c) in OCCUPANCY_CLASSES.items()]
    )


class _MapFrame:
    """The pixel frame of the last logged map image: a grid spec plus a crop window."""

    def __init__(self, spec: GridSpec, r0: int, r1: int, c0: int, c1: int) -> None:
        self.spec = spec
        self.r0, self.r1, self.c0, self.c1 = r0, r1, c0, c1

    def to_px(self, xs: npt.ArrayLike, ys: npt.ArrayLike) -> F64:
        """World points (x, y) → image pixels (u, v), an N×2 array."""
        s = self.spec
        x = np.asarray(xs, dtype=np.float64)
        y = np.asarray(ys, dtype=np.float64)
        u = (x - s.origin_x) / s.resolution - self.c0
        v = (s.origin_y + self.r1 * s.resolution - y) / s.resolution
        return np.stack([u, v], axis=-1).reshape(-1, 2)

    def describe(self) -> str:
        s = self.spec
        return (
            f"grid: res {s.resolution} m, origin ({s.origin_x:.2f}, {s.origin_y:.2f}), "
            f"{s.rows}×{s.cols} cells; crop rows {self.r0}:{self.r1}, "
            f"cols {self.c0}:{self.c1}"
        )


class EpisodeRecorder:
    """Logs a NavAgent's episode, step by step, to its own rerun recording stream.

    Each recorder owns a ``rr.RecordingStream`` (never the global one), so several can
    coexist in one process (parallel episodes, tests). ``path`` is the ``.rrd`` file to
    write; ``spawn=True`` also (or instead) streams to a freshly spawned viewer. Maps are
    logged on the first step, when the grid grows and every ``map_every`` steps (and once
    more at :meth:`close` when stale), cropped to the explored area, as palette images;
    camera images as JPEG (``jpeg_quality``, also used for room snapshots) and depth as
    lossless PNG at ``1/depth_downsample`` size — that is what keeps a 500-step 640×480
    recording under 12 MB (docs/watching.md has the measurements).

    Raises :class:`~sapnav_bt.core.errors.InputError` naming the option when ``map_every``
    < 1, ``jpeg_quality`` outside [1, 100], ``depth_downsample`` < 1 or ``crop_margin_m`` < 0.
    """

    def __init__(
        self,
        path: str | Path | None = None,
        *,
        tree_name: str = "",
        app_id: str = "sapnav-bt",
        spawn: bool = False,
        map_every: int = 5,
        jpeg_quality: int = 75,
        depth_downsample: int = 2,
        crop_margin_m: float = 1.0,
    ) -> None:
        if path is None and not spawn:
            raise InputError("give a .rrd path or spawn=True", field="path")
        if map_every < 1:
            raise InputError(f"must be >= 1, got {map_every}", field="map_every")
        if not 1 <= jpeg_quality <= 100:
            raise InputError(f"must be in [1, 100], got {jpeg_quality}", field="jpeg_quality")
        if depth_downsample < 1:
            raise InputError(f"must be >= 1, got {depth_downsample}", field="depth_downsample")
        if not math.isfinite(crop_margin_m) or crop_margin_m < 0:
            raise InputError(
                f"must be a finite number >= 0, got {crop_margin_m}", field="crop_margin_m"
            )
        self.path = Path(path) if path is not None else None
        self.tree_name = tree_name
        self.map_every = map_every
        self.jpeg_quality = jpeg_quality
        self.depth_downsample = depth_downsample
        self.crop_margin_m = crop_margin_m
        # size-only flushing for files, a short tick when a live viewer watches (see module doc)
        tick = timedelta(seconds=LIVE_FLUSH_S) if spawn else timedelta(days=1)
        self._series_rows = LIVE_SERIES_ROWS if spawn else None
        batcher = rr.ChunkBatcherConfig(
            flush_tick=tick, flush_num_bytes=FILE_BATCHER_BYTES, flush_num_rows=1 << 40
        )
        self.rec = rr.RecordingStream(app_id, recording_id=uuid.uuid4(), batcher_config=batcher)
        blueprint = default_blueprint()
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        if spawn and self.path is not None:
            self.rec.spawn(connect=False)
            self.rec.set_sinks(rr.GrpcSink(), rr.FileSink(str(self.path)))
            self.rec.send_blueprint(blueprint)
        elif spawn:
            self.rec.spawn(default_blueprint=blueprint)
        else:
            self.rec.save(str(self.path), default_blueprint=blueprint)
        self._closed = False
        self._static_done = False
        self._phi_legend_done = False
        self._series: dict[str, tuple[list[int], list[float]]] = {}
        self.steps_logged = 0
        self._reset_episode_state()

    # -- state -------------------------------------------------------------------------
    def _reset_episode_state(self) -> None:
        if getattr(self, "_series", None):
            self._flush_series()  # keep every series chunk sorted by step
        self._root: object | None = None
        self._graph_root: object | None = None
        self._layout: dict[str, NodeBox] = {}
        self._frame: _MapFrame | None = None
        self._crop_world: tuple[float, float, float, float] | None = None
        self._last_map_step: int | None = None
        self._last_spec: GridSpec | None = None
        self._last_step = -1
        self._trajectory: list[tuple[float, float]] = []
        self._frontiers: list[tuple[int, tuple[float, float]]] = []
        self._prev_status: dict[str, tuple[str, str, str]] = {}
        self._prev_bb: dict[str, str] = {}
        self._prev_events = 0
        self._last_agent: NavAgent | None = None
        # QSSR / AVV change tracking
        self._rooms_sig: object = None
        self._labels_sig: object = None
        self._doors_sig: object = None
        self._phi_sig: int | None = None
        self._snap_counts: dict[int, int] = {}
        self._choice: object = None
        self._diff = qa.ServiceDiff()

    # -- the step callback -------------------------------------------------------------
    def attach(self, agent: NavAgent) -> None:
        """Log every tick of ``agent`` from then on, as a post-tick handler of its tree.

        The handler runs right after the tick (the tick's action and observation are on the
        agent's blackboard), so nothing has to be threaded through the episode loop.
        """

        def handler(_tree: object) -> None:
            obs = agent.blackboard_value("observation")
            action = agent.blackboard_value("action")
            if isinstance(obs, Observation) and action is not None:
                self.log_step(obs.step, obs, action, agent)

        agent.add_post_tick_handler(handler)

    def log_step(self, step: int, obs: Observation, action: object, agent: object) -> None:
        """Log one step (``on_step(step, obs, action, agent)`` of ``run_episode``)."""
        if self._closed:
            raise InputError("log_step() after close()", field="recorder")
        rec = self.rec
        if not self._static_done:
            self._log_static()
        nav = agent if isinstance(agent, NavAgent) else None
        root = nav.root if nav is not None else None
        if step <= self._last_step or (
            root is not None and root is not self._root and self._root is not None
        ):
            log.debug("recorder: new episode at step %d", step)
            self._reset_episode_state()
        self._root = root
        self._last_step = step
        rec.set_time("step", sequence=step)
        self._trajectory.append((obs.pose.x, obs.pose.y))
        self._log_camera(obs, nav)
        name = str(getattr(action, "name", action))
        if nav is None or nav.root is None:
            rec.log("events", rr.TextLog(f"step {step}: {name}", level=rr.TextLogLevel.INFO))
        else:
            self._log_tree(step, name, nav)
            self._log_blackboard(step, nav)
            if nav.world is not None:
                self._log_maps(step, obs, nav)
                self._log_services(step, nav, fresh=self._last_map_step == step)
            self._log_stats(nav)
            self._last_agent = nav
        self.steps_logged += 1

    # -- pieces ------------------------------------------------------------------------
    def _log_static(self) -> None:
        self._static_done = True
        title = f"sapnav-bt episode — tree {self.tree_name}" if self.tree_name else "sapnav-bt"
        self.rec.log("tree/title", rr.TextDocument(title), static=True)
        # the maps' colour legends never change: logged once, static
        self.rec.log("map/occupancy", occupancy_legend(), static=True)
        self.rec.log("map/value", colour_legend("value", cv2.COLORMAP_VIRIDIS), static=True)
        self.rec.log("map/height", colour_legend("height", cv2.COLORMAP_TURBO), static=True)

    # -- scalar series: buffered, sent with send_columns --------------------------------
    def _scalar(self, path: str, step: int, value: float) -> None:
        """Buffer one value of a scalar series (sent by :meth:`_flush_series`)."""
        steps, values = self._series.setdefault(path, ([], []))
        steps.append(step)
        values.append(value)
        if self._series_rows is not None and len(steps) >= self._series_rows:
            self._flush_series(path)

    def _flush_series(self, only: str | None = None) -> None:
        """Send the buffered series (or just ``only``) as columns: one chunk per series."""
        for path in [only] if only is not None else list(self._series):
            steps, values = self._series.get(path, ([], []))
            if not steps:
                continue
            self.rec.send_columns(
                path,
                indexes=[rr.TimeColumn("step", sequence=steps)],
                columns=rr.Scalars.columns(scalars=values),
            )
            self._series[path] = ([], [])

    def _log_camera(self, obs: Observation, nav: NavAgent | None) -> None:
        rec = self.rec
        # Encoded with cv2 directly (rerun's ``.compress()`` goes through PIL); the result is
        # what ``.compress()`` would log: an encoded JPEG and a PNG depth image.
        bgr = cv2.cvtColor(np.ascontiguousarray(obs.rgb), cv2.COLOR_RGB2BGR)
        ok, jpg = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, self.jpeg_quality])
        if ok:
            rec.log("camera/rgb", rr.EncodedImage(contents=jpg.tobytes(), media_type="image/jpeg"))
        k = self.depth_downsample
        depth = np.asarray(obs.depth)[::k, ::k]
        mm = np.clip(np.nan_to_num(depth, nan=0.0, posinf=0.0) * 1000.0, 0, 65535)
        ok, png = cv2.imencode(".png", mm.astype(np.uint16), [cv2.IMWRITE_PNG_COMPRESSION, 3])
        if ok:
            rec.log(
                "camera/depth",
                rr.EncodedDepthImage(png.tobytes(), media_type="image/png", meter=1000.0),
            )
        dets = nav.world.last_detections if nav is not None and nav.world is not None else []
        # an empty batch (not a Clear) when there are none: the same components every step
        rec.log(
            "camera/detections",
            rr.Boxes2D(
                array=np.array([d.box for d in dets], dtype=np.float32).reshape(-1, 4),
                array_format=rr.Box2DFormat.XYXY,
                labels=[f"{d.label} {d.score:.2f}" for d in dets],
                colors=np.array([label_colour(d.label) for d in dets], np.uint8).reshape(-1, 3),
            ),
        )

    def _log_tree(self, step: int, action_name: str, nav: NavAgent) -> None:
        rec = self.rec
        root = nav.root
        assert root is not None
        rec.log(
            "tree/text",
            rr.TextDocument(status_markdown(root, nav.tree_name), media_type=rr.MediaType.MARKDOWN),
        )
        nodes, edges = tree_to_graph(root)
        if root is not self._graph_root:  # a new tree: lay it out, log its edges once
            self._layout = indented_layout(root)
            self._graph_root = root
            rec.log("tree/graph", rr.GraphEdges(edges=edges, graph_type="directed"))
        boxes = [self._layout[n[0]] for n in nodes]
        rec.log(
            "tree/graph",
            rr.GraphNodes(
                node_ids=[n[0] for n in nodes],
                labels=[n[1] for n in nodes],
                colors=[status_colour(n[2]) for n in nodes],
                positions=[(b.x, b.y) for b in boxes],
                show_labels=True,
            ),
        )
        now = status_map(root)
        for nid, (name, status, feedback) in now.items():
            old = self._prev_status.get(nid, (name, "INVALID", ""))[1]
            if old != status:
                fb = f' "{feedback}"' if feedback else ""
                level = rr.TextLogLevel.WARN if status == "FAILURE" else rr.TextLogLevel.DEBUG
                rec.log("events", rr.TextLog(f"{name}: {old} → {status}{fb}", level=level))
        self._prev_status = now
        acting = _acting_feedback(root, action_name)
        rec.log(
            "events",
            rr.TextLog(f"step {step}: {action_name} — {acting}", level=rr.TextLogLevel.INFO),
        )

    def _log_blackboard(self, step: int, nav: NavAgent) -> None:
        rec = self.rec
        for key in WATCHED_KEYS:
            try:
                text = _short(nav.blackboard_value(key))
            except Exception:  # a key the tree never wrote
                continue
            if self._prev_bb.get(key) != text:
                rec.log(
                    "blackboard",
                    rr.TextLog(f"step {step}: {key} = {text}", level=rr.TextLogLevel.INFO),
                )
                self._prev_bb[key] = text
        try:
            events = nav.blackboard_value("events")
        except Exception:
            events = None
        if isinstance(events, list):
            for ev in events[self._prev_events :]:
                rec.log(
                    "blackboard", rr.TextLog(f"step {step}: event {ev}", level=rr.TextLogLevel.INFO)
                )
            self._prev_events = len(events)

    def _log_stats(self, nav: NavAgent) -> None:
        world = nav.world
        step = self._last_step
        self._scalar("stats/model_calls", step, float(sum(nav.model_calls().values())))
        if world is not None:
            fronts = _cached_frontiers(world)
            if fronts is not None:
                self._scalar("stats/frontiers", step, float(len(fronts)))
            self._scalar("stats/candidates", step, float(len(world.objects.candidates())))

    # -- maps --------------------------------------------------------------------------
    def _map_due(self, step: int, spec: GridSpec) -> bool:
        return (
            self._last_map_step is None
            or spec != self._last_spec
            or step - self._last_map_step >= self.map_every
        )

    def _log_maps(self, step: int, obs: Observation, nav: NavAgent) -> None:
        world = nav.world
        assert world is not None
        spec = world.maps.spec
        if self._map_due(step, spec) or self._frame is None:
            self._log_map_images(step, (obs.pose.x, obs.pose.y), nav)
        frame = self._frame
        assert frame is not None
        self._log_overlays(obs, nav, frame)

    def _crop(self, nav: NavAgent, here: tuple[float, float]) -> _MapFrame:
        """A crop of the grid around everything seen so far (it only ever widens)."""
        world = nav.world
        assert world is not None
        m = world.maps
        spec = m.spec
        seen = m["explored"] | m["obstacle"]
        rows, cols = np.nonzero(seen)
        pts_x = [here[0]]
        pts_y = [here[1]]
        if rows.size:
            xs, ys = spec.cell_to_world(
                np.array([rows.min(), rows.max()]), np.array([cols.min(), cols.max()])
            )
            pts_x += [float(xs.min()), float(xs.max())]
            pts_y += [float(ys.min()), float(ys.max())]
        mg = self.crop_margin_m
        box = (min(pts_x) - mg, min(pts_y) - mg, max(pts_x) + mg, max(pts_y) + mg)
        if self._crop_world is not None:
            a = self._crop_world
            box = (min(a[0], box[0]), min(a[1], box[1]), max(a[2], box[2]), max(a[3], box[3]))
        self._crop_world = box
        r0, c0 = spec.cell_of(box[0], box[1])
        r1, c1 = spec.cell_of(box[2], box[3])
        r0, c0 = max(r0, 0), max(c0, 0)
        r1, c1 = min(r1 + 1, spec.rows), min(c1 + 1, spec.cols)
        if r1 <= r0 or c1 <= c0:
            r0, r1, c0, c1 = 0, spec.rows, 0, spec.cols
        return _MapFrame(spec, r0, r1, c0, c1)

    def _log_map_images(self, step: int, here: tuple[float, float], nav: NavAgent) -> None:
        world = nav.world
        assert world is not None
        m = world.maps
        frame = self._crop(nav, here)
        win = (slice(frame.r0, frame.r1), slice(frame.c0, frame.c1))

        def layer(name: str) -> npt.NDArray[Any]:
            # Rows follow +y on the grid; flip so +y is up in the image.
            return np.asarray(m[name][win])[::-1]

        rec = self.rec
        # palette images (class ids, colours from the static legends): raw images may change
        # size as the crop widens, encoded ones may not (see the module docstring)
        occ = np.ones((frame.r1 - frame.r0, frame.c1 - frame.c0), dtype=np.uint8)
        occ[layer("explored")] = 2
        occ[layer("navigable")] = 3
        occ[layer("obstacle")] = 4
        rec.log("map/occupancy", rr.SegmentationImage(occ, opacity=1.0, draw_order=0.0))
        value_range = (0.0, 0.0)
        if "value" in m and "value_conf" in m:
            val = layer("value")
            val2 = val[..., 0] if val.ndim == 3 else val
            img, value_range = _binned(val2, layer("value_conf") > 0)
            rec.log("map/value", rr.SegmentationImage(img, opacity=1.0, draw_order=0.0))
        height_range = (0.0, 0.0)
        if "height" in m and "height_known" in m:
            img, height_range = _binned(layer("height"), layer("height_known").astype(bool))
            rec.log("map/height", rr.SegmentationImage(img, opacity=1.0, draw_order=0.0))
        rec.log(
            "map/spec",
            rr.TextDocument(
                f"{frame.describe()}\n\nvalue colour range [{value_range[0]:.3f}, "
                f"{value_range[1]:.3f}]; height colour range [{height_range[0]:.2f}, "
                f"{height_range[1]:.2f}] m\n\npixel (u, v) = ((x - origin_x)/res - c0, "
                f"(origin_y + r1*res - y)/res)",
                media_type=rr.MediaType.MARKDOWN,
            ),
        )
        self._frame = frame
        self._last_spec = m.spec
        self._last_map_step = step

    def _log_overlays(self, obs: Observation, nav: NavAgent, frame: _MapFrame) -> None:
        world = nav.world
        assert world is not None
        rec = self.rec
        traj = np.array(self._trajectory, dtype=np.float64)
        rec.log(
            "map/trajectory",
            rr.LineStrips2D(
                [frame.to_px(traj[:, 0], traj[:, 1])],
                colors=[_TRAJ_COLOUR],
                radii=[0.6],
                draw_order=5.0,
            ),
        )
        # every overlay: one archetype per step with the same components (an empty batch
        # rather than a Clear), so an entity's rows share chunks
        path = world.last_path
        strips = []
        if path is not None and len(path.waypoints) >= 2:
            wp = np.array(path.waypoints, dtype=np.float64)
            strips = [frame.to_px(wp[:, 0], wp[:, 1])]
        rec.log(
            "map/path",
            rr.LineStrips2D(strips, colors=[_PATH_COLOUR], radii=[0.5], draw_order=6.0),
        )
        fronts = _cached_frontiers(world)
        if fronts is not None:  # computed by the tree this step; otherwise keep the last ones
            self._frontiers = [(f.id, f.waypoint) for f in fronts]
        fw = np.array([xy for _, xy in self._frontiers], dtype=np.float64).reshape(-1, 2)
        rec.log(
            "map/frontiers",
            rr.Points2D(
                frame.to_px(fw[:, 0], fw[:, 1]),
                labels=[str(fid) for fid, _ in self._frontiers],
                colors=[_FRONTIER_COLOUR],
                radii=[2.5],
                draw_order=7.0,
            ),
        )
        cands = world.objects.candidates()
        cw = np.array([c.centre for c in cands], dtype=np.float64).reshape(-1, 2)
        rec.log(
            "map/candidates",
            rr.Points2D(
                frame.to_px(cw[:, 0], cw[:, 1]),
                labels=[f"{c.id}:{c.label}" for c in cands],
                colors=np.array(
                    [_GREY if world.is_blacklisted(c.id) else label_colour(c.label) for c in cands],
                    dtype=np.uint8,
                ).reshape(-1, 3),
                radii=[3.0],
                draw_order=8.0,
            ),
        )
        pose = obs.pose
        here = frame.to_px([pose.x], [pose.y])
        length = 0.5 / frame.spec.resolution  # half a metre, in pixels
        # +y is up in the image, so a heading's v component is negated.
        vec = np.array([[math.cos(pose.yaw) * length, -math.sin(pose.yaw) * length]])
        rec.log("map/agent", rr.Points2D(here, colors=[_AGENT_COLOUR], radii=[3.0], draw_order=9.0))
        rec.log(
            "map/heading",
            rr.Arrows2D(
                origins=here, vectors=vec, colors=[_AGENT_COLOUR], radii=[0.8], draw_order=9.0
            ),
        )

    # -- QSSR and AVV ------------------------------------------------------------------
    def _log_services(self, step: int, nav: NavAgent, *, fresh: bool) -> None:
        """QSSR and AVV layers; ``fresh``: the map images (and so the frame) were just logged."""
        frame = self._frame
        if frame is None:
            return
        if nav.qssr is not None:
            self._log_qssr(step, nav.qssr, frame, fresh)
        if nav.avv is not None:
            self._log_avv(nav, nav.avv, frame, fresh)

    def _log_qssr(self, step: int, qssr: QSSR, frame: _MapFrame, fresh: bool) -> None:
        rec = self.rec
        win = (slice(frame.r0, frame.r1), slice(frame.c0, frame.c1))
        rooms = qssr.segmenter.rooms()
        types_of = qssr.memory.types_of
        # the raster when the room set or a C_k changes (or with the maps); the labels (tiny)
        # also when a room's cells change enough to bump its version (its centroid moves)
        sig = tuple((r.id, qa.types_text(types_of(r.id))) for r in rooms)
        lsig = (sig, tuple(r.version for r in rooms))
        if fresh or sig != self._rooms_sig:
            ids = np.asarray(qssr.segmenter.room_layer[win])[::-1]
            rec.log(
                "map/rooms",
                qa.rooms_context(rooms, types_of),
                rr.SegmentationImage(qa.class_image(ids), opacity=0.5, draw_order=1.0),
            )
            self._rooms_sig = sig
        if fresh or lsig != self._labels_sig:
            if rooms:
                rec.log("map/room_labels", qa.room_label_points(rooms, types_of, frame.to_px))
            else:
                rec.log("map/room_labels", rr.Clear(recursive=False))
            self._labels_sig = lsig
        doors = qssr.doors.doors(confirmed_only=False)
        dsig = tuple(
            (d.id, d.confirmed, round(d.centre[0], 2), round(d.centre[1], 2), round(d.width, 2))
            for d in doors
        )
        if fresh or dsig != self._doors_sig:
            if doors:
                ext = qssr.config.qssr.door_cut_extension
                rec.log("map/doors", qa.door_strips(doors, frame.to_px, ext))
            else:
                rec.log("map/doors", rr.Clear(recursive=False))
            self._doors_sig = dsig
        field = qssr.field
        if fresh and field is not None:
            phi = qa.class_image(np.asarray(field.argmax_map()[win])[::-1])
            psig = zlib.crc32(phi.tobytes()) ^ hash((frame.r0, frame.r1, frame.c0, frame.c1))
            if not self._phi_legend_done:  # the vocabulary never changes: static, once
                rec.log("map/phi", qa.phi_context(field.room_types), static=True)
                self._phi_legend_done = True
            if psig != self._phi_sig:
                rec.log("map/phi", rr.SegmentationImage(phi, opacity=0.5, draw_order=1.0))
                self._phi_sig = psig
        for record in qssr.memory.records():
            done = self._snap_counts.get(record.room_id, 0)
            for snap in record.snapshots[done:]:
                at = min(int(snap.step), step)
                rec.set_time("step", sequence=at)
                if snap.frames:
                    # on a fixed canvas: an EncodedImage entity may not change size
                    img = qa.fit_canvas(qa.stitch_frames([np.asarray(f.rgb) for f in snap.frames]))
                    # draw order = step: in the snapshots view the latest one is on top
                    enc = qa.jpeg(img, self.jpeg_quality, draw_order=float(at))
                    rec.log(f"snapshots/room_{record.room_id}", enc)
                line = qa.snapshot_line(record.room_id, snap.reason, record.types)
                rec.log("events", rr.TextLog(line, level=rr.TextLogLevel.INFO))
                rec.set_time("step", sequence=step)
            self._snap_counts[record.room_id] = len(record.snapshots)
        for line in self._diff.qssr(qssr.decisions):
            rec.log("events", rr.TextLog(line, level=rr.TextLogLevel.INFO))

    def _log_avv(self, nav: NavAgent, avv: AVV, frame: _MapFrame, fresh: bool) -> None:
        rec = self.rec
        choice = avv.last_choice
        if choice is not self._choice or (fresh and choice is not None):
            if choice is None:
                for path in ("map/viewpoints", "map/v_star", "map/rays"):
                    rec.log(path, rr.Clear(recursive=False))
            else:
                rec.log("map/viewpoints", qa.viewpoint_points(choice, frame.to_px))
                rec.log("map/v_star", qa.v_star_point(choice, frame.to_px))
                footprint = _footprint_xy(nav)
                if footprint is not None:
                    rec.log("map/rays", qa.ray_strips(choice.best, footprint, frame.to_px))
                else:
                    rec.log("map/rays", rr.Clear(recursive=False))
            self._choice = choice
        lines, scores = self._diff.avv(avv.logs, avv.tau)
        for line in lines:
            rec.log("events", rr.TextLog(line, level=rr.TextLogLevel.INFO))
        if scores:
            self._scalar("avv/sufficiency", self._last_step, float(scores[-1][1]))
        self._scalar("avv/tau", self._last_step, float(avv.tau))

    # -- closing -----------------------------------------------------------------------
    def close(self) -> None:
        """Log a final map if the last one is stale, flush, and close the file (idempotent)."""
        if self._closed:
            return
        nav = self._last_agent
        if (
            nav is not None
            and nav.world is not None
            and self._last_map_step is not None
            and self._last_map_step != self._last_step
        ):
            self.rec.set_time("step", sequence=self._last_step)
            self._log_map_images(self._last_step, self._trajectory[-1], nav)
            self._log_services(self._last_step, nav, fresh=True)
        self._flush_series()
        self._closed = True
        try:
            self.rec.flush()
        finally:
            self.rec.disconnect()
        if self.path is not None:
            log.info(
                "recorder: %d steps written to %s (%.1f MB)",
                self.steps_logged,
                self.path,
                self.path.stat().st_size / 1e6 if self.path.exists() else 0.0,
            )

    def __enter__(self) -> EpisodeRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def __del__(self) -> None:
        if not getattr(self, "_closed", True):
            log.warning("EpisodeRecorder for %s was not closed", getattr(self, "path", None))


def _cached_frontiers(world: WorldModel) -> list[Frontier] | None:
    """This step's frontiers if the tree already extracted them, else ``None``.

    ``WorldModel.frontiers()`` is not side-effect free (the frontier tracker matches ids
    against its previous call), so the recorder never triggers an extraction itself:
    recording must not change what the agent does.
    """
    return world.cached_frontiers


def _footprint_xy(nav: NavAgent) -> tuple[F64, F64] | None:
    """World centres of the current candidate's footprint cells, if there is a candidate."""
    world = nav.world
    try:
        cid = nav.blackboard_value("candidate")
    except Exception:  # the tree never wrote it
        return None
    if world is None or not isinstance(cid, int):
        return None
    try:
        cand = world.objects.get(cid)
    except KeyError:
        return None
    if cand is None or len(cand.rows) == 0:
        return None
    return world.maps.spec.cell_to_world(cand.rows, cand.cols)


def _acting_feedback(root: Any, action_name: str) -> str:
    """The feedback of the leaf that emitted this tick's action (best effort)."""
    chosen = ""
    for node in root.iterate():
        if node.children or node.status.name == "INVALID":
            continue
        fb = str(node.feedback_message or "")
        if getattr(node, "ACTS", False) and fb.startswith(action_name):
            chosen = f"{node.name}: {fb}"
    return chosen or "(no acting leaf reported feedback)"


def default_blueprint() -> rrb.Blueprint:
    """The viewer layout: camera and depth, the maps, the tree graph and text, the logs."""
    overlays = [
        "map/frontiers",
        "map/candidates",
        "map/agent",
        "map/heading",
        "map/trajectory",
        "map/path",
        "map/doors",
        "map/viewpoints",
        "map/v_star",
        "map/rays",
    ]
    rooms = ["map/doors", "map/room_labels", "map/agent", "map/heading", "map/trajectory"]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial2DView(
                    name="camera", origin="camera", contents=["camera/rgb", "camera/detections"]
                ),
                rrb.Spatial2DView(name="depth", origin="camera/depth"),
                rrb.Tabs(
                    rrb.TimeSeriesView(name="stats", origin="stats"),
                    rrb.TimeSeriesView(name="avv", origin="avv"),
                    rrb.Spatial2DView(name="snapshots", origin="snapshots"),
                ),
            ),
            rrb.Vertical(
                rrb.Spatial2DView(name="map", origin="map", contents=["map/occupancy", *overlays]),
                rrb.Tabs(
                    rrb.Spatial2DView(
                        name="value map", origin="map", contents=["map/value", *overlays]
                    ),
                    rrb.Spatial2DView(
                        name="height map",
                        origin="map",
                        contents=["map/height", "map/agent", "map/heading", "map/trajectory"],
                    ),
                    rrb.Spatial2DView(
                        name="rooms", origin="map", contents=["map/occupancy", "map/rooms", *rooms]
                    ),
                    rrb.Spatial2DView(
                        name="Φ", origin="map", contents=["map/occupancy", "map/phi", *rooms]
                    ),
                    rrb.TextDocumentView(name="map spec", origin="map/spec"),
                ),
            ),
            rrb.Vertical(
                # the recorder lays the tree out itself: no forces move the nodes
                rrb.GraphView(
                    name="tree",
                    origin="tree/graph",
                    force_link=rrba.ForceLink(enabled=False),
                    force_many_body=rrba.ForceManyBody(enabled=False),
                    force_position=rrba.ForcePosition(enabled=False),
                    force_collision_radius=rrba.ForceCollisionRadius(enabled=False),
                    force_center=rrba.ForceCenter(enabled=False),
                ),
                rrb.Tabs(
                    rrb.TextDocumentView(name="tree text", origin="tree/text"),
                    rrb.TextLogView(name="events", origin="events"),
                    rrb.TextLogView(name="blackboard", origin="blackboard"),
                ),
                row_shares=[2.0, 1.0],
            ),
            # the tree column gets a larger share: its labels are the smallest text on screen
            column_shares=[1.0, 1.0, 1.3],
        ),
        collapse_panels=False,
    )
