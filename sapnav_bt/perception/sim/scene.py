"""Simulated scene encoder (Places365-style per-patch logits) and image–text scorer.

:class:`SimSceneEncoder`: each patch's room-type logits come from the room-indicative objects'
pixels in that patch and, weakly, the true area type of the floor in that patch, plus
Gaussian noise — deliberately weak on its own (a single patch is often wrong); S3 sums many.

:class:`SimImageTextScorer`: the value map's "is the target ahead?" score.  High when the
target itself is visible (scaled by its evidence); otherwise a capped context score from the
co-occurrence of the target with what is visible (``room_evidence.yaml`` rows say where a
category occurs) and whether the floor in view has the text's room type.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ...core.types import Observation
from ...core.vocabulary import load_vocabulary
from ..answers import SceneLogits
from .config import SimPerceptionConfig, falloff, rise
from .evidence import EvidenceCache, answer_rng, load_room_evidence, require_privileged
from .prompts import Prompt, PromptMatcher, goal_hints, prompt_matcher
from .vlm import find_category, find_room_type, text_words

if TYPE_CHECKING:
    from ...sim.render import FrameStats

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]


def _patch_table(stats: FrameStats, pr: I64, W: int, R: int, C: int, indicative: F64) -> I64:
    """Pixels of each instance per patch, ``(R * C, n_ids)``, from the frame's vertical runs.

    ``indicative`` is the per-instance room-indicativeness table (rows = ids).  Entries of
    instances whose row is all zero (floor, walls, ceiling, objects that say nothing about the
    room) are left at 0: they only ever multiply that zero row, so every product, and hence
    ``table @ indicative``, is bit for bit what the full-image ``np.bincount(patch * n_ids +
    instance)`` gives.  The other runs are split over the ``R`` row bands (``pr`` is the band
    of each image row) instead of visiting their pixels.
    """
    n_world = int(indicative.shape[0])
    n_ids = max(n_world, int(np.flatnonzero(stats.pixels)[-1]) + 1)
    says = np.zeros(n_ids, dtype=bool)
    says[:n_world] = indicative.any(axis=1)
    keep = np.flatnonzero(says[stats.run_id])
    r0, r1 = stats.run_r0[keep], stats.run_r1[keep]
    H = int(pr.size)
    band0 = np.searchsorted(pr, np.arange(R, dtype=np.int64), side="left").astype(np.int64)
    band1 = np.append(band0[1:], H)
    over = np.minimum(r1[:, None], band1[None, :]) - np.maximum(r0[:, None], band0[None, :])
    np.maximum(over, 0, out=over)
    pc = stats.run_u[keep] * C // W
    key = (np.arange(R, dtype=np.int64)[None, :] * C + pc[:, None]) * n_ids
    key += stats.run_id[keep][:, None]
    counts = np.bincount(key.ravel(), weights=over.ravel(), minlength=R * C * n_ids)
    return counts.astype(np.int64).reshape(R * C, n_ids)


class SimSceneEncoder:
    """Per-patch room-type logits over the vocabulary's room types."""

    def __init__(
        self, config: SimPerceptionConfig | None = None, cache: EvidenceCache | None = None
    ) -> None:
        self.config = config or SimPerceptionConfig()
        self.cache = cache or EvidenceCache(self.config.evidence)

    def clean_logits(self, observation: Observation) -> F64:
        """Noise-free logits, shape ``(rows, cols, n_types)``."""
        p = self.config.scene_encoder
        ev = self.cache.get(observation)
        world = ev.world
        H, W = ev.shape
        R, C = p.grid_rows, p.grid_cols
        n_t = world.n_types
        # objects: pixels of each instance per patch, times indicativeness
        pr = (np.arange(H) * R // H).astype(np.int64)
        stats = ev.stats
        if stats is not None:
            table = _patch_table(stats, pr, W, R, C, world.indicative)
        else:
            pc = (np.arange(W) * C // W).astype(np.int64)
            patch = (pr[:, None] * C + pc[None, :]).ravel()
            inst = ev.instance.ravel().astype(np.int64)
            n_ids = max(world.n_ids, int(inst.max()) + 1)
            table = np.bincount(patch * n_ids + inst, minlength=R * C * n_ids)
            table = table.reshape(R * C, n_ids)
        n_ids = table.shape[1]
        ind = np.zeros((n_ids, n_t), dtype=np.float64)
        ind[: world.n_ids] = world.indicative
        patch_px = (H / R) * (W / C)
        obj = (table @ ind) / patch_px
        # floor: back-projected samples' area types per patch
        floor = np.zeros((R * C, n_t), dtype=np.float64)
        ok = ev.floor_type >= 0
        if ok.any():
            fp = (ev.floor_v[ok] * R // H) * C + (ev.floor_u[ok] * C // W)
            cnt = np.bincount(fp * n_t + ev.floor_type[ok], minlength=R * C * n_t)
            stride = self.config.evidence.floor_stride
            floor = cnt.reshape(R * C, n_t) * (stride * stride) / patch_px
        logits = p.alpha_obj * obj + p.alpha_floor * floor
        return np.asarray(logits.reshape(R, C, n_t), dtype=np.float64)

    def encode(self, observation: Observation) -> SceneLogits:
        """Logits with seeded Gaussian noise."""
        clean = self.clean_logits(observation)
        rng = answer_rng(observation, "scene_encoder")
        noisy = clean + self.config.scene_encoder.sigma * rng.normal(size=clean.shape)
        return SceneLogits(room_types=load_vocabulary().room_types, logits=noisy.astype(np.float32))


class SimImageTextScorer:
    """Image–text score in [0, 1] from target evidence or scene context."""

    def __init__(
        self, config: SimPerceptionConfig | None = None, cache: EvidenceCache | None = None
    ) -> None:
        self.config = config or SimPerceptionConfig()
        self.cache = cache or EvidenceCache(self.config.evidence)

    @staticmethod
    def _prompt(
        pm: PromptMatcher, observation: Observation, text: str, hit: tuple[str, int, int] | None
    ) -> Prompt | None:
        """The target of ``text`` as a prompt: the vocabulary category it names, else an
        out-of-vocabulary phrase of the episode's goal that it contains (the simulator's own
        mapping of that phrase), else ``None``."""
        if hit is not None:
            return pm.resolve(hit[0])
        words = f" {' '.join(text_words(text))} "
        for phrase, matches in goal_hints(require_privileged(observation).episode.goal).items():
            if f" {' '.join(text_words(phrase))} " in words:
                return pm.resolve(phrase, matches)
        return None

    def clean_score(self, observation: Observation, text: str) -> float:
        """The noise-free score."""
        p = self.config.image_text
        ev = self.cache.get(observation)
        world = ev.world
        hit = find_category(text)
        room = find_room_type(text)
        types = load_vocabulary().room_types
        min_px = p.min_pixel_fraction * ev.image_pixels
        ok = ev.pixels >= min_px
        target_e = 0.0
        pm = prompt_matcher(self.config.detector.phrase_similarity)
        prompt = self._prompt(pm, observation, text, hit)
        if prompt is not None:
            # the target text matches objects with the same graded similarity as the detector
            graded = self.config.detector.graded
            for i in np.flatnonzero(ok).tolist():
                cat = ev.category(i)
                sim = pm.similarity(prompt, cat) if graded else float(pm.covers(prompt, cat))
                if sim <= 0.0:
                    continue
                e = falloff(float(ev.distance[i]), p.dist_mid, p.dist_scale) * rise(
                    float(ev.visible_fraction[i]), p.vis_mid, p.vis_scale
                )
                target_e = max(target_e, sim * e)
        s_target = p.target_base + p.target_gain * target_e if target_e > 0 else 0.0
        # context: what the visible objects say about the room, weighted by where the target
        # occurs, plus whether the floor in view has the text's room type
        cooc = 0.0
        where = (
            hit[0] if hit is not None else prompt.matches[0] if prompt and prompt.matches else None
        )
        if where is not None:
            occ = load_room_evidence().occurrence[world.categories.index(where)]
            vis_ids = ev.iids[ok]
            if vis_ids.size:
                ctx = ev.visible_fraction[ok] @ world.indicative[vis_ids]
                total = float(ctx.sum())
                if total > 0:
                    cooc = float(occ @ (ctx / total)) * min(1.0, total / 2.0)
        floor_match = 0.0
        if room is not None:
            typed = ev.floor_type[ev.floor_type >= 0]
            if typed.size:
                floor_match = float(np.mean(typed == types.index(room)))
        s_ctx = min(p.context_cap, p.cooc_gain * cooc + p.room_gain * floor_match)
        return float(max(p.base, s_target, s_ctx))

    def score(self, observation: Observation, text: str) -> float:
        """The score plus small seeded noise, clipped to [0, 1]."""
        s = self.clean_score(observation, text)
        rng = answer_rng(observation, f"image_text|{text}")
        return float(np.clip(s + self.config.image_text.sigma * rng.normal(), 0.0, 1.0))
