//! `cet evolve`, headless, on the real plugins.

use std::fs;

use cet_e2e::{arg, cet_ok, read_log};

#[test]
fn evolution_raises_the_mean_space_filling_of_trees() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("tree.csv");
    cet_ok(&[
        "evolve",
        "--species",
        "tree",
        "--population",
        "24",
        "--generations",
        "20",
        "--log",
        arg(&log),
    ]);
    let (header, rows) = read_log(&log);
    // The tree's own term first; fitness plugins beside cet (the shipped
    // `symmetry` applies to the tree) add columns after it.
    assert_eq!(
        header[..4],
        ["generation", "mean", "best", "mean_space-filling"]
    );
    assert_eq!(rows.len(), 21);
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[20][0], 20.0);
    let (first, last) = (rows[0][3], rows[20][3]);
    // The thesis' figure 15: twenty generations make the trees fill space.
    assert!(last > first * 1.5, "mean space-filling {first} -> {last}");
    for r in &rows {
        assert!(r[2] >= r[1], "best below mean in {r:?}");
    }
}

#[test]
fn the_same_seed_gives_byte_identical_results_on_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    for species in ["tree", "albers"] {
        let run = |name: &str, threads: &str| {
            let out = dir.path().join(format!("{species}-{name}.toml"));
            let log = dir.path().join(format!("{species}-{name}.csv"));
            cet_ok(&[
                "evolve",
                "--species",
                species,
                "--population",
                "16",
                "--generations",
                "6",
                "--seed",
                "42",
                "--threads",
                threads,
                "--out",
                arg(&out),
                "--log",
                arg(&log),
            ]);
            (fs::read(out).unwrap(), fs::read(log).unwrap())
        };
        let a = run("a", "2");
        let b = run("b", "2");
        let one = run("one", "1");
        assert_eq!(a, b, "{species}: two runs differ");
        assert_eq!(a, one, "{species}: --threads 1 differs from --threads 2");
        let other = {
            let out = dir.path().join(format!("{species}-seed.toml"));
            cet_ok(&[
                "evolve",
                "--species",
                species,
                "--population",
                "16",
                "--generations",
                "6",
                "--seed",
                "43",
                "--out",
                arg(&out),
            ]);
            fs::read(out).unwrap()
        };
        assert_ne!(
            a.0, other,
            "{species}: another seed gave the same population"
        );
    }
}

#[test]
fn a_run_continues_from_its_saved_population() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first.toml");
    let second = dir.path().join("second.toml");
    let log = dir.path().join("second.csv");
    cet_ok(&[
        "evolve",
        "--species",
        "albers",
        "--population",
        "10",
        "--generations",
        "3",
        "--out",
        arg(&first),
    ]);
    cet_ok(&[
        "evolve",
        "--species",
        "albers",
        "--generations",
        "2",
        "--init",
        arg(&first),
        "--out",
        arg(&second),
        "--log",
        arg(&log),
        "--weight",
        "contrast=2",
    ]);
    let text = fs::read_to_string(&second).unwrap();
    assert!(text.contains("generation = 5"), "{text}");
    assert_eq!(text.matches("[[individual]]").count(), 10);
    let (_, rows) = read_log(&log);
    // Generation numbers carry on from the file; weight 2 doubles the score.
    assert_eq!(rows[0][0], 3.0);
    assert!(
        (rows[0][1] - 2.0 * rows[0][3]).abs() < 1e-4,
        "{:?}",
        rows[0]
    );
}

#[test]
fn bad_options_are_refused_with_the_reason() {
    let cases: [(&[&str], &str); 9] = [
        (
            &["evolve", "--species", "dragon"],
            "no species `dragon` is loaded",
        ),
        (
            &["evolve", "--species", "tree", "--weight", "speed=1"],
            "no fitness function `speed` (it has: space-filling, ",
        ),
        (
            &[
                "evolve",
                "--species",
                "tree",
                "--weight",
                "space-filling=-1",
            ],
            "must be a number from 0 to 1000",
        ),
        (
            &[
                "evolve",
                "--species",
                "tree",
                "--weight",
                "space-filling=1e30",
            ],
            "must be a number from 0 to 1000",
        ),
        (
            // Refused before a population of that size is built.
            &[
                "evolve",
                "--species",
                "tree",
                "--population",
                "1000000000000",
            ],
            "--population 1000000000000 is outside 1 to 10000",
        ),
        (
            &["evolve", "--species", "tree", "--mutation-rate", "3"],
            "outside [0, 1]",
        ),
        (
            &["evolve", "--species", "tree", "--freeze-gene", "wings=0.5"],
            "`tree` has no gene `wings`; its genes are: x, y,",
        ),
        (
            &["evolve", "--species", "tree", "--freeze-gene", "levels=20"],
            "--freeze-gene levels=20: `20` is not a number from 1 to 10",
        ),
        (
            &[
                "evolve",
                "--species",
                "tree",
                "--gesture",
                "/no/such/stroke.toml",
            ],
            "/no/such/stroke.toml: cannot read it",
        ),
    ];
    for (args, phrase) in cases {
        let out = cet_e2e::cet(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(phrase), "{args:?}: {err}");
    }
}

