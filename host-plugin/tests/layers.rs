//! The process boundary holds in the code's shape: the parent's side
//! (`src/parent/`) and the child's side (`src/child/`) never import each
//! other; they meet only in `protocol`. The parent's side sits below the
//! checked species and the frame pump that drive it. (Cargo holds the crate's own layer:
//! it does not depend on `cet`, so it cannot import the engine, the session
//! or the interface.)

use std::{fs, path::Path};

fn sources(folder: &str) -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("src")
        .join(folder);
    let mut files: Vec<_> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .map(|p| {
            let text = fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p.display().to_string(), text)
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no sources in {}", dir.display());
    files
}

/// Lines of code (not comments) in `files` that name a path into `module`
/// (`parent::…`, however it is reached: `crate::`, `super::`, a `use` list).
fn naming(files: &[(String, String)], module: &str) -> Vec<String> {
    let path = format!("{module}::");
    let names = |l: &str| {
        l.match_indices(path.as_str()).any(|(i, _)| {
            !l[..i]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric() || c == '_')
        })
    };
    files
        .iter()
        .flat_map(|(file, text)| {
            text.lines()
                .enumerate()
                .filter(|(_, l)| !l.trim_start().starts_with("//"))
                .filter(|(_, l)| names(l))
                .map(move |(n, l)| format!("{file}:{}: {}", n + 1, l.trim()))
        })
        .collect()
}

#[test]
fn the_child_side_never_imports_the_parent_side() {
    let found = naming(&sources("child"), "parent");
    assert!(found.is_empty(), "{found:#?}");
}

#[test]
fn the_parent_side_never_imports_the_child_side() {
    let found = naming(&sources("parent"), "child");
    assert!(found.is_empty(), "{found:#?}");
}

#[test]
fn the_parent_side_never_reaches_up_to_the_checked_species() {
    let parent = sources("parent");
    let mut found = Vec::new();
    for module in ["species", "frames", "loader"] {
        found.extend(naming(&parent, module));
    }
    // Through the crate root's re-exports too.
    for name in ["Species", "Phenotype", "FramePump", "Catalog"] {
        found.extend(naming_type(&parent, name));
    }
    assert!(found.is_empty(), "{found:#?}");
}

/// Lines of code in `files` that use the type `name` from the crate root
/// (`crate::Species`, or `Species` inside a `use crate::{…}` list).
fn naming_type(files: &[(String, String)], name: &str) -> Vec<String> {
    files
        .iter()
        .flat_map(|(file, text)| {
            let mut in_crate_use = false;
            text.lines()
                .enumerate()
                .filter_map(|(n, l)| {
                    let code = l.trim_start();
                    if code.starts_with("//") {
                        return None;
                    }
                    if code.starts_with("use crate::{") {
                        in_crate_use = true;
                    }
                    let words = code
                        .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                        .collect::<Vec<_>>();
                    let hit = words
                        .iter()
                        .any(|w| *w == format!("crate::{name}") || (in_crate_use && *w == name));
                    if in_crate_use && code.contains("};") {
                        in_crate_use = false;
                    }
                    hit.then(|| format!("{file}:{}: {}", n + 1, code))
                })
                .collect::<Vec<_>>()
        })
        .collect()
}
