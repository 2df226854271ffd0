"""brighttext, colortext and mixtext: text drawn with a polygon font.

Layout (as Radiance): O is the upper left corner of the text block, R one character to the
right, D one line down. A point's position in the block is found in the (R, D) basis; lines
are the text file's lines (or the words after "." joined by spaces). Character spacing:
uniform (255 font units per cell) without a spacing argument or with 0; a negative spacing
squeezes the glyphs to their own width plus |spacing| x 255 units; a positive one squeezes and
then stretches each run of words so that text after runs of more than 3 spaces keeps its
uniform-cell position (right margins and indentation preserved). With a spacing argument a
character cell is (mean glyph width + 255 |spacing|) units wide.
"""

from __future__ import annotations

import numpy as np

from daylum.cal.font import load_font
from daylum.modifiers.base import fail, file_arg


def _cdiv(a: int, b: int) -> int:
    """C integer division (truncates towards zero)."""
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b > 0) else -q


class FontMetrics:
    """Per glyph extents (Radiance rules: extents include 128) and the mean glyph width."""

    def __init__(self, font):
        self.font = font
        self.ext = {}
        ws, n = 0, 0
        for code, g in font.glyphs.items():
            v = g.vertices.astype(int)
            xs = np.concatenate([v[:, 0], [128]])
            ys = np.concatenate([v[:, 1], [128]])
            e = (int(xs.min()), int(xs.max()), int(ys.min()), int(ys.max()), len(v))
            self.ext[code] = e
            if e[1] - e[0] and e[3] - e[2]:
                ws += e[1] - e[0]
                n += 1
        self.mwidth = ws // n if n else 0

    def has(self, code: int) -> bool:
        return code in self.ext

    def nverts(self, code: int) -> int:
        return self.ext[code][4]

    def inside(self, code: int, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Is (x, y) (font units, floats) inside glyph ``code``: extent, then crossings."""
        out = np.zeros(len(x), bool)
        if code not in self.ext:
            return out
        left, right, bottom, top, nv = self.ext[code]
        xl = np.floor(x)
        yl = np.floor(y)
        ok = (xl >= left) & (xl < right) & (yl >= bottom) & (yl < top)
        if nv < 3 or not ok.any():
            return out
        i = np.flatnonzero(ok)
        px, py = x[i], y[i]
        xc, yc = xl[i] + 0.5, yl[i] + 0.5
        v = self.font.glyphs[code].vertices
        p0 = np.roll(v, 1, axis=0)
        cross = np.zeros(len(i), int)
        for (ax, ay), (bx, by) in zip(p0, v):
            straddle = (ay > yc) != (by > yc)
            ra, rb = ax > xc, bx > xc
            both = straddle & ra & rb
            one = straddle & (ra != rb)
            side = (by > ay) ^ ((ay - py) * (bx - px) > (ax - px) * (by - py))
            cross += both + (one & side)
        out[i] = (cross & 1).astype(bool)
        return out


def uniform_spacing(codes, fm: FontMetrics):
    sp = [0]
    for c in codes:
        sp.append(255 if fm.has(c) else 0)
    return sp, sum(sp)


def squeeze_spacing(codes, fm: FontMetrics, cis: int):
    n = len(codes)
    sp = [0] * (n + 1)
    k = t = 0
    code = None
    while t < n:
        c = codes[t]
        t += 1
        if fm.has(c):
            code = c
            break
        sp[k] = 0
        k += 1
    cis = _cdiv(cis, 2)
    sp[k] = cis
    total = 0
    while code is not None:
        if fm.nverts(code):
            sp[k] += cis - fm.ext[code][0]
            total += sp[k]
            k += 1
            sp[k] = fm.ext[code][1] + cis
        else:
            total += sp[k]
            k += 1
            sp[k] = fm.mwidth
        code = None
        while t < n:
            c = codes[t]
            t += 1
            if fm.has(c):
                code = c
                break
            total += sp[k]
            k += 1
            sp[k] = 0
    sp[k] += cis
    total += sp[k]
    return sp, total


def proportional_spacing(codes, fm: FontMetrics, cis: int, nsi: int = 3):
    sp, _ = squeeze_spacing(codes, fm, cis)
    n = len(codes)
    width = sp[0]
    s = 1
    tp = 0

    def blank(j):
        return j < n and fm.has(codes[j]) and fm.nverts(codes[j]) == 0

    while tp < n:
        length = alen = 0
        nsp = s
        end = tp
        tab = tp
        while end < n:
            tab = end + 1
            alen += sp[nsp]
            nsp += 1
            if fm.has(codes[end]):
                while blank(tab):
                    alen += sp[nsp]
                    nsp += 1
                    tab += 1
                length += tab - end
            if nsi and tab - end > nsi:
                break
            end = tab
        length *= fm.mwidth + cis
        width += length
        length -= alen
        while s < nsp:
            a = _cdiv(length, nsp - s)
            sp[s] += a
            s += 1
            length -= a
        tp = tab
    return sp, width


class TextLayout:
    """The text of a brighttext/colortext/mixtext primitive, laid out once.

    first: index of the font file argument; nfix: number of real arguments before spacing.
    """

    def __init__(self, mod, first: int, nfix: int):
        p = mod.prim
        self.mod = mod
        if len(p.sargs) < first + 2:
            raise fail(mod, f"needs {first + 2} or more string arguments")
        if len(p.rargs) < nfix:
            raise fail(mod, f"needs {nfix} or more real arguments")
        font_path = file_arg(mod, 0)
        self.fm = FontMetrics(load_font(font_path))
        if len(p.sargs) > first + 2:       # the words after the text-file slot form one line
            lines = [" ".join(p.sargs[first + 2:])]
        else:
            path = file_arg(mod, 1)
            try:
                with open(path, encoding="latin-1") as fh:
                    lines = [ln.rstrip("\n")[:511] for ln in fh]
            except OSError as err:
                raise fail(mod, f"cannot read text file {path}: {err.strerror}") from None
        r = np.array(p.rargs, float)
        self.O, R, D = r[0:3], r[3:6], r[6:9]
        DxR = np.cross(D, R)
        right = np.cross(DxR, D)
        d = right @ right
        if d <= 1e-24:
            raise fail(mod, "the right and down vectors are parallel or zero")
        self.right = right * (D @ D) / d
        down = np.cross(R, DxR)
        self.down = down * (R @ R) / (down @ down)
        self.spacing = float(r[nfix]) if len(r) > nfix else None
        isp = int(self.spacing * 255.0) if self.spacing is not None else 0
        self.cell = (self.fm.mwidth + 255.0 * abs(self.spacing)) if self.spacing is not None \
            else 255.0
        self.lines = []
        for line in lines:
            codes = [ord(ch) & 0xFF for ch in line]
            if isp < 0:
                sp, width = squeeze_spacing(codes, self.fm, -isp)
            elif isp > 0:
                sp, width = proportional_spacing(codes, self.fm, isp, 3)
            else:
                sp, width = uniform_spacing(codes, self.fm)
            self.lines.append((codes, np.cumsum(sp), width))

    def inside(self, env: dict) -> np.ndarray:
        """(n,) bool: is the hit point inside a glyph (world ray variables)."""
        P = np.column_stack([env["Px"], env["Py"], env["Pz"]]) - self.O
        x = P @ self.right * self.cell
        y = P @ self.down
        out = np.zeros(len(x), bool)
        ok = (x >= 0) & (y >= 0)
        h = np.where(ok, np.trunc(x), 0).astype(np.int64)
        line = np.where(ok, np.trunc(y), -1).astype(np.int64)
        xf = x - h
        gy = (line + 1 - y) * 255.0
        for li, (codes, cum, width) in enumerate(self.lines):
            sel = np.flatnonzero(ok & (line == li) & (h < width))
            if len(sel) == 0:
                continue
            hh = h[sel]
            reach = np.ones(len(sel), bool)
            for i in range(len(codes) + 1):
                rel = hh - cum[i]
                reach &= rel >= 0
                if i >= len(codes) or not reach.any():
                    break
                cand = reach & (rel < 255)
                if cand.any():
                    j = np.flatnonzero(cand)
                    hit = self.fm.inside(codes[i], rel[j] + xf[sel[j]], gy[sel[j]])
                    out[sel[j[hit]]] = True
        return out


class TextPattern:
    """brighttext (foreground/background brightness) or colortext (two colours)."""

    def __init__(self, mod):
        p = mod.prim
        nfix = 11 if p.type == "brighttext" else 15
        self.layout = TextLayout(mod, first=0, nfix=nfix)
        r = np.array(p.rargs, float)
        if p.type == "brighttext":
            self.fore = np.full(3, r[9])
            self.back = np.full(3, r[10])
        else:
            self.fore = r[9:12]
            self.back = r[12:15]

    def apply(self, env: dict, acc: dict) -> None:
        ins = self.layout.inside(env)
        acc["col"] *= np.where(ins[:, None], self.fore, self.back)
