//! Explore against the GA at the same budget: does MAP-Elites find a best
//! as good as the GA's, and how much of the behaviour space does it cover?
//!
//! ```sh
//! cargo run --release -p cet-e2e --bin explore-vs-ga -- [--species ID]... [--seeds 1-5]
//!     [--evaluations 6000] [--variant iso-line-dd:0.5,ga:0] [--weighting default,first]
//!     (a variant is OPERATOR:SHARE or OPERATOR:SHARE:BATCH)
//! ```
//!
//! For each species, weighting and seed it runs the real `cet explore`
//! (once per variant: an `--operator` and an `--exploit` share; `ga:0` is
//! plain MAP-Elites with the GA's operators, explore before 2026-12-21)
//! and `cet evolve` (population 100 for as many
//! generations as the budget allows: 6000 evaluations are 100 × 60, the
//! first generation included) with the same weights and seed, and prints
//! each run's best score (explore's archive best, the GA's best of any
//! generation), their ratio and the archive's filled cells; then per
//! species and weighting the median over seeds. Weightings: `default` (the
//! species' own weights) and `first` (its first fitness term alone at 1,
//! every other term pinned at 0: travel for the walkers, space filling for
//! the tree).

use std::{path::Path, process::Command};

use cet_e2e::read_log;

/// The species to compare by default: three with descriptors, two walkers
/// and a plant.
const SPECIES: [(&str, &str); 3] = [
    ("vertebrates", "species-vertebrates"),
    ("figure2d", "species-figure2d"),
    ("tree", "species-tree"),
];

struct Options {
    species: Vec<String>,
    seeds: Vec<u64>,
    evaluations: usize,
    /// (operator, exploit share, batch if not the default) per variant.
    variants: Vec<(String, String, Option<String>)>,
    weightings: Vec<String>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        species: Vec::new(),
        seeds: (1..=5).collect(),
        evaluations: 6000,
        variants: vec![
            ("iso-line-dd".into(), "0.5".into(), None),
            ("ga".into(), "0".into(), None),
        ],
        weightings: vec!["default".into(), "first".into()],
    };
    let list = |v: String| v.split(',').map(str::to_owned).collect::<Vec<_>>();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--species" => o.species.push(value()?),
            "--seeds" => o.seeds = cet_e2e::parse_seeds(&value()?)?,
            "--evaluations" => {
                o.evaluations = value()?
                    .parse()
                    .map_err(|e| format!("--evaluations: {e}"))?
            }
            "--variant" => {
                o.variants = list(value()?)
                    .into_iter()
                    .map(|v| match v.split(':').collect::<Vec<_>>()[..] {
                        [op, share] => Ok((op.to_owned(), share.to_owned(), None)),
                        [op, share, batch] => {
                            Ok((op.to_owned(), share.to_owned(), Some(batch.to_owned())))
                        }
                        _ => Err(format!("--variant `{v}`: expected OPERATOR:SHARE[:BATCH]")),
                    })
                    .collect::<Result<_, _>>()?
            }
            "--weighting" => o.weightings = list(value()?),
            other => return Err(format!("unknown option `{other}`")),
        }
    }
    if o.species.is_empty() {
        o.species = SPECIES.iter().map(|(id, _)| (*id).to_owned()).collect();
    }
    if o.evaluations < 200 {
        return Err("--evaluations: at least 200 (two generations of 100)".into());
    }
    Ok(o)
}

/// The species' fitness term ids, from `cet species --json`.
fn terms(cet: &Path, plugins: &Path, species: &str) -> Result<Vec<String>, String> {
    let out = Command::new(cet)
        .arg("--plugins-only")
        .arg("--plugins")
        .arg(plugins)
        .args(["species", "--json"])
        .output()
        .map_err(|e| format!("cet species: {e}"))?;
    let doc: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("cet species --json: {e}"))?;
    doc["species"]
        .as_array()
        .and_then(|all| all.iter().find(|s| s["id"] == species))
        .and_then(|s| s["fitness"].as_array())
        .map(|f| {
            f.iter()
                .filter_map(|t| t.as_str().map(str::to_owned))
                .collect()
        })
        .ok_or_else(|| format!("species `{species}` is not loaded"))
}

