"""SAM (Segment Anything) through transformers: box prompts → boolean masks.

All boxes of one image go through the model in one call, so the image embedding (the costly
ViT pass) is computed once per image. SAM answers three candidate masks per prompt; the one
with the highest predicted IoU is kept.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import torch

from ...core.errors import PerceptionError
from ...core.types import UInt8Array
from .common import (
    SamMaskerConfig,
    batch_to,
    check_model_path,
    load_pretrained,
    require_transformers,
    resolve_device,
    resolve_dtype,
    to_pil,
)

log = logging.getLogger(__name__)

Box = tuple[int, int, int, int]


class SamMasker:
    """Masks for pixel boxes ``(x0, y0, x1, y1)`` with a local SAM checkpoint."""

    def __init__(self, config: SamMaskerConfig) -> None:
        tf = require_transformers()
        self.config = config
        self.device = resolve_device(config.device)
        self.dtype = resolve_dtype(config.dtype, self.device)
        path = check_model_path(
            config.model_path,
            "SAM",
            ("config.json",),
            repo_hint="facebook/sam-vit-base",
        )
        self.processor: Any = load_pretrained(tf.SamProcessor, path, "SAM processor")
        model: Any = load_pretrained(tf.SamModel, path, "SAM model")
        self.model: Any = model.to(device=self.device, dtype=self.dtype).eval()
        log.info("SAM loaded from %s on %s (%s)", path, self.device, config.dtype)

    @torch.inference_mode()
    def masks(self, rgb: UInt8Array, boxes: Sequence[Box]) -> list[npt.NDArray[np.bool_]]:
        """One H×W boolean mask per box, in the order of ``boxes``.

        A mask that comes out empty (SAM found nothing inside the box) is replaced by the
        filled box, so downstream code never sees a zero-area detection.
        """
        if not boxes:
            return []
        h, w = int(rgb.shape[0]), int(rgb.shape[1])
        try:
            inputs = self.processor(
                images=to_pil(rgb),
                input_boxes=[[[float(v) for v in b] for b in boxes]],
                return_tensors="pt",
            )
            batch = batch_to(inputs, self.device, self.dtype)
            out = self.model(
                pixel_values=batch["pixel_values"],
                input_boxes=batch["input_boxes"],
                multimask_output=True,
            )
            masks = self.processor.post_process_masks(
                out.pred_masks.float().cpu(),
                inputs["original_sizes"].cpu(),
                inputs["reshaped_input_sizes"].cpu(),
                mask_threshold=self.config.mask_threshold,
            )[0]  # (n_boxes, n_candidates, H, W) bool
        except (RuntimeError, ValueError, IndexError) as exc:
            raise PerceptionError(
                f"SAM failed on a {w}×{h} image with {len(boxes)} boxes: {exc}"
            ) from exc
        best = out.iou_scores[0].float().argmax(dim=-1).cpu()  # (n_boxes,)
        chosen = masks[torch.arange(len(boxes)), best].numpy().astype(bool)
        result: list[npt.NDArray[np.bool_]] = []
        for m, b in zip(chosen, boxes, strict=True):
            if not m.any():
                log.debug("SAM gave an empty mask for box %s; using the filled box", b)
                m = box_mask(b, h, w)
            result.append(m)
        return result


def box_mask(box: Box, height: int, width: int) -> npt.NDArray[np.bool_]:
    """The filled box as an H×W boolean mask (what a box-only detector reports)."""
    m = np.zeros((height, width), dtype=bool)
    x0, y0, x1, y1 = box
    m[max(y0, 0) : min(y1, height), max(x0, 0) : min(x1, width)] = True
    return m
