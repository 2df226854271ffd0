"""Closed forms and exact quadratures of irradiance, shared by tests and benchmarks.

The expected values of the validation cases (benchmarks/make_validation_cases.py, written
into scenes/validation/) and of the stiff tests (tests/stiff/) come from here, never from a
run of daylum or Radiance. Factors are irradiance per unit radiance (E/L, in sr); a grey
irradiance of E W/m^2 is ``LUX * E`` lux, a coloured one ``lux(rgb)``. Nothing here imports
daylum: the references stay independent of the code they check.
"""

from __future__ import annotations

import math

import numpy as np

LUX = 179.0  # lux per W/m^2 of a grey (equal RGB) irradiance
RGB_WEIGHTS = np.array([0.265, 0.670, 0.065])  # Radiance's luminous efficacy weights


def lux(rgb) -> float:
    """Illuminance (lux) of an RGB irradiance (W/m^2)."""
    return float(179.0 * (RGB_WEIGHTS @ np.asarray(rgb, float)))


def unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


# ------------------------------------------------------------------ exact factors
def polygon_factor(p, n, verts) -> float:
    """E/L (sr) of a uniform Lambertian polygon at point p, normal n.

    Lambert's contour integral  E/L = 1/2 sum_i gamma_i  n . (r_i x r_i+1)/|r_i x r_i+1|,
    after clipping the polygon to the half space in front of the sensor (exact).
    """
    p, n = np.asarray(p, float), unit(n)
    V = [np.asarray(v, float) - p for v in verts]
    clipped = []
    for i in range(len(V)):  # Sutherland-Hodgman against n . x >= 0
        a, b = V[i], V[(i + 1) % len(V)]
        da, db = a @ n, b @ n
        if da >= 0:
            clipped.append(a)
        if (da >= 0) != (db >= 0):
            clipped.append(a + (b - a) * (da / (da - db)))
    if len(clipped) < 3:
        return 0.0
    s = 0.0
    for i in range(len(clipped)):
        a, b = clipped[i], clipped[(i + 1) % len(clipped)]
        c = np.cross(a, b)
        cn = np.linalg.norm(c)
        if cn < 1e-300:
            continue
        g = math.atan2(cn, a @ b)
        s += g * (n @ c) / cn
    return abs(0.5 * s)


def sphere_factor(p, n, centre, r) -> float:
    """E/L of a Lambertian sphere entirely above the tangent plane: pi (r/d)^2 cos."""
    d = np.asarray(centre, float) - np.asarray(p, float)
    dist = np.linalg.norm(d)
    n = np.asarray(n, float) / np.linalg.norm(n)
    return math.pi * (r / dist) ** 2 * (d @ n) / dist


def disk_coaxial(R, h) -> float:
    """E/L of a Lambertian disk of radius R, coaxial, parallel, distance h:
    pi R^2/(R^2+h^2)."""
    return math.pi * R * R / (R * R + h * h)


def disk_parallel_offset(R, h, a) -> float:
    """E/L of a parallel disk (radius R, distance h) seen from a point a off its axis:
    pi/2 (1 - (h^2+a^2-R^2)/sqrt((h^2+a^2+R^2)^2 - 4 a^2 R^2))."""
    root = math.sqrt((h * h + a * a + R * R) ** 2 - 4 * a * a * R * R)
    return math.pi / 2 * (1 - (h * h + a * a - R * R) / root)


def cap_factor(delta, alpha) -> float:
    """E/L of a uniform circular source of half angle delta at angle alpha from the normal,
    entirely in front (alpha + delta <= 90 deg): pi sin^2(delta) cos(alpha)."""
    return math.pi * math.sin(delta) ** 2 * math.cos(alpha)


def furnace_irradiance(rho, L, r, R, p, n) -> float:
    """Closed diffuse sphere (radius R, reflectance rho) with a light sphere (radius r,
    radiance L) at its centre: the sensor irradiance (W/m^2, grey) at point p, normal n.

    Wall irradiance E_w = pi L (r/R)^2 / (1 - rho (1 - (r/R)^2)) (uniform by symmetry; the
    source occludes (r/R)^2 of each wall point's view), wall radiance L_w = rho E_w / pi; at
    distance d from the centre E = pi L_w + (L - L_w) pi (r/d)^2 cos(alpha) with the source
    in front, pi L_w with it behind. A source cut by the sensor's plane has no closed form
    here (ValueError).
    """
    k = (r / R) ** 2
    Ew = math.pi * L * k / (1 - rho * (1 - k))
    Lw = rho * Ew / math.pi
    p, n = np.asarray(p, float), unit(n)
    dvec = -p
    d = np.linalg.norm(dvec)
    ca = (dvec / d) @ n
    sin_src = r / d
    if ca >= sin_src:
        return math.pi * Lw + (L - Lw) * math.pi * (r / d) ** 2 * ca
    if ca > -sin_src:
        raise ValueError("the source sphere straddles the sensor's plane")
    return math.pi * Lw


def furnace_lux(rho, L, r, R, p, n) -> float:
    """furnace_irradiance in lux."""
    return LUX * furnace_irradiance(rho, L, r, R, p, n)


