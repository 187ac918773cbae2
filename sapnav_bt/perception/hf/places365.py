"""Places365 scene encoder in plain torch (no torchvision): per-patch room-type logits.

The ResNet below reproduces torchvision's module names (``conv1``, ``bn1``, ``layer1.0.conv1``,
``layer1.0.downsample.0``, …, ``fc``), so the official Places365 checkpoints
(``resnet18_places365.pth.tar``: ``{"state_dict": {"module.<key>": tensor}}``) load with
``torch.load(..., weights_only=True)`` after the ``module.`` prefix is stripped.

``encode`` runs the backbone once and applies the 365-way ``fc`` layer at every location of
the last feature map (class-activation style). Because global average pooling and ``fc`` are
both linear, the mean of these per-location logits equals the network's ordinary image logits;
adaptive average pooling to the patch grid gives each patch the logits of its part of the
image. The 365 classes are then reduced to the indoor vocabulary T with the packaged mapping
(``data/places365_to_indoor.yaml``): a room type's logit is the logsumexp of its classes'
logits, i.e. the log of their summed (unnormalised) probabilities.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml
from torch import nn
from torch.nn import functional as nnf

from ...core.errors import PerceptionError
from ...core.types import Observation
from ...core.vocabulary import load_vocabulary
from ..answers import SceneLogits
from .common import Places365EncoderConfig, resolve_device

log = logging.getLogger(__name__)

IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)
PLACES365_URL = "http://places2.csail.mit.edu/models_places365/"
CATEGORIES_URL = (
    "https://raw.githubusercontent.com/CSAILVision/places365/master/categories_places365.txt"
)
_CATEGORY_LINE = re.compile(r"^/[a-z]/(\S+)\s+(\d+)$")


# -- ResNet with torchvision's parameter names ---------------------------------------------
class BasicBlock(nn.Module):
    """ResNet-18/34 block (two 3×3 convolutions)."""

    expansion = 1

    def __init__(self, inplanes: int, planes: int, stride: int = 1) -> None:
        super().__init__()
        self.conv1 = nn.Conv2d(inplanes, planes, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(planes)
        self.relu = nn.ReLU(inplace=True)
        self.conv2 = nn.Conv2d(planes, planes, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.downsample = _downsample(inplanes, planes * self.expansion, stride)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Residual block forward."""
        idt = x if self.downsample is None else self.downsample(x)
        out = self.relu(self.bn1(self.conv1(x)))
        out = self.bn2(self.conv2(out))
        res: torch.Tensor = self.relu(out + idt)
        return res


