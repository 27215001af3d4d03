//! Block LU of a matrix made of 3×3 blocks (one per point of a mechanical system) bordered
//! by a few scalar rows and columns, for the stage matrices of the stiff integrator.
//!
//! M = [A B; C D] with A of nb × nb blocks of 3×3 and D of nz × nz. A is factored block by
//! block without pivoting (right-looking, skipping zero blocks: a tether chain stays block
//! tridiagonal, the kite's points one dense 5×5-block corner); the border goes through the
//! Schur complement S = D − C A⁻¹ B, factored by [`DenseLu`]. Every block product is a fixed
//! 3×3 one the compiler unrolls: no loop over short, varying column runs as in the scalar
//! sparse LU, which spent ~8 000 instructions per stage solve of the plant (6 segments).
//!
//! Without pivoting the factorisation is only accepted when every multiplier block
//! L_ik = A_ik A_kk⁻¹ has ∞-norm at most 1/[`PIVOT_THRESHOLD`], the bound threshold pivoting
//! keeps for scalar multipliers: the entries then grow at most (1 + 1/τ)-fold per elimination
//! step. Otherwise [`factor`](BlockLu::factor) returns `false` and the caller falls back to
//! the pivoting [`DenseLu`].

use super::lu::{DenseLu, PIVOT_THRESHOLD};
use nalgebra::{Matrix3, Vector3};

/// The factors of M, preallocated for one size.
#[derive(Debug, Clone)]
pub struct BlockLu {
    nb: usize,
    nz: usize,
    /// The blocks of A, row-major by block ((i, j) at i·nb + j); after `factor`, the
    /// multipliers L_ik below the diagonal and U on and above it.
    blocks: Vec<Matrix3<f64>>,
    /// Which blocks are (structurally) nonzero, with the fill of the elimination.
    nonzero: Vec<bool>,
    /// U_kk⁻¹.
    inv_diag: Vec<Matrix3<f64>>,
    /// The nonzero L_ik (i, k, L_ik), i > k, in order of k: the forward substitution.
    lower: Vec<(usize, usize, Matrix3<f64>)>,
    /// The nonzero U_kj (k, j, U_kj), j > k, in order of decreasing k: the back substitution.
    upper: Vec<(usize, usize, Matrix3<f64>)>,
    /// A⁻¹ B, column-major (3 nb × nz).
    a_inv_b: Vec<f64>,
    /// C, row-major (nz × 3 nb).
    c: Vec<f64>,
    /// The nonzero range of each row of C (the border rows of a mechanical system often do
    /// not depend on the velocities at all).
    c_range: Vec<(usize, usize)>,
    /// The Schur complement D − C A⁻¹ B.
    schur: DenseLu,
}

/// [lo, hi): the entries of `row` outside this range are exactly zero (lo = hi when all are).
pub(crate) fn nonzero_range(row: &[f64]) -> (usize, usize) {
    let lo = row.iter().position(|v| *v != 0.0).unwrap_or(row.len());
    let hi = row.iter().rposition(|v| *v != 0.0).map_or(lo, |c| c + 1);
    (lo, hi)
}

