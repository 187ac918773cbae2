"""GroundingDINO open-vocabulary detection through transformers.

All queries of one call go into a single forward pass as GroundingDINO's prompt format, the
lowercase labels joined by dots (``"chair. potted plant. tv."``). Boxes and phrases come from
the processor's ``post_process_grounded_object_detection``; each phrase is mapped back to the
query it came from (an exact match, else the query whose tokens score highest for that box),
so every returned label is one of the queries. Masks come from an optional :class:`SamMasker`;
without one each detection carries its filled box as the mask.
"""

from __future__ import annotations

import inspect
import logging
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch

from ...core.errors import PerceptionError
from ...core.types import Observation
from ..answers import Detection
from .common import (
    GroundingDinoDetectorConfig,
    batch_to,
    check_model_path,
    load_pretrained,
    require_transformers,
    resolve_device,
    resolve_dtype,
    to_pil,
)
from .sam import SamMasker, box_mask

log = logging.getLogger(__name__)


def clean_queries(queries: Sequence[str]) -> list[str]:
    """Lowercase, whitespace-normalised, dot-free, de-duplicated queries (order kept)."""
    out: list[str] = []
    for q in queries:
        c = " ".join(q.replace(".", " ").strip().lower().split())
        if c and c not in out:
            out.append(c)
    return out


def prompt_text(queries: Sequence[str]) -> str:
    """GroundingDINO's prompt: ``"a. b. c."``."""
    return ". ".join(queries) + "."


def clip_box(box: Sequence[float], width: int, height: int) -> tuple[int, int, int, int]:
    """Round a float box outward to pixels inside the image, at least one pixel wide and high."""
    x0 = int(np.clip(np.floor(box[0]), 0, width - 1))
    y0 = int(np.clip(np.floor(box[1]), 0, height - 1))
    x1 = int(np.clip(np.ceil(box[2]), x0 + 1, width))
    y1 = int(np.clip(np.ceil(box[3]), y0 + 1, height))
    return (x0, y0, x1, y1)


class GroundingDinoDetector:
    """A :class:`~sapnav_bt.perception.protocols.Detector` backed by a local GroundingDINO."""

    def __init__(
        self, config: GroundingDinoDetectorConfig, masker: SamMasker | None = None
    ) -> None:
        tf = require_transformers()
        self.config = config
        self.masker = masker
        self.device = resolve_device(config.device)
        self.dtype = resolve_dtype(config.dtype, self.device)
        path = check_model_path(
            config.model_path, "GroundingDINO", repo_hint="IDEA-Research/grounding-dino-tiny"
        )
        self.processor: Any = load_pretrained(tf.AutoProcessor, path, "GroundingDINO processor")
        model: Any = load_pretrained(
            tf.AutoModelForZeroShotObjectDetection, path, "GroundingDINO model"
        )
        self.model: Any = model.to(device=self.device, dtype=self.dtype).eval()
        self.max_text_len = int(getattr(self.model.config, "max_text_len", 256))
        params = inspect.signature(self.processor.post_process_grounded_object_detection).parameters
        # transformers >= 4.51 calls the box threshold `threshold`, older ones `box_threshold`.
        self._box_kw = "threshold" if "threshold" in params else "box_threshold"
        tok = self.processor.tokenizer
        self._dot_id = int(tok.convert_tokens_to_ids("."))
        self._special = {int(i) for i in tok.all_special_ids}
        log.info("GroundingDINO loaded from %s on %s (%s)", path, self.device, config.dtype)

    def _spans(self, input_ids: list[int], n_queries: int) -> list[list[int]] | None:
        """Token positions of each query in the prompt (split at the "." token)."""
        spans: list[list[int]] = []
        cur: list[int] = []
        for pos, tid in enumerate(input_ids):
            if tid == self._dot_id:
                spans.append(cur)
                cur = []
            elif tid not in self._special:
                cur.append(pos)
        if len(spans) != n_queries or any(not s for s in spans):
            log.debug("prompt tokens do not split into %d queries; phrase matching only", n_queries)
            return None
        return spans

    @torch.inference_mode()
    def detect(self, observation: Observation, queries: Sequence[str]) -> list[Detection]:
        """Detections of any of ``queries``, highest score first, labels among the queries."""
        labels = clean_queries(queries)
        if not labels:
            return []
        rgb = observation.rgb
        h, w = int(rgb.shape[0]), int(rgb.shape[1])
        text = prompt_text(labels)
        try:
            inputs = self.processor(images=to_pil(rgb), text=text, return_tensors="pt")
        except (RuntimeError, ValueError) as exc:
            raise PerceptionError(f"GroundingDINO preprocessing failed: {exc}") from exc
        ids = [int(i) for i in inputs["input_ids"][0].tolist()]
        if len(ids) > self.max_text_len:
            raise PerceptionError(
                f"GroundingDINO prompt has {len(ids)} tokens, more than the model's "
                f"max_text_len {self.max_text_len}: ask for fewer queries at once"
            )
        try:
            out = self.model(**batch_to(inputs, self.device, self.dtype))
        except RuntimeError as exc:
            raise PerceptionError(f"GroundingDINO forward pass failed: {exc}") from exc
        out.logits = out.logits.float()
        out.pred_boxes = out.pred_boxes.float()
        res = self.processor.post_process_grounded_object_detection(
            out,
            inputs["input_ids"].to(out.logits.device),
            text_threshold=self.config.text_threshold,
            target_sizes=[(h, w)],
            **{self._box_kw: self.config.box_threshold},
        )[0]
        # The same selection as post-processing, to score each query's tokens per kept box.
        probs = torch.sigmoid(out.logits[0])
        kept = probs[probs.max(dim=-1).values > self.config.box_threshold].cpu()
        spans = self._spans(ids, len(labels))
        phrases = res.get("text_labels", None)
        if phrases is None:
            phrases = dict.__getitem__(res, "labels")
        dets: list[Detection] = []
        for i, (score, box) in enumerate(
            zip(res["scores"].tolist(), res["boxes"].tolist(), strict=True)
        ):
            label = self._label(str(phrases[i]), labels, spans, kept[i] if i < len(kept) else None)
            dets.append(
                Detection(
                    label=label,
                    score=float(np.clip(score, 0.0, 1.0)),
                    box=clip_box(box, w, h),
                )
            )
        dets.sort(key=lambda d: -d.score)
        dets = dets[: self.config.max_detections]
        if self.masker is not None and dets:
            masks = self.masker.masks(rgb, [d.box for d in dets])
        else:
            masks = [box_mask(d.box, h, w) for d in dets]
        return [d.model_copy(update={"mask": m}) for d, m in zip(dets, masks, strict=True)]

    @staticmethod
    def _label(
        phrase: str,
        labels: list[str],
        spans: list[list[int]] | None,
        token_probs: torch.Tensor | None,
    ) -> str:
        """The query a phrase belongs to: exact match, else best-scoring query tokens."""
        p = " ".join(phrase.replace("[SEP]", " ").replace("[CLS]", " ").replace(".", " ").split())
        if p in labels:
            return p
        if spans is not None and token_probs is not None:
            best = max(range(len(labels)), key=lambda j: float(token_probs[spans[j]].max()))
            return labels[best]
        # No token alignment: the query sharing most words with the phrase (first on ties).
        words = set(p.split())
        return max(labels, key=lambda q: len(words & set(q.split())))
