//! Test problems with known answers, shared by the tests and the benches.

use super::OdeSystem;

/// y' = −y + sin t: y(t) = (y₀ + ½) e^{−t} + (sin t − cos t)/2 (non-autonomous, scalar).
#[derive(Debug, Clone, Copy)]
pub struct ForcedDecay;

impl ForcedDecay {
    /// Exact solution from y(0) = y0.
    pub fn exact(y0: f64, t: f64) -> f64 {
        (y0 + 0.5) * (-t).exp() + 0.5 * (t.sin() - t.cos())
    }
}

impl OdeSystem for ForcedDecay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -x[0] + t.sin();
    }
}

/// Harmonic oscillator x'' = −ω² x, state (x, v): x = x₀ cos ωt + v₀/ω sin ωt.
#[derive(Debug, Clone, Copy)]
pub struct Oscillator {
    /// Angular frequency ω [rad/s].
    pub omega: f64,
}

impl Oscillator {
    /// Exact state at t from (x0, v0).
    pub fn exact(&self, x0: [f64; 2], t: f64) -> [f64; 2] {
        let (s, c) = (self.omega * t).sin_cos();
        [
            x0[0] * c + x0[1] / self.omega * s,
            -x0[0] * self.omega * s + x0[1] * c,
        ]
    }
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
    }
}

/// Free fall z'' = −g, state (z, v): touchdown (z = 0) from (h, 0) at t = √(2h/g).
#[derive(Debug, Clone, Copy)]
pub struct FreeFall {
    /// Gravity g [m/s²].
    pub g: f64,
}

impl OdeSystem for FreeFall {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.g;
    }
}

/// A stiff, undamped, linear spring-mass chain on a line: a heavy body of mass `m_body` on a
/// soft spring `k_soft` to the wall (the slow mode, ω ≈ √(k_soft/(m_body + n m))), with `n`
/// light particles of mass `m` hanging off it in series by stiff springs `k` (free end): fast
/// modes up to ≈ 2√(k/m). State: displacements (body, particle 1, …, n), then velocities.
#[derive(Debug, Clone, Copy)]
pub struct SpringChain {
    /// Number of light particles.
    pub n: usize,
    /// Body mass [kg].
    pub m_body: f64,
    /// Particle mass [kg].
    pub m: f64,
    /// Soft spring [N/m].
    pub k_soft: f64,
    /// Stiff springs [N/m].
    pub k: f64,
}

impl SpringChain {
    /// The stiff benchmark: 34 particles of 10 g on 1e6 N/m (fast modes ≈ 2e4 rad/s) hanging
    /// off a 10 kg body on 10 N/m (slow mode ≈ 0.98 rad/s); 70 states like the 6-segment plant.
    pub fn stiff() -> Self {
        SpringChain {
            n: 34,
            m_body: 10.0,
            m: 0.01,
            k_soft: 10.0,
            k: 1e6,
        }
    }

    /// Masses of the bodies (body first).
    pub fn masses(&self) -> Vec<f64> {
        std::iter::once(self.m_body)
            .chain(std::iter::repeat_n(self.m, self.n))
            .collect()
    }

    /// Stiffness matrix K (row-major, (n+1)²): M q'' = −K q.
    pub fn stiffness(&self) -> Vec<f64> {
        let d = self.n + 1;
        let mut k = vec![0.0; d * d];
        k[0] = self.k_soft;
        for i in 0..self.n {
            let (a, b) = (i, i + 1);
            k[a * d + a] += self.k;
            k[b * d + b] += self.k;
            k[a * d + b] -= self.k;
            k[b * d + a] -= self.k;
        }
        k
    }

    /// Total mechanical energy [J] of state x.
    pub fn energy(&self, x: &[f64]) -> f64 {
        let d = self.n + 1;
        let (q, v) = x.split_at(d);
        let kin: f64 = self
            .masses()
            .iter()
            .zip(v)
            .map(|(m, v)| 0.5 * m * v * v)
            .sum();
        let mut pot = 0.5 * self.k_soft * q[0] * q[0];
        for i in 0..self.n {
            pot += 0.5 * self.k * (q[i + 1] - q[i]).powi(2);
        }
        kin + pot
    }

    /// The slow-mode start: everything displaced by `q0` at rest (springs of the chain unstretched).
    pub fn slow_start(&self, q0: f64) -> Vec<f64> {
        let d = self.n + 1;
        let mut x = vec![0.0; 2 * d];
        x[..d].fill(q0);
        x
    }
}

