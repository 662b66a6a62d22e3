//! Every species' earlier generations, as the History panel and family
//! trees reach them, and those waiting to be written with the session.

use std::collections::HashMap;

use super::scoring::Weighting;
use crate::genotype::Population;

/// How many earlier generations of each species the History panel keeps
/// besides those that hold the user's work (ratings, hand edits, a
/// generation bred by hand) or a pinned individual: past it, the clock's
/// and Background's are thinned, every 2^k-th and the latest kept.
pub const HISTORY_DEPTH: usize = 200;

/// At most this many earlier generations of one species are written per
/// save: a cheap species evolving in the background makes hundreds a
/// second, and each file is synced to disk on the UI thread. The others of
/// the batch are skipped (they stay in the running tool's history).
pub(super) const PAST_WRITES_PER_SAVE: usize = 20;

/// What is known of one kept generation besides its population.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Kept {
    /// The weights its scores were computed under (`None`: ratings by
    /// hand, or not known).
    pub(super) weighting: Option<Weighting>,
    /// It holds the user's work (ratings, hand edits, a generation bred by
    /// hand): thinning never drops it.
    pub(super) protected: bool,
    /// Its file's number in the saved session, once it has one.
    pub(super) number: Option<u64>,
}

/// Every species' earlier generations (the History panel's, and what
/// family trees reach), and those not yet saved with the session.
///
/// The policy: every generation that holds the user's work (a rating, a
/// hand edit, a hand-bred generation) or a pinned individual is kept,
/// however long evolution runs. The others (the clock's and Background's)
/// are thinned once there are more than [`HISTORY_DEPTH`] of them: the
/// latest is always kept, and the one dropped is the one whose generation
/// number has the fewest factors of two (oldest first), so what stays is
/// every 2nd, then every 4th, 8th... of the long run, plus the recent ones.
#[derive(Debug, Default)]
pub(super) struct Past {
    /// Per species, oldest first.
    pub(super) generations: HashMap<String, Vec<Population>>,
    /// Per species, beside each generation (same order and length).
    pub(super) kept: HashMap<String, Vec<Kept>>,
    /// Kept since the last autosave, in order, with their file numbers:
    /// each is written once.
    pub(super) unsaved: Vec<(String, u64, Population)>,
    /// Saved generations that thinning dropped: their files go at the next
    /// save.
    pub(super) dropped: Vec<(String, u64)>,
    /// Per species, the number the next saved generation's file gets.
    pub(super) next: HashMap<String, u64>,
    /// Whether the session is saved (else nothing waits to be written).
    pub(super) saving: bool,
}

impl Past {
    /// Keeps `population` as `species`' latest earlier generation, as
    /// `kept` describes it, then thins the history (see [`Past`]);
    /// `pinned` tells whether a generation holds a pinned individual.
    pub(super) fn remember(
        &mut self,
        species: &str,
        population: Population,
        mut kept: Kept,
        pinned: impl Fn(&Population) -> bool,
    ) {
        if self.saving {
            let next = self.next.entry(species.to_owned()).or_insert(0);
            kept.number = Some(*next);
            self.unsaved
                .push((species.to_owned(), *next, population.clone()));
            *next = next.saturating_add(1);
        }
        self.generations
            .entry(species.to_owned())
            .or_default()
            .push(population);
        self.kept.entry(species.to_owned()).or_default().push(kept);
        self.thin(species, pinned);
    }

