//! The ABI's evolution rules, shown with real builds: within the 0.2 series
//! an older host runs a newer plugin and a newer host runs an older one; a
//! plugin of the 0.1 series is refused in plain words; constants from a
//! future version degrade instead of refusing the species; and
//! `cet check-plugin` catches a species that is not deterministic.

use std::process::Command;

use cet_e2e::{arg, build_faulty_plugin, build_newer_host, cet, cet_ok, ApiChange};

#[test]
fn this_host_runs_a_plugin_built_against_a_later_0_2() {
    // The plugin's module has one more field and its phenotypes one more
    // method than this cet knows: it loads, checks and evolves.
    let newer = build_faulty_plugin("abi-appended", "none", ApiChange::Appended);
    let report = cet_ok(&["check-plugin", arg(&newer)]);
    assert!(report.contains("ok: 22 phenotypes"), "{report}");
    let dir = newer.parent().expect("a folder");
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let out = tmp.path().join("pop.toml");
    cet_ok(&[
        "--plugins-only",
        "--plugins",
        arg(dir),
        "evolve",
        "--species",
        "faulty",
        "--population",
        "8",
        "--generations",
        "2",
        "--out",
        arg(&out),
    ]);
    assert!(out.exists());
}

#[test]
fn a_host_built_against_a_later_0_2_runs_this_plugin() {
    let host = build_newer_host();
    let run = |plugin: &std::path::Path| {
        let out = Command::new(&host).arg(plugin).output().expect("runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    // An older (0.2.0) plugin: the appended field reads as missing and the
    // appended method falls back to its default body; the rest behaves.
    let older = build_faulty_plugin("abi-current", "none", ApiChange::None);
    let text = run(&older);
    assert!(text.contains("extra_info=None"), "{text}");
    assert!(text.contains("wobble=7"), "{text}");
    // The dot moved one unit in one second.
    let fitness: f32 = text
        .split("fitness=[")
        .nth(1)
        .and_then(|rest| rest.split(']').next())
        .and_then(|v| v.parse().ok())
        .expect("a fitness line");
    assert!((fitness - 1.0).abs() < 1e-3, "{text}");
    // A plugin of its own version has both.
    let same = build_faulty_plugin("abi-appended-2", "none", ApiChange::Appended);
    let text = run(&same);
    assert!(text.contains("extra_info=Some(42)"), "{text}");
    assert!(text.contains("wobble=42"), "{text}");
}

#[test]
fn a_plugin_of_the_0_1_series_is_refused_naming_both_versions() {
    let old = build_faulty_plugin("abi-previous", "none", ApiChange::PreviousSeries);
    let out = cet(&["check-plugin", arg(&old)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(arg(&old))
            && err.contains("built against phenotype ABI 0.1.0, but this cet speaks 0.2.0"),
        "{err}"
    );
}

#[test]
fn constants_from_a_future_version_degrade_with_a_note() {
    let lib = build_faulty_plugin("unknown-constants", "unknown-constants", ApiChange::None);
    let dir = lib.parent().expect("a folder");
    let listed = cet_ok(&["--plugins-only", "--plugins", arg(dir), "species", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&listed).expect("json");
    let species = &doc["species"][0];
    assert_eq!(species["id"], "faulty");
    let notes: Vec<&str> = species["notes"]
        .as_array()
        .expect("notes")
        .iter()
        .filter_map(|n| n.as_str())
        .collect();
    assert!(
        notes
            .iter()
            .any(|n| n.contains("`future`") && n.contains("weight 0")),
        "{notes:?}"
    );
    assert!(
        notes.iter().any(|n| n.contains("drawn as a plane")),
        "{notes:?}"
    );
    assert!(
        notes.iter().any(|n| n.contains("treated as continuous")),
        "{notes:?}"
    );
    // The unknown term does not count: scores stay near the distance term
    // (about 1), far from the term's huge raw value.
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let log = tmp.path().join("log.csv");
    cet_ok(&[
        "--plugins-only",
        "--plugins",
        arg(dir),
        "evolve",
        "--species",
        "faulty",
        "--population",
        "6",
        "--generations",
        "1",
        "--log",
        arg(&log),
    ]);
    let (header, rows) = cet_e2e::read_log(&log);
    let best = header.iter().position(|h| h == "best").expect("best");
    assert!(rows.iter().all(|r| r[best] < 10.0), "{rows:?}");
}

#[test]
fn check_plugin_names_a_nondeterministic_species_and_the_frame() {
    let lib = build_faulty_plugin("nondeterministic", "nondeterministic", ApiChange::None);
    let out = cet(&["check-plugin", arg(&lib)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    // The fixture drifts from its 37th step on; frame k is after k steps.
    assert!(
        err.contains("species `faulty` is not deterministic: frame 37 differs"),
        "{err}"
    );
}
