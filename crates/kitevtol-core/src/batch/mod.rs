//! Batches of scenario runs (docs/batches.md): many [`Job`]s run on a rayon pool, each run's
//! turbulence seed derived from the sweep's seed and the run's parameters
//! ([`run_seed`]), so that a run gives the same bits whatever the thread count, the order of
//! the runs or the machine that runs it. Results stream out one [`Record`] per finished run
//! (verdict and metrics, no time series), and the memory a finished run freed goes back to the
//! system ([`heap`]), so the memory a batch holds does not grow with its length.

mod heap;
mod job;
mod pool;
mod seed;

pub use job::{Job, KeptSeries, Outcome, Record, Summary};
pub use pool::run_batch;
pub use seed::run_seed;
