//! The user's own hands on the population: gene edits (the Watson and
//! Crick level), ratings and breeding from them (the Creator level), and
//! the gesture.

use phenotype_api::Gesture;

use super::{Session, RATING_PER_SECOND};
use crate::{
    ga::{self, GaParams},
    seed::{self, Stream},
};

impl Session {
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
        if let Some(ind) = pop.individuals.get(index) {
            self.edited.insert(ind.id);
        }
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

    pub(super) fn breed_with(&mut self, parents: Option<usize>) {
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
        // Bred by hand: the user's work, never thinned out.
        let kept = super::past::Kept {
            protected: true,
            ..Default::default()
        };
        super::team::inherit(&mut self.library_links, &id, &before);
        let shelf = &self.shelf;
        self.past
            .remember(&id, before, kept, |p| shelf.holds(&id, p));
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
}
