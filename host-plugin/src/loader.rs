//! Opening plugin files and collecting the species they hold.
//!
//! Each file is opened on its own with `abi_stable::library::lib_header_from_path`
//! and `init_root_module`, not `RootModule::load_from_file`, which keeps one
//! module per interface type for the whole process and would return the first
//! species for every file. Libraries are never unloaded.

use std::{
    collections::HashMap,
    fmt, fs,
    path::{Path, PathBuf},
    sync::Arc,
    time::SystemTime,
};

use abi_stable::library::{lib_header_from_path, LibraryError, RootModule};
use phenotype_api::{
    abi::{abi_version, init_species_module, SpeciesModuleRef},
    fitness::{init_fitness_module, FitnessModuleRef},
};

use super::{
    fitness::{Attached, FitnessPlugin},
    path::{is_shared_library, PluginPath},
    species::{Origin, Species},
};

/// What one plugin file holds: a species or a fitness plugin.
pub enum Plugin {
    /// A species.
    Species(Species),
    /// A fitness plugin.
    Fitness(FitnessPlugin),
}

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
    /// The plugin crashed, exited or hung while loading (in its own
    /// process, see [`crate::parent`]).
    Crashed,
}

impl LoadErrorKind {
    /// The kind named by its `Debug` text (how it crosses from a plugin
    /// host); an unknown name is [`LoadErrorKind::InvalidManifest`].
    pub fn from_name(name: &str) -> Self {
        use LoadErrorKind::*;
        [
            Unreadable,
            NotALibrary,
            NotASpecies,
            IncompatibleAbi,
            InvalidManifest,
            DuplicateId,
            Crashed,
        ]
        .into_iter()
        .find(|k| format!("{k:?}") == name)
        .unwrap_or(InvalidManifest)
    }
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

/// Every species and fitness plugin loaded so far and every file that failed.
///
/// Each species is held with the fitness plugins that apply to it attached
/// ([`Species::with_fitness`]); `bare` keeps it without, so that attaching
/// again (a fitness plugin appeared, settings changed) starts from the
/// species' own terms.
#[derive(Debug, Default)]
pub struct Catalog {
    species: Vec<Arc<Species>>,
    bare: Vec<Arc<Species>>,
    fitness: Vec<Arc<FitnessPlugin>>,
    /// The user's fitness plugin settings: (plugin id, setting id, value).
    fitness_settings: Vec<(String, String, String)>,
    /// Why a fitness plugin does not apply to a species, per (plugin, species).
    unapplied: Vec<(String, String, String)>,
    errors: Vec<LoadError>,
    /// Every file tried, by canonical path, with what it looked like then.
    seen: HashMap<PathBuf, Fingerprint>,
}

/// Size and modification time: a changed file is a new build.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Fingerprint {
    len: u64,
    modified: Option<SystemTime>,
}

impl Fingerprint {
    fn of(path: &Path) -> Option<Self> {
        let m = fs::metadata(path).ok()?;
        Some(Self {
            len: m.len(),
            modified: m.modified().ok(),
        })
    }
}

/// What a [`Catalog::rescan`] changed.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct Rescan {
    /// Ids of species that appeared.
    pub added: Vec<String>,
    /// Ids of species whose plugin file was rebuilt and loaded anew.
    pub replaced: Vec<String>,
    /// Files that failed (new errors).
    pub failed: Vec<PathBuf>,
    /// A fitness plugin appeared or was replaced (so every species it
    /// applies to is listed in `replaced`).
    pub fitness_changed: bool,
}

