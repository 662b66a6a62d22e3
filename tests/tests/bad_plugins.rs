//! Deliberately faulty plugins, built by the test itself: each is refused or
//! reported with the right message, and the shipped species go on.

use cet::plugin::{Catalog, LoadErrorKind, PluginPath};
use cet_e2e::{arg, build_faulty_plugin, cet, copy_shipped_plugins, ApiChange};

#[test]
fn plugins_built_against_another_abi_are_refused_naming_both_versions() {
    let next = build_faulty_plugin("abi-next", "none", ApiChange::NextSeries);
    let layout = build_faulty_plugin("abi-layout", "none", ApiChange::Layout);
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let catalog = Catalog::load(&PluginPath::only(&[
        dir.path().to_path_buf(),
        next.clone(),
        layout.clone(),
    ]));
    assert_eq!(catalog.species().len(), 2, "{:?}", catalog.errors());
    let error = |p: &std::path::Path| {
        catalog
            .errors()
            .iter()
            .find(|e| e.path == p)
            .cloned()
            .unwrap()
    };

    let e = error(&next);
    assert_eq!(e.kind, LoadErrorKind::IncompatibleAbi);
    assert!(
        e.reason.contains("phenotype ABI 0.3.0") && e.reason.contains("speaks 0.2.0"),
        "{}",
        e.reason
    );

    let e = error(&layout);
    assert_eq!(e.kind, LoadErrorKind::IncompatibleAbi);
    assert!(
        e.reason.contains("ABI 0.2.0") && e.reason.contains("different layout"),
        "{}",
        e.reason
    );
    // The user sees the difference, not abi_stable's whole layout dump.
    assert!(
        e.reason.contains("u16") && e.reason.len() < 1000,
        "{}",
        e.reason
    );

    let out = cet(&["check-plugin", arg(&next)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(arg(&next)) && err.contains("0.3.0"), "{err}");
}

#[test]
fn check_plugin_names_each_fault_and_a_good_plugin_passes() {
    let good = build_faulty_plugin("none", "none", ApiChange::None);
    let out = cet(&["check-plugin", arg(&good)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    for (fault, phrase) in [
        ("panic-build", "build panicked: deliberate panic in build"),
        ("error-build", "build failed: these genes make no dot"),
        ("panic-step", "step panicked: deliberate panic in step"),
        ("panic-draw", "draw panicked: deliberate panic in draw"),
        ("nan-fitness", "fitness returned bad output: term 0 is NaN"),
        ("nan-draw", "draw returned bad output: point 0 is"),
        ("flood-draw", "drawing capped: 250001 primitives"),
    ] {
        let lib = build_faulty_plugin(fault, fault, ApiChange::None);
        let out = cet(&["check-plugin", arg(&lib)]);
        assert!(!out.status.success(), "{fault} passed the check");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(arg(&lib)) && err.contains(phrase),
            "{fault}: {err}"
        );
    }
}

#[test]
fn a_faulty_species_does_not_stop_evolution_of_itself_or_others() {
    let lib = build_faulty_plugin("evolve-nan", "nan-fitness", ApiChange::None);
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(&lib, dir.path().join(lib.file_name().unwrap())).unwrap();
    copy_shipped_plugins(dir.path());
    let plugins = ["--plugins-only", "--plugins", arg(dir.path())];
    // Every evaluation faults: the run reports it and still finishes.
    let out = cet(&[
        &plugins[..],
        &[
            "evolve",
            "--species",
            "faulty",
            "--population",
            "4",
            "--generations",
            "2",
        ],
    ]
    .concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("4 of 4 evaluations faulted"));
    let out = cet(&[
        &plugins[..],
        &[
            "evolve",
            "--species",
            "tree",
            "--population",
            "4",
            "--generations",
            "2",
        ],
    ]
    .concat());
    assert!(out.status.success());
}

#[test]
fn a_panic_in_a_phenotypes_drop_does_not_abort_the_tool() {
    let lib = build_faulty_plugin("panic-drop", "panic-drop", ApiChange::None);
    // Every checked phenotype is dropped: the checker fails the plugin and
    // names it once, not once per phenotype.
    let out = cet(&["check-plugin", arg(&lib)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(
        err.contains("species `faulty`: ")
            && err.contains("phenotypes panicked while being dropped"),
        "{err}"
    );
    assert_eq!(
        err.matches("a phenotype's drop panicked").count(),
        1,
        "{err}"
    );
    assert!(
        err.matches("deliberate panic in drop").count() <= 2,
        "{err}"
    );
    let dir = lib.parent().expect("a folder");
    let out = cet(&[
        "--plugins-only",
        "--plugins",
        arg(dir),
        "evolve",
        "--species",
        "faulty",
        "--population",
        "6",
        "--generations",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_huge_finite_term_is_a_fault_not_an_infinite_score() {
    let lib = build_faulty_plugin("huge-fitness", "huge-fitness", ApiChange::None);
    let dir = lib.parent().expect("a folder");
    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("log.csv");
    // 3e38 x 10 does not fit an f32: every individual faults and the run
    // says so instead of ranking infinities.
    let out = cet(&[
        "--plugins-only",
        "--plugins",
        arg(dir),
        "evolve",
        "--species",
        "faulty",
        "--population",
        "4",
        "--generations",
        "1",
        "--weight",
        "distance=10",
        "--log",
        arg(&log),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("too large to rank"), "{err}");
    if let Ok(text) = std::fs::read_to_string(&log) {
        assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    }
    // With weight 1 the same term is finite and ranks.
    let out = cet(&[
        "--plugins-only",
        "--plugins",
        arg(dir),
        "evolve",
        "--species",
        "faulty",
        "--population",
        "4",
        "--generations",
        "1",
        "--log",
        arg(&log),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
}
