"""Radiance pictures (.hdr/.pic): the Picture record, reading and atomic writing."""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from daylum.core.version import __version__
from daylum.errors import DataError
from daylum.fileio import atomic_write
from daylum.picture.header import (
    MAGIC,
    STANDARD_PRIMARIES,
    Header,
    Resolution,
    parse_header,
    parse_resolution,
)
from daylum.picture.rgbe import decode_scanlines, encode_scanlines, float_to_rgbe, rgbe_to_float

_RESERVED = ("FORMAT=", "EXPOSURE=", "VIEW=", "PIXASPECT=", "PRIMARIES=", "SOFTWARE=")


@dataclass(frozen=True)
class Picture:
    """A Radiance picture in memory.

    rgb : (h, w, 3) float32, the pixel values as stored in the file (times ``exposure``),
        row 0 at the top, column 0 at the left; XYZE pictures are converted to RGB with
        their primaries.
    header : the parsed information header (every line kept in ``header.lines``).
    resolution : the file's resolution string (orientation of the stored scanlines).
    """

    rgb: np.ndarray
    header: Header
    resolution: Resolution

    @property
    def exposure(self) -> float:
        """Product of the EXPOSURE lines (1.0 if none)."""
        return self.header.exposure

    @property
    def view(self) -> str:
        """The VIEW= options of the header, joined in order ("" if none)."""
        return self.header.view

    @property
    def pixel_aspect(self) -> float:
        """Product of the PIXASPECT lines (pixel height over width; 1.0 if none)."""
        return self.header.pixel_aspect

    @property
    def width(self) -> int:
        return self.rgb.shape[1]

    @property
    def height(self) -> int:
        return self.rgb.shape[0]

    def original(self) -> np.ndarray:
        """(h, w, 3) float32 values before EXPOSURE and COLORCORR (radiance in W/sr/m^2)."""
        corr = np.asarray(self.header.colorcorr, dtype=np.float64) * self.header.exposure
        return (self.rgb / corr).astype(np.float32)


def xyz_to_rgb_matrix(primaries=STANDARD_PRIMARIES) -> np.ndarray:
    """(3, 3) matrix taking CIE XYZ to RGB of the given primaries (white maps to 1, 1, 1)."""
    rx, ry, gx, gy, bx, by, wx, wy = primaries
    cols = np.array([[x / y, 1.0, (1 - x - y) / y] for x, y in ((rx, ry), (gx, gy), (bx, by))]).T
    white = np.array([wx / wy, 1.0, (1 - wx - wy) / wy])
    scale = np.linalg.solve(cols, white)
    return np.linalg.inv(cols * scale)


def _to_standard(pix: np.ndarray, res: Resolution) -> np.ndarray:
    """Reorder (nscan, length, c) file-order pixels to (h, w, c) top-to-bottom, left-to-right."""
    img = pix if res.y_major else pix.transpose(1, 0, 2)
    if not res.y_decreasing:
        img = img[::-1]
    if res.x_decreasing:
        img = img[:, ::-1]
    return np.ascontiguousarray(img)


def decode_picture(data: bytes, file: str = "<picture>") -> Picture:
    """Decode the bytes of a whole Radiance picture."""
    header, off = parse_header(data, file)
    res, off = parse_resolution(data, off, file)
    pix = decode_scanlines(data, off, res.scan_count, res.scan_length, file)
    values = rgbe_to_float(pix)
    if header.format == "xyze":
        m = xyz_to_rgb_matrix(header.primaries).astype(np.float32)
        values = values @ m.T
    return Picture(_to_standard(values, res), header, res)


def picture_bytes(path: str | os.PathLike) -> bytes:
    """The bytes of a picture file; a DataError naming the file if it cannot be read."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as err:
        raise DataError(f"cannot read picture: {err.strerror}", os.fspath(path)) from None


def read_picture(path: str | os.PathLike) -> Picture:
    """Read a Radiance picture (RGBE or XYZE, any orientation, any scanline encoding)."""
    return decode_picture(picture_bytes(path), os.fspath(path))


def _default_software() -> str:

    return f"daylum {__version__}"


def encode_picture(
    rgb: np.ndarray,
    *,
    view: str | None = None,
    exposure: float | None = None,
    pixel_aspect: float | None = None,
    primaries: Iterable[float] | None = None,
    header: Iterable[str] = (),
    software: str | None = None,
) -> bytes:
    """Encode (h, w, 3) RGB values (top row first) as the bytes of a picture.

    header : extra information lines, written first (e.g. the command line). Lines that
        start with FORMAT= or SOFTWARE= are dropped; VIEW/EXPOSURE/PIXASPECT/PRIMARIES
        lines are kept as given (EXPOSURE and PIXASPECT multiply, later VIEW options win).
    view : the view options (e.g. "-vtv -vp 0 0 1 ..."), written as a VIEW= line.
    exposure : written as EXPOSURE= ; the pixel values given must already include it.
    """
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.shape[0] < 1 or rgb.shape[1] < 1:
        raise DataError(f"a picture needs (height, width, 3) values, got shape {rgb.shape}")
    lines = [MAGIC.decode()]
    for line in header:
        line = line.rstrip("\n")
        if "\n" in line:
            raise DataError(f"header line {line!r} contains a newline")
        if line.startswith(("FORMAT=", "SOFTWARE=")):
            continue
        lines.append(line)
    lines.append(f"SOFTWARE= {software if software is not None else _default_software()}")
    if view:
        lines.append(f"VIEW= {view.strip()}")
    if exposure is not None:
        lines.append(f"EXPOSURE={exposure:.6e}")
    if pixel_aspect is not None and pixel_aspect != 1.0:
        lines.append(f"PIXASPECT={pixel_aspect:.6f}")
    if primaries is not None:
        p = tuple(float(v) for v in primaries)
        if len(p) != 8:
            raise DataError("PRIMARIES needs 8 numbers (rx ry gx gy bx by wx wy)")
        lines.append("PRIMARIES= " + " ".join(f"{v:.4f}" for v in p))
    lines.append("FORMAT=32-bit_rle_rgbe")
    res = Resolution(width=rgb.shape[1], height=rgb.shape[0])
    head = ("\n".join(lines) + "\n\n" + res.text() + "\n").encode("latin-1")
    return head + encode_scanlines(float_to_rgbe(rgb))


def write_picture(path: str | os.PathLike, rgb: np.ndarray, **options) -> None:
    """Write (h, w, 3) RGB values (top row first) as a Radiance picture, atomically.

    Options as for :func:`encode_picture` (view, exposure, pixel_aspect, primaries, header,
    software). The file is complete or absent, never half written.
    """
    data = encode_picture(rgb, **options)
    try:
        atomic_write(path, data)
    except OSError as err:
        raise DataError(f"cannot write picture: {err.strerror}", os.fspath(path)) from None
