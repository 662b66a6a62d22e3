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
    assert_eq!(header, ["generation", "mean", "best", "mean_space-filling"]);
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
    let cases: [(&[&str], &str); 4] = [
        (
            &["evolve", "--species", "dragon"],
            "no species `dragon` is loaded",
        ),
        (
            &["evolve", "--species", "tree", "--weight", "speed=1"],
            "no fitness function `speed` (it has: space-filling)",
        ),
        (
            &[
                "evolve",
                "--species",
                "tree",
                "--weight",
                "space-filling=-1",
            ],
            "must be a number >= 0",
        ),
        (
            &["evolve", "--species", "tree", "--mutation-rate", "3"],
            "outside [0, 1]",
        ),
    ];
    for (args, phrase) in cases {
        let out = cet_e2e::cet(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(phrase), "{args:?}: {err}");
    }
}
