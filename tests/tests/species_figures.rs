//! The four articulated figure species (stick figure 2D, 2D and 3D variable
//! morphology, Vertebrates) as the real `cet` binary sees them: each plugin
//! passes `cet check-plugin`, and a short headless evolution with the
//! default weights breeds figures that stay on their feet more: over three
//! seeds, the population's mean flip (turns of the whole body) falls to
//! about a turn or less, under half of generation 0's, while its mean score
//! rises. Where a species meets issue 9's targets on every seed, the test
//! holds it to them: the last generation's mean travel at least 3 units and
//! mean flip at most 1 turn (stick figure 2D and the two variable-morphology
//! species), mean head-up at least 0.6 (stick figure 2D). The Vertebrates'
//! travel and flip still miss them on some seeds (issue 9).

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

/// Issue 9's targets a species meets on every seed of [`SEEDS`], for the
/// last generation's population means (`None`: not held to that one).
struct Targets {
    /// Least mean travel, units in 10 s.
    travel: Option<f64>,
    /// Most mean flip, turns in 10 s.
    flip: Option<f64>,
    /// Least mean head-up.
    head_up: Option<f64>,
}

/// Per species, in [`FIGURES`] order. Measured (gen 30, seeds 1, 2, 3):
/// figure2d travel 4.29/4.23/3.11, flip .53/.77/.55, head-up .90/.94/.94;
/// figure2d-morph travel 6.55/9.90/20.75, flip .72/.65/.88; figure3d-morph
/// travel 5.68/4.53/5.99, flip .41/.46/.73; vertebrates travel
/// 3.03/2.57/4.02, flip 1.12/.47/1.54.
const TARGETS: [Targets; 4] = [
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: Some(0.6),
    },
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: None,
    },
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: None,
    },
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: None,
    },
];

/// Evolves species `FIGURES[i]` once per seed of [`SEEDS`] and asserts that,
/// averaged over the seeds, the last three generations tumble far less than
/// generation 0 (random figures roll over two to seven turns in 10 s) and
/// score higher, and that on every seed the last generation meets the
/// species' [`TARGETS`]. Returns nothing; the assertion messages give the
/// figures.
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
        let last = &rows[generations];
        let (travel, flip, head_up) = (
            last[col("mean_travel")],
            last[col("mean_flip")],
            last[col("mean_head-up")],
        );
        let target = &TARGETS[i];
        let report = format!(
            "{id}, seed {seed}, generation {generations}: mean travel {travel:.2}, flip \
             {flip:.2}, head-up {head_up:.2}"
        );
        assert!(target.travel.is_none_or(|t| travel >= t), "{report}");
        assert!(target.flip.is_none_or(|t| flip <= t), "{report}");
        assert!(target.head_up.is_none_or(|t| head_up >= t), "{report}");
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