/// ‖m‖∞, the largest row sum of absolute values.
fn norm_inf(m: &Matrix3<f64>) -> f64 {
    (0..3)
        .map(|r| m.row(r).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

impl BlockLu {
    /// Storage for matrices of nb × nb blocks and nz border rows and columns.
    pub fn new(nb: usize, nz: usize) -> Self {
        BlockLu {
            nb,
            nz,
            blocks: vec![Matrix3::zeros(); nb * nb],
            nonzero: vec![false; nb * nb],
            inv_diag: vec![Matrix3::zeros(); nb],
            lower: Vec::with_capacity(nb * nb),
            upper: Vec::with_capacity(nb * nb),
            a_inv_b: vec![0.0; 3 * nb * nz],
            c: vec![0.0; 3 * nb * nz],
            c_range: vec![(0, 0); nz],
            schur: DenseLu::with_border(nz, 0),
        }
    }

    /// Factors M, given its 3×3 blocks `block(i, j)` of A (`None` for a zero block) and its
    /// border entries `entry(r, c)` (r or c ≥ 3 nb). Returns `false` when a pivot block is
    /// singular or its inverse not finite, a multiplier block is not finite or exceeds the
    /// threshold, a block of U is not finite, or [`DenseLu::factor`] of the Schur complement
    /// fails (then nothing from this call may be used).
    pub fn factor(
        &mut self,
        block: impl Fn(usize, usize) -> Option<Matrix3<f64>>,
        entry: impl Fn(usize, usize) -> f64,
    ) -> bool {
        let (nb, nz) = (self.nb, self.nz);
        // A zero block is only marked: its storage is written when fill-in reaches it.
        for i in 0..nb {
            for j in 0..nb {
                let b = block(i, j);
                self.nonzero[i * nb + j] = b.is_some();
                if let Some(b) = b {
                    self.blocks[i * nb + j] = b;
                }
            }
        }
        for k in 0..nb {
            let Some(inv) = self.blocks[k * nb + k].try_inverse() else {
                return false;
            };
            if !inv.iter().all(|v| v.is_finite()) {
                return false;
            }
            self.inv_diag[k] = inv;
            for i in k + 1..nb {
                if !self.nonzero[i * nb + k] {
                    continue;
                }
                let l = self.blocks[i * nb + k] * inv;
                // (`norm_inf` alone would pass a NaN: `f64::max` ignores it.)
                let within =
                    l.iter().all(|v| v.is_finite()) && norm_inf(&l) <= 1.0 / PIVOT_THRESHOLD;
                if !within {
                    return false;
                }
                self.blocks[i * nb + k] = l;
                for j in k + 1..nb {
                    if self.nonzero[k * nb + j] {
                        let update = l * self.blocks[k * nb + j];
                        let ij = i * nb + j;
                        if self.nonzero[ij] {
                            self.blocks[ij] -= update;
                        } else {
                            self.blocks[ij] = -update;
                            self.nonzero[ij] = true;
                        }
                    }
                }
            }
        }
        self.lower.clear();
        self.upper.clear();
        for k in 0..nb {
            self.lower.extend(
                (k + 1..nb)
                    .filter(|&i| self.nonzero[i * nb + k])
                    .map(|i| (i, k, self.blocks[i * nb + k])),
            );
        }
        for k in (0..nb).rev() {
            self.upper.extend(
                (k + 1..nb)
                    .filter(|&j| self.nonzero[k * nb + j])
                    .map(|j| (k, j, self.blocks[k * nb + j])),
            );
        }
        // The multipliers were checked above; U's off-diagonal blocks are not otherwise looked
        // at before a solve (without a border nothing else would catch a NaN there).
        let finite = |b: &Matrix3<f64>| b.iter().all(|v| v.is_finite());
        if !self.upper.iter().all(|(_, _, b)| finite(b)) {
            return false;
        }
        if nz == 0 {
            return true;
        }
        let na = 3 * nb;
        for (c, col) in self.a_inv_b.chunks_exact_mut(na).enumerate() {
            for (r, v) in col.iter_mut().enumerate() {
                *v = entry(r, na + c);
            }
        }
        let mut x = std::mem::take(&mut self.a_inv_b);
        for col in x.chunks_exact_mut(na) {
            if col.iter().any(|v| *v != 0.0) {
                self.solve_blocks(col);
            }
        }
        self.a_inv_b = x;
        for (r, (row, range)) in self
            .c
            .chunks_exact_mut(na)
            .zip(&mut self.c_range)
            .enumerate()
        {
            for (j, v) in row.iter_mut().enumerate() {
                *v = entry(na + r, j);
            }
            *range = nonzero_range(row);
        }
        let s = self.schur.matrix_mut();
        for c in 0..nz {
            let x = &self.a_inv_b[c * na..(c + 1) * na];
            for (r, row) in self.c.chunks_exact(na).enumerate() {
                let cx: f64 = row.iter().zip(x).map(|(p, q)| p * q).sum();
                s[c * nz + r] = entry(na + r, na + c) - cx;
            }
        }
        self.schur.factor()
    }

    /// Solves A y = b in place for the block part (b of length 3 nb).
    fn solve_blocks(&self, b: &mut [f64]) {
        let (b3, _) = b.as_chunks_mut::<3>();
        for (i, k, l) in &self.lower {
            let v = Vector3::from(b3[*i]) - l * Vector3::from(b3[*k]);
            b3[*i] = v.into();
        }
        // Row k is final once every U_kj x_j (j > k) is subtracted; `upper` lists them by
        // decreasing k, so x_k = U_kk⁻¹ b_k is due when the next entry belongs to a lower row.
        let mut next = self.upper.iter().peekable();
        for (k, inv) in self.inv_diag.iter().enumerate().rev() {
            let mut v = Vector3::from(b3[k]);
            while let Some((_, j, u)) = next.next_if(|(r, _, _)| *r == k) {
                v -= u * Vector3::from(b3[*j]);
            }
            b3[k] = (inv * v).into();
        }
    }

    /// Solves M x = b in place (`b` becomes x), with the factors from [`factor`](Self::factor).
    pub fn solve(&self, b: &mut [f64]) {
        let na = 3 * self.nb;
        let (ba, bz) = b.split_at_mut(na);
        self.solve_blocks(ba);
        if self.nz == 0 {
            return;
        }
        for ((z, row), &(lo, hi)) in bz
            .iter_mut()
            .zip(self.c.chunks_exact(na))
            .zip(&self.c_range)
        {
            *z -= row[lo..hi]
                .iter()
                .zip(&ba[lo..hi])
                .map(|(p, q)| p * q)
                .sum::<f64>();
        }
        self.schur.solve(bz);
        for (zc, col) in bz.iter().zip(self.a_inv_b.chunks_exact(na)) {
            if *zc != 0.0 {
                for (x, v) in ba.iter_mut().zip(col) {
                    *x -= zc * v;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Factors a dense matrix through the block interface (a block is zero when all its
    /// entries are).
    fn factor_dense(lu: &mut BlockLu, a: &nalgebra::DMatrix<f64>) -> bool {
        let block = |i: usize, j: usize| {
            let b = Matrix3::from_fn(|r, c| a[(3 * i + r, 3 * j + c)]);
            b.iter().any(|v| *v != 0.0).then_some(b)
        };
        lu.factor(block, |r, c| a[(r, c)])
    }

    /// The factored `lu` solves a x = b, b_i = `rhs(i)`, like nalgebra's pivoting LU to 1e-12
    /// of the largest |x_i| (the test matrices are well conditioned; this is rounding).
    fn assert_solves_like_nalgebra(
        lu: &BlockLu,
        a: &nalgebra::DMatrix<f64>,
        rhs: impl Fn(usize) -> f64,
    ) {
        let b = nalgebra::DVector::from_fn(a.nrows(), |i, _| rhs(i));
        let mut x: Vec<f64> = b.iter().copied().collect();
        lu.solve(&mut x);
        let x_ref = a.clone().lu().solve(&b).unwrap();
        for (i, (u, v)) in x.iter().zip(x_ref.iter()).enumerate() {
            assert!((u - v).abs() < 1e-12 * x_ref.amax(), "{i}: {u} vs {v}");
        }
    }

    /// A block-tridiagonal 4-block matrix with a dense 2-block corner and 2 border rows and
    /// columns, diagonally dominant: the block LU solves it like nalgebra's pivoting LU to
    /// 1e-12 relative (well conditioned; this is rounding).
    #[test]
    fn solves_like_nalgebra() {
        let (nb, nz) = (4, 2);
        let m = 3 * nb + nz;
        let a = nalgebra::DMatrix::from_fn(m, m, |i, j| {
            let (bi, bj) = (i / 3, j / 3);
            let v = ((i * 7 + j * 3) % 11) as f64 - 5.0;
            let coupled =
                bi.abs_diff(bj) <= 1 || (bi >= 2 && bj >= 2) || i >= 3 * nb || j >= 3 * nb;
            if i == j {
                40.0
            } else if coupled {
                v
            } else {
                0.0
            }
        });
        let mut lu = BlockLu::new(nb, nz);
        assert!(factor_dense(&mut lu, &a));
        assert_solves_like_nalgebra(&lu, &a, |i| i as f64 - 2.5);
        // Only (1, 0), (2, 1) and (3, 2) below the diagonal: eliminating a block-tridiagonal
        // matrix makes no fill outside the band.
        let pairs: Vec<_> = lu.lower.iter().map(|(i, k, _)| (*i, *k)).collect();
        assert_eq!(pairs, vec![(1, 0), (2, 1), (3, 2)]);
    }

    /// An arrow matrix (first block row and column full, the rest block-diagonal, 4 blocks
    /// and 1 border row and column), diagonally dominant: eliminating the first block fills
    /// every zero block, and the solution still equals nalgebra's to 1e-12 relative, also
    /// after a factorisation of another matrix in the same storage.
    #[test]
    fn fill_in_of_zero_blocks() {
        let (nb, nz) = (4, 1);
        let m = 3 * nb + nz;
        let a = nalgebra::DMatrix::from_fn(m, m, |i, j| {
            let (bi, bj) = (i / 3, j / 3);
            let v = ((i * 5 + j * 7) % 9) as f64 - 4.0;
            if i == j {
                60.0
            } else if bi == bj || bi == 0 || bj == 0 || i >= 3 * nb || j >= 3 * nb {
                v
            } else {
                0.0
            }
        });
        let mut lu = BlockLu::new(nb, nz);
        // A full matrix first, so that stale blocks would show if fill-in reused them.
        let full = nalgebra::DMatrix::from_fn(m, m, |i, j| if i == j { 60.0 } else { 1.0 });
        assert!(factor_dense(&mut lu, &full));
        assert!(factor_dense(&mut lu, &a));
        let filled = (0..nb * nb).filter(|&ij| lu.nonzero[ij]).count();
        assert_eq!(filled, nb * nb);
        assert_solves_like_nalgebra(&lu, &a, |i| 1.5 - i as f64);
    }

    /// A NaN above or below the diagonal with no border (nothing else would see it): refused.
    #[test]
    fn refuses_non_finite_off_diagonal_blocks() {
        for (r, c) in [(0, 4), (4, 0)] {
            let mut a = nalgebra::DMatrix::<f64>::identity(6, 6);
            a[(r, c)] = f64::NAN;
            let mut lu = BlockLu::new(2, 0);
            assert!(!factor_dense(&mut lu, &a), "NaN at ({r}, {c})");
            a[(r, c)] = 0.5;
            assert!(factor_dense(&mut lu, &a));
        }
    }

    /// A weak first diagonal block (multiplier ∞-norm above 1/τ = 10) is refused, so the
    /// caller can pivot; a singular one too.
    #[test]
    fn refuses_large_multipliers_and_singular_blocks() {
        let m = 6;
        let mut a = nalgebra::DMatrix::<f64>::identity(m, m);
        a[(3, 0)] = 20.0;
        let mut lu = BlockLu::new(2, 0);
        assert!(!factor_dense(&mut lu, &a));
        a[(3, 0)] = 5.0;
        assert!(factor_dense(&mut lu, &a));
        a[(0, 0)] = 0.0;
        a[(3, 0)] = 0.0;
        assert!(!factor_dense(&mut lu, &a));
    }
}
