//! Scores for what is on screen, and the best so far.
//!
//! Whenever the shown generation holds individuals with no score (offspring
//! just bred, a reset, an edit, a return from Background, new weights), it
//! is evaluated on a worker with the species' current settings, and each
//! score is kept for the individual (by id and genes: an edited one is
//! scored again). Scores are kept beside the population, not in it, so
//! that scoring never changes what Undo, files or comparisons see. The generation the clock judges is the same one, scored the
//! same way, so the two agree. The choice (rather than keeping the
//! evaluated parents on screen) keeps what the user rates and what the
//! numbers describe the same individuals.
//!
//! "Show the best so far" looks through the shown generation and the kept
//! earlier ones. Generations scored under other weights are re-scored
//! (their best few, on a worker) before the comparison, so the best is the
//! best under the weights the user has now. One on screen is marked; one
//! from History is handed to the user to place.

use std::{
    collections::hash_map::DefaultHasher,
    hash::{Hash, Hasher},
};

use super::{worker::Worker, Activity, Incoming, Session};
use crate::genotype::{Individual, Population};

/// How many of each earlier generation scored under other weights are
/// re-scored when looking for the best (by their old score).
const RESCORED_PER_GENERATION: usize = 3;

/// Most individuals re-scored in one search for the best.
const RESCORED_AT_MOST: usize = 300;

/// The shown generation being scored.
pub(super) struct Scoring {
    species: String,
    worker: Worker<Vec<Individual>>,
}

/// A search for the best so far whose candidates are being re-scored.
pub(super) struct BestSearch {
    species: String,
    /// Per candidate: where it was found (`None`: the shown generation) and
    /// the generation it belongs to.
    found: Vec<(Option<usize>, u32)>,
    worker: Worker<Vec<Individual>>,
}

/// The weights a score was computed under: what changes a score when it
/// changes (the user's own rating is blended in only when breeding).
pub(super) type Weighting = (Vec<u32>, u32);

/// What the best-so-far search found.
#[derive(Debug, Clone, PartialEq)]
pub enum Best {
    /// Individual `index` of the shown generation.
    Shown {
        /// Its place in the population.
        index: usize,
        /// Its id.
        id: u64,
        /// Its score under the current weights.
        fitness: f32,
    },
    /// An individual of an earlier generation, ready for the user to place
    /// ([`Session::place`]).
    InHistory(Incoming),
}

/// What tells a genome from another (an edit changes it).
fn genes_hash(genes: &[f32]) -> u64 {
    let mut h = DefaultHasher::new();
    for g in genes {
        g.to_bits().hash(&mut h);
    }
    h.finish()
}

/// What identifies a population's individuals and their genes.
fn signature(species: &str, pop: &Population) -> u64 {
    let mut h = DefaultHasher::new();
    species.hash(&mut h);
    pop.generation.hash(&mut h);
    for ind in &pop.individuals {
        ind.id.hash(&mut h);
        genes_hash(&ind.genes).hash(&mut h);
    }
    h.finish()
}

/// The weights `settings` score under.
pub(super) fn weighting_of(settings: &crate::engine::Settings) -> Weighting {
    (
        settings.weights.iter().map(|w| w.to_bits()).collect(),
        settings.novelty_weight.to_bits(),
    )
}

impl Session {
    /// The weights the shown species' scores are computed under now.
    pub(super) fn weighting(&self) -> Option<Weighting> {
        Some(weighting_of(&self.state()?.settings))
    }