    /// Drops unprotected generations of `species` until at most
    /// [`HISTORY_DEPTH`] are left (see [`Past`]).
    pub(super) fn thin(&mut self, species: &str, pinned: impl Fn(&Population) -> bool) {
        let (Some(gens), Some(kept)) = (
            self.generations.get_mut(species),
            self.kept.get_mut(species),
        ) else {
            return;
        };
        kept.resize(gens.len(), Kept::default());
        loop {
            let last = gens.len().saturating_sub(1);
            let droppable: Vec<usize> = (0..last)
                .filter(|&k| !kept[k].protected && !pinned(&gens[k]))
                .collect();
            // The latest counts as one of the kept.
            if droppable.len() < HISTORY_DEPTH {
                return;
            }
            let victim = droppable
                .into_iter()
                .min_by_key(|&k| (gens[k].generation.trailing_zeros(), k));
            let Some(victim) = victim else {
                return;
            };
            gens.remove(victim);
            let gone = kept.remove(victim);
            if let Some(n) = gone.number {
                let queued = self.unsaved.len();
                self.unsaved.retain(|(s, m, _)| !(s == species && *m == n));
                // Written already: its file goes at the next save.
                if self.unsaved.len() == queued {
                    self.dropped.push((species.to_owned(), n));
                }
            }
        }
    }

    /// What is known of each of `species`' earlier generations, oldest
    /// first.
    pub(super) fn kept_of(&self, species: &str) -> &[Kept] {
        self.kept.get(species).map_or(&[], Vec::as_slice)
    }

    /// `species`' earlier generations, oldest first.
    pub(super) fn of(&self, species: &str) -> &[Population] {
        self.generations.get(species).map_or(&[], Vec::as_slice)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn generation(n: u32) -> Population {
        let manifest = phenotype_api::Manifest::new("s", "S", "1")
            .gene(phenotype_api::GeneInfo::real("a", "A", 0.0, 1.0));
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        let mut p = Population::random(&manifest, 2, &mut rng);
        p.generation = n;
        p
    }

    #[test]
    fn it_keeps_the_latest_generations_and_queues_them_only_when_saving() {
        let mut past = Past::default();
        past.remember("s", generation(0), Kept::default(), |_| false);
        assert!(past.unsaved.is_empty(), "not saving yet");
        past.saving = true;
        for n in 1..=HISTORY_DEPTH as u32 + 5 {
            past.remember("s", generation(n), Kept::default(), |_| false);
        }
        let kept = past.of("s");
        assert_eq!(kept.len(), HISTORY_DEPTH);
        assert_eq!(
            kept.last().map(|p| p.generation),
            Some(HISTORY_DEPTH as u32 + 5),
            "the latest stays"
        );
        assert!(past.of("other").is_empty());
        // Each is written once: the queue holds what was kept since.
        assert!(past.unsaved.len() <= HISTORY_DEPTH + 5);
        assert_eq!(past.kept_of("s").len(), HISTORY_DEPTH);
    }

    #[test]
    fn thinning_keeps_the_users_work_pins_and_every_power_of_two() {
        let mut past = Past {
            saving: true,
            ..Past::default()
        };
        let (rated, pinned_gen) = (7u32, 9u32);
        for n in 0..5000u32 {
            let kept = Kept {
                protected: n == rated,
                ..Kept::default()
            };
            let mut pop = generation(n);
            if n == pinned_gen {
                pop.individuals[0].id = 999_999;
            }
            past.remember("s", pop, kept, |p| {
                p.individuals.iter().any(|i| i.id == 999_999)
            });
        }
        let gens: Vec<u32> = past.of("s").iter().map(|p| p.generation).collect();
        assert!(gens.len() <= HISTORY_DEPTH + 2, "{} kept", gens.len());
        assert!(gens.contains(&rated), "a rated generation stays");
        assert!(gens.contains(&pinned_gen), "a generation with a pin stays");
        assert_eq!(gens.last(), Some(&4999), "the latest stays");
        for k in [0u32, 1024, 2048, 4096] {
            assert!(
                gens.contains(&k),
                "generation {k} (a high power of two) stays"
            );
        }
        assert!(gens.windows(2).all(|w| w[0] < w[1]), "in order");
        // Dropped ones that were queued are not written; the rest are
        // removed from disk at the next save.
        let queued: Vec<u64> = past.unsaved.iter().map(|(_, n, _)| *n).collect();
        assert_eq!(queued.len(), gens.len());
        assert!(
            past.dropped.is_empty(),
            "nothing was saved yet, so nothing to remove"
        );
    }
}
