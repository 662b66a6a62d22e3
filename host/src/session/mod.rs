//! The interface's state and logic, with no window: which species is shown,
//! its settings, the live phenotypes in the windows, interactive fitness, the
//! engine's biological clock, background evolution and files. The egui code
//! in `ui` only draws this and calls its methods, so the whole
//! interface logic is testable headless.

use std::{collections::HashMap, sync::Arc};

pub mod autosave;
mod background;
pub mod clock;
mod creator;
mod darwin;
mod favourites;
mod files;
mod grid;
mod past;
mod persistence;
mod scoring;
mod team;
mod undo;
mod undo_saved;
mod worker;

pub use background::Activity;
pub use favourites::{Incoming, Place};
use past::Past;
pub use past::HISTORY_DEPTH;
pub use scoring::Best;
pub use team::{Connection, PublishForm, POLL_SECONDS};
use undo::UndoStack;
pub use undo::UNDO_DEPTH;
pub use undo_saved::SAVED_UNDO_STEPS;

use clock::FixedStep;
use worker::Worker;

use crate::{
    engine::{Engine, Run, Scored, Settings, Stats},
    explore::{novelty::Novelty, Archive, Progress},
    genotype::{Library, Population},
    plugin::{Catalog, DrawLimits, FramePump, PluginPath, Rescan, Species, Window},
};
use autosave::{SpeciesEntry, Store};

/// The most individuals a population may have in the interface (the thesis').
pub const MAX_INTERFACE_POPULATION: usize = 100;

/// How fast holding the mouse in a window raises its fitness, per second.
pub const RATING_PER_SECOND: f32 = 0.5;

/// How often the session is saved while it runs, in seconds of real time.
pub const AUTOSAVE_INTERVAL: f32 = 2.0;

/// A phenotype faulting this many times in one species quarantines the species
/// until the user resets or loads a population.
pub const SPECIES_FAULT_LIMIT: usize = 24;

/// What the interface keeps per species besides its population.
#[derive(Debug, Clone)]
pub struct SpeciesState {
    /// The engine's settings (weights, clock, mutation rate, size...).
    pub settings: Settings,
    /// Interactive fitness per individual, 0 to 1.
    pub user_fitness: Vec<f32>,
    /// Whether the automatic evolution engine is running.
    pub running: bool,
    /// Simulated seconds since the current generation appeared.
    pub clock: f32,
    /// One entry per evaluated generation (engine or background), for the graph.
    pub history: Vec<Stats>,
    /// Faults seen in this species since the last reset or load.
    pub faults: usize,
}

/// A message for the user.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Notice {
    /// True for errors, false for information.
    pub error: bool,
    /// The text.
    pub text: String,
}

/// The next generation Background bred, and the rest of the brood it was
/// chosen from ([`Run::reserve`]).
type Next = (Population, Vec<crate::genotype::Individual>);

/// Background evolution in progress on a worker thread.
struct Background {
    species: String,
    /// Reports per generation: its statistics, the generation as evaluated
    /// (for the history) and the next one bred from it.
    worker: Worker<(), (Stats, Population, Next)>,
    latest: Option<Next>,
    /// A stop was asked for: the worker ends after its generation.
    stopping: bool,
    /// The weights its generations are scored under.
    weighting: Option<scoring::Weighting>,
}

