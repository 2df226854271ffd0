"""Shadow rays that pass through see-through surfaces (glass, smooth trans, void illums,
dielectrics).

As in Radiance, a shadow ray towards a source continues straight through glass and smooth
specular transmitters with their transmission, through invisible surfaces, and through an
illum's alternate material when the source is not a glow (glow never lights the far side of
an illum); a dielectric or interface face refracts it with the face's Fresnel transmission
(no reflected part) and the absorption of the medium it leaves; function materials with a
``shadow_pass(P, D, N, t)`` method (aBSDF's through
part, WGMDfunc's smooth transmission) and BRTDfunc (its straight transmission expressions)
pass it with that transmission; any other surface (thin BSDF, transfunc, transdata as in
rtrace), or any other emitter, blocks it.
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot
from daylum.geometry.hits import continue_origins, offset_origins
from daylum.materials import kinds
from daylum.materials.mist import extinction_mists, next_crossing
from daylum.materials.resolve import material_colours, shadow_mix
from daylum.trace.antimatter import resolve

MAX_LAYERS = 12


def pass_coefficients(mats, m: np.ndarray, D: np.ndarray, N: np.ndarray, from_glow: np.ndarray,
                      P=None, t=None, surf=None):
    """Straight-through transmission (n, 3) of materials m hit along D (0: blocks).

    P, t, surf: hit points (n, 3), distances (n,) and surfaces (n,), needed where a material
    is a mixture."""
    if P is not None and getattr(mats, "mixtures", None) and \
            np.any(mats.kind[m] == kinds.MIXTURE):

        return shadow_mix(mats, m, D, N, from_glow, P, t, pass_coefficients, surf)
    T = np.zeros((len(m), 3))
    k = mats.kind[m]
    # illum: its alternate material, unless the light comes from a glow
    ill = k == kinds.ILLUM
    if np.any(ill):
        m = m.copy()
        alt = mats.alt[m[ill]]
        m[ill] = np.where(from_glow[ill] | (alt < 0), -1, np.maximum(alt, 0))
        blocked = m < 0
        m = np.maximum(m, 0)
        k = np.where(blocked, -1, mats.kind[m])
    for kind, fam in mats.families.items():
        j = np.flatnonzero(k == kind)
        if len(j) == 0:
            continue

        def colours(rows, n, j=j):
            """Pattern colours at the shadow hits j[rows] (ones where the points are not
            given)."""
            if P is None:
                return np.ones((len(rows), 3))
            g = j[rows]
            return material_colours(mats, m[g], P[g], D[g], n, t[g],
                                    None if surf is None else surf[g])

        tj = fam.shadow_pass(mats, m[j], D[j], N[j], None if P is None else P[j],
                             None if t is None else t[j], colours)
        if tj is not None:
            T[j] = tj
    return T


def transmit(geom, mats, org, D, tmax, from_glow, target=None, anti_sub=None,
             anti0=None, exits=False):
    """Transmittance (n, 3) from org along D up to tmax (inf: to a distant source).

    org, D : (n, 3); tmax : (n,); from_glow : (n,) bool, the source is a glow; target : (n,)
    surface index of the sampled source (-1 distant): reaching it ends the ray unblocked;
    anti_sub : antimatter subtraction matrix (``daylum.trace.antimatter``) or None; anti0 :
    (n,) antimatter volume each ray starts in (-1: none).

    A dielectric or interface face refracts the ray (as rtrace's shadow rays: the Fresnel
    transmission of the face and the absorption inside, no reflected part). A refracted ray
    no longer aims at its sampled point: it succeeds if it reaches its target surface anywhere
    (a local source) or leaves the scene (a distant one; the caller checks its direction).
    exits : also return (D2 (n, 3) final directions, P2 (n, 3) and N2 (n, 3) the point and
    normal reached on the target, bent (n,) bool: refracted on the way).

    In mist (``daylum.trace.medium``) a stretch of the ray is attenuated by exp(-ext d) when
    the next mist surface along the ray is left through its back (the stretch lay inside);
    the last stretch before a local source is decided by looking on past the source.
    """
    n = len(org)
    T = np.ones((n, 3))
    live = np.arange(n)
    o = org.copy()
    D = np.array(D, float)
    P2 = np.zeros((n, 3))
    N2 = np.zeros((n, 3))
    bent = np.zeros(n, bool)
    rem = np.asarray(tmax, float).copy()
    fin = np.isfinite(rem)
    if np.any(fin):
        # look a little beyond the sampled point: reaching the source surface itself is success
        rem[fin] = rem[fin] * (1 + 1e-6) + 4 * geom.eps_at(org[fin] + D[fin] * rem[fin, None])
    if target is None:
        target = np.full(n, -1)
    anti = np.full(n, -1) if anti0 is None else np.asarray(anti0).copy()
    mist = bool(getattr(mats, "mists", None))
    pend = np.zeros(n)   # length travelled since the last mist surface
    last = np.zeros(n)   # length of the last stretch, to the source (mist only)
    for _ in range(MAX_LAYERS):
        if len(live) == 0:
            break
        h = geom.intersect(o[live], D[live], tmax=np.maximum(rem[live], 0.0))
        on = h.hit & (h.surf == target[live])
        P2[live[on]] = h.P[on]
        N2[live[on]] = h.N[on]
        # a refracted ray towards a local source must end on it
        lost = bent[live] & (target[live] >= 0) & ~on & ~h.hit
        T[live[lost]] = 0.0
        hit = h.hit & (h.t < rem[live]) & (h.surf != target[live])
        if mist:
            end = live[~hit]
            last[end] = np.where(on[~hit], h.t[~hit], rem[end])
        if not np.any(hit):
            break
        lh = live[hit]
        hh = h.take(hit)
        if mist:
            _mist_stretch(mats, mats.surf_mat[hh.surf], D[lh], hh.N, hh.t, pend, lh, T)
        c, d2, die = _through(geom, mats, hh, D[lh], from_glow[lh], anti_sub, anti, lh)
        bent[lh[die]] = True
        rem[lh[die]] = np.inf
        T[lh] *= c
        go = np.any(c > 0, axis=1)
        nxt = lh[go]
        D[nxt] = d2[go]
        P = h.P[hit][go]
        eps = h.eps[hit][go]
        o[nxt] = offset_origins(P, h.N[hit][go], eps, D[nxt])
        rem[nxt] -= h.t[hit][go]
        live = nxt
    else:
        T[live] = 0.0
    if mist:
        _mist_last(geom, mats, o, D, target, last, pend, T)
    if exits:
        return T, D, P2, N2, bent
    return T


def _through(geom, mats, h, D, from_glow, anti_sub, anti, lanes):
    """What the surfaces hit (h) do to the shadow rays D of lanes: (transmission (k, 3),
    direction after the surface (k, 3), rows refracted by it); anti (n,) is updated with
    the antimatter volume each ray is in."""
    m = mats.surf_mat[h.surf]
    if anti_sub is not None:
        m, ap, anti[lanes] = resolve(geom, mats, anti_sub, m, D, h, anti[lanes])
        m = np.where(ap, 0, m)
    c = pass_coefficients(mats, m, D, h.N, from_glow, h.P, h.t, h.surf)
    d2 = D.copy()
    bent = []
    for kind, fam in _refracting(mats):
        die = np.flatnonzero(mats.kind[m] == kind)
        if len(die):
            c[die], d2[die] = fam.shadow_refract(mats, m[die], D[die], h.N[die], h.t[die])
            bent.append(die)
    return c, d2, np.concatenate(bent) if bent else np.zeros(0, int)


def _refracting(mats) -> list:
    """(kind, family) of the families that refract shadow rays (dielectric, interface)."""
    return [(k, f) for k, f in mats.families.items() if f.refracts]


def _mist_stretch(mats, m, D, N, t, pend, lanes, T) -> None:
    """Shadow-ray stretches ending at the surfaces m (rows ``lanes``): a mist surface left
    through its back closes a stretch inside it (pend + t long), one entered, outside."""
    is_mist = extinction_mists(mats)[m]
    out = is_mist & (dot(D, N) > 0)
    for mid in np.unique(m[out]):
        j = np.flatnonzero(out & (m == mid))
        T[lanes[j]] *= np.exp(-np.outer(pend[lanes[j]] + t[j], mats.mists[int(mid)].ext))
    pend[lanes[is_mist]] = 0.0
    pend[lanes[~is_mist]] += t[~is_mist]


def _mist_last(geom, mats, o, D, target, last, pend, T) -> None:
    """The stretch to a local source: inside a mist if the next mist surface beyond the
    source is left through its back."""
    j = np.flatnonzero((target >= 0) & np.any(T > 0, axis=1) & np.isfinite(last))
    if len(j) == 0:
        return
    mid, leaving = next_crossing(geom, mats, o[j] + D[j] * last[j, None], D[j])
    for k in np.unique(mid[leaving]):
        s = np.flatnonzero(leaving & (mid == k))
        T[j[s]] *= np.exp(-np.outer(pend[j[s]] + last[j[s]], mats.mists[int(k)].ext))


def reach(geom, mats, org, D, target):
    """Follow rays org, D (n, 3) through see-through surfaces to the surface ``target``
    (an index, or an array of indices: any of them).

    Returns (T (n, 3) transmittance on the way, P (n, 3) point reached, N (n, 3) its normal,
    ok (n,) bool: the first opaque surface met is the target).
    """
    n = len(org)
    T = np.ones((n, 3))
    P = np.zeros((n, 3))
    N = np.zeros((n, 3))
    ok = np.zeros(n, bool)
    live = np.arange(n)
    o = org.copy()
    for _ in range(MAX_LAYERS):
        if len(live) == 0:
            break
        h = geom.intersect(o[live], D[live])
        at = h.hit & np.isin(h.surf, target)
        ok[live[at]] = True
        P[live[at]] = h.P[at]
        N[live[at]] = h.N[at]
        other = h.hit & ~at
        if not np.any(other):
            break
        lh = live[other]
        m = mats.surf_mat[h.surf[other]]
        c = pass_coefficients(mats, m, D[lh], h.N[other], np.zeros(len(lh), bool),
                              h.P[other], h.t[other], h.surf[other])
        T[lh] *= c
        go = np.any(c > 0, axis=1)
        o[lh[go]] = offset_origins(h.P[other][go], h.N[other][go], h.eps[other][go], D[lh[go]])
        live = lh[go]
    return T, P, N, ok


def straight_hit(geom, org, D, surf: int):
    """Where the straight lines org, D (n, 3) first meet surface ``surf``, whatever lies
    between: (t (n,) distance, N (n, 3) its normal, ok (n,) bool: met at all)."""

    n = len(org)
    t = np.zeros(n)
    N = np.zeros((n, 3))
    ok = np.zeros(n, bool)
    live = np.arange(n)
    o = np.array(org, float)
    for _ in range(4 * MAX_LAYERS):
        if len(live) == 0:
            break
        h = geom.intersect(o[live], D[live])
        t[live] += np.where(h.hit, h.t, 0.0)
        at = h.hit & (h.surf == surf)
        ok[live[at]] = True
        N[live[at]] = h.N[at]
        on = h.hit & ~at
        lo = live[on]
        o[lo], s = continue_origins(h.P[on], h.N[on], h.eps[on], D[lo])
        t[lo] += s
        live = lo
    return t, N, ok
