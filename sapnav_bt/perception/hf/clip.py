"""CLIP image–text scorer for the value map ("is the target ahead?").

``score(observation, text)`` is the cosine similarity of CLIP's projected image and text
embeddings mapped affinely to [0, 1] by ``(cos + 1) / 2``. The affine map keeps the ordering
and relative differences of the raw cosine (which is what a value map compares across
frontiers) while meeting the protocol's [0, 1] range; a softmax or sigmoid would need a
temperature and a contrast set that a single-text query does not have. Raw CLIP cosines of
matching pairs sit around 0.2–0.35, so scores cluster near 0.6–0.68: consumers should compare
scores, not threshold them at 0.5.

VLFM scores frames with BLIP-2's ITC cosine against the prompt "Seems like there is a
{target} ahead."; set ``prompt_template`` to ``"Seems like there is a {} ahead."`` to use
the same wording with CLIP.

Text embeddings are cached per text (the value map asks the same text every step).
"""

from __future__ import annotations

import logging
from collections import OrderedDict
from typing import Any

import torch

from ...core.errors import PerceptionError
from ...core.types import Observation
from .common import (
    ClipScorerConfig,
    batch_to,
    check_model_path,
    load_pretrained,
    require_transformers,
    resolve_device,
    resolve_dtype,
    to_pil,
)

log = logging.getLogger(__name__)


def _features(out: Any) -> torch.Tensor:
    """Projected embeddings from ``get_*_features`` (a tensor, or an output with pooler_output
    in transformers 5)."""
    if isinstance(out, torch.Tensor):
        return out
    pooled = getattr(out, "pooler_output", None)
    if not isinstance(pooled, torch.Tensor):
        raise PerceptionError(f"CLIP returned {type(out).__name__} without projected features")
    return pooled


class ClipImageTextScorer:
    """An :class:`~sapnav_bt.perception.protocols.ImageTextScorer` backed by a local CLIP."""

    def __init__(self, config: ClipScorerConfig) -> None:
        tf = require_transformers()
        self.config = config
        self.device = resolve_device(config.device)
        self.dtype = resolve_dtype(config.dtype, self.device)
        path = check_model_path(config.model_path, "CLIP", repo_hint="openai/clip-vit-base-patch32")
        self.processor: Any = load_pretrained(tf.AutoProcessor, path, "CLIP processor")
        model: Any = load_pretrained(tf.CLIPModel, path, "CLIP model")
        self.model: Any = model.to(device=self.device, dtype=self.dtype).eval()
        self._text_cache: OrderedDict[str, torch.Tensor] = OrderedDict()
        log.info("CLIP loaded from %s on %s (%s)", path, self.device, config.dtype)

    @torch.inference_mode()
    def text_embedding(self, text: str) -> torch.Tensor:
        """The unit-norm text embedding of ``prompt_template.format(text)`` (cached, LRU)."""
        prompt = self.config.prompt_template.format(text)
        hit = self._text_cache.get(prompt)
        if hit is not None:
            self._text_cache.move_to_end(prompt)
            return hit
        inputs = self.processor(text=[prompt], return_tensors="pt", padding=True, truncation=True)
        emb = _features(self.model.get_text_features(**batch_to(inputs, self.device, self.dtype)))
        emb = torch.nn.functional.normalize(emb.float(), dim=-1)[0]
        if self.config.text_cache_size:
            self._text_cache[prompt] = emb
            while len(self._text_cache) > self.config.text_cache_size:
                self._text_cache.popitem(last=False)
        return emb

    @torch.inference_mode()
    def image_embedding(self, observation: Observation) -> torch.Tensor:
        """The unit-norm image embedding of the observation's RGB."""
        inputs = self.processor(images=to_pil(observation.rgb), return_tensors="pt")
        emb = _features(self.model.get_image_features(**batch_to(inputs, self.device, self.dtype)))
        return torch.nn.functional.normalize(emb.float(), dim=-1)[0]

    def score(self, observation: Observation, text: str) -> float:
        """``(cos(image, text) + 1) / 2`` in [0, 1]."""
        try:
            cos = float(self.image_embedding(observation) @ self.text_embedding(text))
        except (RuntimeError, ValueError) as exc:
            raise PerceptionError(f"CLIP scoring of {text!r} failed: {exc}") from exc
        return min(1.0, max(0.0, (cos + 1.0) / 2.0))
