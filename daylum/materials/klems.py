"""BSDF with LBNL/Klems matrix data (WINDOW XML), as a thin scattering surface.

``mod BSDF id  6+ thick BSDFfile ux uy uz funcfile transform  0  0|3|6|9 rfdif gfdif bfdif
rbdif gbdif bbdif rtdif gtdif btdif``. Local frame: z along the surface normal (the front
side), x = normalize(up x z), y = z x x (up = ux uy uz, expressions in funcfile, with the
transform). Both directions point away from the surface: l towards the light, v towards the
viewer. The value is the entry [patch(l), patch(v)] (row, column of the ScatteringData
text) of the block chosen by the sides: light in front and viewer behind "Transmission
Front", light behind and viewer in front "Transmission Back", both in front "Reflection
Back", both behind "Reflection Front" (Radiance takes the file's front as the side away from
the normal and evaluates with the view direction as the incident one; for transmission the
two swaps cancel). A direction's patch uses theta = acos|z| and its azimuth, reversed (+180
degrees) for v. These are real rtrace's conventions, found with random matrices where every
entry differs (tests/modifiers/test_klems.py).

The extra diffuse arguments add Lambertian front/back reflection and transmission.
Tensor-tree data is refused (``daylum.materials.bsdf``). Scattered directions are drawn by
the matrix column of the view's patch (``klems_sampling``) mixed with cosine sampling. As
in rtrace, shadow rays stop at a thin BSDF (light through it is counted where paths scatter
on it, with next-event estimation there). A BSDF with a thickness is rtrace's proxy for
geometry behind it: shadow rays pass it unaltered and rays reaching its hidden side (the
back for thick > 0, the front for thick < 0) pass straight on; not done: rtrace's offset of
transmitted rays and of the transmitted direct part by the thickness, and camera rays
passing it. aBSDF (``mod aBSDF id 5+ BSDFfile ux uy uz funcfile transform``) splits off
the transmission peak (``daylum.materials.klems_peak``): shadow rays and every other ray
pass straight through with it, the rest scatters.
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot, frame, normalize
from daylum.core.units import RGB_Y_WEIGHTS
from daylum.materials.klems_peak import OFFSETS, in_peak, through
from daylum.materials.klems_sampling import PatchTable
from daylum.modifiers.base import (
    cal_program,
    fail,
    file_arg,
    rargs,
    ray_env,
    to_local,
    transform,
    vector_to_world,
)
from daylum.modifiers.data import guarded

LIGHT_FLIP = 1.0    # azimuth sign of the light direction's patch
VIEW_FLIP = -1.0    # and of the view direction's (reversed)

_CACHE: dict = {}


class KlemsData:
    """Klems blocks {direction: (matrix (rows out, cols in), row basis, column basis)}."""

    def __init__(self, mod, path):
        import xml.etree.ElementTree as ET

        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as err:
            raise fail(mod, f"cannot read BSDF file {path}: {err}") from None

        def tag(el):
            return el.tag.rsplit("}", 1)[-1]

        def child(el, name):
            for c in el:
                if tag(c) == name:
                    return c
            return None

        bases = {}
        for ab in root.iter():
            if tag(ab) != "AngleBasis":
                continue
            name = child(ab, "AngleBasisName").text.strip()
            rings = []
            for blk in ab:
                if tag(blk) != "AngleBasisBlock":
                    continue
                tb = child(blk, "ThetaBounds")
                rings.append((float(child(tb, "LowerTheta").text),
                              float(child(tb, "UpperTheta").text),
                              int(child(blk, "nPhis").text)))
            bases[name] = _Basis(rings)
        self.blocks = {}
        for wd in root.iter():
            if tag(wd) != "WavelengthData":
                continue
            wl = child(wd, "Wavelength")
            if wl is None or (wl.text or "").strip() != "Visible":
                continue
            for blk in wd:
                if tag(blk) != "WavelengthDataBlock":
                    continue
                direction = child(blk, "WavelengthDataDirection").text.strip()
                text = child(blk, "ScatteringData").text or ""
                if "{" in text:
                    raise fail(mod, f"{path}: tensor-tree BSDF data is not supported yet")
                cb = bases.get(child(blk, "ColumnAngleBasis").text.strip())
                rb = bases.get(child(blk, "RowAngleBasis").text.strip())
                if cb is None or rb is None:
                    raise fail(mod, f"{path}: {direction} names an angle basis the file "
                                    "does not define")
                vals = np.array(text.replace(",", " ").split(), float)
                if len(vals) != rb.n * cb.n:
                    raise fail(mod, f"{path}: {direction} has {len(vals)} values, expected "
                                    f"{rb.n} x {cb.n}")
                self.blocks[direction] = (vals.reshape(rb.n, cb.n), rb, cb)
        if not self.blocks:
            raise fail(mod, f"{path}: no Klems 'Visible' scattering data found")


def _load(mod, path) -> KlemsData:
    """KlemsData of a file, read once per file version (path, size, modification time)."""
    import os

    try:
        st = os.stat(path)
        key = (str(path), st.st_size, st.st_mtime_ns)
    except OSError:
        key = (str(path), None, None)
    if key not in _CACHE:
        _CACHE[key] = KlemsData(mod, path)
    return _CACHE[key]


class _Basis:
    def __init__(self, rings):
        self.lo = np.array([r[0] for r in rings])
        self.hi = np.array([r[1] for r in rings])
        self.nphi = np.array([r[2] for r in rings], np.int64)
        self.start = np.concatenate([[0], np.cumsum(self.nphi)[:-1]])
        self.n = int(self.nphi.sum())
        s2 = np.sin(np.radians(self.hi)) ** 2 - np.sin(np.radians(self.lo)) ** 2
        #: projected solid angle of each patch, pi (sin^2 hi - sin^2 lo) / nphi
        self.psa = np.repeat(np.pi * s2 / self.nphi, self.nphi)

    def index(self, v: np.ndarray, flip: float) -> np.ndarray:
        """Patch index (k,) of local directions v (k, 3) on their own hemisphere."""
        theta = np.degrees(np.arccos(np.clip(np.abs(v[:, 2]), 0.0, 1.0)))
        phi = np.degrees(np.arctan2(flip * v[:, 1], flip * v[:, 0])) % 360.0
        ring = np.clip(np.searchsorted(self.hi, theta, side="right"), 0, len(self.hi) - 1)
        npr = self.nphi[ring]
        k = np.floor(phi / 360.0 * npr + 0.5).astype(np.int64) % npr
        return self.start[ring] + k


class KlemsMaterial:
    """One BSDF or aBSDF primitive with Klems data, compiled."""

    type = "BSDF"

    def __init__(self, mod):
        p = mod.prim
        #: aBSDF: the peak of the transmission passes straight on (daylum.materials.klems_peak)
        self.absdf = p.type == "aBSDF"
        off = 0 if self.absdf else 1          # BSDF has the thickness first
        if len(p.sargs) < 5 + off:
            raise fail(mod, f"needs {5 + off} or more string arguments")
        path = file_arg(mod, 0)
        self.data = _load(mod, path)
        self.mod = mod
        self.prog = cal_program(mod, file_arg(mod, 1))
        self.up = [self.prog.evaluator(e) for e in p.sargs[1 + off:4 + off]]
        self.xf = transform(mod, 5 + off)
        self.thick_expr = None if self.absdf else self.prog.evaluator(p.sargs[0])
        bases = [b for _, rb, cb in self.data.blocks.values() for b in (rb, cb)]
        self.minpsa = float(min(b.psa.min() for b in bases))
        self.rargs = rargs(mod)
        r = np.zeros(9)
        r[:len(self.rargs[:9])] = self.rargs[:9]
        self.rf, self.rb, self.td = r[0:3], r[3:6], r[6:9]
        #: light passes through it scattered: sensors sample towards it (lights.table)
        self.scatters_through = bool(any(b.startswith("Transmission") for b in
                                         self.data.blocks) or np.any(self.td > 0))
        self.color = np.ones(3)
        #: shadow_pass is to be multiplied by the material's pattern colour (daylum.trace.shadow)
        self.shadow_patterned = self.absdf     # (a thick BSDF passes them unaltered)

    @staticmethod
    def make_lobes(mats, fms, mm, P, D, Ng, n, col, T, surf):
        """The BSDF of Klems-basis BSDF materials mm at k hits."""
        return KlemsLobes(fms, mm, P, D, Ng, n, col, T)

    def frame(self, P, D, Ng, T):
        """Local axes x, y, z (k, 3) with z = Ng and y along the up vector."""

        loc = to_local(ray_env(P, D, Ng, T), self.xf)
        k = len(D)
        up = np.column_stack([np.broadcast_to(guarded(self.mod, e, loc, self.rargs), (k,))
                              for e in self.up])
        up = vector_to_world(up, self.xf)
        x = normalize(np.cross(up, Ng))
        y = np.cross(Ng, x)
        return x, y, Ng

    def patches(self):
        """Patch-importance sampling table (``klems_sampling.PatchTable``), built once."""
        if getattr(self, "_patches", None) is None:
            self._patches = PatchTable(self)
        return self._patches

    def local(self, v, x, y, z):
        """Directions v (k, 3) in the local frame x, y, z (each (k, 3))."""
        return np.column_stack([dot(v, x), dot(v, y), dot(v, z)])

    def thickness(self, P, D, Ng, T) -> np.ndarray:
        """BSDF thickness (k,) at hits (world units; 0 for aBSDF and below 1e-6)."""
        k = len(D)
        if self.thick_expr is None:
            return np.zeros(k)
        loc = to_local(ray_env(P, D, Ng, T), self.xf)
        th = np.broadcast_to(guarded(self.mod, self.thick_expr, loc, self.rargs), (k,))
        th = th * (1.0 if self.xf is None else self.xf.scale)
        return np.where(np.abs(th) <= 1e-6, 0.0, th)

    def shadow_pass(self, P, D, N, t) -> np.ndarray:
        """Straight-through transmission (k, 3) for shadow rays along D hitting at P (normals
        N, distances t), as rtrace: aBSDF's through part; for BSDF 0 (thin: blocked) or 1 (a
        thickness: the proxy lets them through to the geometry it stands for)."""
        if not self.absdf:
            th = self.thickness(P, D, N, t)
            return np.repeat((th != 0).astype(float)[:, None], 3, axis=1)

        x, y, z = self.frame(P, D, N, t)
        c, _, _ = through(self, self.local(-D, x, y, z))
        return np.repeat(c[:, None], 3, axis=1)

    def reflection_level(self, wl, vl) -> np.ndarray:
        """Lambertian level (k,) of the reflection block used for wl, vl (0 on transmission
        lanes): the block's least value, 0 below 0.01 / pi (rtrace's diffuse part, which
        alone of the reflection takes a pattern's colour)."""
        out = np.zeros(len(wl))
        lf = wl[:, 2] > 0
        vf = vl[:, 2] > 0
        for name, sel in (("Reflection Back", lf & vf), ("Reflection Front", ~lf & ~vf)):
            blk = self.data.blocks.get(name)
            if blk is not None and np.any(sel):
                lo = float(blk[0].min())
                out[sel] = lo if lo > 0.01 / np.pi else 0.0
        return out

    def value(self, wl, vl) -> np.ndarray:
        """BSDF (k,) for local light directions wl and view directions vl (both outward)."""
        out = np.zeros(len(wl))
        lf = wl[:, 2] > 0
        vf = vl[:, 2] > 0
        for name, sel in (("Reflection Back", lf & vf), ("Reflection Front", ~lf & ~vf),
                          ("Transmission Front", lf & ~vf), ("Transmission Back", ~lf & vf)):
            j = np.flatnonzero(sel)
            if len(j) == 0:
                continue
            a, b = wl[j], vl[j]
            if name not in self.data.blocks:
                # one transmission block only: the other by reciprocity (light and view
                # swap roles), as rtrace does; a missing reflection block reflects nothing
                name = _OTHER.get(name)
                if name not in self.data.blocks:
                    continue
                a, b = b, a
            M, rb, cb = self.data.blocks[name]
            out[j] = M[rb.index(a, LIGHT_FLIP), cb.index(b, VIEW_FLIP)]
        return out


