//! The session on disk: autosave every [`AUTOSAVE_INTERVAL`] and on drop,
//! restore at start (see [`autosave`] for the files).

use std::{collections::BTreeMap, path::PathBuf};

use super::{
    autosave::{self, Snapshot, SpeciesEntry, Store},
    past::{Kept, PAST_WRITES_PER_SAVE},
    Session, SpeciesState, MAX_INTERFACE_POPULATION,
};
use crate::{engine::Settings, explore::novelty, genotype::Population};

impl Session {
    // ---- autosave -----------------------------------------------------------

    /// Saves the session into `folder` from now on, every
    /// [`super::AUTOSAVE_INTERVAL`] seconds when something changed and on quit;
    /// with `restore`, first brings back the session saved there (each
    /// species' population, settings, ratings, gesture and graph, and the
    /// species shown, its favourites, its history and the last steps of
    /// Undo). A saved species whose file is bad is named in a notice and
    /// starts afresh; the rest is restored.
    pub fn enable_autosave(&mut self, folder: PathBuf, restore: bool) {
        let store = Store::new(folder);
        // Only what happens from now on is to be saved.
        self.past.unsaved.clear();
        self.past.saving = true;
        if restore {
            match store.read() {
                Ok(Some(file)) => {
                    self.restore(&store, file);
                    self.restore_undo(&store);
                }
                Ok(None) => {}
                Err(e) => self.notify(true, format!("the saved session was not restored: {e}")),
            }
        }
        // The history of a species not restored (a fresh session, or one
        // the session file does not list) would mix with the new one.
        let keep: Vec<String> = self
            .past
            .next
            .keys()
            .chain(self.unloaded.keys())
            .cloned()
            .collect();
        store.clear_past_except(&keep);
        self.store = Some(store);
    }

    pub(super) fn restore(&mut self, store: &Store, file: autosave::SessionFile) {
        self.export_folder = file.export_folder.clone().filter(|f| f.is_dir());
        read_by_id(&mut self.origins, &file.origins);
        read_by_id(&mut self.library_links, &file.library_links);
        for (id, entry) in file.species {
            let Some(species) = self.catalog.get(&id).cloned() else {
                self.unloaded.insert(id, entry);
                continue;
            };
            let manifest = species.manifest();
            let path = store.path(&format!("{id}.toml"));
            if let Err(e) = self.library.load_file(&path, manifest) {
                self.notify(true, format!("{e}; `{id}` starts with a new population"));
            }
            let favourites = store.path(&format!("{id}-favourites.toml"));
            if favourites.exists() {
                match Population::load(&favourites, manifest) {
                    Ok(shelf) => {
                        self.shelf.by_species.insert(id.clone(), shelf);
                    }
                    Err(e) => {
                        // Left as it is on disk, never overwritten.
                        self.shelf.unreadable.insert(id.clone());
                        self.notify(true, format!("{e}; `{id}`'s favourites are not shown"));
                    }
                }
            }
            let reserve = store.path(&format!("{id}-reserve.toml"));
            if reserve.exists() {
                match Population::load(&reserve, manifest) {
                    Ok(rest) => {
                        // Only beside the generation it was chosen with.
                        if let Some(shown) = self.library.get(&id).cloned() {
                            if shown.generation == rest.generation {
                                self.keep_chosen(&id, &shown, rest.individuals);
                            }
                        }
                    }
                    Err(e) => self.notify(
                        true,
                        format!("{e}; `{id}`'s next generation breeds from the grid alone"),
                    ),
                }
            }
            let mut settings = settings_from_entry(manifest, &entry);
            let gesture_path = store.path(&format!("{id}-gesture.toml"));
            if gesture_path.exists() {
                match crate::gesture_file::load(&gesture_path) {
                    Ok(g) => settings.gesture = Some(g),
                    Err(e) => self.notify(true, format!("the saved gesture was not restored: {e}")),
                }
            }
            let (past, problems) = store.read_past(&id, manifest);
            self.notify_left_out(&problems, &format!("`{id}`'s history"));
            let next = past.last().map_or(0, |(last, _)| last.saturating_add(1));
            self.past.next.insert(id.clone(), next);
            // Every saved generation comes back with what protects it;
            // thinning then applies as it did before the restart.
            let kept = past
                .iter()
                .map(|(number, _)| Kept {
                    weighting: None,
                    protected: entry.kept_history.contains(number),
                    number: Some(*number),
                })
                .collect();
            self.past.kept.insert(id.clone(), kept);
            self.past
                .generations
                .insert(id.clone(), past.into_iter().map(|(_, p)| p).collect());
            let shelf = &self.shelf;
            self.past.thin(&id, |p| shelf.holds(&id, p));
            let mut ratings = entry.ratings.clone();
            let n = self.library.get(&id).map_or(0, Population::len);
            ratings.resize(n, 0.0);
            for r in &mut ratings {
                *r = if r.is_finite() {
                    r.clamp(0.0, 1.0)
                } else {
                    0.0
                };
            }
            self.states.insert(
                id.clone(),
                SpeciesState {
                    settings,
                    user_fitness: ratings,
                    running: false,
                    clock: 0.0,
                    history: entry.history.clone(),
                    faults: 0,
                },
            );
        }
        let shown = file
            .shown
            .and_then(|id| self.catalog.species().iter().position(|s| s.id() == id));
        if let Some(i) = shown.or(self.current) {
            self.select(i);
        }
        self.notify(false, "restored the last session");
    }