# ------------------------------------------------------------------ Radiance's definitions
def skybright_overcast(Lz, Lg):
    """The CIE overcast sky of gensky -c (skybright.cal type 2): Lz (1+2 Dz)/3 above, blended
    with the ground brightness Lg by weights (Dz+1.01)^10 and (Dz+1.01)^-10."""

    def f(w):
        dz = w[:, 2]
        a, b = (dz + 1.01) ** 10, (dz + 1.01) ** -10
        return (a * Lz * (1 + 2 * dz) / 3 + b * Lg) / (a + b)

    return f


def glass_transmission(tn, n_index=1.52):
    """Radiance glass transmittance as a function of the incidence cosine (thin pane):
    tau = 1/2 sum_pol (1-r)^2 d / (1 - r^2 d^2), d = tn^(1/cos_t) (tn: transmissivity),
    r the Fresnel reflectance of one surface (s and p)."""

    def tau(ci):
        ci = np.clip(ci, 1e-12, 1.0)
        ct = np.sqrt(1 - (1 - ci**2) / n_index**2)
        rs = ((ci - n_index * ct) / (ci + n_index * ct)) ** 2
        rp = ((1 / ci - n_index / ct) / (1 / ci + n_index / ct)) ** 2
        d = tn ** (1 / ct)
        return 0.5 * (
            (1 - rs) ** 2 * d / (1 - rs**2 * d**2) + (1 - rp) ** 2 * d / (1 - rp**2 * d**2)
        )

    return tau


# ------------------------------------------------------------------ exact quadratures
def gauss_legendre(k, a, b):
    """k Gauss-Legendre nodes and weights on [a, b]."""
    x, w = np.polynomial.legendre.leggauss(k)
    return (a + b) / 2 + (b - a) / 2 * x, w * (b - a) / 2


def rect_quadrature(p, n, origin, eu, ev, radiance, k=96, transmit=None) -> float:
    """E = integral over the parallelogram origin + s eu + t ev of L(w) cos_s cos_e / r^2 dA.

    radiance(w) gives the radiance (m,) seen along the unit directions w (m, 3) from p;
    transmit(cos_e) an optional factor of the incidence cosine on the parallelogram.
    Gauss-Legendre k x k (spectrally accurate: the integrand is smooth on the rectangle).
    """
    p, n = np.asarray(p, float), unit(n)
    eu, ev = np.asarray(eu, float), np.asarray(ev, float)
    s, ws = gauss_legendre(k, 0, 1)
    S, T = np.meshgrid(s, s, indexing="ij")
    Wt = np.outer(ws, ws).ravel()
    X = np.asarray(origin, float) + S.ravel()[:, None] * eu + T.ravel()[:, None] * ev
    area_n = np.cross(eu, ev)
    area = np.linalg.norm(area_n)
    ne = area_n / area
    R = X - p
    r = np.linalg.norm(R, axis=1)
    w = R / r[:, None]
    cs = w @ n
    ce = np.abs(w @ ne)
    if np.any(cs < -1e-12):
        raise ValueError("rectangle not entirely in front of the sensor")
    f = radiance(w) * cs * ce / r**2
    if transmit is not None:
        f = f * transmit(ce)
    return float(np.sum(Wt * f) * area)


def hemisphere_quadrature(n, radiance, k=400) -> float:
    """E = integral over the sensor's hemisphere of L(w) cos dw, in the sensor's own frame
    (Gauss-Legendre in the cosine, k nodes; 2k midpoints in azimuth)."""
    n = unit(n)
    a = unit(np.cross(n, [1.0, 0, 0]) if abs(n[0]) < 0.9 else np.cross(n, [0, 1.0, 0]))
    b = np.cross(n, a)
    mu, wm = gauss_legendre(k, 0, 1)
    ph = (np.arange(2 * k) + 0.5) * (2 * np.pi / (2 * k))
    M, P = np.meshgrid(mu, ph, indexing="ij")
    st = np.sqrt(1 - M**2)
    w = (st * np.cos(P))[..., None] * a + (st * np.sin(P))[..., None] * b + M[..., None] * n
    f = radiance(w.reshape(-1, 3)).reshape(M.shape) * M
    return float(np.sum(wm[:, None] * f) * (2 * np.pi / (2 * k)))


def disk_quadrature(p, n, centre, normal, r0, r1, k=160) -> float:
    """E/L of a Lambertian ring (radii r0..r1) at p, normal n (polar Gauss-Legendre)."""
    p, n = np.asarray(p, float), unit(n)
    c, m = np.asarray(centre, float), unit(normal)
    a = unit(np.cross(m, [1.0, 0, 0]) if abs(m[0]) < 0.9 else np.cross(m, [0, 1.0, 0]))
    b = np.cross(m, a)
    rr, wr = gauss_legendre(k, r0, r1)
    ph, wp = gauss_legendre(2 * k, 0, 2 * np.pi)
    Rr, Ph = np.meshgrid(rr, ph, indexing="ij")
    X = c + (Rr * np.cos(Ph))[..., None] * a + (Rr * np.sin(Ph))[..., None] * b
    D = X - p
    d = np.linalg.norm(D, axis=-1)
    w = D / d[..., None]
    cs, ce = w @ n, -(w @ m)
    if np.any(cs < -1e-12) or np.any(ce < -1e-12):
        raise ValueError("disk not entirely in front")
    f = cs * ce / d**2 * Rr
    return float(np.sum(np.outer(wr, wp) * f))
