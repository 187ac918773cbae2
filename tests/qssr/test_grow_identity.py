"""``segmentation._grow`` equals its previous version (boolean-index assignment) exactly.

The rooms feed every QSSR decision and benchmark records are compared record for record, so
the in-place ``np.copyto`` rewrite is checked against the verbatim old loop on random label
maps of several sizes, label counts and iteration counts.
"""

from __future__ import annotations

import cv2
import numpy as np

from sapnav_bt.qssr.segmentation import _CROSS, _grow


def reference_grow(labels: np.ndarray, allowed: np.ndarray, iterations: int) -> np.ndarray:
    """``_grow`` before the speed-up (verbatim)."""
    lab = labels.astype(np.float32)
    for _ in range(iterations):
        empty = (lab <= 0) & allowed
        if not empty.any():
            break
        dil = cv2.dilate(lab, _CROSS)
        lab[empty] = dil[empty]
    return lab.astype(np.int32)


def test_grow_matches_the_reference() -> None:
    rng = np.random.default_rng(0)
    for _ in range(40):
        h, w = (int(v) for v in rng.integers(20, 300, 2))
        allowed = rng.random((h, w)) < rng.uniform(0.5, 1.0)
        lab = np.zeros((h, w), np.int32)
        for _ in range(int(rng.integers(0, 8))):
            r, c = int(rng.integers(0, h)), int(rng.integers(0, w))
            lab[max(r - 8, 0) : r + 8, max(c - 8, 0) : c + 8] = int(rng.integers(1, 30))
        lab[~allowed] = 0
        its = int(rng.integers(1, 12))
        got = _grow(lab, allowed, its)
        assert got.dtype == np.int32
        np.testing.assert_array_equal(got, reference_grow(lab, allowed, its))
