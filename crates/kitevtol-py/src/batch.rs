//! Batches of scenario runs across the boundary (`kitevtol_core::batch`): the jobs come in
//! as JSON text (configuration and `ScenarioOptions`) with their sweep seed and key, run on
//! a rayon pool with the GIL released, and go back to Python as flat dicts, a list at a time,
//! through a callback, as soon as they finish.
//!
//! The pool works on its own thread; the calling thread waits for records without the GIL
//! and at most every `SIGNAL_CHECK_INTERVAL` re-attaches to hand the records finished so far
//! to `on_records` and to let Python run its signal handlers. Ctrl-C (KeyboardInterrupt), or
//! an exception raised by `on_records`, sets the batch's stop flag: runs in flight end at
//! their next control sample, the others never start, and the exception propagates once
//! the pool is idle. Records not yet handed over by then are dropped (their runs are not
//! finished for the caller).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

use crate::config::parse;
use crate::errors::{SIGNAL_CHECK_INTERVAL, to_py};
use crate::scenario::put_series;
use kitevtol_core::Error;
use kitevtol_core::batch::{Job, Outcome, Record, run_batch as core_run_batch};
use kitevtol_core::scenario::{Metrics, Scenario, ScenarioOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The names of the metrics in a record, in their fixed order.
#[pyfunction]
pub fn batch_metric_names() -> Vec<&'static str> {
    Metrics::new(0.0)
        .named()
        .iter()
        .map(|(name, _)| *name)
        .collect()
}

/// Runs `jobs`, each `(config_json, scenario, options_json, sweep_seed, key)`, on `threads`
/// threads (0: one per core); calls `on_records(list)` with the records finished since the
/// last call. Every job is parsed and validated before the first run (ConfigError naming the
/// field, with the job's index). A record is a dict: `index`, `turbulence_seed`, `success`,
/// `reason` (`"error"` for a run that ended in an error), `message`, `t_end` [s],
/// `wall_time` [s] and one entry per metric (`None`: did not happen, or errored); with
/// `series`, a run that finished also has `series`, a dict of its recorded columns as
/// `run_scenario` returns them. Returns the number of records handed over.
#[pyfunction]
#[pyo3(signature = (jobs, on_records, threads = 0, series = false))]
pub fn run_batch(
    py: Python<'_>,
    jobs: Vec<(String, String, String, u64, String)>,
    on_records: Py<PyAny>,
    threads: usize,
    series: bool,
) -> PyResult<usize> {
    let jobs = jobs
        .into_iter()
        .enumerate()
        .map(|(i, (config, scenario, options, sweep_seed, key))| {
            job(&config, &scenario, &options, sweep_seed, key, series)
                .map_err(|e| with_index(py, e, i))
        })
        .collect::<PyResult<Vec<Job>>>()?;
    let stop = AtomicBool::new(false);
    let mut failure: Option<PyErr> = None;
    let mut delivered = 0usize;
    let outcome = py.detach(|| {
        let (tx, rx) = mpsc::channel::<Record>();
        std::thread::scope(|scope| {
            let pool = scope.spawn(|| {
                let tx = tx;
                core_run_batch(&jobs, threads, &stop, &|r| {
                    // The receiver lives until the pool ends: a send cannot fail.
                    let _ = tx.send(r);
                })
            });
            let mut pending: Vec<Record> = Vec::new();
            loop {
                let open = match rx.recv_timeout(SIGNAL_CHECK_INTERVAL) {
                    Ok(r) => {
                        pending.push(r);
                        pending.extend(rx.try_iter());
                        true
                    }
                    Err(mpsc::RecvTimeoutError::Timeout) => true,
                    Err(mpsc::RecvTimeoutError::Disconnected) => false,
                };
                if failure.is_none() {
                    let handed = Python::attach(|py| {
                        if !pending.is_empty() {
                            let list = PyList::empty(py);
                            for r in pending.drain(..) {
                                list.append(record(py, r)?)?;
                            }
                            on_records.call1(py, (list,))?;
                        }
                        py.check_signals()
                    });
                    match handed {
                        Ok(()) => delivered += pending.len(),
                        Err(e) => {
                            failure = Some(e);
                            stop.store(true, Ordering::Relaxed);
                        }
                    }
                }
                pending.clear();
                if !open {
                    break;
                }
            }
            pool.join()
                .unwrap_or_else(|_| Err(Error::Io("the batch's pool thread panicked".into())))
        })
    });
    if let Some(e) = failure {
        return Err(e);
    }
    outcome.map_err(to_py)?;
    Ok(delivered)
}

/// One job from its JSON parts, validated.
fn job(
    config: &str,
    scenario: &str,
    options: &str,
    sweep_seed: u64,
    key: String,
    keep_series: bool,
) -> PyResult<Job> {
    let scenario = Scenario::from_name(scenario).map_err(to_py)?;
    Ok(Job {
        config: parse(config)?,
        scenario,
        options: ScenarioOptions::from_json_str(scenario, options).map_err(to_py)?,
        sweep_seed,
        key,
        keep_series,
    })
}

/// `err` with "job i: " in front of its message (its class and attributes kept).
fn with_index(py: Python<'_>, err: PyErr, index: usize) -> PyErr {
    let value = err.value(py);
    let message = format!("job {index}: {value}");
    // An exception instance takes any `args`; should it refuse, the message stays as it was.
    let _ = value.setattr("args", (message,));
    err
}

/// A record as a flat dict (its series, if kept, moved into numpy arrays).
fn record(py: Python<'_>, r: Record) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("index", r.index)?;
    d.set_item("turbulence_seed", r.turbulence_seed)?;
    match r.outcome {
        Outcome::Finished(s) => {
            d.set_item("success", s.verdict.success())?;
            d.set_item("reason", s.verdict.reason())?;
            d.set_item("message", &s.verdict.message)?;
            d.set_item("t_end", s.verdict.t)?;
            d.set_item("wall_time", s.wall_time)?;
            // An infinity is an extremum over no sample: `None`, as in `run_scenario`.
            for (name, value) in s.metrics.named() {
                d.set_item(name, value.filter(|x| !x.is_infinite()))?;
            }
            if let Some(kept) = s.series {
                let columns = PyDict::new(py);
                put_series(py, &columns, kept.series, kept.point_names)?;
                d.set_item("series", columns)?;
            }
        }
        Outcome::Errored(message) => {
            d.set_item("success", false)?;
            d.set_item("reason", "error")?;
            d.set_item("message", message)?;
            d.set_item("t_end", py.None())?;
            d.set_item("wall_time", py.None())?;
            for name in batch_metric_names() {
                d.set_item(name, py.None())?;
            }
        }
    }
    Ok(d)
}
