//! The automatic evolution engine: evaluate every phenotype for the biological
//! clock's duration, weight and sum its fitness terms, rank, and mate in
//! proportion to rank; optionally blended with the user's interactive fitness.
//!
//! Evaluation runs in parallel (rayon). Each individual's phenotype seed is
//! derived from the run seed, the generation and its index, and results are
//! combined in index order, so a run is bit-identical on any thread count.

mod run;

use std::sync::Arc;

use phenotype_api::{Gesture, Manifest};
pub use run::{Run, Scored};

use crate::{
    ga::{self, GaParams},
    genotype::Population,
    plugin::{Fault, Job, Sandbox, Species, STEP_DT},
    seed::{self, Stream},
};

/// Offspring the interface breeds per generation by default, of which its
/// grid shows the fittest. Breeding only the grid's twelve is too narrow a
/// search for the walkers: the Vertebrates walked within 30 generations
/// of the clock on 2 of seeds 1-10, and on 8 breeding 100 (`gait-report
/// --only window`, issue 22).
pub const DEFAULT_OFFSPRING: usize = 100;

/// The most offspring a generation may be bred as.
pub const MAX_OFFSPRING: usize = 1000;

/// The engine's settings, all user-adjustable.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Individuals per generation: the windows of the interface's grid.
    pub population_size: usize,
    /// Offspring bred per generation, of which the fittest
    /// `population_size` become the next generation ([`Run::select`]) and
    /// the rest breed beside them ([`Run::reserve`]); at most
    /// `population_size` breeds exactly the next generation. The
    /// interface breeds more than its grid shows so that a dozen windows
    /// are the best part of a population a hundred wide.
    pub offspring: usize,
    /// Per-gene mutation probability.
    pub mutation_rate: f32,
    /// The biological clock: seconds of simulated time per evaluation.
    pub duration: f32,
    /// Weight of each of the species' fitness terms, in manifest order.
    pub weights: Vec<f32>,
    /// How much interactive (user) fitness counts against automatic fitness,
    /// 0 (automatic only) to 1 (user only).
    pub user_weight: f32,
    /// The user's gesture, handed to every phenotype before it steps.
    pub gesture: Option<Gesture>,
    /// Weight of novelty ([`crate::explore::novelty`]), a reward for
    /// behaviour unlike the run's before; 0 for none.
    pub novelty_weight: f32,
}

impl Settings {
    /// The defaults for a species: its default duration and weights, 12
    /// individuals (the interface's grid) chosen from
    /// [`DEFAULT_OFFSPRING`] offspring, the default mutation rate for its
    /// genome ([`crate::ga::default_mutation_rate`]).
    pub fn for_species(manifest: &Manifest) -> Self {
        Self {
            population_size: 12,
            offspring: DEFAULT_OFFSPRING,
            mutation_rate: crate::ga::default_mutation_rate(manifest.genes.len()),
            duration: manifest.default_duration,
            weights: manifest.fitness.iter().map(|f| f.default_weight).collect(),
            user_weight: 0.0,
            gesture: None,
            novelty_weight: 0.0,
        }
    }

    /// How many offspring each generation is bred as: `offspring`, but
    /// never fewer than the population; exactly the population when the
    /// user's rating is all that counts (a user weight of 1), since the
    /// engine then has nothing of its own to choose the fittest by.
    pub fn brood(&self) -> usize {
        if self.user_weight >= 1.0 {
            self.population_size
        } else {
            self.offspring.max(self.population_size)
        }
    }

    /// Number of fixed steps one evaluation takes.
    pub fn steps(&self) -> usize {
        (self.duration.max(0.0) / STEP_DT).round() as usize
    }
}

/// The weighted sum of raw terms: rewards add `weight * value`, penalties
/// subtract it. Summed in f64; a score that does not fit a finite f32 (a
/// huge term times its weight) is a fault of the individual, so that no
/// infinity or NaN ever reaches the ranking, the statistics or the log.
pub fn weighted_score(manifest: &Manifest, weights: &[f32], terms: &[f32]) -> Result<f32, Fault> {
    let sum: f64 = manifest
        .fitness
        .iter()
        .zip(weights)
        .zip(terms)
        .map(|((info, w), v)| f64::from(info.sense.sign().unwrap_or(0.0) * w) * f64::from(*v))
        .sum();
    let score = sum as f32;
    if score.is_finite() {
        Ok(score)
    } else {
        let largest = manifest
            .fitness
            .iter()
            .zip(terms)
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(info, v)| format!(" (term `{}` is {v:e})", info.id))
            .unwrap_or_default();
        Err(Fault::BadOutput {
            call: "fitness",
            problem: format!("the weighted score {sum:e} is too large to rank{largest}"),
        })
    }
}

