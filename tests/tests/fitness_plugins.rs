//! Fitness plugins end to end: the shipped ones loaded beside real species
//! through the real loader and the real `cet` binary, a swapped-in function
//! changing which walkers win, and broken fitness plugins giving clear
//! errors while the species stay as they were.

use std::path::Path;

use cet_e2e::{arg, build_faulty_fitness, cet, plugin_folder, read_log};

/// `cet --plugins-only --plugins DIR` followed by `args`.
fn run(dir: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec!["--plugins-only", "--plugins", arg(dir)];
    all.extend_from_slice(args);
    cet(&all)
}

fn ok(dir: &Path, args: &[&str]) -> (String, String) {
    let out = run(dir, args);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(out.status.success(), "cet {args:?} failed: {stderr}");
    (stdout, stderr)
}

fn fails(dir: &Path, args: &[&str]) -> String {
    let out = run(dir, args);
    assert!(!out.status.success(), "cet {args:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The last row's value of `column` in a `cet evolve --log`.
fn last(log: &Path, column: &str) -> f64 {
    let (header, rows) = read_log(log);
    let c = header
        .iter()
        .position(|h| h == column)
        .unwrap_or_else(|| panic!("no column {column} in {header:?}"));
    rows.last().expect("a row")[c]
}

const SHIPPED_FITNESS: [&str; 4] = [
    "fitness-stay-in-frame",
    "fitness-upright",
    "fitness-reference-motion",
    "fitness-symmetry",
];

#[test]
fn fitness_plugins_apply_to_the_species_that_have_what_they_need() {
    let mut packages = vec!["species-tree", "species-figure3d-morph"];
    packages.extend(SHIPPED_FITNESS);
    let dir = plugin_folder(&packages);
    let (json, _) = ok(dir.path(), &["species", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    let terms = |id: &str| -> Vec<String> {
        doc["species"]
            .as_array()
            .expect("species")
            .iter()
            .find(|s| s["id"] == id)
            .unwrap_or_else(|| panic!("no species {id}"))["fitness"]
            .as_array()
            .expect("fitness")
            .iter()
            .map(|f| f.as_str().expect("an id").to_owned())
            .collect()
    };
    // The 3D figure: its own eight, then head, skeleton plugins (not the
    // plane-only symmetry), in load order.
    assert_eq!(
        terms("figure3d-morph"),
        [
            "travel",
            "head-up",
            "gesture",
            "flip",
            "head-bump",
            "foot-slip",
            "drag",
            "stepping",
            "reference-motion",
            "stay-in-frame",
            "upright"
        ]
    );
    // The tree has no head and no skeleton, but is a flat picture.
    assert_eq!(terms("tree"), ["space-filling", "symmetry"]);
    let plugins = doc["fitness_plugins"].as_array().expect("fitness plugins");
    assert_eq!(plugins.len(), 4, "{plugins:?}");
    let upright = plugins
        .iter()
        .find(|p| p["id"] == "upright")
        .expect("upright");
    assert_eq!(upright["applies_to"], serde_json::json!(["figure3d-morph"]));
    assert_eq!(upright["not_applied"][0]["species"], "tree");
    assert!(
        upright["not_applied"][0]["reason"]
            .as_str()
            .is_some_and(|r| r.contains("no skeleton")),
        "{upright}"
    );
    assert_eq!(doc["errors"], serde_json::json!([]));
    // The text listing names the plugins and their settings.
    let (text, _) = ok(dir.path(), &["species"]);
    assert!(text.contains("fitness plugin reference-motion"), "{text}");
    assert!(text.contains("setting reference-motion.file"), "{text}");

    // A weight for a plugin function that does not apply says why.
    let err = fails(
        dir.path(),
        &["evolve", "--species", "tree", "--weight", "upright=1"],
    );
    assert!(
        err.contains("fitness plugin `upright`") && err.contains("no skeleton"),
        "{err}"
    );
    // Each shipped plugin passes the checker on the species it applies to.
    for package in SHIPPED_FITNESS {
        let lib = dir
            .path()
            .join(cet_e2e::library_file_name(&package.replace('-', "_")));
        let (out, _) = ok(dir.path(), &["check-plugin", arg(&lib)]);
        assert!(out.contains("ok: checked on"), "{package}: {out}");
    }
}

#[test]
fn stay_in_frame_keeps_evolved_walkers_in_view() {
    let dir = plugin_folder(&["species-figure3d-morph", "fitness-stay-in-frame"]);
    let p = dir.path();
    for seed in ["1", "2"] {
        let mut share = Vec::new();
        for weight in ["0", "20"] {
            let out = p.join(format!("{seed}-{weight}.toml"));
            let w = format!("stay-in-frame={weight}");
            ok(
                p,
                &[
                    "evolve",
                    "--species",
                    "figure3d-morph",
                    "--population",
                    "60",
                    "--generations",
                    "20",
                    "--seed",
                    seed,
                    "--weight",
                    &w,
                    "--out",
                    arg(&out),
                ],
            );
            // The file records the weights, the plugin's named.
            let text = std::fs::read_to_string(&out).expect("the saved population");
            assert!(
                text.contains(&format!(
                    "term = \"stay-in-frame\"\nweight = {weight}.0\nplugin = \"stay-in-frame\"\nplugin_version = \"1.0.0\""
                )),
                "{text}"
            );
            // Both final populations measured alike: the share of time
            // their heads spend outside the ground the camera frames.
            let log = p.join(format!("{seed}-{weight}.csv"));
            ok(
                p,
                &[
                    "evolve",
                    "--species",
                    "figure3d-morph",
                    "--init",
                    arg(&out),
                    "--generations",
                    "0",
                    "--seed",
                    seed,
                    "--weight",
                    "stay-in-frame=1",
                    "--log",
                    arg(&log),
                ],
            );
            share.push(last(&log, "mean_stay-in-frame"));
        }
        // Travel alone takes the walkers out of the frame; the penalty
        // keeps them in it.
        assert!(share[0] > 0.1, "seed {seed}: {share:?}");
        assert!(share[1] < 0.5 * share[0], "seed {seed}: {share:?}");
    }
}

#[test]
fn reference_motion_reads_its_file_from_a_setting() {
    let dir = plugin_folder(&["species-figure3d-morph", "fitness-reference-motion"]);
    let p = dir.path();
    let file = p.join("bob.toml");
    std::fs::write(
        &file,
        "points = [[0.0, 1.0, 0.0], [0.0, 1.3, 0.5], [0.0, 1.0, 1.0]]\n",
    )
    .expect("write the reference");
    let log = p.join("ref.csv");
    let setting = format!("reference-motion.file={}", file.display());
    let evolve = [
        "evolve",
        "--species",
        "figure3d-morph",
        "--population",
        "12",
        "--generations",
        "2",
        "--weight",
        "reference-motion=1",
        "--log",
        arg(&log),
    ];
    let mut with = vec!["--fitness-setting", &setting];
    with.extend(evolve);
    ok(p, &with);
    assert!(last(&log, "mean_reference-motion") > 0.0);
    // A missing file is named; an unknown setting or plugin is refused.
    let missing = "reference-motion.file=/no/such/bob.toml".to_owned();
    let mut bad = vec!["--fitness-setting", &missing];
    bad.extend(evolve);
    let (_, err) = ok(p, &bad);
    assert!(
        err.contains("/no/such/bob.toml") && err.contains("faulted"),
        "{err}"
    );
    let err = fails(
        p,
        &["--fitness-setting", "reference-motion.speed=2", "species"],
    );
    assert!(
        err.contains("no setting `speed`") && err.contains("file"),
        "{err}"
    );
    let err = fails(p, &["--fitness-setting", "nobody.file=x", "species"]);
    assert!(err.contains("no fitness plugin `nobody`"), "{err}");
}

#[test]
fn bad_fitness_plugins_give_clear_errors_and_leave_species_untouched() {
    let dir = plugin_folder(&["species-figure3d-morph", "fitness-stay-in-frame"]);
    let p = dir.path();
    let evolve = |dir: &Path, weight: &str| {
        run(
            dir,
            &[
                "evolve",
                "--species",
                "figure3d-morph",
                "--population",
                "8",
                "--generations",
                "1",
                "--weight",
                weight,
            ],
        )
    };
    for (name, fault, expected) in [
        (
            "fit-panic",
            "panic-observe",
            "observe went wrong on purpose",
        ),
        ("fit-nan", "nan-finish", "returned NaN for `head-height`"),
        ("fit-begin", "error-begin", "refuses to measure anything"),
        ("fit-segv", "segv-observe", "SIGSEGV"),
    ] {
        let lib = build_faulty_fitness(name, fault);
        std::fs::copy(&lib, p.join(lib.file_name().expect("a name"))).expect("copy");
        // Listed, attached, and harmless while nobody weights it.
        let out = evolve(p, "travel=1");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{fault}: {stderr}");
        assert!(!stderr.contains("faulted"), "{fault}: {stderr}");
        // Weighted, every individual's fault names the plugin and what
        // went wrong; the run itself goes on.
        let out = evolve(p, "head-height=1");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("faulted") && stderr.contains(expected),
            "{fault}: {stderr}"
        );
        if fault != "segv-observe" {
            assert!(
                stderr.contains(&format!("faulty-{fault}")),
                "{fault}: {stderr}"
            );
        }
        // The checker refuses it.
        let err = fails(p, &["check-plugin", arg(&lib)]);
        assert!(
            err.contains(expected) || err.contains("faulted"),
            "{fault}: {err}"
        );
        std::fs::remove_file(p.join(lib.file_name().expect("a name"))).expect("remove");
    }

    // Needing something no species has: loaded, applied to none, and said.
    let lib = build_faulty_fitness("fit-need", "unknown-need");
    std::fs::copy(&lib, p.join(lib.file_name().expect("a name"))).expect("copy");
    let (text, _) = ok(p, &["species"]);
    assert!(
        text.contains("fitness plugin faulty-unknown-need") && text.contains("no loaded species"),
        "{text}"
    );
    let err = fails(p, &["check-plugin", arg(&lib)]);
    assert!(err.contains("applies to none"), "{err}");
    std::fs::remove_file(p.join(lib.file_name().expect("a name"))).expect("remove");

    // A function id another plugin declares: a load error naming both
    // files, and the species loads as before.
    let lib = build_faulty_fitness("fit-clash", "clash");
    std::fs::copy(&lib, p.join(lib.file_name().expect("a name"))).expect("copy");
    let (json, _) = ok(p, &["species", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    let error = format!(
        "{} {}",
        doc["errors"][0]["path"], doc["errors"][0]["reason"]
    );
    assert!(
        error.contains("stay-in-frame")
            && error.contains("libfaulty_fit_clash")
            && error.contains("libfitness_stay_in_frame"),
        "{doc}"
    );
    assert_eq!(doc["species"][0]["id"], "figure3d-morph");
    assert_eq!(doc["fitness_plugins"].as_array().map(Vec::len), Some(1));
}
