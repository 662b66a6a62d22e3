//! `cet check-plugin`: the phenotype programmer's checker. Loads one plugin,
//! builds phenotypes from random and extreme genomes, runs each through its
//! default duration and checks every output, then runs each genome a second
//! time with the same seed and compares every frame bit for bit. A fitness
//! plugin is checked the same way on every loaded species it applies to,
//! attached alone.

use std::{
    hash::{DefaultHasher, Hash, Hasher},
    path::Path,
    sync::Arc,
};

use phenotype_api::{DrawList, Gesture, GestureAlgorithm, GesturePoint};

use crate::{
    genotype::Population,
    plugin::STEP_DT,
    plugin::{open_species, Attached, DrawLimits, Fault, FitnessPlugin, Phenotype, Species},
    seed::{self, Stream},
};

/// When this environment variable is set, the checker writes a line
/// `PROGRESS_PREFIX<genome>` to standard error as it starts each genome (for
/// the watching parent of an isolated check).
pub const PROGRESS_VAR: &str = "CET_CHECK_PROGRESS";

/// The prefix of a progress line.
pub const PROGRESS_PREFIX: &str = "cet-check-progress: ";

/// How many random genomes the checker tries (besides all-0 and all-1).
pub const RANDOM_GENOMES: usize = 20;

/// One checked genome.
#[derive(Debug, Clone)]
pub struct Trial {
    /// What the genome was: "random 3", "all genes 0", ...
    pub label: String,
    /// The raw fitness terms at the end, or the fault that stopped it.
    pub result: Result<Vec<f32>, Fault>,
    /// The behaviour descriptors at the end (empty without the capability).
    pub descriptors: Vec<f32>,
    /// The first frame at which a second run with the same genes and seed
    /// differed from the first, if any (frame `k` is the state after `k`
    /// steps: its picture, fitness terms, head, pose).
    pub nondeterministic_frame: Option<usize>,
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

/// The outcome of checking a fitness plugin.
#[derive(Debug)]
pub struct FitnessReport {
    /// Per species it applies to: the species (with only this plugin
    /// attached) and every genome tried.
    pub checked: Vec<(Species, Vec<Trial>)>,
    /// Per species it does not apply to: its id and why.
    pub unapplied: Vec<(String, String)>,
}

/// Checks a fitness plugin on every species of `species` it applies to, the
/// plugin attached alone to each (any other fitness plugin taken off).
pub fn check_fitness(
    plugin: Arc<FitnessPlugin>,
    species: &[Arc<Species>],
    run_seed: u64,
) -> FitnessReport {
    let mut checked = Vec::new();
    let mut unapplied = Vec::new();
    for s in species {
        let bare = s.with_fitness(Vec::new());
        if let Err(why) = plugin.applies_to(bare.manifest()) {
            unapplied.push((bare.id().to_owned(), why));
            continue;
        }
        let with = bare.with_fitness(vec![Attached::new(Arc::clone(&plugin), &[])]);
        if with.fitness_plugins().is_empty() {
            let why = with.notes().last().cloned().unwrap_or_default();
            unapplied.push((bare.id().to_owned(), why));
            continue;
        }
        let trials = check_species(&with, run_seed);
        checked.push((with, trials));
    }
    FitnessReport { checked, unapplied }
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
    let progress = std::env::var_os(PROGRESS_VAR).is_some();
    genomes
        .into_iter()
        .enumerate()
        .map(|(i, (label, genes))| {
            let seed = seed::derive(run_seed, Stream::Phenotype, 0, i as u64);
            if progress {
                eprintln!("{PROGRESS_PREFIX}{label}");
            }
            let first = run_one(species, &genes, seed, steps, &mut list);
            let (result, descriptors, nondeterministic_frame) = match first {
                Err(fault) => (Err(fault), Vec::new(), None),
                Ok(first) => {
                    let second = run_one(species, &genes, seed, steps, &mut list);
                    let differs = match &second {
                        Ok(second) => first_difference(&first.frames, &second.frames),
                        // A fault on the second run only: nondeterministic
                        // from the frame it stopped at.
                        Err(_) => Some(first.frames.len()),
                    };
                    (Ok(first.terms), first.descriptors, differs)
                }
            };
            Trial {
                label,
                result,
                descriptors,
                nondeterministic_frame,
            }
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

/// What one run of a genome produced.
struct Run {
    /// The fitness terms at the end.
    terms: Vec<f32>,
    /// The descriptors at the end.
    descriptors: Vec<f32>,
    /// One digest per frame of everything observable (picture, and on drawn
    /// frames fitness, head and pose), compared between two runs.
    frames: Vec<u64>,
}

fn run_one(
    species: &Species,
    genes: &[f32],
    seed: u64,
    steps: usize,
    list: &mut DrawList,
) -> Result<Run, Fault> {
    let limits = DrawLimits::default();
    let mut p = species.build_measured(genes, seed, steps as f32 * STEP_DT, STEP_DT)?;
    p.set_gesture(&sample_gesture())?;
    let joints = p.skeleton()?.map_or(0, |j| j.len());
    let mut terms = vec![0.0; species.fitness_count()];
    let mut frames = Vec::with_capacity(steps + 1);
    // Every frame is drawn and digested (the window draws every frame); the
    // fitness, head and pose are also read about once a simulated second, as
    // an interface may show them at any time.
    let every = (1.0 / STEP_DT) as usize;
    for s in 0..=steps {
        if s > 0 {
            p.step(STEP_DT)?;
        }
        draw_checked(&p, list, &limits)?;
        let mut digest = DefaultHasher::new();
        digest_picture(list, &mut digest);
        if s % every == 0 || s == steps {
            p.fitness(&mut terms)?;
            bits(&terms, &mut digest);
            if let Some(h) = p.head()? {
                bits(&[h.x, h.y, h.z], &mut digest);
            }
            if joints > 0 {
                let (root, rotations) = p.pose(joints)?;
                bits(&[root.x, root.y, root.z], &mut digest);
                for r in rotations {
                    bits(&[r.x, r.y, r.z, r.w], &mut digest);
                }
            }
        }
        frames.push(digest.finish());
    }
    p.fitness(&mut terms)?;
    let descriptors = p.descriptor()?;
    Ok(Run {
        terms,
        descriptors,
        frames,
    })
}

/// Feeds the exact bits of `values` to `h` (so -0.0 and 0.0 differ, as they
/// may for a renderer).
fn bits(values: &[f32], h: &mut impl Hasher) {
    for v in values {
        v.to_bits().hash(h);
    }
}

/// Feeds everything in a draw list to `h`.
fn digest_picture(list: &DrawList, h: &mut impl Hasher) {
    for c in list.commands() {
        (
            c.shape.0, c.space.0, c.color.r, c.color.g, c.color.b, c.color.a,
        )
            .hash(h);
        bits(&[c.width, c.size], h);
        (c.first, c.count, c.text_start, c.text_len).hash(h);
    }
    for p in list.points() {
        bits(&[p.x, p.y, p.z], h);
    }
    list.text().hash(h);
}

/// The first frame at which two runs differ (a shorter run differs where it
/// ends).
fn first_difference(a: &[u64], b: &[u64]) -> Option<usize> {
    let common = a.len().min(b.len());
    (0..common)
        .find(|&i| a[i] != b[i])
        .or((a.len() != b.len()).then_some(common))
}
