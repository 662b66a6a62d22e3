//! The child's side of the process boundary: `cet plugin-host FILE`, the
//! hidden mode in which `cet` loads one plugin file in this process and
//! serves the parent's requests (see [`crate::parent`] for the whole
//! story): it answers a probe with the manifest, evaluates batches of
//! [`crate::Job`]s, and holds the window's phenotypes ([`shown`]).
//!
//! It enters its jail ([`crate::jail`]) first, while it has one thread and
//! before the plugin's library is opened; it runs with a memory limit, dies
//! with its parent, and writes its protocol to the original standard output
//! while whatever the plugin prints goes to standard error.

pub mod shown;

use std::{
    io::{BufReader, Write},
    path::Path,
    thread,
    time::Duration,
};

use crate::{
    protocol::{Attachments, Reply, Request, WireFault},
    LoadError, LoadErrorKind,
};

/// The child's side: loads `file`, reports the manifest (or why it did not
/// load) and, unless `probe`, serves requests until its input ends, with the
/// fitness plugins of `attachments` attached to the species. Returns the
/// process exit code.
///
/// `progress`, when given, is the file through which the child tells which
/// phenotype it is calling (see [`crate::parent::stage`]) and its jail
/// records the calls it caught; `jail` is what it is jailed to.
pub fn serve(
    file: &Path,
    probe: bool,
    memory_limit_mb: u64,
    attachments: &Attachments,
    progress: Option<&Path>,
    jail: &crate::jail::Plan,
) -> i32 {
    limit_memory(memory_limit_mb);
    let mut out = protocol_output();
    // Opened before the jail, which may not allow its folder; kept for the
    // life of the process, since the jail's signal handler writes to it.
    let progress: Option<&'static crate::progress::Progress> = progress
        .and_then(crate::progress::Progress::open)
        .map(|p| &*Box::leak(Box::new(p)));
    #[cfg(all(
        target_os = "linux",
        any(target_arch = "x86_64", target_arch = "aarch64")
    ))]
    if let Some(p) = progress {
        crate::jail::calls::report_to(p);
    }
    // Still one thread: the jail covers every thread started from here on.
    if let Err(why) = crate::jail::enter(jail) {
        let reply = Reply::LoadFailed {
            kind: format!("{:?}", LoadErrorKind::Crashed),
            reason: format!("{why}; the plugin was not loaded"),
        };
        let _ = send(&mut out, &reply);
        return 1;
    }
    die_with_parent();
    let load_failed = |out: &mut Box<dyn Write + Send>, e: LoadError| {
        let reply = Reply::LoadFailed {
            kind: format!("{:?}", e.kind),
            reason: e.to_string(),
        };
        i32::from(send(out, &reply).is_err())
    };
    let species = match crate::loader::open_plugin_in_process(file) {
        Ok(crate::loader::Plugin::Species(s)) => s,
        Ok(crate::loader::Plugin::Fitness(f)) => {
            let reply = Reply::LoadedFitness(Box::new(f.manifest().clone()));
            return i32::from(send(&mut out, &reply).is_err() || !probe);
        }
        Err(e) => {
            let reply = Reply::LoadFailed {
                kind: format!("{:?}", e.kind),
                reason: e.reason,
            };
            return i32::from(send(&mut out, &reply).is_err());
        }
    };
    let species = if attachments.files.is_empty() {
        species
    } else {
        let mut plugins = Vec::new();
        for f in &attachments.files {
            match crate::loader::open_plugin_in_process(f) {
                Ok(crate::loader::Plugin::Fitness(p)) => {
                    let p = std::sync::Arc::new(p);
                    plugins.push(crate::fitness::Attached::new(p, &attachments.settings));
                }
                Ok(crate::loader::Plugin::Species(_)) => {
                    let e = LoadError {
                        path: f.clone(),
                        kind: LoadErrorKind::InvalidManifest,
                        reason: "a species, not a fitness plugin".into(),
                    };
                    return load_failed(&mut out, e);
                }
                Err(e) => return load_failed(&mut out, e),
            }
        }
        species.with_fitness(plugins)
    };
    if send(
        &mut out,
        &Reply::Loaded(
            Box::new(species.manifest().clone()),
            species.notes().to_vec(),
        ),
    )
    .is_err()
    {
        return 1;
    }
    if probe {
        return 0;
    }
    let mut stdin = BufReader::new(std::io::stdin().lock());
    // Built once per thread count, not once per request.
    let mut pools: Vec<(usize, rayon::ThreadPool)> = Vec::new();
    let mut shown = shown::Shown::new(&species, progress);
    loop {
        let bytes = match crate::wire::read_bytes(&mut stdin) {
            Ok(Some(bytes)) => bytes,
            Ok(None) => return 0,
            Err(e) => {
                eprintln!("plugin host: cannot read a request: {e}");
                return 1;
            }
        };
        let (jobs, threads, active) = match crate::wire::decode::<Request>(&bytes) {
            Ok(Request::Evaluate {
                jobs,
                threads,
                active,
            }) => (jobs, threads, active),
            Ok(Request::Stage(request)) => {
                if let Some(reply) = shown.serve(request) {
                    if send(&mut out, &Reply::Stage(reply)).is_err() {
                        return 1;
                    }
                }
                continue;
            }
            Err(e) => {
                eprintln!("plugin host: a request it cannot read: {e}");
                return 1;
            }
        };
        let measuring = species.with_active_plugins(&active);
        let threads = threads.max(1);
        if !pools.iter().any(|(n, _)| *n == threads) {
            if let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                pools.push((threads, pool));
            }
        }
        let pool = pools.iter().find(|(n, _)| *n == threads).map(|(_, p)| p);
        let run = || {
            use rayon::prelude::*;
            jobs.par_iter()
                .enumerate()
                .map(|(i, job)| {
                    let slot = rayon::current_thread_index().unwrap_or(0);
                    if let Some(p) = progress {
                        p.set_job(slot, Some(i));
                    }
                    let result = crate::evaluate(
                        &measuring,
                        &job.genes,
                        job.seed,
                        job.steps,
                        job.gesture.as_ref(),
                    )
                    .map_err(|f| WireFault::from(&f));
                    if let Some(p) = progress {
                        p.set_job(slot, None);
                    }
                    result
                })
                .collect::<Vec<_>>()
        };
        let results = match pool {
            Some(pool) => pool.install(run),
            None => run(),
        };
        if send(&mut out, &Reply::Evaluated(results)).is_err() {
            return 1;
        }
    }
}

