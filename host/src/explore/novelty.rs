//! Novelty (Lehman and Stanley 2011): a reward for behaving unlike what came
//! before. An individual's novelty is the mean distance from its behaviour
//! descriptor to the `K` nearest descriptors among the past generations'
//! (kept in an archive) and its own generation's. Weighted like any fitness
//! term (`--weight novelty=W`, the window's Novelty slider), it is added to
//! each individual's score after evaluation, before ranking.

use std::collections::VecDeque;

use crate::{engine::Evaluated, genotype::Population};

/// The term's id, as `--weight` and the window name it.
pub const ID: &str = "novelty";
/// Neighbours a novelty is measured against.
pub const K: usize = 15;
/// Past behaviours kept (the oldest leave first).
pub const ARCHIVE: usize = 5000;

/// The behaviours seen so far in a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Novelty {
    past: VecDeque<Vec<f32>>,
}

impl Novelty {
    /// An empty archive.
    pub fn new() -> Self {
        Self::default()
    }

    /// Behaviours remembered.
    pub fn len(&self) -> usize {
        self.past.len()
    }

    /// Whether nothing is remembered yet.
    pub fn is_empty(&self) -> bool {
        self.past.is_empty()
    }

    /// Each individual's novelty against the archive and its own
    /// generation (`None` where it faulted or has no descriptor).
    pub fn measure(&self, evaluated: &Evaluated) -> Vec<Option<f32>> {
        let current: Vec<&Vec<f32>> = evaluated.descriptors.iter().collect();
        let mut distances = Vec::with_capacity(self.past.len() + current.len());
        current
            .iter()
            .enumerate()
            .map(|(i, d)| {
                if d.is_empty() || evaluated.outcomes.get(i).is_none_or(|o| o.is_err()) {
                    return None;
                }
                distances.clear();
                let others = current
                    .iter()
                    .enumerate()
                    .filter(|(j, o)| *j != i && o.len() == d.len())
                    .map(|(_, o)| *o);
                for o in self
                    .past
                    .iter()
                    .filter(|o| o.len() == d.len())
                    .chain(others)
                {
                    let sq: f32 = o.iter().zip(d.iter()).map(|(a, b)| (a - b) * (a - b)).sum();
                    distances.push(sq.sqrt());
                }
                if distances.is_empty() {
                    return Some(0.0);
                }
                let k = K.min(distances.len());
                distances.select_nth_unstable_by(k - 1, f32::total_cmp);
                Some(distances[..k].iter().sum::<f32>() / k as f32)
            })
            .collect()
    }

    /// Adds `weight` times each individual's novelty to its score (in
    /// `evaluated` and as the population's recorded fitness), then remembers
    /// the generation's behaviours. Returns the mean novelty.
    pub fn apply(
        &mut self,
        population: &mut Population,
        evaluated: &mut Evaluated,
        weight: f32,
    ) -> Option<f32> {
        let novelty = self.measure(evaluated);
        let mut sum = 0.0f64;
        let mut n = 0usize;
        for ((outcome, ind), nov) in evaluated
            .outcomes
            .iter_mut()
            .zip(population.individuals.iter_mut())
            .zip(&novelty)
        {
            if let (Ok((_, score)), Some(v)) = (outcome, nov) {
                *score += weight * v;
                ind.fitness = Some(*score);
                sum += f64::from(*v);
                n += 1;
            }
        }
        for d in &evaluated.descriptors {
            if !d.is_empty() {
                self.past.push_back(d.clone());
            }
        }
        while self.past.len() > ARCHIVE {
            self.past.pop_front();
        }
        (n > 0).then(|| (sum / n as f64) as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evaluated(descriptors: &[&[f32]]) -> Evaluated {
        Evaluated {
            generation: 0,
            outcomes: descriptors.iter().map(|_| Ok((vec![], 0.0))).collect(),
            descriptors: descriptors.iter().map(|d| d.to_vec()).collect(),
        }
    }

    #[test]
    fn the_odd_one_out_is_the_most_novel_and_repeats_grow_old() {
        let e = evaluated(&[&[0.0, 0.0], &[0.01, 0.0], &[0.0, 0.01], &[1.0, 1.0]]);
        let mut n = Novelty::new();
        let v = n.measure(&e);
        let v: Vec<f32> = v.into_iter().map(Option::unwrap).collect();
        assert!(v[3] > 2.5 * v[0], "{v:?}");
        let mut pop = Population::random(
            &phenotype_api::Manifest::new("t", "T", "1"),
            4,
            &mut crate::seed::rng(0, crate::seed::Stream::Init, 0),
        );
        let mut e2 = e.clone();
        let mean = n.apply(&mut pop, &mut e2, 2.0).unwrap();
        assert!(mean > 0.0);
        assert_eq!(e2.outcomes[3].as_ref().unwrap().1, 2.0 * v[3]);
        assert_eq!(pop.individuals[3].fitness, Some(2.0 * v[3]));
        assert_eq!(n.len(), 4);
        // The same behaviours again are less novel: they have been seen.
        let again = n.measure(&e);
        assert!(again[3].unwrap() < v[3]);
    }

    #[test]
    fn faults_and_missing_descriptors_get_no_novelty() {
        let mut e = evaluated(&[&[0.0], &[], &[1.0]]);
        e.outcomes[2] = Err(crate::plugin::Fault::BadOutput {
            call: "step",
            problem: "test".into(),
        });
        let v = Novelty::new().measure(&e);
        assert_eq!(v[1], None);
        assert_eq!(v[2], None);
        assert!(v[0].is_some());
    }
}