/// The whole interface state.
pub struct Session {
    catalog: Catalog,
    plugin_path: PluginPath,
    engine: Engine,
    library: Library,
    states: HashMap<String, SpeciesState>,
    current: Option<usize>,
    live: Vec<Window>,
    /// Steps the windows and collects their drawings.
    pump: FramePump,
    /// What a phenotype may draw per frame.
    limits: DrawLimits,
    /// Real time into the windows' fixed steps.
    stepping: FixedStep,
    background: Option<Background>,
    notices: Vec<Notice>,
    generation_counter: u64,
    store: Option<Store>,
    since_save: f32,
    /// Saved species that are not loaded now: kept as they were.
    unloaded: std::collections::BTreeMap<String, SpeciesEntry>,
    /// Exports running on their own threads: each reports its notice.
    exports: Vec<Worker<Result<String, String>>>,
    /// Per species, the behaviours its generations showed (for novelty).
    novelty: HashMap<String, Novelty>,
    /// Per species, the generations it had before, oldest first (at most
    /// [`HISTORY_DEPTH`]), for the History panel.
    past: Past,
    /// MAP-Elites running on a worker thread, if any.
    exploration: Option<Exploration>,
    /// The clock's generation being evaluated, if any.
    judging: Option<Judging>,
    /// What Undo brings back and what Redo does again.
    undo: UndoStack,
    /// The undo stack's files as last saved, with the stack's revision.
    undo_files: std::cell::RefCell<undo_saved::SavedSteps>,
    /// The shown generation being scored, if it is.
    scoring: Option<scoring::Scoring>,
    /// The last population scoring was started for (one try each).
    scored_signature: Option<u64>,
    /// Per species, the scores of its shown individuals under the current
    /// weights, by id: with a hash of the genes they were scored with.
    scores: HashMap<String, HashMap<u64, (u64, f32)>>,
    /// A search for the best so far, if one runs.
    best_search: Option<scoring::BestSearch>,
    /// What the last search found, until the interface asks.
    best_result: Option<Best>,
    /// The folder the last export went to.
    export_folder: Option<std::path::PathBuf>,
    /// Every species' favourites.
    shelf: favourites::Shelf,
    /// Individuals whose genes the user edited by hand (History keeps
    /// their generations).
    edited: std::collections::HashSet<u64>,
    /// Where individuals put into the population by hand came from
    /// ("from Explore, ..."), by id, where their parents do not say it.
    /// By species, then id (ids repeat across species); saved with the
    /// session.
    origins: std::collections::BTreeMap<String, std::collections::BTreeMap<u64, String>>,
    /// The team library, once opened.
    team: Option<team::Team>,
    /// Per species and id, the library entry an individual descends from
    /// (saved with the session).
    library_links: team::Links,
    /// Per species, the generation the clock chose as the fittest of a
    /// larger brood.
    chosen: HashMap<String, Chosen>,
}

/// A generation the clock (or Background) chose as the fittest of a larger
/// brood.
struct Chosen {
    /// Its number: a population shown with another is not the one chosen.
    generation: u32,
    /// The brood's size (what the grid's header says).
    brood: usize,
    /// The rest of the brood, with their scores, which breed beside it
    /// ([`Run::reserve`]); emptied when the weights, gesture or clock
    /// change, since its scores no longer compare.
    reserve: Vec<crate::genotype::Individual>,
}

/// A generation whose clock ran out, being evaluated on a worker thread
/// while its phenotypes go on moving in the windows; then, when the
/// species breeds more offspring than its grid shows, the brood bred from
/// it being cut down to its fittest ([`Run::select`]), still on a worker.
struct Judging {
    species: String,
    stage: Stage,
}

/// Where a [`Judging`] is.
enum Stage {
    /// The generation shown is being evaluated.
    Evaluating(Worker<Judged>),
    /// Its brood is being evaluated to keep the fittest.
    Selecting(Worker<Bred>),
}

/// What the worker hands back: the run, its population with the engine's
/// scores and its novelty archive carried on, and the evaluation.
type Judged = (Run, Scored);

/// A generation bred by the clock, ready to be shown.
struct Bred {
    /// The run, holding the next generation.
    run: Run,
    /// The generation it was bred from, with the engine's scores.
    evaluated: Population,
    /// The weights those scores are under.
    weighting: scoring::Weighting,
    /// Their statistics.
    stats: Stats,
    /// The first fault of the evaluation, as [`crate::engine::Evaluated::first_fault_note`] says it.
    fault_note: String,
    /// The next generation's scores when it was chosen from a brood
    /// ([`Run::select`]), in its order; empty when it was not.
    scores: Vec<Option<f32>>,
}

