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
    surround BTDF          s = mean over the surround of f, less fmin (>= 0)

These are rtrace's rules for aBSDF (Radiance 6, m_bsdf semantics; checked in
tests/modifiers/test_absdf.py). Shadow rays pass with c; every other ray continues straight
on with c (sampled as a delta lobe); the rest of the BSDF scatters, with the value in the
peak cone replaced by fmin + s so that the peak is not counted twice.
"""

from __future__ import annotations

import numpy as np

#: offsets of the search directions, in search radii (local x, y)
_AX = [(0.0, 0.0)] + [(a * m, b * m) for m in (0.6, 1.2, 1.8, 2.4)
                      for a, b in ((-1, 0), (0, 1), (0, -1), (1, 0))]
_DG = [(a * m, b * m) for m in (0.6, 1.2, 1.8) for a, b in ((-1, 1), (-1, -1), (1, 1), (1, -1))]
OFFSETS = np.array(_AX + _DG)
#: solid angle of the sun (0.5 degree disc): rtrace's peak cone for a source of that size
SUN_OMEGA = 6.0e-5


def _block(vl):
    """Transmission block name per lane for light arriving from the far side of v."""
    return np.where(vl[:, 2] > 0, "Transmission Back", "Transmission Front")


def through(fm, vl: np.ndarray):
    """Through transmittance (k,), surround BTDF (k,), Lambertian level (k,) for views vl (k, 3).

    vl: local unit view directions (pointing away from the surface towards the viewer)."""
    k = len(vl)
    c = np.zeros(k)
    s = np.zeros(k)
    fmin = np.zeros(k)
    names = _block(vl)
    for name in np.unique(names):
        j = np.flatnonzero(names == name)
        blk = fm.data.blocks.get(str(name)) or fm.data.blocks.get(
            "Transmission Front" if name == "Transmission Back" else "Transmission Back")
        if blk is None:
            continue
        M, rb, cb = blk
        lo = float(M.min())
        lo = lo if lo > 0.01 / np.pi else 0.0      # rtrace ignores a Lambertian level below
        fmin[j] = lo
        c[j], s[j] = _peak(fm, vl[j], rb, cb, lo)
    return c, s, fmin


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
    pid = (il * cb.n + iv).reshape(k, nd)
    # by value, brightest first; the same patch pair met twice is one sample
    order = np.lexsort((pid, -f), axis=1)
    f = np.take_along_axis(f, order, axis=1)
    om = np.take_along_axis(om, order, axis=1)
    pid = np.take_along_axis(pid, order, axis=1)
    peak = np.zeros(k)
    tomsum = np.zeros(k)
    vypeak = np.zeros(k)
    ns = np.zeros(k)
    surr = np.zeros(k)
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
        surr += np.where(b, f[:, i] * om[:, i], 0.0)
        tomsurr += np.where(b, om[:, i], 0.0)
    none |= tomsurr < 0.2 * tomsum
    with np.errstate(divide="ignore", invalid="ignore"):
        surr = np.where(tomsurr > 0, surr / np.where(tomsurr > 0, tomsurr, 1.0), 0.0)
    peak = np.maximum(peak - tomsum * lo, 0.0)
    surr = np.maximum(surr - lo, 0.0)
    none |= peak < 0.0005
    return np.where(none, 0.0, peak), np.where(none, 0.0, surr)


def in_cone(wl, vl, minpsa, omega=SUN_OMEGA):
    """Light directions wl (k, 3) inside the peak cone of views vl (k, 3): (k,) bool."""
    other = (wl[:, 2] > 0) != (vl[:, 2] > 0)
    dx = wl[:, 0] + vl[:, 0]
    dy = wl[:, 1] + vl[:, 1]
    tom = omega * np.abs(wl[:, 2])
    r2 = (2.5 * 4.0 / np.pi) * (tom + minpsa + 2.0 * np.sqrt(tom * minpsa))
    return other & (dx * dx + dy * dy <= r2)
