//! The Darwin level: the engine's settings, the biological clock and the
//! evaluation of a generation whose clock ran out (on a worker), the
//! history of earlier generations, family trees and bringing individuals
//! back.

use super::{worker::Worker, Judging, Session, MAX_INTERFACE_POPULATION};
use crate::{
    engine::{Run, Settings},
    genealogy::FamilyTree,
    genotype::Population,
    plugin::{Species, STEP_DT},
    seed::{self, Stream},
};

impl Session {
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
        let reweighted = before.weights != s.weights || before.novelty_weight != s.novelty_weight;
        // What changes a score has the shown generation scored again.
        if reweighted || gesture_changed || before.duration != state.settings.duration {
            self.rescore();
        }
        if size != before.population_size {
            self.resize_population(&species, size);
        } else if gesture_changed {
            self.rebuild_all();
        }
    }

    pub(super) fn resize_population(&mut self, species: &Species, size: usize) {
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

    pub(super) fn next_counter(&mut self) -> u64 {
        self.generation_counter += 1;
        seed::derive(
            self.engine.run_seed(),
            Stream::Breed,
            u64::MAX,
            self.generation_counter,
        )
    }

    /// Starts or stops the automatic evolution engine. Starting restarts the
    /// biological clock with the current generation, after stopping
    /// background evolution and exploration.
    pub fn set_running(&mut self, running: bool) {
        if self.quarantined() {
            return;
        }
        if running {
            self.stop_others(super::Activity::Clock);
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
    pub(super) fn start_judging(&mut self) {
        let Some((id, mut run)) = self.work() else {
            return;
        };
        match Worker::start("cet-clock", move |_| {
            let scored = run.evaluate();
            (run, scored)
        }) {
            Ok(worker) => {
                self.judging = Some(Judging {
                    species: id,
                    worker,
                })
            }
            Err(e) => self.notify(true, e),
        }
    }

    /// A copy of the shown species' run for a worker thread, so the window
    /// goes on with its own. The worker carries the novelty archive on; the
    /// window's copy stays as it was (novelty only ever looks back, so that
    /// costs little).
    pub(super) fn work(&self) -> Option<(String, Run)> {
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
    pub(super) fn discard_judging(&mut self) {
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
    pub(super) fn poll_judging(&mut self, wait: bool) {
        if !self
            .judging
            .as_ref()
            .is_some_and(|j| wait || j.worker.is_finished())
        {
            return;
        }
        let Some(mut judging) = self.judging.take() else {
            return;
        };
        let id = judging.species;
        let Ok((mut run, scored)) = judging.worker.join() else {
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
        // Rated or edited by hand while its clock ran: the user's work.
        let touched = state.user_fitness.iter().any(|r| *r > 0.0)
            || (run.population.individuals.iter()).any(|i| self.edited.contains(&i.id));
        let kept = super::past::Kept {
            weighting: Some(super::scoring::weighting_of(&run.settings)),
            protected: touched,
            number: None,
        };
        super::team::inherit(&mut self.library_links, &id, &run.population);
        let shelf = &self.shelf;
        self.past
            .remember(&id, run.population.clone(), kept, |p| shelf.holds(&id, p));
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
        self.species().map_or(&[], |s| self.past.of(s.id()))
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
        let Some(incoming) = self.incoming_from_history(past, index) else {
            return false;
        };
        self.place_last(&incoming)
    }

    /// Brings an ancestor from a family tree (see [`Self::family_tree`])
    /// back into the population, as [`Self::bring_back`] does. Undoable.
    pub fn bring_back_ancestor(&mut self, ancestor: &crate::genotype::Individual) -> bool {
        let Some(incoming) = self.incoming_ancestor(ancestor) else {
            return false;
        };
        self.place_last(&incoming)
    }

    /// Places `incoming` in place of the last window.
    fn place_last(&mut self, incoming: &super::Incoming) -> bool {
        let last = self
            .library
            .get(&incoming.species)
            .map_or(0, |p| p.len().saturating_sub(1));
        self.place(incoming, super::Place::Replace(last)).is_some()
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
}