/// Runs `cet` with `args`; its error output is the error.
fn run(cet: &Path, plugins: &Path, args: &[String]) -> Result<(), String> {
    let out = Command::new(cet)
        .arg("--plugins-only")
        .arg("--plugins")
        .arg(plugins)
        .args(args)
        .output()
        .map_err(|e| format!("cet: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}

/// Column `name` of a log's rows.
fn column(log: &Path, name: &str) -> Result<Vec<f64>, String> {
    let (header, rows) = read_log(log);
    let at = header
        .iter()
        .position(|h| h == name)
        .ok_or_else(|| format!("{}: no column `{name}`", log.display()))?;
    Ok(rows.iter().filter_map(|r| r.get(at).copied()).collect())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn main() -> Result<(), String> {
    let o = options()?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = Command::new(cargo);
    build
        .current_dir(cet_e2e::workspace_root())
        .args(["build", "--release", "-p", "cet"]);
    for (_, package) in SPECIES {
        build.args(["-p", package]);
    }
    if !build.status().map_err(|e| format!("cargo: {e}"))?.success() {
        return Err("building cet and the plugins failed".into());
    }
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let dir = exe
        .parent()
        .ok_or("the binary has no folder")?
        .to_path_buf();
    let cet = dir.join("cet");
    let scratch = tempfile::tempdir().map_err(|e| e.to_string())?;
    let generations = o.evaluations / 100 - 1;
    println!(
        "explore ({} evaluations) against the GA (population 100 x {generations} generations after the first), same weights and seed",
        o.evaluations
    );
    print!(
        "{:<12} {:<8} {:>4} {:>8}",
        "species", "weights", "seed", "GA best"
    );
    for (op, share, batch) in &o.variants {
        let batch = batch.as_ref().map(|b| format!(":{b}")).unwrap_or_default();
        print!(
            " {:>16} {:>6} {:>6}",
            format!("{op}:{share}{batch} best"),
            "ratio",
            "cells"
        );
    }
    println!();
    for species in &o.species {
        let ids = terms(&cet, &dir, species)?;
        for weighting in &o.weightings {
            let weights: Vec<String> = match weighting.as_str() {
                "default" => Vec::new(),
                "first" => ids
                    .iter()
                    .enumerate()
                    .flat_map(|(k, id)| {
                        [
                            "--weight".to_owned(),
                            format!("{id}={}", if k == 0 { 1 } else { 0 }),
                        ]
                    })
                    .collect(),
                other => return Err(format!("--weighting `{other}`: default or first")),
            };
            let mut ratios = vec![Vec::new(); o.variants.len()];
            let mut cells = vec![Vec::new(); o.variants.len()];
            for seed in &o.seeds {
                let common = |cmd: &str| -> Vec<String> {
                    let mut a = vec![cmd.to_owned(), "--species".into(), species.clone()];
                    a.extend(["--seed".into(), seed.to_string()]);
                    a.extend(weights.iter().cloned());
                    a
                };
                let ga_log = scratch.path().join("ga.csv");
                let mut args = common("evolve");
                args.extend(["--population".into(), "100".into()]);
                args.extend(["--generations".into(), generations.to_string()]);
                args.extend([
                    "--out".into(),
                    scratch.path().join("ga.toml").display().to_string(),
                ]);
                args.extend(["--log".into(), ga_log.display().to_string()]);
                run(&cet, &dir, &args)?;
                let ga_best = column(&ga_log, "best")?
                    .into_iter()
                    .fold(f64::NEG_INFINITY, f64::max);
                print!("{species:<12} {weighting:<8} {seed:>4} {ga_best:>8.3}");
                for (k, (op, share, batch)) in o.variants.iter().enumerate() {
                    let log = scratch.path().join("explore.csv");
                    let mut args = common("explore");
                    args.extend(["--evaluations".into(), o.evaluations.to_string()]);
                    args.extend(["--operator".into(), op.clone()]);
                    args.extend(["--exploit".into(), share.clone()]);
                    if let Some(b) = batch {
                        args.extend(["--batch".into(), b.clone()]);
                    }
                    args.extend([
                        "--out".into(),
                        scratch.path().join("ex.toml").display().to_string(),
                    ]);
                    args.extend(["--log".into(), log.display().to_string()]);
                    run(&cet, &dir, &args)?;
                    let best = column(&log, "best")?.last().copied().unwrap_or(f64::NAN);
                    let filled = column(&log, "filled")?.last().copied().unwrap_or(f64::NAN);
                    // Scores can be negative (penalties): the ratio reads as
                    // "how much of the GA's best", so it is taken on scores
                    // shifted by the GA's best when that is below zero.
                    let ratio = if ga_best > 0.0 {
                        best / ga_best
                    } else {
                        1.0 + (best - ga_best) / ga_best.abs().max(1e-9)
                    };
                    ratios[k].push(ratio);
                    cells[k].push(filled);
                    print!(" {best:>16.3} {ratio:>6.2} {filled:>6.0}");
                }
                println!();
            }
            print!("{species:<12} {weighting:<8} {:>4} {:>8}", "med", "");
            for k in 0..o.variants.len() {
                print!(
                    " {:>16} {:>6.2} {:>6.0}",
                    "",
                    median(ratios[k].clone()),
                    median(cells[k].clone())
                );
            }
            println!();
        }
    }
    Ok(())
}
