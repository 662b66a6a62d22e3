//! The live grid: each window's phenotype, built from its individual with
//! the seed it carries and stepped at the fixed step by the
//! [`FramePump`](crate::plugin::FramePump); faults per window and the species' quarantine.

use super::{Session, AUTOSAVE_INTERVAL, MAX_INTERFACE_POPULATION, SPECIES_FAULT_LIMIT};
use crate::{
    genotype::Population,
    plugin::{DrawLimits, Species, Window, STEP_DT},
};

impl Session {
    // ---- phenotypes -------------------------------------------------------

    pub(super) fn build_live(&self, species: &Species, index: usize) -> Window {
        let Some(pop) = self.population() else {
            return Window::faulted("no population");
        };
        let Some(ind) = pop.individuals.get(index) else {
            return Window::faulted("no individual");
        };
        let seed = self.engine.seed_of(pop, index);
        let gesture = self.state().and_then(|s| s.settings.gesture.clone());
        Window::new(species.build(&ind.genes, seed).and_then(|mut p| {
            if let Some(g) = &gesture {
                p.set_gesture(g)?;
            }
            Ok(p)
        }))
    }

    /// Rebuilds every window (a new generation, a switch of species) and
    /// starts the clock of the generation shown.
    pub(super) fn rebuild_all(&mut self) {
        self.rebuild_changed(None);
        // A new generation starts where its clock does.
        self.pump.restart();
        if let Some(state) = self.state_mut() {
            state.clock = 0.0;
        }
    }

    /// Rebuilds only the windows whose individual changed (its genes or
    /// seed) since `before`, the population shown until now: Undo and Redo
    /// leave the others running where they are.
    pub(super) fn rebuild_changed(&mut self, before: Option<&Population>) {
        let Some(species) = self.species().cloned() else {
            self.live.clear();
            return;
        };
        if self.quarantined() {
            self.live.clear();
            return;
        }
        self.stamp_seeds();
        let Some(pop) = self.population() else {
            self.live.clear();
            return;
        };
        let n = pop.len().min(MAX_INTERFACE_POPULATION);
        let unchanged: Vec<bool> = (0..n)
            .map(|i| {
                let was = before.and_then(|b| b.individuals.get(i));
                let is = pop.individuals.get(i);
                let running = self.live.get(i).is_some_and(|l| l.phenotype.is_some());
                running
                    && was
                        .zip(is)
                        .is_some_and(|(a, b)| a.genes == b.genes && a.seed == b.seed)
            })
            .collect();
        let mut live = std::mem::take(&mut self.live);
        live.truncate(n);
        let mut faults = 0;
        for (i, keep) in unchanged.into_iter().enumerate() {
            if keep {
                continue;
            }
            let window = self.build_live(&species, i);
            faults += usize::from(window.fault.is_some());
            match live.get_mut(i) {
                Some(slot) => *slot = window,
                None => live.push(window),
            }
        }
        self.live = live;
        self.pump.redraw();
        self.record_faults(faults);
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
            self.pump.redraw();
        } else if index == self.live.len() && index < MAX_INTERFACE_POPULATION {
            // A window added to the grid.
            self.live.push(live);
            self.pump.redraw();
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
        self.poll_team(dt);
        // Calls a plugin's jail refused (the plugin went on): named once.
        for refusal in crate::plugin::jail::notices::take() {
            self.notify(true, refusal.sentence());
        }
        self.poll_exports();
        self.poll_judging(false);
        self.poll_scoring();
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
        if steps > 0 || self.pump.wants_frame() {
            self.advance(steps);
        }
    }

    /// Steps every window's phenotype `steps` fixed steps and draws it
    /// (through the [`FramePump`](crate::plugin::FramePump), here or in the species' own process),
    /// then runs the clock.
    pub(super) fn advance(&mut self, steps: u32) {
        let faults = self.pump.advance(&mut self.live, steps, &self.limits);
        self.record_faults(faults);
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

    /// How many frames of drawings have reached the windows: one per frame
    /// that stepped, unless an isolated species' process fell behind.
    pub fn frames_drawn(&self) -> u64 {
        self.pump.frames_drawn()
    }

    /// What a phenotype may draw per frame (the previews draw within it
    /// too).
    pub fn limits(&self) -> DrawLimits {
        self.limits
    }
}