_OTHER = {"Transmission Front": "Transmission Back", "Transmission Back": "Transmission Front"}


#: share of scattered samples drawn by patch importance (the rest cosine-weighted, which
#: covers the Lambertian extras) on lanes whose BSDF is tabulated (daylum.materials.klems_sampling)
Q_PATCH = 0.8


class KlemsLobes:
    """BSDF of Klems materials at k hits (interface of ward.Lobes).

    Scattered directions: with probability Q_PATCH drawn by the matrix column of the view's
    patch (``klems_sampling``), else cosine-weighted on the reflected or transmitted side. On
    aBSDF lanes with a through part c (``klems_peak``) a straight-through delta lobe is chosen
    with probability ``pthru``, the value in the peak's patches is the Lambertian level fmin
    and the scattered part is sampled cosine-weighted only."""

    def __init__(self, fms, mm, P, D, Ng, n, col, T):
        k = len(D)
        self.n = n
        self.wo = -D
        self.x = np.zeros((k, 3))
        self.y = np.zeros((k, 3))
        self.z = np.zeros((k, 3))
        self.cd = np.zeros((k, 3))
        self.ctd = np.zeros((k, 3))
        self.cthru = np.zeros((k, 3))
        self.col = col
        self.peak = np.full((k, len(OFFSETS)), -1, np.int64)
        self.fmin = np.zeros(k)
        self.q = np.zeros(k)
        self.hidden = np.zeros(k, bool)
        self.rows = (np.zeros(k, np.int64), np.zeros(k, np.int64))
        self.groups = []
        front = dot(D, Ng) < 0
        for mid in np.unique(mm):
            sel = np.flatnonzero(mm == mid)
            fm = fms[mid]
            self.x[sel], self.y[sel], self.z[sel] = fm.frame(P[sel], D[sel], Ng[sel], T[sel])
            self.cd[sel] = np.where(front[sel, None], fm.rf, fm.rb) * col[sel]
            self.ctd[sel] = fm.td * col[sel]
            vl = self._local(-D[sel], sel)
            if fm.absdf:
                c, self.fmin[sel], self.peak[sel] = through(fm, vl)
                self.cthru[sel] = c[:, None] * col[sel]
            th = fm.thickness(P[sel], D[sel], Ng[sel], T[sel])
            self.hidden[sel] = ((th > 0) & ~front[sel]) | ((th < 0) & front[sel])
            tab = fm.patches()
            if tab.ok:
                rs, rj = tab.rows(vl)
                self.rows[0][sel], self.rows[1][sel] = rs, rj
                use = tab.usable((rs, rj)) & ~np.any(self.cthru[sel] > 0, axis=1)
                self.q[sel] = np.where(use, Q_PATCH, 0.0)
            self.groups.append((sel, fm))
        self.which = np.empty(k, np.int64)
        for g, (sel, _) in enumerate(self.groups):
            self.which[sel] = g
        # a BSDF with a thickness hides its far side: rays hitting it there pass straight on
        self.cthru[self.hidden] = 1.0
        self.q[self.hidden] = 0.0
        lum = self.cthru @ RGB_Y_WEIGHTS
        self.pthru = np.where(lum > 0, np.clip(lum, 0.1, 0.9), 0.0)
        self.pthru[self.hidden] = 1.0
        self.prob = np.full((k, 2), 0.5)
        self.alive = np.ones(k, bool)

    def _local(self, v, L):
        return np.column_stack([dot(v, self.x[L]), dot(v, self.y[L]), dot(v, self.z[L])])

    def eval(self, wi, sel=None):
        L = np.arange(len(self.n)) if sel is None else np.asarray(sel)
        cosi = dot(self.n[L], wi)
        up = cosi > 0
        acos = np.abs(cosi)
        f = np.zeros(len(L))
        lamb = np.zeros(len(L))
        dens = np.zeros(len(L))
        wl = self._local(wi, L)
        vl = self._local(self.wo[L], L)
        q = self.q[L]
        for g, (_, fm) in enumerate(self.groups):
            j = np.flatnonzero(self.which[L] == g)
            if len(j) == 0:
                continue
            f[j] = fm.value(wl[j], vl[j])
            lamb[j] = fm.reflection_level(wl[j], vl[j])
            jp = j[self.pthru[L[j]] > 0]
            if len(jp):
                jj = jp[in_peak(fm, wl[jp], vl[jp], self.peak[L[jp]])]
                f[jj] = self.fmin[L[jj]]
            jq = j[q[j] > 0]
            if len(jq):
                rows = (self.rows[0][L[jq]], self.rows[1][L[jq]])
                dens[jq] = fm.patches().density(rows, wl[jq])
        fd = np.where(up[:, None], self.cd[L], self.ctd[L]) / np.pi
        # a pattern colours the transmission and the reflection's Lambertian level (rtrace)
        refl = ((wl[:, 2] > 0) == (vl[:, 2] > 0))[:, None]
        fm_ = np.where(refl, (f - lamb)[:, None] + lamb[:, None] * self.col[L],
                       f[:, None] * self.col[L])
        fc = (fm_ + fd) * (acos * ~self.hidden[L])[:, None]
        pdf = (1.0 - self.pthru[L]) * ((1.0 - q) * 0.5 / np.pi + q * dens) * acos
        return fc, pdf

    def sample(self, u0, u1, u2):
        t, s = frame(self.n)
        r = np.sqrt(u1)
        phi = 2 * np.pi * u2
        z = np.sqrt(np.maximum(0.0, 1 - u1))
        thru = u0 < self.pthru
        us = (u0 - self.pthru) / np.maximum(1.0 - self.pthru, 1e-300)
        patch = ~thru & (us < self.q)
        uc = (us - self.q) / np.maximum(1.0 - self.q, 1e-300)
        wi = (r * np.cos(phi))[:, None] * t + (r * np.sin(phi))[:, None] * s \
            + np.where(uc < 0.5, z, -z)[:, None] * self.n
        for sel, fm in self.groups:
            j = sel[patch[sel]]
            if len(j):
                rows = (self.rows[0][j], self.rows[1][j])
                wl = fm.patches().sample(rows, us[j] / self.q[j], u1[j], u2[j])
                wi[j] = wl[:, :1] * self.x[j] + wl[:, 1:2] * self.y[j] + wl[:, 2:] * self.z[j]
        wi = np.where(thru[:, None], -self.wo, wi)
        fc, pdf = self.eval(wi)
        weight = fc / np.maximum(pdf, 1e-300)[:, None]
        dw = self.cthru / np.maximum(self.pthru, 1e-300)[:, None]
        weight = np.where(thru[:, None], dw, weight)
        pdf = np.where(thru, 0.0, pdf)
        ok = (thru | (pdf > 0)) & np.all(np.isfinite(weight), axis=1)
        weight = np.where(ok[:, None], weight, 0.0)
        k = len(u0)
        return wi, weight, pdf, np.zeros(k, bool), thru, ok
