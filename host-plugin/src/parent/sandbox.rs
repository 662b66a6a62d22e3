//! The sandbox: one long-lived child per species that evaluates whole
//! generations, with deadlines, restarts and blame on the individual in
//! flight (one message per batch each way).

use std::{
    path::{Path, PathBuf},
    sync::Mutex,
    time::{Duration, Instant},
};

use super::{probe::handshake, HostProcess, Isolation, Silence};
use crate::{
    protocol::{Attachments, Reply, Request, WireFault},
    Fault, Job, Measured,
};

/// A plugin in its own long-lived process, for evaluations: started on
/// first use, restarted after every fault that ended it.
pub struct Sandbox {
    isolation: Isolation,
    file: PathBuf,
    attachments: Attachments,
    host: Mutex<Option<HostProcess>>,
    /// `None`: 5 s plus twice the evaluation's simulated time.
    deadline: Option<Duration>,
}

/// How often a sandbox looks at its child's progress file while a batch
/// runs.
const WATCH_EVERY: Duration = Duration::from_millis(100);

impl std::fmt::Debug for Sandbox {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sandbox").field("file", &self.file).finish()
    }
}

impl Sandbox {
    /// A sandbox for `file` with the fitness plugins of `attachments`;
    /// `deadline` is how long one evaluation may run without any news from
    /// the child before it is stopped.
    pub fn new(
        isolation: &Isolation,
        file: &Path,
        attachments: Attachments,
        deadline: Duration,
    ) -> Self {
        Self {
            isolation: isolation.clone(),
            file: file.to_path_buf(),
            attachments,
            host: Mutex::new(None),
            deadline: Some(deadline),
        }
    }

    /// [`Self::new`] with the default deadline, which follows the clock:
    /// 5 s plus twice the simulated time of the evaluation at hand.
    pub fn scaled(isolation: &Isolation, file: &Path, attachments: Attachments) -> Self {
        Self {
            deadline: None,
            ..Self::new(isolation, file, attachments, Duration::ZERO)
        }
    }

    /// Runs `jobs` in the child on `threads` threads and returns, per job,
    /// what it measured or its fault. A child that crashes or hangs is killed
    /// and restarted; the evaluations that were running when it did are
    /// retried one at a time, so that the fault lands on the individual that
    /// caused it, and every other evaluation keeps its result.
    pub fn evaluate(
        &self,
        jobs: &[Job],
        threads: usize,
        active: &[bool],
    ) -> Vec<Result<Measured, Fault>> {
        let mut results: Vec<Option<Result<Measured, Fault>>> = vec![None; jobs.len()];
        let mut pending: Vec<usize> = (0..jobs.len()).collect();
        // Retried alone after a fault: only these can be blamed.
        let mut suspects: Vec<usize> = Vec::new();
        while !pending.is_empty() || !suspects.is_empty() {
            let (batch, alone) = match suspects.pop() {
                Some(s) => (vec![s], true),
                None => (std::mem::take(&mut pending), false),
            };
            let threads = if alone { 1 } else { threads };
            match self.run_batch(jobs, &batch, threads, active, &mut results) {
                Ok(()) => {}
                Err((silence, in_flight)) => {
                    if alone {
                        results[batch[0]] = Some(Err(Fault::Process {
                            what: format!(
                                "the plugin's process {} while evaluating this individual",
                                silence.describe()
                            ),
                        }));
                    } else {
                        suspects.extend(in_flight.iter().copied());
                        pending = batch
                            .iter()
                            .copied()
                            .filter(|i| results[*i].is_none() && !in_flight.contains(i))
                            .collect();
                    }
                }
            }
        }
        results
            .into_iter()
            .map(|r| {
                r.unwrap_or_else(|| {
                    Err(Fault::Process {
                        what: "the plugin's process never reported this evaluation".into(),
                    })
                })
            })
            .collect()
    }

    /// Runs one batch; on a fault, kills the child and returns how it went
    /// silent and which jobs were in flight.
    #[allow(clippy::type_complexity)]
    fn run_batch(
        &self,
        jobs: &[Job],
        batch: &[usize],
        threads: usize,
        active: &[bool],
        results: &mut [Option<Result<Measured, Fault>>],
    ) -> Result<(), (Silence, Vec<usize>)> {
        let mut guard = self.host.lock().unwrap_or_else(|e| e.into_inner());
        if guard.is_none() {
            let started = |why: String| (Silence::Ended(why), batch.to_vec());
            let mut host =
                HostProcess::start(&self.isolation, &self.file, false, &self.attachments)
                    .map_err(|e| started(format!("could not start ({e})")))?;
            handshake(&mut host, &self.file).map_err(|e| started(e.reason))?;
            *guard = Some(host);
        }
        let Some(host) = guard.as_mut() else {
            return Err((Silence::Ended("did not start".into()), batch.to_vec()));
        };
        let request = Request::Evaluate {
            jobs: batch.iter().map(|&i| jobs[i].clone()).collect(),
            threads,
            active: active.to_vec(),
        };
        let deadline = self.deadline.unwrap_or_else(|| {
            let steps = batch.iter().map(|&i| jobs[i].steps).max().unwrap_or(0);
            let seconds = (steps as f32 * crate::STEP_DT).min(3600.0);
            Duration::from_secs_f32(5.0 + 2.0 * seconds)
        });
        // Each thread's word in the progress file, and since when it has
        // held it: a word held past the deadline is a hung evaluation, and
        // so is a child that shows no change at all for that long.
        let mut watched: Vec<(u64, Instant)> = vec![(0, Instant::now()); threads.max(1)];
        let mut changed = Instant::now();
        let outcome = host.request(&request).and_then(|()| loop {
            match host.next(WATCH_EVERY) {
                Ok(Reply::Evaluated(measured)) if measured.len() == batch.len() => {
                    for (&i, r) in batch.iter().zip(measured) {
                        results[i] = Some(r.map_err(WireFault::into_fault));
                    }
                    break Ok(());
                }
                Ok(other) => break Err(Silence::Garbled(crate::protocol::brief(&other))),
                Err(Silence::TimedOut(_)) => {
                    let now = Instant::now();
                    let words = host.progress().job_words(threads);
                    let mut hung = now.duration_since(changed) > deadline;
                    for (w, (held, since)) in words.into_iter().zip(watched.iter_mut()) {
                        if w != *held {
                            (*held, *since, changed) = (w, now, now);
                        } else if w != 0 && now.duration_since(*since) > deadline {
                            hung = true;
                        }
                    }
                    if hung {
                        break Err(Silence::TimedOut(deadline));
                    }
                }
                Err(silence) => break Err(silence),
            }
        });
        match outcome {
            Ok(()) => Ok(()),
            Err(silence) => {
                // Killed (as it drops) and reaped first: then its progress
                // file says which evaluations were in flight.
                let Some(mut host) = guard.take() else {
                    return Err((silence, batch.to_vec()));
                };
                host.kill();
                let mut in_flight: Vec<usize> = host
                    .progress()
                    .job_words(threads)
                    .into_iter()
                    .filter_map(|w| batch.get(usize::try_from(w.checked_sub(1)?).ok()?))
                    .copied()
                    .collect();
                // Nothing was in flight: the whole batch is suspect.
                if in_flight.is_empty() {
                    in_flight = batch
                        .iter()
                        .copied()
                        .filter(|i| results[*i].is_none())
                        .collect();
                }
                Err((silence, in_flight))
            }
        }
    }
}
