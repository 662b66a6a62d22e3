//! Plugins in their own processes, so that no fault of a plugin (an abort, a
//! segmentation fault, a stack overflow, `process::exit`, an endless loop, a
//! runaway allocation) can take the tool down or hang it.
//!
//! The `cet` binary re-executes itself in a hidden mode, `cet plugin-host
//! FILE`, which loads one plugin file the usual way and serves requests on
//! its standard input and output, in the binary messages of
//! [`crate::wire`] (the plugin's own prints go to standard error). The parent never waits for it without a
//! deadline: a child that crashes, exits or falls silent is killed, and what
//! it was doing becomes a [`crate::Fault`] naming what happened ("crashed with
//! SIGSEGV", "did not answer within 5 s"). Each child has a memory limit.
//!
//! Three uses: every plugin file is first *probed* in a child (load it,
//! read its manifest, exit), so a plugin that crashes or hangs while loading
//! is a load error and every other species loads; evolution (`cet evolve`,
//! the window's clock, background evolution, explore) evaluates whole
//! generations in a [`sandbox::Sandbox`], one long-lived child per species,
//! restarted after a fault; and the phenotypes on screen live in a
//! [`stage::Stage`], another child per species, stepped and drawn a
//! whole frame per message. Where the child reports each evaluation as it
//! starts and ends, a crash or a hang is pinned on the individuals in
//! flight; the others keep their results.
//!
//! Isolation is on when the binary enables it ([`enable`], which `cet`'s
//! `main` does unless `--in-process` is given); a program that links the
//! host library (the tests, the benchmarks) runs plugins in-process unless
//! it enables isolation with the path of a `cet` binary.

//!
//! This module is the parent's side: the settings, the child process and
//! its pipes (`HostProcess`); [`probe`], [`sandbox`] and [`stage`] are its
//! three uses. The child's side is [`crate::child`]; the two share only
//! [`crate::protocol`].

pub mod probe;
pub mod probe_cache;
pub mod sandbox;
pub use sandbox::Sandbox;
pub use stage::Stage;
pub mod stage;

use std::{
    io::BufReader,
    path::{Path, PathBuf},
    process::{Child, ChildStdin, Command, ExitStatus, Stdio},
    sync::{mpsc, OnceLock},
    thread,
    time::{Duration, Instant},
};

use crate::{
    progress::Progress,
    protocol::{Attachments, Reply, Request},
};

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
    /// Whether children are jailed ([`crate::jail`]); `--no-jail` turns it
    /// off. The layers this kernel lacks are off regardless.
    pub jail: bool,
}

impl Isolation {
    /// The layers of the jail each child enters.
    pub fn jail_layers(&self) -> crate::jail::Layers {
        if self.jail {
            crate::jail::support().layers()
        } else {
            crate::jail::Layers::default()
        }
    }

    /// The one line saying how plugins are jailed here.
    pub fn jail_summary(&self) -> String {
        let off = (!self.jail).then_some("--no-jail was given");
        crate::jail::support().summary(off)
    }
}

static ISOLATION: OnceLock<Isolation> = OnceLock::new();

