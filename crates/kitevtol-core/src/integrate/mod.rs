//! ODE integrators behind one trait, for the plant and for test problems with known answers.

/// A first-order system ẋ = f(t, x) of fixed dimension.
///
/// `rhs` is a pure function of its arguments (no hidden state) and must not allocate: it is
/// the hot path of every simulation.
pub trait OdeSystem {
    /// Number of state variables.
    fn dim(&self) -> usize;
    /// Writes ẋ = f(t, x) into `dx` (`x.len() == dx.len() == self.dim()`).
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]);
}
