"""Image preparation for VLM prompts: JPEG data URLs, candidate highlight and crop, panoramas.

The paper's AVV shows the model the full image with the candidate marked *and* a crop of it,
so the model judges the object both in context and in detail; room queries show the stitched
snapshot as one wide image so a single prompt covers the whole rotation.  Everything is
downscaled before encoding: VLM servers resize anyway, and smaller uploads are faster.
"""

from __future__ import annotations

import base64

import cv2
import numpy as np
import numpy.typing as npt

from ...core.errors import InputError
from ..answers import Detection

RGBImage = npt.NDArray[np.uint8]

HIGHLIGHT_RGB = (255, 0, 255)
"""Box and outline colour: magenta, rare in indoor scenes, so the mark is unambiguous."""
OUTSIDE_GAIN = 0.6
"""Pixels outside the candidate are darkened by this factor to draw the eye to it."""


def _check_rgb(rgb: npt.NDArray[np.generic], what: str = "rgb") -> RGBImage:
    if not isinstance(rgb, np.ndarray) or rgb.dtype != np.uint8:
        raise InputError("expected a uint8 numpy array", field=what)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.shape[0] == 0 or rgb.shape[1] == 0:
        raise InputError(f"expected shape H×W×3, got {rgb.shape}", field=what)
    return rgb  # type: ignore[return-value]


def downscale(rgb: RGBImage, max_side: int) -> RGBImage:
    """Shrink (never enlarge) so that the longer side is at most ``max_side`` pixels."""
    h, w = rgb.shape[:2]
    side = max(h, w)
    if side <= max_side:
        return rgb
    scale = max_side / side
    size = (max(1, round(w * scale)), max(1, round(h * scale)))
    return np.asarray(cv2.resize(rgb, size, interpolation=cv2.INTER_AREA), dtype=np.uint8)


def encode_image(rgb: RGBImage, max_side: int = 768, quality: int = 85) -> str:
    """An RGB image as a ``data:image/jpeg;base64,…`` URL, downscaled to ``max_side``."""
    img = downscale(_check_rgb(rgb), max_side)
    bgr = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2BGR)
    ok, buf = cv2.imencode(".jpg", bgr, [int(cv2.IMWRITE_JPEG_QUALITY), int(quality)])
    if not ok:
        raise InputError(f"JPEG encoding failed for an image of shape {img.shape}", field="rgb")
    return "data:image/jpeg;base64," + base64.b64encode(buf.tobytes()).decode("ascii")


def _clipped_box(shape: tuple[int, ...], det: Detection) -> tuple[int, int, int, int]:
    h, w = int(shape[0]), int(shape[1])
    x0, y0, x1, y1 = det.box
    cx0, cy0 = min(max(x0, 0), w), min(max(y0, 0), h)
    cx1, cy1 = min(max(x1, 0), w), min(max(y1, 0), h)
    if cx1 <= cx0 or cy1 <= cy0:
        raise InputError(f"box {det.box} lies outside the {w}×{h} image", field="candidate.box")
    return cx0, cy0, cx1, cy1


def highlight_candidate(rgb: RGBImage, detection: Detection) -> RGBImage:
    """A copy of ``rgb`` with the candidate's box and mask outline drawn, the rest darkened.

    The region inside the mask (the box when there is no mask) keeps its pixels; everything
    else is scaled by :data:`OUTSIDE_GAIN`.
    """
    img = _check_rgb(rgb)
    h, w = img.shape[:2]
    x0, y0, x1, y1 = _clipped_box(img.shape, detection)
    if detection.mask is not None:
        if detection.mask.shape != (h, w):
            raise InputError(
                f"mask shape {detection.mask.shape} differs from the image's {(h, w)}",
                field="candidate.mask",
            )
        inside = detection.mask.astype(bool)
    else:
        inside = np.zeros((h, w), dtype=bool)
        inside[y0:y1, x0:x1] = True
    out = (img.astype(np.float32) * OUTSIDE_GAIN).astype(np.uint8)
    out[inside] = img[inside]
    thickness = max(1, round(min(h, w) / 160))
    colour = tuple(int(c) for c in HIGHLIGHT_RGB)
    if detection.mask is not None and inside.any():
        contours, _ = cv2.findContours(
            inside.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE
        )
        cv2.drawContours(out, contours, -1, colour, thickness)
    cv2.rectangle(out, (x0, y0), (x1 - 1, y1 - 1), colour, thickness)
    return out


def crop_candidate(rgb: RGBImage, detection: Detection, pad: float = 0.15) -> RGBImage:
    """The candidate's box grown by ``pad`` × its width / height on each side, clipped."""
    img = _check_rgb(rgb)
    if pad < 0:
        raise InputError(f"must be >= 0, got {pad}", field="pad")
    h, w = img.shape[:2]
    x0, y0, x1, y1 = _clipped_box(img.shape, detection)
    px, py = round((x1 - x0) * pad), round((y1 - y0) * pad)
    x0, y0 = max(0, x0 - px), max(0, y0 - py)
    x1, y1 = min(w, x1 + px), min(h, y1 + py)
    return np.ascontiguousarray(img[y0:y1, x0:x1]).copy()


def stitch_views(images: list[RGBImage], max_side: int = 768) -> RGBImage:
    """Frames side by side at a common height, shrunk so the width stays ≤ ``2 · max_side``.

    Frames of different heights are resized to the smallest height (aspect kept) first.
    """
    if not images:
        raise InputError("no views to stitch", field="views")
    frames = [_check_rgb(im, f"views[{i}]") for i, im in enumerate(images)]
    height = min(f.shape[0] for f in frames)
    same = []
    for f in frames:
        if f.shape[0] != height:
            width = max(1, round(f.shape[1] * height / f.shape[0]))
            f = np.asarray(
                cv2.resize(f, (width, height), interpolation=cv2.INTER_AREA), dtype=np.uint8
            )
        same.append(np.ascontiguousarray(f))
    pano = same[0].copy() if len(same) == 1 else np.asarray(cv2.hconcat(same), dtype=np.uint8)
    limit = 2 * max_side
    if pano.shape[1] > limit:
        scale = limit / pano.shape[1]
        size = (limit, max(1, round(pano.shape[0] * scale)))
        pano = np.asarray(cv2.resize(pano, size, interpolation=cv2.INTER_AREA), dtype=np.uint8)
    return pano
