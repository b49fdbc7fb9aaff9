"""Image metrics and encodings for the shader test and the report.

Images are compared as the student sees them: linear radiance → ·2^exposure → clamp [0,1] →
sRGB (docs/conventions.md § Images), then NVIDIA FLIP (LDR) mean and 99th percentile, and
PSNR of the tone-mapped images.
"""
from __future__ import annotations

import base64
import io
import math

import numpy as np


def tonemap(linear: np.ndarray, exposure: float = 0.0) -> np.ndarray:
    x = np.clip(np.nan_to_num(linear, nan=0.0, posinf=1.0, neginf=0.0) * 2.0 ** exposure, 0, 1)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055).astype(np.float32)


def psnr(a: np.ndarray, b: np.ndarray) -> float:
    mse = float(np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2))
    return math.inf if mse == 0 else 10 * math.log10(1.0 / mse)


def flip(ref_ldr: np.ndarray, test_ldr: np.ndarray) -> tuple[float, float, np.ndarray]:
    """(mean, 99th percentile, magma heatmap [H,W,3] in [0,1]) of LDR FLIP."""
    import flip_evaluator

    err, mean, _ = flip_evaluator.evaluate(np.ascontiguousarray(ref_ldr, np.float32),
                                           np.ascontiguousarray(test_ldr, np.float32), "LDR",
                                           applyMagma=False)
    err = np.asarray(err, dtype=np.float32)[..., 0]
    heat, _, _ = flip_evaluator.evaluate(np.ascontiguousarray(ref_ldr, np.float32),
                                         np.ascontiguousarray(test_ldr, np.float32), "LDR",
                                         applyMagma=True, computeMeanError=False)
    return float(mean), float(np.percentile(err, 99)), np.asarray(heat, dtype=np.float32)


def png_data_uri(img01: np.ndarray, max_side: int = 384) -> str:
    """An [H,W,3] image in [0,1] as a data:image/png URI (nearest-neighbour downscale)."""
    from PIL import Image

    a = np.clip(np.nan_to_num(np.asarray(img01, dtype=np.float64)), 0, 1)
    if a.ndim == 2:
        a = np.repeat(a[..., None], 3, axis=-1)
    h, w = a.shape[:2]
    step = max(1, math.ceil(max(h, w) / max_side))
    a = a[::step, ::step, :3]
    buf = io.BytesIO()
    Image.fromarray((a * 255 + 0.5).astype(np.uint8)).save(buf, format="PNG", optimize=True)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")
