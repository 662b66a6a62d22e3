//! Quality-diversity search (`cet explore`): MAP-Elites (Mouret and Clune
//! 2015) over the species' behaviour descriptors. Where the GA converges on
//! one answer, the archive keeps the best individual of every kind of
//! behaviour it has seen.
//!
//! Each batch is bred from the archive by the [`Operator`] (by default
//! iso+line-DD: a parent picked uniformly among the elites, moved a little
//! at random and along the line to a second elite), evaluated on every
//! core by the [`Engine`] with the same weighted score as `cet evolve`, and
//! offered to the archive ([`archive::Archive::offer`]). Every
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

/// How a candidate is bred from the archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Operator {
    /// Iso+line-DD (Vassiliades and Mouret 2018, "Discovering the elite
    /// hypervolume by leveraging interspecies correlation"): parent `x` and
    /// a second elite `y`, both picked uniformly, give `x + σ_iso·N(0, I) +
    /// σ_line·N(0, 1)·(y − x)` in the unit gene space (σ_iso from
    /// [`ISO_LENGTH`], σ_line [`LINE_SIGMA`]; cyclic genes the short way round, reflected or
    /// wrapped back into range as the GA does). The elites of a filled
    /// archive share much of their genes, so moving along the line between
    /// two finds good variations far more often than moving at random.
    #[default]
    IsoLineDd,
    /// The GA's: a uniform parent, crossed with a second one half of the
    /// time, then mutated by gene kind at the run's mutation rate, always
    /// changing at least one gene.
    Ga,
}

/// The share of each batch that is a GA's generation unless told otherwise
/// (see [`Budget::exploit`]).
pub const DEFAULT_EXPLOIT: f32 = 0.5;

/// The GA share breeds from its last generation plus the archive's best
/// `1/MIGRANT_SHARE` of its size.
pub const MIGRANT_SHARE: usize = 10;

/// Iso+line-DD's isotropic step, in unit gene space, is this over the square
/// root of the gene count: a step of about this length in all, whatever the
/// genome's size (the paper's 0.01 per gene on its 1000-gene arm is 0.32;
/// this tool's genomes of 8 to 44 genes explore best around 0.1: per gene
/// 0.035 for the tree, 0.015 for the Vertebrates).
pub const ISO_LENGTH: f32 = 0.1;
/// Iso+line-DD's step along the line between two elites (the paper's 0.2).
pub const LINE_SIGMA: f32 = 0.2;

impl Operator {
    /// The name `cet explore --operator` takes.
    pub fn name(self) -> &'static str {
        match self {
            Operator::IsoLineDd => "iso-line-dd",
            Operator::Ga => "ga",
        }
    }

    /// The operator called `name`; the error lists the names.
    pub fn parse(name: &str) -> Result<Self, String> {
        [Operator::IsoLineDd, Operator::Ga]
            .into_iter()
            .find(|o| o.name() == name)
            .ok_or_else(|| format!("unknown operator `{name}`: expected iso-line-dd or ga"))
    }
}

/// How to explore.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Evaluations in all.
    pub evaluations: usize,
    /// About how many cells the grid has.
    pub cells: usize,
    /// Candidates per batch (evaluated in parallel).
    pub batch: usize,
    /// How candidates are bred.
    pub operator: Operator,
    /// The share of each batch that is a GA's next generation (0: none,
    /// plain MAP-Elites): the first batch is its first generation, and each
    /// batch's share is bred from the last as `cet evolve` breeds (rank
    /// weights, crossover, mutation, no elitism), every child offered to
    /// the archive too. It climbs one kind of behaviour as far as a GA
    /// would while the rest of the batch spreads.
    pub exploit: Share,
}

