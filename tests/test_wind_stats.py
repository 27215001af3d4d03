"""Statistical validation of the Dryden turbulence (docs/validation.md).

Fixture (docs/validation.md): h = 100 ft, W20 = 7.717 m/s (15 kt), V = 50 m/s, so σ_w = 0.772 m/s,
σ_u = σ_v = 1.324 m/s, L_u = L_v = 154.0 m, L_w = 30.48 m, τ_u = 3.08 s, τ_w = 0.61 s.
Every record is 2020 s long: Welch with K = 100 Hann segments of 40 s at 50 % overlap. All
tolerances follow from that record length and are derived next to each assertion; the
seeds are fixed, so the tests are deterministic.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal, stats

from kitevtol.wind import turbulence_series

H, W20, V = 100 * 0.3048, 7.717, 50.0
SIGMA = {"u": 1.324, "v": 1.324, "w": 0.7717}
LENGTH = {"u": 154.0, "v": 154.0, "w": 30.48}
SEGMENT, K = 40.0, 100
DURATION = SEGMENT * (K + 1) / 2
DTS = [0.001, 0.01, 0.05, 0.2]


def rho(component: str, tau: np.ndarray, speed: float = V) -> np.ndarray:
    """Analytic autocorrelation (docs/wind.md)."""
    s = speed * np.abs(tau) / LENGTH[component]
    return np.exp(-s) if component == "u" else (1 - s / 2) * np.exp(-s)


def spectrum(component: str, f: np.ndarray) -> np.ndarray:
    """One-sided analytic spectrum S(f) = 2π Φ(2πf) [(m/s)²/Hz] (docs/wind.md)."""
    lv = LENGTH[component] / V * 2 * np.pi * f
    s2, lev = SIGMA[component] ** 2, LENGTH[component] / (np.pi * V)
    phi = 2 * s2 * lev / (1 + lv**2) if component == "u" else s2 * lev * (1 + 3 * lv**2) / (1 + lv**2) ** 2
    return 2 * np.pi * phi


def expected_welch(component: str, dt: float, nperseg: int) -> np.ndarray:
    """Exact expectation of scipy's Welch estimate (Hann, no detrending) for the sampled
    process: Σ_m r_win(m) R(m dt) e^(−2πikm/N), with R the analytic autocovariance. This holds
    aliasing and window leakage exactly, so ratios against it are pure χ² scatter."""
    win = signal.windows.hann(nperseg, sym=False)
    spec = np.fft.rfft(win, 2 * nperseg)
    r_win = np.fft.irfft(np.abs(spec) ** 2)[:nperseg]
    g = r_win * SIGMA[component] ** 2 * rho(component, np.arange(nperseg) * dt)
    e = 2 * np.real(np.fft.rfft(g)) - g[0]
    return 2 * dt / np.sum(win**2) * e


def bartlett_se(component: str, dt: float, lag: int, n: int, speed: float = V) -> float:
    """Bartlett's standard error of the sample autocorrelation at `lag` samples."""
    horizon = int(20 * LENGTH[component] / speed / dt) + lag
    j = np.arange(-horizon, horizon + 1)
    r = lambda m: rho(component, m * dt, speed)  # noqa: E731
    rk = r(lag)
    terms = r(j) ** 2 + r(j + lag) * r(j - lag) - 4 * rk * r(j) * r(j - lag) + 2 * rk**2 * r(j) ** 2
    return float(np.sqrt(terms.sum() / n))


def autocorr(x: np.ndarray, lag: int) -> float:
    x = x - x.mean()
    return float(np.dot(x[:-lag], x[lag:]) / np.dot(x, x))


@pytest.fixture(scope="module", params=DTS, ids=lambda dt: f"dt={dt}")
def record(request: pytest.FixtureRequest) -> tuple[float, dict[str, np.ndarray]]:
    dt = request.param
    _, u, v, w = turbulence_series(W20, H, V, dt, DURATION, seed=2024)
    return dt, {"u": u, "v": v, "w": w}


@pytest.mark.parametrize("component", ["u", "v", "w"])
def test_variance(record: tuple[float, dict[str, np.ndarray]], component: str) -> None:
    dt, data = record
    x = data[component]
    # Relative standard error of the sample variance over T (docs/validation.md):
    # sqrt(2τ_u/T) for u, sqrt(1.25 τ/T) for v, w; tolerance 4 standard errors
    # (u: 0.22, v: 0.17, w: 0.078 for T = 2020 s).
    tau = LENGTH[component] / V
    se = np.sqrt((2.0 if component == "u" else 1.25) * tau / DURATION)
    ratio = np.mean(x**2) / SIGMA[component] ** 2
    assert abs(ratio - 1) < 4 * se, f"{component} dt={dt}: var ratio {ratio:.4f}, se {se:.4f}"


