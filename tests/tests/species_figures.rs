//! The four articulated figure species (stick figure 2D, 2D and 3D variable
//! morphology, Vertebrates) as the real `cet` binary sees them: each plugin
//! passes `cet check-plugin`, and a short headless evolution with the
//! default weights breeds figures that stay on their feet more: over three
//! seeds, the population's mean flip (turns of the whole body) falls to
//! about a turn or less, under half of generation 0's, while its mean score
//! rises.

use cet_e2e::{arg, cet_ok, plugin, read_log};

/// The species: package, id, and the evolution run that shows progress
/// (population, generations: the standard run; the profile
/// optimises a little even in debug builds, so each run takes seconds).
const FIGURES: [(&str, &str, &str, &str); 4] = [
    ("species-figure2d", "figure2d", "100", "30"),
    ("species-figure2d-morph", "figure2d-morph", "100", "30"),
    ("species-figure3d-morph", "figure3d-morph", "100", "30"),
    ("species-vertebrates", "vertebrates", "100", "30"),
];

#[test]
fn every_figure_plugin_passes_check_plugin() {
    for (package, id, _, _) in FIGURES {
        let lib = plugin(package);
        let report = cet_ok(&["check-plugin", arg(&lib)]);
        assert!(report.contains("ok:"), "{id}: {report}");
        assert!(report.contains(id), "{id}: {report}");
    }
}

/// The run seeds: one run of a chaotic simulation is a sample, not a
/// result, so the claim is made over several.
const SEEDS: [&str; 3] = ["1", "2", "3"];

/// Evolves species `FIGURES[i]` once per seed of [`SEEDS`] and asserts that,
/// averaged over the seeds, the last three generations tumble far less than
/// generation 0 (random figures roll over two to seven turns in 10 s) and
/// score higher. Returns nothing; the assertion messages give the figures.
fn evolution_breeds_upright_figures(i: usize) {
    let (package, id, population, generations) = FIGURES[i];
    let lib = plugin(package);
    let dir = lib.parent().expect("the plugin lives in a folder");
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let generations: usize = generations.parse().expect("a number");
    let (mut first_flip, mut last_flip, mut first_mean, mut last_mean) = (0.0, 0.0, 0.0, 0.0);
    for seed in SEEDS {
        let log = tmp.path().join(format!("{id}-{seed}.csv"));
        cet_ok(&[
            "--plugins-only",
            "--plugins",
            arg(dir),
            "evolve",
            "--species",
            id,
            "--population",
            population,
            "--generations",
            &generations.to_string(),
            "--seed",
            seed,
            "--log",
            arg(&log),
        ]);
        let (header, rows) = read_log(&log);
        assert_eq!(rows.len(), generations + 1, "{id}");
        let col = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .unwrap_or_else(|| panic!("{id}: no column {name} in {header:?}"))
        };
        for term in ["head-up", "gesture", "flip", "head-bump"] {
            col(&format!("mean_{term}"));
        }
        // No gesture was drawn: the gesture term is 0 throughout.
        assert!(rows.iter().all(|r| r[col("mean_gesture")] == 0.0), "{id}");
        for r in &rows {
            assert!(
                r[col("best")] >= r[col("mean")],
                "{id}: best below mean in {r:?}"
            );
        }
        assert!(rows.iter().all(|r| r[col("mean_travel")] >= 0.0), "{id}");
        let last3 = |c: usize| rows[generations - 2..].iter().map(|r| r[c]).sum::<f64>() / 3.0;
        let n = SEEDS.len() as f64;
        first_flip += rows[0][col("mean_flip")] / n;
        last_flip += last3(col("mean_flip")) / n;
        first_mean += rows[0][col("mean")] / n;
        last_mean += last3(col("mean")) / n;
    }
    assert!(
        first_flip > 1.5 && last_flip < 1.25 && last_flip < 0.55 * first_flip,
        "{id}: mean flip {first_flip:.3} -> {last_flip:.3} turns (last three generations, \
         mean of seeds {SEEDS:?})"
    );
    assert!(
        last_mean > first_mean + 0.5,
        "{id}: mean score {first_mean:.3} -> {last_mean:.3}"
    );
}

#[test]
fn evolution_breeds_upright_stick_figures_2d() {
    evolution_breeds_upright_figures(0);
}

#[test]
fn evolution_breeds_upright_variable_2d_figures() {
    evolution_breeds_upright_figures(1);
}

#[test]
fn evolution_breeds_upright_variable_3d_figures() {
    evolution_breeds_upright_figures(2);
}

#[test]
fn evolution_breeds_upright_vertebrates() {
    evolution_breeds_upright_figures(3);
}
