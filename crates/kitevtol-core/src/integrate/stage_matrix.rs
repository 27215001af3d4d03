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
//!
//! When n_q is a multiple of 3 (the points of a mechanical system), the velocity rows are
//! handled as 3×3 blocks: W_vq by its nonzero blocks and the matrix by [`BlockLu`], with the
//! pivoting [`DenseLu`] as the fallback when the block factorisation refuses (a multiplier
//! block above the threshold). Otherwise every row is scalar and only [`DenseLu`] is used.

use super::block_lu::{BlockLu, nonzero_range};
use super::lu::DenseLu;
use nalgebra::{Matrix3, Vector3};

/// Entry (r, c) of the reduced matrix d I − W_vv − W_vq/d (rows and columns counted from
/// n_q) for W = `jac` (row-major n × n).
#[inline]
fn entry(n: usize, nq: usize, jac: &[f64], d: f64, inv_d: f64, r: usize, c: usize) -> f64 {
    let mut w = jac[(nq + r) * n + nq + c];
    if c < nq {
        w += jac[(nq + r) * n + c] * inv_d;
    }
    if r == c { d - w } else { -w }
}

/// Marks a block of W's velocity rows that the factorisation skips, in [`StageMatrix::w_at`].
const ZERO_BLOCK: usize = usize::MAX;

/// A 3×3 block (i, j) of W's velocity block rows: W_vv,ij and W_vq,ij.
#[derive(Debug, Clone)]
struct WBlock {
    i: usize,
    j: usize,
    wv: Matrix3<f64>,
    wq: Matrix3<f64>,
    /// Whether W_vq,ij has a nonzero entry.
    wq_nonzero: bool,
}

/// The factored stage matrix.
#[derive(Debug, Clone)]
pub(crate) struct StageMatrix {
    n: usize,
    nq: usize,
    /// Number of 3×3 block rows (n_q/3 when n_q is a multiple of 3, else 0).
    nb: usize,
    lu: DenseLu,
    block_lu: Option<BlockLu>,
    /// Whether the last factorisation is the block one.
    pub blocked: bool,
    /// The blocks of W's velocity block rows that the factorisation needs, in row-major
    /// order, from [`set_jacobian`](Self::set_jacobian): every diagonal one and every other
    /// one where W_vv or W_vq is nonzero. A W is factored for several step sizes; its
    /// structure is read once.
    w_blocks: Vec<WBlock>,
    /// Where block (i, j) is in `w_blocks`, on the nb × nb grid ([`ZERO_BLOCK`] = zero).
    w_at: Vec<usize>,
    /// The nonzero 3×3 blocks (i, j) of W[n_q.., ..n_q] / d in the block rows.
    wq_blocks: Vec<(usize, usize, Matrix3<f64>)>,
    /// The scalar rows (from 3 nb on) of W[n_q.., ..n_q], row-major ((n − n_q − 3 nb) × n_q).
    wq_raw_rows: Vec<f64>,
    /// The same divided by d.
    wq_rows: Vec<f64>,
    /// Columns [lo, hi) of each scalar row outside which it is exactly zero (a mechanical W
    /// is sparse: a position moves the forces of its neighbours only).
    wq_range: Vec<(usize, usize)>,
    /// Whether `set_jacobian` has been called (`factor` checks it in debug builds).
    structure_set: bool,
    rq: Vec<f64>,
    /// The step the factorisation was built for; 0 = none.
    pub h: f64,
}

impl StageMatrix {
    /// Storage for dimension n with n_q leading positions (0 = no structure; 2 n_q ≤ n).
    pub fn new(n: usize, nq: usize) -> Self {
        let m = n - nq;
        let nb = if nq.is_multiple_of(3) { nq / 3 } else { 0 };
        let scalar_rows = m - 3 * nb;
        StageMatrix {
            n,
            nq,
            nb,
            lu: DenseLu::with_border(m, n - 2 * nq),
            block_lu: (nb > 0).then(|| BlockLu::new(nb, scalar_rows)),
            blocked: false,
            w_blocks: Vec::with_capacity(nb * nb),
            w_at: vec![ZERO_BLOCK; nb * nb],
            wq_blocks: Vec::with_capacity(nb * nb),
            wq_raw_rows: vec![0.0; scalar_rows * nq],
            wq_rows: vec![0.0; scalar_rows * nq],
            wq_range: vec![(0, nq); scalar_rows],
            structure_set: false,
            rq: vec![0.0; nq],
            h: 0.0,
        }
    }

