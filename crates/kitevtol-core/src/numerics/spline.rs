//! Not-a-knot cubic interpolating spline (the same spline as SciPy's
//! `CubicSpline(bc_type="not-a-knot")`); the kite's polar tables are interpolated with it
//! (docs/model.md).

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// A cubic spline through `(x_i, y_i)`, stored as one cubic per interval in local
/// coordinates: `y = a + b t + c t² + d t³`, `t = x − x_i`. Outside the table the end
/// cubics are extrapolated.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    coeffs: Vec<[f64; 4]>,
}

impl CubicSpline {
    /// Builds the not-a-knot spline. `x` must be finite and strictly increasing with at least
    /// four points, `y` finite and of the same length; `field` names the table in errors.
    pub fn not_a_knot(field: &str, x: &[f64], y: &[f64]) -> Result<Self> {
        validate_table(field, x, y)?;
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        // Unknowns: second derivatives M_i at the knots. Interior rows: continuity of the
        // first derivative; first and last rows: continuity of the third derivative at x_1
        // and x_{n-2} (not-a-knot). Tables are small, so a dense LU solve is simplest.
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut rhs = DVector::<f64>::zeros(n);
        a[(0, 0)] = h[1];
        a[(0, 1)] = -(h[0] + h[1]);
        a[(0, 2)] = h[0];
        for i in 1..n - 1 {
            a[(i, i - 1)] = h[i - 1];
            a[(i, i)] = 2.0 * (h[i - 1] + h[i]);
            a[(i, i + 1)] = h[i];
            rhs[i] = 6.0 * (slope[i] - slope[i - 1]);
        }
        a[(n - 1, n - 3)] = h[n - 2];
        a[(n - 1, n - 2)] = -(h[n - 3] + h[n - 2]);
        a[(n - 1, n - 1)] = h[n - 3];
        let m = a.lu().solve(&rhs).ok_or_else(|| {
            Error::config(field, "table", "a table whose spline system is regular")
        })?;
        let coeffs = (0..n - 1)
            .map(|i| {
                let b = slope[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
                [y[i], b, 0.5 * m[i], (m[i + 1] - m[i]) / (6.0 * h[i])]
            })
            .collect();
        Ok(Self {
            knots: x.to_vec(),
            coeffs,
        })
    }

    /// Value of the spline at `x`.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let i = self.interval(x);
        let t = x - self.knots[i];
        let [a, b, c, d] = self.coeffs[i];
        a + t * (b + t * (c + t * d))
    }

    /// First derivative of the spline at `x`.
    #[inline]
    pub fn derivative(&self, x: f64) -> f64 {
        let i = self.interval(x);
        let t = x - self.knots[i];
        let [_, b, c, d] = self.coeffs[i];
        b + t * (2.0 * c + t * 3.0 * d)
    }

    /// Index of the interval holding `x` (end intervals beyond the table).
    #[inline]
    fn interval(&self, x: f64) -> usize {
        let last = self.coeffs.len() - 1;
        // partition_point: number of interior knots <= x.
        self.knots[1..=last].partition_point(|&k| k <= x)
    }
}

/// Checks that a table has as many abscissae as values and at least the four points a
/// not-a-knot spline needs; `field` names the table in the error.
pub(crate) fn check_table_shape(field: &str, x: &[f64], y: &[f64]) -> Result<()> {
    if x.len() != y.len() {
        return Err(Error::config(
            field,
            format!("{} angles and {} values", x.len(), y.len()),
            "tables of equal length",
        ));
    }
    if x.len() < 4 {
        return Err(Error::config(
            field,
            format!("{} points", x.len()),
            "at least 4 points",
        ));
    }
    Ok(())
}

fn validate_table(field: &str, x: &[f64], y: &[f64]) -> Result<()> {
    check_table_shape(field, x, y)?;
    if let Some(v) = x.iter().chain(y).find(|v| !v.is_finite()) {
        return Err(Error::config(field, v, "finite numbers"));
    }
    if let Some(w) = x.windows(2).find(|w| w[1] <= w[0]) {
        return Err(Error::config(
            field,
            format!("[.., {}, {}, ..]", w[0], w[1]),
            "strictly increasing angles",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_exactly() {
        // A not-a-knot spline through samples of a cubic is that cubic.
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.25 * x * x * x;
        let x = [-2.0, -1.2, 0.0, 0.7, 1.5, 3.0];
        let y: Vec<f64> = x.iter().map(|&v| f(v)).collect();
        let s = CubicSpline::not_a_knot("t", &x, &y).unwrap();
        for v in [-3.0, -1.9, -0.5, 0.3, 1.1, 2.2, 4.0] {
            assert!((s.eval(v) - f(v)).abs() < 1e-12, "at {v}");
            let df = -2.0 + v - 0.75 * v * v;
            assert!((s.derivative(v) - df).abs() < 1e-11, "derivative at {v}");
        }
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(CubicSpline::not_a_knot("t", &[0.0, 1.0, 2.0], &[0.0; 3]).is_err());
        assert!(CubicSpline::not_a_knot("t", &[0.0, 2.0, 1.0, 3.0], &[0.0; 4]).is_err());
        assert!(
            CubicSpline::not_a_knot("t", &[0.0, 1.0, 2.0, 3.0], &[0.0, f64::NAN, 0.0, 0.0])
                .is_err()
        );
        assert!(CubicSpline::not_a_knot("t", &[0.0, 1.0, 2.0, 3.0], &[0.0; 5]).is_err());
    }
}