impl OdeSystem for SpringChain {
    fn dim(&self) -> usize {
        2 * (self.n + 1)
    }
    fn second_order_dim(&self) -> usize {
        self.n + 1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let d = self.n + 1;
        let (q, v) = x.split_at(d);
        let (dq, dv) = dx.split_at_mut(d);
        dq.copy_from_slice(v);
        dv[0] = -self.k_soft * q[0];
        dv[1..].fill(0.0);
        for i in 0..self.n {
            let f = self.k * (q[i + 1] - q[i]);
            dv[i] += f;
            dv[i + 1] -= f;
        }
        dv[0] /= self.m_body;
        for a in &mut dv[1..] {
            *a /= self.m;
        }
    }
}

/// A nonlinear 3-D tether like the plant's: anchor at the origin, `n` particles joined by
/// tension-only spring-dampers (k = c_spring/L₀, c = damping/L₀, docs/model.md), a kite mass at
/// the top pulled by a linear drag towards the wind and a constant lift, all under gravity.
/// State: positions then velocities of particles 1..n (the last is the kite), 6n numbers.
#[derive(Debug, Clone, Copy)]
pub struct Tether3d {
    /// Number of segments = moving masses (the last is the kite).
    pub n: usize,
    /// Tether length [m].
    pub length: f64,
    /// Axial stiffness per unit length c_spring [N].
    pub c_spring: f64,
    /// Damping per unit length [N s].
    pub damping: f64,
    /// Tether mass per length [kg/m].
    pub mu: f64,
    /// Kite mass [kg].
    pub m_kite: f64,
    /// Kite drag coefficient towards the wind [N s/m].
    pub c_drag: f64,
    /// Wind speed along x [m/s].
    pub wind: f64,
    /// Constant lift on the kite along z [N].
    pub lift: f64,
}

impl Tether3d {
    /// Plant-like values: 11 segments (66 states), 50 m, 614 600 N, 473 N s, 0.011 kg/m,
    /// kite 14.6 kg, drag 30 N s/m in 8 m/s wind, lift 600 N.
    pub fn plant_like() -> Self {
        Tether3d {
            n: 11,
            length: 50.0,
            c_spring: 614_600.0,
            damping: 473.0,
            mu: 0.011,
            m_kite: 14.6,
            c_drag: 30.0,
            wind: 8.0,
            lift: 600.0,
        }
    }

    /// A start on a straight line at 45° with unstretched segments, at rest.
    pub fn start(&self) -> Vec<f64> {
        let mut x = vec![0.0; 6 * self.n];
        let l0 = self.length / self.n as f64;
        for i in 0..self.n {
            let s = (i + 1) as f64 * l0 * std::f64::consts::FRAC_1_SQRT_2;
            x[3 * i] = s;
            x[3 * i + 2] = s;
        }
        x
    }
}

impl OdeSystem for Tether3d {
    fn dim(&self) -> usize {
        6 * self.n
    }
    fn second_order_dim(&self) -> usize {
        3 * self.n
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.n;
        let l0 = self.length / n as f64;
        let (k, c) = (self.c_spring / l0, self.damping / l0);
        let m_seg = self.mu * l0;
        let (p, v) = x.split_at(3 * n);
        let (dp, a) = dx.split_at_mut(3 * n);
        dp.copy_from_slice(v);
        a.fill(0.0);
        for s in 0..n {
            // Segment s joins particle s−1 (the anchor for s = 0) to particle s.
            let (p1, v1) = if s == 0 {
                ([0.0; 3], [0.0; 3])
            } else {
                let j = 3 * (s - 1);
                ([p[j], p[j + 1], p[j + 2]], [v[j], v[j + 1], v[j + 2]])
            };
            let j = 3 * s;
            let d = [p[j] - p1[0], p[j + 1] - p1[1], p[j + 2] - p1[2]];
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let u = [d[0] / len, d[1] / len, d[2] / len];
            let rate =
                u[0] * (v[j] - v1[0]) + u[1] * (v[j + 1] - v1[1]) + u[2] * (v[j + 2] - v1[2]);
            let tension = (k * (len - l0) + c * rate).max(0.0);
            for i in 0..3 {
                a[j + i] -= tension * u[i];
                if s > 0 {
                    a[j - 3 + i] += tension * u[i];
                }
            }
        }
        for s in 0..n {
            let j = 3 * s;
            let m = if s == n - 1 {
                self.m_kite + 0.5 * m_seg
            } else {
                m_seg
            };
            if s == n - 1 {
                a[j] += self.c_drag * (self.wind - v[j]);
                a[j + 1] -= self.c_drag * v[j + 1];
                a[j + 2] += self.lift - self.c_drag * v[j + 2];
            }
            for i in 0..3 {
                a[j + i] /= m;
            }
            a[j + 2] -= 9.81;
        }
    }
}