    /// Reads the block structure of a new W = `jac` (row-major n×n); call it whenever W
    /// changes, before [`factor`](Self::factor).
    pub fn set_jacobian(&mut self, jac: &[f64]) {
        let (n, nq, nb) = (self.n, self.nq, self.nb);
        self.structure_set = true;
        self.h = 0.0;
        if nq == 0 {
            return;
        }
        self.w_blocks.clear();
        for i in 0..nb {
            let rows: [&[f64]; 3] =
                std::array::from_fn(|r| &jac[(nq + 3 * i + r) * n..(nq + 3 * i + r + 1) * n]);
            let any = |col: usize| {
                rows.iter()
                    .any(|row| row[col..col + 3].iter().any(|v| *v != 0.0))
            };
            let block = |col: usize| Matrix3::from_fn(|r, c| rows[r][col + c]);
            for j in 0..nb {
                let wq_nonzero = any(3 * j);
                self.w_at[i * nb + j] = if i == j || wq_nonzero || any(nq + 3 * j) {
                    self.w_blocks.push(WBlock {
                        i,
                        j,
                        wv: block(nq + 3 * j),
                        wq: block(3 * j),
                        wq_nonzero,
                    });
                    self.w_blocks.len() - 1
                } else {
                    ZERO_BLOCK
                };
            }
        }
        for ((r, row), range) in self
            .wq_raw_rows
            .chunks_exact_mut(nq)
            .enumerate()
            .zip(&mut self.wq_range)
        {
            row.copy_from_slice(&jac[(nq + 3 * nb + r) * n..(nq + 3 * nb + r) * n + nq]);
            *range = nonzero_range(row);
        }
    }

    /// Builds and factors the matrix for W = `jac` (row-major n×n, as last given to
    /// [`set_jacobian`](Self::set_jacobian)) and d = 1/(γh).
    /// Returns `false` when it is singular or not finite.
    pub fn factor(&mut self, jac: &[f64], d: f64, h: f64) -> bool {
        debug_assert!(self.structure_set, "set_jacobian before factor");
        // Multiplications by 1/d = γh instead of a division per entry (2 300 per factorisation).
        let inv_d = 1.0 / d;
        self.fill_wq(inv_d);
        self.h = 0.0;
        self.blocked = self.factor_blocks(jac, d, inv_d);
        if !self.blocked {
            self.fill_dense(jac, d, inv_d);
            if !self.lu.factor() {
                return false;
            }
        }
        self.h = h;
        true
    }

    /// The block factorisation straight from `jac` (zero blocks skipped); `false` if there is
    /// none or it refused.
    fn factor_blocks(&mut self, jac: &[f64], d: f64, inv_d: f64) -> bool {
        let Some(mut lu) = self.block_lu.take() else {
            return false;
        };
        let (n, nq, nb) = (self.n, self.nq, self.nb);
        let block = |i: usize, j: usize| {
            let q = self.w_at[i * nb + j];
            if q == ZERO_BLOCK {
                return None;
            }
            let b = &self.w_blocks[q];
            let mut a = if b.wq_nonzero {
                -(b.wv + b.wq * inv_d)
            } else {
                -b.wv
            };
            if i == j {
                a += Matrix3::from_diagonal_element(d);
            }
            Some(a)
        };
        let ok = lu.factor(block, |r, c| entry(n, nq, jac, d, inv_d, r, c));
        self.block_lu = Some(lu);
        ok
    }

    /// The reduced matrix, column-major, for the pivoting dense LU.
    fn fill_dense(&mut self, jac: &[f64], d: f64, inv_d: f64) {
        let (n, nq) = (self.n, self.nq);
        for (c, col) in self.lu.matrix_mut().chunks_exact_mut(n - nq).enumerate() {
            for (r, v) in col.iter_mut().enumerate() {
                *v = entry(n, nq, jac, d, inv_d, r, c);
            }
        }
    }

