//! Dense LU factorisation with partial pivoting into preallocated storage, for the matrices
//! I/(γh) − W of the stiff integrator (no allocation after construction).
//!
//! Storage is column-major so that both the elimination and the triangular solves are
//! column updates (axpy) on contiguous memory: no floating-point reduction chains, which
//! made a row-major (dot-product) solve ~10× slower at n ≈ 70 (measured with `perf`). The one
//! exception is the few dense border rows of L, each finished by a single dot product with
//! four partial sums (cheaper than touching them from every column).

/// Threshold partial pivoting: the diagonal stays the pivot unless the largest entry below it
/// is more than 1/PIVOT_THRESHOLD times larger (threshold pivoting, as in the sparse solvers
/// MA48 and UMFPACK, Duff, Erisman and Reid, "Direct methods for sparse matrices", §5.4): row
/// swaps would widen the band, and the stage matrices of a mechanical system, M⁻¹ times a
/// nearly symmetric positive definite M/(γh) + C + K·γh, rarely need them. The growth of the
/// entries stays bounded by (1 + 1/PIVOT_THRESHOLD) per elimination step.
pub const PIVOT_THRESHOLD: f64 = 0.1;

/// P A = L U of an n×n matrix, stored column-major in place (L unit lower, U upper).
#[derive(Debug, Clone)]
pub struct DenseLu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
    /// Rows ≥ `band_end` are a dense border (the last rows, e.g. the winch states); above
    /// it, L and U are used only where they are nonzero.
    band_end: usize,
    /// Column j of L is zero in rows [l_end[j], band_end).
    l_end: Vec<usize>,
    /// Column j of U is zero in rows [0, u_start[j]).
    u_start: Vec<usize>,
    /// 1/U_jj: the back substitution multiplies (a division on its critical path per row
    /// made the solve ~2× slower).
    inv_diag: Vec<f64>,
    /// The border rows of L, row-major ((n − band_end) × n): the forward substitution
    /// finishes each border row with one dot product instead of touching it from every column.
    l_border: Vec<f64>,
    /// Whether the last factorisation swapped any rows.
    swapped: bool,
}

/// End of the nonzero run of `col` (rows `from..`) before the border `band_end`: the
/// exclusive index after its last nonzero in [from, band_end), or `from` if there is none;
/// `col.len()` if `from` is already in the border.
fn band_end_of(col: &[f64], from: usize, band_end: usize) -> usize {
    if from >= band_end {
        return col.len();
    }
    col[from..band_end]
        .iter()
        .rposition(|v| *v != 0.0)
        .map_or(from, |r| from + r + 1)
}

impl DenseLu {
    /// Storage for n×n matrices whose last `border` rows are dense and whose other rows are
    /// (possibly) sparse, e.g. a banded mechanical block bordered by a few other states.
    /// Exact zeros are skipped in the elimination and the solves (any matrix is handled;
    /// sparsity only makes it faster): a banded matrix costs O(n b²) and O(n b).
    pub fn with_border(n: usize, border: usize) -> Self {
        DenseLu {
            n,
            a: vec![0.0; n * n],
            piv: vec![0; n],
            band_end: n - border.min(n),
            l_end: vec![n; n],
            u_start: vec![0; n],
            inv_diag: vec![0.0; n],
            l_border: vec![0.0; border.min(n) * n],
            swapped: false,
        }
    }

    /// The matrix to factor, column-major: entry (i, j) at `j·n + i`. Fill it, then
    /// [`factor`](Self::factor).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Factors the matrix in place. Returns `false` when a pivot is zero or not finite.
    pub fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        for k in 0..n {
            let col = &a[k * n..(k + 1) * n];
            let mut p = k;
            let mut best = col[k].abs();
            for (i, v) in col.iter().enumerate().skip(k + 1) {
                if v.abs() > best {
                    best = v.abs();
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return false;
            }
            if col[k].abs() >= PIVOT_THRESHOLD * best {
                p = k;
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(j * n + k, j * n + p);
                }
            }
            let (left, right) = a.split_at_mut((k + 1) * n);
            let col_k = &mut left[k * n..];
            let inv = 1.0 / col_k[k];
            for v in &mut col_k[k + 1..] {
                *v *= inv;
            }
            let e = band_end_of(col_k, k + 1, self.band_end);
            let b = self.band_end.max(e);
            let (l, l_border) = (&col_k[k + 1..e], &col_k[b..]);
            for col_j in right.chunks_exact_mut(n) {
                let ukj = col_j[k];
                if ukj != 0.0 {
                    for (x, li) in col_j[k + 1..e].iter_mut().zip(l) {
                        *x -= ukj * li;
                    }
                    for (x, li) in col_j[b..].iter_mut().zip(l_border) {
                        *x -= ukj * li;
                    }
                }
            }
        }
        for (j, col) in a.chunks_exact(n).enumerate() {
            self.l_end[j] = band_end_of(col, j + 1, self.band_end);
            self.u_start[j] = col[..j].iter().position(|v| *v != 0.0).unwrap_or(j);
            self.inv_diag[j] = 1.0 / col[j];
        }
        let be = self.band_end;
        for (r, row) in (be..n).zip(self.l_border.chunks_exact_mut(n)) {
            for (j, v) in row.iter_mut().enumerate() {
                *v = if j < r { a[j * n + r] } else { 0.0 };
            }
        }
        self.swapped = (0..n).any(|k| self.piv[k] != k);
        true
    }

    /// Elimination steps of the last factorisation that swapped two rows.
    #[cfg(test)]
    pub(crate) fn swaps(&self) -> usize {
        (0..self.n).filter(|&k| self.piv[k] != k).count()
    }

    /// Solves A x = b in place (`b` becomes x), with the factors from [`factor`](Self::factor).
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let be = self.band_end;
        let a = &self.a;
        if self.swapped {
            for k in 0..n {
                b.swap(k, self.piv[k]);
            }
        }
        // Forward substitution: the band rows column by column, then each border row (rows
        // ≥ band_end, fed by every column before it) as one dot product.
        for j in 0..be {
            let bj = b[j];
            if bj != 0.0 {
                let e = self.l_end[j].min(be);
                for (x, l) in b[j + 1..e].iter_mut().zip(&a[j * n + j + 1..j * n + e]) {
                    *x -= bj * l;
                }
            }
        }
        for (r, row) in (be..n).zip(self.l_border.chunks_exact(n)) {
            b[r] -= dot(&row[..r], &b[..r]);
        }
        for j in (0..n).rev() {
            b[j] *= self.inv_diag[j];
            let bj = b[j];
            if bj != 0.0 {
                let s = self.u_start[j];
                let col = &a[j * n + s..j * n + j];
                for (x, u) in b[s..j].iter_mut().zip(col) {
                    *x -= bj * u;
                }
            }
        }
    }
}

