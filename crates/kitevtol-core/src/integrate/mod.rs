//! ODE integrators behind one trait, for the plant and for test problems with known answers.
//!
//! Methods (chosen by [`IntegratorOptions::method`]): Dormand-Prince 5(4) and Bogacki-Shampine
//! 3(2) (explicit, adaptive, dense output) and, for stiff problems, the linearly implicit
//! Rosenbrock-W methods ROS34PW2 and ROS34PRW (order 3(2)) and the Rosenbrock methods Rodas4P
//! (4(3)) and Rodas5P (5(4)), whose error estimates are L-stable. One [`Integrator`] drives any of them: [`Integrator::advance_to`] for a
//! control loop with inputs held between samples, [`integrate`] for output on a fixed grid,
//! both with [`Events`] located on the dense output.

mod block_lu;
mod driver;
mod events;
mod explicit;
mod lu;
mod options;
mod rosenbrock;
pub mod rosenbrock_tableau;
mod stage_matrix;
mod step_control;
mod stepper;
pub mod tableau;
pub mod test_problems;

pub use driver::{Integrator, Solution, Stop, integrate};
pub use events::{Direction, Event, EventHit, Events};
pub use options::{IntegratorOptions, Method};
pub use stepper::Stats;

/// A first-order system ẋ = f(t, x) of fixed dimension.
///
/// `rhs` is a pure function of its arguments (no hidden state) and must not allocate: it is
/// the hot path of every simulation.
pub trait OdeSystem {
    /// Number of state variables.
    fn dim(&self) -> usize;
    /// Writes ẋ = f(t, x) into `dx` (`x.len() == dx.len() == self.dim()`).
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]);

    /// Writes the Jacobian ∂f/∂x at (t, x) into `jac`, row-major (`jac[i·n + j] = ∂f_i/∂x_j`,
    /// n = `dim()`), given `fx = f(t, x)`; `scratch` holds 2n numbers. Returns the number of
    /// `rhs` calls made. The default is forward differences (n calls); override it with an
    /// analytic Jacobian when you have one (the stiff integrator only needs an approximation).
    /// On entry `jac` holds zeros or what the previous call wrote (the integrator keeps its
    /// buffer and zeroes it at a reset: give an integrator another system only after
    /// [`Integrator::reset`]), so an implementation may leave the entries that are zero at
    /// every state as they are.
    fn jacobian(&self, t: f64, x: &[f64], fx: &[f64], jac: &mut [f64], scratch: &mut [f64]) -> u64 {
        forward_difference_jacobian(self, t, x, fx, jac, scratch)
    }

    /// Number n_q of leading position coordinates whose derivatives are the next n_q states
    /// (`dx[i] = x[n_q + i]` exactly for i < n_q), 0 (the default) for no such structure. With
    /// n_q > 0 the stiff integrator solves systems of size n − n_q instead of n (same results
    /// up to rounding; measured ~2× cheaper solves and ~7× cheaper LUs at n_q = n/2).
    fn second_order_dim(&self) -> usize {
        0
    }
}

/// Finite-difference perturbation of a state component, δ_j = √(ε·max(10⁻⁵, |x_j|)) as in
/// Hairer and Wanner's RADAU5 (shared by every finite-difference Jacobian, so that grouped
/// ones equal the dense one bit for bit).
#[inline]
pub fn fd_step(x_j: f64) -> f64 {
    (f64::EPSILON * x_j.abs().max(1e-5)).sqrt()
}

/// Forward-difference Jacobian, column j perturbed by [`fd_step`]. Layout and arguments as
/// [`OdeSystem::jacobian`].
pub fn forward_difference_jacobian<S: OdeSystem + ?Sized>(
    sys: &S,
    t: f64,
    x: &[f64],
    fx: &[f64],
    jac: &mut [f64],
    scratch: &mut [f64],
) -> u64 {
    let n = x.len();
    let (xp, fp) = scratch.split_at_mut(n);
    let fp = &mut fp[..n];
    xp.copy_from_slice(x);
    for j in 0..n {
        let delta = fd_step(x[j]);
        let xj = x[j];
        xp[j] = xj + delta;
        let d = xp[j] - xj;
        sys.rhs(t, xp, fp);
        xp[j] = xj;
        for i in 0..n {
            jac[i * n + j] = (fp[i] - fx[i]) / d;
        }
    }
    n as u64
}