/// How the GA share of each batch is set (see [`Budget::exploit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Share {
    /// The same share of every batch, 0 to 1.
    Fixed(f32),
    /// A straight line from `from` at the first evaluation towards `to` as
    /// the budget runs out (each batch takes the line's value where it
    /// starts, so the last is within a batch's worth of `to`): `0.9..0.3` climbs first and spreads more as the
    /// archive fills (Vertebrates and stick figure 2D with travel alone,
    /// seeds 1-5: the best rose from 0.79 and 0.90 of the GA's to 0.97 and
    /// 1.08, with 2% fewer cells; see the README's explore section).
    Line {
        /// The share of the first batches.
        from: f32,
        /// The share the line reaches when the budget is spent.
        to: f32,
    },
    /// Starts at the value and moves from batch to batch towards the part
    /// of the batch whose candidates the archive takes more often (each
    /// part's share of new or better elites per candidate, smoothed over
    /// batches, between [`ADAPTIVE_RANGE`]'s ends).
    Adaptive(f32),
}

impl Default for Share {
    /// [`DEFAULT_EXPLOIT`] of every batch.
    fn default() -> Self {
        Share::Fixed(DEFAULT_EXPLOIT)
    }
}

impl Share {
    /// Reads `cet explore --exploit`: a share (`0.5`), a line (`0.9..0.3`)
    /// or `auto` (adaptive from [`DEFAULT_EXPLOIT`]). Shares are 0 to 1.
    pub fn parse(text: &str) -> Result<Self, String> {
        let share = |t: &str| match t.trim().parse::<f32>() {
            Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
            _ => Err(format!(
                "`{text}`: expected a share from 0 to 1, a line FROM..TO of two, or auto"
            )),
        };
        if text == "auto" {
            return Ok(Share::Adaptive(DEFAULT_EXPLOIT));
        }
        match text.split_once("..") {
            Some((from, to)) => Ok(Share::Line {
                from: share(from)?,
                to: share(to)?,
            }),
            None => share(text).map(Share::Fixed),
        }
    }

    /// The share where the run starts.
    fn start(self) -> f32 {
        match self {
            Share::Fixed(s) | Share::Adaptive(s) | Share::Line { from: s, .. } => s.clamp(0.0, 1.0),
        }
    }

    /// A line's share once `done` of `all` evaluations are made; `None`
    /// for the others, whose share is the last one.
    fn on_line(self, done: usize, all: usize) -> Option<f32> {
        let Share::Line { from, to } = self else {
            return None;
        };
        let along = (done as f64 / all.max(1) as f64).clamp(0.0, 1.0) as f32;
        Some((from + (to - from) * along).clamp(0.0, 1.0))
    }
}

/// The least and the most an adaptive GA share may take of a batch.
pub const ADAPTIVE_RANGE: (f32, f32) = (0.1, 0.9);

