//! The genetic algorithm's operators, as the thesis (section 4) defines them:
//! fitness-proportional selection, crossover that switches between parents,
//! mutation by a delta concentrated near 0 (wrapped for cyclic genes, as the
//! seed does for all, reflected for bounded ones, a flip for toggles), and
//! asexual reproduction.

use phenotype_api::{GeneInfo, GeneKind};
use rand::Rng;

use crate::genotype::{Individual, Population};

/// Expected number of parent switches per offspring genome: the crossover rate
/// is this divided by the genome length, so chunks scale with the genome.
pub const SWITCHES_PER_GENOME: f32 = 2.0;

/// The per-gene probability of switching parent during crossover for a genome
/// of `gene_count` genes: inversely proportional to the length, at most 0.5.
pub fn crossover_rate(gene_count: usize) -> f32 {
    (SWITCHES_PER_GENOME / gene_count.max(1) as f32).min(0.5)
}

/// Settings of the operators.
#[derive(Debug, Clone, PartialEq)]
pub struct GaParams {
    /// Probability that each gene of an offspring mutates.
    pub mutation_rate: f32,
    /// Probability of switching parent between two genes (see [`crossover_rate`]).
    pub crossover_rate: f32,
    /// Each gene's kind, which says how it mutates (see [`mutate`]).
    pub kinds: Vec<GeneKind>,
}

impl GaParams {
    /// The thesis' defaults for a genome declared by `genes`.
    pub fn for_genes(genes: &[GeneInfo], mutation_rate: f32) -> Self {
        Self::for_kinds(
            genes.iter().map(GeneInfo::known_kind).collect(),
            mutation_rate,
        )
    }

    /// The thesis' defaults for a genome of genes of these kinds.
    pub fn for_kinds(kinds: Vec<GeneKind>, mutation_rate: f32) -> Self {
        Self {
            mutation_rate: mutation_rate.clamp(0.0, 1.0),
            crossover_rate: crossover_rate(kinds.len()),
            kinds,
        }
    }
}

/// The default per-gene mutation rate for a genome of `gene_count` genes:
/// one mutated gene per offspring on average (the classic 1/L), at most
/// 0.1. A fixed rate breaks long genomes: at 0.1, four of a Vertebrate's 44
/// genes change in every child, and an evolved gait rarely survives that.
pub fn default_mutation_rate(gene_count: usize) -> f32 {
    (1.0 / gene_count.max(1) as f32).min(0.1)
}

/// Wraps a value into `[0, 1)`: 1.2 becomes 0.2, -0.3 becomes 0.7.
pub fn wrap_unit(v: f32) -> f32 {
    let w = v.rem_euclid(1.0);
    // rem_euclid of a tiny negative value can round to exactly 1.0.
    if w >= 1.0 {
        0.0
    } else {
        w
    }
}

/// A mutation delta in `[-1, 1]`, far more likely near 0: the magnitude is a
/// uniform value cubed (half of all deltas are within ±0.125).
pub fn mutation_delta(rng: &mut impl Rng) -> f32 {
    let magnitude = rng.random::<f32>().powi(3);
    if rng.random::<bool>() {
        magnitude
    } else {
        -magnitude
    }
}

/// Reflects a value into `[0, 1]` at the nearer end: 1.2 becomes 0.8, -0.3
/// becomes 0.3 (for the deltas of [`mutation_delta`], within `[-1, 2]`).
pub fn reflect_unit(v: f32) -> f32 {
    let r = if v < 0.0 {
        -v
    } else if v > 1.0 {
        2.0 - v
    } else {
        v
    };
    r.clamp(0.0, 1.0)
}

