"""specpict: a spectral pattern looked up in a hyperspectral Radiance picture.

``mod specpict id  5+ sfunc pictfile funcfile u v transform  0  m A1 ..``. The picture is a
Radiance 6 hyperspectral picture (``FORMAT=Radiance_spectra``, ``NCOMP=n``,
``WAVELENGTH_SPLITS= l0 l1 l2 l3``): every pixel holds n mantissa bytes and one common
exponent byte (value = (mantissa + 0.5) / 256 * 2^(exponent - 128)). Component k is the mean
over the k-th of n equal wavelength bands from l0 down to l3 (the long end first); its
wavelength is the band's centre. At a hit, (u, v) pick the picture point as for colorpict (the
shorter side spans 0..1 from the lower left corner, bilinear between pixel centres), each
component c_k is passed with its wavelength to ``sfunc(c_k, nm)``, and the resulting band
values are reduced to RGB colorimetrically: the band's integral of the CIE 1931 2-degree
matching functions (colour-science), Radiance's primaries with the equal-energy white, so a
flat 1 over 380..780 nm gives (1, 1, 1) as for the other spectral types
(:mod:`daylum.modifiers.spectral`).

Facts checked against rtrace (Radiance 6.0a): it refuses a picture without a
WAVELENGTH_SPLITS line or with more than 24 components ("bad hyperspectral image"); daylum
refuses the first too (with the fix in the message) and accepts any number of components.
Only flat scanlines are read: rtrace -co+ -fac and rcomb -fc write them (no Radiance tool
here writes run-length encoded spectral scanlines, so that form is refused with a message).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from daylum.cal.data import DataGrid
from daylum.errors import DataError
from daylum.modifiers.base import cal_program, fail, file_arg, rargs, to_local, transform
from daylum.modifiers.data import guarded
from daylum.picture import parse_resolution, xyz_to_rgb_matrix
from daylum.picture.picture import picture_bytes

FORMAT = "Radiance_spectra"


@dataclass(frozen=True)
class SpectralPicture:
    """A hyperspectral picture in memory.

    values : (h, w, n) float64, row 0 at the top, component 0 the long-wavelength band.
    splits : (l0, l1, l2, l3) nm from WAVELENGTH_SPLITS (l0 and l3 bound the n bands).
    pixel_aspect : pixel height over width (product of PIXASPECT lines).
    """

    values: np.ndarray
    splits: tuple[float, float, float, float]
    pixel_aspect: float = 1.0

    @property
    def edges(self) -> np.ndarray:
        """(n + 1,) band edges in nm, from l0 to l3."""
        return np.linspace(self.splits[0], self.splits[3], self.values.shape[2] + 1)

    @property
    def wavelengths(self) -> np.ndarray:
        """(n,) band centres in nm (what sfunc receives as its second argument)."""
        e = self.edges
        return 0.5 * (e[:-1] + e[1:])


def decode_spectral_picture(data: bytes, file: str = "<picture>") -> SpectralPicture:
    """Decode the bytes of a hyperspectral picture (flat scanlines, any orientation)."""

    if not data.startswith(b"#?"):
        raise DataError("not a Radiance picture (no '#?RADIANCE' line)", file, 1)
    end = data.find(b"\n\n")
    if end < 0:
        raise DataError("picture header does not end (no blank line)", file)
    ncomp, splits, fmt, aspect = None, None, None, 1.0
    for i, raw in enumerate(data[:end].split(b"\n")[1:], start=2):
        key, sep, value = raw.decode("latin-1").partition("=")
        if not sep:
            continue
        key = key.strip()
        try:
            if key == "NCOMP":
                ncomp = int(value)
            elif key == "WAVELENGTH_SPLITS":
                splits = tuple(float(x) for x in value.split())
                if len(splits) != 4:
                    raise ValueError
            elif key == "FORMAT":
                fmt = value.strip()
            elif key == "PIXASPECT":
                aspect *= float(value)
        except ValueError:
            raise DataError(f"bad {key}= line {raw.decode('latin-1')!r}", file, i) from None
    if fmt != FORMAT or ncomp is None:
        raise DataError(f"not a hyperspectral picture (needs FORMAT={FORMAT} and NCOMP=; "
                        f"got FORMAT={fmt})", file)
    if ncomp < 3:
        raise DataError(f"a hyperspectral picture needs 3 or more components, NCOMP={ncomp}",
                        file)
    if splits is None:
        raise DataError("hyperspectral picture has no WAVELENGTH_SPLITS= line (rtrace refuses "
                        "it too); add e.g. 'WAVELENGTH_SPLITS= 780 588 480 380' to its header",
                        file)
    if abs(splits[0] - splits[3]) < 1e-6:
        raise DataError("WAVELENGTH_SPLITS spans no wavelengths", file)
    res, off = parse_resolution(data, end + 2, file)
    step = ncomp + 1
    size = res.scan_count * res.scan_length * step
    if len(data) - off != size:
        raise DataError(f"hyperspectral picture data has {len(data) - off} bytes, flat "
                        f"{res.width}x{res.height}x{step} needs {size} (only flat spectral "
                        "scanlines are read, as rtrace -co+ -fac and rcomb -fc write them)",
                        file)
    px = np.frombuffer(data, np.uint8, size, off).reshape(res.scan_count, res.scan_length, step)
    ex = px[..., ncomp].astype(np.int64)
    f = np.where(ex > 0, np.ldexp(1.0, ex - 136), 0.0)
    vals = (px[..., :ncomp] + 0.5) * f[..., None]
    img = vals if res.y_major else vals.transpose(1, 0, 2)
    if not res.y_decreasing:
        img = img[::-1]
    if res.x_decreasing:
        img = img[:, ::-1]
    return SpectralPicture(np.ascontiguousarray(img), splits, aspect)


def read_spectral_picture(path: str | os.PathLike) -> SpectralPicture:
    """Read a hyperspectral picture (see the module docstring)."""

    return decode_spectral_picture(picture_bytes(path), os.fspath(path))


def encode_spectral_picture(values: np.ndarray, splits=(780, 588, 480, 380),
                            header=()) -> bytes:
    """Bytes of a flat hyperspectral picture of ``values`` (h, w, n), top row first."""
    v = np.asarray(values, np.float64)
    if v.ndim != 3 or v.shape[2] < 3:
        raise DataError(f"a hyperspectral picture needs (h, w, n >= 3) values, got {v.shape}")
    h, w, n = v.shape
    peak = v.max(axis=2)
    ok = peak > 1e-32
    _, e = np.frexp(np.where(ok, peak, 1.0))
    scale = np.where(ok, np.ldexp(256.0, -e), 0.0)
    mant = np.where(v > 0, np.floor(v * scale[..., None]), 0).astype(np.uint8)
    ex = np.where(ok, e + 128, 0).astype(np.uint8)
    lines = ["#?RADIANCE", *header, f"NCOMP={n}",
             "WAVELENGTH_SPLITS= " + " ".join(f"{s:g}" for s in splits), f"FORMAT={FORMAT}"]
    head = ("\n".join(lines) + f"\n\n-Y {h} +X {w}\n").encode("latin-1")
    return head + np.concatenate([mant, ex[..., None]], axis=2).tobytes()


@lru_cache(maxsize=64)
def band_weights(l0: float, l3: float, n: int) -> np.ndarray:
    """(n, 3) RGB of each band at 1 over its width: RGB = band values (n,) @ weights.

    The CIE 1931 2-degree functions are integrated exactly over each band (trapezoids on a
    0.1 nm grid), normalised so that 1 over 380..780 nm has Y = 1, then taken to Radiance
    RGB with the equal-energy white."""
    import colour


    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    lam = np.arange(360.0, 830.05, 0.1)
    xyz = np.column_stack([np.interp(lam, cmfs.wavelengths, cmfs.values[:, c], left=0.0,
                                     right=0.0) for c in range(3)])
    cum = np.vstack([np.zeros(3), np.cumsum(0.5 * (xyz[1:] + xyz[:-1]) * 0.1, axis=0)])
    ynorm = np.interp(780.0, lam, cum[:, 1]) - np.interp(380.0, lam, cum[:, 1])
    edges = np.linspace(l0, l3, n + 1)
    at = np.column_stack([np.interp(edges, lam, cum[:, c]) for c in range(3)])
    band = np.abs(at[1:] - at[:-1]) / ynorm
    return band @ xyz_to_rgb_matrix().T


_PICTS: dict[str, tuple] = {}


def _picture(mod, path):
    """(SpectralPicture, DataGrid over (v, u) for the interpolation weights), cached."""

    key = str(path)
    if key not in _PICTS:
        try:
            pic = read_spectral_picture(path)
        except DataError as err:
            raise fail(mod, f"picture: {err}") from None
        vals = pic.values[::-1]                      # row 0 = bottom (v = 0)
        h, w = vals.shape[:2]
        pa = pic.pixel_aspect or 1.0
        vs, us = (1.0, w / (pa * h)) if pa * h < w else (h * pa / w, 1.0)
        grid = DataGrid(axes=(np.linspace(0.0, vs, h), np.linspace(0.0, us, w)),
                        even=(True, True), values=np.zeros((h, w)), file=key)
        _PICTS[key] = (pic, grid, np.ascontiguousarray(vals))
    return _PICTS[key]


class SpecPictPattern:
    """specpict, compiled: (n, 3) colour multiplier from the picture at (u, v)."""

    def __init__(self, mod):
        p = mod.prim
        if len(p.sargs) < 5:
            raise fail(mod, "needs 5 or more string arguments (sfunc pictfile funcfile u v)")
        self.mod = mod
        self.pic, self.grid, self.vals = _picture(mod, file_arg(mod, 0))
        self.prog = cal_program(mod, file_arg(mod, 1))
        self.func = self.prog.function(p.sargs[0])
        self.uv = [self.prog.evaluator(x) for x in p.sargs[3:5]]
        self.xf = transform(mod, 5)
        self.rargs = rargs(mod)
        s = self.pic.splits
        self.weights = band_weights(float(s[0]), float(s[3]), self.vals.shape[2])
        self.bands = np.flatnonzero(np.any(self.weights != 0, axis=1))

    def components(self, v: np.ndarray, u: np.ndarray) -> np.ndarray:
        """(n, ncomp) picture components interpolated at lanes (v, u)."""
        iv, a0, a1 = self.grid._coefs(0, v)
        iu, b0, b1 = self.grid._coefs(1, u)
        P = self.vals
        return ((a0 * b0)[:, None] * P[iv, iu] + (a0 * b1)[:, None] * P[iv, iu + 1]
                + (a1 * b0)[:, None] * P[iv + 1, iu] + (a1 * b1)[:, None] * P[iv + 1, iu + 1])

    def values(self, env: dict) -> np.ndarray:
        loc = to_local(env, self.xf)
        n = len(env["Dx"])
        u, v = (np.broadcast_to(np.asarray(guarded(self.mod, ev, loc, self.rargs), float),
                                (n,)) for ev in self.uv)
        comp = self.components(v, u)
        wl = self.pic.wavelengths
        band = np.zeros_like(comp)
        for k in self.bands:
            band[:, k] = guarded(self.mod, self.func, loc, self.rargs, comp[:, k],
                                 np.full(n, wl[k]))
        return band @ self.weights

    def apply(self, env: dict, acc: dict) -> None:
        acc["col"] *= self.values(env)
