//! The Darwin level: the engine's settings, the biological clock and the
//! evaluation of a generation whose clock ran out (on a worker), the
//! history of earlier generations, family trees and bringing individuals
//! back.

use super::{worker::Worker, Bred, Judging, Session, Stage, MAX_INTERFACE_POPULATION};
use crate::{
    engine::{Run, Scored, Settings},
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
        s.offspring = s.offspring.clamp(1, crate::engine::MAX_OFFSPRING);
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
        // What changes a score has the shown generation scored again, and
        // the reserve's scores no longer compare with its.
        if reweighted || gesture_changed || before.duration != state.settings.duration {
            if let Some(chosen) = self.chosen.get_mut(&id) {
                chosen.reserve.clear();
            }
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
                    stage: Stage::Evaluating(worker),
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
        let population = self.library.get(&id)?.clone();
        let mut run = Run::new(
            self.engine.clone(),
            species,
            self.states.get(&id)?.settings.clone(),
            population,
            self.novelty.get(&id).cloned().unwrap_or_default(),
        );
        // The rest of the brood the shown generation was chosen from
        // breeds beside it, while it is the one shown.
        if let Some(chosen) = self.chosen.get(&id) {
            if chosen.generation == run.population.generation {
                run.reserve = chosen.reserve.clone();
            }
        }
        Some((id, run))
    }

    /// Whether the engine is evaluating a generation whose clock ran out
    /// (or choosing the fittest of the brood bred from it).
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

    /// Moves the clock's judging on once its worker is done (or, with
    /// `wait`, after waiting for it): an evaluated generation is bred from
    /// (the engine's scores blended with the ratings given meanwhile); a
    /// brood larger than the grid goes to a worker to keep its fittest; a
    /// generation ready is shown.
    pub(super) fn poll_judging(&mut self, wait: bool) {
        loop {
            let done = match self.judging.as_ref().map(|j| &j.stage) {
                Some(Stage::Evaluating(w)) => w.is_finished(),
                Some(Stage::Selecting(w)) => w.is_finished(),
                None => return,
            };
            if !(wait || done) {
                return;
            }
            let Some(judging) = self.judging.take() else {
                return;
            };
            let id = judging.species;
            let bred = match judging.stage {
                Stage::Evaluating(mut worker) => match worker.join() {
                    Ok((run, scored)) => match self.breed_judged(&id, run, scored) {
                        Some(bred) => Some(bred),
                        // The species is gone (a rescan): nothing to show.
                        None => return,
                    },
                    Err(_) => None,
                },
                Stage::Selecting(mut worker) => worker.join().ok(),
            };
            let Some(bred) = bred else {
                // Stopped: the clock, already run out, would start it
                // again at once.
                if let Some(state) = self.states.get_mut(&id) {
                    state.running = false;
                }
                self.notify(
                    true,
                    "the evaluation of a generation stopped with an internal error",
                );
                return;
            };
            if !bred.run.needs_selection() {
                return self.show_bred(&id, bred);
            }
            match Worker::start("cet-selection", move |_| {
                let mut bred = bred;
                bred.scores = bred.run.select();
                bred
            }) {
                Ok(worker) => {
                    self.judging = Some(Judging {
                        species: id,
                        stage: Stage::Selecting(worker),
                    })
                }
                Err(e) => return self.notify(true, e),
            }
        }
    }

    /// Breeds from a generation the clock judged, as the species is now,
    /// with the settings and ratings given while it was evaluated. `None`
    /// when the species is gone.
    fn breed_judged(&mut self, id: &str, mut run: Run, scored: Scored) -> Option<Bred> {
        let species = self
            .catalog
            .species()
            .iter()
            .find(|s| s.id() == id)?
            .clone();
        let state = self.states.get(id)?;
        let evaluated = run.population.clone();
        let weighting = super::scoring::weighting_of(&run.settings);
        run.species = species;
        run.settings = state.settings.clone();
        run.breed(&scored, &state.user_fitness);
        Some(Bred {
            run,
            evaluated,
            weighting,
            fault_note: scored.evaluated.first_fault_note(),
            stats: scored.stats,
            scores: Vec::new(),
        })
    }

    /// Shows a generation the clock bred (Undo brings back the one before),
    /// keeping the one it was bred from in the history.
    fn show_bred(&mut self, id: &str, bred: Bred) {
        let Bred {
            run,
            evaluated,
            weighting,
            stats,
            fault_note,
            scores,
        } = bred;
        let shown = self.species().is_some_and(|s| s.id() == id);
        if shown {
            self.checkpoint("Evolution's generation", None);
        }
        let Some(state) = self.states.get(id) else {
            return;
        };
        // Rated or edited by hand while its clock ran: the user's work.
        let touched = state.user_fitness.iter().any(|r| *r > 0.0)
            || (evaluated.individuals.iter()).any(|i| self.edited.contains(&i.id));
        let kept = super::past::Kept {
            weighting: Some(weighting),
            protected: touched,
            number: None,
        };
        super::team::inherit(&mut self.library_links, id, &evaluated);
        let shelf = &self.shelf;
        self.past
            .remember(id, evaluated, kept, |p| shelf.holds(id, p));
        self.novelty.insert(id.to_owned(), run.novelty);
        let pop = run.population;
        let size = pop.len();
        // The selection scored the generation as the windows' tags would,
        // unless novelty counts or the settings changed since.
        let scored = (run.settings.novelty_weight == 0.0
            && Some(&run.settings) == self.states.get(id).map(|s| &s.settings))
        .then(|| {
            (pop.individuals.iter().zip(&scores))
                .map(|(ind, f)| crate::genotype::Individual {
                    fitness: *f,
                    ..ind.clone()
                })
                .collect::<Vec<_>>()
        });
        self.keep_chosen(id, &pop, run.reserve);
        self.library.set(pop);
        if let Some(scored) = scored {
            self.take_scores(id, &scored);
        }
        if let Some(s) = self.states.get_mut(id) {
            s.history.push(stats.clone());
            s.user_fitness = vec![0.0; size];
        }
        if stats.faults > 0 {
            self.notify(
                true,
                format!(
                    "generation {}: {} evaluations faulted{fault_note}",
                    stats.generation, stats.faults
                ),
            );
        }
        if shown {
            self.rebuild_all();
        }
    }

    /// Remembers `pop` as chosen from a brood, with the rest of the brood
    /// (`reserve`, empty: it was not chosen).
    pub(super) fn keep_chosen(
        &mut self,
        id: &str,
        pop: &Population,
        reserve: Vec<crate::genotype::Individual>,
    ) {
        if reserve.is_empty() {
            self.chosen.remove(id);
            return;
        }
        let chosen = super::Chosen {
            generation: pop.generation,
            brood: pop.len() + reserve.len(),
            reserve,
        };
        self.chosen.insert(id.to_owned(), chosen);
    }

    /// How many offspring the shown generation is the fittest of, when the
    /// clock chose it from a larger brood (the grid's header says so).
    pub fn chosen_from(&self) -> Option<usize> {
        let species = self.species()?.id();
        let pop = self.population()?;
        self.chosen
            .get(species)
            .filter(|c| c.generation == pop.generation)
            .map(|c| c.brood)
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