/// How much of an adaptive share's success rates each batch renews.
const ADAPTIVE_RATE: f32 = 0.3;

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
    // The GA's operators, for the GA share and `Operator::Ga` alike.
    let params = ga::GaParams::for_genes(&manifest.genes, settings.mutation_rate);
    let mut next_id = 0u64;
    let mut done = 0usize;
    let mut floor = None;
    let mut batch_number = 0u32;
    // The GA share's last generation and its scores.
    let mut climbers_last: Option<(Population, Vec<Option<f32>>)> = None;
    let mut share = budget.exploit.start();
    // The smoothed share of each part's candidates that the archive took
    // (GA share, spreading share), for `Share::Adaptive`.
    let mut success: Option<(f32, f32)> = None;
    while done < budget.evaluations {
        // The first batch is the whole --init file, if there is one.
        let wanted = match (&init, batch_number) {
            (Some(p), 0) => p.len().max(1),
            _ => budget.batch,
        };
        let size = wanted.min(budget.evaluations - done);
        if let Some(s) = budget.exploit.on_line(done, budget.evaluations) {
            share = s;
        }
        // The GA share of this batch (all of the first: a GA's first
        // generation is all random).
        let climbing = if batch_number == 0 {
            size
        } else {
            climbers(share, size)
        };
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
            // The GA's share: its next generation, bred from its last.
            if let Some((last, scores)) = &climbers_last {
                // Its parents: its last generation and the archive's best
                // few (what it lost it can find again: elitism).
                let mut parents = last.clone();
                let mut scores = scores.clone();
                let mut best: Vec<&&Elite> = elites.iter().collect();
                best.sort_by(|a, b| b.score.total_cmp(&a.score));
                for e in best.into_iter().take(climbing.div_ceil(MIGRANT_SHARE)) {
                    if parents.individuals.iter().all(|i| i.id != e.individual.id) {
                        parents.individuals.push(e.individual.clone());
                        scores.push(Some(e.score));
                    }
                }
                let weights = ga::rank_weights(&scores);
                pop.individuals = ga::breed(&mut parents, &weights, climbing, &params, &mut rng);
            }
            let breeder = Breeder {
                elites: &elites,
                operator: budget.operator,
                params: &params,
            };
            while pop.individuals.len() < size {
                let (genes, parents) = breeder.candidate(&mut rng);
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
        // The next GA generation breeds from this batch's share.
        let climbing = climbing.min(candidates.len());
        climbers_last = (share > 0.0 && climbing > 0).then(|| {
            let mut parents = candidates.clone();
            parents.individuals.truncate(climbing);
            let scores = evaluated.outcomes[..climbing]
                .iter()
                .map(|o| o.as_ref().ok().map(|(_, s)| *s))
                .collect();
            (parents, scores)
        });
        let mut faults = 0;
        let mut taken = [0usize; 2];
        for (k, ((ind, outcome), descriptor)) in candidates
            .individuals
            .into_iter()
            .zip(&evaluated.outcomes)
            .zip(evaluated.descriptors)
            .enumerate()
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
            let took = archive.offer(Elite {
                individual: ind,
                descriptor,
                score: *score,
            });
            taken[usize::from(k >= climbing)] += usize::from(took);
        }
        if matches!(budget.exploit, Share::Adaptive(_)) && batch_number > 0 {
            let rate = |n: usize, of: usize| n as f32 / of.max(1) as f32;
            let now = (rate(taken[0], climbing), rate(taken[1], size - climbing));
            let (ga, spread) = match success {
                Some((g, s)) => (
                    g + ADAPTIVE_RATE * (now.0 - g),
                    s + ADAPTIVE_RATE * (now.1 - s),
                ),
                None => now,
            };
            success = Some((ga, spread));
            if ga + spread > 0.0 {
                share = (ga / (ga + spread)).clamp(ADAPTIVE_RANGE.0, ADAPTIVE_RANGE.1);
            }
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

/// How many of a batch of `size` the GA's share is.
fn climbers(exploit: f32, size: usize) -> usize {
    (exploit.clamp(0.0, 1.0) * size as f32).round() as usize
}

/// Breeds the spreading share of a batch from the archive's elites, each
/// parent picked uniformly, by the operator.
struct Breeder<'a> {
    elites: &'a [&'a Elite],
    operator: Operator,
    params: &'a ga::GaParams,
}

impl Breeder<'_> {
    /// One candidate's genes and parents.
    fn candidate(&self, rng: &mut impl Rng) -> (Vec<f32>, Vec<u64>) {
        let uniform = |rng: &mut _| self.elites[Rng::random_range(rng, 0..self.elites.len())];
        let a = uniform(rng);
        let mut parents = vec![a.individual.id];
        if self.operator == Operator::IsoLineDd {
            let b = uniform(rng);
            if b.individual.id != a.individual.id {
                parents.push(b.individual.id);
            }
            let genes = iso_line(
                &a.individual.genes,
                &b.individual.genes,
                &self.params.kinds,
                rng,
            );
            return (genes, parents);
        }
        // The random draws in the order explore made them before
        // iso+line-DD, so `--operator ga --exploit 0` finds the same archive.
        let mut genes = if rng.random::<bool>() && self.elites.len() > 1 {
            let b = uniform(rng);
            if b.individual.id != a.individual.id {
                parents.push(b.individual.id);
            }
            ga::crossover(
                &a.individual.genes,
                &b.individual.genes,
                self.params.crossover_rate,
                rng,
            )
        } else {
            a.individual.genes.clone()
        };
        // A candidate identical to its parent would waste its evaluation:
        // mutate until something changed.
        let before = genes.clone();
        for _ in 0..16 {
            ga::mutate(
                &mut genes,
                &self.params.kinds,
                self.params.mutation_rate,
                rng,
            );
            if genes != before {
                break;
            }
        }
        (genes, parents)
    }
}

