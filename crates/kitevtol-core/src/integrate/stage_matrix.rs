//! The linear systems of the Rosenbrock-W stages, (I/(γh) − W) u = r, factored once per (h, W).
//!
//! For a mechanical state x = (q, v, z) with q̇ = v exactly (declared by
//! [`OdeSystem::second_order_dim`](super::OdeSystem::second_order_dim) = n_q), the first block
//! row of W is (0, I, 0), so u_q = (r_q + u_v)/d with d = 1/(γh) and only the (n − n_q)-sized
//! system for (u_v, u_z) is factored (Hairer and Wanner II, IV.7 "second order problems"):
//!
//! [d I − W_vv − W_vq/d, −W_vz; −W_zv − W_zq/d, d I − W_zz] (u_v, u_z) = (r_v, r_z) + W_·q r_q / d.
//!
//! The result is the same solve up to rounding; LUs cost (1 − n_q/n)³ and solves about half.

use super::lu::DenseLu;

/// The factored stage matrix.
#[derive(Debug, Clone)]
pub(crate) struct StageMatrix {
    n: usize,
    nq: usize,
    lu: DenseLu,
    /// W[n_q.., ..n_q] / d, column-major ((n − n_q) × n_q).
    wq: Vec<f64>,
    /// Rows [lo, hi) of each column of `wq` outside which it is exactly zero (a mechanical
    /// W is sparse: a position moves the forces of its neighbours only).
    wq_rows: Vec<(usize, usize)>,
    rq: Vec<f64>,
    /// The step the factorisation was built for; 0 = none.
    pub h: f64,
}

impl StageMatrix {
    /// Storage for dimension n with n_q leading positions (0 = no structure; 2 n_q ≤ n).
    pub fn new(n: usize, nq: usize) -> Self {
        let m = n - nq;
        StageMatrix {
            n,
            nq,
            lu: DenseLu::with_border(m, n - 2 * nq),
            wq: vec![0.0; m * nq],
            wq_rows: vec![(0, m); nq],
            rq: vec![0.0; nq],
            h: 0.0,
        }
    }

    /// Builds and factors the matrix for W = `jac` (row-major n×n) and d = 1/(γh).
    /// Returns `false` when it is singular or not finite.
    pub fn factor(&mut self, jac: &[f64], d: f64, h: f64) -> bool {
        let (n, nq) = (self.n, self.nq);
        let m = n - nq;
        // Multiplications by 1/d = γh instead of a division per entry (2 300 per factorisation).
        let inv_d = 1.0 / d;
        let a = self.lu.matrix_mut();
        for (c, col) in a.chunks_exact_mut(m).enumerate() {
            for (r, v) in col.iter_mut().enumerate() {
                let mut w = jac[(nq + r) * n + nq + c];
                if c < nq {
                    w += jac[(nq + r) * n + c] * inv_d;
                }
                *v = -w;
            }
            col[c] += d;
        }
        for (i, col) in self.wq.chunks_exact_mut(m).enumerate() {
            for (r, v) in col.iter_mut().enumerate() {
                *v = jac[(nq + r) * n + i] * inv_d;
            }
            let lo = col.iter().position(|v| *v != 0.0).unwrap_or(m);
            let hi = col.iter().rposition(|v| *v != 0.0).map_or(lo, |r| r + 1);
            self.wq_rows[i] = (lo, hi);
        }
        self.h = 0.0;
        if self.lu.factor() {
            self.h = h;
            true
        } else {
            false
        }
    }

    /// Solves in place (`b` = r on entry, u on return), with d as given to `factor`.
    pub fn solve(&mut self, b: &mut [f64], d: f64) {
        let (n, nq) = (self.n, self.nq);
        let m = n - nq;
        if nq == 0 {
            self.lu.solve(b);
            return;
        }
        let (bq, rest) = b.split_at_mut(nq);
        self.rq.copy_from_slice(bq);
        // Only the rows where W_vq can be nonzero: adding ri·0 changes nothing, and a
        // non-finite ri still makes u_q non-finite below, so the step still fails.
        for ((col, &(lo, hi)), &ri) in self.wq.chunks_exact(m).zip(&self.wq_rows).zip(&self.rq) {
            if ri != 0.0 {
                for (x, w) in rest[lo..hi].iter_mut().zip(&col[lo..hi]) {
                    *x += ri * w;
                }
            }
        }
        self.lu.solve(rest);
        let inv_d = 1.0 / d;
        for i in 0..nq {
            bq[i] = (self.rq[i] + rest[i]) * inv_d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plant's stage matrix at the parked state (6 segments, uniform 10 m/s, h = 0.02 s
    /// and 0.002 s) keeps every diagonal pivot under threshold pivoting: its band survives.
    /// (Partial pivoting swapped 13 of its 35 rows before.)
    #[test]
    fn parked_plant_stage_matrix_needs_no_row_swaps() {
        use crate::integrate::OdeSystem;
        let cfg = crate::SystemConfig::default();
        let options = crate::model::PlantOptions::default();
        let params = crate::model::PlantParams::new(&cfg, 6, options).unwrap();
        let wind = crate::wind::UniformWind(nalgebra::Vector3::new(10.0, 0.0, 0.0));
        let plant = crate::model::Plant::new(params, wind);
        let x = crate::model::parked_state(&plant, 100.0).unwrap().state;
        let n = plant.dim();
        let mut fx = vec![0.0; n];
        plant.rhs(0.0, &x, &mut fx);
        let (mut jac, mut scratch) = (vec![0.0; n * n], vec![0.0; 2 * n]);
        plant.jacobian(0.0, &x, &fx, &mut jac, &mut scratch);
        let mut st = StageMatrix::new(n, plant.second_order_dim());
        for h in [0.02, 0.002] {
            let d = 1.0 / (crate::integrate::tableau::ROS34PW2.gamma * h);
            assert!(st.factor(&jac, d, h));
            assert_eq!(st.lu.swaps(), 0, "h = {h}");
        }
    }

    /// A mechanical W = [[0, I], [A, B]] (n = 6, n_q = 3): the reduced solve equals the full one
    /// to 1e-12 (the matrix is well conditioned; this is rounding).
    #[test]
    fn reduced_solve_equals_full_solve() {
        let (n, nq) = (6, 3);
        let mut jac = vec![0.0; n * n];
        for i in 0..nq {
            jac[i * n + nq + i] = 1.0;
            for j in 0..n {
                jac[(nq + i) * n + j] = ((i * 5 + j * 3) % 7) as f64 - 3.0;
            }
        }
        let (h, gamma) = (0.01, 0.435_866_521_508_459);
        let d = 1.0 / (gamma * h);
        let r: Vec<f64> = (0..n).map(|i| i as f64 - 2.0).collect();
        let mut full = StageMatrix::new(n, 0);
        let mut red = StageMatrix::new(n, nq);
        assert!(full.factor(&jac, d, h) && red.factor(&jac, d, h));
        let (mut a, mut b) = (r.clone(), r.clone());
        full.solve(&mut a, d);
        red.solve(&mut b, d);
        for i in 0..n {
            assert!(
                (a[i] - b[i]).abs() < 1e-12 * a[i].abs().max(1.0),
                "{i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }
}
