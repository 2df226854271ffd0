"""Tracer steps run before shading: mixtures of materials chosen per lane, patterns and
textures turned into colour multipliers and a perturbed shading normal.

A mixture of materials becomes a material-table row of kind ``kinds.MIXTURE`` holding its
coefficient and the ids of its foreground and background (0 = void). ``choose`` rewrites the
material id of each lane: the foreground with probability coef, else the background (repeated
for mixtures of mixtures), so the mean over paths is Radiance's blend and no material calls
another. As in Radiance, a mixture of materials may not itself be modified.
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, uniform
from daylum.materials import kinds
from daylum.materials.families import MIXTURE, Family
from daylum.modifiers import frames
from daylum.modifiers.base import fail, ray_env
from daylum.modifiers.mixture import MixCoefficient
from daylum.modifiers.texture import perturbed_normal

MAX_NESTING = 32


def mixture_row(builder, mod) -> dict:
    """Material-table row fields of a mixture of materials (adds fore/background rows)."""
    if mod.modifier is not None:
        raise fail(mod, "a mixture of materials cannot have a modifier (inappropriate "
                        f"modifier '{mod.modifier.prim.id}')")
    refs = tuple(getattr(mod, "refs", ()) or ()) + (None, None)
    return {"mixture": (MixCoefficient(mod), builder.add(refs[0]), builder.add(refs[1]))}


def choose(mats, m: np.ndarray, D, H, keys) -> np.ndarray:
    """Material ids (n,) with every mixture replaced by its foreground or background.

    m (n,) material ids at hits H (P, N, t), ray directions D (n, 3), the hits' vertex keys
    (n,) for the per-lane choice (``daylum.core.rng.segment_keys``)."""
    mixtures = getattr(mats, "mixtures", None)
    if not mixtures:
        return m
    m = m.copy()
    for level in range(MAX_NESTING + 1):
        sel = np.flatnonzero(mats.kind[m] == kinds.MIXTURE)
        if len(sel) == 0:
            return m
        if level == MAX_NESTING:
            mod = mats.mods[m[sel[0]]]
            raise fail(mod, f"mixtures nested more than {MAX_NESTING} deep")
        u = uniform(keys[sel], Dim.MIXTURE, level)
        for mid in np.unique(m[sel]):
            j = sel[m[sel] == mid]
            coef, fore, back = mixtures[mid]
            N = H.N[j]
            n = np.where((np.einsum("ij,ij->i", D[j], N) < 0)[:, None], N, -N)
            c = _coef(mats, coef, H.surf[j], H.P[j], D[j], n, H.t[j])
            m[j] = np.where(u[np.searchsorted(sel, j)] < c, fore, back)
    return m


def pattern_and_normal(mats, m, i, H, D, n):
    """Colour multipliers (k, 3) and shading normals (k, 3) at hits i of materials m[i].

    n (k, 3): the geometric normal turned towards the ray. Patterns see that normal (as in
    Radiance, which turns the surface before applying modifiers); textures perturb it."""
    mult = np.ones((len(i), 3))
    out_n = n
    mm = m[i]
    for mid in np.unique(mm):
        chain = mats.chains[mid]
        if not chain:
            continue
        sel = np.flatnonzero(mm == mid)
        j = i[sel]
        col, pert = _evaluate(mats, chain, H.surf[j], H.P[j], D[sel], n[sel], H.t[j])
        mult[sel] = col
        if pert is not None and np.any(pert):
            if out_n is n:
                out_n = n.copy()
            out_n[sel] = perturbed_normal(n[sel], pert, D[sel])
    return mult, out_n


def shadow_mix(mats, m, D, N, from_glow, P, t, coefficients, surf=None):
    """Straight-through transmission (n, 3) of shadow rays at hits whose material may be a
    mixture: coef T(foreground) + (1 - coef) T(background), as Radiance blends them.

    coefficients(mats, m, D, N, from_glow, P=None, t=None): the tracer's pass-through rule."""
    T = np.zeros((len(m), 3))
    mix = mats.kind[m] == kinds.MIXTURE
    t = np.broadcast_to(np.asarray(t, float), (len(m),))
    plain = np.flatnonzero(~mix)
    if len(plain):  # with the hit data, which patterns and function materials need too
        T[plain] = coefficients(mats, m[plain], D[plain], N[plain], from_glow[plain],
                                P[plain], t[plain], None if surf is None else surf[plain])
    j = np.flatnonzero(mix)
    if len(j) == 0:
        return T
    for mid in np.unique(m[j]):
        s = j[m[j] == mid]
        coef, fore, back = mats.mixtures[mid]
        n = np.where((np.einsum("ij,ij->i", D[s], N[s]) < 0)[:, None], N[s], -N[s])
        c = (coef(ray_env(P[s], D[s], n, t[s])) if surf is None else
             _coef(mats, coef, surf[s], P[s], D[s], n, t[s]))[:, None]
        parts = []
        for ref in (fore, back):
            parts.append(shadow_mix(mats, np.full(len(s), ref), D[s], N[s], from_glow[s],
                                    P[s], t[s], coefficients,
                                    None if surf is None else surf[s]))
        T[s] = c * parts[0] + (1 - c) * parts[1]
    return T