    /// Everything the session would write now.
    pub(super) fn snapshot(&self) -> Result<Snapshot, String> {
        let mut snapshot = Snapshot::new();
        let mut file = autosave::SessionFile {
            format: autosave::FORMAT,
            shown: self.species().map(|s| s.id().to_owned()),
            species: self.unloaded.clone(),
            export_folder: self.export_folder.clone(),
            origins: written_by_id(&self.origins),
            library_links: written_by_id(&self.library_links),
        };
        for (id, state) in &self.states {
            let Some(species) = self.catalog.get(id) else {
                continue;
            };
            // During background evolution its latest generation is what
            // there is to keep; otherwise the one shown. Each with the rest
            // of the brood it was chosen from, with its scores, so that
            // after a restart the next generation breeds from all of it.
            let latest = match &self.background {
                Some(bg) if &bg.species == id => bg.latest.as_ref().map(|(p, r)| (p, &r[..])),
                _ => None,
            };
            let kept = latest.or_else(|| {
                let shown = self.library.get(id)?;
                let reserve = self
                    .chosen
                    .get(id)
                    .filter(|c| c.generation == shown.generation)
                    .map_or(&[][..], |c| &c.reserve[..]);
                Some((shown, reserve))
            });
            let Some((population, reserve)) = kept else {
                continue;
            };
            let mut population = population.clone();
            population.weights = crate::genotype::term_weights(species, &state.settings.weights);
            snapshot.insert(format!("{id}.toml"), Some(population.to_toml()));
            // The same file's header and weights, the reserve's individuals.
            let reserve = (!reserve.is_empty()).then(|| {
                population.individuals = reserve.to_vec();
                population.to_toml()
            });
            snapshot.insert(format!("{id}-reserve.toml"), reserve);
            let s = &state.settings;
            let gesture = match &s.gesture {
                Some(g) => Some(crate::gesture_file::to_toml(g)?),
                None => None,
            };
            snapshot.insert(format!("{id}-gesture.toml"), gesture);
            if !self.shelf.unreadable.contains(id) {
                let shelf = self.shelf.by_species.get(id).map(Population::to_toml);
                snapshot.insert(format!("{id}-favourites.toml"), shelf);
            }
            let mut entry = entry_of(species, state);
            entry.kept_history = self
                .past
                .kept_of(id)
                .iter()
                .filter(|k| k.protected)
                .filter_map(|k| k.number)
                .collect();
            file.species.insert(id.clone(), entry);
        }
        self.snapshot_undo(&mut snapshot);
        let text = toml::to_string(&file).map_err(|e| e.to_string())?;
        snapshot.insert("session.toml".to_owned(), Some(text));
        Ok(snapshot)
    }

    /// Writes the earlier generations kept since the last save, one file
    /// each under the number it was given (at most
    /// [`PAST_WRITES_PER_SAVE`] per species, the latest: the others stay in
    /// the running tool's history only), and removes the files of those
    /// thinning dropped.
    pub(super) fn save_past(&mut self) -> Result<usize, String> {
        let Some(store) = &self.store else {
            return Ok(0);
        };
        for (id, number) in std::mem::take(&mut self.past.dropped) {
            store.remove_past(&id, number);
        }
        let unsaved = std::mem::take(&mut self.past.unsaved);
        let mut per_species: Vec<(String, Vec<(u64, Population)>)> = Vec::new();
        for (id, number, population) in unsaved {
            match per_species.iter_mut().find(|(s, _)| *s == id) {
                Some((_, list)) => list.push((number, population)),
                None => per_species.push((id, vec![(number, population)])),
            }
        }
        let mut written = 0;
        let mut failure = None;
        for (id, list) in per_species {
            let skip = list.len().saturating_sub(PAST_WRITES_PER_SAVE);
            for (number, population) in &list[skip..] {
                if let Err(e) = store.write_past(&id, *number, population) {
                    failure.get_or_insert(e);
                    break;
                }
                written += 1;
            }
        }
        failure.map_or(Ok(written), Err)
    }

