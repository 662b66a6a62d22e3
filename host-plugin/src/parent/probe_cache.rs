//! What earlier runs' probes found, on disk: a plugin file that has not
//! changed since it was last probed (same path, length and modification
//! time, probed by the same `cet` binary in the same jail and memory limit) is not loaded
//! again just to read its manifest. Loading a folder of sixteen plugins
//! cost about 90 ms of CPU in sixteen processes, most of a short `cet
//! evolve`'s time outside its plugin; a hit costs a file read.
//!
//! Only manifests are kept, never load errors: a plugin that failed to load
//! is probed again every time, so fixing it (or the jail) shows at once. A
//! cached manifest is checked by the loader exactly as a fresh one is, and
//! the plugin's code still runs only in its own processes when it is used,
//! so a cache that lies can at worst name a species wrongly until the file
//! changes. The file is the host's own: plugins cannot write outside their
//! scratch folder ([`crate::jail`]).
//!
//! Where: `CET_PROBE_CACHE` names the file (empty or `off`: no cache), else
//! `$XDG_CACHE_HOME/cet/probes.bin`, else `~/.cache/cet/probes.bin`. An
//! unreadable or garbled file is ignored and replaced; one that cannot be
//! written only costs the next run its probes.

use std::{
    fs,
    path::{Path, PathBuf},
    time::UNIX_EPOCH,
};

use serde::{Deserialize, Serialize};

use super::{probe::Probed, Isolation};
use crate::protocol::Reply;

/// The environment variable that names the cache file (or turns it off).
pub const CACHE_VAR: &str = "CET_PROBE_CACHE";

/// The layout of the file; another value is read as no entries.
const FORMAT: u32 = 1;

/// The most entries kept (plugin files of folders that are gone are
/// dropped first): a test suite's scratch folders must not grow it forever.
const MAX_ENTRIES: usize = 256;

/// What identifies a version of a file: its length and modification time
/// (seconds and nanoseconds since 1970). The probes of this run are kept
/// by it too ([`super::probe`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(super) struct Version {
    len: u64,
    secs: u64,
    nanos: u32,
}

impl Version {
    /// `file`'s version now, or `None` when it cannot be read.
    pub(super) fn of(file: &Path) -> Option<Self> {
        let m = fs::metadata(file).ok()?;
        let since = m.modified().ok()?.duration_since(UNIX_EPOCH).ok()?;
        Some(Self {
            len: m.len(),
            secs: since.as_secs(),
            nanos: since.subsec_nanos(),
        })
    }
}

/// One probed file.
#[derive(Debug, Serialize, Deserialize)]
struct Entry {
    /// The plugin file, canonical.
    file: PathBuf,
    version: Version,
    /// The `cet` binary that probed it: another build may read manifests
    /// differently or make other notes.
    host: Version,
    /// How it was probed: the jail's layers (files, calls) and the memory
    /// limit, which can decide whether a plugin loads.
    setting: Setting,
    /// What the probe answered: a [`Reply::Loaded`] or
    /// [`Reply::LoadedFitness`], as postcard.
    reply: Vec<u8>,
}

/// The settings of a probe that can change its answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
struct Setting {
    files: bool,
    calls: bool,
    memory_limit_mb: u64,
}

#[derive(Debug, Serialize, Deserialize)]
struct CacheFile {
    format: u32,
    entries: Vec<Entry>,
}

/// The cache file this process uses, if any.
pub(super) fn location() -> Option<PathBuf> {
    if let Some(v) = std::env::var_os(CACHE_VAR) {
        return (!v.is_empty() && v != "off").then(|| PathBuf::from(v));
    }
    let base = std::env::var_os("XDG_CACHE_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
    Some(base.join("cet").join("probes.bin"))
}

/// The probes on disk, for one isolation's binary and jail.
pub(super) struct ProbeCache {
    path: PathBuf,
    host: Version,
    setting: Setting,
    entries: Vec<Entry>,
    changed: bool,
}

impl ProbeCache {
    /// The cache at [`location`] for probes made by `isolation`, or `None`
    /// when there is no cache (turned off, or no home to keep it in).
    pub(super) fn open(isolation: &Isolation) -> Option<Self> {
        let path = location()?;
        let host = Version::of(&isolation.binary)?;
        let entries = fs::read(&path)
            .ok()
            .and_then(|bytes| postcard::from_bytes::<CacheFile>(&bytes).ok())
            .filter(|c| c.format == FORMAT)
            .map(|c| c.entries)
            .unwrap_or_default();
        let layers = isolation.jail_layers();
        Some(Self {
            path,
            host,
            setting: Setting {
                files: layers.files,
                calls: layers.calls,
                memory_limit_mb: isolation.memory_limit_mb,
            },
            entries,
            changed: false,
        })
    }

    /// What the last probe of this version of `file` found, if it loaded.
    pub(super) fn get(&self, file: &Path) -> Option<Probed> {
        let file = fs::canonicalize(file).ok()?;
        let version = Version::of(&file)?;
        let entry = self.entries.iter().find(|e| {
            e.file == file
                && e.version == version
                && e.host == self.host
                && e.setting == self.setting
        })?;
        match postcard::from_bytes::<Reply>(&entry.reply).ok()? {
            Reply::Loaded(manifest, notes) => Some(Probed::Species(manifest, notes)),
            Reply::LoadedFitness(manifest) => Some(Probed::Fitness(manifest)),
            _ => None,
        }
    }

    /// Keeps what a fresh probe of `file`, at `version` (taken before the
    /// probe), found (a load error is not kept).
    pub(super) fn put(&mut self, file: &Path, version: Version, probed: &Probed) {
        let Ok(file) = fs::canonicalize(file) else {
            return;
        };
        let reply = match probed {
            Probed::Species(manifest, notes) => Reply::Loaded(manifest.clone(), notes.clone()),
            Probed::Fitness(manifest) => Reply::LoadedFitness(manifest.clone()),
        };
        let Ok(reply) = postcard::to_stdvec(&reply) else {
            return;
        };
        self.entries.retain(|e| e.file != file);
        self.entries.push(Entry {
            file,
            version,
            host: self.host,
            setting: self.setting,
            reply,
        });
        self.changed = true;
    }

    /// Writes the file if anything was added: whole, through a temporary
    /// file renamed over it, so that a run reading it at the same time sees
    /// the old or the new one, never half.
    pub(super) fn save(mut self) {
        if !self.changed {
            return;
        }
        self.entries.retain(|e| e.file.exists());
        let excess = self.entries.len().saturating_sub(MAX_ENTRIES);
        self.entries.drain(..excess);
        let Some(folder) = self.path.parent() else {
            return;
        };
        let file = CacheFile {
            format: FORMAT,
            entries: self.entries,
        };
        let Ok(bytes) = postcard::to_stdvec(&file) else {
            return;
        };
        let written = fs::create_dir_all(folder)
            .and_then(|()| tempfile::NamedTempFile::new_in(folder))
            .and_then(|mut tmp| {
                std::io::Write::write_all(&mut tmp, &bytes)?;
                tmp.persist(&self.path).map_err(|e| e.error)?;
                Ok(())
            });
        // Not fatal: the next run probes again.
        let _ = written;
    }
}
