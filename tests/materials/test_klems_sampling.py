"""Patch-importance sampling of Klems BSDFs: unbiased, with pdfs that eval reproduces.

For a fixed view v, the mean sample weight f |cos| / pdf must equal the directional albedo
sum_i f(i, v) omega_i over the light patches of both hemispheres (omega_i projected solid
angles), for peaked and random blocks alike; and eval must give the pdf sample reported.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.materials.klems_xml import N, patch_centres, projected_solid_angles, write_klems


@pytest.fixture(scope="module")
def material(tmp_path_factory):
    import daylum.scene
    from daylum.trace.integrator import Context

    folder = tmp_path_factory.mktemp("ksamp")
    rng = np.random.default_rng(0)
    c = patch_centres()
    ang = np.degrees(np.arccos(np.clip(c @ c.T, -1, 1)))
    write_klems(folder / "s.xml", {
        "Transmission Front": 0.05 + 3 * np.exp(-(ang / 9) ** 2),
        "Transmission Back": rng.uniform(0, 1, (N, N)),
        "Reflection Front": rng.uniform(0, 0.3, (N, N)),
        "Reflection Back": 0.02 + 1.5 * np.exp(-(ang / 5) ** 2)})
    (folder / "s.rad").write_text("void BSDF m 6 0 s.xml 0 1 0 .\n0\n0\n"
                                  "m polygon p 0 0 12 -3 -3 0  3 -3 0  3 3 0  -3 3 0\n")
    ctx = Context(daylum.scene.load(folder / "s.rad"))
    fms = ctx.mats.funcmats
    return fms, next(iter(fms))


@pytest.mark.parametrize("view", [(0.3, 0.2, 0.9), (0.5, -0.4, -0.6), (0.9, 0.1, 0.2)])
def test_patch_sampling_is_unbiased(material, view):
    from daylum.materials.klems import KlemsLobes

    fms, mid = material
    fm = fms[mid]
    rng = np.random.default_rng(1)
    v = np.array(view) / np.linalg.norm(view)
    k = 40000
    D = np.repeat(-v[None], k, axis=0)
    Ng = np.repeat([[0.0, 0.0, 1.0]], k, axis=0)
    n = np.where((D[:, 2] < 0)[:, None], Ng, -Ng)
    lob = KlemsLobes(fms, np.full(k, mid), np.zeros((k, 3)), D, Ng, n, np.ones((k, 3)),
                     np.ones(k))
    assert np.all(lob.q > 0)
    wi, w, pdf, _, _, ok = lob.sample(rng.random(k), rng.random(k), rng.random(k))
    light = np.concatenate([patch_centres(), patch_centres() * [1, 1, -1]])
    psa = np.concatenate([projected_solid_angles()] * 2)
    albedo = float((fm.value(light, np.repeat(v[None], 2 * N, axis=0)) * psa).sum())
    mean, err = w[:, 1].mean(), w[:, 1].std() / np.sqrt(k)
    assert abs(mean - albedo) <= 4 * err + 1e-3 * albedo, (mean, err, albedo)
    assert err < 0.01 * albedo                      # cosine sampling alone: 4-10x that
    fc, p2 = lob.eval(wi)
    assert np.allclose(p2[ok], pdf[ok])
