"""The controllers' design tools against independent references: the launch path's geometry
(tangency and heading from the returned numbers alone, Fig. 8 values worked out by hand) and
the LQR against SciPy's solve_continuous_are."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

import kitevtol
from kitevtol import control


def _line_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    u = (b - a) / np.linalg.norm(b - a)
    r = p - a
    return float(np.linalg.norm(r - u * (r @ u)))


@pytest.mark.parametrize("gamma_deg", [30.0, 60.0, 72.0, 85.0])
def test_circles_are_tangent_to_the_lines_they_join(gamma_deg: float) -> None:
    """Every circle touches both lines it joins (distance from the centre = radius, touching at
    the waypoints, radius perpendicular to the line there), to 1e-9 m: checked from the arrays
    alone, with the lines built from the waypoints."""
    g = math.radians(gamma_deg)
    path = control.launch_path(10.0, g, 120.0)
    w, c, r = path.waypoints, path.centers, path.radii
    assert w.shape == (6, 3) and c.shape == (3, 3) and r.shape == (3,)
    vertical = (np.zeros(3), np.array([0.0, 0.0, 1.0]))
    horizontal = (w[2], w[2] + np.array([1.0, 0.0, 0.0]))
    ray = (w[0], w[4])
    for j, (a, b), touch in [(0, vertical, w[1]), (0, horizontal, w[2]), (1, horizontal, w[2]),
                             (1, ray, w[3]), (2, ray, w[4]), (2, vertical, w[5])]:
        assert _line_distance(c[j], a, b) == pytest.approx(r[j], abs=1e-9)
        assert _line_distance(touch, a, b) < 1e-9
        assert np.linalg.norm(touch - c[j]) == pytest.approx(r[j], abs=1e-9)
        assert abs((touch - c[j]) @ (b - a)) < 1e-9 * np.linalg.norm(b - a)
    # w4 and w5 on the ray at the path angle.
    assert math.atan2(w[3, 2], w[3, 0]) == pytest.approx(g, abs=1e-12)
    assert math.atan2(w[4, 2], w[4, 0]) == pytest.approx(g, abs=1e-12)


def test_figure_8_geometry_and_samples() -> None:
    """Fig. 8 (γ_l = 60°, h_r = 100 m, h_i = 10 m): w5 = (100/tan 60°, 0, 100), circle 3
    inscribed between the vertical and the ray with both tangent points at R = 100/sin 60° =
    115.470 m, r3 = R tan 15° = 30.940 m; samples lie on the path, evenly spaced (to 1e-3 of a
    step: chords on the arcs are shorter than arcs by < 1e-6 here), topping out at R + r3."""
    path = control.launch_path(10.0, math.radians(60.0), 100.0)
    big_r = 100.0 / math.sin(math.radians(60.0))
    np.testing.assert_allclose(path.waypoints[4], [100.0 / math.sqrt(3.0), 0.0, 100.0], atol=1e-9)
    np.testing.assert_allclose(path.waypoints[5], [0.0, 0.0, big_r], atol=1e-9)
    assert path.radii[2] == pytest.approx(big_r * math.tan(math.radians(15.0)), abs=1e-9)
    assert path.radii[0] == pytest.approx(10.0 * math.tan(math.radians(15.0)), abs=1e-12)
    pts = path.sample(5001)
    assert pts.shape == (5001, 3)
    np.testing.assert_allclose(pts[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(pts[-1], 0.0, atol=1e-9)
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert np.allclose(steps, path.length / 5000, rtol=1e-3)
    assert pts[:, 2].max() == pytest.approx(big_r + path.radii[2], abs=1e-3)
    assert np.all(pts[:, 1] == 0.0)


def test_launch_path_rejects_bad_input() -> None:
    with pytest.raises(kitevtol.ConfigError) as e:
        control.launch_path(10.0, math.radians(60.0), 10.0)
    assert e.value.field == "launch_path.release_altitude"
    with pytest.raises(kitevtol.ConfigError) as e:
        control.launch_path(10.0, math.pi / 2, 100.0)
    assert e.value.field == "launch_path.path_angle"
    with pytest.raises(kitevtol.ConfigError) as e:
        control.launch_path("x", 1.0, 100.0)  # type: ignore[arg-type]
    assert e.value.field == "initial_height"
    with pytest.raises(kitevtol.ConfigError):
        control.launch_path(10.0, 1.0, 100.0).sample(1)


def _systems() -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(12)
    out = []
    for n, m in [(1, 1), (2, 1), (3, 1), (4, 2), (5, 2), (6, 3)]:
        a = rng.uniform(-2, 2, (n, n))
        b = rng.uniform(-2, 2, (n, m))
        c = rng.uniform(-2, 2, (n, n))
        d = rng.uniform(-2, 2, (m, m))
        out.append((a, b, c.T @ c + 1e-3 * np.eye(n), d.T @ d + np.eye(m)))
    # The winch model of eq. 61 (default drum, Bryson weights of the length controller).
    j, nu, r = 7.84176, 0.798116848, 0.1615
    a = np.array([[0.0, 1.0, 0.0], [0.0, -nu / j, 0.0], [-1.0, 0.0, 0.0]])
    b = np.array([[0.0], [1.0 / j], [0.0]])
    out.append((a, b, np.diag([(r / 0.2) ** 2, (r / 1.0) ** 2, (r / 0.2) ** 2]), np.array([[323.0 ** -2]])))
    return out


@pytest.mark.parametrize("system", _systems())
def test_lqr_matches_scipy(system: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]) -> None:
    """K against R⁻¹BᵀX from SciPy's solve_continuous_are (1e-8 relative: both solve to rounding,
    the conditioning of these systems costs a few digits); the Riccati equation in its gain
    form AᵀX + XA − KᵀRK + Q = 0 with SciPy's X and our K holds to 1e-9 of its terms; the
    closed-loop eigenvalues equal SciPy's and lie in the open left half-plane."""
    a, b, q, r = system
    k = control.lqr(a, b, q, r)
    x = scipy.linalg.solve_continuous_are(a, b, q, r)
    k_ref = np.linalg.solve(r, b.T @ x)
    assert k.shape == k_ref.shape
    np.testing.assert_allclose(k, k_ref, rtol=1e-8, atol=1e-8 * np.abs(k_ref).max())
    res = a.T @ x + x @ a - k.T @ r @ k + q
    scale = np.linalg.norm(a.T @ x) * 2 + np.linalg.norm(k.T @ r @ k) + np.linalg.norm(q)
    assert np.linalg.norm(res) < 1e-9 * scale
    eig = np.sort_complex(np.linalg.eigvals(a - b @ k))
    eig_ref = np.sort_complex(np.linalg.eigvals(a - b @ k_ref))
    np.testing.assert_allclose(eig, eig_ref, rtol=1e-7, atol=1e-9)
    assert np.all(eig.real < 0.0)


def test_lqr_double_integrator_and_errors() -> None:
    """The textbook double integrator (Q = I, R = 1): K = [1, √3]."""
    k = control.lqr([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], np.eye(2), [[1.0]])
    np.testing.assert_allclose(k, [[1.0, math.sqrt(3.0)]], rtol=1e-12)
    with pytest.raises(kitevtol.ConfigError) as e:
        control.lqr(np.eye(2), [[0.0], [1.0], [2.0]], np.eye(2), [[1.0]])
    assert e.value.field == "lqr.b"
    with pytest.raises(kitevtol.ConfigError) as e:
        control.lqr(np.eye(2), [[0.0], [1.0]], -np.eye(2), [[1.0]])
    assert e.value.field == "lqr.q"
    with pytest.raises(kitevtol.ConfigError) as e:
        control.lqr(np.eye(2), [0.0, 1.0], np.eye(2), [[1.0]])
    assert e.value.field == "B"
    with pytest.raises(kitevtol.ConfigError):
        control.lqr(np.eye(2), [[0.0], [np.nan]], np.eye(2), [[1.0]])
    with pytest.raises(kitevtol.NoSolutionError):
        control.lqr(np.diag([1.0, -1.0]), [[0.0], [1.0]], np.eye(2), [[1.0]])
