//! The calls a jail refused (and the plugin went on), reported once per
//! plugin file and call: on standard error for the command line, and in a
//! queue the window drains into its notices.

use std::{
    path::{Path, PathBuf},
    sync::Mutex,
};

/// A refused call, once reported.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// The plugin file whose process tried it.
    pub file: PathBuf,
    /// The system call's number.
    pub call: i64,
}

impl Refusal {
    /// In words: "plugin `libx.so` tried to open a socket (socket), which
    /// plugins may not; refused".
    pub fn sentence(&self) -> String {
        let name = self
            .file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.file.display().to_string());
        format!(
            "plugin `{name}` {}; refused (it saw EACCES and went on)",
            super::tried(self.call)
        )
    }
}

struct Book {
    seen: Vec<Refusal>,
    unread: Vec<Refusal>,
}

static BOOK: Mutex<Book> = Mutex::new(Book {
    seen: Vec::new(),
    unread: Vec::new(),
});

/// Records that `file`'s jail refused `call`; the first time, says so on
/// standard error and queues it for [`take`].
pub fn refused(file: &Path, call: i64) {
    let refusal = Refusal {
        file: file.to_path_buf(),
        call,
    };
    let mut book = BOOK.lock().unwrap_or_else(|e| e.into_inner());
    if book.seen.contains(&refusal) {
        return;
    }
    eprintln!("cet: warning: {}", refusal.sentence());
    book.seen.push(refusal.clone());
    book.unread.push(refusal);
}

/// The refusals reported since the last call (the window's notices).
pub fn take() -> Vec<Refusal> {
    std::mem::take(&mut BOOK.lock().unwrap_or_else(|e| e.into_inner()).unread)
}

/// Every refusal reported so far in this process.
pub fn all() -> Vec<Refusal> {
    BOOK.lock().unwrap_or_else(|e| e.into_inner()).seen.clone()
}
