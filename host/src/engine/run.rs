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
    /// The rest of the brood the population was chosen from
    /// ([`Self::select`]), each with its score as its fitness: parents at
    /// the next breeding beside the population, so that the run is a
    /// population as large as its brood of which the population is the
    /// fittest part. Empty when the population was not chosen.
    pub reserve: Vec<crate::genotype::Individual>,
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
            reserve: Vec::new(),
        }
    }

    /// Sets the frozen genes of every individual.
    fn hold_frozen(&mut self) {
        for ind in &mut self.population.individuals {
            for &(gene, value) in &self.frozen {
                if let Some(v) = ind.genes.get_mut(gene) {
                    *v = value;
                }
            }
        }
    }

    /// Evaluates the current generation (its fitness recorded in each
    /// individual), frozen genes set first.
    pub fn evaluate(&mut self) -> Scored {
        self.hold_frozen();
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
    /// blended with `user`'s ratings (empty for none): as a brood of
    /// [`Settings::brood`] offspring, which [`Self::select`] then cuts down
    /// to the population's size.
    pub fn breed(&mut self, scored: &Scored, user: &[f32]) {
        let mut settings = self.settings.clone();
        settings.population_size = self.settings.brood();
        // The reserve breeds beside the population, unrated.
        let mut scores = scored.evaluated.scores();
        scores.extend(self.reserve.iter().map(|i| i.fitness));
        let reserve = std::mem::take(&mut self.reserve);
        self.population.individuals.extend(reserve);
        self.engine.breed_scored(
            &self.species,
            &mut self.population,
            &settings,
            &scores,
            user,
        );
    }

    /// Whether the generation is a brood larger than the population, for
    /// [`Self::select`] to cut down.
    pub fn needs_selection(&self) -> bool {
        self.population.len() > self.settings.population_size
    }

    /// Keeps the fittest `population_size` individuals of a brood (see
    /// [`Self::breed`]): every offspring is evaluated as the next
    /// evaluation will judge it (its own phenotype seed, frozen genes
    /// held), and the kept ones stand best first, equals in brood order,
    /// faults last. Their fitness is cleared again (the generation is
    /// judged when its own clock runs out); their scores are returned, in
    /// order. The others go to [`Self::reserve`] with their scores.
    /// Novelty is not counted: it depends on what the run has seen by
    /// then. Does nothing (and returns no scores) when the generation is
    /// no larger than the population.
    pub fn select(&mut self) -> Vec<Option<f32>> {
        if !self.needs_selection() {
            return Vec::new();
        }
        self.hold_frozen();
        // Records each one's score as its fitness, a fault's as none.
        self.engine
            .evaluate(&self.species, &mut self.population, &self.settings);
        self.population.sort_fittest_first();
        self.reserve = self
            .population
            .individuals
            .split_off(self.settings.population_size);
        self.population
            .individuals
            .iter_mut()
            .map(|ind| ind.fitness.take())
            .collect()
    }
}
