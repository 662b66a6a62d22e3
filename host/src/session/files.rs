//! Files the user saves and loads: populations, gestures, and exports
//! (each on a [`Worker`] of its own).

use std::path::{Path, PathBuf};

use super::{worker::Worker, Session, MAX_INTERFACE_POPULATION};
use crate::genotype::Population;

impl Session {
    // ---- files ------------------------------------------------------------

    /// Saves the current species' population to a genotype file.
    pub fn save(&mut self, path: &Path) -> bool {
        let Some(mut pop) = self.population().cloned() else {
            return false;
        };
        // Each individual carries its last fitness: the engine's score when
        // it was evaluated, else the rating the user gave it.
        let ratings = self
            .state()
            .map(|s| s.user_fitness.clone())
            .unwrap_or_default();
        for (ind, rating) in pop.individuals.iter_mut().zip(ratings) {
            if ind.fitness.is_none() && rating > 0.0 {
                ind.fitness = Some(rating);
            }
        }
        if let (Some(species), Some(state)) = (self.species(), self.state()) {
            pop.weights = crate::genotype::term_weights(species, &state.settings.weights);
        }
        match pop.save(path) {
            Ok(()) => {
                let text = format!("saved {} individuals to {}", pop.len(), path.display());
                self.notify(false, text);
                true
            }
            Err(e) => {
                self.notify(true, e.to_string());
                false
            }
        }
    }

    /// Saves the current species' gesture to a gesture file (the format of
    /// `cet evolve --gesture`).
    pub fn save_gesture(&mut self, path: &Path) -> bool {
        let Some(gesture) = self.state().and_then(|s| s.settings.gesture.clone()) else {
            self.notify(true, "there is no gesture to save: draw one first");
            return false;
        };
        match crate::gesture_file::save(path, &gesture) {
            Ok(()) => {
                let text = format!(
                    "saved the gesture ({} points) to {}",
                    gesture.points.len(),
                    path.display()
                );
                self.notify(false, text);
                true
            }
            Err(e) => {
                self.notify(true, e);
                false
            }
        }
    }

    /// Exports individual `index` of the current species to `path` as
    /// `options` say, through the same code as `cet export`, on a thread of
    /// its own (the window keeps running); a notice says when it is done or
    /// why it failed. Returns whether it started.
    pub fn export(&mut self, index: usize, path: &Path, options: crate::export::Options) -> bool {
        let (Some(species), Some(pop)) = (self.species().cloned(), self.population()) else {
            self.notify(true, "there is no species to export");
            return false;
        };
        let Some(ind) = pop.individuals.get(index) else {
            self.notify(true, format!("there is no individual {index} to export"));
            return false;
        };
        if let Err(e) = options.check(&species) {
            self.notify(true, format!("cannot export: {e}"));
            return false;
        }
        let genes = ind.genes.clone();
        let id = ind.id;
        let seed = self.engine.seed_of(pop, index);
        if let Some(folder) = path.parent().filter(|f| f.is_dir()) {
            self.export_folder = Some(folder.to_path_buf());
        }
        let gesture = self.state().and_then(|s| s.settings.gesture.clone());
        let path = path.to_path_buf();
        let spawned = Worker::start("cet-export", move |_| {
            crate::export::export(
                &species,
                &genes,
                seed,
                gesture.as_ref(),
                &options,
                &path,
                |_, _, _| {},
            )
            .map(|summary| {
                format!(
                    "exported #{id} to {} ({} as {}, {} frames, {} KiB)",
                    path.display(),
                    species.id(),
                    options.format,
                    summary.frames,
                    summary.bytes.div_ceil(1024)
                )
            })
            .map_err(|e| format!("export of #{id} to {} failed: {e}", path.display()))
        });
        match spawned {
            Ok(worker) => {
                self.exports.push(worker);
                true
            }
            Err(e) => {
                self.notify(true, format!("cannot start the export: {e}"));
                false
            }
        }
    }

    /// Where the export dialog starts: the folder of the last export
    /// (saved with the session), else the user's Pictures, Documents or
    /// home folder, never the working directory.
    pub fn export_folder(&self) -> PathBuf {
        if let Some(f) = self.export_folder.as_ref().filter(|f| f.is_dir()) {
            return f.clone();
        }
        let home = std::env::var_os("HOME").map(PathBuf::from);
        home.iter()
            .flat_map(|h| [h.join("Pictures"), h.join("Documents"), h.clone()])
            .find(|f| f.is_dir())
            .unwrap_or_else(std::env::temp_dir)
    }

    /// The file name an export of individual `index` is offered:
    /// `species-id-gGENERATION.ext`.
    pub fn export_name(&self, index: usize, extension: &str) -> String {
        let species = self.species().map_or("cet", |s| s.id());
        match self.population().and_then(|p| p.individuals.get(index)) {
            Some(ind) => format!("{species}-{}-g{}.{extension}", ind.id, ind.generation),
            None => format!("{species}-{index}.{extension}"),
        }
    }

    /// Whether an export is still running.
    pub fn exporting(&self) -> bool {
        !self.exports.is_empty()
    }

    /// Posts the notices of finished exports.
    pub(super) fn poll_exports(&mut self) {
        let mut done = Vec::new();
        self.exports.retain_mut(|worker| match worker.poll() {
            Some(result) => {
                done.push(result.unwrap_or_else(|why| Err(format!("an export: {why}"))));
                false
            }
            None => true,
        });
        for result in done {
            match result {
                Ok(text) => self.notify(false, text),
                Err(text) => self.notify(true, text),
            }
        }
    }

    /// Loads a gesture file as the current species' gesture; on any error
    /// the gesture stays as it was and the error is shown.
    pub fn load_gesture(&mut self, path: &Path) -> bool {
        match crate::gesture_file::load(path) {
            Ok(gesture) => {
                let n = gesture.points.len();
                self.set_gesture(Some(gesture));
                self.notify(
                    false,
                    format!("loaded a gesture of {n} points from {}", path.display()),
                );
                true
            }
            Err(e) => {
                self.notify(true, e);
                false
            }
        }
    }

    /// Loads a genotype file as the current species' population; on any error
    /// the population stays as it was and the error is shown.
    pub fn load(&mut self, path: &Path) -> bool {
        let Some(species) = self.species().cloned() else {
            return false;
        };
        self.discard_judging();
        let before = self.checkpoint_now("Load population", None);
        match self.library.load_file(path, species.manifest()) {
            Ok(()) => {
                if let Some(c) = before {
                    self.undo.push(c);
                }
                let n = self.population().map_or(0, Population::len);
                if let Some(state) = self.state_mut() {
                    state.user_fitness = vec![0.0; n];
                    state.settings.population_size = n.min(MAX_INTERFACE_POPULATION);
                    state.history.clear();
                    state.faults = 0;
                }
                self.notify(
                    false,
                    format!("loaded {n} individuals from {}", path.display()),
                );
                self.rebuild_all();
                true
            }
            Err(e) => {
                self.notify(true, e.to_string());
                false
            }
        }
    }
}