@pytest.mark.parametrize("component", ["u", "v", "w"])
def test_welch_spectrum_inside_chi2_bands(record: tuple[float, dict[str, np.ndarray]], component: str) -> None:
    dt, data = record
    nperseg = round(SEGMENT / dt)
    f, s = signal.welch(data[component], fs=1 / dt, window="hann", nperseg=nperseg, detrend=False)
    expected = expected_welch(component, dt, nperseg)
    fc = V / (2 * np.pi * LENGTH[component])
    nu = 2 * K / 1.056  # per bin Ŝ/S ~ χ²_ν/ν (Hann, 50 % overlap)
    lo, hi = stats.chi2.ppf([0.005, 0.995], nu) / nu  # 99 % band: [0.760, 1.276]
    # Two bands: the test band [2Δf, min(10 f_c, f_s/10)] and a wide one up to f_s/10, which
    # the exact expectation (aliasing included) makes as valid and which has many more bins.
    for top in (min(10 * fc, 0.1 / dt), 0.1 / dt):
        band = (f >= 2 * f[1]) & (f <= top)
        n = int(band.sum())
        ratio = s[band] / expected[band]
        outside = int(np.sum((ratio < lo) | (ratio > hi)))
        # The usual test asks for ≥ 98 % inside. With few bins (u has 19) that alone would fail
        # by chance 17 % of the time, so the allowance is the larger of 2 % and the 99.9 %
        # quantile of Binomial(n, 1 %), the count expected outside a 99 % band.
        allowed = max(0.02 * n, stats.binom.ppf(0.999, n, 0.01))
        assert outside <= allowed, f"{component} dt={dt}: {outside}/{n} bins outside [{lo:.3f}, {hi:.3f}]"
        # Median ratio within ±5 % (docs/validation.md), or 4 standard errors of the median when
        # the band has few bins: 1.2533·sqrt(2/ν)/sqrt(n/2) (adjacent Hann bins are
        # correlated, so n/2 independent ones).
        tol = max(0.05, 4 * 1.2533 * np.sqrt(2 / nu) / np.sqrt(n / 2))
        median = float(np.median(ratio))
        assert abs(median - 1) < tol, f"{component} dt={dt} f≤{top:.3g}: median {median:.4f}, n={n}"
    # Where aliasing and leakage are negligible (8Δf to f_s/100 and 10 f_c) the exact
    # expectation is the analytic spectrum S(f) = 2π Φ(2πf), within 3 %.
    core = (f >= 8 * f[1]) & (f <= min(10 * fc, 0.01 / dt))
    if core.any():
        np.testing.assert_allclose(expected[core], spectrum(component, f[core]), rtol=0.03)


@pytest.mark.parametrize("component", ["u", "v", "w"])
def test_autocorrelation(record: tuple[float, dict[str, np.ndarray]], component: str) -> None:
    dt, data = record
    x = data[component]
    tau_l = LENGTH[component] / V
    for multiple in (0.5, 1.0, 2.0):
        lag = max(1, round(multiple * tau_l / dt))
        r = autocorr(x, lag)
        expected = float(rho(component, np.array(lag * dt)))
        # ±4 Bartlett standard errors of the sample autocorrelation (docs/validation.md).
        se = bartlett_se(component, dt, lag, x.size)
        assert abs(r - expected) < 4 * se, f"{component} dt={dt} τ={lag * dt:.3f}: {r:.4f} vs {expected:.4f}"


def test_taylor_collapse_between_two_speeds() -> None:
    # Exact: the recursion depends on V·Δt/L only, so V = 10 m/s with Δt = 0.125 s and
    # V = 40 m/s with Δt = 0.03125 s (same V·Δt = 1.25 m, exact in binary) give the same bits.
    a = turbulence_series(W20, H, 10.0, 0.125, 500.0, seed=9)
    b = turbulence_series(W20, H, 40.0, 0.03125, 125.0, seed=9)
    for x, y in zip(a[1:], b[1:], strict=True):
        np.testing.assert_array_equal(x, y)
    # Statistical: same Δt = 0.01 s, independent seeds, records of 800 L_u/V each; the
    # sample autocorrelations at the spatial lags 0.5, 1, 2 L agree within 4 combined
    # Bartlett standard errors, for u and w.
    dt = 0.01
    runs = {}
    for speed, seed in ((10.0, 1), (40.0, 2)):
        _, u, _, w = turbulence_series(W20, H, speed, dt, 800 * LENGTH["u"] / speed, seed=seed)
        runs[speed] = {"u": u, "w": w}
    for component in ("u", "w"):
        for multiple in (0.5, 1.0, 2.0):
            r, se = [], []
            for speed, data in runs.items():
                lag = round(multiple * LENGTH[component] / speed / dt)
                x = data[component]
                r.append(autocorr(x, lag))
                se.append(bartlett_se(component, dt, lag, x.size, speed))
            assert abs(r[0] - r[1]) < 4 * np.hypot(*se), f"{component} ξ={multiple} L: {r}"
            assert abs(r[0] - float(rho(component, np.array(multiple * LENGTH[component] / 10.0), 10.0))) < 4 * se[0]
