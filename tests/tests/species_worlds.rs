//! The three world species (bouncing balls, animal microworld, swarm) as
//! the real `cet` binary sees them: each plugin passes `cet check-plugin`,
//! and twenty generations of forty raise the mean of every reward term and
//! lower the mean of every penalty term, with the default weights.

use std::{fs, path::Path};

use cet_e2e::{arg, cet_ok, plugin};

/// Parses an evolve log into its header and rows.
fn read_log(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).expect("the log exists");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("the log has a header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    (header, rows)
}

/// Which way a term should move.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sense {
    Reward,
    Penalty,
}

/// Checks the plugin of `package`, evolves species `id` for 20 generations
/// of 40 (with `duration` seconds per evaluation, or the species' default)
/// and asserts that each of `terms` moved its way between generation 0 and
/// generation 20 by a clear margin.
fn check_and_evolve(package: &str, id: &str, duration: Option<&str>, terms: &[(&str, Sense)]) {
    let lib = plugin(package);
    let report = cet_ok(&["check-plugin", arg(&lib)]);
    assert!(report.contains("ok:"), "{report}");
    let dir = lib.parent().expect("the plugin lives in a folder");
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let log = tmp.path().join(format!("{id}.csv"));
    let mut args = vec![
        "--plugins-only",
        "--plugins",
        arg(dir),
        "evolve",
        "--species",
        id,
        "--population",
        "40",
        "--generations",
        "20",
        "--log",
        arg(&log),
    ];
    if let Some(d) = duration {
        args.extend(["--duration", d]);
    }
    cet_ok(&args);
    let (header, rows) = read_log(&log);
    let mut expected = vec!["generation", "mean", "best"]
        .into_iter()
        .map(str::to_owned)
        .collect::<Vec<_>>();
    expected.extend(terms.iter().map(|(t, _)| format!("mean_{t}")));
    assert_eq!(header, expected);
    assert_eq!(rows.len(), 21);
    let (first, last) = (&rows[0], &rows[20]);
    assert!(
        last[1] > first[1],
        "{id}: mean score {} -> {}",
        first[1],
        last[1]
    );
    for (k, (term, sense)) in terms.iter().enumerate() {
        let (a, b) = (first[3 + k], last[3 + k]);
        match sense {
            Sense::Reward => assert!(
                b > a * 1.15 && b > a + 0.05,
                "{id}: mean {term} {a} -> {b} should rise"
            ),
            Sense::Penalty => assert!(
                b < a * 0.8 && b < a - 0.05,
                "{id}: mean {term} {a} -> {b} should fall"
            ),
        }
    }
}

#[test]
fn balls_evolve_to_jump_higher_and_travel_further() {
    check_and_evolve(
        "species-balls",
        "balls",
        None,
        &[("height", Sense::Reward), ("distance", Sense::Reward)],
    );
}

#[test]
fn turtles_evolve_to_eat_more_and_be_eaten_less() {
    check_and_evolve(
        "species-microworld",
        "microworld",
        None,
        &[("food", Sense::Reward), ("eaten", Sense::Penalty)],
    );
}

#[test]
fn swarms_evolve_to_move_together_and_stay_close() {
    // Short evaluations: a debug build of a 300-bit swarm is slow, and the
    // forces show within a second and a half.
    check_and_evolve(
        "species-swarm",
        "swarm",
        Some("1.5"),
        &[("coherence", Sense::Reward), ("compactness", Sense::Reward)],
    );
}
