"""S3 sub-room refinement: the room-type probability field ``Φ`` over the BEV map.

SAP-Nav (Method, "Sub-Room Semantic Refinement") refines the room-level types of S2 inside
one segmented room (open plan, under-segmentation).  A scene encoder ``φ`` gives a room-type
logit vector per image patch; it is restricted to the indoor vocabulary ``T``
(``φ̃_t(p) = φ_t(p)|_T``), turned into a distribution over ``T`` (softmax), back-projected to
the BEV cells ``u`` the patch sees, and summed over time (paper, equation 2)::

    Φ_t(u) = Σ_{i=1..t} φ̃_i(u)

Each per-cell sum is then normalised into a distribution over ``T`` (:meth:`distribution`),
which the spatial query averages over a candidate's footprint (equation 3).

Back-projection: every ``field_depth_stride``-th pixel with a real depth return (``0 < d <
max_depth``) is projected to the world with :class:`DepthProjector`; the patch's distribution
is added to the floor cell under the hit point (its ``(x, y)`` cell).  A cell receives a
patch's distribution at most once per update, however many of that patch's pixels land in it,
so the field counts views, not pixels.  All of it is vectorised over the sampled pixels
(~4800 at 640×480, stride 8): one ``np.unique`` over (cell, patch) keys, a 0/1 cell × patch
incidence matrix and one matrix product — the cost follows the image, never the map.

Layers on the shared ``MapStack``: ``"phi"`` (float32, rows × cols × |T|, the sums Φ) and
``"phi_count"`` (float32, rows × cols, the number of patch distributions added per cell,
equal to the sum of Φ over ``T``).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Literal

import numpy as np
import numpy.typing as npt

from ..core.config import QSSRConfig
from ..core.errors import InputError, ObservationError
from ..core.types import Intrinsics, Pose
from ..mapping.grid_maps import MapStack
from ..mapping.projection import DepthProjector
from ..perception.answers import SceneLogits

log = logging.getLogger(__name__)

F32 = npt.NDArray[np.float32]
F64 = npt.NDArray[np.float64]

PHI_LAYER = "phi"
PHI_COUNT_LAYER = "phi_count"


class SubRoomField:
    """The field ``Φ(u)`` (equation 2) on the shared ``MapStack``.

    ``room_types``: the vocabulary ``T`` (channel order of the ``"phi"`` layer).
    ``min_depth``: passed to the projector (returns nearer than this still count: they are
    real surfaces).
    """

    def __init__(
        self,
        maps: MapStack,
        intrinsics: Intrinsics,
        camera_height: float,
        max_depth: float,
        room_types: Sequence[str],
        config: QSSRConfig,
        *,
        min_depth: float = 0.0,
    ) -> None:
        types = tuple(room_types)
        if not types:
            raise InputError("the room-type vocabulary is empty", field="room_types")
        if len(set(types)) != len(types):
            raise InputError(f"duplicate room types in {types}", field="room_types")
        if not max_depth > 0.0:
            raise InputError(f"must be > 0, got {max_depth}", field="max_depth")
        self.maps = maps
        self.intrinsics = intrinsics
        self.room_types = types
        self.config = config
        self.max_depth = float(max_depth)
        self._index = {t: i for i, t in enumerate(types)}
        n = len(types)
        if PHI_LAYER in maps:
            if maps[PHI_LAYER].shape[2:] != (n,):
                raise InputError(
                    f"layer exists with shape {maps[PHI_LAYER].shape}, not {n} channels",
                    field="room_types",
                )
        else:
            maps.add_layer(PHI_LAYER, np.float32, 0.0, channels=n)
        if PHI_COUNT_LAYER not in maps:
            maps.add_layer(PHI_COUNT_LAYER, np.float32, 0.0)
        self.projector = DepthProjector(
            intrinsics, camera_height, min_depth, max_depth, stride=config.field_depth_stride
        )
        self._restrict: dict[tuple[str, ...], npt.NDArray[np.intp]] = {}
        self._patch_of: dict[tuple[int, int], npt.NDArray[np.int64]] = {}
        self.version = 0
        self.updates = 0

    # -- vocabulary ----------------------------------------------------------------------
    def index_of(self, room_type: str) -> int | None:
        """Channel of ``room_type`` in ``T`` (``None`` when it is not in the vocabulary)."""
        return self._index.get(room_type)

    def _restriction(self, names: tuple[str, ...]) -> npt.NDArray[np.intp]:
        """Indices into the encoder's label space giving ``T``'s order: ``φ|_T``."""
        idx = self._restrict.get(names)
        if idx is None:
            pos = {n: i for i, n in enumerate(names)}
            missing = [t for t in self.room_types if t not in pos]
            if missing:
                raise InputError(
                    f"the scene encoder's labels lack {missing} of the vocabulary; use an "
                    "encoder whose label space covers T",
                    field="logits.room_types",
                )
            idx = np.array([pos[t] for t in self.room_types], dtype=np.intp)
            self._restrict[names] = idx
        return idx

    def restricted_probabilities(self, logits: SceneLogits) -> F32:
        """``softmax(φ|_T)`` per patch, ``(patch_rows, patch_cols, |T|)`` in ``T``'s order."""
        z = logits.logits[:, :, self._restriction(logits.room_types)].astype(np.float32)
        z = z - z.max(axis=2, keepdims=True)
        e = np.exp(z)
        out: F32 = e / e.sum(axis=2, keepdims=True)
        return out

    def _patch_lookup(self, prow: int, pcol: int) -> npt.NDArray[np.int64]:
        """Flat patch index of every projector sample (before the depth mask)."""
        lut = self._patch_of.get((prow, pcol))
        if lut is None:
            h, w = self.intrinsics.height, self.intrinsics.width
            i = (self.projector.v.astype(np.int64) * prow) // h
            j = (self.projector.u.astype(np.int64) * pcol) // w
            lut = i * pcol + j
            self._patch_of[(prow, pcol)] = lut
        return lut

    # -- update --------------------------------------------------------------------------
    def update(self, logits: SceneLogits, depth: npt.NDArray[np.floating], pose: Pose) -> int:
        """Add this view's patch distributions to the cells they see; returns cells touched."""
        probs = self.restricted_probabilities(logits)
        prow, pcol, n = probs.shape
        n_patch = prow * pcol
        d = np.asarray(depth)
        h, w = self.intrinsics.height, self.intrinsics.width
        if d.shape != (h, w):
            raise ObservationError(
                f"expected shape {(h, w)} from the camera intrinsics, got {d.shape}",
                field="depth",
            )
        if d.dtype != np.float32:
            d = d.astype(np.float32)
        # mirror DepthProjector.project's mask to know each kept sample's patch
        sampled = d[self.projector.v, self.projector.u]
        pts = self.projector.project(d, pose)
        patch = self._patch_lookup(prow, pcol)[sampled > 0.0][pts.hit]
        x, y = pts.x[pts.hit], pts.y[pts.hit]
        if x.size == 0:
            return 0
        res = self.maps.spec.resolution
        self.maps.ensure_covers(
            float(x.min()) - res, float(y.min()) - res, float(x.max()) + res, float(y.max()) + res
        )
        spec = self.maps.spec
        rows, cols = spec.world_to_cell(x, y)
        inside = spec.contains(rows, cols)
        cell = (rows * spec.cols + cols)[inside]
        patch = patch[inside]
        if cell.size == 0:
            return 0
        # each (cell, patch) pair once per update
        keys = np.unique(cell * n_patch + patch)
        ucell, inv = np.unique(keys // n_patch, return_inverse=True)
        incidence = np.zeros((ucell.size, n_patch), dtype=np.float32)
        incidence[inv, keys % n_patch] = 1.0
        add = incidence @ probs.reshape(n_patch, n)
        phi = self.maps[PHI_LAYER].reshape(-1, n)
        phi[ucell] += add
        count = self.maps[PHI_COUNT_LAYER].reshape(-1)
        count[ucell] += incidence.sum(axis=1)
        self.version += 1
        self.updates += 1
        return int(ucell.size)

    # -- queries -------------------------------------------------------------------------
    def _gather(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> tuple[F32, F32]:
        r = np.asarray(rows, dtype=np.int64).ravel()
        c = np.asarray(cols, dtype=np.int64).ravel()
        if r.shape != c.shape:
            raise InputError(f"rows {r.shape} and cols {c.shape} differ", field="rows/cols")
        n = len(self.room_types)
        inside = self.maps.spec.contains(r, c)
        phi = np.zeros((r.size, n), dtype=np.float32)
        cnt = np.zeros(r.size, dtype=np.float32)
        phi[inside] = self.maps[PHI_LAYER][r[inside], c[inside]]
        cnt[inside] = self.maps[PHI_COUNT_LAYER][r[inside], c[inside]]
        return phi, cnt

    def distribution(
        self,
        rows: npt.ArrayLike,
        cols: npt.ArrayLike,
        unknown: Literal["uniform", "nan"] = "uniform",
    ) -> F32:
        """Normalised ``Φ(u)`` of the listed cells, ``(N, |T|)``.

        Cells never observed (or off the grid) are uniform, or NaN with ``unknown="nan"``.
        """
        phi, cnt = self._gather(rows, cols)
        seen = cnt > 0.0
        out = np.empty_like(phi)
        out[seen] = phi[seen] / phi[seen].sum(axis=1, keepdims=True)
        out[~seen] = 1.0 / len(self.room_types) if unknown == "uniform" else np.nan
        return out

    def observed(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Which of the listed cells have any evidence."""
        _, cnt = self._gather(rows, cols)
        seen: npt.NDArray[np.bool_] = cnt > 0.0
        return seen

    def mean_over(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> F64:
        """``(1/|U|) Σ_{u∈U} Φ(u)`` normalised per cell, over the footprint's observed cells.

        Unobserved cells are left out (counting them as uniform would add the same constant
        to every type and change no argmax); with no observed cell the result is uniform.
        """
        dist = self.distribution(rows, cols, unknown="nan")
        seen = ~np.isnan(dist[:, 0]) if dist.size else np.zeros(0, dtype=bool)
        n = len(self.room_types)
        if not seen.any():
            return np.full(n, 1.0 / n, dtype=np.float64)
        out: F64 = dist[seen].astype(np.float64).mean(axis=0)
        return out

    def argmax_map(self) -> npt.NDArray[np.int16]:
        """Most likely type index per cell (−1 where nothing was observed), for display."""
        phi = self.maps[PHI_LAYER]
        out: npt.NDArray[np.int16] = phi.argmax(axis=2).astype(np.int16)
        out[self.maps[PHI_COUNT_LAYER] <= 0.0] = -1
        return out

    def reset(self) -> None:
        """Zero the field (a new episode on the same maps)."""
        self.maps[PHI_LAYER][...] = 0.0
        self.maps[PHI_COUNT_LAYER][...] = 0.0
        self.version += 1
        self.updates = 0
