//! The batch loop: jobs on a rayon pool of a given size, one record per finished run handed
//! to a sink as it finishes, a stop flag that ends the batch within one control sample.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::job::{Job, Outcome, Record};
use crate::{Error, Result};

/// Runs `jobs` on a pool of `threads` threads (0: one per core) and calls `sink` with each
/// run's record as soon as it ends, from the worker thread that ran it (in no fixed order),
/// after handing the memory the run freed back to the system ([`super::heap`]).
/// A run that panics is recorded as errored with the panic's message. Once `stop` is set,
/// runs in flight end at their next control sample and the runs not started are skipped;
/// neither is recorded. Returns the number of records sent, or a configuration error when
/// the pool cannot be built.
pub fn run_batch(
    jobs: &[Job],
    threads: usize,
    stop: &AtomicBool,
    sink: &(dyn Fn(Record) + Sync),
) -> Result<usize> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| {
            Error::config(
                "workers",
                threads,
                format!("a thread count the system allows ({e})"),
            )
        })?;
    let sent = pool.install(|| {
        jobs.par_iter()
            .with_max_len(1)
            .enumerate()
            .filter_map(|(index, job)| {
                if stop.load(Ordering::Relaxed) {
                    return None;
                }
                let mut keep_going = |_t: f64| !stop.load(Ordering::Relaxed);
                let outcome = match catch_unwind(AssertUnwindSafe(|| job.run(&mut keep_going))) {
                    Ok(Ok(outcome)) => outcome,
                    Ok(Err(_interrupted)) => return None,
                    Err(panic) => {
                        Outcome::Errored(format!("the run panicked: {}", panic_text(&*panic)))
                    }
                };
                super::heap::release_free_memory();
                sink(Record {
                    index,
                    turbulence_seed: job.turbulence_seed(),
                    outcome,
                });
                Some(())
            })
            .count()
    });
    Ok(sent)
}

/// The message of a panic payload.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "no message".to_owned())
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;

    use super::*;
    use crate::SystemConfig;
    use crate::scenario::{Scenario, ScenarioOptions};

    /// Short mast launches (time limit 8 s) at W20 = 4 and 8 m/s, `seeds` seeds each.
    fn jobs(seeds: u64) -> Vec<Job> {
        let mut out = Vec::new();
        for w20 in [4.0, 8.0] {
            for sweep_seed in 0..seeds {
                let options = ScenarioOptions {
                    w20: Some(w20),
                    time_limit: Some(8.0),
                    ..ScenarioOptions::default()
                };
                out.push(Job {
                    config: SystemConfig::default(),
                    scenario: Scenario::MastLaunch,
                    options,
                    sweep_seed,
                    key: format!("{{\"w20\": {w20:?}}}"),
                    keep_series: false,
                });
            }
        }
        out
    }

    fn collect(jobs: &[Job], threads: usize, stop: &AtomicBool) -> Vec<Record> {
        let records = Mutex::new(Vec::new());
        let sent = run_batch(jobs, threads, stop, &|r| records.lock().unwrap().push(r)).unwrap();
        let mut records = records.into_inner().unwrap();
        assert_eq!(sent, records.len());
        records.sort_by_key(|r| r.index);
        records
    }

    /// The wall time is the one thing that may differ between two runs of the same job.
    fn without_wall_time(mut records: Vec<Record>) -> Vec<Record> {
        for r in &mut records {
            if let Outcome::Finished(s) = &mut r.outcome {
                s.wall_time = 0.0;
            }
        }
        records
    }

    #[test]
    fn same_records_for_one_and_two_threads() {
        let jobs = jobs(3);
        let stop = AtomicBool::new(false);
        let one = without_wall_time(collect(&jobs, 1, &stop));
        let two = without_wall_time(collect(&jobs, 2, &stop));
        assert_eq!(one.len(), jobs.len());
        assert_eq!(one, two);
        // The derived seeds differ between runs, and so does the turbulence they fly in:
        // the peak tether forces of the three W20 = 8 runs are not all equal.
        let peaks: Vec<f64> = one[3..]
            .iter()
            .map(|r| match &r.outcome {
                Outcome::Finished(s) => s.metrics.peak_tether_force,
                Outcome::Errored(e) => panic!("{e}"),
            })
            .collect();
        assert!(peaks[0] != peaks[1] || peaks[1] != peaks[2], "{peaks:?}");
        for (r, job) in one.iter().zip(&jobs) {
            assert_eq!(r.turbulence_seed, job.turbulence_seed());
        }
    }

    #[test]
    fn an_engine_error_is_recorded_and_the_batch_goes_on() {
        let mut jobs = jobs(1);
        // Not validated when built by hand: the run refuses it and the batch records why.
        jobs[0].options.time_limit = Some(-1.0);
        let records = collect(&jobs, 2, &AtomicBool::new(false));
        assert_eq!(records.len(), 2);
        match &records[0].outcome {
            Outcome::Errored(e) => assert!(e.contains("time_limit"), "{e}"),
            other => panic!("expected an error, got {other:?}"),
        }
        assert!(matches!(records[1].outcome, Outcome::Finished(_)));
    }

    /// A job that keeps its series hands back exactly the series of the same scenario run
    /// alone with the job's turbulence seed, and the same summary as without them.
    #[test]
    fn kept_series_are_the_runs_own() {
        let mut jobs = jobs(1);
        jobs.truncate(1);
        let plain = without_wall_time(collect(&jobs, 1, &AtomicBool::new(false)));
        jobs[0].keep_series = true;
        let kept = without_wall_time(collect(&jobs, 1, &AtomicBool::new(false)));
        let (Outcome::Finished(a), Outcome::Finished(b)) = (&plain[0].outcome, &kept[0].outcome)
        else {
            panic!("both runs should finish: {plain:?}");
        };
        assert!(a.series.is_none());
        let kept_series = b.series.clone().expect("series kept");
        assert_eq!((&a.verdict, &a.metrics), (&b.verdict, &b.metrics));
        let mut options = jobs[0].options.clone();
        options.seed = Some(jobs[0].turbulence_seed());
        let alone =
            crate::scenario::run_scenario(&jobs[0].config, jobs[0].scenario, &options).unwrap();
        assert_eq!(kept_series.series, alone.series);
        assert_eq!(kept_series.point_names, alone.point_names);
        // Seconds of a mast launch at W20 = 4 m/s (it falls within its 8 s) at 10 Hz.
        assert!(alone.series.len() > 50, "{} samples", alone.series.len());
    }

    #[test]
    fn a_set_stop_flag_runs_nothing() {
        let records = collect(&jobs(2), 2, &AtomicBool::new(true));
        assert!(records.is_empty());
    }
}
