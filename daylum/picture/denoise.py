"""A denoised copy of a picture for previews (Intel Open Image Denoise through pyoidn).

Only the PNG preview of ``daylum image --png --denoise`` uses it: the HDR picture, and every
figure read from it (glare, falsecolour, reports), stays as traced, unbiased. pyoidn is the
optional ``denoise`` extra (``pip install 'daylum[denoise]'``).
"""

from __future__ import annotations

import numpy as np

from daylum.errors import UsageError


def available() -> None:
    """Raise a UsageError saying how to install pyoidn when it is missing."""
    try:
        import pyoidn  # noqa: F401  # deferred: optional, loaded only for --denoise
    except ImportError:
        raise UsageError("--denoise needs Intel Open Image Denoise: pip install "
                         "'daylum[denoise]' (pyoidn)") from None


def denoise(rgb: np.ndarray) -> np.ndarray:
    """(h, w, 3) float32: the HDR picture rgb (radiance, any scale) denoised by OIDN's
    ray-tracing filter in its HDR mode."""
    available()
    import pyoidn  # deferred: optional, loaded only for --denoise

    img = np.ascontiguousarray(np.maximum(np.nan_to_num(rgb, nan=0.0, posinf=0.0), 0.0),
                               dtype=np.float32)
    return np.asarray(pyoidn.denoise(img, hdr=True, quality="high"), dtype=np.float32)
