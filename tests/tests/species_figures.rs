//! The four articulated figure species (stick figure 2D, 2D and 3D variable
//! morphology, Vertebrates) as the real `cet` binary sees them: each plugin
//! passes `cet check-plugin`, and a short headless evolution with the
//! default weights breeds figures that stay on their feet more: over three
//! seeds, the population's mean flip (turns of the whole body) falls to
//! about a turn or less, under half of generation 0's, while its mean score
//! rises. Each species is held to issue 9's targets as a pass rate, on at
//! least 2 of the 3 seeds (a float change that keeps the quality does not
//! break it; the gait report, `cargo run --release -p cet-e2e --bin
//! gait-report`, measures the rate over ten): the last generation's mean
//! travel at least 3 units and mean flip at most 1 turn, and for stick
//! figure 2D mean head-up at least 0.6. The log carries the gait terms, and
//! the best individual's. And a drawn gesture is learnt: the mean gesture
//! term rises over 20 generations.

use cet_e2e::{arg, cet_ok, evolve, plugin};

/// The species: package, id, and the evolution run that shows progress
/// (population, generations: the standard run; the profile
/// optimises a little even in debug builds, so each run takes seconds).
const FIGURES: [(&str, &str, usize, usize); 4] = [
    ("species-figure2d", "figure2d", 100, 30),
    ("species-figure2d-morph", "figure2d-morph", 100, 30),
    ("species-figure3d-morph", "figure3d-morph", 100, 30),
    ("species-vertebrates", "vertebrates", 100, 30),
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

/// How many of [`SEEDS`] must meet the species' [`TARGETS`].
const LEAST_PASSING: usize = 2;

/// Issue 9's targets a species meets on at least [`LEAST_PASSING`] seeds of
/// [`SEEDS`], for the last generation's population means (`None`: not held
/// to that one).
struct Targets {
    /// Least mean travel, units in 10 s.
    travel: Option<f64>,
    /// Most mean flip, turns in 10 s.
    flip: Option<f64>,
    /// Least mean head-up.
    head_up: Option<f64>,
    /// Least share of the best individual's travel made head first (a
    /// species with a front).
    best_heading: Option<f64>,
    /// Least share of the best individual's ground-touching feet that step.
    best_stepping: Option<f64>,
}

/// Per species, in [`FIGURES`] order. Measured (gen 30, seeds 1, 2, 3):
/// figure2d travel 3.06/4.36/3.92, flip .70/.57/.48, head-up .92/.87/.93;
/// figure2d-morph travel 7.88/5.27/12.18, flip .86/.28/.56; figure3d-morph
/// travel 7.41/5.94/6.55, flip .55/.42/.52; vertebrates (version 2, bred
/// to step head first) travel 5.87/3.38/6.37, flip .47/.28/.45, the best's
/// heading 1.00 and stepping 1.00 on all three (version 1's best went
/// sideways: heading 0).
const TARGETS: [Targets; 4] = [
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: Some(0.6),
        best_heading: None,
        best_stepping: None,
    },
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: None,
        best_heading: None,
        best_stepping: None,
    },
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: None,
        best_heading: None,
        best_stepping: None,
    },
    Targets {
        travel: Some(3.0),
        flip: Some(1.0),
        head_up: None,
        best_heading: Some(0.7),
        best_stepping: Some(0.5),
    },
];

