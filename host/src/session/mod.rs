//! The interface's state and logic, with no window: which species is shown,
//! its settings, the live phenotypes in the windows, interactive fitness, the
//! engine's biological clock, background evolution and files. The egui code
//! in `ui` only draws this and calls its methods, so the whole
//! interface logic is testable headless.

use std::{
    collections::HashMap,
    path::{Path, PathBuf},
    sync::{
        atomic::{AtomicBool, Ordering},
        mpsc, Arc,
    },
    thread,
};

use phenotype_api::Gesture;

pub mod autosave;

use crate::{
    engine::{Engine, Run, Scored, Settings, Stats},
    explore::{
        novelty::{self, Novelty},
        Archive, Budget, Progress,
    },
    ga::{self, GaParams},
    genealogy::FamilyTree,
    genotype::{Library, Population},
    plugin::STEP_DT,
    plugin::{Catalog, DrawLimits, Drawing, Fault, Phenotype, PluginPath, Rescan, Species, Stage},
    seed::{self, Stream},
};
use autosave::{Snapshot, SpeciesEntry, Store};

/// Every species' earlier generations (the History panel's, and what
/// family trees reach), and those not yet saved with the session.
#[derive(Debug, Default)]
struct Past {
    /// Per species, oldest first, at most [`HISTORY_DEPTH`].
    generations: HashMap<String, Vec<Population>>,
    /// Kept since the last autosave, in order: each is written once.
    unsaved: Vec<(String, Population)>,
    /// Per species, the number the next saved generation's file gets.
    next: HashMap<String, u64>,
    /// Whether the session is saved (else nothing waits to be written).
    saving: bool,
}

impl Past {
    /// Keeps `population` as `species`' latest earlier generation.
    fn remember(&mut self, species: &str, population: Population) {
        let kept = self.generations.entry(species.to_owned()).or_default();
        kept.push(population.clone());
        if kept.len() > HISTORY_DEPTH {
            kept.remove(0);
        }
        if self.saving {
            self.unsaved.push((species.to_owned(), population));
        }
    }
}

/// At most this many earlier generations of one species are written per
/// save: a cheap species evolving in the background makes hundreds a
/// second, and each file is synced to disk on the UI thread. The others of
/// the batch are skipped (they stay in the running tool's history).
const PAST_WRITES_PER_SAVE: usize = 20;

/// The most individuals a population may have in the interface (the thesis').
pub const MAX_INTERFACE_POPULATION: usize = 100;

/// How fast holding the mouse in a window raises its fitness, per second.
pub const RATING_PER_SECOND: f32 = 0.5;

/// At most this many simulation steps per frame, so a slow frame does not
/// snowball into slower ones.
const MAX_STEPS_PER_FRAME: usize = 8;

/// How often the session is saved while it runs, in seconds of real time.
pub const AUTOSAVE_INTERVAL: f32 = 2.0;

/// A phenotype faulting this many times in one species quarantines the species
/// until the user resets or loads a population.
pub const SPECIES_FAULT_LIMIT: usize = 24;

/// Most steps an isolated species' windows catch up by in one frame after
/// their process was slow: beyond, the motion slows instead of jumping.
const MAX_OWED_STEPS: u32 = 30;

/// A frame in flight in an isolated species' process.
struct PendingFrame {
    stage: Arc<Stage>,
    /// Per result: the window and its phenotype's handle in `stage`.
    owners: Vec<(usize, u64)>,
    results: mpsc::Receiver<Vec<Result<Drawing, Fault>>>,
}

/// One window's phenotype.
pub struct Live {
    /// The running phenotype; `None` once it faulted.
    pub phenotype: Option<Phenotype>,
    /// What went wrong, shown on the window.
    pub fault: Option<String>,
    /// What it drew after the last step (empty before its first frame).
    pub drawing: Drawing,
}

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

/// Background evolution in progress on a worker thread.
struct Background {
    species: String,
    stop: Arc<AtomicBool>,
    /// Per generation: its statistics, the generation as evaluated (for
    /// the history) and the next one bred from it.
    updates: mpsc::Receiver<(Stats, Population, Population)>,
    handle: thread::JoinHandle<()>,
    latest: Option<Population>,
    /// A stop was asked for: the worker ends after its generation.
    stopping: bool,
}

/// The whole interface state.
pub struct Session {
    catalog: Catalog,
    plugin_path: PluginPath,
    engine: Engine,
    library: Library,
    states: HashMap<String, SpeciesState>,
    current: Option<usize>,
    live: Vec<Live>,
    /// Set when a window's phenotype was built and has not drawn yet.
    undrawn: bool,
    /// The frame an isolated species' process is stepping and drawing.
    frame: Option<PendingFrame>,
    /// Steps taken by the clock that the windows of an isolated species
    /// have not been stepped yet (a frame was in flight).
    owed_steps: u32,
    /// Frames of drawings that reached the windows.
    frames_drawn: u64,
    /// What a phenotype may draw per frame.
    limits: DrawLimits,
    accumulator: f32,
    background: Option<Background>,
    notices: Vec<Notice>,
    generation_counter: u64,
    store: Option<Store>,
    since_save: f32,
    /// Saved species that are not loaded now: kept as they were.
    unloaded: std::collections::BTreeMap<String, SpeciesEntry>,
    /// Exports running on their own threads: each reports its notice.
    exports: Vec<std::sync::mpsc::Receiver<Result<String, String>>>,
    /// Per species, the behaviours its generations showed (for novelty).
    novelty: HashMap<String, Novelty>,
    /// Per species, the generations it had before, oldest first (at most
    /// [`HISTORY_DEPTH`]), for the History panel.
    past: Past,
    /// MAP-Elites running on a worker thread, if any.
    exploration: Option<Exploration>,
    /// The clock's generation being evaluated, if any.
    judging: Option<Judging>,
    /// What Undo brings back, latest last, and what Redo does again.
    undo: Vec<Checkpoint>,
    redo: Vec<Checkpoint>,
}

