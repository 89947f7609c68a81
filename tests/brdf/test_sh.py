"""Real SH: orthonormality by quadrature, explicit low orders, index helpers, reduced form,
and the band limit a cos^s lobe needs."""
import math

import numpy as np
import pytest

from glshade.brdf import sh


def test_orthonormal_by_quadrature():
    L = 12
    dirs, w = sh.sphere_quadrature(L + 2, 2 * L + 4)      # exact for degree <= 2L + 3
    Y = sh.sh_eval(dirs, L)
    gram = (Y * w[:, None]).T @ Y
    assert np.max(np.abs(gram - np.eye((L + 1) ** 2))) < 1e-12


def test_explicit_low_orders():
    rng = np.random.default_rng(3)
    d = rng.standard_normal((50, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    x, y, z = d.T
    Y = sh.sh_eval(d, 2)
    c1 = math.sqrt(3 / (4 * math.pi))
    np.testing.assert_allclose(Y[:, 0], 0.5 / math.sqrt(math.pi), rtol=1e-14)
    np.testing.assert_allclose(Y[:, 1:4], c1 * np.stack([y, z, x], 1), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(Y[:, 6], math.sqrt(5 / (16 * math.pi)) * (3 * z * z - 1),
                               atol=1e-14)
    np.testing.assert_allclose(Y[:, 8], math.sqrt(15 / (16 * math.pi)) * (x * x - y * y),
                               atol=1e-14)
    np.testing.assert_allclose(Y[:, 4], math.sqrt(15 / (4 * math.pi)) * x * y, atol=1e-14)


def test_zonal_matches_m0_columns():
    z = np.linspace(-1, 1, 101)
    d = np.stack([np.sqrt(1 - z * z), 0 * z, z], 1)
    Y = sh.sh_eval(d, 10)
    np.testing.assert_allclose(sh.zonal_eval(z, 10), Y[:, [l * (l + 1) for l in range(11)]],
                               atol=1e-13)


def test_index_helpers():
    L = 9
    k = np.arange((L + 1) ** 2)
    l, m = sh.sh_lm(k)
    assert np.array_equal(sh.sh_index(l, m), k)
    assert sh.sh_lm(sh.sh_index(5, -3)) == (5, -3)
    assert sh.n_coeffs(8) == 81
    with pytest.raises(ValueError):
        sh.sh_index(2, 3)


def test_isotropic_layout_round_trip():
    L = 5
    rng = np.random.default_rng(0)
    packed = rng.standard_normal(sh.iso_size(L))
    full = sh.iso_to_full(packed, L)
    assert np.array_equal(sh.full_to_iso(full, L), packed)
    assert sh.iso_size(16) == sum((17 - m) ** 2 for m in range(17))
    # only same-m entries, and the -m block equals the +m block
    l, m = sh.sh_lm(np.arange((L + 1) ** 2))
    assert np.all(full[m[:, None] != m[None, :]] == 0.0)
    b2 = sh.iso_block(packed, L, 2)
    i = sh.sh_index(np.arange(2, L + 1), 2)
    j = sh.sh_index(np.arange(2, L + 1), -2)
    assert np.array_equal(full[np.ix_(i, i)], b2) and np.array_equal(full[np.ix_(j, j)], b2)


def test_isotropic_kernel_is_rotation_invariant():
    """A kernel from the reduced form depends on phi_i - phi_o only."""
    L = 4
    packed = np.random.default_rng(1).standard_normal(sh.iso_size(L))
    C = sh.iso_to_full(packed, L)
    rng = np.random.default_rng(2)
    a, b = rng.standard_normal((2, 20, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    t = 0.7
    R = np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])
    k1 = np.einsum("nj,jk,nk->n", sh.sh_eval(a, L), C, sh.sh_eval(b, L))
    k2 = np.einsum("nj,jk,nk->n", sh.sh_eval(a @ R.T, L), C, sh.sh_eval(b @ R.T, L))
    np.testing.assert_allclose(k1, k2, atol=1e-12)


def _lobe_error(s, L):
    """max |f - f_L| / max f for f(mu) = max(mu, 0)^s projected on zonal SH up to L."""
    z, w = sh.gauss_legendre(400, 0.0, 1.0)            # f = 0 on [-1, 0]: exact split
    coef = 2 * math.pi * (sh.zonal_eval(z, L) * (w * z ** s)[:, None]).sum(0)
    mu = np.linspace(-1, 1, 4001)
    fl = sh.zonal_eval(mu, L) @ coef
    return np.max(np.abs(fl - np.maximum(mu, 0) ** s))


@pytest.mark.parametrize("s", [16, 32, 64, 128])
def test_band_limit_for_cos_lobe(s):
    """L = 3 sqrt(s) reaches ~1 % max error; 2 sqrt(s) does not (> 2 %)."""
    L3 = int(round(3 * math.sqrt(s)))
    assert _lobe_error(s, L3) < 0.012
    assert _lobe_error(s, int(round(2 * math.sqrt(s)))) > 0.02
