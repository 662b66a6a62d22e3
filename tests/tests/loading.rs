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

/// `cet species` with the probe cache at `cache`, as text (stdout then
/// stderr).
fn species_with_cache(dir: &std::path::Path, cache: &std::path::Path) -> String {
    let out = std::process::Command::new(&artifacts().cet)
        .args(["--plugins-only", "--plugins", arg(dir), "species"])
        .env("CET_PROBE_CACHE", cache)
        .output()
        .expect("cet runs");
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Puts `file`'s modification time back to `when`.
fn set_modified(file: &std::path::Path, when: std::time::SystemTime) {
    let f = fs::OpenOptions::new().write(true).open(file).unwrap();
    f.set_modified(when).unwrap();
}

#[test]
fn an_unchanged_plugin_is_not_probed_again_and_a_changed_one_is() {
    let dir = tempfile::tempdir().unwrap();
    let files = copy_shipped_plugins(dir.path());
    let cache = dir.path().join("cache").join("probes.bin");
    let lists_tree = |text: &str| text.lines().any(|l| l.starts_with("tree "));
    let first = species_with_cache(dir.path(), &cache);
    assert!(lists_tree(&first) && first.contains("albers"), "{first}");
    assert!(
        cache.is_file(),
        "the probes were kept in {}",
        cache.display()
    );

    // The tree's file replaced by garbage of the same length, its
    // modification time put back: to the cache it is the file it probed,
    // so no process loads it to list it (a probe would refuse it).
    let tree = files
        .iter()
        .find(|f| {
            f.file_name()
                .is_some_and(|n| n.to_string_lossy().contains("tree"))
        })
        .expect("the tree plugin");
    let original = fs::read(tree).unwrap();
    let modified = fs::metadata(tree).unwrap().modified().unwrap();
    let garbage = vec![0x5au8; original.len()];
    fs::write(tree, &garbage).unwrap();
    set_modified(tree, modified);
    assert_eq!(
        species_with_cache(dir.path(), &cache),
        first,
        "listed from the cache"
    );
    // Without the cache every file is probed.
    let off = species_with_cache(dir.path(), std::path::Path::new("off"));
    assert!(!lists_tree(&off), "{off}");
    assert!(
        off.contains(&format!(
            "error: {}: not a loadable shared library",
            arg(tree)
        )),
        "{off}"
    );

    // A new modification time is a new file: probed, and refused.
    set_modified(tree, modified + std::time::Duration::from_secs(1));
    let probed = species_with_cache(dir.path(), &cache);
    assert!(
        !lists_tree(&probed) && probed.contains("albers"),
        "{probed}"
    );
    assert!(
        probed.contains(&format!("error: {}", arg(tree))),
        "the broken file is named: {probed}"
    );
    // Errors are not kept: fixed, it loads at once.
    fs::write(tree, &original).unwrap();
    assert!(lists_tree(&species_with_cache(dir.path(), &cache)));

    // A garbled cache is ignored and replaced.
    fs::write(&cache, b"not a cache").unwrap();
    let again = species_with_cache(dir.path(), &cache);
    assert_eq!(again, first);
    assert_ne!(fs::read(&cache).unwrap(), b"not a cache");
}
