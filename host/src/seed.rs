//! Seeds: every random choice of a run derives from the one seed the user sets.
//!
//! A derived seed depends only on the run seed and on *what* it is for (the
//! generation, the individual's index, the purpose), never on the thread or the
//! order in which work happens; so a run is bit-identical on any thread count.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a derived seed is for; keeps the streams of a run independent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Stream {
    /// The random genes of a fresh population.
    Init = 1,
    /// Selection, crossover and mutation of one generation.
    Breed = 2,
    /// The seed handed to a phenotype when it is built.
    Phenotype = 3,
    /// Parent choice and variation of one batch of `cet explore`.
    Explore = 4,
}

/// SplitMix64's finaliser: a strong 64-bit mix.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed for `stream` of generation `generation`, item `index`, in the run
/// seeded `run_seed`.
pub fn derive(run_seed: u64, stream: Stream, generation: u64, index: u64) -> u64 {
    let mut h = mix(run_seed ^ 0x6365_745f_7275_6e00);
    for part in [stream as u64, generation, index] {
        h = mix(h ^ part.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    }
    h
}

/// A stable 64-bit hash of a text (FNV-1a), to derive per-species seeds that
/// do not depend on the order species are used in.
pub fn hash_text(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A reproducible generator for `stream` of `generation` in the run `run_seed`.
pub fn rng(run_seed: u64, stream: Stream, generation: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive(run_seed, stream, generation, 0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_seeds_differ_by_every_part() {
        let base = derive(1, Stream::Phenotype, 2, 3);
        assert_eq!(base, derive(1, Stream::Phenotype, 2, 3));
        assert_ne!(base, derive(2, Stream::Phenotype, 2, 3));
        assert_ne!(base, derive(1, Stream::Breed, 2, 3));
        assert_ne!(base, derive(1, Stream::Phenotype, 3, 3));
        assert_ne!(base, derive(1, Stream::Phenotype, 2, 4));
    }
}
