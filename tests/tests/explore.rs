//! `cet explore` end to end: MAP-Elites with the real binary and plugins.

use cet_e2e::{arg, cet, plugin_folder as plugins};

/// `cet --plugins-only --plugins DIR` followed by `args`.
fn run(dir: &std::path::Path, args: &[&str]) -> String {
    let mut all = vec!["--plugins-only", "--plugins", arg(dir)];
    all.extend_from_slice(args);
    let out = cet(&all);
    assert!(
        out.status.success(),
        "cet {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn the_archive_is_the_same_on_any_thread_count_and_its_coverage_grows() {
    let dir = plugins(&["species-tree"]);
    let p = dir.path();
    let (a, b, c) = (p.join("a.toml"), p.join("b.toml"), p.join("c.toml"));
    let log = p.join("a.csv");
    let common = [
        "explore",
        "--species",
        "tree",
        "--evaluations",
        "600",
        "--batch",
        "50",
    ];
    let mut first = common.to_vec();
    first.extend([
        "--seed",
        "3",
        "--threads",
        "1",
        "--out",
        arg(&a),
        "--log",
        arg(&log),
    ]);
    run(p, &first);
    let mut second = common.to_vec();
    second.extend(["--seed", "3", "--threads", "2", "--out", arg(&b)]);
    run(p, &second);
    let mut third = common.to_vec();
    third.extend(["--seed", "4", "--out", arg(&c)]);
    run(p, &third);
    let text = std::fs::read_to_string(&a).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(&b).unwrap(),
        "same seed, other threads"
    );
    assert_ne!(text, std::fs::read_to_string(&c).unwrap(), "another seed");
    // An adaptive GA share, and one on a line from 0.9 to 0.3, are as
    // reproducible, and each breeds otherwise than half and half.
    for (share, what) in [("auto", "the adaptive share"), ("0.9..0.3", "a line")] {
        let archives: Vec<String> = ["1", "2"]
            .into_iter()
            .map(|threads| {
                let out = p.join(format!("share-{threads}.toml"));
                let mut args = common.to_vec();
                args.extend(["--seed", "3", "--threads", threads, "--exploit", share]);
                args.extend(["--out", arg(&out)]);
                run(p, &args);
                std::fs::read_to_string(&out).unwrap()
            })
            .collect();
        assert_eq!(archives[0], archives[1], "{what}, other threads");
        assert_ne!(archives[0], text, "{what} is not 0.5 throughout");
    }

    let (header, rows) = cet_e2e::read_log(&log);
    assert_eq!(
        header,
        ["evaluations", "filled", "coverage", "qd_score", "best"]
    );
    assert_eq!(rows.len(), 12, "one row per batch of 50");
    assert_eq!(rows.last().unwrap()[0], 600.0);
    for w in rows.windows(2) {
        assert!(w[1][1] >= w[0][1], "filled never shrinks");
        assert!(w[1][3] >= w[0][3], "the QD-score never shrinks");
        assert!(w[1][4] >= w[0][4], "the best never gets worse");
    }
    assert!(
        rows.last().unwrap()[1] > rows[0][1] * 1.5,
        "coverage grows: {rows:?}"
    );

    // The archive is a genotype file: elites best first, one per cell, each
    // with its descriptor; evolve and export read it.
    let doc: toml::Value = toml::from_str(&text).unwrap();
    let elites = doc["individual"].as_array().unwrap();
    assert_eq!(elites.len() as f64, rows.last().unwrap()[1]);
    let fitness: Vec<f64> = elites
        .iter()
        .map(|e| e["fitness"].as_float().unwrap())
        .collect();
    assert!(fitness.windows(2).all(|w| w[0] >= w[1]), "best first");
    let per_axis = doc["archive"]["cells_per_axis"].as_integer().unwrap() as f64;
    let mut cells: Vec<Vec<i64>> = elites
        .iter()
        .map(|e| {
            e["descriptor"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| ((v.as_float().unwrap() * per_axis) as i64).min(per_axis as i64 - 1))
                .collect()
        })
        .collect();
    let n = cells.len();
    cells.sort();
    cells.dedup();
    assert_eq!(cells.len(), n, "one elite per cell");
    run(
        p,
        &[
            "evolve",
            "--species",
            "tree",
            "--init",
            arg(&a),
            "--population",
            "8",
            "--generations",
            "1",
        ],
    );
    run(
        p,
        &[
            "export",
            "--species",
            "tree",
            "--init",
            arg(&a),
            "--individual",
            "best",
            "--out",
            arg(&p.join("best.svg")),
        ],
    );
}

