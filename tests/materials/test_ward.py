"""Normal materials (plastic, metal, trans and the anisotropic types): sampling vs evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.core.sampling import normalize
from daylum.materials.ward import Lobes


def _lobes(n, color, spec, au, av, trans=0.0, tspec=0.0, metal=False, theta=0.6):
    N = np.tile([0.0, 0.0, 1.0], (n, 1))
    wo = np.tile([np.sin(theta), 0.0, np.cos(theta)], (n, 1))
    f = np.full(n, 1.0)
    return Lobes(np.tile(color, (n, 1)), f * spec, f * au, f * av, f * trans, f * tspec,
                 np.full(n, metal), np.tile([1.0, 0.3, 0.0], (n, 1)), N, wo)


@pytest.mark.parametrize("args", [
    dict(color=[0.5, 0.5, 0.5], spec=0.05, au=0.1, av=0.1),
    dict(color=[0.8, 0.6, 0.4], spec=0.9, au=0.2, av=0.2, metal=True),
    dict(color=[0.6, 0.6, 0.6], spec=0.04, au=0.05, av=0.2),
    dict(color=[0.7, 0.7, 0.7], spec=0.03, au=0.15, av=0.15, trans=0.5, tspec=0.6),
])
def test_sampler_matches_evaluated_bsdf(args):
    """The mean sample weight f|cos|/pdf equals the integral of f|cos| over the sphere, which
    is estimated independently with uniform directions: the pdf belongs to the sampler."""
    n = 120_000
    rng = np.random.default_rng(3)
    lob = _lobes(n, **args)
    wi, w, pdf, delta, passthru, ok = lob.sample(*rng.random((3, n)))
    est_sampled = w[~delta & ~passthru].sum(axis=0) / n
    d = normalize(rng.normal(size=(n, 3)))
    fc, _ = lob.eval(d)
    est_uniform = fc.mean(axis=0) * 4 * np.pi
    assert np.allclose(est_sampled, est_uniform, rtol=0.03)
    # energy: nothing reflects or transmits more than arrives
    assert np.all(est_uniform < 1.0)


def test_smooth_plastic_is_a_mirror_plus_diffuse():
    """Zero roughness: the specular part is a delta with Radiance's Fresnel estimate."""
    n = 100_000
    rng = np.random.default_rng(4)
    lob = _lobes(n, color=[0.5, 0.5, 0.5], spec=0.05, au=0.0, av=0.0, theta=0.3)
    wi, w, pdf, delta, passthru, ok = lob.sample(*rng.random((3, n)))
    assert np.any(delta)
    refl = np.array([-np.sin(0.3), 0, np.cos(0.3)])
    assert np.allclose(wi[delta], refl, atol=1e-9)
    fest = np.exp(-5.85 * np.cos(0.3)) - 0.00287989916
    rspec = 0.05 + fest * 0.95
    assert np.allclose(w[delta].sum(axis=0) / n, rspec, rtol=0.03)
    assert np.allclose(w[~delta].sum(axis=0) / n, 0.5 * (1 - rspec), rtol=0.03)
