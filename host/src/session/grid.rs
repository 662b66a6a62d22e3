//! The live grid and its frame pump: each window's phenotype, built from
//! its individual with the seed it carries, stepped at the fixed step and
//! drawn once a frame, here or (for a species in its own process) as one
//! message to its stage from a worker thread; faults per window and the
//! species' quarantine.

use std::{
    sync::{mpsc, Arc},
    thread,
};

use super::{
    Live, PendingFrame, Session, AUTOSAVE_INTERVAL, MAX_INTERFACE_POPULATION, MAX_OWED_STEPS,
    SPECIES_FAULT_LIMIT,
};
use crate::{
    genotype::Population,
    plugin::{DrawLimits, Drawing, Species, Stage, STEP_DT},
};

impl Session {
    // ---- phenotypes -------------------------------------------------------

    pub(super) fn build_live(&self, species: &Species, index: usize) -> Live {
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

    pub(super) fn rebuild_all(&mut self) {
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

    pub(super) fn rebuild_one(&mut self, index: usize) {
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
    pub(super) fn stamp_seeds(&mut self) {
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

    pub(super) fn record_faults(&mut self, n: usize) {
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
        let steps = self.stepping.advance(dt);
        if steps > 0 || self.undrawn {
            self.advance(steps);
        }
    }

    /// Steps every window's phenotype `steps` fixed steps and draws it,
    /// then runs the clock. An isolated species' windows are stepped and
    /// drawn by its own process, one message a frame, while this thread
    /// paints the last frame's drawings: a hung plugin then never freezes
    /// the interface, it only stops its windows until the deadline.
    pub(super) fn advance(&mut self, steps: u32) {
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
    pub(super) fn advance_here(&mut self, steps: u32) {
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
    pub(super) fn advance_apart(&mut self, stage: Arc<Stage>, steps: u32) {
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
    pub(super) fn poll_frame(&mut self) {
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
}