/// Issue 14's measure: at the same budget (6,000 evaluations), MAP-Elites
/// covers many kinds of vertebrate behaviour and still finds an individual
/// at least as good as the GA's best, on the median of seeds 1-5 (measured
/// with version 2's gait weights: 0.81, 0.81, 2.13, 1.08 and 2.00; three
/// seeds were too few for a median that chaotic).
#[test]
fn exploring_vertebrates_fills_cells_and_beats_the_ga_on_the_median_seed() {
    let dir = plugins(&["species-vertebrates"]);
    let p = dir.path();
    let mut ratios = Vec::new();
    for seed in ["1", "2", "3", "4", "5"] {
        let out = p.join("v.toml");
        let said = run(
            p,
            &[
                "explore",
                "--species",
                "vertebrates",
                "--evaluations",
                "6000",
                "--seed",
                seed,
                "--out",
                arg(&out),
            ],
        );
        let doc: toml::Value = toml::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let elites = doc["individual"].as_array().unwrap();
        assert!(elites.len() >= 150, "{} cells filled: {said}", elites.len());
        let explore_best = elites[0]["fitness"].as_float().unwrap();
        // The GA at the same budget: 100 + 59 x 100 evaluations.
        let log = p.join("ga.csv");
        run(
            p,
            &[
                "evolve",
                "--species",
                "vertebrates",
                "--population",
                "100",
                "--generations",
                "59",
                "--seed",
                seed,
                "--log",
                arg(&log),
            ],
        );
        let (_, rows) = cet_e2e::read_log(&log);
        let ga_best = rows.iter().map(|r| r[2]).fold(f64::NEG_INFINITY, f64::max);
        ratios.push(explore_best / ga_best);
    }
    ratios.sort_by(f64::total_cmp);
    assert!(
        ratios[2] >= 1.0,
        "explore's best over the GA's, seeds 1-5 sorted: {ratios:?}"
    );
}

#[test]
fn bad_flags_get_clear_errors() {
    let dir = plugins(&["species-albers"]);
    let x = dir.path().join("x.toml");
    for (args, expected) in [
        (
            vec!["--species", "albers", "--evaluations", "0"],
            "must be at least 1",
        ),
        (
            vec!["--species", "albers", "--weight", "glow=2"],
            "has no fitness function `glow`",
        ),
        (vec!["--species", "nope"], "no species `nope`"),
        (
            vec!["--species", "albers", "--operator", "cma"],
            "unknown operator `cma`: expected iso-line-dd or ga",
        ),
        (
            vec!["--species", "albers", "--exploit", "1.5"],
            "--exploit `1.5`: expected a share from 0 to 1, a line FROM..TO of two, or auto",
        ),
        (
            vec!["--species", "albers", "--exploit", "0.9..2"],
            "--exploit `0.9..2`: expected a share from 0 to 1",
        ),
    ] {
        let mut all = vec!["--plugins-only", "--plugins", arg(dir.path()), "explore"];
        all.extend(args.iter().copied());
        all.extend(["--out", arg(&x)]);
        let out = cet(&all);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!x.exists(), "no archive written on an error");
    }
}

#[test]
fn evolve_weights_novelty_like_any_fitness_function() {
    let dir = plugins(&["species-tree"]);
    let p = dir.path();
    let log = p.join("n.csv");
    run(
        p,
        &[
            "evolve",
            "--species",
            "tree",
            "--population",
            "20",
            "--generations",
            "4",
            "--weight",
            "novelty=2",
            "--log",
            arg(&log),
        ],
    );
    let (header, rows) = cet_e2e::read_log(&log);
    // After the means of the terms, before the best individual's terms.
    let novelty = header
        .iter()
        .position(|h| h == "mean_novelty")
        .expect("a novelty column");
    assert_eq!(header[novelty - 1], "mean_space-filling");
    assert_eq!(header[novelty + 1], "best_space-filling");
    assert!(rows
        .iter()
        .all(|r| r[novelty].is_finite() && r[novelty] > 0.0));
    // The score includes it: mean score > the space-filling term alone.
    let plain = p.join("p.csv");
    run(
        p,
        &[
            "evolve",
            "--species",
            "tree",
            "--population",
            "20",
            "--generations",
            "0",
            "--log",
            arg(&plain),
        ],
    );
    let (_, first) = cet_e2e::read_log(&plain);
    assert!(
        rows[0][1] > first[0][1],
        "novelty adds to generation 0's mean score"
    );
    let out = cet(&[
        "--plugins-only",
        "--plugins",
        arg(p),
        "evolve",
        "--species",
        "tree",
        "--weight",
        "novel=1",
    ]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("novelty"),
        "the error lists novelty"
    );
}
