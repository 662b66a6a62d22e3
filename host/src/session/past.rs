//! Every species' earlier generations, as the History panel and family
//! trees reach them, and those waiting to be written with the session.

use std::collections::HashMap;

use crate::genotype::Population;

/// How many earlier generations of each species the History panel keeps.
pub const HISTORY_DEPTH: usize = 200;

/// At most this many earlier generations of one species are written per
/// save: a cheap species evolving in the background makes hundreds a
/// second, and each file is synced to disk on the UI thread. The others of
/// the batch are skipped (they stay in the running tool's history).
pub(super) const PAST_WRITES_PER_SAVE: usize = 20;

/// Every species' earlier generations (the History panel's, and what
/// family trees reach), and those not yet saved with the session.
#[derive(Debug, Default)]
pub(super) struct Past {
    /// Per species, oldest first, at most [`HISTORY_DEPTH`].
    pub(super) generations: HashMap<String, Vec<Population>>,
    /// Kept since the last autosave, in order: each is written once.
    pub(super) unsaved: Vec<(String, Population)>,
    /// Per species, the number the next saved generation's file gets.
    pub(super) next: HashMap<String, u64>,
    /// Whether the session is saved (else nothing waits to be written).
    pub(super) saving: bool,
}

impl Past {
    /// Keeps `population` as `species`' latest earlier generation.
    pub(super) fn remember(&mut self, species: &str, population: Population) {
        let kept = self.generations.entry(species.to_owned()).or_default();
        kept.push(population.clone());
        if kept.len() > HISTORY_DEPTH {
            kept.remove(0);
        }
        if self.saving {
            self.unsaved.push((species.to_owned(), population));
        }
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
        past.remember("s", generation(0));
        assert!(past.unsaved.is_empty(), "not saving yet");
        past.saving = true;
        for n in 1..=HISTORY_DEPTH as u32 + 5 {
            past.remember("s", generation(n));
        }
        let kept = past.of("s");
        assert_eq!(kept.len(), HISTORY_DEPTH);
        assert_eq!(kept[0].generation, 6, "the oldest went first");
        assert_eq!(
            kept.last().map(|p| p.generation),
            Some(HISTORY_DEPTH as u32 + 5)
        );
        assert_eq!(past.unsaved.len(), HISTORY_DEPTH + 5, "each written once");
        assert!(past.of("other").is_empty());
    }
}