#[test]
fn frozen_genes_hold_and_a_gesture_file_drives_the_gesture_term() {
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let (out, log) = (tmp.path().join("pop.toml"), tmp.path().join("log.csv"));
    let stroke = tmp.path().join("stroke.toml");
    // A head bobbing a little above a standing figure2d's, once a second.
    let points: Vec<String> = (0..=40)
        .map(|k| {
            let t = k as f32 * 0.05;
            let y = 1.25 + 0.12 * (std::f32::consts::TAU * t).sin();
            format!("[0.0, {y}, {t}]")
        })
        .collect();
    fs::write(&stroke, format!("points = [{}]\n", points.join(", "))).expect("written");
    // figure2d is not among the plugins every test builds: build it here (into
    // the cet binary's folder, where cet finds it), so the test does not
    // depend on which tests ran before it.
    cet_e2e::plugin("species-figure2d");
    cet_ok(&[
        "evolve",
        "--species",
        "figure2d",
        "--population",
        "12",
        "--generations",
        "3",
        "--gesture",
        arg(&stroke),
        "--gesture-algorithm",
        "distance",
        "--freeze-gene",
        "scan-delay=0",
        // In the gene's units: read the stroke at the pace it was drawn.
        "--freeze-gene",
        "scan-rate=1",
        "--out",
        arg(&out),
        "--log",
        arg(&log),
    ]);
    let saved = fs::read_to_string(&out).expect("saved");
    let genes: Vec<Vec<f64>> = saved
        .lines()
        .filter_map(|l| l.strip_prefix("genes = ["))
        // The header's gene ids are strings; individuals' genes are numbers.
        .filter(|l| !l.starts_with('"'))
        .map(|l| {
            l.trim_end_matches(']')
                .split(',')
                .map(|v| v.trim().parse().expect("a number"))
                .collect()
        })
        .collect();
    assert_eq!(genes.len(), 12);
    // scan-delay and scan-rate are figure2d's last two genes; a rate of 1
    // is the middle of its log scale.
    assert!(
        genes
            .iter()
            .all(|g| g[13] == 0.0 && g[14] == genes[0][14] && (g[14] - 0.5).abs() < 1e-6),
        "{genes:?}"
    );
    // Every individual was scored against the stroke.
    let (header, rows) = read_log(&log);
    let col = header
        .iter()
        .position(|h| h == "mean_gesture")
        .expect("a gesture column");
    assert!(rows.iter().all(|r| r[col] > 0.05), "{rows:?}");
}

#[test]
fn the_window_refuses_a_bad_init_file_before_it_opens() {
    // `cet gui --init` checks the file before any window exists, so this
    // runs without a display.
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let bad = tmp.path().join("broken.toml");
    fs::write(&bad, "format = 1\nspecies = \"tree\"\n").expect("written");
    for (args, phrase) in [
        (
            vec!["gui", "--species", "tree", "--init", arg(&bad)],
            "broken.toml",
        ),
        (vec!["gui", "--init", arg(&bad)], "--init needs --species"),
    ] {
        let out = cet_e2e::cet(&args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(phrase), "{args:?}: {err}");
    }
}

/// `cet calibrate`: the quantiles of every term and descriptor of random
/// trees, through the real plugin in its own process; the same seed gives
/// the same numbers, and a bad sample count is refused with the reason.
#[test]
fn calibrate_reports_the_spread_of_every_term_and_descriptor() {
    let args = [
        "calibrate",
        "--species",
        "tree",
        "--samples",
        "60",
        "--seed",
        "3",
        "--json",
    ];
    let out = cet_ok(&args);
    let doc: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(doc["samples"], 60);
    assert_eq!(doc["faults"], 0);
    let space = doc["terms"]["space-filling"]
        .as_array()
        .expect("space filling's quantiles");
    let q: Vec<f64> = space.iter().filter_map(|v| v.as_f64()).collect();
    assert_eq!(q.len(), 7);
    assert!(q.windows(2).all(|w| w[0] <= w[1]), "{q:?}");
    assert!(q[6] > q[0], "random trees differ: {q:?}");
    let descriptors = doc["descriptors"].as_object().expect("descriptors");
    assert_eq!(descriptors.len(), 3, "{descriptors:?}");
    assert_eq!(cet_ok(&args), out, "the same seed, the same numbers");
    let bad = cet_e2e::cet(&["calibrate", "--species", "tree", "--samples", "0"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--samples 0 is outside"));
}
