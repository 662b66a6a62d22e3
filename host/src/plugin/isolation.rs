//! Plugins in their own processes, so that no fault of a plugin (an abort, a
//! segmentation fault, a stack overflow, `process::exit`, an endless loop, a
//! runaway allocation) can take the tool down or hang it.
//!
//! The `cet` binary re-executes itself in a hidden mode, `cet plugin-host
//! FILE`, which loads one plugin file the usual way and serves requests on
//! its standard input and output, in the binary messages of
//! [`super::wire`] (the plugin's own prints go to standard error). The parent never waits for it without a
//! deadline: a child that crashes, exits or falls silent is killed, and what
//! it was doing becomes a [`Fault`] naming what happened ("crashed with
//! SIGSEGV", "did not answer within 5 s"). Each child has a memory limit.
//!
//! Three uses: every plugin file is first *probed* in a child (load it,
//! read its manifest, exit), so a plugin that crashes or hangs while loading
//! is a load error and every other species loads; evolution (`cet evolve`,
//! the window's clock, background evolution, explore) evaluates whole
//! generations in a [`Sandbox`], one long-lived child per species,
//! restarted after a fault; and the phenotypes on screen live in a
//! [`super::stage::Stage`], another child per species, stepped and drawn a
//! whole frame per message. Where the child reports each evaluation as it
//! starts and ends, a crash or a hang is pinned on the individuals in
//! flight; the others keep their results.
//!
//! Isolation is on when the binary enables it ([`enable`], which `cet`'s
//! `main` does unless `--in-process` is given); a program that links the
//! host library (the tests, the benchmarks) runs plugins in-process unless
//! it enables isolation with the path of a `cet` binary.

use std::{
    io::{BufReader, Write},
    path::{Path, PathBuf},
    process::{Child, ChildStdin, Command, ExitStatus, Stdio},
    sync::{mpsc, Mutex, OnceLock},
    thread,
    time::{Duration, Instant},
};

use phenotype_api::{FitnessManifest, Gesture, Manifest};
use serde::{Deserialize, Serialize};

use super::{Fault, LoadError, LoadErrorKind};
use crate::engine::Measured;

/// How long a plugin may take to load and declare its manifest.
pub const LOAD_DEADLINE: Duration = Duration::from_secs(10);

/// The default memory limit of a plugin's process, in MiB (address space).
pub const DEFAULT_MEMORY_LIMIT_MB: u64 = 4096;

/// The hidden subcommand the child runs.
pub const HOST_COMMAND: &str = "plugin-host";

/// How isolation is configured for this process.
#[derive(Debug, Clone)]
pub struct Isolation {
    /// The `cet` binary to run plugin hosts with.
    pub binary: PathBuf,
    /// Each child's memory limit, in MiB.
    pub memory_limit_mb: u64,
    /// How long a stage (the window's phenotypes) may take per message.
    pub display_deadline: Duration,
}

static ISOLATION: OnceLock<Isolation> = OnceLock::new();

/// Turns isolation on for this process: plugin files are probed, and
/// evolution runs, in children started from `binary`. Called once, by `main`
/// (or a test); later calls are ignored.
pub fn enable(binary: PathBuf, memory_limit_mb: u64) {
    enable_with(Isolation {
        binary,
        memory_limit_mb,
        display_deadline: super::stage::DISPLAY_DEADLINE,
    });
}

/// [`enable`] with every setting given.
pub fn enable_with(isolation: Isolation) {
    let _ = ISOLATION.set(isolation);
}

/// The isolation settings, if isolation is on.
pub fn isolation() -> Option<&'static Isolation> {
    ISOLATION.get()
}

/// One evaluation a sandbox runs: exactly what `engine::evaluate` takes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Job {
    /// The genome.
    pub genes: Vec<f32>,
    /// The phenotype's seed.
    pub seed: u64,
    /// How many fixed steps.
    pub steps: usize,
    /// The gesture, if any.
    pub gesture: Option<Gesture>,
}

/// A fault as it crosses the process boundary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct WireFault {
    call: String,
    bad_output: bool,
    message: String,
}