/// Turns isolation on for this process: plugin files are probed, and
/// evolution runs, in children started from `binary`. Called once, by `main`
/// (or a test); later calls are ignored.
pub fn enable(binary: PathBuf, memory_limit_mb: u64) {
    enable_with(Isolation {
        binary,
        memory_limit_mb,
        display_deadline: stage::DISPLAY_DEADLINE,
        jail: true,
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
/// The one line saying how plugins are jailed in this process: by the
/// isolation's jail, or not at all when plugins run in-process.
pub fn jail_summary() -> String {
    match isolation() {
        Some(isolation) => isolation.jail_summary(),
        None => crate::jail::support().summary(Some("--in-process runs them inside cet itself")),
    }
}

// ---- the parent ----------------------------------------------------------

/// How a child ended, in words: "crashed with SIGSEGV (invalid memory
/// access)", "exited with code 3".
pub fn describe_exit(status: ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            if signal == libc::SIGSYS {
                // Not a crash: the jail ended it, on a call it could not
                // record (the plugin had blocked the signal).
                return "was stopped by the plugin jail (SIGSYS) for a system call plugins may \
                        not make (a program, a process, or another process' memory or signals)"
                    .to_owned();
            }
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
    /// Its progress file, also where its jail records the calls it caught.
    progress: Progress,
    /// How many refusals of its jail have been reported.
    refusals_seen: u64,
    /// The plugin file, to name it.
    file: PathBuf,
    /// Its private scratch folder (its `HOME` and `TMPDIR`), removed as it
    /// drops, after the child is gone.
    _scratch: Option<tempfile::TempDir>,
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
    /// Starts a jailed host for `file` (see [`crate::jail`]) with a fresh
    /// progress file.
    pub(super) fn start(
        isolation: &Isolation,
        file: &Path,
        probe: bool,
        attachments: &Attachments,
    ) -> std::io::Result<Self> {
        let progress = Progress::create()?;
        let layers = isolation.jail_layers();
        let scratch = if layers.is_none() {
            None
        } else {
            Some(tempfile::Builder::new().prefix("cet-scratch-").tempdir()?)
        };
        let plan = crate::jail::Plan {
            layers,
            read: readable(file, attachments),
            scratch: scratch.as_ref().map(|s| s.path().to_path_buf()),
        };
        let mut cmd = Command::new(&isolation.binary);
        cmd.arg(HOST_COMMAND)
            .arg(file)
            .arg("--memory-limit-mb")
            .arg(isolation.memory_limit_mb.to_string())
            .args(attachments.args())
            .args(plan.args())
            .arg("--progress")
            .arg(progress.path());
        if probe {
            cmd.arg("--probe");
        }
        if !layers.is_none() {
            cmd.env_clear()
                .envs(crate::jail::child_environment(plan.scratch.as_deref()));
        }
        if let Some(data) = &attachments.data {
            cmd.env(phenotype_api::DATA_FOLDER_VAR, data);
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
                let message = match crate::wire::read_bytes(&mut stdout) {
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
            progress,
            refusals_seen: 0,
            file: file.to_path_buf(),
            _scratch: scratch,
        })
    }

    /// Its progress file.
    pub(super) fn progress(&self) -> &Progress {
        &self.progress
    }

    /// Kills and reaps the child (if it still runs); its progress file
    /// stays readable.
    pub(super) fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// How the child ended, in words: the call its jail stopped it on, if
    /// that is how, else its exit status.
    fn ending(&self, status: ExitStatus) -> String {
        match self.progress.stopped() {
            Some(call) => format!("{}; its process was stopped", crate::jail::tried(call)),
            None => describe_exit(status),
        }
    }

    /// Reports the calls its jail refused since last asked, once each.
    fn report_refusals(&mut self) {
        let (count, last) = self.progress.refused();
        if count > self.refusals_seen {
            self.refusals_seen = count;
            if let Some(call) = last {
                crate::jail::notices::refused(&self.file, call);
            }
        }
    }

    /// The next message, within `deadline`.
    pub(super) fn next(&mut self, deadline: Duration) -> Result<Reply, Silence> {
        let message = self.replies.recv_timeout(deadline);
        self.report_refusals();
        match message {
            Ok(Ok(bytes)) => crate::wire::decode(&bytes).map_err(Silence::Garbled),
            Ok(Err(problem)) => Err(Silence::Garbled(problem)),
            Err(mpsc::RecvTimeoutError::Timeout) => Err(Silence::TimedOut(deadline)),
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                // The output closed: wait (briefly) for how it ended.
                let until = Instant::now() + Duration::from_secs(2);
                loop {
                    match self.child.try_wait() {
                        Ok(Some(status)) => return Err(Silence::Ended(self.ending(status))),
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
        if crate::wire::write(&mut self.stdin, request).is_err() {
            return Err(self.ended());
        }
        Ok(())
    }

    fn ended(&mut self) -> Silence {
        match self.child.wait() {
            Ok(status) => Silence::Ended(self.ending(status)),
            Err(e) => Silence::Ended(format!("ended ({e})")),
        }
    }
}

/// Dropping a host kills it: no child outlives what it was started for.
impl Drop for HostProcess {
    fn drop(&mut self) {
        self.kill();
        self.report_refusals();
    }
}

/// What a host for `file` may read besides the system's: the plugin files
/// (the originals, which the noexec fallback maps) and the files
/// the user named in the fitness plugins' settings, each file alone.
fn readable(file: &Path, attachments: &Attachments) -> Vec<PathBuf> {
    let mut read = vec![file.to_path_buf()];
    read.extend(attachments.files.iter().cloned());
    read.extend(attachments.data.iter().cloned());
    for (_, _, value) in &attachments.settings {
        let named = Path::new(value.trim());
        if !value.trim().is_empty() && named.is_file() {
            read.push(named.to_path_buf());
        }
    }
    read
}