/// Iso+line-DD's variation of `x` towards or away from `y` (see
/// [`Operator::IsoLineDd`]), by gene kind: cyclic genes move the short way
/// round and wrap, the others reflect into `[0, 1]`.
pub fn iso_line(x: &[f32], y: &[f32], kinds: &[GeneKind], rng: &mut impl Rng) -> Vec<f32> {
    use rand_distr::{Distribution, StandardNormal};
    let line: f32 = StandardNormal.sample(rng);
    let iso_sigma = ISO_LENGTH / (x.len().max(1) as f32).sqrt();
    x.iter()
        .zip(y)
        .enumerate()
        .map(|(i, (&a, &b))| {
            let iso: f32 = StandardNormal.sample(rng);
            let cyclic = kinds.get(i).is_some_and(|k| k.is_cyclic());
            let mut d = b - a;
            if cyclic {
                d -= d.round();
            }
            let v = a + iso_sigma * iso + LINE_SIGMA * line * d;
            if cyclic {
                ga::wrap_unit(v)
            } else {
                // Far steps (a line sample beyond ±5) fold back, then clamp.
                ga::reflect_unit(v)
            }
        })
        .collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn iso_line_moves_along_the_line_stays_in_range_and_goes_round_cyclic_genes() {
        let kinds = [GeneKind::CONTINUOUS, GeneKind::ANGLE, GeneKind::CONTINUOUS];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        // Gene 1 is cyclic: from 0.99 to 0.09 the short way is +0.1, across 0.
        let (x, y) = ([0.2, 0.99, 0.999], [0.8, 0.09, 0.999]);
        let mut along = 0.0f32;
        let mut round = 0usize;
        for _ in 0..2000 {
            let c = iso_line(&x, &y, &kinds, &mut rng);
            assert!(c.iter().all(|g| (0.0..=1.0).contains(g)), "{c:?}");
            assert!(c[1] < 1.0, "a cyclic gene wraps below 1");
            // The line term moves gene 0 and gene 1 together: with y - x =
            // +0.6 and +0.1, gene 1's step is a sixth of gene 0's, plus noise.
            along += (c[0] - x[0]) * (c[1] - x[1] + if c[1] < 0.5 { 1.0 } else { 0.0 });
            round += usize::from(c[1] < 0.5);
        }
        assert!(along > 0.0, "the two genes move together along the line");
        assert!(
            round > 100,
            "the cyclic gene crosses 0 the short way ({round})"
        );
    }

    #[test]
    fn the_ga_share_of_a_batch_rounds_to_whole_candidates() {
        assert_eq!(climbers(0.0, 100), 0);
        assert_eq!(climbers(0.3, 100), 30);
        assert_eq!(climbers(0.5, 7), 4);
        assert_eq!(climbers(2.0, 10), 10);
    }

    #[test]
    fn a_share_reads_as_a_number_a_line_or_auto_and_a_line_runs_from_end_to_end() {
        assert_eq!(Share::parse("0.5"), Ok(Share::Fixed(0.5)));
        assert_eq!(Share::parse("auto"), Ok(Share::Adaptive(DEFAULT_EXPLOIT)));
        let line = Share::parse("0.9..0.3").expect("a line");
        assert_eq!(line, Share::Line { from: 0.9, to: 0.3 });
        for bad in ["1.5", "0.9..", "..0.3", "0.2..1.1", "half", ""] {
            let e = Share::parse(bad).expect_err(bad);
            assert!(e.contains(&format!("`{bad}`")), "{e}");
        }
        assert_eq!(line.start(), 0.9);
        assert_eq!(line.on_line(0, 6000), Some(0.9));
        let middle = line.on_line(3000, 6000).expect("on the line");
        assert!((middle - 0.6).abs() < 1e-6, "{middle}");
        assert!((line.on_line(6000, 6000).expect("end") - 0.3).abs() < 1e-6);
        assert_eq!(Share::Fixed(0.5).on_line(3000, 6000), None);
        assert_eq!(Share::Adaptive(0.5).on_line(3000, 6000), None);
    }
}
