//! Shared by the `genes_*` targets: any gene vector (bytes read as values in
//! [0, 1]) and seed fed to one species through the host's checked wrapper:
//! building, a second of steps, drawing and fitness must never panic, and
//! every output the host accepts is finite.

use cet::plugin::{DrawLimits, Origin, Species};
use phenotype_api::{abi::SpeciesModuleRef, DrawList};

/// Runs one input against the species behind `module`.
pub fn run(module: SpeciesModuleRef, data: &[u8]) {
    let Ok(species) = Species::from_module(module, Origin::Static("fuzz")) else {
        panic!("the species' manifest is invalid");
    };
    let n = species.gene_count();
    if data.len() < 8 + n {
        return;
    }
    let seed = u64::from_le_bytes(data[..8].try_into().unwrap_or_default());
    let genes: Vec<f32> = data[8..8 + n].iter().map(|b| *b as f32 / 255.0).collect();
    let mut p = match species.build(&genes, seed) {
        Ok(p) => p,
        Err(e) => panic!("build faulted on genes {genes:?}: {e}"),
    };
    let mut list = DrawList::new();
    let limits = DrawLimits::default();
    let mut terms = vec![0.0; species.fitness_count()];
    for step in 0..60 {
        if let Err(e) = p.step(1.0 / 60.0) {
            panic!("step {step} faulted on genes {genes:?}: {e}");
        }
    }
    if let Err(e) = p.draw(&mut list, &limits) {
        panic!("draw faulted on genes {genes:?}: {e}");
    }
    if let Err(e) = p.fitness(&mut terms) {
        panic!("fitness faulted on genes {genes:?}: {e}");
    }
}
