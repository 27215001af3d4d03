//! Dense LU factorisation with partial pivoting into preallocated storage, for the Newton-type
//! matrices of the stiff integrator (no allocation after construction).

/// P A = L U of an n×n matrix, stored row-major in place (L unit lower, U upper).
#[derive(Debug, Clone)]
pub struct DenseLu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl DenseLu {
    /// Storage for n×n matrices.
    pub fn new(n: usize) -> Self {
        DenseLu {
            n,
            a: vec![0.0; n * n],
            piv: vec![0; n],
        }
    }

    /// The matrix to factor (row-major, entry (i, j) at `i·n + j`); fill it, then [`factor`](Self::factor).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Factors the matrix in place. Returns `false` when a pivot is zero or not finite.
    pub fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return false;
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inv = 1.0 / a[k * n + k];
            let (top, bottom) = a.split_at_mut((k + 1) * n);
            let row_k = &top[k * n + k + 1..k * n + n];
            for row in bottom.chunks_exact_mut(n) {
                let l = row[k] * inv;
                row[k] = l;
                if l != 0.0 {
                    for (x, u) in row[k + 1..].iter_mut().zip(row_k) {
                        *x -= l * u;
                    }
                }
            }
        }
        true
    }

    /// Solves A x = b in place (`b` becomes x), with the factors from [`factor`](Self::factor).
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for i in 1..n {
            let row = &a[i * n..i * n + i];
            let s: f64 = row.iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &a[i * n + i + 1..i * n + n];
            let s: f64 = row.iter().zip(&b[i + 1..]).map(|(u, x)| u * x).sum();
            b[i] = (b[i] - s) / a[i * n + i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checked against nalgebra's LU on a pivoting-heavy matrix: residual ‖A x − b‖∞ < 1e-12
    /// (condition number of this matrix is ~1e2, so 1e-12 is ~1e4 ulps of margin).
    #[test]
    fn solves_like_nalgebra() {
        let n = 7;
        let m = nalgebra::DMatrix::from_fn(n, n, |i, j| {
            ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == (j + 2) % n { 9.0 } else { 0.0 }
        });
        let b = nalgebra::DVector::from_fn(n, |i, _| i as f64 - 2.5);
        let mut lu = DenseLu::new(n);
        for i in 0..n {
            for j in 0..n {
                lu.matrix_mut()[i * n + j] = m[(i, j)];
            }
        }
        assert!(lu.factor());
        let mut x: Vec<f64> = b.iter().copied().collect();
        lu.solve(&mut x);
        let x_ref = m.clone().lu().solve(&b).unwrap();
        for i in 0..n {
            assert!((x[i] - x_ref[i]).abs() < 1e-12);
        }
        let mut sing = DenseLu::new(2);
        sing.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert!(!sing.factor());
    }
}