fn send(out: &mut (impl Write + ?Sized), reply: &Reply) -> std::io::Result<()> {
    crate::wire::write(out, reply)
}

/// The protocol's output: the process' original standard output, with file
/// descriptor 1 then pointed at standard error, so that whatever the plugin
/// prints cannot garble the protocol.
#[cfg(unix)]
fn protocol_output() -> Box<dyn Write + Send> {
    use std::os::fd::FromRawFd;
    // SAFETY: plain descriptor calls on descriptors this process owns; the
    // duplicate is owned by the returned File from here on.
    unsafe {
        let protocol = libc::dup(1);
        if protocol >= 0 && libc::dup2(2, 1) >= 0 {
            return Box::new(std::fs::File::from_raw_fd(protocol));
        }
    }
    Box::new(std::io::stdout())
}

#[cfg(not(unix))]
fn protocol_output() -> Box<dyn Write + Send> {
    Box::new(std::io::stdout())
}

/// Caps the address space of this process (the plugin host), so that a
/// runaway allocation fails inside it instead of taking the machine.
#[cfg(unix)]
fn limit_memory(mb: u64) {
    let bytes = mb.saturating_mul(1 << 20) as libc::rlim_t;
    let limit = libc::rlimit {
        rlim_cur: bytes,
        rlim_max: bytes,
    };
    // SAFETY: setrlimit only reads the struct passed by reference.
    unsafe {
        libc::setrlimit(libc::RLIMIT_AS, &limit);
    }
}

#[cfg(not(unix))]
fn limit_memory(_mb: u64) {}

/// Ends this process (the plugin host) when `cet` ends, however it ends: a
/// host caught in a plugin's endless loop would otherwise outlive it. A
/// thread watches the parent (`PR_SET_PDEATHSIG` would not do: it fires
/// when the *thread* that started the child ends, and `cet` starts hosts
/// from worker threads).
#[cfg(unix)]
fn die_with_parent() {
    // SAFETY: getppid has no preconditions.
    let parent = unsafe { libc::getppid() };
    if parent == 1 {
        // Orphaned already: cet ended before this line.
        std::process::exit(1);
    }
    thread::spawn(move || loop {
        thread::sleep(Duration::from_millis(250));
        // SAFETY: as above; _exit ends the process without running
        // anything of the plugin's.
        unsafe {
            if libc::getppid() != parent {
                libc::_exit(1);
            }
        }
    });
}

#[cfg(not(unix))]
fn die_with_parent() {}
