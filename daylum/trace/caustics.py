"""Light sources that sensors see through dielectrics in ways light sampling cannot follow.

Shadow rays are refracted by dielectric faces (``daylum.trace.shadow``), as rtrace's are. Two
cases leave part of a source's light to scattered paths alone, which find a small source only
by chance, so the value comes out low and the standard error does not show it:

- a curved dielectric face, or a flat one with no parallel face of a dielectric opposite it
  (a lens, a ball, a wedge): it deviates or focuses the light (a caustic) and a refracted shadow
  ray aimed at the source misses it (rtrace: the same, the light is lost);
- a local source behind a thick parallel slab: the slab makes it look nearer (by L (1 - 1/n)
  for a path L inside), so it covers a larger solid angle than the one sampled (rtrace: the
  same solid angle as without the slab). The part left out is about (d / (d - L(1 - 1/n)))^2 - 1.

``unsampled_light(ctx, sensors)`` probes a straight line from every sensor to every sun and
to the centre of every local source and names the sensors concerned. Behind a deviating face
the lost light can be anything up to the source's direct light without the dielectric; that
bound (lux) comes with the warnings, and ``daylum grid`` adds it to the sensors' standard
errors as a uniform uncertainty (bound / sqrt(12)), so their error bars stay honest.
"""

from __future__ import annotations

import numpy as np

from daylum.core.units import RGB_Y_WEIGHTS
from daylum.geometry.hits import continue_origins
from daylum.lights.local import local_emission
from daylum.materials import kinds
from daylum.trace.integrator import Context
from daylum.trace.shadow import MAX_LAYERS, pass_coefficients

#: a local source's share left out (estimate) above which the sensors are named
SHARE = 0.005
#: normals within this of antiparallel make a face pair parallel
PARALLEL = 1e-9


def deviating_faces(geom, mats) -> dict[int, str]:
    """Dielectric surfaces that deviate light: surface index -> 'curved' or 'not parallel'."""
    tris = {}
    out = {}
    for gs, m in zip(geom.surfaces, mats.surf_mat):
        if mats.kind[m] != kinds.DIELECTRIC:
            continue
        if gs.kind in ("polygon", "mesh"):
            tris[gs.index] = np.asarray(gs.tri_normals, float).reshape(-1, 3)
        else:
            out[gs.index] = "curved"
    if not tris:
        return out
    alln = np.concatenate(list(tris.values()))
    owner = np.concatenate([np.full(len(v), k) for k, v in tris.items()])
    for k, nrm in tris.items():
        c = np.abs(nrm @ alln.T)  # (own faces, all faces)
        c[:, owner == k] = np.where(
            np.einsum("ij,kj->ik", nrm, alln[owner == k]) < -1 + PARALLEL, 1.0, 0.0)
        if not np.all(np.any(c > 1 - PARALLEL, axis=1)):
            out[k] = "not parallel"
    return out


def _centre(gs) -> np.ndarray:
    shape = gs.shape
    if getattr(shape, "triangles", None) is not None:
        t = np.asarray(shape.triangles, float)
        a = np.asarray(shape.tri_areas, float)
        return (t.mean(axis=1) * a[:, None]).sum(axis=0) / max(a.sum(), 1e-300)
    if getattr(shape, "centre", None) is not None:
        return np.asarray(shape.centre, float)
    return 0.5 * (np.asarray(shape.p0, float) + np.asarray(shape.p1, float))


def _probe(ctx, org, D, tmax, faces, target=-1):
    """Follow straight lines through see-through surfaces and dielectrics.

    Reaching the surface ``target`` ends a line. Returns (first deviating dielectric surface
    met (n,) or -1, length inside dielectrics (n,),
    index of the last dielectric met (n,), reached (n,) bool: nothing opaque on the way)."""
    geom, mats = ctx.geom, ctx.mats
    n = len(org)
    dev = np.full(n, -1)
    inside = np.zeros(n)
    index = np.ones(n)
    state = np.zeros(n, bool)
    ok = np.ones(n, bool)
    live = np.arange(n)
    o = org.copy()
    rem = tmax.copy()
    for _ in range(4 * MAX_LAYERS):
        if len(live) == 0:
            break
        h = geom.intersect(o[live], D[live], tmax=rem[live])
        hit = h.hit & (h.t < rem[live]) & (h.surf != target)
        lh = live[hit]
        if len(lh) == 0:
            break
        m = mats.surf_mat[h.surf[hit]]
        die = mats.kind[m] == kinds.DIELECTRIC
        inside[lh] += np.where(state[lh], h.t[hit], 0.0)
        dl = lh[die]
        state[dl] = ~state[dl]
        index[dl] = mats.index[m[die]]
        sd = h.surf[hit][die]
        bad = np.array([int(x) in faces for x in sd], bool)
        first = dl[bad & (dev[dl] < 0)]
        dev[first] = sd[bad & (dev[dl] < 0)]
        c = pass_coefficients(mats, m, D[lh], h.N[hit], np.zeros(len(lh), bool), h.P[hit],
                              h.t[hit], h.surf[hit])
        go = die | np.any(c > 0, axis=1)
        ok[lh[~go]] = False
        nxt = lh[go]
        o[nxt], s = continue_origins(h.P[hit][go], h.N[hit][go], h.eps[hit][go], D[nxt])
        rem[nxt] -= h.t[hit][go] + s
        live = nxt
    return dev, inside, index, ok