/// An exploration (MAP-Elites) running in the background.
struct Exploration {
    species: String,
    /// Reports the progress and the archive after each batch.
    worker: Worker<(), (Progress, Archive)>,
    archive: Option<Archive>,
    progress: Vec<Progress>,
}

impl Session {
    /// A session over the loaded species, showing the first one.
    /// `plugin_path` is where [`Self::rescan_plugins`] looks for new plugins.
    pub fn new(catalog: Catalog, plugin_path: PluginPath, run_seed: u64) -> Result<Self, String> {
        let engine = Engine::new(run_seed, None)?;
        let mut session = Self {
            catalog,
            plugin_path,
            engine,
            library: Library::new(run_seed),
            states: HashMap::new(),
            current: None,
            live: Vec::new(),
            pump: FramePump::default(),
            limits: DrawLimits::default(),
            stepping: FixedStep::default(),
            background: None,
            notices: Vec::new(),
            generation_counter: 0,
            store: None,
            since_save: 0.0,
            unloaded: Default::default(),
            exports: Vec::new(),
            novelty: HashMap::new(),
            past: Past::default(),
            exploration: None,
            judging: None,
            undo: UndoStack::default(),
            undo_files: Default::default(),
            scoring: None,
            scored_signature: None,
            scores: HashMap::new(),
            best_search: None,
            best_result: None,
            export_folder: None,
            origins: Default::default(),
            shelf: favourites::Shelf::default(),
            edited: Default::default(),
            team: None,
            library_links: Default::default(),
            chosen: HashMap::new(),
        };
        if !session.catalog.species().is_empty() {
            session.select(0);
        }
        Ok(session)
    }

    /// The loaded species and load errors.
    pub fn catalog(&self) -> &Catalog {
        &self.catalog
    }

    /// The index of the species shown.
    pub fn current_index(&self) -> Option<usize> {
        self.current
    }

    /// The species shown.
    pub fn species(&self) -> Option<&Arc<Species>> {
        self.current.and_then(|i| self.catalog.species().get(i))
    }

    /// Shows species `index` (channel surfing). Its population, settings and
    /// ratings are kept from the last time it was shown.
    pub fn select(&mut self, index: usize) {
        let Some(species) = self.catalog.species().get(index).cloned() else {
            return;
        };
        self.settle();
        self.finish_background();
        self.current = Some(index);
        let manifest = species.manifest();
        let state = self
            .states
            .entry(species.id().to_owned())
            .or_insert_with(|| SpeciesState {
                settings: Settings::for_species(manifest),
                user_fitness: Vec::new(),
                running: false,
                clock: 0.0,
                history: Vec::new(),
                faults: 0,
            });
        let size = state.settings.population_size;
        let pop = self.library.population(manifest, size);
        state.user_fitness.resize(pop.len(), 0.0);
        self.rebuild_all();
    }

    /// Shows the species with this id, if loaded.
    pub fn select_id(&mut self, id: &str) -> bool {
        match self.catalog.species().iter().position(|s| s.id() == id) {
            Some(i) => {
                self.select(i);
                true
            }
            None => false,
        }
    }

    /// The current species' state.
    pub fn state(&self) -> Option<&SpeciesState> {
        self.species().and_then(|s| self.states.get(s.id()))
    }

    fn state_mut(&mut self) -> Option<&mut SpeciesState> {
        let id = self.species()?.id().to_owned();
        self.states.get_mut(&id)
    }

    /// The current species' population.
    pub fn population(&self) -> Option<&Population> {
        self.species().and_then(|s| self.library.get(s.id()))
    }

    /// The windows' phenotypes, one per individual, in population order.
    pub fn live(&self) -> &[Window] {
        &self.live
    }

    /// Messages for the user, oldest first.
    pub fn notices(&self) -> &[Notice] {
        &self.notices
    }

    /// Forgets the messages shown so far.
    pub fn clear_notices(&mut self) {
        self.notices.clear();
    }

    /// Where individual `id` came from when it was put into the population
    /// by hand (from Explore, back from History), as a phrase.
    pub fn origin(&self, id: u64) -> Option<&str> {
        let species = self.species()?.id();
        self.origins.get(species)?.get(&id).map(String::as_str)
    }