/// Mutates each gene with probability `rate`, by its kind (`kinds[i]`;
/// continuous where missing):
///
/// - angles and other cyclic genes: a [`mutation_delta`], wrapped around, as
///   the seed mutates every gene (0 and 1 are the same direction);
/// - continuous, integer and choice genes: a delta, reflected at the ends.
///   Reflect rather than clamp: clamping would put every overshoot exactly on
///   the end value, so a population would pile up on its ranges' limits;
///   reflection keeps the step's size and leaves a uniform population uniform.
///   Wrapping, the seed's rule, made a leg's 0 and 135 degrees neighbours and
///   a tree's 1 and 8 levels;
/// - toggles: a flip.
pub fn mutate(genes: &mut [f32], kinds: &[GeneKind], rate: f32, rng: &mut impl Rng) {
    for (i, g) in genes.iter_mut().enumerate() {
        if rng.random::<f32>() < rate {
            let kind = kinds.get(i).copied().unwrap_or(GeneKind::CONTINUOUS);
            *g = if kind == GeneKind::TOGGLE {
                // The middle of the other half (0.5 itself reads as on).
                if *g >= 0.5 {
                    0.25
                } else {
                    0.75
                }
            } else if kind.is_cyclic() {
                wrap_unit(*g + mutation_delta(rng))
            } else {
                reflect_unit(*g + mutation_delta(rng))
            };
        }
    }
}

/// An offspring genome copied from `a` and `b`, starting from a random one of
/// the two and switching between them before each gene with probability
/// `switch_rate`.
pub fn crossover(a: &[f32], b: &[f32], switch_rate: f32, rng: &mut impl Rng) -> Vec<f32> {
    let mut from_a = rng.random::<bool>();
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (&x, &y))| {
            if i > 0 && rng.random::<f32>() < switch_rate {
                from_a = !from_a;
            }
            if from_a {
                x
            } else {
                y
            }
        })
        .collect()
}

/// Picks indices with probability proportional to non-negative weights; with
/// every weight zero (no fitness given), each index is equally likely.
#[derive(Debug, Clone)]
pub struct Selector {
    cumulative: Vec<f64>,
    rated: usize,
}

impl Selector {
    /// A selector over `weights` (negative or non-finite weights count as 0).
    pub fn new(weights: &[f32]) -> Self {
        let clean: Vec<f64> = weights
            .iter()
            .map(|&w| {
                if w.is_finite() && w > 0.0 {
                    w as f64
                } else {
                    0.0
                }
            })
            .collect();
        let rated = clean.iter().filter(|&&w| w > 0.0).count();
        let mut acc = 0.0;
        let cumulative = clean
            .iter()
            .map(|&w| {
                acc += if rated == 0 { 1.0 } else { w };
                acc
            })
            .collect();
        Self { cumulative, rated }
    }

    /// How many individuals have a positive weight.
    pub fn rated(&self) -> usize {
        self.rated
    }

    /// One index; `None` when there is nothing to pick from.
    pub fn pick(&self, rng: &mut impl Rng) -> Option<usize> {
        let total = *self.cumulative.last()?;
        let r = rng.random::<f64>() * total;
        let i = self.cumulative.partition_point(|&c| c <= r);
        Some(i.min(self.cumulative.len() - 1))
    }

    /// An index other than `not`, if any other index can be picked.
    pub fn pick_other(&self, not: usize, rng: &mut impl Rng) -> Option<usize> {
        let pickable = if self.rated == 0 {
            self.cumulative.len()
        } else {
            self.rated
        };
        if pickable < 2 {
            return None;
        }
        // Rejection sampling; the weight of `not` is below 1, so this ends fast
        // in expectation, and the cap keeps it bounded for extreme weights.
        for _ in 0..1000 {
            let i = self.pick(rng)?;
            if i != not {
                return Some(i);
            }
        }
        None
    }
}