/// A generation whose clock ran out, being evaluated on a worker thread
/// while its phenotypes go on moving in the windows.
struct Judging {
    species: String,
    handle: thread::JoinHandle<Judged>,
}

/// What the worker hands back: the run, its population with the engine's
/// scores and its novelty archive carried on, and the evaluation.
type Judged = (Run, Scored);

/// An exploration (MAP-Elites) running in the background.
struct Exploration {
    species: String,
    stop: Arc<AtomicBool>,
    updates: mpsc::Receiver<(Progress, Archive)>,
    handle: thread::JoinHandle<()>,
    archive: Option<Archive>,
    progress: Vec<Progress>,
}

/// How many actions Undo can take back.
pub const UNDO_DEPTH: usize = 100;

/// How many earlier generations of each species the History panel keeps.
pub const HISTORY_DEPTH: usize = 200;

/// A species' population and state as they were before an action.
#[derive(Debug, Clone)]
struct Checkpoint {
    /// What the action was ("New generation", "Reset population"...).
    action: &'static str,
    species: String,
    population: Population,
    state: SpeciesState,
    /// For a gene edit, which gene of which individual: successive edits of
    /// the same gene (one slider drag) are one action.
    gene: Option<(usize, usize)>,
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
            undrawn: false,
            frame: None,
            owed_steps: 0,
            frames_drawn: 0,
            limits: DrawLimits::default(),
            accumulator: 0.0,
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
            undo: Vec::new(),
            redo: Vec::new(),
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
    pub fn live(&self) -> &[Live] {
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

    fn notify(&mut self, error: bool, text: impl Into<String>) {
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

    // ---- phenotypes -------------------------------------------------------

    fn build_live(&self, species: &Species, index: usize) -> Live {
        let Some(pop) = self.population() else {
            return Live {
                phenotype: None,
                fault: Some("no population".into()),
                drawing: Drawing::default(),
            };
        };
        let Some(ind) = pop.individuals.get(index) else {
            return Live {
                phenotype: None,
                fault: Some("no individual".into()),
                drawing: Drawing::default(),
            };
        };
        let seed = self.engine.seed_of(pop, index);
        let gesture = self.state().and_then(|s| s.settings.gesture.clone());
        let built = species.build(&ind.genes, seed).and_then(|mut p| {
            if let Some(g) = &gesture {
                p.set_gesture(g)?;
            }
            Ok(p)
        });
        match built {
            Ok(p) => Live {
                phenotype: Some(p),
                fault: None,
                drawing: Drawing::default(),
            },
            Err(f) => Live {
                phenotype: None,
                fault: Some(f.to_string()),
                drawing: Drawing::default(),
            },
        }
    }

    fn rebuild_all(&mut self) {
        let Some(species) = self.species().cloned() else {
            self.live.clear();
            return;
        };
        if self.quarantined() {
            self.live.clear();
            return;
        }
        // What the grid shows is what it replays: each individual keeps the
        // seed it is first shown with, wherever it moves.
        self.stamp_seeds();
        // The old phenotypes go once the new ones are built, so that an
        // isolated species keeps its process from generation to generation.
        // A loaded file may hold more individuals than the interface shows.
        let n = self
            .population()
            .map_or(0, Population::len)
            .min(MAX_INTERFACE_POPULATION);
        let live: Vec<Live> = (0..n).map(|i| self.build_live(&species, i)).collect();
        let faults = live.iter().filter(|l| l.fault.is_some()).count();
        self.live = live;
        self.undrawn = true;
        // A new generation starts where its clock does.
        self.owed_steps = 0;
        self.record_faults(faults);
        if let Some(state) = self.state_mut() {
            state.clock = 0.0;
        }
    }

    fn rebuild_one(&mut self, index: usize) {
        let Some(species) = self.species().cloned() else {
            return;
        };
        self.stamp_seeds();
        let live = self.build_live(&species, index);
        let faulted = live.fault.is_some();
        if let Some(slot) = self.live.get_mut(index) {
            *slot = live;
            self.undrawn = true;
        }
        self.record_faults(faulted as usize);
    }

    /// Stamps the shown population's individuals that carry no seed yet
    /// ([`Engine::stamp_seeds`]).
    fn stamp_seeds(&mut self) {
        let engine = self.engine.clone();
        if let Some(pop) = self
            .species()
            .map(|s| s.id().to_owned())
            .and_then(|id| self.library.get_mut(&id))
        {
            engine.stamp_seeds(pop);
        }
    }

    /// The phenotype seed `individual` replays with: the one it carries;
    /// for one kept from before seeds were (an old autosave), the seed of
    /// its place in the current or a kept generation; else its
    /// generation's first place.
    pub fn replay_seed(&self, individual: &crate::genotype::Individual) -> u64 {
        if let Some(seed) = individual.seed {
            return seed;
        }
        let generations = self.population().into_iter().chain(self.past_generations());
        for pop in generations {
            if let Some(k) = pop.individuals.iter().position(|i| i.id == individual.id) {
                return self.engine.phenotype_seed(pop.generation, k);
            }
        }
        self.engine.phenotype_seed(individual.generation, 0)
    }

    fn record_faults(&mut self, n: usize) {
        if n == 0 {
            return;
        }
        let Some(id) = self.species().map(|s| s.id().to_owned()) else {
            return;
        };
        let Some(state) = self.states.get_mut(&id) else {
            return;
        };
        let before = state.faults;
        state.faults += n;
        if before < SPECIES_FAULT_LIMIT && state.faults >= SPECIES_FAULT_LIMIT {
            state.running = false;
            let text = format!(
                "species `{id}` is quarantined after {} faults: its phenotypes stopped; \
                 reset or load a population to try again",
                state.faults
            );
            self.live.clear();
            self.notify(true, text);
        }
    }

    /// Advances the live phenotypes by `dt` seconds of real time (in fixed
    /// steps) and runs the engine's biological clock.
    pub fn tick(&mut self, dt: f32) {
        self.poll_exports();
        self.poll_judging(false);
        if self.exploration.is_some() {
            self.poll_exploration();
            return;
        }
        self.since_save += dt.max(0.0);
        if self.since_save >= AUTOSAVE_INTERVAL {
            self.autosave_now();
        }
        if self.background.is_some() {
            self.poll_background();
            return;
        }
        self.accumulator =
            (self.accumulator + dt.clamp(0.0, 0.25)).min(STEP_DT * MAX_STEPS_PER_FRAME as f32);
        let mut steps = 0;
        while self.accumulator >= STEP_DT {
            self.accumulator -= STEP_DT;
            steps += 1;
        }
        if steps > 0 || self.undrawn {
            self.advance(steps);
        }
    }

    /// Advances everything by exactly one fixed step.
    pub fn step_once(&mut self) {
        self.advance(1);
    }

    /// Steps every window's phenotype `steps` fixed steps and draws it,
    /// then runs the clock. An isolated species' windows are stepped and
    /// drawn by its own process, one message a frame, while this thread
    /// paints the last frame's drawings: a hung plugin then never freezes
    /// the interface, it only stops its windows until the deadline.
    fn advance(&mut self, steps: u32) {
        let stage = self.live.iter().find_map(|l| {
            let (stage, _) = l.phenotype.as_ref()?.stage_handle()?;
            Some(stage.clone())
        });
        match stage {
            Some(stage) => self.advance_apart(stage, steps),
            None => self.advance_here(steps),
        }
        for _ in 0..steps {
            let due = match self.state_mut() {
                Some(state) if state.running => {
                    state.clock += STEP_DT;
                    state.clock >= state.settings.duration
                }
                _ => false,
            };
            if due && self.judging.is_none() {
                self.start_judging();
            }
        }
    }

    /// [`Self::advance`] for phenotypes in this process.
    fn advance_here(&mut self, steps: u32) {
        self.undrawn = false;
        self.frames_drawn += 1;
        let limits = self.limits;
        let mut faults = 0;
        for live in &mut self.live {
            if let Some(p) = &mut live.phenotype {
                if let Err(f) = p.advance(steps, STEP_DT, &limits, &mut live.drawing) {
                    live.fault = Some(f.to_string());
                    live.phenotype = None;
                    faults += 1;
                }
            }
        }
        self.record_faults(faults);
    }

    /// [`Self::advance`] for phenotypes in `stage`: collects the frame in
    /// flight if it is done and, if none is in flight, sends the next with
    /// every step owed since.
    fn advance_apart(&mut self, stage: Arc<Stage>, steps: u32) {
        self.owed_steps = (self.owed_steps + steps).min(MAX_OWED_STEPS);
        // A frame of another species (shown before a switch or a rescan) is
        // not waited for.
        if self
            .frame
            .as_ref()
            .is_some_and(|f| !Arc::ptr_eq(&f.stage, &stage))
        {
            self.frame = None;
        }
        self.poll_frame();
        if self.frame.is_some() || (self.owed_steps == 0 && !self.undrawn) {
            return;
        }
        let owners: Vec<(usize, u64)> = self
            .live
            .iter()
            .enumerate()
            .filter_map(|(i, l)| Some((i, l.phenotype.as_ref()?.stage_handle()?.1)))
            .collect();
        let handles: Vec<u64> = owners.iter().map(|(_, h)| *h).collect();
        let (tx, results) = mpsc::channel();
        let (worker_stage, limits, n) = (stage.clone(), self.limits, self.owed_steps);
        thread::spawn(move || {
            let _ = tx.send(worker_stage.frame(&handles, n, STEP_DT, &limits));
        });
        self.frame = Some(PendingFrame {
            stage,
            owners,
            results,
        });
        self.owed_steps = 0;
        self.undrawn = false;
    }

    /// Takes the frame in flight's drawings and faults if it is done. A
    /// window rebuilt meanwhile ignores its old phenotype's result.
    fn poll_frame(&mut self) {
        let Some(pending) = &self.frame else {
            return;
        };
        let results = match pending.results.try_recv() {
            Ok(r) => Some(r),
            Err(mpsc::TryRecvError::Empty) => return,
            Err(mpsc::TryRecvError::Disconnected) => None,
        };
        let Some(pending) = self.frame.take() else {
            return;
        };
        self.frames_drawn += 1;
        let mut faults = 0;
        for ((i, handle), result) in pending.owners.into_iter().zip(results.unwrap_or_default()) {
            let Some(live) = self.live.get_mut(i) else {
                continue;
            };
            let same = live
                .phenotype
                .as_ref()
                .and_then(|p| p.stage_handle())
                .is_some_and(|(s, h)| Arc::ptr_eq(s, &pending.stage) && h == handle);
            if !same {
                continue;
            }
            match result {
                Ok(d) => live.drawing = d,
                Err(f) => {
                    live.fault = Some(f.to_string());
                    live.phenotype = None;
                    faults += 1;
                }
            }
        }
        self.record_faults(faults);
    }

    /// How many frames of drawings have reached the windows: one per frame
    /// that stepped, unless an isolated species' process fell behind.
    pub fn frames_drawn(&self) -> u64 {
        self.frames_drawn
    }

    /// What a phenotype may draw per frame (the previews draw within it
    /// too).
    pub fn limits(&self) -> DrawLimits {
        self.limits
    }

    // ---- Watson and Crick level -------------------------------------------

    /// Sets gene `gene` of individual `index` and rebuilds its phenotype, so
    /// the change shows at once.
    pub fn set_gene(&mut self, index: usize, gene: usize, value: f32) {
        let Some(id) = self.species().map(|s| s.id().to_owned()) else {
            return;
        };
        self.checkpoint("Gene change", Some((index, gene)));
        let Some(pop) = self.library.get_mut(&id) else {
            return;
        };
        let Some(slot) = pop
            .individuals
            .get_mut(index)
            .and_then(|i| i.genes.get_mut(gene))
        else {
            return;
        };
        *slot = if value.is_finite() {
            value.clamp(0.0, 1.0)
        } else {
            0.5
        };
        self.rebuild_one(index);
    }

    // ---- Darwin level -----------------------------------------------------

    /// Changes the engine's settings of the current species. A new population
    /// size applies at once: new random individuals join, or the last leave.
    pub fn update_settings(&mut self, change: impl FnOnce(&mut Settings)) {
        let Some(species) = self.species().cloned() else {
            return;
        };
        let id = species.id().to_owned();
        let Some(state) = self.states.get_mut(&id) else {
            return;
        };
        let before = state.settings.clone();
        change(&mut state.settings);
        let s = &mut state.settings;
        s.population_size = s.population_size.clamp(1, MAX_INTERFACE_POPULATION);
        s.mutation_rate = s.mutation_rate.clamp(0.0, 1.0);
        s.duration = s.duration.clamp(STEP_DT, 600.0);
        s.user_weight = s.user_weight.clamp(0.0, 1.0);
        for w in &mut s.weights {
            if !w.is_finite() || *w < 0.0 {
                *w = 0.0;
            }
        }
        let size = s.population_size;
        let gesture_changed = before.gesture != s.gesture;
        if size != before.population_size {
            self.resize_population(&species, size);
        } else if gesture_changed {
            self.rebuild_all();
        }
    }

    fn resize_population(&mut self, species: &Species, size: usize) {
        self.discard_judging();
        let manifest = species.manifest();
        let id = species.id();
        let counter = self.next_counter();
        let Some(pop) = self.library.get_mut(id) else {
            return;
        };
        if size < pop.len() {
            pop.individuals.truncate(size);
        } else {
            let extra = size - pop.len();
            let mut rng = seed::rng(self.engine.run_seed(), Stream::Init, counter);
            let fresh = Population::random(manifest, extra, &mut rng);
            for mut ind in fresh.individuals {
                ind.id = pop.fresh_id();
                ind.generation = pop.generation;
                pop.individuals.push(ind);
            }
        }
        if let Some(state) = self.states.get_mut(id) {
            state.user_fitness.resize(size, 0.0);
        }
        self.rebuild_all();
    }

    fn next_counter(&mut self) -> u64 {
        self.generation_counter += 1;
        seed::derive(
            self.engine.run_seed(),
            Stream::Breed,
            u64::MAX,
            self.generation_counter,
        )
    }

    /// Starts or stops the automatic evolution engine. Starting restarts the
    /// biological clock with the current generation.
    pub fn set_running(&mut self, running: bool) {
        if self.quarantined() {
            return;
        }
        let was = self.state().is_some_and(|s| s.running);
        if !running {
            self.discard_judging();
        }
        if let Some(state) = self.state_mut() {
            state.running = running;
        }
        if running && !was {
            self.rebuild_all();
        }
    }

    /// Seconds left on the biological clock, when the engine runs.
    pub fn countdown(&self) -> Option<f32> {
        self.state()
            .filter(|s| s.running)
            .map(|s| (s.settings.duration - s.clock).max(0.0))
    }

    /// The clock ran out: evaluate every individual on a worker thread (the
    /// windows go on moving; a hundred vertebrates take a good part of a
    /// second), then [`Self::poll_judging`] breeds the next generation.
    fn start_judging(&mut self) {
        let Some((id, mut run)) = self.work() else {
            return;
        };
        let handle = thread::spawn(move || {
            let scored = run.evaluate();
            (run, scored)
        });
        self.judging = Some(Judging {
            species: id,
            handle,
        });
    }

    /// A copy of the shown species' run for a worker thread, so the window
    /// goes on with its own. The worker carries the novelty archive on; the
    /// window's copy stays as it was (novelty only ever looks back, so that
    /// costs little).
    fn work(&self) -> Option<(String, Run)> {
        let species = self.species()?.clone();
        let id = species.id().to_owned();
        let run = Run::new(
            self.engine.clone(),
            species,
            self.states.get(&id)?.settings.clone(),
            self.library.get(&id)?.clone(),
            self.novelty.get(&id).cloned().unwrap_or_default(),
        );
        Some((id, run))
    }

    /// Whether the engine is evaluating a generation whose clock ran out.
    pub fn judging(&self) -> bool {
        self.judging.is_some()
    }

    /// Forgets the evaluation in progress, if any (its thread ends by
    /// itself and its result is dropped).
    fn discard_judging(&mut self) {
        self.judging = None;
    }

    /// Waits for the generation being evaluated, if any, and breeds the
    /// next; and for background evolution asked to stop, if any. Switching
    /// species, rescanning, exploring and quitting settle first; the user's
    /// own actions on the population (breeding, edits, undo, load, reset)
    /// drop an evaluation in progress instead, so it never breeds from
    /// under them.
    pub fn settle(&mut self) {
        self.poll_judging(true);
        if self.background_stopping() {
            self.finish_background();
        }
    }

    /// Breeds the next generation once the evaluation is done (or, with
    /// `wait`, after waiting for it): blend the engine's scores with the
    /// ratings given meanwhile, breed by rank, show the new generation.
    fn poll_judging(&mut self, wait: bool) {
        if !self
            .judging
            .as_ref()
            .is_some_and(|j| wait || j.handle.is_finished())
        {
            return;
        }
        let Some(judging) = self.judging.take() else {
            return;
        };
        let id = judging.species;
        let Ok((mut run, scored)) = judging.handle.join() else {
            // Stopped: the clock, already run out, would start it again at
            // once.
            if let Some(state) = self.states.get_mut(&id) {
                state.running = false;
            }
            self.notify(
                true,
                "the evaluation of a generation stopped with an internal error",
            );
            return;
        };
        let Some(species) = self
            .catalog
            .species()
            .iter()
            .find(|s| s.id() == id)
            .cloned()
        else {
            return;
        };
        let shown = self.species().is_some_and(|s| s.id() == id);
        let stats = scored.stats.clone();
        if shown {
            self.checkpoint("Evolution's generation", None);
        }
        let Some(state) = self.states.get(&id).cloned() else {
            return;
        };
        self.past.remember(&id, run.population.clone());
        // Bred as the species is now, with the settings and ratings given
        // while it was evaluated.
        run.species = species;
        run.settings = state.settings;
        run.breed(&scored, &state.user_fitness);
        self.novelty.insert(id.clone(), run.novelty);
        let pop = run.population;
        let size = pop.len();
        self.library.set(pop);
        if let Some(s) = self.states.get_mut(&id) {
            s.history.push(stats.clone());
            s.user_fitness = vec![0.0; size];
        }
        if stats.faults > 0 {
            self.notify(
                true,
                format!(
                    "generation {}: {} evaluations faulted{}",
                    stats.generation,
                    stats.faults,
                    scored.evaluated.first_fault_note()
                ),
            );
        }
        if shown {
            self.rebuild_all();
        }
    }

    /// The shown species' earlier generations, oldest first, each as it
    /// was when the next was bred (with the engine's scores or the user's
    /// ratings as fitness). Kept for this run of the tool, not saved.
    pub fn past_generations(&self) -> &[Population] {
        self.species()
            .and_then(|s| self.past.generations.get(s.id()))
            .map_or(&[], Vec::as_slice)
    }

    /// The family tree of individual `index` of the shown population,
    /// `depth` generations back at most, from the current population and
    /// the earlier generations kept (see [`Self::past_generations`]).
    pub fn family_tree(&self, index: usize, depth: usize) -> Option<FamilyTree> {
        let pop = self.population()?;
        let individual = pop.individuals.get(index)?;
        let kept = pop.individuals.iter().chain(
            self.past_generations()
                .iter()
                .rev()
                .flat_map(|p| p.individuals.iter()),
        );
        Some(FamilyTree::of(individual, kept, depth))
    }

    /// Brings individual `index` of earlier generation `past` (see
    /// [`Self::past_generations`]) back into the population, in place of
    /// the last individual, under a fresh id with the old one as its
    /// parent. Undoable.
    pub fn bring_back(&mut self, past: usize, index: usize) -> bool {
        let Some(old) = self
            .past_generations()
            .get(past)
            .and_then(|p| p.individuals.get(index).map(|i| (i.clone(), p.generation)))
        else {
            return false;
        };
        let (old, generation) = old;
        self.return_individual(old, generation)
    }

    /// Brings an ancestor from a family tree (see [`Self::family_tree`])
    /// back into the population, as [`Self::bring_back`] does. Undoable.
    pub fn bring_back_ancestor(&mut self, ancestor: &crate::genotype::Individual) -> bool {
        self.return_individual(ancestor.clone(), ancestor.generation)
    }

    /// `old`, of `generation`, in place of the last individual under a
    /// fresh id with the old one as its parent; a notice says so.
    fn return_individual(&mut self, old: crate::genotype::Individual, generation: u32) -> bool {
        let Some(id) = self.species().map(|s| s.id().to_owned()) else {
            return false;
        };
        let Some(fresh) = self.replace_last(
            &id,
            "Bring back from history",
            old.genes,
            vec![old.id],
            old.seed,
        ) else {
            return false;
        };
        self.notify(
            false,
            format!(
                "#{} of generation {generation} came back as #{fresh}",
                old.id
            ),
        );
        true
    }

    /// Puts `genes` in place of the last individual of `species`' population
    /// under a fresh id (undoable as `action`), shows it, and returns the id.
    /// `seed` is the phenotype seed it was evaluated with, so that it
    /// replays the same motion here (`None`: the seed of its new place).
    fn replace_last(
        &mut self,
        species: &str,
        action: &'static str,
        genes: Vec<f32>,
        parents: Vec<u64>,
        seed: Option<u64>,
    ) -> Option<u64> {
        self.checkpoint(action, None);
        let pop = self.library.get_mut(species)?;
        let fresh = pop.fresh_id();
        let generation = pop.generation;
        let index = pop.individuals.len().checked_sub(1)?;
        let seed = seed.unwrap_or_else(|| self.engine.phenotype_seed(generation, index));
        let slot = pop.individuals.last_mut()?;
        *slot = crate::genotype::Individual {
            id: fresh,
            genes,
            parents,
            generation,
            fitness: None,
            seed: Some(seed),
        };
        self.rebuild_one(index);
        Some(fresh)
    }

    /// Replaces the population with new random genes.
    pub fn reset_population(&mut self) {
        let Some(species) = self.species().cloned() else {
            return;
        };
        self.checkpoint("Reset population", None);
        let size = self.state().map_or(12, |s| s.settings.population_size);
        self.library.reset(species.manifest(), size);
        if let Some(state) = self.state_mut() {
            state.user_fitness = vec![0.0; size];
            state.history.clear();
            state.faults = 0;
        }
        self.rebuild_all();
    }

    // ---- Creator level ----------------------------------------------------

    /// Raises individual `index`'s interactive fitness as if the mouse were
    /// held in its window for `seconds`; capped at 1.0.
    pub fn hold(&mut self, index: usize, seconds: f32) {
        if let Some(f) = self.state_mut().and_then(|s| s.user_fitness.get_mut(index)) {
            *f = (*f + RATING_PER_SECOND * seconds.max(0.0)).min(1.0);
        }
    }

    /// Sets individual `index`'s interactive fitness (dragging its thermometer).
    pub fn set_rating(&mut self, index: usize, value: f32) {
        if let Some(f) = self.state_mut().and_then(|s| s.user_fitness.get_mut(index)) {
            *f = if value.is_finite() {
                value.clamp(0.0, 1.0)
            } else {
                0.0
            };
        }
    }

    /// Individual `index`'s interactive fitness.
    pub fn rating(&self, index: usize) -> f32 {
        self.state()
            .and_then(|s| s.user_fitness.get(index).copied())
            .unwrap_or(0.0)
    }

    fn breed_with(&mut self, parents: Option<usize>) {
        let Some(species) = self.species().cloned() else {
            return;
        };
        self.checkpoint(
            if parents.is_some() {
                "Asexual parent"
            } else {
                "New generation"
            },
            None,
        );
        let id = species.id().to_owned();
        let Some(state) = self.states.get(&id).cloned() else {
            return;
        };
        let counter = self.next_counter();
        let Some(pop) = self.library.get_mut(&id) else {
            return;
        };
        let params = GaParams::for_genes(&species.manifest().genes, state.settings.mutation_rate);
        let mut rng = seed::rng(self.engine.run_seed(), Stream::Breed, counter);
        let size = state.settings.population_size;
        let offspring = match parents {
            Some(parent) => ga::asexual(pop, parent, size, &params, &mut rng),
            None => ga::breed(pop, &state.user_fitness, size, &params, &mut rng),
        };
        // Kept with the ratings it was bred from as its fitness.
        let mut before = pop.clone();
        for (ind, r) in before.individuals.iter_mut().zip(&state.user_fitness) {
            if ind.fitness.is_none() && *r > 0.0 {
                ind.fitness = Some(*r);
            }
        }
        pop.replace_generation(offspring);
        self.past.remember(&id, before);
        if let Some(s) = self.states.get_mut(&id) {
            s.user_fitness = vec![0.0; size];
            s.clock = 0.0;
        }
        self.rebuild_all();
    }

    /// "New generation": breeds from the ratings given (none: equal chances;
    /// one: asexual from it; several: in proportion).
    pub fn new_generation(&mut self) {
        self.breed_with(None);
    }

    /// The asexual-parent tool: individual `index`'s variations become the
    /// next generation.
    pub fn asexual(&mut self, index: usize) {
        if self.population().is_some_and(|p| index < p.len()) {
            self.breed_with(Some(index));
        }
    }

    /// Sets (or clears) the gesture every phenotype of this species follows.
    pub fn set_gesture(&mut self, gesture: Option<Gesture>) {
        self.update_settings(|s| s.gesture = gesture);
    }

    // ---- background evolution ---------------------------------------------

    /// Whether background evolution is running.
    pub fn background_running(&self) -> bool {
        self.background.is_some()
    }

    /// Stops drawing and evolves the current species as fast as the machine
    /// allows on a worker thread; each generation's statistics join the
    /// history (the graph).
    pub fn start_background(&mut self) {
        if self.background.is_some() || self.quarantined() {
            return;
        }
        if self.species().is_none() {
            return;
        }
        self.checkpoint("Background evolution", None);
        let Some((id, mut run)) = self.work() else {
            return;
        };
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = mpsc::channel();
        let flag = Arc::clone(&stop);
        let handle = thread::spawn(move || {
            while !flag.load(Ordering::Relaxed) {
                let scored = run.evaluate();
                let evaluated = run.population.clone();
                run.breed(&scored, &[]);
                if tx
                    .send((scored.stats, evaluated, run.population.clone()))
                    .is_err()
                {
                    break;
                }
            }
        });
        self.live.clear();
        self.background = Some(Background {
            species: id,
            stop,
            updates: rx,
            handle,
            latest: None,
            stopping: false,
        });
    }

    fn poll_background(&mut self) {
        if self
            .background
            .as_ref()
            .is_some_and(|bg| bg.stopping && bg.handle.is_finished())
        {
            self.finish_background();
            return;
        }
        let Some(bg) = &mut self.background else {
            return;
        };
        let mut stats = Vec::new();
        let id = bg.species.clone();
        while let Ok((s, scored, pop)) = bg.updates.try_recv() {
            stats.push(s);
            self.past.remember(&id, scored);
            bg.latest = Some(pop);
        }
        if let Some(state) = self.states.get_mut(&id) {
            state.history.extend(stats);
        }
    }

    /// Starts exploring the current species (MAP-Elites over its behaviour
    /// descriptors, with its weights and clock, on every core) until
    /// [`Self::stop_explore`]; phenotypes pause meanwhile.
    pub fn start_explore(&mut self) {
        self.settle();
        if self.background.is_some() || self.exploration.is_some() || self.quarantined() {
            return;
        }
        let Some(species) = self.species().cloned() else {
            return;
        };
        if species.manifest().descriptors.is_empty() {
            self.notify(
                true,
                "this species declares no behaviour descriptors to explore",
            );
            return;
        }
        let id = species.id().to_owned();
        let Some(state) = self.states.get(&id) else {
            return;
        };
        let mut settings = state.settings.clone();
        settings.novelty_weight = 0.0;
        let engine = self.engine.clone();
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let (tx, rx) = mpsc::channel();
        let handle = thread::spawn(move || {
            let budget = Budget {
                evaluations: usize::MAX / 2,
                cells: 1296,
                batch: 100,
            };
            let _ = crate::explore::explore(&engine, &species, &settings, budget, None, |p, a| {
                tx.send((*p, a.clone())).is_ok() && !flag.load(Ordering::Relaxed)
            });
        });
        self.exploration = Some(Exploration {
            species: id,
            stop,
            updates: rx,
            handle,
            archive: None,
            progress: Vec::new(),
        });
    }

    /// Whether an exploration is running.
    pub fn exploring(&self) -> bool {
        self.exploration.is_some()
    }

    /// The running exploration's archive so far and its progress, batch by
    /// batch.
    pub fn exploration(&self) -> Option<(Option<&Archive>, &[Progress])> {
        self.exploration
            .as_ref()
            .map(|e| (e.archive.as_ref(), e.progress.as_slice()))
    }

    fn poll_exploration(&mut self) {
        if let Some(e) = &mut self.exploration {
            while let Ok((p, a)) = e.updates.try_recv() {
                e.progress.push(p);
                e.archive = Some(a);
            }
        }
    }

    /// Stops exploring (after the batch in progress) and shows the
    /// population again.
    pub fn stop_explore(&mut self) {
        let Some(e) = self.exploration.take() else {
            return;
        };
        e.stop.store(true, Ordering::Relaxed);
        drop(e.updates);
        if e.handle.join().is_err() {
            self.notify(true, "exploring stopped with an internal error");
        }
        self.rebuild_all();
    }

    /// Puts elite `id` of the exploration's archive into the population in
    /// place of its last individual (Undo takes it back).
    pub fn adopt_elite(&mut self, id: u64) -> bool {
        let Some(elite) = self
            .exploration
            .as_ref()
            .and_then(|e| e.archive.as_ref())
            .and_then(|a| a.elites().map(|(_, e)| e).find(|e| e.individual.id == id))
            .map(|e| (e.individual.genes.clone(), e.individual.seed))
        else {
            return false;
        };
        let (elite, seed) = elite;
        // Into the explored species, shown now if it was not.
        let Some(species) = self.exploration.as_ref().map(|e| e.species.clone()) else {
            return false;
        };
        if self.species().is_none_or(|s| s.id() != species) && !self.select_id(&species) {
            return false;
        }
        let Some(fresh) = self.replace_last(
            &species,
            "Adopt an explored individual",
            elite,
            Vec::new(),
            seed,
        ) else {
            return false;
        };
        self.notify(
            false,
            format!("explored elite {id} joined the population as #{fresh}"),
        );
        true
    }

    /// Asks background evolution to stop after the generation in progress,
    /// without waiting for it (a generation of a hundred vertebrates takes a
    /// good part of a second): the next ticks show the evolved population
    /// once the worker is done. See [`Self::background_stopping`].
    pub fn stop_background(&mut self) {
        if let Some(bg) = &mut self.background {
            bg.stop.store(true, Ordering::Relaxed);
            bg.stopping = true;
        }
    }

    /// Whether background evolution was asked to stop and is finishing its
    /// generation.
    pub fn background_stopping(&self) -> bool {
        self.background.as_ref().is_some_and(|bg| bg.stopping)
    }

    /// Stops background evolution, waiting for the generation in progress,
    /// and shows the evolved population again.
    fn finish_background(&mut self) {
        let Some(bg) = self.background.take() else {
            return;
        };
        bg.stop.store(true, Ordering::Relaxed);
        let mut latest = bg.latest;
        let mut stats = Vec::new();
        if bg.handle.join().is_err() {
            self.notify(true, "background evolution stopped with an internal error");
        }
        while let Ok((s, scored, pop)) = bg.updates.try_recv() {
            stats.push(s);
            self.past.remember(&bg.species, scored);
            latest = Some(pop);
        }
        let size = latest.as_ref().map_or(0, Population::len);
        if let Some(state) = self.states.get_mut(&bg.species) {
            state.history.extend(stats);
            if latest.is_some() {
                state.user_fitness = vec![0.0; size];
            }
        }
        if let Some(pop) = latest {
            self.library.set(pop);
        }
        self.rebuild_all();
    }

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
        let gesture = self.state().and_then(|s| s.settings.gesture.clone());
        let path = path.to_path_buf();
        let (tx, rx) = std::sync::mpsc::channel();
        let spawned = std::thread::Builder::new()
            .name("cet-export".into())
            .spawn(move || {
                let result = crate::export::export(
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
                .map_err(|e| format!("export of #{id} to {} failed: {e}", path.display()));
                let _ = tx.send(result);
            });
        match spawned {
            Ok(_) => {
                self.exports.push(rx);
                true
            }
            Err(e) => {
                self.notify(true, format!("cannot start the export: {e}"));
                false
            }
        }
    }

    /// Whether an export is still running.
    pub fn exporting(&self) -> bool {
        !self.exports.is_empty()
    }

    /// Posts the notices of finished exports.
    fn poll_exports(&mut self) {
        let mut done = Vec::new();
        self.exports.retain(|rx| match rx.try_recv() {
            Ok(result) => {
                done.push(result);
                false
            }
            Err(std::sync::mpsc::TryRecvError::Empty) => true,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                done.push(Err("an export stopped without a word".into()));
                false
            }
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
                self.push_undo(before);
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

impl Session {
    // ---- undo -------------------------------------------------------------

    /// The current species as it is now, labelled with `action`.
    fn checkpoint_now(
        &self,
        action: &'static str,
        gene: Option<(usize, usize)>,
    ) -> Option<Checkpoint> {
        let species = self.species()?.id().to_owned();
        let population = self.library.get(&species)?.clone();
        let state = self.states.get(&species)?.clone();
        Some(Checkpoint {
            action,
            species,
            population,
            state,
            gene,
        })
    }

    fn push_undo(&mut self, checkpoint: Option<Checkpoint>) {
        let Some(c) = checkpoint else {
            return;
        };
        self.undo.push(c);
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Remembers the current species before `action` changes it. Successive
    /// edits of the same gene are one action.
    fn checkpoint(&mut self, action: &'static str, gene: Option<(usize, usize)>) {
        // The user's action is on the generation on screen: an evaluation
        // still running would breed from under it, so it is dropped (a
        // gene edit's window re-evaluates when the clock next runs out).
        self.discard_judging();
        if self.background_stopping() {
            self.finish_background();
        }
        let same_edit = gene.is_some()
            && self.undo.last().is_some_and(|c| {
                c.gene == gene && self.species().is_some_and(|s| s.id() == c.species)
            })
            && self.redo.is_empty();
        if !same_edit {
            let c = self.checkpoint_now(action, gene);
            self.push_undo(c);
        }
    }

    /// What Undo would take back, if anything.
    pub fn undo_action(&self) -> Option<&'static str> {
        self.undo.last().map(|c| c.action)
    }

    /// What Redo would do again, if anything.
    pub fn redo_action(&self) -> Option<&'static str> {
        self.redo.last().map(|c| c.action)
    }

    /// Takes back the last action (of any species: it is shown again), so
    /// its population, ratings, settings and graph are as they were before.
    /// Returns whether there was one. Not while evolving in the background.
    pub fn undo(&mut self) -> bool {
        self.travel(true)
    }

    /// Does again what Undo took back.
    pub fn redo(&mut self) -> bool {
        self.travel(false)
    }

    fn travel(&mut self, back: bool) -> bool {
        if self.background.is_some() {
            return false;
        }
        self.discard_judging();
        let Some(c) = (if back {
            self.undo.pop()
        } else {
            self.redo.pop()
        }) else {
            return false;
        };
        if self.species().is_none_or(|s| s.id() != c.species) && !self.select_id(&c.species) {
            // The species is no longer loaded: drop the step.
            return false;
        }
        let now = self.checkpoint_now(c.action, c.gene);
        if let Some(now) = now {
            if back {
                self.redo.push(now);
            } else {
                self.undo.push(now);
            }
        }
        let action = c.action;
        let mut state = c.state;
        state.running = false;
        self.library.set(c.population);
        self.states.insert(c.species, state);
        self.rebuild_all();
        self.notify(
            false,
            format!("{} {action}", if back { "undid" } else { "redid" }),
        );
        true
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

impl Session {
    // ---- autosave -----------------------------------------------------------

    /// Saves the session into `folder` from now on, every
    /// [`AUTOSAVE_INTERVAL`] seconds when something changed and on quit;
    /// with `restore`, first brings back the session saved there (each
    /// species' population, settings, ratings, gesture and graph, and the
    /// species shown). A saved species whose file is bad is named in a
    /// notice and starts afresh; the rest is restored.
    pub fn enable_autosave(&mut self, folder: PathBuf, restore: bool) {
        let store = Store::new(folder);
        // Only what happens from now on is to be saved.
        self.past.unsaved.clear();
        self.past.saving = true;
        if restore {
            match store.read() {
                Ok(Some(file)) => self.restore(&store, file),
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

    /// Where the session is saved, if it is.
    pub fn autosave_folder(&self) -> Option<&Path> {
        self.store.as_ref().map(Store::folder)
    }

    fn restore(&mut self, store: &Store, file: autosave::SessionFile) {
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
            let mut settings = Settings::for_species(manifest);
            settings.population_size = entry.population_size.clamp(1, MAX_INTERFACE_POPULATION);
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
            let gesture_path = store.path(&format!("{id}-gesture.toml"));
            if gesture_path.exists() {
                match crate::gesture_file::load(&gesture_path) {
                    Ok(g) => settings.gesture = Some(g),
                    Err(e) => self.notify(true, format!("the saved gesture was not restored: {e}")),
                }
            }
            let (past, problems) = store.read_past(&id, manifest);
            if let Some(p) = problems.first() {
                let more = problems.len() - 1;
                let text = if more > 0 {
                    format!("{p} (and {more} more): left out of `{id}`'s history")
                } else {
                    format!("{p}: left out of `{id}`'s history")
                };
                self.notify(true, text);
            }
            let next = past.last().map_or(0, |(last, _)| last.saturating_add(1));
            self.past.next.insert(id.clone(), next);
            let skip = past.len().saturating_sub(HISTORY_DEPTH);
            self.past.generations.insert(
                id.clone(),
                past.into_iter().skip(skip).map(|(_, p)| p).collect(),
            );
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
    fn snapshot(&self) -> Result<Snapshot, String> {
        let mut snapshot = Snapshot::new();
        let mut file = autosave::SessionFile {
            format: autosave::FORMAT,
            shown: self.species().map(|s| s.id().to_owned()),
            species: self.unloaded.clone(),
        };
        for (id, state) in &self.states {
            let Some(species) = self.catalog.get(id) else {
                continue;
            };
            // During background evolution its latest generation is what
            // there is to keep.
            let population = match &self.background {
                Some(bg) if &bg.species == id => bg.latest.as_ref().or(self.library.get(id)),
                _ => self.library.get(id),
            };
            let Some(population) = population else {
                continue;
            };
            let mut population = population.clone();
            population.weights = crate::genotype::term_weights(species, &state.settings.weights);
            snapshot.insert(format!("{id}.toml"), Some(population.to_toml()));
            let s = &state.settings;
            let gesture = match &s.gesture {
                Some(g) => Some(crate::gesture_file::to_toml(g)?),
                None => None,
            };
            snapshot.insert(format!("{id}-gesture.toml"), gesture);
            file.species.insert(
                id.clone(),
                SpeciesEntry {
                    population_size: s.population_size,
                    mutation_rate: s.mutation_rate,
                    duration: s.duration,
                    user_weight: s.user_weight,
                    weights: species
                        .manifest()
                        .fitness
                        .iter()
                        .zip(&s.weights)
                        .map(|(f, w)| (f.id.to_string(), *w))
                        .chain(
                            (s.novelty_weight > 0.0)
                                .then(|| (novelty::ID.to_owned(), s.novelty_weight)),
                        )
                        .collect(),
                    ratings: state.user_fitness.clone(),
                    history: state.history.clone(),
                },
            );
        }
        let text = toml::to_string(&file).map_err(|e| e.to_string())?;
        snapshot.insert("session.toml".to_owned(), Some(text));
        Ok(snapshot)
    }

    /// Writes the earlier generations kept since the last save, one file
    /// each (at most [`PAST_WRITES_PER_SAVE`] per species, the latest),
    /// numbers them on, and removes the files past [`HISTORY_DEPTH`].
    fn save_past(&mut self) -> Result<usize, String> {
        let Some(store) = &self.store else {
            return Ok(0);
        };
        let unsaved = std::mem::take(&mut self.past.unsaved);
        let mut per_species: Vec<(String, Vec<Population>)> = Vec::new();
        for (id, population) in unsaved {
            match per_species.iter_mut().find(|(s, _)| *s == id) {
                Some((_, list)) => list.push(population),
                None => per_species.push((id, vec![population])),
            }
        }
        let mut written = 0;
        let mut failure = None;
        for (id, list) in per_species {
            let next = self.past.next.entry(id.clone()).or_insert(0);
            let skip = list.len().saturating_sub(PAST_WRITES_PER_SAVE);
            *next = next.saturating_add(skip as u64);
            for population in &list[skip..] {
                if let Err(e) = store.write_past(&id, *next, population) {
                    failure.get_or_insert(e);
                    break;
                }
                *next = next.saturating_add(1);
                written += 1;
            }
            store.prune_past(&id, next.saturating_sub(HISTORY_DEPTH as u64));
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
