//! Opening plugin files and collecting the species they hold.
//!
//! Each file is opened on its own with `abi_stable::library::lib_header_from_path`
//! and `init_root_module`, not `RootModule::load_from_file`, which keeps one
//! module per interface type for the whole process and would return the first
//! species for every file. Libraries are never unloaded.

use std::{
    collections::HashSet,
    fmt, fs,
    path::{Path, PathBuf},
    sync::Arc,
};

use abi_stable::library::{lib_header_from_path, LibraryError, RootModule};
use phenotype_api::abi::{abi_version, SpeciesModuleRef};

use super::{
    path::{is_shared_library, PluginPath},
    species::{Origin, Species},
};

/// Why a file did not give a species.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadErrorKind {
    /// A folder or file the user named does not exist or cannot be read.
    Unreadable,
    /// The file is not a shared library this system can load.
    NotALibrary,
    /// A shared library, but not a species plugin: skipped.
    NotASpecies,
    /// A species plugin built against an incompatible phenotype ABI.
    IncompatibleAbi,
    /// The plugin's manifest broke a rule, or its constructor failed.
    InvalidManifest,
    /// A species with the same id is already loaded.
    DuplicateId,
}

/// One file that gave no species, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadError {
    /// The file (or folder) concerned.
    pub path: PathBuf,
    /// The kind of problem.
    pub kind: LoadErrorKind,
    /// A sentence for the user.
    pub reason: String,
}

impl LoadError {
    fn new(path: &Path, kind: LoadErrorKind, reason: impl Into<String>) -> Self {
        Self {
            path: path.to_path_buf(),
            kind,
            reason: reason.into(),
        }
    }

    /// True for files that were merely skipped (a shared library that is not a
    /// species), as opposed to plugins that failed.
    pub fn is_note(&self) -> bool {
        self.kind == LoadErrorKind::NotASpecies
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.reason)
    }
}

impl std::error::Error for LoadError {}

/// Every species loaded so far and every file that failed.
#[derive(Debug, Default)]
pub struct Catalog {
    species: Vec<Arc<Species>>,
    errors: Vec<LoadError>,
    seen: HashSet<PathBuf>,
}

impl Catalog {
    /// An empty catalog.
    pub fn new() -> Self {
        Self::default()
    }

    /// Loads every shared library on the search path (in its order; within a
    /// folder, by file name).
    pub fn load(path: &PluginPath) -> Self {
        let mut catalog = Self::new();
        for dir in &path.explicit {
            catalog.scan(dir, true);
        }
        for dir in &path.implicit {
            catalog.scan(dir, false);
        }
        catalog
    }

    /// Loads one folder's shared libraries, or one file. A missing `entry` is
    /// an error when `explicit` (the user named it), silently skipped otherwise.
    pub fn scan(&mut self, entry: &Path, explicit: bool) {
        if entry.is_file() {
            self.load_file(entry);
            return;
        }
        let listing = match fs::read_dir(entry) {
            Ok(l) => l,
            Err(e) => {
                if explicit {
                    self.errors.push(LoadError::new(
                        entry,
                        LoadErrorKind::Unreadable,
                        format!("cannot read this plugin folder: {e}"),
                    ));
                }
                return;
            }
        };
        let mut files: Vec<PathBuf> = listing
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && is_shared_library(p))
            .collect();
        files.sort();
        for f in files {
            self.load_file(&f);
        }
    }

    /// Loads one plugin file, recording the species or the error. A file
    /// already seen (under any path) is skipped.
    pub fn load_file(&mut self, file: &Path) -> Option<Arc<Species>> {
        let key = fs::canonicalize(file).unwrap_or_else(|_| file.to_path_buf());
        if !self.seen.insert(key) {
            return None;
        }
        match open_species(file).and_then(|s| self.check_unique(file, s)) {
            Ok(species) => {
                let species = Arc::new(species);
                self.species.push(Arc::clone(&species));
                Some(species)
            }
            Err(e) => {
                self.errors.push(e);
                None
            }
        }
    }

    /// Adds an already-made species (a statically linked one), refusing a
    /// duplicate id.
    pub fn add(&mut self, species: Species) -> Result<Arc<Species>, LoadError> {
        let path = PathBuf::from(species.origin().to_string());
        let species = Arc::new(self.check_unique(&path, species)?);
        self.species.push(Arc::clone(&species));
        Ok(species)
    }

    fn check_unique(&self, file: &Path, species: Species) -> Result<Species, LoadError> {
        match self.get(species.id()) {
            Some(first) => Err(LoadError::new(
                file,
                LoadErrorKind::DuplicateId,
                format!(
                    "species `{}` is already loaded from {}; this copy is ignored",
                    species.id(),
                    first.origin()
                ),
            )),
            None => Ok(species),
        }
    }

    /// The loaded species, in load order.
    pub fn species(&self) -> &[Arc<Species>] {
        &self.species
    }

    /// The species with this id.
    pub fn get(&self, id: &str) -> Option<&Arc<Species>> {
        self.species.iter().find(|s| s.id() == id)
    }

    /// The files that gave no species.
    pub fn errors(&self) -> &[LoadError] {
        &self.errors
    }
}

