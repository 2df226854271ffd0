"""03_disk_source: a light ring (disk) seen by coaxial, off-axis, tilted and vertical sensors."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

from tests.support.closed_forms import disk_coaxial, disk_parallel_offset, disk_quadrature, lux

from .common import sensor

L, R, ZC = 200.0, 0.4, 2.5
CENTRE, NORMAL = (0, 0, ZC), (0, 0, -1)


def _sensors():
    sens = []
    for lab, z in (("floor_centre_up", 0.0), ("z1.5_centre_up", 1.5), ("z1_centre_up", 1.0)):
        e = disk_coaxial(R, ZC - z)
        q = disk_quadrature((0, 0, z), (0, 0, 1), CENTRE, NORMAL, 0, R)
        assert abs(q / e - 1) < 1e-9, (q, e)
        sens.append(sensor(lab, (0, 0, z), (0, 0, 1), lux([L * e] * 3),
                           "pi L R^2/(R^2+h^2) (coaxial)"))
    for lab, x, z in (
        ("floor_x0.3_up", 0.3, 0.0),
        ("floor_x1.5_up", 1.5, 0.0),
        ("z2_x0.6_up", 0.6, 2.0),
    ):
        e = disk_parallel_offset(R, ZC - z, x)
        q = disk_quadrature((x, 0, z), (0, 0, 1), CENTRE, NORMAL, 0, R)
        assert abs(q / e - 1) < 1e-9, (q, e)
        sens.append(sensor(lab, (x, 0, z), (0, 0, 1), lux([L * e] * 3),
                           "parallel offset disk closed form pi/2(1-(h2+a2-R2)/sqrt(...))"))
    for lab, p, n in (
        ("tilt30_toward_x", (0, 0, 1), (0.5, 0, 0.8660254037844386)),
        ("aimed_at_centre", (1, 0.5, 1), (-1, -0.5, 1.5)),
        ("vertical_x1.2_-x", (1.2, 0, 1.5), (-1, 0, 0)),
    ):
        e = disk_quadrature(p, n, CENTRE, NORMAL, 0, R)
        sens.append(sensor(lab, p, n, lux([L * e] * 3),
                           "Lambert disk integral, Gauss-Legendre polar"))
    return sens


def make():
    scene = ("void light disk_mat\n0\n0\n3 %g %g %g\n\n" % (L, L, L)
             + "disk_mat ring disk\n0\n0\n8 0 0 %g  0 0 -1  0 %g\n" % (ZC, R))
    return dict(
        name="03_disk_source",
        title="Disk (ring) area source: coaxial, offset and tilted receivers",
        description=f"Light ring (disk) of radius {R} m, radiance {L} W/sr/m2, at z={ZC} "
        "facing down;"
        " free space. Horizontal sensors on and off the axis, tilted and vertical sensors.",
        expected_source="Coaxial: E = pi L R^2/(R^2+h^2); parallel off-axis: E = pi L/2 (1 - "
        "(h^2+a^2-R^2)/sqrt((h^2+a^2+R^2)^2 - 4 a^2 R^2)); tilted: Gauss-Legendre quadrature of "
        "L cos cos / d^2 over the disk (checked against both closed forms to 1e-9).",
        tolerance="2% relative",
        features=["light", "ring", "direct", "area_source"],
        scene=scene,
        sensors=_sensors(),
        rtrace_opts="-ab 0 -dj 1 -ds 0.02 -dt 0 -dc 1 -dr 3 -lr 0 -lw 1e-6",
        repeat=256,
    )
