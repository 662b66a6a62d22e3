//! The small shared file through which a plugin host tells `cet` what it is
//! doing, without a message: which phenotype and call a stage is in, and
//! which evaluation each of a sandbox's threads is running. The host writes
//! it before each call into the plugin; `cet` reads it to watch for a hang
//! (an evaluation that keeps its thread past the deadline) and, once the
//! host has crashed or been stopped, to blame what it was doing. Writing
//! costs an atomic store, so evaluations need no message each to be
//! watched.
//!
//! It is also where the jail's `SIGSYS` handler records a system call it
//! caught ([`crate::jail::calls`]), so that `cet` can name it.
//!
//! Layout, in `u64` words: 0, the stage's phenotype handle + 1 (0: none);
//! 1, its call (an index into the caller's list + 1); 2, the last call the
//! jail refused + 1; 3, how many it refused; 4, the call it stopped the
//! process on + 1; from 5 on, one word per evaluation thread, the job
//! index + 1 (0: idle).

use std::{
    io::Write,
    path::{Path, PathBuf},
    sync::atomic::{AtomicU64, Ordering},
};

use memmap2::MmapMut;

/// Evaluation threads the file has a word for; more share the last.
pub const SLOTS: usize = 64;

const JAIL: usize = 2;
const FIRST_SLOT: usize = 5;
const WORDS: usize = FIRST_SLOT + SLOTS;

/// A mapped progress file.
pub struct Progress {
    map: MmapMut,
    path: PathBuf,
    // The parent's private folder for it, removed with it.
    _folder: Option<tempfile::TempDir>,
}

impl Progress {
    /// A fresh file (all idle) in a private folder, for a host about to
    /// start.
    pub fn create() -> std::io::Result<Self> {
        let folder = tempfile::Builder::new().prefix("cet-progress-").tempdir()?;
        let path = folder.path().join("progress");
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&path)?;
        file.write_all(&[0; WORDS * 8])?;
        // SAFETY: the file is private to this process and the one host it
        // is handed to, which only stores whole words into it atomically.
        let map = unsafe { MmapMut::map_mut(&file)? };
        Ok(Self {
            map,
            path,
            _folder: Some(folder),
        })
    }

    /// The file at `path`, in the host that reports through it.
    pub fn open(path: &Path) -> Option<Self> {
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(path)
            .ok()?;
        // SAFETY: as in `create`: a private file, written a word at a time.
        let map = unsafe { MmapMut::map_mut(&file).ok()? };
        (map.len() >= WORDS * 8).then(|| Self {
            map,
            path: path.to_path_buf(),
            _folder: None,
        })
    }

    /// Where it is (for the host's command line).
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn word(&self, i: usize) -> &AtomicU64 {
        let i = i.min(WORDS - 1);
        // SAFETY: the mapping is at least WORDS words long and page-aligned,
        // so word i is in bounds and aligned; it lives as long as `self`,
        // and every access to it, in either process, is atomic.
        unsafe { &*(self.map.as_ptr().add(i * 8) as *const AtomicU64) }
    }

    /// Records that call `call` of phenotype `handle` is being made (with
    /// `None`, that none is).
    pub fn set_call(&self, handle: Option<u64>, call: u64) {
        self.word(0)
            .store(handle.map_or(0, |h| h.wrapping_add(1)), Ordering::Relaxed);
        self.word(1).store(call, Ordering::Relaxed);
    }

    /// The phenotype and call recorded, if any.
    pub fn call(&self) -> Option<(u64, u64)> {
        let h = self.word(0).load(Ordering::Relaxed);
        (h != 0).then(|| (h.wrapping_sub(1), self.word(1).load(Ordering::Relaxed)))
    }

    /// Records that evaluation thread `slot` runs job `job` (with `None`,
    /// nothing).
    pub fn set_job(&self, slot: usize, job: Option<usize>) {
        let v = job.map_or(0, |j| j as u64 + 1);
        self.word(FIRST_SLOT + slot.min(SLOTS - 1))
            .store(v, Ordering::Relaxed);
    }

    /// Records that the jail refused system call `call` (from its `SIGSYS`
    /// handler: atomic stores only).
    pub fn record_refused(&self, call: i64) {
        self.word(JAIL).store(call as u64 + 1, Ordering::Relaxed);
        self.word(JAIL + 1).fetch_add(1, Ordering::Relaxed);
    }

    /// Records that the jail stopped the process on system call `call`.
    pub fn record_stopped(&self, call: i64) {
        self.word(JAIL + 2)
            .store(call as u64 + 1, Ordering::Relaxed);
    }

    /// How many calls the jail refused so far, and the last one.
    pub fn refused(&self) -> (u64, Option<i64>) {
        let last = self.word(JAIL).load(Ordering::Relaxed);
        let count = self.word(JAIL + 1).load(Ordering::Relaxed);
        (count, last.checked_sub(1).map(|c| c as i64))
    }

    /// The call the jail stopped the process on, if it did.
    pub fn stopped(&self) -> Option<i64> {
        let w = self.word(JAIL + 2).load(Ordering::Relaxed);
        w.checked_sub(1).map(|c| c as i64)
    }

    /// Each evaluation thread's word (the job + 1, 0 for idle), for the
    /// first `threads` threads.
    pub fn job_words(&self, threads: usize) -> Vec<u64> {
        (0..threads.clamp(1, SLOTS))
            .map(|k| self.word(FIRST_SLOT + k).load(Ordering::Relaxed))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_one_side_writes_the_other_reads() {
        let parent = Progress::create().expect("a progress file");
        let child = Progress::open(parent.path()).expect("mapped again");
        assert_eq!(parent.call(), None);
        child.set_call(Some(7), 3);
        assert_eq!(parent.call(), Some((7, 3)));
        child.set_job(1, Some(41));
        child.set_job(500, Some(2));
        assert_eq!(parent.job_words(2), vec![0, 42]);
        assert_eq!(parent.job_words(SLOTS)[SLOTS - 1], 3);
        child.set_job(1, None);
        child.set_call(None, 0);
        assert_eq!(parent.job_words(2), vec![0, 0]);
        assert_eq!(parent.call(), None);
        assert_eq!((parent.refused(), parent.stopped()), ((0, None), None));
        child.record_refused(41);
        child.record_refused(53);
        child.record_stopped(59);
        assert_eq!(
            (parent.refused(), parent.stopped()),
            ((2, Some(53)), Some(59))
        );
        assert_eq!(
            parent.job_words(2),
            vec![0, 0],
            "the jail's words are apart"
        );
    }
}
