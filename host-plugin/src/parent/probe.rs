//! The load probe: every plugin file is first loaded in a short-lived child
//! that reports its manifest and exits, so a plugin that crashes or hangs
//! while loading is a load error and every other plugin loads.

use std::{
    path::{Path, PathBuf},
    sync::Mutex,
    thread,
};

use phenotype_api::{FitnessManifest, Manifest};

use super::{
    probe_cache::{ProbeCache, Version},
    HostProcess, Isolation, LOAD_DEADLINE,
};
use crate::{
    protocol::{Attachments, Reply},
    LoadError, LoadErrorKind,
};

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
                crate::protocol::brief(&other)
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
/// changes). Loading a folder of plugins then costs one probe's time. A
/// file that loaded unchanged in an earlier run is not probed again: its
/// manifest comes from [`super::probe_cache`].
pub fn probe_all(isolation: &Isolation, files: &[PathBuf]) {
    let mut disk = ProbeCache::open(isolation);
    let mut results: Vec<(PathBuf, Option<Version>, Result<Probed, LoadError>)> = Vec::new();
    let mut missing: Vec<&PathBuf> = Vec::new();
    for f in files {
        match disk.as_ref().and_then(|c| c.get(f)) {
            Some(probed) => results.push((f.clone(), Version::of(f), Ok(probed))),
            None => missing.push(f),
        }
    }
    let fresh: Vec<(PathBuf, Option<Version>, Result<Probed, LoadError>)> =
        thread::scope(|scope| {
            // Each file's version is taken before its probe: a file replaced
            // while it was probed is then kept under its old version, and
            // probed again next time, never listed with the old manifest.
            let running: Vec<_> = missing
                .iter()
                .map(|&f| (f, Version::of(f), scope.spawn(|| probe_now(isolation, f))))
                .collect();
            running
                .into_iter()
                .filter_map(|(f, v, h)| h.join().ok().map(|r| (f.clone(), v, r)))
                .collect()
        });
    if let Some(mut disk) = disk.take() {
        for (file, version, result) in &fresh {
            if let (Ok(probed), Some(version)) = (result, version) {
                disk.put(file, *version, probed);
            }
        }
        disk.save();
    }
    results.extend(fresh);
    let mut cache = PROBED.lock().unwrap_or_else(|e| e.into_inner());
    for (file, version, result) in results {
        if let Some(version) = version {
            cache.retain(|(f, _, _)| f != &file);
            cache.push((file, version, result));
        }
    }
}

/// Results of [`probe_all`], by file and version.
#[allow(clippy::type_complexity)]
static PROBED: Mutex<Vec<(PathBuf, Version, Result<Probed, LoadError>)>> = Mutex::new(Vec::new());

/// Loads `file` in a child process and returns its manifest, or the load
/// error (the plugin's own, or how the child crashed or hung), within
/// [`LOAD_DEADLINE`]. A result [`probe_all`] found for this version of the
/// file is used once instead.
pub fn probe(isolation: &Isolation, file: &Path) -> Result<Probed, LoadError> {
    let version = Version::of(file);
    {
        let mut cache = PROBED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = cache
            .iter()
            .position(|(f, v, _)| f == file && Some(*v) == version)
        {
            return cache.swap_remove(k).2;
        }
    }
    probe_now(isolation, file)
}

fn probe_now(isolation: &Isolation, file: &Path) -> Result<Probed, LoadError> {
    let mut host = HostProcess::start(isolation, file, true, &Attachments::default())
        .map_err(|e| crashed(file, format!("cannot start a process for it: {e}")))?;
    // The host is killed as it drops.
    handshake(&mut host, file)
}