impl From<&Fault> for WireFault {
    fn from(f: &Fault) -> Self {
        match f {
            Fault::Plugin { call, message } => Self {
                call: (*call).to_owned(),
                bad_output: false,
                message: message.clone(),
            },
            Fault::BadOutput { call, problem } => Self {
                call: (*call).to_owned(),
                bad_output: true,
                message: problem.clone(),
            },
            Fault::Process { what } => Self {
                call: "process".to_owned(),
                bad_output: false,
                message: what.clone(),
            },
        }
    }
}

impl WireFault {
    /// The fault it stands for.
    pub(crate) fn into_fault(self) -> Fault {
        // `Fault` names calls with static strings: map back to them.
        const CALLS: [&str; 13] = [
            "build",
            "step",
            "draw",
            "fitness",
            "head",
            "set_gesture",
            "descriptor",
            "skeleton",
            "pose",
            "manifest",
            "begin",
            "observe",
            "finish",
        ];
        let call = CALLS
            .iter()
            .find(|c| **c == self.call)
            .copied()
            .unwrap_or("plugin");
        if self.bad_output {
            Fault::BadOutput {
                call,
                problem: self.message,
            }
        } else {
            Fault::Plugin {
                call,
                message: self.message,
            }
        }
    }
}

/// A request to a plugin host.
#[derive(Debug, Serialize, Deserialize)]
pub(super) enum Request {
    /// Run these evaluations (in parallel on `threads` threads), with the
    /// attached fitness plugins of `active` measuring.
    Evaluate {
        jobs: Vec<Job>,
        threads: usize,
        active: Vec<bool>,
    },
    /// One of the interface's requests about the phenotypes it shows (see
    /// [`super::stage`]).
    Stage(super::stage::StageRequest),
}

/// A message from a plugin host.
#[derive(Debug, Serialize, Deserialize)]
pub(super) enum Reply {
    /// The plugin loaded; its manifest and the notes the host made about it.
    Loaded(Box<Manifest>, Vec<String>),
    /// The file is a fitness plugin and loaded; its manifest.
    LoadedFitness(Box<FitnessManifest>),
    /// The plugin did not load, for this reason.
    LoadFailed { kind: String, reason: String },
    /// Per evaluation of the batch, in order, its measurements or its
    /// fault. (While they run, the progress file says which runs where.)
    Evaluated(Vec<Result<Measured, WireFault>>),
    /// The answer to a [`Request::Stage`].
    Stage(super::stage::StageReply),
}

// ---- the child ---------------------------------------------------------------

/// What a plugin host loads besides its species: the fitness plugins
/// attached to it in the parent, with their settings, so that the child's
/// species reports the same terms.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Attachments {
    /// The fitness plugin files, in the order their terms come.
    pub files: Vec<PathBuf>,
    /// Their settings: (plugin id, setting id, value).
    pub settings: Vec<(String, String, String)>,
}

impl Attachments {
    /// What `species` has attached.
    pub fn of(species: &super::Species) -> Self {
        let mut a = Self::default();
        for attached in species.fitness_plugins() {
            a.files.push(attached.plugin.origin().clone());
            for (id, value) in &attached.settings {
                a.settings
                    .push((attached.plugin.id().to_owned(), id.clone(), value.clone()));
            }
        }
        a
    }

    /// As arguments of the hidden `plugin-host` command.
    fn args(&self) -> Vec<String> {
        let mut args = Vec::new();
        for f in &self.files {
            args.push("--fitness".to_owned());
            args.push(f.display().to_string());
        }
        for (p, s, v) in &self.settings {
            args.push("--fitness-setting".to_owned());
            args.push(format!("{p}.{s}={v}"));
        }
        args
    }
}