/// Breeds a new generation of `size` from `population` with selection weights
/// `weights` (one per individual, e.g. fitness or rank):
///
/// - no positive weight: every individual has an equal chance;
/// - exactly one positive weight: reproduction is asexual from it;
/// - several: parents are picked in proportion, two distinct parents per
///   offspring, crossed over, then mutated.
///
/// The offspring get fresh ids from `population` and the next generation number;
/// the population itself is not replaced (see [`Population::replace_generation`]).
pub fn breed(
    population: &mut Population,
    weights: &[f32],
    size: usize,
    params: &GaParams,
    rng: &mut impl Rng,
) -> Vec<Individual> {
    let selector = Selector::new(weights);
    let generation = population.generation + 1;
    let mut offspring = Vec::with_capacity(size);
    for _ in 0..size {
        let Some(a) = selector.pick(rng) else { break };
        let other = if selector.rated() == 1 {
            None
        } else {
            selector.pick_other(a, rng)
        };
        let pa = &population.individuals[a];
        let (mut genes, parents) = match other {
            Some(b) => {
                let pb = &population.individuals[b];
                let genes = crossover(&pa.genes, &pb.genes, params.crossover_rate, rng);
                (genes, vec![pa.id, pb.id])
            }
            None => (pa.genes.clone(), vec![pa.id]),
        };
        mutate(&mut genes, &params.kinds, params.mutation_rate, rng);
        offspring.push(Individual {
            id: population.fresh_id(),
            genes,
            parents,
            generation,
            fitness: None,
            seed: None,
        });
    }
    offspring
}

/// The asexual-parent tool: `size` mutated copies of individual `parent`.
pub fn asexual(
    population: &mut Population,
    parent: usize,
    size: usize,
    params: &GaParams,
    rng: &mut impl Rng,
) -> Vec<Individual> {
    let mut weights = vec![0.0; population.len()];
    if let Some(w) = weights.get_mut(parent) {
        *w = 1.0;
    }
    breed(population, &weights, size, params, rng)
}

