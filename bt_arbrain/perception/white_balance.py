"""Colour constancy from the table: scale each colour channel so the table looks as it did
under the light the colour models were tuned in.

The HSV ranges of concepts.yaml hold under one light. A dimmer, brighter or warmer light
scales the three channels of every surface (to first order, von Kries's diagonal model of
illumination change); the table, the largest surface in view and flat like the faces that
matter, shows by how much. Its reference colour is a calibration of the set-up (measured
once, like the camera pose), kept in concepts.yaml under `white_balance`.
"""
from __future__ import annotations

import numpy as np

#: Table pixels are those this close (m) to the fitted plane; every STRIDE-th pixel is read.
TABLE_BAND = 0.002
STRIDE = 4
#: Fewer sampled table pixels than this and the frame is left as it is.
MIN_TABLE_PIXELS = 200
#: Channel values above this may be clipped; a darkening gain rolls off above it.
HIGHLIGHT_KNEE = 240.0


def table_gains(rgb: np.ndarray, height: np.ndarray, reference: np.ndarray, max_gain: float) -> np.ndarray:
    """Per-channel gains (3,) that bring the table's median colour in `rgb` (uint8 H x W x 3)
    to `reference` (RGB 0-255), each within [1 / max_gain, max_gain]; ones when too little
    table is in view. `height` (m, H x W, NaN where unknown) is above the fitted plane."""
    h = height[::STRIDE, ::STRIDE]
    table = np.abs(np.nan_to_num(h, nan=1.0)) < TABLE_BAND
    if np.count_nonzero(table) < MIN_TABLE_PIXELS:
        return np.ones(3)
    seen = np.median(rgb[::STRIDE, ::STRIDE][table], axis=0).astype(float)
    gains = np.asarray(reference, dtype=float) / np.maximum(seen, 1.0)
    return np.clip(gains, 1.0 / max_gain, max_gain)


def balanced(rgb: np.ndarray, gains: np.ndarray, tolerance: float = 0.02) -> np.ndarray:
    """`rgb` with each channel scaled by `gains`, saturating at 255 (an over-exposed white
    staying white); the same array when every gain is within `tolerance` of 1."""
    if np.all(np.abs(gains - 1.0) <= tolerance):
        return rgb
    v = np.arange(256, dtype=float)[:, None]
    scaled = v * gains[None, :]
    linear = np.clip(np.rint(scaled), 0, 255).astype(np.uint8)
    out = np.empty_like(rgb)
    for c in range(3):
        out[..., c] = linear[rgb[..., c], c]
    if np.all(gains >= 1.0):
        return out
    # A pixel bright in two channels or three (255, or near it once sensor noise is added)
    # is over-exposed: a white board, or the light-blue area at (204, 255, 255) under a
    # strong light. Its bright channels only say "at least this bright", so above
    # HIGHLIGHT_KNEE their darkening rolls off to leave 255 at 255, or a brighter light
    # would turn the white grey and the light blue dark blue. A pixel with one bright
    # channel (a tan brick's red under a strong light) is scaled like everything else:
    # rolling that channel off alone would shift its hue and saturation out of its range.
    overexposed = np.count_nonzero(rgb > HIGHLIGHT_KNEE, axis=2) >= 2
    if np.any(overexposed):
        knee = HIGHLIGHT_KNEE * gains[None, :]
        rolled = knee + (v - HIGHLIGHT_KNEE) / (255.0 - HIGHLIGHT_KNEE) * (255.0 - knee)
        lut = np.where((v > HIGHLIGHT_KNEE) & (gains[None, :] < 1.0), rolled, scaled)
        lut = np.clip(np.rint(lut), 0, 255).astype(np.uint8)
        for c in range(3):
            out[..., c][overexposed] = lut[rgb[..., c][overexposed], c]
    return out