class Bottleneck(nn.Module):
    """ResNet-50 block (1×1, 3×3 with the stride, 1×1), as torchvision's v1.5."""

    expansion = 4

    def __init__(self, inplanes: int, planes: int, stride: int = 1) -> None:
        super().__init__()
        self.conv1 = nn.Conv2d(inplanes, planes, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(planes)
        self.conv2 = nn.Conv2d(planes, planes, 3, stride, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.conv3 = nn.Conv2d(planes, planes * self.expansion, 1, bias=False)
        self.bn3 = nn.BatchNorm2d(planes * self.expansion)
        self.relu = nn.ReLU(inplace=True)
        self.downsample = _downsample(inplanes, planes * self.expansion, stride)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Residual block forward."""
        idt = x if self.downsample is None else self.downsample(x)
        out = self.relu(self.bn1(self.conv1(x)))
        out = self.relu(self.bn2(self.conv2(out)))
        out = self.bn3(self.conv3(out))
        res: torch.Tensor = self.relu(out + idt)
        return res


def _downsample(inplanes: int, outplanes: int, stride: int) -> nn.Sequential | None:
    if stride == 1 and inplanes == outplanes:
        return None
    return nn.Sequential(
        nn.Conv2d(inplanes, outplanes, 1, stride, bias=False), nn.BatchNorm2d(outplanes)
    )


_ARCHS: dict[str, tuple[type[BasicBlock] | type[Bottleneck], tuple[int, int, int, int]]] = {
    "resnet18": (BasicBlock, (2, 2, 2, 2)),
    "resnet50": (Bottleneck, (3, 4, 6, 3)),
}


class ResNet(nn.Module):
    """A torchvision-compatible ResNet (same ``state_dict`` keys) with a ``num_classes`` head."""

    def __init__(self, arch: str = "resnet18", num_classes: int = 365) -> None:
        super().__init__()
        if arch not in _ARCHS:
            raise PerceptionError(f"arch {arch!r}: expected one of {sorted(_ARCHS)}")
        block, layers = _ARCHS[arch]
        self.inplanes = 64
        self.conv1 = nn.Conv2d(3, 64, 7, 2, 3, bias=False)
        self.bn1 = nn.BatchNorm2d(64)
        self.relu = nn.ReLU(inplace=True)
        self.maxpool = nn.MaxPool2d(3, 2, 1)
        self.layer1 = self._layer(block, 64, layers[0], 1)
        self.layer2 = self._layer(block, 128, layers[1], 2)
        self.layer3 = self._layer(block, 256, layers[2], 2)
        self.layer4 = self._layer(block, 512, layers[3], 2)
        self.avgpool = nn.AdaptiveAvgPool2d((1, 1))
        self.fc = nn.Linear(512 * block.expansion, num_classes)

    def _layer(
        self, block: type[BasicBlock] | type[Bottleneck], planes: int, n: int, stride: int
    ) -> nn.Sequential:
        mods: list[nn.Module] = [block(self.inplanes, planes, stride)]
        self.inplanes = planes * block.expansion
        mods.extend(block(self.inplanes, planes) for _ in range(1, n))
        return nn.Sequential(*mods)

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """The last feature map ``(B, C, h, w)`` (before global pooling)."""
        x = self.maxpool(self.relu(self.bn1(self.conv1(x))))
        out: torch.Tensor = self.layer4(self.layer3(self.layer2(self.layer1(x))))
        return out

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Image-level class logits ``(B, num_classes)``."""
        out: torch.Tensor = self.fc(torch.flatten(self.avgpool(self.features(x)), 1))
        return out

    def location_logits(self, feats: torch.Tensor) -> torch.Tensor:
        """``fc`` applied at every location: ``(B, C, h, w)`` → ``(B, num_classes, h, w)``."""
        return (
            torch.einsum("bchw,kc->bkhw", feats, self.fc.weight) + self.fc.bias[None, :, None, None]
        )


# -- files ------------------------------------------------------------------------------------
def load_checkpoint(path: str | Path, arch: str, map_location: torch.device) -> ResNet:
    """A ResNet with the weights of an official Places365 checkpoint (or a plain state dict)."""
    p = Path(path).expanduser()
    if not p.is_file():
        raise PerceptionError(
            f"Places365: weights file {str(p)!r} does not exist; download "
            f"{arch}_places365.pth.tar from {PLACES365_URL} on a machine with internet, copy "
            "it over and set weights_path"
        )
    try:
        ckpt = torch.load(str(p), map_location=map_location, weights_only=True)
    except Exception as exc:  # torch raises many types (pickle, zip, RuntimeError)
        raise PerceptionError(f"Places365: could not read checkpoint {str(p)!r}: {exc}") from exc
    state = ckpt.get("state_dict", ckpt) if isinstance(ckpt, Mapping) else None
    if not isinstance(state, Mapping) or not state:
        raise PerceptionError(f"Places365: {str(p)!r} holds no state_dict")
    state = {(k[len("module.") :] if k.startswith("module.") else k): v for k, v in state.items()}
    fc = state.get("fc.weight")
    if not isinstance(fc, torch.Tensor) or fc.ndim != 2:
        raise PerceptionError(f"Places365: {str(p)!r} has no fc.weight; is it a ResNet?")
    model = ResNet(arch, num_classes=int(fc.shape[0]))
    try:
        result = model.load_state_dict(state, strict=False)
    except RuntimeError as exc:  # shape mismatches raise even when strict=False
        first = str(exc).splitlines()[1:3]
        raise PerceptionError(
            f"Places365: {str(p)!r} does not match a torchvision {arch}: "
            f"{' '.join(s.strip() for s in first)} (is arch set right?)"
        ) from exc
    if result.missing_keys or result.unexpected_keys:
        raise PerceptionError(
            f"Places365: {str(p)!r} does not match a torchvision {arch}: missing "
            f"{result.missing_keys[:5]}, unexpected {result.unexpected_keys[:5]} "
            "(is arch set right?)"
        )
    return model


def load_categories(path: str | Path, expected: int | None = 365) -> list[str]:
    """Category names by index from ``categories_places365.txt`` (``/b/bedroom 45`` lines).

    Names drop the ``/x/`` prefix (``"gymnasium/indoor"``). Raises ``PerceptionError`` naming
    the line of a malformed entry, a duplicate or missing index, or a wrong line count.
    """
    p = Path(path).expanduser()
    if not p.is_file():
        raise PerceptionError(
            f"Places365: categories file {str(p)!r} does not exist; download "
            f"categories_places365.txt from {CATEGORIES_URL} and put it next to the weights"
        )
    names: dict[int, str] = {}
    lines = [ln.strip() for ln in p.read_text(encoding="utf-8").splitlines()]
    for lineno, line in enumerate(lines, 1):
        if not line:
            continue
        m = _CATEGORY_LINE.match(line)
        if m is None:
            raise PerceptionError(
                f"Places365: {p}:{lineno}: malformed line {line!r} "
                "(expected '/<letter>/<name> <index>')"
            )
        idx = int(m.group(2))
        if idx in names:
            raise PerceptionError(f"Places365: {p}:{lineno}: index {idx} appears twice")
        names[idx] = m.group(1)
    if expected is not None and len(names) != expected:
        raise PerceptionError(
            f"Places365: {str(p)!r} lists {len(names)} categories, expected {expected}"
        )
    if sorted(names) != list(range(len(names))):
        raise PerceptionError(f"Places365: {str(p)!r}: indices are not 0..{len(names) - 1}")
    return [names[i] for i in range(len(names))]


def load_mapping(path: str | Path | None = None) -> dict[str, list[str]]:
    """Room type → Places365 names (the packaged YAML unless ``path`` is given)."""
    if path is None:
        text = (
            resources.files("sapnav_bt.perception.hf")
            .joinpath("data/places365_to_indoor.yaml")
            .read_text(encoding="utf-8")
        )
        source = "places365_to_indoor.yaml"
    else:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise PerceptionError(f"Places365: cannot read mapping {str(path)!r}: {exc}") from exc
        source = str(path)
    data = yaml.safe_load(text)
    if not isinstance(data, dict) or not all(
        isinstance(v, list) and all(isinstance(n, str) for n in v) for v in data.values()
    ):
        raise PerceptionError(f"Places365: {source}: expected 'room type: [names]' entries")
    return {" ".join(str(k).lower().split()): list(v) for k, v in data.items()}


def room_type_indices(
    room_types: Sequence[str], categories: Sequence[str], mapping: Mapping[str, Sequence[str]]
) -> list[list[int]]:
    """Category indices per room type; ``PerceptionError`` for unmapped or unmatched types."""
    where = {n: i for i, n in enumerate(categories)}
    out: list[list[int]] = []
    unmatched: list[str] = []
    for rt in room_types:
        if rt not in mapping:
            raise PerceptionError(f"Places365: room type {rt!r} has no entry in the mapping")
        names = list(mapping[rt])
        idx = [where[n] for n in names if n in where]
        absent = [n for n in names if n not in where]
        if not idx:
            unmatched.append(f"{rt} ({', '.join(names) or 'no names'})")
        elif absent:
            log.warning("Places365: %s: categories %s absent, using the others", rt, absent)
        out.append(idx)
    if unmatched:
        raise PerceptionError(
            "Places365: none of the mapped categories exist in the categories file for room "
            f"types: {'; '.join(unmatched)}"
        )
    return out


# -- the encoder ------------------------------------------------------------------------------
class Places365Encoder:
    """A :class:`~sapnav_bt.perception.protocols.SceneEncoder` from a Places365 ResNet."""

    def __init__(self, config: Places365EncoderConfig) -> None:
        self.config = config
        self.device = resolve_device(config.device)
        self.categories = load_categories(config.categories_path, config.expected_categories)
        self.model: Any = load_checkpoint(config.weights_path, config.arch, self.device)
        n_out = int(self.model.fc.out_features)
        if n_out != len(self.categories):
            raise PerceptionError(
                f"Places365: checkpoint has {n_out} classes but {config.categories_path!r} "
                f"lists {len(self.categories)}"
            )
        self.model = self.model.to(self.device).eval()
        self.room_types: tuple[str, ...] = tuple(load_vocabulary().room_types)
        groups = room_type_indices(
            self.room_types, self.categories, load_mapping(config.mapping_path)
        )
        # A (|T|, 365) membership matrix; -inf outside the group makes logsumexp select it.
        sel = torch.full((len(groups), n_out), float("-inf"))
        for t, idx in enumerate(groups):
            sel[t, idx] = 0.0
        self._select = sel.to(self.device)
        self._mean = torch.tensor(IMAGENET_MEAN, device=self.device).view(1, 3, 1, 1)
        self._std = torch.tensor(IMAGENET_STD, device=self.device).view(1, 3, 1, 1)
        log.info("Places365 %s loaded from %s on %s", config.arch, config.weights_path, self.device)

    def preprocess(self, rgb: np.ndarray[Any, Any]) -> torch.Tensor:
        """ImageNet-normalised ``(1, 3, h, w)`` with the short side resized to ``short_side``."""
        x = torch.from_numpy(np.ascontiguousarray(rgb)).to(self.device)
        x = x.permute(2, 0, 1)[None].float() / 255.0
        h, w = int(rgb.shape[0]), int(rgb.shape[1])
        s = self.config.short_side / min(h, w)
        size = (max(1, round(h * s)), max(1, round(w * s)))
        if size != (h, w):
            x = nnf.interpolate(x, size=size, mode="bilinear", align_corners=False, antialias=True)
        return (x - self._mean) / self._std

    @torch.inference_mode()
    def class_logits(self, observation: Observation) -> torch.Tensor:
        """Per-patch 365-way logits ``(rows, cols, 365)``."""
        feats = self.model.features(self.preprocess(observation.rgb))
        loc = self.model.location_logits(feats)  # (1, 365, h, w)
        return nnf.adaptive_avg_pool2d(loc, self.config.grid)[0].permute(1, 2, 0)

    def encode(self, observation: Observation) -> SceneLogits:
        """Per-patch logits over the indoor room types (logsumexp of each type's classes)."""
        try:
            cls = self.class_logits(observation)
        except RuntimeError as exc:
            raise PerceptionError(f"Places365 forward pass failed: {exc}") from exc
        rooms = torch.logsumexp(cls[:, :, None, :] + self._select[None, None], dim=-1)
        return SceneLogits(
            room_types=self.room_types,
            logits=rooms.float().cpu().numpy().astype(np.float32),
        )