/// The seed the phenotype of individual `index` in `generation` of a run
/// seeded `run_seed` is built with: in evaluation, on screen and in exports.
pub fn phenotype_seed(run_seed: u64, generation: u32, index: usize) -> u64 {
    seed::derive(run_seed, Stream::Phenotype, generation as u64, index as u64)
}

/// One individual's evaluation: its raw terms and weighted score, or the fault.
pub type Outcome = Result<(Vec<f32>, f32), Fault>;

/// The evaluation of a whole generation.
#[derive(Debug, Clone)]
pub struct Evaluated {
    /// The generation evaluated.
    pub generation: u32,
    /// Per individual, in population order.
    pub outcomes: Vec<Outcome>,
    /// Per individual, its behaviour descriptor (empty for a fault or a
    /// species without descriptors).
    pub descriptors: Vec<Vec<f32>>,
}

impl Evaluated {
    /// The first fault, if any evaluation faulted, as the end of a
    /// sentence ("; first: the plugin's process crashed with ...").
    pub fn first_fault_note(&self) -> String {
        self.outcomes
            .iter()
            .find_map(|o| o.as_ref().err())
            .map(|f| format!("; first: {f}"))
            .unwrap_or_default()
    }

    /// The scores, `None` where the evaluation failed.
    pub fn scores(&self) -> Vec<Option<f32>> {
        self.outcomes
            .iter()
            .map(|o| o.as_ref().ok().map(|(_, s)| *s))
            .collect()
    }

    /// Mean and best score, and the mean of each raw term, over the individuals
    /// that evaluated without fault (NaN when none did).
    pub fn stats(&self, term_count: usize) -> Stats {
        let ok: Vec<&(Vec<f32>, f32)> = self
            .outcomes
            .iter()
            .filter_map(|o| o.as_ref().ok())
            .collect();
        let n = ok.len() as f64;
        let mean = ok.iter().map(|(_, s)| *s as f64).sum::<f64>() / n;
        // The best individual, the last of equals as `cet export
        // --individual best` picks it from the saved population.
        let fittest = ok.iter().max_by(|a, b| a.1.total_cmp(&b.1));
        let best = fittest.map_or(f32::NAN, |(_, s)| *s);
        let mean_terms = (0..term_count)
            .map(|t| (ok.iter().map(|(v, _)| v[t] as f64).sum::<f64>() / n) as f32)
            .collect();
        let best_terms = fittest.map_or_else(|| vec![f32::NAN; term_count], |(v, _)| v.clone());
        Stats {
            generation: self.generation,
            mean: mean as f32,
            best,
            mean_terms,
            best_terms,
            faults: self.outcomes.len() - ok.len(),
        }
    }
}

/// Summary of one generation, as the log and the graph show it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stats {
    /// Generation number.
    pub generation: u32,
    /// Mean weighted score.
    pub mean: f32,
    /// Best weighted score.
    pub best: f32,
    /// Mean raw value of each term, in manifest order.
    pub mean_terms: Vec<f32>,
    /// The best individual's raw terms, in manifest order (NaN when every
    /// evaluation faulted). Not saved with a session's fitness graph.
    #[serde(default, skip_serializing)]
    pub best_terms: Vec<f32>,
    /// Individuals whose evaluation failed.
    pub faults: usize,
}

/// Blends automatic scores with interactive fitness: the automatic scores are
/// rescaled to `[0, 1]` over the population (min to max), then mixed as
/// `(1 - user_weight) * auto + user_weight * user`. A failed evaluation keeps
/// only its user part, and none at all when the user weight is 0.
pub fn blend(auto: &[Option<f32>], user: &[f32], user_weight: f32) -> Vec<Option<f32>> {
    let u = user_weight.clamp(0.0, 1.0);
    let (lo, hi) = auto
        .iter()
        .flatten()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &s| {
            (lo.min(s), hi.max(s))
        });
    let span = hi - lo;
    auto.iter()
        .enumerate()
        .map(|(i, a)| {
            let user_part = u * user.get(i).copied().unwrap_or(0.0).clamp(0.0, 1.0);
            match a {
                Some(s) => {
                    let norm = if span > 0.0 { (s - lo) / span } else { 0.5 };
                    Some((1.0 - u) * norm + user_part)
                }
                None if u > 0.0 => Some(user_part),
                None => None,
            }
        })
        .collect()
}

