"""Tone-mapped 8-bit PNG previews of HDR pictures, and daylum's one PNG writer (Pillow).

The operator (documented in docs/image.md):
1. scale the picture so that its log-average luminance becomes ``key`` (0.18, a mid grey),
   unless an explicit ``exposure`` multiplier is given;
2. compress each pixel by its scaled luminance L: colour / (1 + L) (Reinhard's global
   operator, which keeps hue and never clips highlights harshly);
3. encode with the sRGB transfer curve and round to 8 bits.
"""

from __future__ import annotations

import io
import os

import numpy as np

from daylum.core.units import RGB_Y_WEIGHTS as _LUM
from daylum.errors import DataError
from daylum.fileio import atomic_write


def tonemap(rgb: np.ndarray, *, exposure: float | None = None, key: float = 0.18) -> np.ndarray:
    """Display values of an HDR picture.

    rgb : (h, w, 3) float radiance (any unit; only ratios matter when exposure is None).
    Returns (h, w, 3) uint8 sRGB.
    """
    v = np.nan_to_num(np.asarray(rgb, dtype=np.float64), nan=0.0, posinf=0.0)
    v = np.maximum(v, 0.0)
    lum = v @ _LUM
    if exposure is None:
        pos = lum[lum > 0]
        if pos.size == 0:
            return np.zeros(v.shape, dtype=np.uint8)
        exposure = key / np.exp(np.mean(np.log(pos)))
    v = v * exposure
    lum = lum * exposure
    v = v / (1.0 + lum)[..., None]
    v = np.clip(v, 0.0, 1.0)
    srgb = np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1 / 2.4) - 0.055)
    return np.round(srgb * 255.0).astype(np.uint8)


def encode_png(img: np.ndarray, *, text: dict[str, str] | None = None) -> bytes:
    """PNG bytes (Pillow) of an (h, w, 3) RGB or (h, w, 4) RGBA uint8 picture, top row
    first, with optional tEXt chunks."""
    from PIL import Image, PngImagePlugin

    a = np.ascontiguousarray(np.asarray(img, dtype=np.uint8))
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError(f"expected an (h, w, 3|4) picture, got shape {a.shape}")
    info = PngImagePlugin.PngInfo()
    for key, value in (text or {}).items():
        info.add_text(key, value)
    buf = io.BytesIO()
    Image.fromarray(a, "RGB" if a.shape[2] == 3 else "RGBA").save(buf, "PNG", pnginfo=info)
    return buf.getvalue()


def save_png(path: str | os.PathLike, img: np.ndarray, *,
             text: dict[str, str] | None = None) -> None:
    """Write an (h, w, 3|4) uint8 picture as PNG atomically (never a half file; a new file
    gets the mode the umask allows, daylum.fileio)."""
    try:
        atomic_write(path, encode_png(img, text=text))
    except OSError as err:
        raise DataError(f"cannot write PNG: {err.strerror}", os.fspath(path)) from None


def write_png(path: str | os.PathLike, rgb: np.ndarray, **tonemap_options) -> None:
    """Tone-map (h, w, 3) HDR values and write them as a PNG, atomically."""
    save_png(path, tonemap(rgb, **tonemap_options))