    /// One error notice for files a restore left out of `what`: the first
    /// problem, and how many more there were.
    pub(super) fn notify_left_out(&mut self, problems: &[String], what: &str) {
        let Some(first) = problems.first() else {
            return;
        };
        let text = match problems.len() - 1 {
            0 => format!("{first}: left out of {what}"),
            more => format!("{first} (and {more} more): left out of {what}"),
        };
        self.notify(true, text);
    }

    /// Shows the user a notice (an error when `error`); the last 20 are
    /// kept.
    pub fn notify(&mut self, error: bool, text: impl Into<String>) {
        self.notices.push(Notice {
            error,
            text: text.into(),
        });
        if self.notices.len() > 20 {
            self.notices.remove(0);
        }
    }

    /// Whether the current species is quarantined after repeated faults.
    pub fn quarantined(&self) -> bool {
        self.state()
            .is_some_and(|s| s.faults >= SPECIES_FAULT_LIMIT)
    }

    /// Looks for plugins that appeared or were rebuilt on the plugin path
    /// and loads them without a restart. A rebuilt species keeps its
    /// population (genes matched by id) and its settings where they still fit.
    pub fn rescan_plugins(&mut self) -> Rescan {
        self.settle();
        // Each species' term ids before, to keep the weights of the terms
        // that remain (a fitness plugin appearing adds terms to many).
        let terms_before: HashMap<String, Vec<String>> = self
            .catalog
            .species()
            .iter()
            .map(|s| {
                let ids = s.manifest().fitness.iter().map(|f| f.id.to_string());
                (s.id().to_owned(), ids.collect())
            })
            .collect();
        let report = self.catalog.rescan(&self.plugin_path);
        for id in &report.replaced {
            let Some(species) = self.catalog.get(id).cloned() else {
                continue;
            };
            let manifest = species.manifest();
            self.library.adapt(manifest);
            if let Some(state) = self.states.get_mut(id) {
                let old = std::mem::replace(&mut state.settings, Settings::for_species(manifest));
                let fresh = &mut state.settings;
                fresh.population_size = old.population_size;
                fresh.mutation_rate = old.mutation_rate;
                fresh.duration = old.duration;
                fresh.user_weight = old.user_weight;
                fresh.gesture = old.gesture;
                fresh.novelty_weight = old.novelty_weight;
                if let Some(before) = terms_before.get(id) {
                    for (term, w) in before.iter().zip(&old.weights) {
                        if let Some(i) = manifest.fitness_index(term) {
                            fresh.weights[i] = *w;
                        }
                    }
                }
                state.faults = 0;
            }
        }
        for id in &report.added {
            self.notify(false, format!("new species `{id}` loaded"));
        }
        if report.fitness_changed {
            let ids: Vec<&str> = self
                .catalog
                .fitness_plugins()
                .iter()
                .map(|p| p.id())
                .collect();
            self.notify(
                false,
                format!(
                    "fitness plugins changed (now: {}); the species' fitness terms were updated",
                    if ids.is_empty() {
                        "none".to_owned()
                    } else {
                        ids.join(", ")
                    }
                ),
            );
        } else {
            for id in &report.replaced {
                self.notify(false, format!("species `{id}` reloaded from its new build"));
            }
        }
        for file in &report.failed {
            let reason = self
                .catalog
                .errors()
                .iter()
                .rev()
                .find(|e| &e.path == file)
                .map(|e| e.reason.clone())
                .unwrap_or_default();
            self.notify(true, format!("{}: {reason}", file.display()));
        }
        let current_replaced = self
            .species()
            .is_some_and(|s| report.replaced.iter().any(|id| id == s.id()));
        if current_replaced {
            self.rebuild_all();
        } else if self.current.is_none() && !self.catalog.species().is_empty() {
            self.select(0);
        }
        report
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        self.stop_explore();
        // Quitting saves the session, background evolution's latest
        // generation included.
        self.poll_judging(true);
        self.finish_background();
        self.autosave_now();
    }
}