    /// Collects a finished scoring and starts the next one when the shown
    /// generation holds unscored individuals (never beside Background or
    /// Explore, nor beside the clock's own evaluation).
    pub(super) fn poll_scoring(&mut self) {
        if self
            .scoring
            .as_ref()
            .is_some_and(|s| s.worker.is_finished())
        {
            if let Some(mut done) = self.scoring.take() {
                if let Ok(scored) = done.worker.join() {
                    self.take_scores(&done.species, &scored);
                }
            }
        }
        self.poll_best();
        let free = self.scoring.is_none()
            && self.judging.is_none()
            && matches!(self.activity(), Activity::Idle | Activity::Clock)
            && !self.quarantined();
        if !free {
            return;
        }
        let Some((id, pop)) = self
            .species()
            .map(|s| s.id().to_owned())
            .and_then(|id| self.library.get(&id).map(|p| (id, p)))
        else {
            return;
        };
        if (0..pop.len()).all(|i| self.score(i).is_some()) {
            return;
        }
        let sig = signature(&id, pop);
        // One try per population: an individual whose evaluation faulted
        // stays unscored rather than being evaluated again every frame.
        if self.scored_signature == Some(sig) {
            return;
        }
        self.scored_signature = Some(sig);
        self.stamp_seeds();
        let Some((id, mut run)) = self.work() else {
            return;
        };
        match Worker::start("cet-scoring", move |_| {
            run.evaluate();
            run.population.individuals
        }) {
            Ok(worker) => {
                self.scoring = Some(Scoring {
                    species: id,
                    worker,
                })
            }
            Err(e) => self.notify(true, e),
        }
    }

    /// Keeps `scored`'s scores for `species`' individuals still there with
    /// the same genes.
    pub(super) fn take_scores(&mut self, species: &str, scored: &[Individual]) {
        let Some(pop) = self.library.get(species) else {
            return;
        };
        let kept = self.scores.entry(species.to_owned()).or_default();
        for ind in &pop.individuals {
            let Some(s) = scored
                .iter()
                .find(|s| s.id == ind.id && s.genes == ind.genes)
            else {
                continue;
            };
            if let Some(f) = s.fitness {
                kept.insert(ind.id, (genes_hash(&ind.genes), f));
            }
        }
    }

    /// Forgets the shown species' scores (its weights changed), so its
    /// generation is scored again.
    pub(super) fn rescore(&mut self) {
        self.scoring = None;
        self.scored_signature = None;
        if let Some(id) = self.species().map(|s| s.id().to_owned()) {
            self.scores.remove(&id);
        }
    }

    /// The score of individual `index` of the shown generation under the
    /// current weights, once it has been scored.
    pub fn score(&self, index: usize) -> Option<f32> {
        let species = self.species()?.id();
        let ind = self.population()?.individuals.get(index)?;
        let (hash, f) = self.scores.get(species)?.get(&ind.id)?;
        (*hash == genes_hash(&ind.genes)).then_some(*f)
    }

