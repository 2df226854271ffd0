"""spectrum, specfile, specfunc, specdata (specpict: :mod:`daylum.modifiers.specpict`): spectral
patterns as RGB.

A spectrum s(lambda) (nm) is reduced to an RGB multiplier colorimetrically: XYZ by the CIE 1931
2-degree matching functions (colour-science), normalised so that a flat spectrum of 1 gives
Y = 1, then Radiance's RGB primaries with the equal-energy white (so flat 1 -> (1, 1, 1)).
Samples are linear between the given wavelengths and 0 outside them.

``mod spectrum id 0 0 5+ nmA nmB s1 .. sN``; ``mod specfile id 1 file 0 0`` (a 1-D data file
over wavelength, or lines of "wavelength value"); ``mod specfunc id 2+ sfunc funcfile transform
0 2+ nmA nmB A3 ..`` (sfunc of the wavelength, per lane); ``mod specdata id 3+n+ func datafile
funcfile x1 .. xn transform`` (the data's last dimension is the wavelength).

Radiance 6 bins spectra into its own sample bands before converting, so rtrace's colours of a
steep spectrum differ from this exact reduction by a few percent (see docs/modifiers.md).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from daylum.modifiers.base import cal_program, fail, file_arg, rargs, to_local, transform
from daylum.modifiers.data import guarded, load_grid
from daylum.modifiers.specpict import SpecPictPattern
from daylum.textfile import read_text

STEP = 5.0  # nm between the wavelengths a function is evaluated at


@lru_cache(maxsize=1)
def _tables():
    """(wavelengths (k,), weights (k, 3)): RGB = weights.T @ s(wavelengths)."""
    import colour

    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    wl = np.arange(380.0, 781.0, STEP)
    xyz = np.column_stack([np.interp(wl, cmfs.wavelengths, cmfs.values[:, c])
                           for c in range(3)])
    xyz /= xyz[:, 1].sum()
    prim = np.array([[0.640, 0.330], [0.290, 0.600], [0.150, 0.060]])
    P = np.array([[x / y, 1.0, (1 - x - y) / y] for x, y in prim]).T
    scale = np.linalg.solve(P, np.ones(3))       # equal-energy white: X = Y = Z
    to_rgb = np.linalg.inv(P * scale)
    return wl, xyz @ to_rgb.T


def spectrum_to_rgb(wavelengths, values) -> np.ndarray:
    """RGB (3,) of samples (k,) at increasing wavelengths (k,) nm (0 outside their range)."""
    wl, w = _tables()
    s = np.interp(wl, np.asarray(wavelengths, float), np.asarray(values, float),
                  left=0.0, right=0.0)
    return s @ w


def spectra_to_rgb(values: np.ndarray) -> np.ndarray:
    """RGB (n, 3) of spectra (n, k) sampled at the table wavelengths (``_tables()[0]``)."""
    return values @ _tables()[1]


class ConstantSpectrum:
    """spectrum / specfile: one RGB multiplier."""

    def __init__(self, mod):
        p = mod.prim
        if p.type == "spectrum":
            r = rargs(mod)
            if len(r) < 3:
                raise fail(mod, "needs 3 or more real arguments (nmA nmB s1 ..)")
            wl = np.linspace(r[0], r[1], len(r) - 2)
            vals = np.array(r[2:])
        else:
            wl, vals = _read_specfile(mod, file_arg(mod, 0))
        if wl[0] > wl[-1]:
            wl, vals = wl[::-1], vals[::-1]
        self.rgb = spectrum_to_rgb(wl, vals)

    def apply(self, env, acc):
        acc["col"] *= self.rgb


def _read_specfile(mod, path):
    try:
        g = load_grid(mod, path)
        if g.ndim == 1:
            return np.asarray(g.axes[0], float), np.asarray(g.values, float)
    except Exception:  # noqa: BLE001 - not a data file: try wavelength/value pairs
        pass
    try:
        rows = [ln.split()[:2] for ln in read_text(path).splitlines()
                if ln.strip() and not ln.startswith("#")]
        arr = np.array(rows, float)
    except (OSError, ValueError) as err:
        raise fail(mod, f"cannot read spectrum file {path}: {err}") from None
    return arr[:, 0], arr[:, 1]


class FuncSpectrum:
    """specfunc: sfunc(wavelength) per lane, reduced to RGB."""

    def __init__(self, mod):
        p = mod.prim
        r = rargs(mod)
        if len(p.sargs) < 2 or len(r) < 2:
            raise fail(mod, "needs 2+ string arguments and 2+ real arguments (nmA nmB)")
        self.mod = mod
        self.prog = cal_program(mod, file_arg(mod, 0))
        self.func = self.prog.function(p.sargs[0])
        self.xf = transform(mod, 2)
        self.rargs = r
        lo, hi = sorted(r[:2])
        wl = _tables()[0]
        self.k = np.flatnonzero((wl >= lo) & (wl <= hi))

    def apply(self, env, acc):
        loc = to_local(env, self.xf)
        n = len(env["Dx"])
        wl = _tables()[0]
        vals = np.zeros((n, len(wl)))
        for k in self.k:
            vals[:, k] = guarded(self.mod, self.func, loc, self.rargs, np.full(n, wl[k]))
        acc["col"] *= spectra_to_rgb(vals)


class DataSpectrum:
    """specdata: func(datum) with the data's last coordinate the wavelength."""

    def __init__(self, mod):
        p = mod.prim
        if len(p.sargs) < 3:
            raise fail(mod, "needs 3 or more string arguments")
        self.mod = mod
        self.grid = load_grid(mod, file_arg(mod, 0))
        nd = self.grid.ndim - 1
        if len(p.sargs) < 3 + nd:
            raise fail(mod, f"the data file has {nd} coordinate dimensions before the "
                            f"wavelength but {len(p.sargs) - 3} expressions are given")
        self.prog = cal_program(mod, file_arg(mod, 1))
        self.func = self.prog.function(p.sargs[0])
        self.coords = [self.prog.evaluator(x) for x in p.sargs[3:3 + nd]]
        self.xf = transform(mod, 3 + nd)
        self.rargs = rargs(mod)
        ax = self.grid.axes[-1]
        wl = _tables()[0]
        self.k = np.flatnonzero((wl >= min(ax[0], ax[-1])) & (wl <= max(ax[0], ax[-1])))

    def apply(self, env, acc):
        loc = to_local(env, self.xf)
        n = len(env["Dx"])
        x = [np.broadcast_to(guarded(self.mod, ev, loc, self.rargs), (n,)) for ev in
             self.coords]
        wl = _tables()[0]
        vals = np.zeros((n, len(wl)))
        for k in self.k:
            d = self.grid(*x, np.full(n, wl[k]))
            vals[:, k] = guarded(self.mod, self.func, loc, self.rargs, d)
        acc["col"] *= spectra_to_rgb(vals)


def compile_spectral(mod):
    t = mod.prim.type
    if t in ("spectrum", "specfile"):
        return ConstantSpectrum(mod)
    if t == "specfunc":
        return FuncSpectrum(mod)
    if t == "specdata":
        return DataSpectrum(mod)
    if t == "specpict":
        return SpecPictPattern(mod)
    raise fail(mod, "is not a spectral pattern")
