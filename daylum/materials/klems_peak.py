"""aBSDF peak extraction: the "through" part of a Klems transmission, passed on unscattered.

For a ray arriving along D (local view direction v = -D), the transmission is evaluated at
29 directions around the straight-through one -v: offsets 0, +-0.6, +-1.2, +-1.8, +-2.4
search radii along the local x and y axes and +-0.6, +-1.2, +-1.8 along both diagonals, the
search radius being sqrt of the smallest patch's projected solid angle. Sorted by value
(the same patch met again counts once), a value joins the peak unless its patch
(the smaller projected solid angle of its and the view's patch) is wider than 1.5 times the
smallest, or the peak's running sum of values exceeds 8 x value x count; otherwise it joins
the surround. There is no through part when the brightest value is not a peak, when the
surround covers less than 0.2 of the peak's projected solid angle, or when the peak less the
Lambertian level (the block's least value, taken as 0 below 0.01 / pi) is under 0.05 %. Then

    through transmittance  c = sum over the peak of (f - fmin) * omega

(rtrace also keeps a surround BTDF s = mean over the surround of f, less fmin; see below.)

These are rtrace's rules for aBSDF (Radiance 6, m_bsdf semantics; checked in
tests/modifiers/test_absdf.py). Shadow rays pass with c; every other ray continues straight
on with c (sampled as a delta lobe); the rest of the BSDF scatters, with the peak's patches
left at fmin, so the whole BSDF is counted exactly once. (rtrace, for light sources only,
puts fmin + s into a cone about the through direction instead: a fill-in that adds
s x the cone's projected solid angle to sun light through such windows at -ab >= 1;
sky light, which rtrace does not treat as a source, it counts as daylum does.)
"""

from __future__ import annotations

import numpy as np

#: offsets of the search directions, in search radii (local x, y)
_AX = [(0.0, 0.0)] + [(a * m, b * m) for m in (0.6, 1.2, 1.8, 2.4)
                      for a, b in ((-1, 0), (0, 1), (0, -1), (1, 0))]
_DG = [(a * m, b * m) for m in (0.6, 1.2, 1.8) for a, b in ((-1, 1), (-1, -1), (1, 1), (1, -1))]
OFFSETS = np.array(_AX + _DG)


def _block(fm, vl):
    """Name (k,) of the transmission block for light arriving from the far side of views vl."""
    return np.where(vl[:, 2] > 0, "Transmission Back", "Transmission Front")


def _get(fm, name):
    other = "Transmission Front" if name == "Transmission Back" else "Transmission Back"
    return fm.data.blocks.get(str(name)) or fm.data.blocks.get(other)


def through(fm, vl: np.ndarray):
    """Through part for views vl (k, 3) (local, unit, pointing to the viewer).

    Returns c (k,) through transmittance, fmin (k,) the Lambertian level, peak (k, 29) the
    row-basis patch indices of the light directions that make up the peak (-1: none)."""
    k = len(vl)
    nd = len(OFFSETS)
    c = np.zeros(k)
    fmin = np.zeros(k)
    peak = np.full((k, nd), -1, np.int64)
    names = _block(fm, vl)
    for name in np.unique(names):
        j = np.flatnonzero(names == name)
        blk = _get(fm, name)
        if blk is None:
            continue
        M, rb, cb = blk
        lo = float(M.min())
        lo = lo if lo > 0.01 / np.pi else 0.0      # rtrace ignores a Lambertian level below
        fmin[j] = lo
        c[j], peak[j] = _peak(fm, vl[j], rb, cb, lo)
    return c, fmin, peak


def in_peak(fm, wl, vl, peak) -> np.ndarray:
    """Light directions wl (k, 3) falling in the peak patches ``peak`` (k, 29) of views vl."""
    out = np.zeros(len(wl), bool)
    other = (wl[:, 2] > 0) != (vl[:, 2] > 0)
    names = _block(fm, vl)
    for name in np.unique(names):
        j = np.flatnonzero((names == name) & other)
        blk = _get(fm, name)
        if len(j) == 0 or blk is None:
            continue
        il = blk[1].index(wl[j], 1.0)
        out[j] = np.any(peak[j] == il[:, None], axis=1)
    return out


def _peak(fm, vl, rb, cb, lo):
    k = len(vl)
    minpsa = float(min(rb.psa.min(), cb.psa.min()))
    rad = np.sqrt(minpsa)
    nd = len(OFFSETS)
    t = np.repeat(-vl[:, None, :], nd, axis=1)
    t[:, :, :2] += OFFSETS[None, :, :] * rad
    t /= np.linalg.norm(t, axis=2, keepdims=True)
    tf = t.reshape(-1, 3)
    vr = np.repeat(vl, nd, axis=0)
    f = fm.value(tf, vr).reshape(k, nd)
    il, iv = rb.index(tf, 1.0), cb.index(vr, -1.0)
    om = np.minimum(rb.psa[il], cb.psa[iv]).reshape(k, nd)
    il = il.reshape(k, nd)
    pid = il * cb.n + iv.reshape(k, nd)
    # by value, brightest first; the same patch pair met twice is one sample
    order = np.lexsort((pid, -f), axis=1)
    f = np.take_along_axis(f, order, axis=1)
    om = np.take_along_axis(om, order, axis=1)
    pid = np.take_along_axis(pid, order, axis=1)
    il = np.take_along_axis(il, order, axis=1)
    members = np.full((k, nd), -1, np.int64)
    peak = np.zeros(k)
    tomsum = np.zeros(k)
    vypeak = np.zeros(k)
    ns = np.zeros(k)
    tomsurr = np.zeros(k)
    none = f[:, 0] <= 1e-9
    for i in range(nd):
        valid = np.ones(k, bool) if i == 0 else pid[:, i] != pid[:, i - 1]
        is_surr = (om[:, i] > 1.5 * minpsa) | (vypeak > 8.0 * f[:, i] * ns)
        if i == 0:
            none |= is_surr
        a = valid & ~is_surr
        b = valid & is_surr
        peak += np.where(a, f[:, i] * om[:, i], 0.0)
        tomsum += np.where(a, om[:, i], 0.0)
        vypeak += np.where(a, f[:, i], 0.0)
        ns += a
        members[:, i] = np.where(a, il[:, i], -1)
        tomsurr += np.where(b, om[:, i], 0.0)
    none |= tomsurr < 0.2 * tomsum
    peak = np.maximum(peak - tomsum * lo, 0.0)
    none |= peak < 0.0005
    return np.where(none, 0.0, peak), np.where(none[:, None], -1, members)
