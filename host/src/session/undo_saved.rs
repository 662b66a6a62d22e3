//! The undo stack on disk, so that Undo still works after a restart: the
//! last [`SAVED_UNDO_STEPS`] steps each way, saved with the session.
//!
//! Each step is a file of its own named by its content's hash
//! (`undo-<hash>.toml`: the action, the species' settings as the session
//! file keeps them, its gesture and its population in the genotype file
//! format), so a step already on disk is never written again; `undo.toml`
//! lists them in order. Steps of species that are not loaded, or whose
//! files do not read, are left out with a notice.

use std::{
    collections::hash_map::DefaultHasher,
    fs,
    hash::{Hash, Hasher},
};

use serde::{Deserialize, Serialize};

use super::{
    autosave::{Snapshot, SpeciesEntry, Store},
    persistence::{entry_of, settings_from_entry},
    undo::Checkpoint,
    Session, SpeciesState,
};
use crate::genotype::Population;

/// The undo stack's files as last saved (name and text each), with the
/// stack's revision then.
pub(super) type SavedSteps = Option<(u64, Vec<(String, String)>)>;

/// How many steps of Undo (and of Redo) are saved with the session.
pub const SAVED_UNDO_STEPS: usize = 20;

/// The names actions are saved under, as the session names them.
const ACTIONS: &[&str] = &[
    "New generation",
    "Asexual parent",
    "Reset population",
    "Gene change",
    "Evolution's generation",
    "Background evolution",
    "Adopt an explored individual",
    "Bring back a favourite",
    "Bring back from history",
    "Bring back the best so far",
    "Load population",
];

/// What a saved step's action is called when this cet does not know it.
const UNKNOWN_ACTION: &str = "An earlier action";

/// One saved step.
#[derive(Debug, Serialize, Deserialize)]
struct StepFile {
    action: String,
    species: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gene: Option<(usize, usize)>,
    entry: SpeciesEntry,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gesture: Option<String>,
    population: String,
}

/// `undo.toml`: the steps' files, oldest first.
#[derive(Debug, Default, Serialize, Deserialize)]
struct UndoIndex {
    #[serde(default)]
    undo: Vec<String>,
    #[serde(default)]
    redo: Vec<String>,
}

impl Session {
    /// Adds the undo stack's files to `snapshot`, and marks the step files
    /// no longer in it for removal.
    pub(super) fn snapshot_undo(&self, snapshot: &mut Snapshot) {
        // Unchanged since the last save: the same files, without writing
        // every step's population out again (saving runs every 2 s).
        if let Some((revision, files)) = &*self.undo_files.borrow() {
            if *revision == self.undo.revision() {
                snapshot.extend(files.iter().map(|(n, t)| (n.clone(), Some(t.clone()))));
                return;
            }
        }
        let mut files = Vec::new();
        let (undo, redo) = self.undo.steps();
        let mut index = UndoIndex::default();
        let mut current = Vec::new();
        for (steps, names) in [(undo, &mut index.undo), (redo, &mut index.redo)] {
            let recent = &steps[steps.len().saturating_sub(SAVED_UNDO_STEPS)..];
            for c in recent {
                let Some(text) = self.step_text(c) else {
                    continue;
                };
                let mut h = DefaultHasher::new();
                text.hash(&mut h);
                let name = format!("undo-{:016x}.toml", h.finish());
                names.push(name.clone());
                current.push(name.clone());
                files.push((name, text));
            }
        }
        if let Some(store) = &self.store {
            if let Ok(entries) = fs::read_dir(store.folder()) {
                for e in entries.flatten() {
                    let name = e.file_name().to_string_lossy().into_owned();
                    if name.starts_with("undo-")
                        && name.ends_with(".toml")
                        && !current.contains(&name)
                    {
                        snapshot.insert(name, None);
                    }
                }
            }
        }
        if let Ok(text) = toml::to_string(&index) {
            files.push(("undo.toml".to_owned(), text));
        }
        snapshot.extend(files.iter().map(|(n, t)| (n.clone(), Some(t.clone()))));
        *self.undo_files.borrow_mut() = Some((self.undo.revision(), files));
    }

    fn step_text(&self, c: &Checkpoint) -> Option<String> {
        let species = self.catalog.get(&c.species)?;
        let gesture = match &c.state.settings.gesture {
            Some(g) => Some(crate::gesture_file::to_toml(g).ok()?),
            None => None,
        };
        let file = StepFile {
            action: c.action.to_owned(),
            species: c.species.clone(),
            gene: c.gene,
            entry: entry_of(species, &c.state),
            gesture,
            population: c.population.to_toml(),
        };
        toml::to_string(&file).ok()
    }

    /// Reads the undo stack saved in `store`, if any.
    pub(super) fn restore_undo(&mut self, store: &Store) {
        let path = store.path("undo.toml");
        let Ok(text) = fs::read_to_string(&path) else {
            return;
        };
        let index: UndoIndex = match toml::from_str(&text) {
            Ok(i) => i,
            Err(e) => {
                return self.notify(
                    true,
                    format!("{}: {}; Undo starts empty", path.display(), e.message()),
                )
            }
        };
        let mut problems = Vec::new();
        let mut read = |names: &[String], session: &Session| -> Vec<Checkpoint> {
            names
                .iter()
                .filter_map(|name| {
                    let path = store.path(name);
                    session
                        .read_step(&path)
                        .map_err(|e| problems.push(format!("{}: {e}", path.display())))
                        .ok()
                })
                .collect()
        };
        let undo = read(&index.undo, self);
        let redo = read(&index.redo, self);
        self.notify_left_out(&problems, "Undo");
        self.undo.restore(undo, redo);
    }

    fn read_step(&self, path: &std::path::Path) -> Result<Checkpoint, String> {
        let text = fs::read_to_string(path).map_err(|e| format!("cannot read it: {e}"))?;
        let file: StepFile = toml::from_str(&text).map_err(|e| e.message().to_owned())?;
        let species = self
            .catalog
            .get(&file.species)
            .ok_or_else(|| format!("species `{}` is not loaded", file.species))?;
        let manifest = species.manifest();
        let population = Population::from_toml(&file.population, manifest)?;
        let mut settings = settings_from_entry(manifest, &file.entry);
        settings.gesture = match &file.gesture {
            Some(g) => Some(crate::gesture_file::from_toml(g)?),
            None => None,
        };
        let mut ratings = file.entry.ratings.clone();
        ratings.resize(population.len(), 0.0);
        for r in &mut ratings {
            *r = if r.is_finite() {
                r.clamp(0.0, 1.0)
            } else {
                0.0
            };
        }
        let action = ACTIONS
            .iter()
            .copied()
            .find(|a| *a == file.action)
            .unwrap_or(UNKNOWN_ACTION);
        Ok(Checkpoint {
            action,
            species: file.species,
            population,
            state: SpeciesState {
                settings,
                user_fitness: ratings,
                running: false,
                clock: 0.0,
                history: file.entry.history,
                faults: 0,
            },
            gene: file.gene,
        })
    }
}
