//! The jail around every plugin process: what a plugin's code may touch.
//!
//! A plugin host ([`crate::child`], and the checker child of `cet
//! check-plugin`) enters the jail right after it starts, while it has one
//! thread and before it opens any plugin library (a library's constructors
//! run as it is opened). From then on, in that process and every thread it
//! starts:
//!
//! - **files** ([`files`], Landlock): the plugin's own file (and the
//!   private copy it is mapped from), the folders the dynamic loader reads,
//!   this `cet` binary, files the user named in a plugin's settings and a
//!   species' declared data folder may be read; its scratch folder (also its
//!   `HOME` and `TMPDIR`) may be read and written. Nothing else: a refused
//!   access fails inside the plugin with `EACCES`, and the kernel does not
//!   tell `cet`, so such refusals are not named;
//! - **calls** ([`calls`], seccomp-bpf): no new sockets of any family, no
//!   programs (`execve`), no new processes (threads stay allowed), no
//!   `ptrace`, no access to other processes' memory and no signals to other
//!   processes. Sockets are refused with `EACCES` and the plugin goes on
//!   (library code such as a user lookup tries one innocently); the rest
//!   stops the process with `SIGSYS`. Either way the call is recorded in
//!   the host's progress file, so `cet` names the plugin and the call.
//!
//! The parent clears the child's environment to [`child_environment`]
//! (no inherited tokens or `SSH_AUTH_SOCK`). What this kernel offers is
//! [`support`]; where it lacks a layer the tool runs without it and says
//! so ([`Support::summary`]).

pub mod calls;
pub mod files;
pub mod notices;

use std::{
    ffi::OsString,
    path::{Path, PathBuf},
    sync::OnceLock,
};

/// The environment variable that turns a layer of the jail off, for tests
/// and debugging: `landlock`, `seccomp` or `all` (comma-separated). It acts
/// as a kernel without that layer would, and is reported the same way.
pub const WITHOUT_VAR: &str = "CET_JAIL_WITHOUT";

/// The layers a jail applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layers {
    /// Files, with Landlock.
    pub files: bool,
    /// Sockets, programs, processes and signals, with seccomp.
    pub calls: bool,
}

impl Layers {
    /// Both layers.
    pub const ALL: Self = Self {
        files: true,
        calls: true,
    };

    /// As a command-line value: `files,calls`, `files`, `calls` or `none`.
    pub fn arg(&self) -> String {
        match (self.files, self.calls) {
            (true, true) => "files,calls",
            (true, false) => "files",
            (false, true) => "calls",
            (false, false) => "none",
        }
        .to_owned()
    }

    /// Parses [`Layers::arg`]'s form.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut layers = Self::default();
        for part in text.split(',').map(str::trim) {
            match part {
                "files" => layers.files = true,
                "calls" => layers.calls = true,
                "none" | "" => {}
                other => return Err(format!("unknown jail layer `{other}`")),
            }
        }
        Ok(layers)
    }

    /// Whether neither layer is on.
    pub fn is_none(&self) -> bool {
        !self.files && !self.calls
    }
}

/// What this machine offers the jail, found once per process.
#[derive(Debug, Clone)]
pub struct Support {
    /// The kernel's Landlock ABI version, or why there is none.
    pub landlock: Result<i32, String>,
    /// Whether seccomp filters can be installed, or why not.
    pub seccomp: Result<(), String>,
}

impl Support {
    /// The layers that can be applied.
    pub fn layers(&self) -> Layers {
        Layers {
            files: self.landlock.is_ok(),
            calls: self.seccomp.is_ok(),
        }
    }

    /// One line for `cet species`, check-plugin and the Plugins panel, given
    /// whether the jail is wanted (`--no-jail`, `--in-process` turn it off)
    /// and why not.
    pub fn summary(&self, off: Option<&str>) -> String {
        if let Some(why) = off {
            return format!(
                "plugins are not jailed ({why}): they run with your user's rights, and can \
                 read and write your files, use the network and run programs"
            );
        }
        let files = match &self.landlock {
            Ok(abi) => format!("files (Landlock ABI {abi})"),
            Err(why) => format!("not files ({why})"),
        };
        let calls = match &self.seccomp {
            Ok(()) => "sockets, programs, processes and signals (seccomp)".to_owned(),
            Err(why) => format!("not sockets, programs, processes or signals ({why})"),
        };
        let lead = match (self.landlock.is_ok(), self.seccomp.is_ok()) {
            (true, true) => "plugins are jailed",
            (false, false) => "plugins are NOT jailed",
            _ => "plugins are only partly jailed",
        };
        format!("{lead}: {files}; {calls}")
    }
}

