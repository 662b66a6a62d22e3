//! Quality-diversity search (`cet explore`): MAP-Elites (Mouret and Clune
//! 2015) over the species' behaviour descriptors. Where the GA converges on
//! one answer, the archive keeps the best individual of every kind of
//! behaviour it has seen.
//!
//! Each batch is bred from the archive (a parent picked uniformly among the
//! elites, crossed with a second one half of the time, then mutated by gene
//! kind as the GA does, always changing at least one gene), evaluated on
//! every core by the [`Engine`] with the same weighted score as `cet
//! evolve`, and offered to the archive ([`archive::Archive::offer`]). Every
//! random choice comes from the run seed and the batch number, and
//! candidates are offered in order, so a seed gives the same archive on any
//! thread count.

pub mod archive;
pub mod novelty;

use phenotype_api::GeneKind;
use rand::Rng;

use crate::{
    engine::{Engine, Settings},
    ga,
    genotype::{Individual, Population},
    plugin::Species,
    seed::{self, Stream},
};
pub use archive::{Archive, Elite, Grid};

/// How to explore.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Evaluations in all.
    pub evaluations: usize,
    /// About how many cells the grid has.
    pub cells: usize,
    /// Candidates per batch (evaluated in parallel).
    pub batch: usize,
}

/// The state after a batch, as the log and the progress bar show it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Evaluations so far.
    pub evaluations: usize,
    /// Cells filled.
    pub filled: usize,
    /// Share of cells filled.
    pub coverage: f64,
    /// Sum of elite scores above the floor (see [`Outcome::floor`]).
    pub qd_score: f64,
    /// Best score so far.
    pub best: f32,
    /// Evaluations of this batch that faulted.
    pub faults: usize,
}

/// What an exploration found.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The archive.
    pub archive: Archive,
    /// The QD-score's floor: the lowest score of the first batch, so every
    /// elite counts what it gained over a random individual's worst.
    pub floor: f32,
    /// Evaluations made.
    pub evaluations: usize,
}

/// Runs MAP-Elites on `species` with `settings`' weights, clock and gesture.
/// The first batch is `init` (e.g. a genotype file's individuals) or random;
/// `report` hears the state and the archive after every batch and returns
/// whether to go on (the window stops an exploration that way).
pub fn explore(
    engine: &Engine,
    species: &Species,
    settings: &Settings,
    budget: Budget,
    init: Option<Population>,
    mut report: impl FnMut(&Progress, &Archive) -> bool,
) -> Result<Outcome, String> {
    let manifest = species.manifest();
    let dims = manifest.descriptors.len();
    if dims == 0 {
        return Err(format!(
            "species `{}` declares no behaviour descriptors, so there is nothing to spread \
             an archive over",
            species.id()
        ));
    }
    if budget.evaluations == 0 || budget.batch == 0 {
        return Err("explore needs at least one evaluation and a batch of at least one".into());
    }
    let grid = Grid::new(dims, budget.cells);
    let mut archive = Archive::new(grid);
    let kinds: Vec<GeneKind> = manifest.genes.iter().map(|g| g.known_kind()).collect();
    let switch = ga::crossover_rate(manifest.genes.len());
    let mut next_id = 0u64;
    let mut done = 0usize;
    let mut floor = None;
    let mut batch_number = 0u32;
    while done < budget.evaluations {
        // The first batch is the whole --init file, if there is one.
        let wanted = match (&init, batch_number) {
            (Some(p), 0) => p.len().max(1),
            _ => budget.batch,
        };
        let size = wanted.min(budget.evaluations - done);
        let mut rng = seed::rng(engine.run_seed(), Stream::Explore, u64::from(batch_number));
        let mut candidates = if batch_number == 0 {
            let mut first = match &init {
                Some(p) => p.clone(),
                None => Population::random(
                    manifest,
                    size,
                    &mut seed::rng(engine.run_seed(), Stream::Init, 0),
                ),
            };
            first.individuals.truncate(size);
            first
        } else {
            let elites: Vec<&Elite> = archive.elites().map(|(_, e)| e).collect();
            let mut pop = Population::random(manifest, 0, &mut rng);
            for _ in 0..size {
                let a = elites[rng.random_range(0..elites.len())];
                let mut parents = vec![a.individual.id];
                let mut genes = if rng.random::<bool>() && elites.len() > 1 {
                    let b = elites[rng.random_range(0..elites.len())];
                    if b.individual.id != a.individual.id {
                        parents.push(b.individual.id);
                    }
                    ga::crossover(&a.individual.genes, &b.individual.genes, switch, &mut rng)
                } else {
                    a.individual.genes.clone()
                };
                // A candidate identical to its parent would waste its
                // evaluation: mutate until something changed.
                let before = genes.clone();
                for _ in 0..16 {
                    ga::mutate(&mut genes, &kinds, settings.mutation_rate, &mut rng);
                    if genes != before {
                        break;
                    }
                }
                pop.individuals.push(Individual {
                    id: 0,
                    genes,
                    parents,
                    generation: batch_number,
                    fitness: None,
                    seed: None,
                });
            }
            pop
        };
        candidates.generation = batch_number;
        for ind in &mut candidates.individuals {
            ind.id = next_id;
            next_id += 1;
            ind.generation = batch_number;
        }
        let evaluated = engine.evaluate(species, &mut candidates, settings);
        let mut faults = 0;
        for ((ind, outcome), descriptor) in candidates
            .individuals
            .into_iter()
            .zip(&evaluated.outcomes)
            .zip(evaluated.descriptors)
        {
            let Ok((_, score)) = outcome else {
                faults += 1;
                continue;
            };
            floor = Some(match floor {
                Some(f) if batch_number > 0 => f,
                Some(f) => score.min(f),
                None => *score,
            });
            archive.offer(Elite {
                individual: ind,
                descriptor,
                score: *score,
            });
        }
        done += size;
        batch_number += 1;
        let f = floor.unwrap_or(0.0);
        let go_on = report(
            &Progress {
                evaluations: done,
                filled: archive.filled(),
                coverage: archive.coverage(),
                qd_score: archive.qd_score(f),
                best: archive.best().map_or(f32::NAN, |e| e.score),
                faults,
            },
            &archive,
        );
        if archive.filled() == 0 && batch_number > 0 {
            return Err(format!(
                "no individual of the first batch of `{}` evaluated without a fault",
                species.id()
            ));
        }
        if !go_on {
            break;
        }
    }
    Ok(Outcome {
        archive,
        floor: floor.unwrap_or(0.0),
        evaluations: done,
    })
}

/// The archive as a population, best first (each elite's `fitness` its
/// score), with the descriptors in the same order: what `cet explore --out`
/// writes and any `--init` reads.
pub fn to_population(species: &Species, outcome: &Outcome) -> (Population, Vec<Vec<f32>>) {
    let manifest = species.manifest();
    let mut pop = Population::random(manifest, 0, &mut seed::rng(0, Stream::Init, 0));
    let ranked = outcome.archive.ranked();
    let mut descriptors = Vec::with_capacity(ranked.len());
    for e in ranked {
        let mut ind = e.individual.clone();
        ind.fitness = Some(e.score);
        pop.individuals.push(ind);
        descriptors.push(e.descriptor.clone());
    }
    pop.generation = pop
        .individuals
        .iter()
        .map(|i| i.generation)
        .max()
        .unwrap_or(0);
    pop.next_id = pop.individuals.iter().map(|i| i.id + 1).max().unwrap_or(0);
    (pop, descriptors)
}