    /// Saves what changed since the last save, now (the timer and quitting
    /// call this). A failure is shown once as a notice and tried again later.
    pub fn autosave_now(&mut self) {
        self.since_save = 0.0;
        if self.store.is_none() {
            return;
        }
        let result = self
            .snapshot()
            .and_then(|snap| match &mut self.store {
                Some(store) => store.write(&snap),
                None => Ok(0),
            })
            .and_then(|_| self.save_past());
        if let Err(e) = result {
            let text = format!("autosave failed: {e}");
            if self.notices.last().map(|n| &n.text) != Some(&text) {
                self.notify(true, text);
            }
        }
    }
}

/// A species' settings as `entry` saved them (its gesture aside), each
/// value checked: one out of range keeps the species' default.
pub(super) fn settings_from_entry(
    manifest: &phenotype_api::Manifest,
    entry: &SpeciesEntry,
) -> Settings {
    let mut settings = Settings::for_species(manifest);
    settings.population_size = entry.population_size.clamp(1, MAX_INTERFACE_POPULATION);
    if let Some(n) = entry.offspring {
        settings.offspring = n.clamp(1, crate::engine::MAX_OFFSPRING);
    }
    if (0.0..=1.0).contains(&entry.mutation_rate) {
        settings.mutation_rate = entry.mutation_rate;
    }
    if entry.duration.is_finite() && entry.duration > 0.0 {
        settings.duration = entry.duration;
    }
    settings.user_weight = entry.user_weight.clamp(0.0, 1.0);
    for (f, w) in manifest.fitness.iter().zip(settings.weights.iter_mut()) {
        if let Some(v) = entry.weights.get(f.id.as_str()).filter(|v| v.is_finite()) {
            *w = v.max(0.0);
        }
    }
    if manifest.fitness_index(novelty::ID).is_none() {
        if let Some(v) = entry.weights.get(novelty::ID).filter(|v| v.is_finite()) {
            settings.novelty_weight = v.clamp(0.0, 5.0);
        }
    }
    settings
}

/// What a session file keeps of `state`, a state of `species` (its
/// population and gesture aside).
pub(super) fn entry_of(species: &crate::plugin::Species, state: &SpeciesState) -> SpeciesEntry {
    let s = &state.settings;
    SpeciesEntry {
        population_size: s.population_size,
        offspring: Some(s.offspring),
        mutation_rate: s.mutation_rate,
        duration: s.duration,
        user_weight: s.user_weight,
        weights: species
            .manifest()
            .fitness
            .iter()
            .zip(&s.weights)
            .map(|(f, w)| (f.id.to_string(), *w))
            .chain((s.novelty_weight > 0.0).then(|| (novelty::ID.to_owned(), s.novelty_weight)))
            .collect(),
        ratings: state.user_fitness.clone(),
        history: state.history.clone(),
        kept_history: Vec::new(),
    }
}

/// Per species, a phrase per individual id (origins, library links), as
/// the session keeps them.
type ById = BTreeMap<String, BTreeMap<u64, String>>;

/// The same as the session file writes it: ids as text (TOML's keys).
type ByIdText = BTreeMap<String, BTreeMap<String, String>>;

/// `saved` added to `kept`; an id that is not a number is left out.
fn read_by_id(kept: &mut ById, saved: &ByIdText) {
    for (species, by_id) in saved {
        let kept = kept.entry(species.clone()).or_default();
        for (id, text) in by_id {
            if let Ok(id) = id.parse() {
                kept.insert(id, text.clone());
            }
        }
    }
}

/// `kept` as the session file writes it.
fn written_by_id(kept: &ById) -> ByIdText {
    kept.iter()
        .map(|(species, by_id)| {
            let by_id = by_id
                .iter()
                .map(|(id, text)| (id.to_string(), text.clone()));
            (species.clone(), by_id.collect())
        })
        .collect()
}
