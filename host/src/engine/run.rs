//! One run of evolution, generation after generation: the one loop that
//! `cet evolve`, the window's biological clock and background evolution
//! share. A run owns its population, settings and novelty archive; each
//! generation is [`Run::evaluate`] (frozen genes held, every individual
//! scored, novelty added when weighted) then [`Run::breed`] (with the
//! user's ratings, if any).

use std::sync::Arc;

use super::{Engine, Evaluated, Settings, Stats};
use crate::{explore::novelty::Novelty, genotype::Population, plugin::Species};

/// A generation's evaluation, ready to breed from.
#[derive(Debug, Clone)]
pub struct Scored {
    /// Per individual, its outcome and descriptor.
    pub evaluated: Evaluated,
    /// The generation's statistics.
    pub stats: Stats,
    /// The mean novelty, when novelty is weighted.
    pub mean_novelty: Option<f32>,
}

/// A run of evolution of one species, moved to a worker thread and back
/// as a whole (the species is shared, the rest is the run's own).
#[derive(Clone)]
pub struct Run {
    /// The species evolved.
    pub species: Arc<Species>,
    /// The engine's settings for this run.
    pub settings: Settings,
    /// The current generation.
    pub population: Population,
    /// The behaviours seen so far, for novelty.
    pub novelty: Novelty,
    /// The engine: the run seed and the evaluation threads.
    pub engine: Engine,
    /// Genes held at a stored value, as (gene index, value), before each
    /// evaluation (`cet evolve --freeze-gene`).
    pub frozen: Vec<(usize, f32)>,
}

impl Run {
    /// A run of `species` from `population`.
    pub fn new(
        engine: Engine,
        species: Arc<Species>,
        settings: Settings,
        population: Population,
        novelty: Novelty,
    ) -> Self {
        Self {
            species,
            settings,
            population,
            novelty,
            engine,
            frozen: Vec::new(),
        }
    }

    /// Evaluates the current generation (its fitness recorded in each
    /// individual), frozen genes set first.
    pub fn evaluate(&mut self) -> Scored {
        for ind in &mut self.population.individuals {
            for &(gene, value) in &self.frozen {
                if let Some(v) = ind.genes.get_mut(gene) {
                    *v = value;
                }
            }
        }
        let (evaluated, stats, mean_novelty) = self.engine.evaluate_generation(
            &self.species,
            &mut self.population,
            &self.settings,
            &mut self.novelty,
        );
        Scored {
            evaluated,
            stats,
            mean_novelty,
        }
    }

    /// Replaces the generation with the next, bred by rank of the scores
    /// blended with `user`'s ratings (empty for none).
    pub fn breed(&mut self, scored: &Scored, user: &[f32]) {
        self.engine.breed(
            &self.species,
            &mut self.population,
            &self.settings,
            &scored.evaluated,
            user,
        );
    }
}