impl Rescan {
    /// True when nothing changed.
    pub fn is_empty(&self) -> bool {
        self.added.is_empty()
            && self.replaced.is_empty()
            && self.failed.is_empty()
            && !self.fitness_changed
    }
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
        let mut files = Vec::new();
        for (entry, explicit) in path.entries() {
            files.extend(catalog.candidates(entry, explicit));
        }
        // With isolation, every file is first probed in its own process, all
        // at once.
        if let Some(isolation) = crate::parent::isolation() {
            crate::parent::probe::probe_all(isolation, &files);
        }
        for f in files {
            catalog.load_file(&f);
        }
        catalog.attach();
        catalog
    }

    /// Sets the fitness plugins' settings (`(plugin id, setting id,
    /// value)`), checked against what the loaded plugins declare, and
    /// attaches the plugins again with them.
    pub fn set_fitness_settings(
        &mut self,
        settings: Vec<(String, String, String)>,
    ) -> Result<(), String> {
        for (plugin, setting, _) in &settings {
            let Some(p) = self.fitness.iter().find(|p| p.id() == plugin) else {
                let known: Vec<&str> = self.fitness.iter().map(|p| p.id()).collect();
                return Err(format!(
                    "--fitness-setting: no fitness plugin `{plugin}` is loaded (loaded: {})",
                    if known.is_empty() {
                        "none".to_owned()
                    } else {
                        known.join(", ")
                    }
                ));
            };
            if !p
                .manifest()
                .settings
                .iter()
                .any(|s| s.id.as_str() == setting)
            {
                let known: Vec<&str> = p
                    .manifest()
                    .settings
                    .iter()
                    .map(|s| s.id.as_str())
                    .collect();
                return Err(format!(
                    "--fitness-setting: fitness plugin `{plugin}` has no setting `{setting}` (it has: {})",
                    if known.is_empty() { "none".to_owned() } else { known.join(", ") }
                ));
            }
        }
        self.fitness_settings = settings;
        self.attach();
        Ok(())
    }

    /// Attaches to every species the fitness plugins that apply to it, in
    /// load order, and records why the others do not.
    fn attach(&mut self) {
        self.unapplied.clear();
        let mut attached = Vec::with_capacity(self.bare.len());
        for bare in &self.bare {
            let mut plugins = Vec::new();
            for p in &self.fitness {
                match p.applies_to(bare.manifest()) {
                    Ok(()) => plugins.push(Attached::new(Arc::clone(p), &self.fitness_settings)),
                    Err(why) => self
                        .unapplied
                        .push((p.id().to_owned(), bare.id().to_owned(), why)),
                }
            }
            attached.push(if plugins.is_empty() {
                Arc::clone(bare)
            } else {
                Arc::new(bare.with_fitness(plugins))
            });
        }
        self.species = attached;
    }

    /// The plugin files of one search-path entry (a folder, or one file). A
    /// missing entry is an error when `explicit` (the user named it, and it
    /// has not been reported yet), silently skipped otherwise.
    fn candidates(&mut self, entry: &Path, explicit: bool) -> Vec<PathBuf> {
        if entry.is_file() {
            return vec![entry.to_path_buf()];
        }
        let listing = match fs::read_dir(entry) {
            Ok(l) => l,
            Err(e) => {
                if explicit && !self.errors.iter().any(|x| x.path == entry) {
                    self.errors.push(LoadError::new(
                        entry,
                        LoadErrorKind::Unreadable,
                        format!("cannot read this plugin folder: {e}"),
                    ));
                }
                return Vec::new();
            }
        };
        let mut files: Vec<PathBuf> = listing
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && is_shared_library(p))
            .collect();
        files.sort();
        files
    }

    /// Looks at the search path again (the user asked, or a watched folder
    /// changed): loads plugins that appeared, and loads a fresh copy of any
    /// plugin file that was rebuilt since it was loaded, replacing the old
    /// species of the same id. Files that failed before are tried again when
    /// they change.
    pub fn rescan(&mut self, path: &PluginPath) -> Rescan {
        let mut report = Rescan::default();
        for (entry, explicit) in path.entries() {
            for file in self.candidates(entry, explicit) {
                let key = canonical(&file);
                let now = Fingerprint::of(&file);
                match self.seen.get(&key) {
                    None => {
                        let errors = self.errors.len();
                        let fitness = self.fitness.len();
                        match self.load_file(&file) {
                            Some(s) => report.added.push(s.id().to_owned()),
                            None if self.errors.len() > errors => report.failed.push(file.clone()),
                            None => report.fitness_changed |= self.fitness.len() > fitness,
                        }
                    }
                    Some(before) if Some(*before) != now => {
                        self.errors.retain(|e| canonical(&e.path) != key);
                        self.seen.remove(&key);
                        let loaded = self
                            .bare
                            .iter()
                            .position(|s| s.origin() == &Origin::File(file.clone()));
                        let fitness = self.fitness.iter().position(|p| p.origin() == &file);
                        if let Some(index) = fitness {
                            match self.reload_fitness(&file, index) {
                                Ok(()) => report.fitness_changed = true,
                                Err(e) => {
                                    report.failed.push(file.clone());
                                    self.errors.push(e);
                                }
                            }
                            if let Some(f) = now {
                                self.seen.insert(key, f);
                            }
                            continue;
                        }
                        match loaded {
                            Some(index) => match self.reload(&file, index) {
                                Ok(id) => report.replaced.push(id),
                                Err(e) => {
                                    report.failed.push(file.clone());
                                    self.errors.push(e);
                                }
                            },
                            None => {
                                let fitness = self.fitness.len();
                                if let Some(s) = self.load_file(&file) {
                                    report.added.push(s.id().to_owned());
                                } else if self.fitness.len() > fitness {
                                    report.fitness_changed = true;
                                } else {
                                    report.failed.push(file.clone());
                                }
                            }
                        }
                        if let Some(f) = now {
                            self.seen.insert(key, f);
                        }
                    }
                    Some(_) => {}
                }
            }
        }
        if !report.is_empty() {
            let fitness_changed = report.fitness_changed;
            self.attach();
            // Every species' terms may have changed with a fitness plugin.
            if fitness_changed {
                for s in &self.species {
                    let id = s.id().to_owned();
                    if !report.added.contains(&id) && !report.replaced.contains(&id) {
                        report.replaced.push(id);
                    }
                }
            }
        }
        report
    }

    /// Loads a new build of the species at `index` from `file` and puts it
    /// in the old species' place (the old library stays loaded for whatever
    /// still uses it).
    fn reload(&mut self, file: &Path, index: usize) -> Result<String, LoadError> {
        let species = open_species(file)?;
        let id = species.id().to_owned();
        let old_id = self.bare[index].id().to_owned();
        if id != old_id {
            if let Some(other) = self.get(&id) {
                return Err(LoadError::new(
                    file,
                    LoadErrorKind::DuplicateId,
                    format!(
                        "the new build is species `{id}`, already loaded from {}",
                        other.origin()
                    ),
                ));
            }
        }
        self.bare[index] = Arc::new(species);
        Ok(id)
    }

    /// Loads a new build of the fitness plugin at `index` from `file`.
    fn reload_fitness(&mut self, file: &Path, index: usize) -> Result<(), LoadError> {
        match open_plugin(file)? {
            Plugin::Fitness(p) => {
                let others = self
                    .fitness
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != index)
                    .map(|(_, p)| Arc::clone(p))
                    .collect::<Vec<_>>();
                check_fitness_unique(file, &p, &others)?;
                self.fitness[index] = Arc::new(p);
                Ok(())
            }
            Plugin::Species(_) => Err(LoadError::new(
                file,
                LoadErrorKind::DuplicateId,
                "the new build is a species, where a fitness plugin was: restart cet to load it",
            )),
        }
    }

    /// Loads one plugin file, recording the species or the error. A file
    /// already seen (under any path) is skipped.
    pub fn load_file(&mut self, file: &Path) -> Option<Arc<Species>> {
        let key = canonical(file);
        if self.seen.contains_key(&key) {
            return None;
        }
        if let Some(f) = Fingerprint::of(file) {
            self.seen.insert(key, f);
        }
        let opened = open_plugin(file).and_then(|p| match p {
            Plugin::Species(s) => self.check_unique(file, s).map(Plugin::Species),
            Plugin::Fitness(f) => {
                check_fitness_unique(file, &f, &self.fitness).map(|()| Plugin::Fitness(f))
            }
        });
        match opened {
            Ok(Plugin::Species(species)) => {
                let species = Arc::new(species);
                self.bare.push(Arc::clone(&species));
                self.species.push(Arc::clone(&species));
                Some(species)
            }
            Ok(Plugin::Fitness(plugin)) => {
                self.fitness.push(Arc::new(plugin));
                None
            }
            Err(e) => {
                self.errors.push(e);
                None
            }
        }
    }

    fn check_unique(&self, file: &Path, species: Species) -> Result<Species, LoadError> {
        match self.bare.iter().find(|s| s.id() == species.id()) {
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

    /// The loaded fitness plugins, in load order.
    pub fn fitness_plugins(&self) -> &[Arc<FitnessPlugin>] {
        &self.fitness
    }

    /// The ids of the loaded species fitness plugin `id` is attached to.
    pub fn applied_to(&self, id: &str) -> Vec<&str> {
        self.species
            .iter()
            .filter(|s| s.fitness_plugins().iter().any(|a| a.plugin.id() == id))
            .map(|s| s.id())
            .collect()
    }

    /// Why fitness plugins do not apply to species: `(plugin id, species
    /// id, reason)`, one per pair that does not.
    pub fn unapplied(&self) -> &[(String, String, String)] {
        &self.unapplied
    }

    /// The files that gave no species.
    pub fn errors(&self) -> &[LoadError] {
        &self.errors
    }
}

/// A fitness plugin's id, and every function id, must be new among the
/// `loaded` ones: a clash is an error naming both files.
fn check_fitness_unique(
    file: &Path,
    plugin: &FitnessPlugin,
    loaded: &[Arc<FitnessPlugin>],
) -> Result<(), LoadError> {
    for other in loaded {
        if other.id() == plugin.id() {
            return Err(LoadError::new(
                file,
                LoadErrorKind::DuplicateId,
                format!(
                    "fitness plugin `{}` is already loaded from {}; this copy is ignored",
                    plugin.id(),
                    other.origin().display()
                ),
            ));
        }
        for f in plugin.manifest().functions.iter() {
            if other.manifest().functions.iter().any(|o| o.id == f.id) {
                return Err(LoadError::new(
                    file,
                    LoadErrorKind::DuplicateId,
                    format!(
                        "fitness function `{}` is also declared by fitness plugin `{}` ({}): \
                         function ids must be unique across plugins; this plugin is ignored",
                        f.id,
                        other.id(),
                        other.origin().display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn canonical(path: &Path) -> PathBuf {
    fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Opens one plugin file and reads its species.
///
/// The library is opened from a private copy with a unique name, never from
/// the user's file: a library the system has mapped must not change under it,
/// and copying a new build over a loaded plugin (as `cp` does, in place) would
/// otherwise crash the tool. A unique name also makes the system load a new
/// build rather than hand back the library already open.
pub fn open_species(file: &Path) -> Result<Species, LoadError> {
    match open_plugin(file)? {
        Plugin::Species(s) => Ok(s),
        Plugin::Fitness(f) => Err(not_a_species(file, &f)),
    }
}

fn not_a_species(file: &Path, f: &FitnessPlugin) -> LoadError {
    LoadError::new(
        file,
        LoadErrorKind::NotASpecies,
        format!("fitness plugin `{}`, not a species", f.id()),
    )
}

/// Opens a plugin file of either kind (see [`open_species`]).
pub fn open_plugin(file: &Path) -> Result<Plugin, LoadError> {
    // With isolation on, the file is first loaded in a child process: a
    // plugin that crashes or hangs while loading fails there, not here.
    // A plugin is then never loaded here: its code runs only in children
    // (a species' stage and sandbox, see `super::stage`), so replacing its
    // file leaves nothing of the old one mapped.
    if let Some(isolation) = crate::parent::isolation() {
        if file.exists() {
            let invalid = |reason| LoadError::new(file, LoadErrorKind::InvalidManifest, reason);
            return match crate::parent::probe::probe(isolation, file)? {
                crate::parent::probe::Probed::Species(manifest, notes) => {
                    Species::apart(*manifest, notes, file, isolation)
                        .map(Plugin::Species)
                        .map_err(invalid)
                }
                crate::parent::probe::Probed::Fitness(manifest) => {
                    FitnessPlugin::apart(*manifest, file.to_path_buf())
                        .map(Plugin::Fitness)
                        .map_err(invalid)
                }
            };
        }
    }
    open_plugin_in_process(file)
}

/// Opens a species plugin file in this process (what a plugin host does).
pub fn open_in_process(file: &Path) -> Result<Species, LoadError> {
    match open_plugin_in_process(file)? {
        Plugin::Species(s) => Ok(s),
        Plugin::Fitness(f) => Err(not_a_species(file, &f)),
    }
}

/// Opens a plugin file of either kind in this process (what a plugin host
/// does, and what [`open_plugin`] does after the probe).
pub fn open_plugin_in_process(file: &Path) -> Result<Plugin, LoadError> {
    if !file.exists() {
        return Err(LoadError::new(
            file,
            LoadErrorKind::Unreadable,
            "no such file",
        ));
    }
    let opened = match private_copy(file) {
        Ok((folder, copy)) => {
            let r = open_file(&copy);
            // The copy stays mapped while loaded; its name is not needed, and
            // neither is its folder (removed as `folder` drops).
            let _ = fs::remove_file(&copy);
            drop(folder);
            match r {
                // A temporary folder mounted noexec refuses to map code:
                // fall back to the file itself.
                Err(e) if e.kind == LoadErrorKind::NotALibrary => open_file(file),
                other => other,
            }
        }
        Err(_) => open_file(file),
    };
    let module = opened.map_err(|mut e| {
        e.path = file.to_path_buf();
        e
    })?;
    match module {
        Module::Species(m) => {
            Species::from_module(m, Origin::File(file.to_path_buf())).map(Plugin::Species)
        }
        Module::Fitness(m) => {
            FitnessPlugin::from_module(m, file.to_path_buf()).map(Plugin::Fitness)
        }
    }
    .map_err(|reason| LoadError::new(file, LoadErrorKind::InvalidManifest, reason))
}

/// An opened root module of either kind.
enum Module {
    Species(SpeciesModuleRef),
    Fitness(FitnessModuleRef),
}

/// Copies a plugin file into a fresh private folder (created by `tempfile`:
/// an unpredictable name, readable by this user only, so nobody else can
/// pre-create it or swap the copy before it is mapped). Returns the folder,
/// which removes itself when dropped, and the copy.
fn private_copy(file: &Path) -> std::io::Result<(tempfile::TempDir, PathBuf)> {
    let folder = tempfile::Builder::new().prefix("cet-plugin-").tempdir()?;
    let name = file
        .file_name()
        .map(|s| s.to_owned())
        .unwrap_or_else(|| "plugin".into());
    let copy = folder.path().join(name);
    fs::copy(file, &copy)?;
    Ok((folder, copy))
}

/// Opens one library and initialises its root module, with every check.
fn open_file(file: &Path) -> Result<Module, LoadError> {
    let header = lib_header_from_path(file).map_err(|e| library_error(file, e, None))?;
    let consts = header.root_mod_consts();
    let plugin_version = header.version_strings().to_string();
    let species = SpeciesModuleRef::CONSTANTS.base_name().as_str();
    let fitness = FitnessModuleRef::CONSTANTS.base_name().as_str();
    let base = consts.base_name().as_str();
    if base != species && base != fitness {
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
                     the plugin against a phenotype-api of ABI {}.{}",
                    ours.major, ours.minor
                ),
            ));
        }
    }
    // Both directions of the series: a newer plugin by abi_stable's own
    // check, an older one by the reversed check in phenotype-api.
    if base == fitness {
        init_fitness_module(header)
            .map(Module::Fitness)
            .map_err(|e| library_error(file, e, Some(&plugin_version)))
    } else {
        init_species_module(header)
            .map(Module::Species)
            .map_err(|e| library_error(file, e, Some(&plugin_version)))
    }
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
                 {expected_version}: rebuild the plugin against a phenotype-api of ABI \
                 {expected_version}"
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
