//! The sentences, sine biomorph and blinkers species as the real `cet`
//! binary sees them: each plugin passes `cet check-plugin`, and twenty
//! generations of forty raise the mean of every reward term and lower the
//! mean of every penalty term, with the default weights.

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
/// of 40 and asserts that each of `terms` moved its way between generation
/// 0 and generation 20 by a clear margin. Returns the first and last rows.
fn check_and_evolve(package: &str, id: &str, terms: &[(&str, Sense)]) -> (Vec<f64>, Vec<f64>) {
    let lib = plugin(package);
    let report = cet_ok(&["check-plugin", arg(&lib)]);
    assert!(report.contains("ok:"), "{report}");
    let dir = lib.parent().expect("the plugin lives in a folder");
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let log = tmp.path().join(format!("{id}.csv"));
    cet_ok(&[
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
    ]);
    let (header, rows) = read_log(&log);
    let mut expected: Vec<String> = ["generation", "mean", "best"]
        .into_iter()
        .map(str::to_owned)
        .collect();
    expected.extend(terms.iter().map(|(t, _)| format!("mean_{t}")));
    assert_eq!(header, expected);
    assert_eq!(rows.len(), 21);
    let (first, last) = (rows[0].clone(), rows[20].clone());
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
    for r in &rows {
        assert!(r[2] >= r[1], "{id}: best below mean in {r:?}");
    }
    (first, last)
}

#[test]
fn sentences_evolve_to_say_more() {
    let (_, last) = check_and_evolve(
        "species-sentences",
        "sentences",
        &[("length", Sense::Reward)],
    );
    // Length is a share of the longest sentence the grammar makes.
    assert!(last[3] <= 1.0, "{last:?}");
}

#[test]
fn sine_curves_evolve_to_be_intricate_and_symmetric() {
    let (_, last) = check_and_evolve(
        "species-sine",
        "sine",
        &[("intricacy", Sense::Reward), ("symmetry", Sense::Reward)],
    );
    assert!(last[4] <= 1.0, "{last:?}");
}

#[test]
fn blinkers_evolve_to_grab_attention_without_breaking_wcag() {
    check_and_evolve(
        "species-blinkers",
        "blinkers",
        &[("attention", Sense::Reward), ("flash-rate", Sense::Penalty)],
    );
}
