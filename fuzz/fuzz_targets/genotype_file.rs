//! Any bytes as a genotype file: parsing and validation must return a
//! population or an error, never panic, and an accepted file must hold only
//! genes in [0, 1] and round-trip through saving.
#![no_main]

use cet::genotype::Population;
use libfuzzer_sys::fuzz_target;
use phenotype_api::{FitnessInfo, GeneInfo, Manifest};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let manifest = Manifest::new("tree", "Tree", "1.0.0")
        .gene(GeneInfo::real("x", "X", 0.0, 1.0))
        .gene(GeneInfo::real("y", "Y", 0.0, 1.0))
        .gene(GeneInfo::angle("angle1", "Angle 1", 0.0, 90.0))
        .fitness(FitnessInfo::reward("space-filling", "Space filling", 1.0, ""));
    if let Ok(p) = Population::from_toml(text, &manifest) {
        assert!(p.individuals.iter().all(|i| i.genes.len() == 3
            && i.genes.iter().all(|g| (0.0..=1.0).contains(g))));
        let again = Population::from_toml(&p.to_toml(), &manifest).expect("a saved file loads");
        assert_eq!(again, p);
    }
});
