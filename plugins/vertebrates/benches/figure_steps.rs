//! `cargo bench -p species-vertebrates`: how many figure-steps per second one
//! core simulates (a figure-step is one host step of 1/60 s: one physics
//! step since version 1.3.0, the fitness bookkeeping and the gesture
//! scorer), for the
//! largest morphology the genes allow and for random ones. Prints figures;
//! asserts nothing about time. `FIGURE_STEPS_RUNS=N` runs exactly N
//! evaluations of each instead of three seconds' worth.

use std::{
    hint::black_box,
    time::{Duration, Instant},
};

use phenotype_api::{testing, Genes, Phenotype, Rng, Species};
use species_vertebrates::{grow, Vertebrates, GENES, SLOTS};

/// Host steps per evaluation: the species' 10 s clock at 60 Hz.
const STEPS: usize = 600;

/// Evaluations of `genomes` (round robin) for about three seconds: returns
/// figure-steps per second.
fn steps_per_second(genomes: &[Vec<f32>]) -> f64 {
    let run = |g: &[f32]| {
        let mut f = testing::build::<Vertebrates>(g, 1);
        for _ in 0..STEPS {
            f.step(1.0 / 60.0);
        }
        black_box(f.head());
    };
    // Warm-up.
    run(&genomes[0]);
    // A fixed number of evaluations instead of three seconds: the same work
    // every run, to compare instruction counts (under `valgrind --tool=
    // callgrind`) where timings are too noisy.
    let runs: Option<usize> = std::env::var("FIGURE_STEPS_RUNS")
        .ok()
        .and_then(|v| v.parse().ok());
    let start = Instant::now();
    let mut n = 0usize;
    while runs.map_or(start.elapsed() < Duration::from_secs(3), |r| n < r) {
        run(&genomes[n % genomes.len()]);
        n += 1;
    }
    (n * STEPS) as f64 / start.elapsed().as_secs_f64()
}

/// Four body segments, three limb pairs of four segments each, every joint
/// moving in pitch and veer: 28 limbs, the most the genes can grow.
fn largest() -> Vec<f32> {
    let mut rng = Rng::new(3);
    let mut g = testing::random_genes(&mut rng, GENES);
    for gene in [SLOTS.body_segments, SLOTS.limb_pairs, SLOTS.limb_segments] {
        g[gene.index()] = 0.99;
    }
    // Switch series: low = high = 1, so every joint is on.
    for s in [&SLOTS.pitch_switch, &SLOTS.veer_switch] {
        g[s.low.index()] = 1.0;
        g[s.high.index()] = 1.0;
    }
    g
}

fn main() {
    let manifest = Vertebrates::manifest();
    let worst = largest();
    let v = grow(&Genes::new(&manifest.genes, &worst)).expect("it grows");
    assert_eq!(v.plan.limbs().len(), 28, "the largest vertebrate");
    let mut rng = Rng::new(11);
    let random: Vec<Vec<f32>> = (0..64)
        .map(|_| testing::random_genes(&mut rng, GENES))
        .collect();
    let limbs: usize = random
        .iter()
        .map(|g| grow(&Genes::new(&manifest.genes, g)).map_or(0, |v| v.plan.limbs().len()))
        .sum();
    let w = steps_per_second(&[worst]);
    let r = steps_per_second(&random);
    let substep = testing::build::<Vertebrates>(&random[0], 1).substep_seconds();
    println!(
        "vertebrates, one core, figure-steps per second (1/60 s each, physics at 1/{:.0} s):",
        1.0 / substep
    );
    println!("  largest (28 limbs):             {w:>10.0}");
    println!(
        "  random genomes (mean {:.1} limbs): {r:>10.0}",
        limbs as f64 / random.len() as f64
    );
}
