//! `cet evolve`: evolve a species headless, with its CSV log.

use std::{path::PathBuf, process::ExitCode};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use super::{
    csv_log::CsvLog,
    find_species,
    run_args::{
        apply_clock_and_rate, engine_for, initial_population, parse_frozen, parse_weights, RunArgs,
    },
};
use crate::{
    engine::{Engine, Run, Settings},
    explore::novelty,
    genotype::{Population, MAX_POPULATION},
    plugin::Catalog,
};

/// Options of `cet evolve`.
#[derive(Debug, Args)]
pub struct EvolveArgs {
    /// The species id (see `cet species`).
    #[arg(long)]
    pub species: String,
    /// Individuals per generation [default: 24, or the --init file's size].
    #[arg(long)]
    pub population: Option<usize>,
    /// Offspring bred per generation, of which the fittest --population
    /// are kept, as the window breeds (its defaults: 12 of 100) [default:
    /// --population, each generation bred as it is].
    #[arg(long)]
    pub offspring: Option<usize>,
    /// Generations to breed after the initial one.
    #[arg(long, default_value_t = 20)]
    pub generations: u32,
    /// The options every evaluating run shares.
    #[command(flatten)]
    pub run: RunArgs,
    /// Start from this genotype file instead of a random population (its
    /// fittest, when it holds more than --population: e.g. an explore archive).
    #[arg(long, value_name = "FILE")]
    pub init: Option<PathBuf>,
    /// A gesture file (TOML: `points = [[x, y, seconds], ...]` in the
    /// species' view coordinates) handed to every phenotype, for species
    /// with a `gesture` fitness.
    #[arg(long, value_name = "FILE")]
    pub gesture: Option<PathBuf>,
    /// How the gesture is compared: `shape` (what the window draws with),
    /// `direction-speed` or `distance` [default: the file's, else
    /// direction-speed, as files from before `shape` meant].
    #[arg(long, value_name = "ALGORITHM", requires = "gesture")]
    pub gesture_algorithm: Option<String>,
    /// Hold a gene at a value for the whole run, as ID=VALUE (repeatable),
    /// VALUE in the gene's own units (`levels=3`, `angle1=45`, `shape=square`,
    /// see `cet species --json`): every individual gets it, before each
    /// evaluation.
    #[arg(long = "freeze-gene", value_name = "GENE_ID=VALUE")]
    pub freeze_genes: Vec<String>,
    /// Save the final population to this genotype file.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write a CSV log here: `generation,mean,best,mean_<fitness id>...`
    /// (then `mean_novelty` when novelty is weighted), then
    /// `best_<fitness id>...`: the best individual's own terms.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
}

pub(super) fn evolve(catalog: &Catalog, args: &EvolveArgs) -> Result<ExitCode, String> {
    let species = find_species(catalog, &args.species)?;
    let manifest = species.manifest();
    // Checked before anything is built: a huge --population must be an
    // error, not an allocation.
    if let Some(size) = args.population {
        if size == 0 || size > MAX_POPULATION {
            return Err(format!(
                "--population {size} is outside 1 to {MAX_POPULATION}"
            ));
        }
    }
    let population = match &args.init {
        Some(file) => Population::load(file, manifest).map_err(|e| e.to_string())?,
        None => initial_population(manifest, args.population.unwrap_or(24), args.run.seed),
    };
    let size = args.population.unwrap_or(population.len());
    let mut population = population;
    if population.len() > size {
        // A file larger than the run (an explore archive, a big population):
        // start from its fittest, in the file's order among equals.
        population.sort_fittest_first();
        population.individuals.truncate(size);
    }
    let mut settings = Settings::for_species(manifest);
    settings.population_size = size;
    settings.offspring = args.offspring.unwrap_or(size);
    if settings.offspring > crate::engine::MAX_OFFSPRING {
        return Err(format!(
            "--offspring {}: at most {} offspring per generation",
            settings.offspring,
            crate::engine::MAX_OFFSPRING
        ));
    }
    apply_clock_and_rate(&mut settings, args.run.duration, args.run.mutation_rate)?;
    parse_weights(catalog, &species, &args.run.weights, &mut settings)?;
    if let Some(file) = &args.gesture {
        let mut gesture = crate::gesture_file::load(file)?;
        if !species.has(phenotype_api::Capabilities::HEAD) {
            return Err(format!(
                "--gesture {}: species `{}` tracks no head, so there is nothing to follow a \
                 gesture",
                file.display(),
                species.id()
            ));
        }
        if let Some(name) = &args.gesture_algorithm {
            gesture.algorithm = crate::gesture_file::parse_algorithm(name)?;
        }
        settings.gesture = Some(gesture);
    }
    let frozen = parse_frozen(manifest, &args.freeze_genes)?;
    let mut log = match &args.log {
        Some(path) => Some(CsvLog::create(
            path,
            manifest,
            settings.novelty_weight > 0.0,
        )?),
        None => None,
    };
    Engine::check_settings(&species, &settings)?;
    let engine = engine_for(&species, &args.run)?;

    let mut run = Run::new(
        engine,
        species.clone(),
        settings,
        population,
        novelty::Novelty::new(),
    );
    run.frozen = frozen;
    let bar = ProgressBar::new(args.generations as u64 + 1);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} generations  {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut first = None;
    let mut last = None;
    for g in 0..=args.generations {
        let scored = run.evaluate();
        let stats = &scored.stats;
        if let Some(log) = &mut log {
            log.row(stats, scored.mean_novelty)?;
        }
        bar.set_message(format!("mean {:.4}  best {:.4}", stats.mean, stats.best));
        bar.inc(1);
        if stats.faults > 0 {
            let first_fault = scored.evaluated.first_fault_note();
            bar.suspend(|| {
                eprintln!(
                    "warning: generation {}: {} of {} evaluations faulted{first_fault}",
                    stats.generation,
                    stats.faults,
                    scored.evaluated.outcomes.len()
                );
            });
        }
        if stats.mean.is_finite() {
            first.get_or_insert(stats.mean);
            last = Some(stats.mean);
        }
        if g < args.generations {
            run.breed(&scored, &[]);
            run.select();
        }
    }
    bar.finish_and_clear();
    if let Some(log) = log {
        log.finish()?;
    }
    if let Some(out) = &args.out {
        let population = &mut run.population;
        population.weights = crate::genotype::term_weights(&species, &run.settings.weights);
        population.save(out).map_err(|e| e.to_string())?;
    }
    match (first, last) {
        (Some(first), Some(last)) => eprintln!(
            "{}: {} generations of {}: mean fitness {first:.4} -> {last:.4}",
            species.id(),
            args.generations,
            size,
        ),
        _ => eprintln!(
            "{}: {} generations of {}: no individual evaluated without a fault",
            species.id(),
            args.generations,
            size,
        ),
    }
    Ok(ExitCode::SUCCESS)
}
