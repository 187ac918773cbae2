"""SimDetector: a simulated open-vocabulary detector (GroundingDINO + SAM class).

For each visible instance of a queried category (doors included, category ``door``):

* detected with ``recall = r_max · falloff(distance) · rise(visible fraction) · rise(log10
  pixel fraction)`` — never when its mask is below ``min_pixel_fraction`` of the image (tiny
  objects are missed);
* its label is swapped for a confusable category with ``lerp(confusion_good,
  confusion_poor, 1 - e)`` where ``e = falloff · rise`` is the evidence (so a true X can be
  missed for X and reported as Y);
* a visible object of a category confusable with a query is reported as that query with
  ``lerp(fp_good, fp_poor, 1 - e) · rise(size)`` (prompt-conditioned false positives; a
  detector needs some pixels to fire on);
* scores track evidence: ``clip(r_max · e · factor + N(0, score_sigma), 0.05, 0.99)``;
* masks are the visible pixels, eroded or dilated by 0–``mask_noise_px`` pixels.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import cv2
import numpy as np

from ...core.types import Observation
from ...core.vocabulary import load_vocabulary
from ..answers import Detection
from .config import DetectorParams, SimPerceptionConfig, falloff, lerp, rise
from .evidence import EvidenceCache, ViewEvidence, answer_rng, require_privileged
from .prompts import goal_hints, normalise_prompt, prompt_matcher


class SimDetector:
    """Simulated open-vocabulary detector; see the module docstring for the noise model."""

    def __init__(
        self, config: SimPerceptionConfig | None = None, cache: EvidenceCache | None = None
    ) -> None:
        self.config = config or SimPerceptionConfig()
        self.params: DetectorParams = self.config.detector
        self.cache = cache or EvidenceCache(self.config.evidence)

    def evidence(
        self, distance: float, visible_fraction: float, pixel_fraction: float = 1.0
    ) -> float:
        """The evidence ``e = falloff(distance) · rise(visible fraction) · rise(size)``."""
        p = self.params
        size = rise(math.log10(max(pixel_fraction, 1e-12)), p.size_mid_log10, p.size_scale)
        return (
            falloff(distance, p.dist_mid, p.dist_scale)
            * rise(visible_fraction, p.vis_mid, p.vis_scale)
            * size
        )

    def recall(self, distance: float, visible_fraction: float, pixel_fraction: float) -> float:
        """Probability that an instance is detected (under any label)."""
        if pixel_fraction < self.params.min_pixel_fraction:
            return 0.0
        return self.params.r_max * self.evidence(distance, visible_fraction, pixel_fraction)

    def confusion(self, evidence: float) -> float:
        """Probability that a detected instance's label is swapped for a confusable one."""
        return lerp(self.params.confusion_good, self.params.confusion_poor, 1.0 - evidence)

    def false_positive(self, evidence: float) -> float:
        """Probability that a confusable object is reported as the query."""
        return lerp(self.params.fp_good, self.params.fp_poor, 1.0 - evidence)

    def detect(self, observation: Observation, queries: Sequence[str]) -> list[Detection]:
        """Detections of the queried text prompts, best score first.

        A query is a vocabulary name or synonym (labelled with its canonical category) or any
        other phrase (labelled with the phrase); see :mod:`.prompts` for how a phrase matches
        object categories and with which graded similarity.
        """
        voc = load_vocabulary()
        p = self.params
        pm = prompt_matcher(p.phrase_similarity)
        hints = goal_hints(require_privileged(observation).episode.goal)
        resolved = [pm.resolve(q, hints.get(normalise_prompt(q))) for q in queries]
        prompts = tuple({r.label: r for r in resolved}.values())
        wanted = {r.label for r in prompts}
        ev = self.cache.get(observation)
        rng = answer_rng(observation, "detect|" + "|".join(sorted(wanted)))
        n = ev.iids.size
        # fixed draw layout so answers do not depend on which instances are relevant
        u_det, u_conf, u_pick, u_fp = rng.random((4, max(n, 1)))
        noise = rng.normal(0.0, 1.0, size=max(n, 1))
        mask_r = rng.integers(-p.mask_noise_px, p.mask_noise_px + 1, size=max(n, 1))
        fp_pick = rng.random(max(n, 1))
        u_sim = rng.random(max(n, 1))  # drawn last: the earlier draws are as before it existed
        out: list[Detection] = []
        img = float(ev.image_pixels)
        for i in range(n):
            cat = ev.category(i)
            conf = voc.confusable(cat)
            frac = float(ev.pixels[i]) / img
            e = self.evidence(float(ev.distance[i]), float(ev.visible_fraction[i]), frac)
            if frac < p.min_pixel_fraction:
                continue
            label: str | None = None
            factor = 1.0
            if u_det[i] < p.r_max * e:
                seen = cat
                if conf and u_conf[i] < self.confusion(e):
                    options = sorted(conf)
                    seen = options[int(u_pick[i] * len(options)) % len(options)]
                    factor = p.wrong_label_score_factor
                # the prompt that fires most strongly on what the model saw, graded
                if p.graded:
                    best, s = pm.best(prompts, seen)
                else:  # an oracle fires on exactly what each prompt covers
                    best, s = pm.covering(prompts, seen)
                if s >= 1.0 or (s > 0.0 and u_sim[i] < s):
                    label = best
                    factor *= s
            if label is None:
                # prompt-conditioned false positive: a confusable object taken for a query
                fp_targets = sorted(q.label for q in prompts if cat in pm.confusable(q))
                size = rise(math.log10(frac), p.size_mid_log10, p.size_scale)
                if fp_targets and u_fp[i] < self.false_positive(e) * size:
                    label = fp_targets[int(fp_pick[i] * len(fp_targets)) % len(fp_targets)]
                    factor = p.wrong_label_score_factor
                else:
                    continue
            score = float(np.clip(p.r_max * e * factor + p.score_sigma * noise[i], 0.05, 0.99))
            det = self._detection(ev, int(ev.iids[i]), label, score, int(mask_r[i]))
            if det is not None:
                out.append(det)
        out.sort(key=lambda d: -d.score)
        return out

    @staticmethod
    def _detection(
        ev: ViewEvidence, iid: int, label: str, score: float, radius: int
    ) -> Detection | None:
        x0, y0, x1, y1 = ev.box(iid)
        H, W = ev.shape
        pad = abs(radius) + 1
        cx0, cy0 = max(x0 - pad, 0), max(y0 - pad, 0)
        cx1, cy1 = min(x1 + pad, W), min(y1 + pad, H)
        crop = (ev.instance[cy0:cy1, cx0:cx1] == iid).astype(np.uint8)
        if radius != 0:
            k = np.ones((2 * abs(radius) + 1, 2 * abs(radius) + 1), dtype=np.uint8)
            noisy = cv2.dilate(crop, k) if radius > 0 else cv2.erode(crop, k)
            if noisy.any():
                crop = noisy
        mask = np.zeros((H, W), dtype=bool)
        mask[cy0:cy1, cx0:cx1] = crop.astype(bool)
        rows = np.flatnonzero(crop.any(axis=1))
        cols = np.flatnonzero(crop.any(axis=0))
        if rows.size == 0:
            return None
        box = (
            cx0 + int(cols[0]),
            cy0 + int(rows[0]),
            cx0 + int(cols[-1]) + 1,
            cy0 + int(rows[-1]) + 1,
        )
        return Detection(label=label, score=score, box=box, mask=mask)