    /// The index of the shown generation's best scored individual.
    pub fn best_shown(&self) -> Option<usize> {
        let pop = self.population()?;
        (0..pop.len())
            .filter_map(|i| Some((i, self.score(i)?)))
            .filter(|(_, f)| f.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// Whether the shown generation is being scored.
    pub fn scoring(&self) -> bool {
        self.scoring.is_some()
    }

    /// Starts looking for the best individual so far (the shown generation
    /// and the kept earlier ones) under the current weights. Earlier
    /// generations scored under other weights have their best few
    /// re-scored first, on a worker; [`Self::best_found`] then tells what
    /// was found. Returns false (with a notice) when there is nothing to
    /// look through.
    pub fn show_best(&mut self) -> bool {
        let Some(id) = self.species().map(|s| s.id().to_owned()) else {
            return false;
        };
        let Some(now) = self.weighting() else {
            return false;
        };
        let past = self.past.of(&id);
        let weights: Vec<Option<Weighting>> = self
            .past
            .kept_of(&id)
            .iter()
            .map(|k| k.weighting.clone())
            .collect();
        // Candidates: every scored individual of a generation scored under
        // the current weights as it is; the best few of the others, again.
        let mut candidates: Vec<(Option<usize>, Individual)> = Vec::new();
        let mut fresh: Vec<(Option<usize>, f32, u32, Individual)> = Vec::new();
        if let Some(pop) = self.population() {
            for (i, ind) in pop.individuals.iter().enumerate() {
                match self.score(i) {
                    Some(f) => fresh.push((None, f, pop.generation, ind.clone())),
                    None => candidates.push((None, ind.clone())),
                }
            }
        }
        for (k, gen) in past.iter().enumerate().rev() {
            let same = weights.get(k).is_some_and(|w| w.as_ref() == Some(&now));
            let mut scored: Vec<&Individual> = gen
                .individuals
                .iter()
                .filter(|i| i.fitness.is_some_and(f32::is_finite))
                .collect();
            scored.sort_by(|a, b| {
                b.fitness
                    .unwrap_or(0.0)
                    .total_cmp(&a.fitness.unwrap_or(0.0))
            });
            if same {
                if let Some(best) = scored.first() {
                    let f = best.fitness.unwrap_or(f32::NEG_INFINITY);
                    fresh.push((Some(k), f, gen.generation, (*best).clone()));
                }
            } else if candidates.len() < RESCORED_AT_MOST {
                for ind in scored.into_iter().take(RESCORED_PER_GENERATION) {
                    let mut ind = ind.clone();
                    ind.generation = gen.generation;
                    candidates.push((Some(k), ind));
                }
            }
        }
        if candidates.is_empty() && fresh.is_empty() {
            self.notify(false, "nothing has been scored yet to find the best of");
            return false;
        }
        // The candidates that need no evaluation join the job's result as
        // they are, so one comparison covers both.
        let found: Vec<(Option<usize>, u32)> = candidates
            .iter()
            .map(|(k, i)| (*k, i.generation))
            .chain(fresh.iter().map(|(k, _, g, _)| (*k, *g)))
            .collect();
        let known: Vec<Individual> = fresh
            .into_iter()
            .map(|(_, f, _, mut i)| {
                i.fitness = Some(f);
                i
            })
            .collect();
        let Some((_, mut run)) = self.work() else {
            return false;
        };
        run.population.individuals = candidates.into_iter().map(|(_, i)| i).collect();
        let engine = self.engine.clone();
        let worker = Worker::start("cet-best", move |_| {
            let mut pop = run.population;
            if !pop.individuals.is_empty() {
                engine.evaluate(&run.species, &mut pop, &run.settings);
            }
            pop.individuals.into_iter().chain(known).collect()
        });
        match worker {
            Ok(worker) => {
                self.best_search = Some(BestSearch {
                    species: id,
                    found,
                    worker,
                });
                true
            }
            Err(e) => {
                self.notify(true, e);
                false
            }
        }
    }

    /// Whether a search for the best so far is running.
    pub fn looking_for_best(&self) -> bool {
        self.best_search.is_some()
    }

    /// What the last search for the best found, once (then `None`).
    pub fn best_found(&mut self) -> Option<Best> {
        self.best_result.take()
    }

    fn poll_best(&mut self) {
        if !self
            .best_search
            .as_ref()
            .is_some_and(|b| b.worker.is_finished())
        {
            return;
        }
        let Some(mut search) = self.best_search.take() else {
            return;
        };
        let Ok(scored) = search.worker.join() else {
            return self.notify(true, "looking for the best stopped with an internal error");
        };
        if self.species().is_none_or(|s| s.id() != search.species) {
            return;
        }
        let best = scored
            .iter()
            .zip(&search.found)
            .filter_map(|(ind, at)| Some((ind, ind.fitness.filter(|f| f.is_finite())?, at)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((ind, fitness, &(from, generation))) = best else {
            return self.notify(false, "nothing has been scored yet to find the best of");
        };
        let result = match from {
            None => {
                let index = self
                    .population()
                    .and_then(|p| p.individuals.iter().position(|i| i.id == ind.id));
                let Some(index) = index else {
                    return;
                };
                // Shown with its score under the current weights.
                self.scores
                    .entry(search.species.clone())
                    .or_default()
                    .insert(ind.id, (genes_hash(&ind.genes), fitness));
                self.notify(
                    false,
                    format!("the best so far is #{} on screen ({fitness:.3})", ind.id),
                );
                Best::Shown {
                    index,
                    id: ind.id,
                    fitness,
                }
            }
            Some(_) => {
                self.notify(
                    false,
                    format!(
                        "the best so far is #{} of generation {generation} ({fitness:.3}): \
                         choose its window",
                        ind.id
                    ),
                );
                Best::InHistory(Incoming {
                    species: search.species.clone(),
                    genes: ind.genes.clone(),
                    seed: ind.seed,
                    id: ind.id,
                    parents: vec![ind.id],
                    generation,
                    fitness: Some(fitness),
                    origin: format!("the best so far, from generation {generation}"),
                    action: "Bring back the best so far",
                    library: None,
                })
            }
        };
        self.best_result = Some(result);
    }
}
