//! Plugins in their own processes: faults no panic guard can catch (abort,
//! segmentation fault, stack overflow, `process::exit`, endless loops, a
//! runaway allocation) are stopped and named, and never take `cet` down or
//! hang it. Each fixture faults in `step` for about half of the genomes.

use std::time::{Duration, Instant};

use cet_e2e::{arg, build_faulty_plugin, cet, copy_shipped_plugins, ApiChange};

/// The fault kinds in step and how `cet` names them.
const STEP_FAULTS: [(&str, &str); 6] = [
    ("abort-step", "crashed with SIGABRT"),
    ("segv-step", "crashed with SIGSEGV"),
    ("stack-overflow-step", "crashed with SIGABRT"),
    ("exit-step", "exited with code 3"),
    ("loop-step", "within 3 s"),
    ("alloc-step", "crashed with SIGABRT"),
];

#[test]
fn check_plugin_stops_and_names_every_kind_of_crash() {
    for (fault, phrase) in STEP_FAULTS {
        let lib = build_faulty_plugin(fault, fault, ApiChange::None);
        let started = Instant::now();
        let out = cet(&["check-plugin", arg(&lib), "--deadline", "3"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{fault}: {err}");
        assert!(
            err.contains(arg(&lib)) && err.contains(phrase),
            "{fault}: expected {phrase:?} in {err}"
        );
        // It says which genome it was checking.
        assert!(err.contains("genome"), "{fault}: {err}");
        assert!(started.elapsed() < Duration::from_secs(60), "{fault}");
    }
}

#[test]
fn evolution_goes_on_with_the_individuals_that_crashed_faulted() {
    for (fault, phrase) in [
        STEP_FAULTS[0],
        STEP_FAULTS[1],
        STEP_FAULTS[3],
        STEP_FAULTS[4],
    ] {
        let lib = build_faulty_plugin(&format!("evolve-{fault}"), fault, ApiChange::None);
        let dir = lib.parent().expect("a folder");
        let tmp = tempfile::tempdir().expect("a scratch folder");
        let out_file = tmp.path().join("pop.toml");
        let out = cet(&[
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
            "--deadline",
            "3",
            "--out",
            arg(&out_file),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{fault}: {err}");
        assert!(
            err.contains("evaluations faulted") && err.contains(phrase),
            "{fault}: {err}"
        );
        // Not every individual faulted: the small dots ran and were ranked.
        assert!(
            !err.contains("8 of 8 evaluations faulted"),
            "{fault}: {err}"
        );
        assert!(out_file.exists(), "{fault}");
    }
}

#[test]
fn a_plugin_that_hangs_or_crashes_while_loading_is_listed_and_the_rest_load() {
    let dir = tempfile::tempdir().expect("a scratch folder");
    copy_shipped_plugins(dir.path());
    let hang = build_faulty_plugin("loop-manifest", "loop-manifest", ApiChange::None);
    std::fs::copy(&hang, dir.path().join(hang.file_name().expect("a name"))).expect("copied");
    let plugins = ["--plugins-only", "--plugins", arg(dir.path())];
    let started = Instant::now();
    let out = cet(&[&plugins[..], &["species"]].concat());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("tree") && text.contains("albers"), "{text}");
    assert!(
        text.contains("libfaulty_loop_manifest") && text.contains("while loading"),
        "{text}"
    );
    // One load deadline, not for ever.
    assert!(started.elapsed() < Duration::from_secs(30));
    // Another species evolves beside it.
    let out = cet(&[
        &plugins[..],
        &[
            "evolve",
            "--species",
            "tree",
            "--population",
            "6",
            "--generations",
            "1",
        ],
    ]
    .concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn in_process_mode_keeps_the_old_path() {
    // A panic is still caught in-process; --in-process is for debuggers.
    let lib = build_faulty_plugin("in-process-panic", "panic-step", ApiChange::None);
    let out = cet(&["--in-process", "check-plugin", arg(&lib)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("deliberate panic in step"),
        "{err}"
    );
}
