//! `cet explore`: MAP-Elites over the species' behaviour descriptors.

use std::{
    fs,
    io::{self, Write},
    path::PathBuf,
    process::ExitCode,
};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use super::{
    find_species,
    run_args::{apply_clock_and_rate, engine_for, parse_weights, RunArgs},
};
use crate::{
    engine::{Engine, Settings},
    genotype::Population,
    plugin::Catalog,
};

/// Options of `cet explore`.
#[derive(Debug, Args)]
pub struct ExploreArgs {
    /// The species id (see `cet species --json` for its descriptors).
    #[arg(long)]
    pub species: String,
    /// Evaluations in all.
    #[arg(long, default_value_t = 6000)]
    pub evaluations: usize,
    /// About how many cells the archive's grid has (the same number along
    /// each descriptor's axis, at least two).
    #[arg(long, default_value_t = 1296)]
    pub cells: usize,
    /// Candidates bred and evaluated together (in parallel).
    #[arg(long, default_value_t = 100)]
    pub batch: usize,
    /// How candidates are bred from the archive: `iso-line-dd` (a small
    /// random step plus a step along the line to another elite) or `ga`
    /// (the GA's crossover and mutation, the operator before 2026-12).
    #[arg(long, default_value = "iso-line-dd", value_name = "OPERATOR")]
    pub operator: String,
    /// The share of each batch bred as the GA breeds, from its last
    /// generation and the archive's best; the rest spreads by the operator
    /// (0: plain MAP-Elites). `FROM..TO` (e.g. `0.9..0.3`): a straight
    /// line from one share at the first evaluation towards the other as
    /// the budget runs out. `auto`: start at the default and move it, batch by batch,
    /// towards the part whose candidates the archive takes more often.
    #[arg(long, default_value = "0.5", value_name = "SHARE|FROM..TO|auto")]
    pub exploit: String,
    /// The options every evaluating run shares.
    #[command(flatten)]
    pub run: RunArgs,
    /// Start from this genotype file (or archive): its individuals are the
    /// first batch.
    #[arg(long, value_name = "FILE")]
    pub init: Option<PathBuf>,
    /// Where to save the archive: a genotype file of the elites, best first,
    /// each with its behaviour descriptor (`--init` of evolve, explore and
    /// export read it).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Write a CSV log here: `evaluations,filled,coverage,qd_score,best`,
    /// one row per batch.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
}

pub(super) fn explore(catalog: &Catalog, args: &ExploreArgs) -> Result<ExitCode, String> {
    use crate::explore::{explore, to_population, Budget};
    let species = find_species(catalog, &args.species)?;
    let manifest = species.manifest();
    if manifest.descriptors.is_empty() {
        return Err(format!(
            "species `{}` declares no behaviour descriptors, so it cannot be explored",
            species.id()
        ));
    }
    if args.evaluations == 0 || args.batch == 0 || args.cells == 0 {
        return Err("--evaluations, --batch and --cells must be at least 1".into());
    }
    let mut settings = Settings::for_species(manifest);
    apply_clock_and_rate(&mut settings, args.run.duration, args.run.mutation_rate)?;
    parse_weights(catalog, &species, &args.run.weights, &mut settings)?;
    if settings.novelty_weight > 0.0 {
        return Err(
            "--weight novelty: explore already seeks new behaviour; weight it in evolve".into(),
        );
    }
    let init = match &args.init {
        Some(file) => Some(Population::load(file, manifest).map_err(|e| e.to_string())?),
        None => None,
    };
    let mut log = match &args.log {
        Some(path) => {
            let f = fs::File::create(path)
                .map_err(|e| format!("{}: cannot create the log: {e}", path.display()))?;
            let mut w = io::BufWriter::new(f);
            writeln!(w, "evaluations,filled,coverage,qd_score,best")
                .map_err(|e| format!("{}: {e}", path.display()))?;
            Some((path.clone(), w))
        }
        None => None,
    };
    Engine::check_settings(&species, &settings)?;
    let engine = engine_for(&species, &args.run)?;
    let bar = ProgressBar::new(args.evaluations as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} evaluations  {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut log_error = None;
    let operator =
        crate::explore::Operator::parse(&args.operator).map_err(|e| format!("--operator: {e}"))?;
    let budget = Budget {
        evaluations: args.evaluations,
        cells: args.cells,
        batch: args.batch,
        operator,
        exploit: crate::explore::Share::parse(&args.exploit)
            .map_err(|e| format!("--exploit {e}"))?,
    };
    let outcome = explore(&engine, &species, &settings, budget, init, |p, _| {
        bar.set_position(p.evaluations as u64);
        bar.set_message(format!(
            "{} cells ({:.1}%), QD {:.2}, best {:.4}",
            p.filled,
            100.0 * p.coverage,
            p.qd_score,
            p.best
        ));
        if p.faults > 0 {
            bar.suspend(|| eprintln!("warning: {} evaluations faulted", p.faults));
        }
        if let Some((path, w)) = &mut log {
            if let Err(e) = writeln!(
                w,
                "{},{},{},{},{}",
                p.evaluations, p.filled, p.coverage, p.qd_score, p.best
            ) {
                log_error.get_or_insert(format!("{}: {e}", path.display()));
            }
        }
        true
    })?;
    bar.finish_and_clear();
    if let Some(e) = log_error {
        return Err(e);
    }
    if let Some((path, mut w)) = log {
        w.flush().map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let (mut population, descriptors) = to_population(&species, &outcome);
    population.weights = crate::genotype::term_weights(&species, &settings.weights);
    let info = crate::genotype::ArchiveInfo {
        descriptors: manifest
            .descriptors
            .iter()
            .map(|d| d.id.to_string())
            .collect(),
        cells_per_axis: outcome.archive.grid().per_axis as u32,
        evaluations: outcome.evaluations as u64,
    };
    let text = population.to_archive_toml(info, &descriptors);
    crate::genotype::write_atomically(&args.out, text.as_bytes())
        .map_err(|e| format!("{}: cannot write the archive: {e}", args.out.display()))?;
    let grid = outcome.archive.grid();
    eprintln!(
        "{}: {} evaluations filled {} of {} cells ({:.1}%), QD-score {:.3}, best {:.4}; \
         archive in {}",
        species.id(),
        outcome.evaluations,
        outcome.archive.filled(),
        grid.len(),
        100.0 * outcome.archive.coverage(),
        outcome.archive.qd_score(outcome.floor),
        outcome.archive.best().map_or(f32::NAN, |e| e.score),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
