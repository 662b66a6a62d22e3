//! One job on a worker thread, polled from the interface thread: the
//! clock's evaluation, background evolution, exploration and each export
//! run as a [`Worker`]. The job reports as it goes through its [`Reporter`]
//! (background evolution: a generation at a time), is asked to stop through
//! the same (it decides where it can), and ends with a result.
//!
//! Who calls what: the interface thread starts, polls, stops and joins; the
//! job runs on its own named thread and never touches the session. Dropping
//! a worker asks its job to stop and leaves the thread to end by itself.

use std::{
    sync::{
        atomic::{AtomicBool, Ordering},
        mpsc, Arc,
    },
    thread,
};

/// What a running job has: a channel for its reports and the stop flag.
pub struct Reporter<U> {
    updates: mpsc::Sender<U>,
    stop: Arc<AtomicBool>,
}

impl<U> Reporter<U> {
    /// Sends a report; `false` once nobody listens (the worker was dropped).
    pub fn report(&self, update: U) -> bool {
        self.updates.send(update).is_ok()
    }

    /// Whether the interface asked the job to stop.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// A job on a worker thread that reports `U`s as it goes and ends with a
/// `T`.
pub struct Worker<T, U = ()> {
    handle: Option<thread::JoinHandle<T>>,
    updates: mpsc::Receiver<U>,
    stop: Arc<AtomicBool>,
}

impl<T: Send + 'static, U: Send + 'static> Worker<T, U> {
    /// Starts `job` on a thread named `name`; the error says why the thread
    /// could not start.
    pub fn start(
        name: &str,
        job: impl FnOnce(Reporter<U>) -> T + Send + 'static,
    ) -> Result<Self, String> {
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let reporter = Reporter {
            updates: tx,
            stop: Arc::clone(&stop),
        };
        let handle = thread::Builder::new()
            .name(name.to_owned())
            .spawn(move || job(reporter))
            .map_err(|e| format!("cannot start a thread for {name}: {e}"))?;
        Ok(Self {
            handle: Some(handle),
            updates: rx,
            stop,
        })
    }
}

impl<T, U> Worker<T, U> {
    /// The reports sent since the last call, oldest first, without waiting.
    pub fn reports(&self) -> impl Iterator<Item = U> + '_ {
        self.updates.try_iter()
    }

    /// Asks the job to stop; it ends where it can.
    pub fn ask_to_stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// Whether the job has ended (its result is ready to [`Self::join`]).
    pub fn is_finished(&self) -> bool {
        self.handle.as_ref().is_none_or(|h| h.is_finished())
    }

    /// Waits for the job's end and returns its result, or an error when
    /// it panicked (or was joined before). Reports sent before the end can
    /// still be read after.
    pub fn join(&mut self) -> Result<T, String> {
        let handle = self.handle.take().ok_or("the job was already joined")?;
        handle
            .join()
            .map_err(|_| "it stopped with an internal error".to_owned())
    }

    /// The job's result once it has ended, without waiting; `None` while it
    /// runs.
    pub fn poll(&mut self) -> Option<Result<T, String>> {
        self.is_finished().then(|| self.join())
    }
}

impl<T, U> Drop for Worker<T, U> {
    fn drop(&mut self) {
        self.ask_to_stop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_reports_as_it_goes_stops_when_asked_and_returns_its_result() {
        let (go, wait) = mpsc::channel::<()>();
        let worker = Worker::start("test", move |r: Reporter<u32>| {
            let mut n = 0;
            while !r.stopped() {
                n += 1;
                r.report(n);
                let _ = wait.recv_timeout(std::time::Duration::from_millis(5));
            }
            n
        })
        .unwrap();
        go.send(()).unwrap();
        // Reports come in order, and only once.
        let mut seen = Vec::new();
        while seen.len() < 3 {
            seen.extend(worker.reports());
        }
        assert_eq!(&seen[..3], &[1, 2, 3]);
        worker.ask_to_stop();
        let mut worker = worker;
        let n = worker.join().unwrap();
        assert!(n >= 3);
        // What it sent before the end is still there; joining twice is an
        // error, not a panic.
        seen.extend(worker.reports());
        assert_eq!(seen, (1..=n).collect::<Vec<_>>());
        assert!(worker.join().is_err());
    }

    #[test]
    fn poll_is_none_until_the_job_ends() {
        let (go, wait) = mpsc::channel::<()>();
        let mut worker = Worker::<_, ()>::start("test", move |_| {
            wait.recv().ok();
            7
        })
        .unwrap();
        assert_eq!(worker.poll(), None, "still running");
        go.send(()).unwrap();
        loop {
            if let Some(result) = worker.poll() {
                break assert_eq!(result, Ok(7));
            }
            std::thread::yield_now();
        }
    }

    #[test]
    fn a_panicking_job_is_an_error_not_a_panic_here() {
        let mut worker = Worker::<(), ()>::start("test", |_| panic!("boom")).unwrap();
        assert!(worker.join().is_err());
    }

    #[test]
    fn dropping_the_worker_asks_the_job_to_stop() {
        let (tx, rx) = mpsc::channel();
        let worker = Worker::<(), ()>::start("test", move |r| {
            while !r.stopped() {
                std::thread::yield_now();
            }
            let _ = tx.send(());
        })
        .unwrap();
        drop(worker);
        rx.recv_timeout(std::time::Duration::from_secs(10))
            .expect("the job saw the stop");
    }
}
