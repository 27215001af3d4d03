//! One run of a batch ([`Job`]) and what comes back from it ([`Record`]).

use super::seed::run_seed;
use crate::SystemConfig;
use crate::scenario::{Metrics, Scenario, ScenarioOptions, Series, Verdict, run_scenario_observed};
use crate::{Error, Result};

/// One run: a scenario on a system with options, and the seed and key its turbulence seed
/// derives from ([`run_seed`]). `options.seed` is ignored: the run uses the derived seed.
#[derive(Debug, Clone)]
pub struct Job {
    /// The system.
    pub config: SystemConfig,
    /// The scenario.
    pub scenario: Scenario,
    /// Its options.
    pub options: ScenarioOptions,
    /// The sweep's seed of this run.
    pub sweep_seed: u64,
    /// The run's parameters as canonical text (the same text for the same parameters).
    pub key: String,
    /// Whether the record carries the run's time series ([`Summary::series`]).
    pub keep_series: bool,
}

/// A run's recorded signals with the names of the points in `series.positions`.
#[derive(Debug, Clone, PartialEq)]
pub struct KeptSeries {
    /// The signals (SI units, radians, W frame).
    pub series: Series,
    /// Names of the points of `series.positions`, in order.
    pub point_names: Vec<String>,
}

/// What a finished run reports: its verdict and metrics, and its time series when the job
/// keeps them.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// How it ended.
    pub verdict: Verdict,
    /// Its metrics.
    pub metrics: Metrics,
    /// Wall time of the run's loop [s] (set-up excluded).
    pub wall_time: f64,
    /// The time series, with [`Job::keep_series`].
    pub series: Option<KeptSeries>,
}

/// How a run ended: with a verdict (success or a physical failure), or with an error (the
/// engine refused or could not start it, or it panicked).
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The run completed to a verdict.
    Finished(Summary),
    /// The run ended in an error, in words.
    Errored(String),
}

/// One run's result, sent as soon as the run ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Index of the job in the batch.
    pub index: usize,
    /// The turbulence seed it ran with.
    pub turbulence_seed: u64,
    /// How it ended.
    pub outcome: Outcome,
}

impl Job {
    /// The turbulence seed of this run.
    pub fn turbulence_seed(&self) -> u64 {
        run_seed(self.sweep_seed, &self.key)
    }

    /// Runs the job; `keep_going` is asked after every control sample and stops the run with
    /// [`Error::Interrupted`] when it returns `false`. Every other error is an
    /// [`Outcome::Errored`].
    pub fn run(&self, keep_going: &mut dyn FnMut(f64) -> bool) -> Result<Outcome> {
        let mut options = self.options.clone();
        options.seed = Some(self.turbulence_seed());
        match run_scenario_observed(&self.config, self.scenario, &options, keep_going) {
            Ok(r) => Ok(Outcome::Finished(Summary {
                verdict: r.verdict,
                metrics: r.metrics,
                wall_time: r.wall_time,
                series: self.keep_series.then_some(KeptSeries {
                    series: r.series,
                    point_names: r.point_names,
                }),
            })),
            Err(e @ Error::Interrupted { .. }) => Err(e),
            Err(e) => Ok(Outcome::Errored(e.to_string())),
        }
    }
}
