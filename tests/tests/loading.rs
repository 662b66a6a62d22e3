//! The real loader on the real plugin files.

use std::fs;

use cet::plugin::{Catalog, DrawLimits, LoadErrorKind, PluginPath};
use cet_e2e::{arg, artifacts, build_not_a_species, cet, cet_ok, copy_shipped_plugins};
use phenotype_api::DrawList;

#[test]
fn both_species_load_in_one_process_and_are_distinct() {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let catalog = Catalog::load(&PluginPath::only(&[dir.path().to_path_buf()]));
    assert!(catalog.errors().is_empty(), "{:?}", catalog.errors());
    let mut ids: Vec<&str> = catalog.species().iter().map(|s| s.id()).collect();
    ids.sort();
    assert_eq!(ids, ["albers", "tree"]);

    let tree = catalog.get("tree").unwrap();
    let albers = catalog.get("albers").unwrap();
    assert_eq!(tree.gene_count(), 8);
    assert_ne!(tree.manifest(), albers.manifest());
    // Each library builds its own kind of phenotype: a tree draws lines,
    // Albers' squares draw rectangles.
    let limits = DrawLimits::default();
    let mut a = DrawList::new();
    let mut b = DrawList::new();
    tree.build(&vec![0.5; tree.gene_count()], 1)
        .unwrap()
        .draw(&mut a, &limits)
        .unwrap();
    albers
        .build(&vec![0.5; albers.gene_count()], 1)
        .unwrap()
        .draw(&mut b, &limits)
        .unwrap();
    assert!(!a.is_empty() && !b.is_empty());
    assert_ne!(a.commands()[0].shape, b.commands()[0].shape);
}

#[test]
fn the_executable_folder_is_searched_with_no_set_up() {
    // `cet` lives beside the plugins it was built with (target/<profile>).
    let out = cet_ok(&["species", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let ids: Vec<&str> = doc["species"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["id"].as_str().unwrap())
        .collect();
    assert!(ids.contains(&"tree") && ids.contains(&"albers"), "{ids:?}");
    let tree = doc["species"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["id"] == "tree")
        .unwrap();
    // Each gene with its meaning: kind, range in real units, unit.
    let genes = tree["genes"].as_array().unwrap();
    assert_eq!(genes.len(), 8);
    let angle = genes.iter().find(|g| g["id"] == "angle1").unwrap();
    assert_eq!(angle["label"], "Angle 1");
    assert_eq!(
        (angle["min"].as_f64(), angle["max"].as_f64()),
        (Some(0.0), Some(135.0))
    );
    assert_eq!(angle["unit"], "°");
    assert!(!angle["doc"].as_str().unwrap().is_empty());
    let levels = genes.iter().find(|g| g["id"] == "levels").unwrap();
    assert_eq!(levels["kind"], "integer");
    // Written as the declared f32, not its f64 widening (0.8, not 0.80000001).
    let x = genes.iter().find(|g| g["id"] == "x").unwrap();
    assert_eq!(
        (x["kind"].as_str(), x["max"].as_f64()),
        (Some("continuous"), Some(0.8))
    );
    assert_eq!(tree["fitness"][0], "space-filling");
}

#[test]
fn garbage_non_species_and_missing_paths_give_clear_errors_and_the_rest_loads() {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let garbage = dir.path().join(cet_e2e::library_file_name("garbage"));
    fs::write(
        &garbage,
        b"this is not a shared library at all \x00\x01\x02",
    )
    .unwrap();
    let not_species = build_not_a_species(dir.path());
    let missing = dir.path().join("no-such-folder");

    let catalog = Catalog::load(&PluginPath::only(&[
        dir.path().to_path_buf(),
        missing.clone(),
    ]));
    assert_eq!(catalog.species().len(), 2, "{:?}", catalog.errors());
    let kind_of = |p: &std::path::Path| {
        catalog
            .errors()
            .iter()
            .find(|e| e.path == p)
            .map(|e| e.kind)
    };
    assert_eq!(kind_of(&garbage), Some(LoadErrorKind::NotALibrary));
    assert_eq!(kind_of(&not_species), Some(LoadErrorKind::NotASpecies));
    assert_eq!(kind_of(&missing), Some(LoadErrorKind::Unreadable));
    assert_eq!(catalog.errors().len(), 3);

    // The same through the command line: every error names its file.
    let out = cet(&[
        "--plugins-only",
        "--plugins",
        arg(dir.path()),
        "--plugins",
        arg(&missing),
        "species",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("tree") && text.contains("albers"), "{text}");
    for (path, words) in [
        (&garbage, "not a loadable shared library"),
        (&not_species, "without a cet species root module"),
        (&missing, "cannot read this plugin folder"),
    ] {
        let line = text
            .lines()
            .find(|l| l.contains(arg(path)))
            .unwrap_or_else(|| panic!("{text}"));
        assert!(line.contains(words), "{line}");
    }
}

#[test]
fn a_second_species_with_the_same_id_is_refused() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    copy_shipped_plugins(a.path());
    let copies = copy_shipped_plugins(b.path());
    let catalog = Catalog::load(&PluginPath::only(&[
        a.path().to_path_buf(),
        b.path().to_path_buf(),
    ]));
    assert_eq!(catalog.species().len(), 2);
    assert_eq!(catalog.errors().len(), 2);
    for e in catalog.errors() {
        assert_eq!(e.kind, LoadErrorKind::DuplicateId);
        assert!(copies.contains(&e.path));
        assert!(e.reason.contains("already loaded from"), "{}", e.reason);
    }
}

#[test]
fn no_species_at_all_exits_non_zero() {
    let empty = tempfile::tempdir().unwrap();
    let out = cet(&["--plugins-only", "--plugins", arg(empty.path()), "species"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("no species loaded"));
}

#[test]
fn check_plugin_passes_on_both_shipped_species() {
    for (_, stem) in cet_e2e::SHIPPED {
        let path = artifacts().plugin(stem);
        let out = cet_ok(&["check-plugin", arg(&path)]);
        assert!(
            out.contains("ok: 22 phenotypes built, run and checked"),
            "{out}"
        );
    }
}

#[test]
fn check_plugin_fails_clearly_on_a_non_species_file() {
    let dir = tempfile::tempdir().unwrap();
    let lib = build_not_a_species(dir.path());
    let out = cet(&["check-plugin", arg(&lib)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(arg(&lib)) && err.contains("not a cet species")
            || err.contains("without a cet species"),
        "{err}"
    );
}