/// Selection weights from scores by rank: the worst gets 1, the best `n`;
/// `None` scores (failed evaluations) get 0 and never reproduce. Ties share
/// the rank of their first position, so equal scores get equal chances.
pub fn rank_weights(scores: &[Option<f32>]) -> Vec<f32> {
    let mut order: Vec<usize> = (0..scores.len()).filter(|&i| scores[i].is_some()).collect();
    let value = |i: usize| scores[i].unwrap_or(f32::NEG_INFINITY);
    order.sort_by(|&a, &b| value(a).total_cmp(&value(b)));
    let mut weights = vec![0.0; scores.len()];
    let mut rank = 0;
    for (pos, &i) in order.iter().enumerate() {
        if pos == 0 || value(order[pos - 1]) != value(i) {
            rank = pos + 1;
        }
        weights[i] = rank as f32;
    }
    weights
}

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::Manifest;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_default_mutation_rate_changes_one_gene_per_child() {
        assert_eq!(default_mutation_rate(8), 0.1);
        assert_eq!(default_mutation_rate(10), 0.1);
        assert_eq!(default_mutation_rate(20), 0.05);
        assert!((default_mutation_rate(44) * 44.0 - 1.0).abs() < 1e-6);
        assert_eq!(default_mutation_rate(0), 0.1);
    }

    fn rng() -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(12345)
    }

    fn population(n_genes: usize, size: usize) -> Population {
        let mut m = Manifest::new("s", "S", "1");
        for i in 0..n_genes {
            m = m.gene(GeneInfo::real(&format!("g{i}"), "G", 0.0, 1.0));
        }
        Population::random(&m, size, &mut rng())
    }

    #[test]
    fn crossover_rate_is_inverse_to_genome_length() {
        assert_eq!(crossover_rate(8), 0.25);
        assert_eq!(crossover_rate(40), 0.05);
        assert!((crossover_rate(20) * 20.0 - crossover_rate(10) * 10.0).abs() < 1e-6);
        assert_eq!(crossover_rate(1), 0.5);
    }

    #[test]
    fn switching_frequency_follows_the_crossover_rate() {
        let n = 50;
        let a = vec![0.0; n];
        let b = vec![1.0; n];
        let mut r = rng();
        for rate in [0.04f32, 0.2, 0.5] {
            let trials = 4000;
            let mut switches = 0usize;
            for _ in 0..trials {
                let child = crossover(&a, &b, rate, &mut r);
                switches += child.windows(2).filter(|w| w[0] != w[1]).count();
            }
            let per_gap = switches as f32 / (trials * (n - 1)) as f32;
            assert!(
                (per_gap - rate).abs() < 0.01,
                "rate {rate}: observed {per_gap}"
            );
        }
    }

    #[test]
    fn mutation_stays_in_range_wraps_and_concentrates_near_zero() {
        let mut r = rng();
        let deltas: Vec<f32> = (0..100_000).map(|_| mutation_delta(&mut r)).collect();
        assert!(deltas.iter().all(|d| (-1.0..=1.0).contains(d)));
        let near = deltas.iter().filter(|d| d.abs() < 0.1).count() as f32 / 1e5;
        let far = deltas.iter().filter(|d| d.abs() > 0.9).count() as f32 / 1e5;
        // |d| = u³: P(|d| < 0.1) = 0.1^(1/3) ≈ 0.46, P(|d| > 0.9) ≈ 0.035.
        assert!(near > 0.4 && far < 0.06, "near {near}, far {far}");
        let pos = deltas.iter().filter(|d| **d > 0.0).count() as f32 / 1e5;
        assert!((pos - 0.5).abs() < 0.01);

        assert!((wrap_unit(1.25) - 0.25).abs() < 1e-6);
        assert!((wrap_unit(-0.25) - 0.75).abs() < 1e-6);
        assert_eq!(wrap_unit(-1e-12), 0.0);
        let angles = vec![GeneKind::ANGLE; 1000];
        let mut genes = vec![0.99f32; 1000];
        mutate(&mut genes, &angles, 1.0, &mut r);
        assert!(genes.iter().all(|g| (0.0..1.0).contains(g)));
        // Some mutations of an angle crossed 1.0 and wrapped to just above 0.
        assert!(genes.iter().any(|&g| g < 0.5));
    }

    #[test]
    fn bounded_genes_reflect_at_their_ends_and_toggles_flip() {
        let mut r = rng();
        for kind in [GeneKind::CONTINUOUS, GeneKind::INTEGER, GeneKind::CHOICE] {
            let kinds = vec![kind; 10_000];
            let mut genes = vec![0.99f32; 10_000];
            mutate(&mut genes, &kinds, 1.0, &mut r);
            assert!(genes.iter().all(|g| (0.0..=1.0).contains(g)));
            // Reflected, a small upward step from 0.99 comes back just below
            // 1; only the rare deltas near ±1 reach the other end (about
            // 3.5%). Wrapped, as an angle, every upward step from 0.01 to 0.11
            // lands there (about 13%).
            let jumped = genes.iter().filter(|&&g| g < 0.1).count();
            assert!(jumped < 500, "{kind:?}: {jumped} jumped to the other end");
            // And it does not pile up on the end either (clamping would put
            // about half of them exactly on 1).
            let on_end = genes.iter().filter(|&&g| g == 1.0).count();
            assert!(on_end < 10, "{kind:?}: {on_end} stuck on the end");
        }
        let angles = vec![GeneKind::ANGLE; 10_000];
        let mut genes = vec![0.99f32; 10_000];
        mutate(&mut genes, &angles, 1.0, &mut r);
        assert!(genes.iter().filter(|&&g| g < 0.1).count() > 1000);
        assert_eq!(reflect_unit(1.25), 0.75);
        assert_eq!(reflect_unit(-0.25), 0.25);
        let toggles = vec![GeneKind::TOGGLE; 3];
        let mut genes = vec![0.1, 0.5, 0.9];
        mutate(&mut genes, &toggles, 1.0, &mut r);
        assert_eq!(genes, vec![0.75, 0.25, 0.25]);
    }

    #[test]
    fn mutation_rate_sets_how_many_genes_change() {
        let mut r = rng();
        let mut genes = vec![0.5f32; 10_000];
        mutate(&mut genes, &[], 0.1, &mut r);
        let changed = genes.iter().filter(|&&g| g != 0.5).count();
        assert!((900..1100).contains(&changed), "{changed}");
    }

    #[test]
    fn selection_frequencies_follow_fitness() {
        let s = Selector::new(&[1.0, 2.0, 0.0, 5.0]);
        let mut r = rng();
        let mut counts = [0usize; 4];
        let n = 80_000;
        for _ in 0..n {
            counts[s.pick(&mut r).unwrap()] += 1;
        }
        let freq: Vec<f32> = counts.iter().map(|&c| c as f32 / n as f32).collect();
        for (f, expected) in freq.iter().zip([0.125, 0.25, 0.0, 0.625]) {
            assert!((f - expected).abs() < 0.01, "{freq:?}");
        }
    }

    #[test]
    fn no_fitness_gives_equal_chances() {
        let s = Selector::new(&[0.0; 5]);
        let mut r = rng();
        let mut counts = [0usize; 5];
        for _ in 0..50_000 {
            counts[s.pick(&mut r).unwrap()] += 1;
        }
        for c in counts {
            assert!((c as f32 / 50_000.0 - 0.2).abs() < 0.01, "{counts:?}");
        }
    }

    #[test]
    fn one_rated_parent_gives_asexual_offspring() {
        let mut p = population(8, 6);
        let mut weights = vec![0.0; 6];
        weights[3] = 0.7;
        let parent_id = p.individuals[3].id;
        let params = GaParams::for_kinds(vec![GeneKind::CONTINUOUS; 8], 0.0);
        let kids = breed(&mut p, &weights, 10, &params, &mut rng());
        assert_eq!(kids.len(), 10);
        for k in &kids {
            assert_eq!(k.parents, vec![parent_id]);
            assert_eq!(k.genes, p.individuals[3].genes);
            assert_eq!(k.generation, 1);
        }
        let ids: std::collections::HashSet<u64> = kids.iter().map(|k| k.id).collect();
        assert_eq!(ids.len(), 10);
        assert!(kids.iter().all(|k| k.id >= 6));
    }

    #[test]
    fn several_rated_parents_give_crossovers_of_two_distinct_parents() {
        let mut p = population(8, 6);
        let weights = [0.0, 1.0, 0.0, 1.0, 0.0, 0.0];
        let (a, b) = (p.individuals[1].clone(), p.individuals[3].clone());
        let params = GaParams::for_kinds(vec![GeneKind::CONTINUOUS; 8], 0.0);
        let kids = breed(&mut p, &weights, 20, &params, &mut rng());
        for k in &kids {
            let mut parents = k.parents.clone();
            parents.sort();
            assert_eq!(parents, vec![a.id, b.id]);
            for (i, g) in k.genes.iter().enumerate() {
                assert!(*g == a.genes[i] || *g == b.genes[i]);
            }
        }
    }

    #[test]
    fn asexual_tool_copies_the_chosen_parent_with_mutation() {
        let mut p = population(10, 4);
        let params = GaParams::for_kinds(vec![GeneKind::CONTINUOUS; 10], 0.2);
        let parent = p.individuals[2].clone();
        let kids = asexual(&mut p, 2, 12, &params, &mut rng());
        assert_eq!(kids.len(), 12);
        assert!(kids.iter().all(|k| k.parents == vec![parent.id]));
        assert!(kids.iter().any(|k| k.genes != parent.genes));
    }

    #[test]
    fn rank_weights_order_scores_and_drop_failures() {
        let w = rank_weights(&[Some(0.5), None, Some(-2.0), Some(3.0), Some(0.5)]);
        assert_eq!(w, vec![2.0, 0.0, 1.0, 4.0, 2.0]);
    }
}