/// Opens one plugin file and reads its species.
pub fn open_species(file: &Path) -> Result<Species, LoadError> {
    if !file.exists() {
        return Err(LoadError::new(
            file,
            LoadErrorKind::Unreadable,
            "no such file",
        ));
    }
    let header = lib_header_from_path(file).map_err(|e| library_error(file, e, None))?;
    let consts = header.root_mod_consts();
    let plugin_version = header.version_strings().to_string();
    let ours = SpeciesModuleRef::CONSTANTS;
    if consts.base_name().as_str() != ours.base_name().as_str() {
        return Err(LoadError::new(
            file,
            LoadErrorKind::NotASpecies,
            format!(
                "skipped: an abi_stable library of `{}`, not a cet species",
                consts.name()
            ),
        ));
    }
    // abi_stable would report a version mismatch inside its layout dump; say
    // it plainly first, with both versions.
    let theirs = header.version_strings().parsed();
    let ours = SpeciesModuleRef::VERSION_STRINGS.parsed();
    if let (Ok(theirs), Ok(ours)) = (theirs, ours) {
        if !ours.is_loosely_compatible(theirs) {
            return Err(LoadError::new(
                file,
                LoadErrorKind::IncompatibleAbi,
                format!(
                    "built against phenotype ABI {theirs}, but this cet speaks {ours}: rebuild \
                     the plugin against phenotype-api {}.{}",
                    ours.major, ours.minor
                ),
            ));
        }
    }
    let module = header
        .init_root_module::<SpeciesModuleRef>()
        .map_err(|e| library_error(file, e, Some(&plugin_version)))?;
    Species::from_module(module, Origin::File(file.to_path_buf()))
        .map_err(|reason| LoadError::new(file, LoadErrorKind::InvalidManifest, reason))
}

/// Turns abi_stable's error into one line a user can act on. `plugin_version`
/// is the ABI version the plugin declares, once its header could be read.
fn library_error(file: &Path, e: LibraryError, plugin_version: Option<&str>) -> LoadError {
    use LoadErrorKind::*;
    let host = abi_version();
    let plugin = plugin_version.unwrap_or("unknown");
    let (kind, reason) = match e {
        LibraryError::OpenError { err, .. } => (
            NotALibrary,
            format!("not a loadable shared library ({err})"),
        ),
        LibraryError::GetSymbolError { .. } => (
            NotASpecies,
            "skipped: a shared library without a cet species root module".to_owned(),
        ),
        LibraryError::IncompatibleVersionNumber {
            expected_version,
            actual_version,
            ..
        } => (
            IncompatibleAbi,
            format!(
                "built against phenotype ABI {actual_version}, but this cet speaks \
                 {expected_version}: rebuild the plugin against phenotype-api {expected_version}"
            ),
        ),
        LibraryError::AbiInstability(err) => (
            IncompatibleAbi,
            format!(
                "built against phenotype ABI {plugin} with a different layout than this cet's \
                 ABI {host} (a modified phenotype-api?): {}",
                last_lines(&err.to_string(), 4)
            ),
        ),
        LibraryError::RootModule { err, .. } => (
            InvalidManifest,
            format!("the plugin's root module failed to initialise: {err}"),
        ),
        other => (
            IncompatibleAbi,
            format!(
                "built against phenotype ABI {plugin}, incompatible with this cet's ABI {host}: {}",
                last_lines(&other.to_string(), 4)
            ),
        ),
    };
    LoadError::new(file, kind, reason)
}

/// abi_stable's layout errors are a long dump ending in the actual difference;
/// keep that end.
fn last_lines(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    lines[lines.len().saturating_sub(n)..].join(" ")
}