    /// Stores W[n_q.., ..n_q]/d: its nonzero 3×3 blocks in the block rows, its scalar rows
    /// where they are nonzero.
    fn fill_wq(&mut self, inv_d: f64) {
        if self.nq == 0 {
            return;
        }
        self.wq_blocks.clear();
        self.wq_blocks.extend(
            self.w_blocks
                .iter()
                .filter(|b| b.wq_nonzero)
                .map(|b| (b.i, b.j, b.wq * inv_d)),
        );
        let nq = self.nq;
        let rows = self
            .wq_rows
            .chunks_exact_mut(nq)
            .zip(self.wq_raw_rows.chunks_exact(nq));
        for ((row, raw), &(lo, hi)) in rows.zip(&self.wq_range) {
            for (v, w) in row[lo..hi].iter_mut().zip(&raw[lo..hi]) {
                *v = w * inv_d;
            }
        }
    }

    /// Solves in place (`b` = r on entry, u on return), with d as given to `factor`.
    pub fn solve(&mut self, b: &mut [f64], d: f64) {
        let nq = self.nq;
        if nq == 0 {
            self.lu.solve(b);
            return;
        }
        let (bq, rest) = b.split_at_mut(nq);
        self.rq.copy_from_slice(bq);
        {
            let (r3, _) = self.rq.as_chunks::<3>();
            let (x3, _) = rest.as_chunks_mut::<3>();
            for (i, j, blk) in &self.wq_blocks {
                x3[*i] = (Vector3::from(x3[*i]) + blk * Vector3::from(r3[*j])).into();
            }
        }
        let scalar = &mut rest[3 * self.nb..];
        for ((x, row), &(lo, hi)) in scalar
            .iter_mut()
            .zip(self.wq_rows.chunks_exact(nq))
            .zip(&self.wq_range)
        {
            *x += row[lo..hi]
                .iter()
                .zip(&self.rq[lo..hi])
                .map(|(w, r)| w * r)
                .sum::<f64>();
        }
        match &self.block_lu {
            Some(b) if self.blocked => b.solve(rest),
            _ => self.lu.solve(rest),
        }
        let inv_d = 1.0 / d;
        for i in 0..nq {
            bq[i] = (self.rq[i] + rest[i]) * inv_d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `full` and `reduced` solve r alike to 1e-12 relative, at least 1e-12 absolute (the
    /// test matrices are well conditioned; this is rounding).
    fn assert_same_solve(full: &mut StageMatrix, reduced: &mut StageMatrix, r: &[f64], d: f64) {
        let (mut a, mut b) = (r.to_vec(), r.to_vec());
        full.solve(&mut a, d);
        reduced.solve(&mut b, d);
        for (i, (u, v)) in a.iter().zip(&b).enumerate() {
            assert!((u - v).abs() < 1e-12 * u.abs().max(1.0), "{i}: {u} vs {v}");
        }
    }

    /// The plant's Jacobian W at the parked state (6 segments, 100 m, uniform 10 m/s) with
    /// its dimension n and n_q.
    fn parked_plant_jacobian() -> (usize, usize, Vec<f64>) {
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
        (n, plant.second_order_dim(), jac)
    }

    /// The plant's stage matrix at the parked state (6 segments, uniform 10 m/s, h = 0.02 s
    /// and 0.002 s) is factored by 3×3 blocks (no multiplier block above the threshold), and
    /// the block solve equals the pivoting dense LU's to 1e-10 relative (rounding). The dense
    /// LU keeps every diagonal pivot there: its band survives (partial pivoting swapped 13 of
    /// its 35 rows).
    #[test]
    fn parked_plant_stage_matrix_factors_by_blocks() {
        let (n, nq, jac) = parked_plant_jacobian();
        let mut st = StageMatrix::new(n, nq);
        st.set_jacobian(&jac);
        let r: Vec<f64> = (0..n).map(|i| ((i * 7) % 5) as f64 - 2.0).collect();
        for h in [0.02, 0.002] {
            let d = 1.0 / (crate::integrate::rosenbrock_tableau::ROS34PW2.gamma * h);
            assert!(st.factor(&jac, d, h));
            assert!(st.blocked, "h = {h}");
            let mut by_blocks = r.clone();
            st.solve(&mut by_blocks, d);
            st.fill_dense(&jac, d, 1.0 / d);
            assert!(st.lu.factor());
            assert_eq!(st.lu.swaps(), 0, "h = {h}");
            st.blocked = false;
            let mut dense = r.clone();
            st.solve(&mut dense, d);
            let scale = dense.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..n {
                assert!(
                    (by_blocks[i] - dense[i]).abs() < 1e-10 * scale,
                    "h = {h}, {i}: {} vs {}",
                    by_blocks[i],
                    dense[i]
                );
            }
        }
    }

    /// W's structure is read once by `set_jacobian` and serves every step size: factoring
    /// the plant's W at 0.02 s, then at 0.002 s, solves bit for bit as a stage matrix that
    /// only ever saw 0.002 s. After a new W (here the same with one velocity block of
    /// the drone row made nonzero: the structure changes) it solves as a fresh one with that W.
    #[test]
    fn structure_of_w_serves_every_step_size() {
        let (n, nq, mut jac) = parked_plant_jacobian();
        let r: Vec<f64> = (0..n).map(|i| ((i * 7) % 5) as f64 - 2.0).collect();
        let d_of = |h: f64| 1.0 / (crate::integrate::rosenbrock_tableau::ROS34PW2.gamma * h);
        let solve_fresh = |jac: &[f64], h: f64| {
            let mut st = StageMatrix::new(n, nq);
            st.set_jacobian(jac);
            assert!(st.factor(jac, d_of(h), h));
            let mut u = r.clone();
            st.solve(&mut u, d_of(h));
            u
        };
        let mut reused = StageMatrix::new(n, nq);
        reused.set_jacobian(&jac);
        assert!(reused.factor(&jac, d_of(0.02), 0.02));
        assert!(reused.factor(&jac, d_of(0.002), 0.002));
        let mut u = r.clone();
        reused.solve(&mut u, d_of(0.002));
        assert_eq!(u, solve_fresh(&jac, 0.002));
        // Drone velocity row (block 10) against the tether's first particle (block 0): zero
        // in the plant's W.
        let row = nq + 3 * 10;
        assert!(jac[row * n + nq] == 0.0 && jac[row * n] == 0.0);
        jac[row * n + nq] = -3.0;
        jac[(row + 1) * n + 1] = 2.0;
        reused.set_jacobian(&jac);
        assert!(reused.factor(&jac, d_of(0.002), 0.002));
        let mut v = r.clone();
        reused.solve(&mut v, d_of(0.002));
        assert_eq!(v, solve_fresh(&jac, 0.002));
        assert_ne!(u, v);
    }

    /// Two points (n = 12, n_q = 6) whose first velocity block is nearly cancelled by d
    /// (W_vv,00 = 0.99 I at d = 1, no stiffness) while the second couples to it with −I: the multiplier
    /// block has ∞-norm 100 > 1/τ, so the block factorisation refuses, the pivoting dense LU
    /// takes over (it swaps rows), and the solve equals the unreduced full-size one to 1e-12
    /// relative (rounding).
    #[test]
    fn refused_block_factorisation_falls_back_to_pivoting() {
        let (n, nq) = (12, 6);
        let mut jac = vec![0.0; n * n];
        for i in 0..nq {
            jac[i * n + nq + i] = 1.0;
        }
        for i in 0..3 {
            jac[(nq + 3 + i) * n + 3 + i] = -0.5;
            jac[(nq + i) * n + nq + i] = 0.99;
            jac[(nq + 3 + i) * n + nq + i] = -1.0;
            jac[(nq + 3 + i) * n + nq + 3 + i] = 0.2;
        }
        let (h, d) = (1.0 / 0.435_866_521_508_459, 1.0);
        let mut red = StageMatrix::new(n, nq);
        red.set_jacobian(&jac);
        assert!(red.factor(&jac, d, h));
        assert!(!red.blocked);
        assert!(red.lu.swaps() > 0);
        let mut full = StageMatrix::new(n, 0);
        full.set_jacobian(&jac);
        assert!(full.factor(&jac, d, h));
        let r: Vec<f64> = (0..n).map(|i| i as f64 - 4.0).collect();
        assert_same_solve(&mut full, &mut red, &r, d);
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
        full.set_jacobian(&jac);
        red.set_jacobian(&jac);
        assert!(full.factor(&jac, d, h) && red.factor(&jac, d, h));
        assert_same_solve(&mut full, &mut red, &r, d);
    }
}