/// What this kernel offers, with [`WITHOUT_VAR`] applied. Cheap after the
/// first call.
pub fn support() -> &'static Support {
    static SUPPORT: OnceLock<Support> = OnceLock::new();
    SUPPORT.get_or_init(|| {
        let without = std::env::var(WITHOUT_VAR).unwrap_or_default();
        let off = |layer: &str| {
            without
                .split(',')
                .any(|w| w.trim() == layer || w.trim() == "all")
        };
        let forced = |layer: &str| format!("turned off by {WITHOUT_VAR}={without}, as for {layer}");
        Support {
            landlock: if off("landlock") {
                Err(forced("a kernel without Landlock"))
            } else {
                files::kernel_abi()
            },
            seccomp: if off("seccomp") {
                Err(forced("a kernel without seccomp"))
            } else {
                calls::available()
            },
        }
    })
}

/// What a plugin process is jailed to.
#[derive(Debug, Clone, Default)]
pub struct Plan {
    /// Which layers to apply.
    pub layers: Layers,
    /// Files and folders it may read (besides the system's, added by
    /// [`enter`]).
    pub read: Vec<PathBuf>,
    /// Its scratch folder, which it may read and write.
    pub scratch: Option<PathBuf>,
}

impl Plan {
    /// The arguments that pass this plan to a child (`--jail`, `--read`,
    /// `--scratch`).
    pub fn args(&self) -> Vec<OsString> {
        let mut args: Vec<OsString> = vec!["--jail".into(), self.layers.arg().into()];
        for r in &self.read {
            args.push("--read".into());
            args.push(r.into());
        }
        if let Some(s) = &self.scratch {
            args.push("--scratch".into());
            args.push(s.into());
        }
        args
    }
}

/// Enters the jail of `plan` in this process; it cannot be left. Call it
/// while the process has one thread (Landlock restricts the calling thread
/// and those it starts later) and before any plugin library is opened.
/// Fails, and the caller must not go on to load the plugin, when a layer
/// that [`support`] said is there cannot be applied: a jail that quietly
/// does less than it says is worse than none.
pub fn enter(plan: &Plan) -> Result<(), String> {
    enter_with(plan, false)
}

/// [`enter`], for a jailed process whose progress file is its standard
/// error (`cet check-plugin`'s checker): each call the jail catches is also
/// written there as a line [`parse_echo`] reads.
pub fn enter_echoing(plan: &Plan) -> Result<(), String> {
    enter_with(plan, true)
}

/// How a line of a jailed process' standard error that reports a caught
/// call begins.
pub const ECHO_PREFIX: &str = "cet-jail: ";

/// A line written after [`ECHO_PREFIX`]: the call's number and whether it
/// was refused (`true`) or stopped the process.
pub fn parse_echo(line: &str) -> Option<(i64, bool)> {
    let rest = line.strip_prefix(ECHO_PREFIX)?;
    let (how, call) = rest.split_once(' ')?;
    let call = call.trim().parse().ok()?;
    match how {
        "refused" => Some((call, true)),
        "stopped" => Some((call, false)),
        _ => None,
    }
}

fn enter_with(plan: &Plan, echo: bool) -> Result<(), String> {
    if plan.layers.files {
        let mut read = plan.read.clone();
        read.extend(files::system_paths());
        files::restrict(&read, plan.scratch.as_deref())
            .map_err(|e| format!("cannot jail the plugin's files: {e}"))?;
    }
    if plan.layers.calls {
        calls::install(echo).map_err(|e| format!("cannot jail the plugin's calls: {e}"))?;
    }
    Ok(())
}

/// The environment a plugin process gets: nothing inherited but what makes
/// its messages readable (`RUST_BACKTRACE`, `RUST_LIB_BACKTRACE`), with
/// `HOME` and `TMPDIR` pointing at its scratch folder.
pub fn child_environment(scratch: Option<&Path>) -> Vec<(OsString, OsString)> {
    let mut env: Vec<(OsString, OsString)> = ["RUST_BACKTRACE", "RUST_LIB_BACKTRACE"]
        .iter()
        .filter_map(|k| std::env::var_os(k).map(|v| (OsString::from(k), v)))
        .collect();
    if let Some(s) = scratch {
        env.push(("HOME".into(), s.into()));
        env.push(("TMPDIR".into(), s.into()));
    }
    env
}

/// The data folder a species in `file` with `manifest` may read:
/// `<file stem>.data/` beside the file, if the species declares
/// [`phenotype_api::Capabilities::DATA_FOLDER`] and the folder exists. Its
/// own, never a folder shared with other plugins.
pub fn data_folder(file: &Path, manifest: &phenotype_api::Manifest) -> Option<PathBuf> {
    if !manifest
        .capabilities
        .contains(phenotype_api::Capabilities::DATA_FOLDER)
    {
        return None;
    }
    let stem = file.file_stem()?.to_string_lossy().into_owned();
    let folder = file.with_file_name(format!("{stem}.data"));
    folder.is_dir().then_some(folder)
}

/// The sentence naming a call the jail stopped or refused: "tried to run a
/// program (execve), which plugins may not".
pub fn tried(call: i64) -> String {
    let (name, what) = calls::describe(call);
    format!("tried to {what} ({name}), which plugins may not")
}