def unsampled_light(ctx, sensors):
    """Warnings naming the sensors (n, 6) that see a sun or a local source through a deviating
    dielectric, or a local source through a slab thick enough to leave more than SHARE of its
    light to scattered paths (see the module docstring), and per sensor (n,) the direct
    illuminance (lux) the deviating faces may hide: (list of str, (n,) float)."""
    geom, mats, lights = ctx.geom, ctx.mats, ctx.lights
    bound = np.zeros(len(sensors))
    if not np.any(mats.kind == kinds.DIELECTRIC):
        return [], bound
    faces = deviating_faces(geom, mats)
    P = np.asarray(sensors, float)[:, :3]
    N = np.asarray(sensors, float)[:, 3:6]
    N = N / np.linalg.norm(N, axis=1, keepdims=True)
    eps = geom.eps_at(P)
    probes = []  # (name, D (n, 3), dist (n,), local, target surface, source)
    ds = lights.distant
    for s in getattr(lights, "suns", ()):
        sf = mats.distant_surfaces[int(s)]
        probes.append((f"source '{sf.prim.id}'", np.broadcast_to(ds.dirs[s], P.shape).copy(),
                       np.full(len(P), np.inf), False, -1, int(s)))
    for src in lights.local:
        gs = geom.surfaces[src.surf]
        v = _centre(gs) - P
        d = np.linalg.norm(v, axis=1)
        probes.append((f"{gs.kind} '{gs.id}'", v / np.maximum(d, 1e-300)[:, None], d, True,
                       src.surf, src))
    out = []
    for name, D, dist, local, target, src in probes:
        face = np.einsum("ij,ij->i", D, N) > 0
        org = P + eps[:, None] * N
        dev, inside, index, ok = _probe(ctx, org, D, dist * (1 - 1e-6), faces, target)
        ok &= face
        if np.any(ok & (dev >= 0)):
            sel = np.flatnonzero(ok & (dev >= 0))
            bound[sel] += _direct_lux(ctx, src, P[sel], N[sel], D[sel], local)
        for k in np.unique(dev[ok & (dev >= 0)]):
            sel = np.flatnonzero(ok & (dev == k))
            gs = geom.surfaces[int(k)]
            p = gs.surface.prim
            out.append(f"{p.file}:{p.line}: {_names(sel, len(P))} see {name} through "
                       f"dielectric '{p.id}' ({faces[int(k)]}): the light it deviates or "
                       "focuses reaches them only by scattered paths, found by chance: their "
                       "values may be low by up to that source's direct light, which their "
                       "standard errors include (rtrace loses this light)")
        if local:
            with np.errstate(divide="ignore", invalid="ignore"):
                near = np.maximum(dist - inside * (1 - 1 / index), 1e-9)
                share = (dist / near) ** 2 - 1
            sel = np.flatnonzero(ok & (dev < 0) & (inside > 0) & (share > SHARE))
            if len(sel):
                out.append(f"{_names(sel, len(P))} see {name} through dielectric slabs that "
                           f"make it look nearer: up to {100 * share[sel].max():.1f} % of its "
                           "light there reaches them only by scattered paths, found by chance "
                           "(rtrace leaves it out)")
    return out, bound


def _direct_lux(ctx, src, P, N, D, local, k=64):
    """Direct illuminance (m,) lux of one source at points P (m, 3) with normals N, nothing in
    the way: a sun (src its index) by its axis D, a local source by k samples per point."""
    lum = 179.0 * RGB_Y_WEIGHTS
    if not local:
        ds = ctx.lights.distant
        Le = ds.emission(D, P, np.full(len(P), src))
        return (Le @ lum) * ds.omega[src] * np.maximum(np.einsum("ij,ij->i", D, N), 0.0)
    x = np.repeat(P, k, axis=0)
    n = np.repeat(N, k, axis=0)
    j = (np.arange(len(x)) % k + 0.5) / k
    u1 = j
    u2 = (j * 7.0 + 0.37) % 1.0
    u3 = (j * 13.0 + 0.61) % 1.0
    wi, dist, pdf, y, ny = src.sample(x, u1, u2, u3)
    Le = local_emission(ctx.mats, src, wi, dist, y, ny)
    cos = np.maximum(np.einsum("ij,ij->i", wi, n), 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.where(pdf > 0, (Le @ lum) * cos / np.where(pdf > 0, pdf, 1.0), 0.0)
    return e.reshape(-1, k).mean(axis=1)


def _names(sel, n) -> str:
    """'sensors 1, 4, 9 (of 20)': 1-based sensor numbers, at most ten listed."""
    shown = ", ".join(str(i + 1) for i in sel[:10])
    more = f" and {len(sel) - 10} more" if len(sel) > 10 else ""
    word = "sensor" if len(sel) == 1 else "sensors"
    return f"{word} {shown}{more} (of {n})"


def sampling_warnings(scene, sensors):
    """``unsampled_light`` for a scene (its context built only when it has dielectrics)."""
    def has(sc, seen):
        if id(sc) in seen:
            return False
        seen.add(id(sc))
        return any(m.prim.type in ("dielectric", "interface") for m in sc.modifiers) or \
            any(has(i.scene, seen) for i in sc.instances)

    if not has(scene, set()):
        return [], np.zeros(len(sensors))

    return unsampled_light(Context(scene), sensors)