/// The automatic evolution engine: the run seed and the threads that evaluate.
/// Cheap to clone; clones share the threads.
#[derive(Clone)]
pub struct Engine {
    run_seed: u64,
    pool: Arc<rayon::ThreadPool>,
    sandbox: Option<Arc<Sandbox>>,
}

impl Engine {
    /// An engine for the run seeded `run_seed`. `threads` of `None` uses
    /// every core.
    pub fn new(run_seed: u64, threads: Option<usize>) -> Result<Self, String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .build()
            .map_err(|e| format!("cannot start the evaluation threads: {e}"))?;
        Ok(Self {
            run_seed,
            pool: Arc::new(pool),
            sandbox: None,
        })
    }

    /// The same engine evaluating in `sandbox` (the species' plugin in its
    /// own process) instead of in this process.
    pub fn with_sandbox(mut self, sandbox: Arc<Sandbox>) -> Self {
        self.sandbox = Some(sandbox);
        self
    }

    /// The run seed.
    pub fn run_seed(&self) -> u64 {
        self.run_seed
    }

    /// The seed the phenotype of individual `index` in `generation` is built
    /// with, in evaluation and on screen alike.
    pub fn phenotype_seed(&self, generation: u32, index: usize) -> u64 {
        phenotype_seed(self.run_seed, generation, index)
    }

    /// The seed individual `index` of `population` is built with: the one it
    /// carries ([`crate::genotype::Individual::seed`]), else the seed of its
    /// place.
    pub fn seed_of(&self, population: &Population, index: usize) -> u64 {
        population
            .individuals
            .get(index)
            .and_then(|i| i.seed)
            .unwrap_or_else(|| self.phenotype_seed(population.generation, index))
    }

    /// Gives every individual of `population` that carries no seed yet the
    /// seed of its place, which it keeps from then on.
    pub fn stamp_seeds(&self, population: &mut Population) {
        let generation = population.generation;
        for (i, ind) in population.individuals.iter_mut().enumerate() {
            ind.seed
                .get_or_insert_with(|| phenotype_seed(self.run_seed, generation, i));
        }
    }

    /// Evaluates every individual of `population` in parallel with the seed
    /// each carries (stamped first where missing, [`Self::stamp_seeds`]) and
    /// records each one's score as its last fitness.
    pub fn evaluate(
        &self,
        species: &Species,
        population: &mut Population,
        settings: &Settings,
    ) -> Evaluated {
        self.stamp_seeds(population);
        let manifest = species.manifest();
        let steps = settings.steps();
        let weights = &settings.weights;
        let gesture = settings.gesture.as_ref();
        let generation = population.generation;
        let individuals = &population.individuals;
        // Only the fitness plugins the weights use measure.
        let active = species.weighted_plugins(weights);
        let weighted;
        let species = if active == species.active_plugins() {
            species
        } else {
            weighted = species.with_active_plugins(&active);
            &weighted
        };
        let jobs: Vec<Job> = individuals
            .iter()
            .enumerate()
            .map(|(i, ind)| Job {
                genes: ind.genes.clone(),
                seed: ind
                    .seed
                    .unwrap_or_else(|| self.phenotype_seed(generation, i)),
                steps,
                gesture: gesture.cloned(),
            })
            .collect();
        // Here or in the species' own process: the species knows (a
        // sandbox given to this engine serves instead of the species' own).
        let measured = species.evaluate_all(&jobs, &self.pool, self.sandbox.as_deref());
        let mut descriptors = Vec::with_capacity(measured.len());
        let outcomes: Vec<Outcome> = measured
            .into_iter()
            .map(|r| {
                let scored =
                    r.and_then(|m| weighted_score(manifest, weights, &m.terms).map(|s| (m, s)));
                match scored {
                    Ok((m, score)) => {
                        descriptors.push(m.descriptor);
                        Ok((m.terms, score))
                    }
                    Err(f) => {
                        descriptors.push(Vec::new());
                        Err(f)
                    }
                }
            })
            .collect();
        for (ind, o) in population.individuals.iter_mut().zip(&outcomes) {
            ind.fitness = o.as_ref().ok().map(|(_, s)| *s);
        }
        Evaluated {
            generation,
            outcomes,
            descriptors,
        }
    }

    /// One generation's evaluation as every run does it (the command line,
    /// the window's clock and background evolution): evaluate, add novelty
    /// when it is weighted (`novelty` remembers the run's behaviours), and
    /// sum up. Returns the evaluation (for [`Self::breed`]), its statistics
    /// and the mean novelty (when weighted).
    pub fn evaluate_generation(
        &self,
        species: &Species,
        population: &mut Population,
        settings: &Settings,
        novelty: &mut crate::explore::novelty::Novelty,
    ) -> (Evaluated, Stats, Option<f32>) {
        let mut evaluated = self.evaluate(species, population, settings);
        let mean_novelty = if settings.novelty_weight > 0.0 {
            novelty.apply(population, &mut evaluated, settings.novelty_weight)
        } else {
            None
        };
        let stats = evaluated.stats(species.fitness_count());
        (evaluated, stats, mean_novelty)
    }

    /// Replaces the population with the next generation of
    /// `settings.population_size`, mated in proportion to the rank of each
    /// individual's blended fitness (`user` holds the interactive fitness per
    /// individual, empty for none).
    pub fn breed(
        &self,
        species: &Species,
        population: &mut Population,
        settings: &Settings,
        evaluated: &Evaluated,
        user: &[f32],
    ) {
        self.breed_scored(species, population, settings, &evaluated.scores(), user);
    }

    /// [`Self::breed`] from the scores themselves (`None` for a fault), in
    /// population order.
    pub fn breed_scored(
        &self,
        species: &Species,
        population: &mut Population,
        settings: &Settings,
        scores: &[Option<f32>],
        user: &[f32],
    ) {
        let blended = blend(scores, user, settings.user_weight);
        let weights = ga::rank_weights(&blended);
        let params = GaParams::for_genes(&species.manifest().genes, settings.mutation_rate);
        let mut rng = seed::rng(self.run_seed, Stream::Breed, population.generation as u64);
        let offspring = ga::breed(
            population,
            &weights,
            settings.population_size,
            &params,
            &mut rng,
        );
        population.replace_generation(offspring);
        self.stamp_seeds(population);
    }

    /// Checks that settings fit a species.
    pub fn check_settings(species: &Species, settings: &Settings) -> Result<(), String> {
        if settings.weights.len() != species.fitness_count() {
            return Err(format!(
                "{} weights given for the {} fitness terms of `{}`",
                settings.weights.len(),
                species.fitness_count(),
                species.id()
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_brood_is_the_offspring_unless_only_the_user_judges() {
        let mut s = Settings {
            population_size: 12,
            offspring: 100,
            mutation_rate: 0.1,
            duration: 1.0,
            weights: Vec::new(),
            user_weight: 0.5,
            gesture: None,
            novelty_weight: 0.0,
        };
        assert_eq!(s.brood(), 100);
        s.offspring = 5;
        assert_eq!(s.brood(), 12, "never fewer than the population");
        s.offspring = 100;
        s.user_weight = 1.0;
        assert_eq!(s.brood(), 12, "nothing automatic to choose by");
    }

    #[test]
    fn blend_rescales_auto_and_mixes_user() {
        let auto = [Some(-2.0), Some(0.0), Some(2.0), None];
        let user = [1.0, 0.0, 0.0, 0.5];
        assert_eq!(
            blend(&auto, &user, 0.0),
            vec![Some(0.0), Some(0.5), Some(1.0), None]
        );
        assert_eq!(
            blend(&auto, &user, 1.0),
            vec![Some(1.0), Some(0.0), Some(0.0), Some(0.5)]
        );
        let half = blend(&auto, &user, 0.5);
        assert_eq!(half[0], Some(0.5));
        assert_eq!(half[2], Some(0.5));
    }

    #[test]
    fn penalties_subtract() {
        use phenotype_api::FitnessInfo;
        let m = Manifest::new("s", "S", "1")
            .gene(phenotype_api::GeneInfo::real("a", "A", 0.0, 1.0))
            .fitness(FitnessInfo::reward("r", "R", 1.0, ""))
            .fitness(FitnessInfo::penalty("p", "P", 1.0, ""));
        assert_eq!(weighted_score(&m, &[2.0, 3.0], &[1.0, 1.0]), Ok(-1.0));
        // A huge but finite term times its weight overflows f32: a fault.
        let err = weighted_score(&m, &[10.0, 0.0], &[3e38, 0.0]).unwrap_err();
        assert!(err.to_string().contains("too large to rank"), "{err}");
    }
}
