"""Minimal enclosing circle of discs, and the density definitions.

References: closed forms (one disc; two discs R = (|p1-p2| + r1 + r2)/2; seven packed
equal discs R = 3r), and for random sets a brute-force minimisation of the convex
function f(c) = max_i(|c - p_i| + r_i): a dense grid around the centroid followed by
Nelder-Mead from the best grid points (scipy), which gives an upper bound on the true
minimum.  The exact algorithm must match it from below to round-off.
"""

import numpy as np
import pytest
from scipy.optimize import minimize

from claysed.analysis.aggregates import density_from_fraction, solid_fractions
from claysed.analysis.geometry import enclosing_circle

RHO_S, RHO_W = 2650.0, 997.0


def test_single_disc():
    assert enclosing_circle([3.0], [4.0], [2.0]) == pytest.approx((3.0, 4.0, 2.0))


@pytest.mark.parametrize("p1, r1, p2, r2", [
    ((0, 0), 1.0, (5, 0), 1.0),
    ((0, 0), 1.0, (3, 4), 2.5),
    ((-2, 1), 0.1, (7, -3), 3.0),
])
def test_two_discs_closed_form(p1, r1, p2, r2):
    d = np.hypot(p2[0] - p1[0], p2[1] - p1[1])
    xc, yc, R = enclosing_circle([p1[0], p2[0]], [p1[1], p2[1]], [r1, r2])
    assert R == pytest.approx((d + r1 + r2) / 2, rel=1e-13)
    # both discs internally tangent
    for (px, py), r in ((p1, r1), (p2, r2)):
        assert np.hypot(xc - px, yc - py) + r == pytest.approx(R, rel=1e-12)


def test_disc_inside_other_disc():
    assert enclosing_circle([0.0, 0.5], [0.0, 0.0], [2.0, 0.3]) == pytest.approx((0.0, 0.0, 2.0))


def hexagon(r=1.0, x0=0.0, y0=0.0):
    ang = np.arange(6) * np.pi / 3
    x = np.concatenate([[x0], x0 + 2 * r * np.cos(ang)])
    y = np.concatenate([[y0], y0 + 2 * r * np.sin(ang)])
    return x, y, np.full(7, r)


def test_packed_hexagon_radius_three_r():
    x, y, r = hexagon(0.4e-6, 5e-6, 7e-6)
    xc, yc, R = enclosing_circle(x, y, r)
    assert R == pytest.approx(3 * 0.4e-6, rel=1e-12)
    assert (xc, yc) == pytest.approx((5e-6, 7e-6), abs=1e-18)


def brute_force_radius(x, y, r, rng):
    f = lambda c: np.max(np.hypot(x - c[0], y - c[1]) + r)  # noqa: E731
    gx = np.linspace(x.min(), x.max(), 60)
    gy = np.linspace(y.min(), y.max(), 60)
    X, Y = np.meshgrid(gx, gy)
    vals = np.max(np.hypot(x[:, None] - X.ravel(), y[:, None] - Y.ravel()) + r[:, None], axis=0)
    starts = np.column_stack([X.ravel(), Y.ravel()])[np.argsort(vals)[:3]]
    starts = np.vstack([starts, rng.normal(size=(3, 2)) + [x.mean(), y.mean()]])
    opts = dict(xatol=1e-12, fatol=1e-14, maxiter=20000)
    return min(minimize(f, s, method="Nelder-Mead", options=opts).fun for s in starts)


@pytest.mark.parametrize("seed", range(40))
def test_random_disc_sets_against_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 40))
    x, y = rng.normal(size=n), rng.normal(size=n)
    r = rng.uniform(0.01, 1.0, n) if seed % 2 else np.full(n, 0.2)
    xc, yc, R = enclosing_circle(x, y, r)
    # encloses every disc
    assert np.all(np.hypot(x - xc, y - yc) + r <= R * (1 + 1e-12))
    ref = brute_force_radius(x, y, r, rng)
    assert R <= ref * (1 + 1e-10)
    assert R == pytest.approx(ref, rel=1e-7)


def test_scale_and_translation_invariance():
    rng = np.random.default_rng(7)
    x, y, r = rng.normal(size=25), rng.normal(size=25), rng.uniform(0.1, 0.5, 25)
    _, _, R = enclosing_circle(x, y, r)
    s = 1e-7
    xc2, yc2, R2 = enclosing_circle(x * s + 1e-5, y * s + 3e-6, r * s)
    assert R2 == pytest.approx(R * s, rel=1e-11)


def test_density_single_disc_is_solid_density():
    phi = solid_fractions([1e-6], [2e-6], [0.3e-6], 0.3e-6)
    for d in ("area2d", "sphere3d", "gyration"):
        assert phi[d] == pytest.approx(1.0, rel=1e-12)
        assert density_from_fraction(phi[d], RHO_S, RHO_W) == pytest.approx(RHO_S)
    assert phi["radius_of_gyration"] == pytest.approx(0.3e-6 / np.sqrt(2))


def test_density_packed_hexagon():
    # 7 equal discs r in a circle of radius 3r:
    #   area2d   φ = 7 r² / (3r)² = 7/9
    #   sphere3d φ = 7 r³ / (3r)³ = 7/27
    #   gyration Rg² = (6 (2r)² + 7 r²/2) / 7 = 27.5/7 r²,  φ = 7 r² / (2 Rg²) = 49/55
    x, y, r = hexagon(1.0)
    _, _, R = enclosing_circle(x, y, r)
    phi = solid_fractions(x, y, r, R)
    assert phi["area2d"] == pytest.approx(7 / 9, rel=1e-12)
    assert phi["sphere3d"] == pytest.approx(7 / 27, rel=1e-12)
    assert phi["gyration"] == pytest.approx(49 / 55, rel=1e-12)
    rho = density_from_fraction(phi["area2d"], RHO_S, RHO_W)
    assert rho == pytest.approx(RHO_W + 7 / 9 * (RHO_S - RHO_W))


def test_two_disc_closed_form_equals_the_working_set_algorithm():
    # one or two discs take the closed form; a third disc nested inside the first leaves
    # the minimal circle unchanged but sends the same pair through the general algorithm
    from claysed.analysis.geometry import enclosing_circle
    rng = np.random.default_rng(0)
    for _ in range(500):
        x, y = rng.uniform(0, 5e-6, 2), rng.uniform(0, 5e-6, 2)
        r = rng.uniform(0.02e-6, 1e-6, 2)
        if rng.random() < 0.3:  # often one disc inside the other
            x[1], y[1] = x[0] + rng.uniform(0, 0.5e-6), y[0]
        a = enclosing_circle(x, y, r)
        b = enclosing_circle(np.append(x, x[0]), np.append(y, y[0]), np.append(r, 0.5 * r[0]))
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * b[2])
