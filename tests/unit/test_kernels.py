"""Kernels: normalisation, derivative, support, and lattice consistency."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

import edacsph
from edacsph import Kernel

NAMES = edacsph.kernel_names()


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_integral_is_one(name, dim):
    k = Kernel(name, dim)
    h = 0.37
    shell = (lambda r: 2 * np.pi * r) if dim == 2 else (lambda r: 4 * np.pi * r * r)
    breaks = [h * q for q in (1.0, 2.0) if q < k.support_factor]
    val, _ = integrate.quad(
        lambda r: k.value(np.array([r]), h)[0] * shell(r),
        0.0,
        k.radius(h),
        points=breaks,
        epsabs=1e-13,
        epsrel=1e-13,
        limit=200,
    )
    assert abs(val - 1.0) < 1e-6


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_derivative_matches_finite_difference(name, dim):
    k = Kernel(name, dim)
    h = 0.5
    r = np.linspace(0.01, k.radius(h) - 0.01, 157)
    eps = 1e-6
    fd = (k.value(r + eps, h) - k.value(r - eps, h)) / (2 * eps)
    scale = np.abs(k.dwdr(r, h)).max()
    np.testing.assert_allclose(k.dwdr(r, h), fd, atol=1e-7 * scale, rtol=1e-6)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_gradient_vector_matches_finite_difference(name, dim):
    k = Kernel(name, dim)
    h = 0.3
    rng = np.random.default_rng(3)
    x = rng.uniform(-k.radius(h), k.radius(h), size=(200, dim))
    g = k.gradient(x, h)
    eps = 1e-6
    for a in range(dim):
        e = np.zeros(dim)
        e[a] = eps
        fd = (
            k.value(np.linalg.norm(x + e, axis=1), h) - k.value(np.linalg.norm(x - e, axis=1), h)
        ) / (2 * eps)
        np.testing.assert_allclose(g[:, a], fd, atol=1e-6 * np.abs(g).max())
    # Symmetry: grad_i W_ij = -grad_j W_ji.
    np.testing.assert_array_equal(k.gradient(-x, h), -g)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_zero_beyond_support(name, dim):
    k = Kernel(name, dim)
    h = 0.2
    r = k.radius(h) * np.array([1.0, 1.0 + 1e-12, 1.5, 10.0])
    assert np.all(k.value(r, h) == 0.0)
    assert np.all(k.dwdr(r, h) == 0.0)
    inside = k.radius(h) * np.array([0.0, 0.5, 0.99])
    assert np.all(k.value(inside, h) > 0.0)


# A lattice is not an exact quadrature: each kernel's tolerance sits above its largest deviation
# from the continuum identities at its usual h/dx over 2D and 3D (Wendland C2 at h = 1.3 dx
# deviates most).
LATTICE_TOL = {"cubic": 1.2e-2, "quintic": 5e-3, "wendland2": 3e-2, "wendland4": 1.2e-2}


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_lattice_partition_of_unity_and_gradient_moment(name, dim):
    """On a regular lattice at the usual h/dx: sum_j V_j W_ij ~ 1 and, with grad_i the gradient
    with respect to x_i and x_ij = x_i - x_j, sum_j V_j x_ij (x) grad_i W_ij ~ -I (equivalently
    sum_j V_j (x_j - x_i) (x) grad_j W_ij ~ -I)."""
    k = Kernel(name, dim)
    dx = 0.1
    h = k.usual_hdx * dx
    m = int(np.ceil(k.radius(h) / dx)) + 1
    axis = np.arange(-m, m + 1) * dx
    grid = np.stack(np.meshgrid(*([axis] * dim), indexing="ij"), axis=-1).reshape(-1, dim)
    vol = dx**dim
    xij = -grid  # x_i = 0, x_j = grid
    r = np.linalg.norm(xij, axis=1)
    shepard = vol * k.value(r, h).sum()
    moment = vol * np.einsum("na,nb->ab", xij, k.gradient(xij, h))
    tol = LATTICE_TOL[name]
    assert abs(shepard - 1.0) < tol
    np.testing.assert_allclose(moment, -np.eye(dim), atol=tol)
    grad_j = -k.gradient(xij, h)
    np.testing.assert_allclose(vol * np.einsum("na,nb->ab", grid, grad_j), -np.eye(dim), atol=tol)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_scaling_with_h(name, dim):
    """W(r, h) = h^-D W(r/h, 1): the normalisation scales with the dimension."""
    k = Kernel(name, dim)
    r = np.linspace(0, k.support_factor, 11)
    np.testing.assert_allclose(k.value(0.5 * r, 0.5), 2.0**dim * k.value(r, 1.0), rtol=1e-13)


def test_unknown_kernel_and_aliases():
    assert Kernel("QuinticSpline").name == "quintic"
    assert Kernel("WendlandQuintic").name == "wendland2"
    with pytest.raises(ValueError, match="unknown kernel 'gauss'.*cubic"):
        Kernel("gauss")
    with pytest.raises(ValueError, match="dim must be 2 or 3"):
        Kernel("cubic", dim=1)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "x"])
def test_bad_h(bad):
    with pytest.raises(ValueError, match="h must be"):
        Kernel("cubic").value(np.array([0.1]), bad)


def test_bad_r_and_xij():
    k = Kernel("cubic")
    with pytest.raises(ValueError, match="non-negative"):
        k.value(np.array([-0.1]), 1.0)
    with pytest.raises(ValueError, match="NaN"):
        k.value(np.array([np.nan]), 1.0)
    with pytest.raises(ValueError, match=r"shape \(N, 2\)"):
        k.gradient(np.zeros((4, 3)), 1.0)