/// Evolves species `FIGURES[i]` once per seed of [`SEEDS`] and asserts that,
/// averaged over the seeds, the last three generations tumble far less than
/// generation 0 (random figures roll over two to seven turns in 10 s) and
/// score higher, and that on [`LEAST_PASSING`] seeds the last generation
/// meets the species' [`TARGETS`]. Returns nothing; the assertion messages
/// give the figures.
fn evolution_breeds_upright_figures(i: usize) {
    let (package, id, population, generations) = FIGURES[i];
    let lib = plugin(package);
    let dir = lib.parent().expect("the plugin lives in a folder");
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let (mut first_flip, mut last_flip, mut first_mean, mut last_mean) = (0.0, 0.0, 0.0, 0.0);
    let mut reports = Vec::new();
    for seed in SEEDS {
        let log = tmp.path().join(format!("{id}-{seed}.csv"));
        let (header, rows) = evolve(dir, id, population, generations, &["--seed", seed], &log);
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
        // The gait terms, the population's and the best's: shares in
        // [0, 1], slip a distance. Only the Vertebrates have a front.
        for prefix in ["mean", "best"] {
            for r in &rows {
                let v = |t: &str| r[col(&format!("{prefix}_{t}"))];
                assert!(v("foot-slip") >= 0.0, "{id}: {r:?}");
                for share in ["drag", "stepping"] {
                    assert!((0.0..=1.0).contains(&v(share)), "{id}: {share} in {r:?}");
                }
            }
        }
        assert_eq!(
            header.iter().any(|h| h == "best_heading"),
            id == "vertebrates",
            "{id}: {header:?}"
        );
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
        let best = |term: &str| {
            header
                .iter()
                .position(|h| h == &format!("best_{term}"))
                .map_or(0.0, |c| last[c])
        };
        let (heading, stepping) = (best("heading"), best("stepping"));
        let pass = target.travel.is_none_or(|t| travel >= t)
            && target.flip.is_none_or(|t| flip <= t)
            && target.head_up.is_none_or(|t| head_up >= t)
            && target.best_heading.is_none_or(|t| heading >= t)
            && target.best_stepping.is_none_or(|t| stepping >= t);
        reports.push((
            pass,
            format!(
                "seed {seed}, generation {generations}: mean travel {travel:.2}, flip \
                 {flip:.2}, head-up {head_up:.2}; the best's heading {heading:.2}, \
                 stepping {stepping:.2}"
            ),
        ));
        let last3 = |c: usize| rows[generations - 2..].iter().map(|r| r[c]).sum::<f64>() / 3.0;
        let n = SEEDS.len() as f64;
        first_flip += rows[0][col("mean_flip")] / n;
        last_flip += last3(col("mean_flip")) / n;
        first_mean += rows[0][col("mean")] / n;
        last_mean += last3(col("mean")) / n;
    }
    let passing = reports.iter().filter(|(pass, _)| *pass).count();
    assert!(
        passing >= LEAST_PASSING,
        "{id}: {passing} of {} seeds meet the targets: {reports:?}",
        SEEDS.len()
    );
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

/// A drawn bobbing head: one bob a second for four seconds, `amplitude`
/// either side of `height` (where the species' standing head is), at the
/// middle of the view; 20 points a second, as a mouse stroke is sampled.
fn bobbing_stroke(path: &std::path::Path, height: f32, amplitude: f32) {
    let points: Vec<String> = (0..=80)
        .map(|k| {
            let t = k as f32 * 0.05;
            let y = height + amplitude * (std::f32::consts::TAU * t).sin();
            format!("[0.0, {y:.4}, {t:.2}]")
        })
        .collect();
    std::fs::write(path, format!("points = [{}]\n", points.join(", "))).expect("written");
}

/// Issue 9 item 8 and issue 22 item 4: with a drawn bobbing-head gesture,
/// `--weight gesture=1 --weight travel=0` and the other weights at their
/// defaults, 20 generations raise the population's mean gesture term on at
/// least two of three seeds: compared by distance and by shape (what the
/// window draws with). The gait report measures it on ten seeds with a
/// yardstick: `cargo run --release -p cet-e2e --bin gait-report -- --only
/// gesture`. The motion scanning genes are free, as in a plain run.
#[test]
fn a_drawn_gesture_is_learnt_in_twenty_generations() {
    for (package, id, height, amplitude) in [
        ("species-figure2d", "figure2d", 1.4, 0.08),
        ("species-vertebrates", "vertebrates", 0.35, 0.06),
    ] {
        let lib = plugin(package);
        let dir = lib.parent().expect("the plugin lives in a folder");
        let tmp = tempfile::tempdir().expect("a scratch folder");
        let stroke = tmp.path().join("bob.toml");
        bobbing_stroke(&stroke, height, amplitude);
        for (algorithm, least_rise, least_ratio) in [("distance", 0.25, 1.6), ("shape", 0.02, 1.5)]
        {
            let mut learnt = Vec::new();
            for seed in SEEDS {
                let log = tmp.path().join(format!("{algorithm}-{seed}.csv"));
                let gesture = [
                    "--seed",
                    seed,
                    "--gesture",
                    arg(&stroke),
                    "--gesture-algorithm",
                    algorithm,
                    "--weight",
                    "gesture=1",
                    "--weight",
                    "travel=0",
                ];
                let (header, rows) = evolve(dir, id, 100, 20, &gesture, &log);
                assert_eq!(rows.len(), 21, "{id}, {algorithm}, seed {seed}");
                let col = header
                    .iter()
                    .position(|h| h == "mean_gesture")
                    .expect("a gesture column");
                let (first, last) = (rows[0][col], rows[20][col]);
                learnt.push((
                    last >= first + least_rise && last >= least_ratio * first,
                    format!("seed {seed}: {first:.3} -> {last:.3}"),
                ));
            }
            assert!(
                learnt.iter().filter(|(ok, _)| *ok).count() >= LEAST_PASSING,
                "{id}, {algorithm}: mean gesture {learnt:?}"
            );
        }
    }
}
