//! Genotype files against the real species manifests.

use std::fs;

use cet::{
    genotype::{Library, Population},
    plugin::{Catalog, PluginPath},
    seed::{self, Stream},
};
use cet_e2e::{arg, artifacts, cet};
use phenotype_api::Manifest;

fn tree() -> Manifest {
    let catalog = Catalog::load(&PluginPath::only(&[artifacts().plugin("species_tree")]));
    catalog.get("tree").expect("tree loads").manifest().clone()
}

fn sample(manifest: &Manifest) -> Population {
    let mut p = Population::random(manifest, 6, &mut seed::rng(5, Stream::Init, 0));
    p.individuals[1].parents = vec![0];
    p.individuals[2].parents = vec![0, 1];
    p.individuals[2].fitness = Some(0.625);
    p.individuals[3].fitness = Some(-1.5);
    p
}

#[test]
fn a_save_round_trips_exactly() {
    let m = tree();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("trees.toml");
    let p = sample(&m);
    p.save(&file).unwrap();
    let back = Population::load(&file, &m).unwrap();
    assert_eq!(back, p);
    let again = dir.path().join("again.toml");
    back.save(&again).unwrap();
    assert_eq!(fs::read(&file).unwrap(), fs::read(&again).unwrap());
    // Saving over a file replaces it whole and leaves no temporary file behind.
    let mut q = p.clone();
    q.individuals.truncate(2);
    q.save(&file).unwrap();
    assert_eq!(Population::load(&file, &m).unwrap(), q);
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

/// Every way a genotype file can be wrong, with a phrase its error must hold.
fn bad_files(good: &str) -> Vec<(&'static str, String, &'static str)> {
    let first_genes = good
        .lines()
        .find(|l| l.starts_with("genes = [0") || l.starts_with("genes = [1"))
        .expect("an individual's genes")
        .to_owned();
    let values = |v: &str| {
        let mut parts: Vec<&str> = first_genes["genes = [".len()..first_genes.len() - 1]
            .split(", ")
            .collect();
        parts[4] = v;
        format!("genes = [{}]", parts.join(", "))
    };
    vec![
        (
            "not toml",
            "this is [[not toml".into(),
            "not a valid genotype file",
        ),
        ("empty", String::new(), "missing field"),
        (
            "format",
            good.replace("format = 1", "format = 2"),
            "format version 2",
        ),
        (
            "species",
            good.replace("species = \"tree\"", "species = \"albers\""),
            "species `albers`, not `tree`",
        ),
        (
            "gene count",
            good.replace(", \"thickness\"]", "]"),
            "lists 7 genes, species `tree` has 8",
        ),
        (
            "unknown gene",
            good.replace("\"thickness\"]", "\"girth\"]"),
            "gene `girth`",
        ),
        (
            "duplicate gene",
            good.replace("\"thickness\"]", "\"x\"]"),
            "listed twice",
        ),
        (
            "above 1",
            good.replacen(&first_genes, &values("1.5"), 1),
            "gene `size` is 1.5",
        ),
        (
            "below 0",
            good.replacen(&first_genes, &values("-0.25"), 1),
            "gene `size` is -0.25",
        ),
        (
            "nan",
            good.replacen(&first_genes, &values("nan"), 1),
            "gene `size` is NaN",
        ),
        (
            "infinite",
            good.replacen(&first_genes, &values("inf"), 1),
            "gene `size` is inf",
        ),
        (
            "text value",
            good.replacen(&first_genes, &values("\"big\""), 1),
            "not a valid genotype file",
        ),
        (
            "short genome",
            good.replacen(&first_genes, "genes = [0.5]", 1),
            "1 gene values, expected 8",
        ),
        (
            "duplicate id",
            good.replacen("id = 1\n", "id = 0\n", 1),
            "id 0 is also used by individual 1",
        ),
        (
            "no individual",
            good.split("[[individual]]").next().unwrap().to_owned(),
            "holds no individual",
        ),
        (
            "unknown field",
            good.replacen("format = 1", "format = 1\ncolour = \"red\"", 1),
            "unknown field",
        ),
        (
            "three parents",
            good.replacen("parents = [0, 1]", "parents = [0, 1, 2]", 1),
            "3 parents",
        ),
        (
            "nan fitness",
            good.replacen("fitness = 0.625", "fitness = nan", 1),
            "fitness is NaN",
        ),
    ]
}

#[test]
fn every_kind_of_bad_file_gives_a_clear_error_and_changes_nothing() {
    let m = tree();
    let dir = tempfile::tempdir().unwrap();
    let good = sample(&m).to_toml();
    let mut library = Library::new(1);
    let before = library.population(&m, 12).clone();
    for (name, text, phrase) in bad_files(&good) {
        assert_ne!(text, good, "case `{name}` must change the file");
        let file = dir.path().join(format!("{}.toml", name.replace(' ', "-")));
        fs::write(&file, &text).unwrap();
        let err = library.load_file(&file, &m).unwrap_err();
        let shown = err.to_string();
        assert!(shown.starts_with(arg(&file)), "case `{name}`: {shown}");
        assert!(
            shown.contains(phrase),
            "case `{name}`: {shown:?} lacks {phrase:?}"
        );
        assert_eq!(
            library.get("tree"),
            Some(&before),
            "case `{name}` changed the population"
        );
        assert_eq!(
            fs::read_to_string(&file).unwrap(),
            text,
            "case `{name}` changed the file"
        );
    }
    for missing in [dir.path().join("absent.toml"), dir.path().to_path_buf()] {
        let err = library.load_file(&missing, &m).unwrap_err().to_string();
        assert!(err.contains("cannot read it"), "{err}");
        assert_eq!(library.get("tree"), Some(&before));
    }
}

#[test]
fn a_good_file_replaces_the_population() {
    let m = tree();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("good.toml");
    let p = sample(&m);
    p.save(&file).unwrap();
    let mut library = Library::new(1);
    library.population(&m, 12);
    library.load_file(&file, &m).unwrap();
    assert_eq!(library.get("tree"), Some(&p));
}

#[test]
fn evolve_refuses_a_bad_init_file_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    let good = sample(&tree()).to_toml();
    fs::write(&bad, good.replace("format = 1", "format = 7")).unwrap();
    let out = dir.path().join("out.toml");
    fs::write(&out, "precious").unwrap();
    let run = cet(&[
        "evolve",
        "--species",
        "tree",
        "--init",
        arg(&bad),
        "--out",
        arg(&out),
    ]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains(arg(&bad)) && err.contains("format version 7"),
        "{err}"
    );
    assert_eq!(fs::read_to_string(&out).unwrap(), "precious");
}