def _evaluate(mats, chain, surf, P, D, N, T):
    """chain.evaluate_full at hits, instanced surfaces in their instance's coordinates."""
    groups = frames.split(mats, surf)
    if not groups:
        return chain.evaluate_full(P, D, N, T)
    T = np.broadcast_to(np.asarray(T, float), (len(P),))
    col = np.ones((len(P), 3))
    pert = np.zeros((len(P), 3))
    top = np.ones(len(P), bool)
    for lanes, fr in groups:
        top[lanes] = False
        c, p = chain.evaluate_full(*frames.to_local(fr, P[lanes], D[lanes], N[lanes],
                                                    T[lanes]))
        col[lanes] = c
        pert[lanes] = frames.to_world(fr, p)
    j = np.flatnonzero(top)
    if len(j):
        col[j], pert[j] = chain.evaluate_full(P[j], D[j], N[j], T[j])
    return col, pert


def _coef(mats, coef, surf, P, D, N, T):
    """Mixture coefficient at hits, instanced surfaces in their instance's coordinates."""
    groups = frames.split(mats, surf)
    if not groups:
        return coef(ray_env(P, D, N, T))
    T = np.broadcast_to(np.asarray(T, float), (len(P),))
    out = np.zeros(len(P))
    top = np.ones(len(P), bool)
    for lanes, fr in groups:
        top[lanes] = False
        out[lanes] = coef(ray_env(*frames.to_local(fr, P[lanes], D[lanes], N[lanes],
                                                   T[lanes])))
    j = np.flatnonzero(top)
    if len(j):
        out[j] = coef(ray_env(P[j], D[j], N[j], T[j]))
    return out


def chain_colour(mats, chain, surf, P, D, N, T) -> np.ndarray:
    """Colour multiplier (k, 3) of a pattern chain at hits on surfaces surf (k,), instanced
    surfaces in their instance's coordinates (emitters: next-event and hit emission)."""
    return _evaluate(mats, chain, np.asarray(surf), P, D, N, T)[0]


def material_colours(mats, m, P, D, N, T, surf=None) -> np.ndarray:
    """Pattern colour multipliers (k, 3) of materials m (k,) at hits P, D, N, T (k rows),
    surfaces in instances in their instance's coordinates when surf (k,) is given."""
    mult = np.ones((len(m), 3))
    for mid in np.unique(m):
        chain = mats.chains[mid]
        if chain:
            s = np.flatnonzero(m == mid)
            mult[s] = (chain.evaluate(P[s], D[s], N[s], T[s]) if surf is None else
                       chain_colour(mats, chain, surf[s], P[s], D[s], N[s], T[s]))
    return mult


class _Mixture(Family):
    """A mixture of two materials: one of them chosen per lane before shading (``choose``),
    shadow rays passing by the mixture of their transmissions (``shadow_mix``)."""

    name, kind, event = "mixture", kinds.MIXTURE, MIXTURE

    def compile(self, builder, mod) -> dict:
        return mixture_row(builder, mod)


FAMILY = _Mixture()
