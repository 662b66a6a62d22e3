//! `cet check-plugin`: the phenotype programmer's checker. Loads one plugin,
//! builds phenotypes from random and extreme genomes, runs each through its
//! default duration and checks every output.

use std::path::Path;

use phenotype_api::{DrawList, Gesture, GestureAlgorithm, GesturePoint};

use crate::{
    engine::STEP_DT,
    genotype::Population,
    plugin::{open_species, DrawLimits, Fault, Phenotype, Species},
    seed::{self, Stream},
};

/// How many random genomes the checker tries (besides all-0 and all-1).
pub const RANDOM_GENOMES: usize = 20;

/// One checked genome.
#[derive(Debug, Clone)]
pub struct Trial {
    /// What the genome was: "random 3", "all genes 0", ...
    pub label: String,
    /// The raw fitness terms at the end, or the fault that stopped it.
    pub result: Result<Vec<f32>, Fault>,
}

/// The outcome of checking a plugin.
#[derive(Debug)]
pub struct Report {
    /// The species checked.
    pub species: Species,
    /// Every genome tried.
    pub trials: Vec<Trial>,
}

impl Report {
    /// The faults found, with the genome each came from.
    pub fn faults(&self) -> impl Iterator<Item = (&str, &Fault)> {
        self.trials
            .iter()
            .filter_map(|t| t.result.as_ref().err().map(|f| (t.label.as_str(), f)))
    }
}

/// Loads `path` and checks it. A load error is returned as text (file and reason).
pub fn check_plugin(path: &Path, seed: u64) -> Result<Report, String> {
    let species = open_species(path).map_err(|e| e.to_string())?;
    let trials = check_species(&species, seed);
    Ok(Report { species, trials })
}

/// Runs every check on a loaded species.
pub fn check_species(species: &Species, run_seed: u64) -> Vec<Trial> {
    let manifest = species.manifest();
    let n = species.gene_count();
    let random = Population::random(
        manifest,
        RANDOM_GENOMES,
        &mut seed::rng(run_seed, Stream::Init, 0),
    );
    let mut genomes: Vec<(String, Vec<f32>)> = random
        .individuals
        .into_iter()
        .enumerate()
        .map(|(i, ind)| (format!("random genome {}", i + 1), ind.genes))
        .collect();
    genomes.push(("all genes 0".into(), vec![0.0; n]));
    genomes.push(("all genes 1".into(), vec![1.0; n]));
    let steps = (manifest.default_duration / STEP_DT).round() as usize;
    let mut list = DrawList::new();
    genomes
        .into_iter()
        .enumerate()
        .map(|(i, (label, genes))| {
            let seed = seed::derive(run_seed, Stream::Phenotype, 0, i as u64);
            let result = run_one(species, &genes, seed, steps, &mut list);
            Trial { label, result }
        })
        .collect()
}

/// A stroke to exercise a species' gesture code: one loop of a circle in
/// two seconds, on the plane (and the world's x/y plane for space species).
fn sample_gesture() -> Gesture {
    let points = (0..=40).map(|i| {
        let a = i as f32 / 40.0 * std::f32::consts::TAU;
        GesturePoint {
            x: 0.5 * a.cos(),
            y: 0.5 * a.sin(),
            t: i as f32 * 0.05,
        }
    });
    Gesture::on_plane(points, GestureAlgorithm::ABSOLUTE_DISTANCE)
}

/// For a plugin's author, a frame over the limits is a fault, not a warning.
fn draw_checked(p: &Phenotype, list: &mut DrawList, limits: &DrawLimits) -> Result<(), Fault> {
    match p.draw(list, limits)? {
        None => Ok(()),
        Some(problem) => Err(Fault::BadOutput {
            call: "draw",
            problem,
        }),
    }
}

fn run_one(
    species: &Species,
    genes: &[f32],
    seed: u64,
    steps: usize,
    list: &mut DrawList,
) -> Result<Vec<f32>, Fault> {
    let limits = DrawLimits::default();
    let mut p = species.build(genes, seed)?;
    p.set_gesture(&sample_gesture())?;
    let mut terms = vec![0.0; species.fitness_count()];
    draw_checked(&p, list, &limits)?;
    // Draw about once a simulated second, and check fitness along the way:
    // an interface may show it at any time.
    let every = (1.0 / STEP_DT) as usize;
    for s in 1..=steps {
        p.step(STEP_DT)?;
        if s % every == 0 || s == steps {
            draw_checked(&p, list, &limits)?;
            p.fitness(&mut terms)?;
            p.head()?;
        }
    }
    p.fitness(&mut terms)?;
    Ok(terms)
}