/// The child's side: loads `file`, reports the manifest (or why it did not
/// load) and, unless `probe`, serves requests until its input ends, with the
/// fitness plugins of `attachments` attached to the species. Returns the
/// process exit code.
///
/// `progress`, when given, is the file through which the child tells which
/// phenotype it is calling (see [`super::stage`]).
pub fn serve(
    file: &Path,
    probe: bool,
    memory_limit_mb: u64,
    attachments: &Attachments,
    progress: Option<&Path>,
) -> i32 {
    limit_memory(memory_limit_mb);
    die_with_parent();
    let mut out = protocol_output();
    let load_failed = |out: &mut Box<dyn Write + Send>, e: LoadError| {
        let reply = Reply::LoadFailed {
            kind: format!("{:?}", e.kind),
            reason: e.to_string(),
        };
        i32::from(send(out, &reply).is_err())
    };
    let species = match super::loader::open_plugin_in_process(file) {
        Ok(super::loader::Plugin::Species(s)) => s,
        Ok(super::loader::Plugin::Fitness(f)) => {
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
            match super::loader::open_plugin_in_process(f) {
                Ok(super::loader::Plugin::Fitness(p)) => {
                    let p = std::sync::Arc::new(p);
                    plugins.push(super::fitness::Attached::new(p, &attachments.settings));
                }
                Ok(super::loader::Plugin::Species(_)) => {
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
    let progress = progress.and_then(super::progress::Progress::open);
    let mut shown = super::stage::Shown::new(&species, progress.as_ref());
    loop {
        let bytes = match super::wire::read_bytes(&mut stdin) {
            Ok(Some(bytes)) => bytes,
            Ok(None) => return 0,
            Err(e) => {
                eprintln!("plugin host: cannot read a request: {e}");
                return 1;
            }
        };
        let (jobs, threads, active) = match super::wire::decode::<Request>(&bytes) {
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
                    if let Some(p) = &progress {
                        p.set_job(slot, Some(i));
                    }
                    let result = crate::engine::evaluate(
                        &measuring,
                        &job.genes,
                        job.seed,
                        job.steps,
                        job.gesture.as_ref(),
                    )
                    .map_err(|f| WireFault::from(&f));
                    if let Some(p) = &progress {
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
    super::wire::write(out, reply)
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

// ---- the parent ----------------------------------------------------------

/// How a child ended, in words: "crashed with SIGSEGV (invalid memory
/// access)", "exited with code 3".
pub fn describe_exit(status: ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            let name = match signal {
                libc::SIGSEGV => "SIGSEGV (invalid memory access)",
                libc::SIGABRT => {
                    "SIGABRT (abort: a failed allocation, a stack overflow or \
                                  process::abort)"
                }
                libc::SIGBUS => "SIGBUS (bad memory access)",
                libc::SIGFPE => "SIGFPE (arithmetic fault)",
                libc::SIGILL => "SIGILL (illegal instruction)",
                libc::SIGKILL => "SIGKILL (killed)",
                _ => return format!("crashed with signal {signal}"),
            };
            return format!("crashed with {name}");
        }
    }
    match status.code() {
        Some(code) => format!("exited with code {code}"),
        None => "ended".to_owned(),
    }
}

/// Asks for a 1 MiB pipe (Linux' default is 64 KiB), so that a frame of
/// drawings crosses in a few large writes instead of many small ones. A
/// refusal only costs speed.
#[cfg(target_os = "linux")]
fn widen_pipe(pipe: &impl std::os::fd::AsRawFd) {
    // SAFETY: fcntl on a descriptor this process owns; F_SETPIPE_SZ takes an
    // integer and touches no memory.
    unsafe {
        libc::fcntl(pipe.as_raw_fd(), libc::F_SETPIPE_SZ, 1 << 20);
    }
}

#[cfg(not(target_os = "linux"))]
fn widen_pipe<T>(_pipe: &T) {}

/// A running plugin host.
pub(super) struct HostProcess {
    child: Child,
    stdin: ChildStdin,
    replies: mpsc::Receiver<Result<Vec<u8>, String>>,
}

/// Why a host stopped answering.
pub(super) enum Silence {
    /// It ended (crashed, exited): how.
    Ended(String),
    /// It did not answer within the deadline.
    TimedOut(Duration),
    /// It wrote something that is not the protocol.
    Garbled(String),
}

impl Silence {
    /// In words, as the end of a sentence about the plugin's process.
    pub(super) fn describe(&self) -> String {
        match self {
            Silence::Ended(how) => how.clone(),
            Silence::TimedOut(d) => format!("did not answer within {} s, stopped", d.as_secs_f32()),
            Silence::Garbled(what) => format!("broke the protocol (wrote {what}), stopped"),
        }
    }
}

impl HostProcess {
    /// Starts a host for `file`; `progress` as in [`serve`].
    pub(super) fn start(
        isolation: &Isolation,
        file: &Path,
        probe: bool,
        attachments: &Attachments,
        progress: Option<&Path>,
    ) -> std::io::Result<Self> {
        let mut cmd = Command::new(&isolation.binary);
        cmd.arg(HOST_COMMAND)
            .arg(file)
            .arg("--memory-limit-mb")
            .arg(isolation.memory_limit_mb.to_string())
            .args(attachments.args());
        if probe {
            cmd.arg("--probe");
        }
        if let Some(progress) = progress {
            cmd.arg("--progress").arg(progress);
        }
        let mut child = cmd
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            let _ = child.kill();
            return Err(std::io::Error::other("no pipes to the plugin host"));
        };
        widen_pipe(&stdout);
        widen_pipe(&stdin);
        let (tx, replies) = mpsc::channel();
        // A reader thread, so that every wait has a deadline.
        thread::spawn(move || {
            let mut stdout = BufReader::new(stdout);
            loop {
                let message = match super::wire::read_bytes(&mut stdout) {
                    Ok(Some(bytes)) => Ok(bytes),
                    Ok(None) => break,
                    // Unreadable: report it once and stop reading.
                    Err(e) if e.kind() == std::io::ErrorKind::InvalidData => Err(e.to_string()),
                    Err(_) => break,
                };
                let last = message.is_err();
                if tx.send(message).is_err() || last {
                    break;
                }
            }
        });
        Ok(Self {
            child,
            stdin,
            replies,
        })
    }

    /// The next message, within `deadline`.
    pub(super) fn next(&mut self, deadline: Duration) -> Result<Reply, Silence> {
        match self.replies.recv_timeout(deadline) {
            Ok(Ok(bytes)) => super::wire::decode(&bytes).map_err(Silence::Garbled),
            Ok(Err(problem)) => Err(Silence::Garbled(problem)),
            Err(mpsc::RecvTimeoutError::Timeout) => Err(Silence::TimedOut(deadline)),
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                // The output closed: wait (briefly) for how it ended.
                let until = Instant::now() + Duration::from_secs(2);
                loop {
                    match self.child.try_wait() {
                        Ok(Some(status)) => return Err(Silence::Ended(describe_exit(status))),
                        Ok(None) if Instant::now() < until => {
                            thread::sleep(Duration::from_millis(10))
                        }
                        _ => return Err(Silence::Ended("closed its output".to_owned())),
                    }
                }
            }
        }
    }

    /// The child's process id.
    pub(super) fn id(&self) -> u32 {
        self.child.id()
    }

    /// Sends `request`.
    pub(super) fn request(&mut self, request: &Request) -> Result<(), Silence> {
        if super::wire::write(&mut self.stdin, request).is_err() {
            return Err(self.ended());
        }
        Ok(())
    }

    fn ended(&mut self) -> Silence {
        match self.child.wait() {
            Ok(status) => Silence::Ended(describe_exit(status)),
            Err(e) => Silence::Ended(format!("ended ({e})")),
        }
    }
}

/// Dropping a host kills it: no child outlives what it was started for.
impl Drop for HostProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Waits for a host's first message: the manifest, or why the plugin did
/// not load.
pub(super) fn handshake(host: &mut HostProcess, file: &Path) -> Result<Probed, LoadError> {
    match host.next(LOAD_DEADLINE) {
        Ok(Reply::Loaded(manifest, notes)) => Ok(Probed::Species(manifest, notes)),
        Ok(Reply::LoadedFitness(manifest)) => Ok(Probed::Fitness(manifest)),
        Ok(Reply::LoadFailed { kind, reason }) => Err(LoadError {
            path: file.to_path_buf(),
            kind: LoadErrorKind::from_name(&kind),
            reason,
        }),
        Ok(other) => Err(crashed(
            file,
            format!(
                "its host answered {} instead of a manifest",
                super::stage::brief(&other)
            ),
        )),
        Err(silence) => Err(crashed(
            file,
            format!("{} while loading", silence.describe()),
        )),
    }
}

/// What a probe found in a file that loaded.
#[derive(Debug, Clone)]
pub enum Probed {
    /// A species, with its manifest and the notes made about it.
    Species(Box<Manifest>, Vec<String>),
    /// A fitness plugin, with its manifest.
    Fitness(Box<FitnessManifest>),
}

fn crashed(file: &Path, reason: String) -> LoadError {
    LoadError {
        path: file.to_path_buf(),
        kind: LoadErrorKind::Crashed,
        reason,
    }
}

/// Probes many files at once, each in its own child, in parallel, and keeps
/// the results for the [`probe`] of each that follows (until the file
/// changes). Loading a folder of plugins then costs one probe's time.
pub fn probe_all(isolation: &Isolation, files: &[PathBuf]) {
    let results: Vec<(PathBuf, Option<Stamp>, Result<Probed, LoadError>)> =
        thread::scope(|scope| {
            let running: Vec<_> = files
                .iter()
                .map(|f| (f, scope.spawn(|| probe_now(isolation, f))))
                .collect();
            running
                .into_iter()
                .filter_map(|(f, h)| h.join().ok().map(|r| (f.clone(), Stamp::of(f), r)))
                .collect()
        });
    let mut cache = PROBED.lock().unwrap_or_else(|e| e.into_inner());
    for (file, stamp, result) in results {
        if let Some(stamp) = stamp {
            cache.retain(|(f, _, _)| f != &file);
            cache.push((file, stamp, result));
        }
    }
}

/// What identifies a version of a file: its length and modification time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Stamp(u64, Option<std::time::SystemTime>);

impl Stamp {
    fn of(file: &Path) -> Option<Self> {
        let m = std::fs::metadata(file).ok()?;
        Some(Self(m.len(), m.modified().ok()))
    }
}

/// Results of [`probe_all`], by file and version.
#[allow(clippy::type_complexity)]
static PROBED: Mutex<Vec<(PathBuf, Stamp, Result<Probed, LoadError>)>> = Mutex::new(Vec::new());

/// Loads `file` in a child process and returns its manifest, or the load
/// error (the plugin's own, or how the child crashed or hung), within
/// [`LOAD_DEADLINE`]. A result [`probe_all`] found for this version of the
/// file is used once instead.
pub fn probe(isolation: &Isolation, file: &Path) -> Result<Probed, LoadError> {
    let stamp = Stamp::of(file);
    {
        let mut cache = PROBED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = cache
            .iter()
            .position(|(f, s, _)| f == file && Some(*s) == stamp)
        {
            return cache.swap_remove(k).2;
        }
    }
    probe_now(isolation, file)
}

fn probe_now(isolation: &Isolation, file: &Path) -> Result<Probed, LoadError> {
    let mut host = HostProcess::start(isolation, file, true, &Attachments::default(), None)
        .map_err(|e| crashed(file, format!("cannot start a process for it: {e}")))?;
    // The host is killed as it drops.
    handshake(&mut host, file)
}

/// A plugin in its own long-lived process, for evaluations: started on
/// first use, restarted after every fault that ended it.
pub struct Sandbox {
    isolation: Isolation,
    file: PathBuf,
    attachments: Attachments,
    host: Mutex<Option<(HostProcess, super::progress::Progress)>>,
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
            let progress = super::progress::Progress::create()
                .map_err(|e| started(format!("could not start (no progress file: {e})")))?;
            let mut host = HostProcess::start(
                &self.isolation,
                &self.file,
                false,
                &self.attachments,
                Some(progress.path()),
            )
            .map_err(|e| started(format!("could not start ({e})")))?;
            handshake(&mut host, &self.file).map_err(|e| started(e.reason))?;
            *guard = Some((host, progress));
        }
        let Some((host, progress)) = guard.as_mut() else {
            return Err((Silence::Ended("did not start".into()), batch.to_vec()));
        };
        let request = Request::Evaluate {
            jobs: batch.iter().map(|&i| jobs[i].clone()).collect(),
            threads,
            active: active.to_vec(),
        };
        let deadline = self.deadline.unwrap_or_else(|| {
            let steps = batch.iter().map(|&i| jobs[i].steps).max().unwrap_or(0);
            let seconds = (steps as f32 * crate::engine::STEP_DT).min(3600.0);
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
                Ok(other) => break Err(Silence::Garbled(super::stage::brief(&other))),
                Err(Silence::TimedOut(_)) => {
                    let now = Instant::now();
                    let words = progress.job_words(threads);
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
                let (host, progress) = match guard.take() {
                    Some(taken) => taken,
                    None => return Err((silence, batch.to_vec())),
                };
                drop(host);
                let mut in_flight: Vec<usize> = progress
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
