//! The process boundary holds in the code's shape: the parent's side
//! (`src/parent/`) and the child's side (`src/child/`) never import each
//! other; they meet only in `protocol`. (Cargo holds the crate's own layer:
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