/// Σ x_i y_i with four partial sums (independent chains that vectorise).
#[inline]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let (cx, cy) = (x.chunks_exact(4), y.chunks_exact(4));
    let tail: f64 = cx
        .remainder()
        .iter()
        .zip(cy.remainder())
        .map(|(p, q)| p * q)
        .sum();
    let mut acc = [0.0; 4];
    for (p, q) in cx.zip(cy) {
        for l in 0..4 {
            acc[l] += p[l] * q[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Factors `m` with `border` dense rows and solves m x = b for b_i = i − 2.5; returns the
    /// factorisation, x and nalgebra's solution.
    fn solve_both(
        m: &nalgebra::DMatrix<f64>,
        border: usize,
    ) -> (DenseLu, Vec<f64>, nalgebra::DVector<f64>) {
        let n = m.nrows();
        let b = nalgebra::DVector::from_fn(n, |i, _| i as f64 - 2.5);
        let mut lu = DenseLu::with_border(n, border);
        for i in 0..n {
            for j in 0..n {
                lu.matrix_mut()[j * n + i] = m[(i, j)];
            }
        }
        assert!(lu.factor());
        let mut x: Vec<f64> = b.iter().copied().collect();
        lu.solve(&mut x);
        let x_ref = m.clone().lu().solve(&b).unwrap();
        (lu, x, x_ref)
    }

    /// Checked against nalgebra's LU on a pivoting-heavy matrix: residual ‖A x − b‖∞ < 1e-12
    /// (condition number of this matrix is ~1e2, so 1e-12 is ~1e4 ulps of margin).
    #[test]
    fn solves_like_nalgebra() {
        let n = 7;
        let m = nalgebra::DMatrix::from_fn(n, n, |i, j| {
            ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == (j + 2) % n { 9.0 } else { 0.0 }
        });
        let (_, x, x_ref) = solve_both(&m, 0);
        for i in 0..n {
            assert!((x[i] - x_ref[i]).abs() < 1e-12);
        }
        let mut sing = DenseLu::with_border(2, 0);
        sing.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert!(!sing.factor());
    }

    /// A banded matrix (bandwidth 3) with two dense border rows and columns, the diagonal
    /// `diag` and off-diagonal entries in [−5, 5]: the skipping factorisation solves it like
    /// nalgebra (1e-12 relative; the matrices are well conditioned, this is rounding), and
    /// returns at how many elimination steps it swapped rows.
    fn banded_case(diag: f64) -> usize {
        let (n, border) = (20, 2);
        let m = nalgebra::DMatrix::from_fn(n, n, |i, j| {
            let v = ((i * 7 + j * 3) % 11) as f64 - 5.0;
            let v = if i == j { diag } else { v };
            let in_band = i.abs_diff(j) <= 3;
            if in_band || i >= n - border || j >= n - border {
                v
            } else {
                0.0
            }
        });
        let (lu, x, x_ref) = solve_both(&m, border);
        let scale = x_ref.amax();
        for i in 0..n {
            assert!(
                (x[i] - x_ref[i]).abs() < 1e-12 * scale,
                "{i}: {} vs {}",
                x[i],
                x_ref[i]
            );
        }
        lu.swaps()
    }

    /// A weak diagonal (0.3, against off-diagonal entries up to 5) makes threshold pivoting
    /// swap rows; a dominant one (41, more than the sum of the 6 band and 2 border entries of
    /// each band row, at most 5 each) keeps every diagonal pivot and with it the band. At
    /// diagonal 2 threshold pivoting swaps 3 rows where partial pivoting swaps 17 (SciPy's
    /// `lu_factor` on the same matrix; 16 and 0 at 0.3 and 41).
    #[test]
    fn banded_with_border_solves_like_nalgebra() {
        assert!(banded_case(0.3) > 0, "pivoting exercised");
        assert_eq!(banded_case(41.0), 0);
        assert_eq!(banded_case(2.0), 3);
    }
}
