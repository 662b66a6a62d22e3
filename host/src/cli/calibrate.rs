//! `cet calibrate`: how a species' raw fitness terms and behaviour
//! descriptors spread over random genomes. A phenotype programmer sets a
//! term's scale and default weight, and a descriptor's range, from these
//! quantiles (a descriptor that sits at 0 for most genomes wastes most of
//! the explore map).

use std::process::ExitCode;

use clap::Args;

use super::{
    find_species,
    run_args::{apply_clock_and_rate, engine_for, initial_population, RunArgs},
};
use crate::{engine::Settings, plugin::Catalog};

/// The quantiles printed, in percent.
pub const QUANTILES: [u32; 7] = [0, 5, 25, 50, 75, 95, 100];

/// A value at each of [`QUANTILES`], or none without a measurement.
type Spread = Option<[f32; QUANTILES.len()]>;

/// The most genomes one calibration evaluates.
pub const MAX_SAMPLES: usize = 100_000;

/// Options of `cet calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// The species id (see `cet species`).
    #[arg(long)]
    pub species: String,
    /// Random genomes to evaluate.
    #[arg(long, default_value_t = 1000)]
    pub samples: usize,
    /// Seconds of simulated time per evaluation [default: the species'].
    #[arg(long)]
    pub duration: Option<f32>,
    /// The seed of the random genomes and of their phenotypes.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Evaluation threads [default: one per core]; the result does not
    /// depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The value at each of [`QUANTILES`] of `values` (empty: none).
pub fn quantiles(values: &mut [f32]) -> Spread {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f32::total_cmp);
    let last = values.len() - 1;
    Some(QUANTILES.map(|q| {
        let k = (f64::from(q) / 100.0 * last as f64).round() as usize;
        values[k.min(last)]
    }))
}

pub(super) fn calibrate(catalog: &Catalog, args: &CalibrateArgs) -> Result<ExitCode, String> {
    let species = find_species(catalog, &args.species)?;
    let manifest = species.manifest();
    if args.samples == 0 || args.samples > MAX_SAMPLES {
        return Err(format!(
            "--samples {} is outside 1 to {MAX_SAMPLES}",
            args.samples
        ));
    }
    let mut settings = Settings::for_species(manifest);
    settings.population_size = args.samples;
    settings.offspring = args.samples;
    apply_clock_and_rate(&mut settings, args.duration, None)?;
    // Every term is measured: fitness plugins run only when weighted.
    settings.weights = vec![1.0; manifest.fitness.len()];
    let run = RunArgs {
        duration: args.duration,
        mutation_rate: None,
        weights: Vec::new(),
        seed: args.seed,
        threads: args.threads,
        deadline: None,
    };
    let engine = engine_for(&species, &run)?;
    let mut population = initial_population(manifest, args.samples, args.seed);
    let evaluated = engine.evaluate(&species, &mut population, &settings);
    let measured: Vec<&Vec<f32>> = evaluated
        .outcomes
        .iter()
        .filter_map(|o| o.as_ref().ok().map(|(terms, _)| terms))
        .collect();
    let faults = evaluated.outcomes.len() - measured.len();
    let column = |k: usize, rows: &[&Vec<f32>]| {
        let mut v: Vec<f32> = rows.iter().filter_map(|r| r.get(k).copied()).collect();
        quantiles(&mut v)
    };
    let terms: Vec<(String, Spread)> = manifest
        .fitness
        .iter()
        .enumerate()
        .map(|(k, f)| (f.id.to_string(), column(k, &measured)))
        .collect();
    let described: Vec<&Vec<f32>> = evaluated
        .descriptors
        .iter()
        .filter(|d| !d.is_empty())
        .collect();
    let descriptors: Vec<(String, Spread)> = manifest
        .descriptors
        .iter()
        .enumerate()
        .map(|(k, d)| (d.id.to_string(), column(k, &described)))
        .collect();
    if args.json {
        let table = |rows: &[(String, Spread)]| {
            rows.iter()
                .map(|(id, q)| {
                    // Each value as its shortest f32 text, not its f64 widening.
                    let short = q.map(|q| q.map(|v| v.to_string().parse::<f64>().unwrap_or(0.0)));
                    (id.clone(), serde_json::json!(short.map(|q| q.to_vec())))
                })
                .collect::<serde_json::Map<_, _>>()
        };
        let doc = serde_json::json!({
            "species": species.id(),
            "version": manifest.version.as_str(),
            "samples": args.samples,
            "seconds": settings.duration,
            "seed": args.seed,
            "quantiles": QUANTILES,
            "faults": faults,
            "terms": table(&terms),
            "descriptors": table(&descriptors),
        });
        println!("{doc:#}");
    } else {
        println!(
            "{} {}: {} random genomes, {} s each, seed {}; {faults} faulted",
            species.id(),
            manifest.version,
            args.samples,
            settings.duration,
            args.seed
        );
        let header: Vec<String> = QUANTILES.iter().map(|q| format!("{q:>9}%")).collect();
        println!("{:<28}{}", "quantile", header.join(""));
        let print = |kind: &str, rows: &[(String, Spread)]| {
            for (id, q) in rows {
                let cells = match q {
                    Some(q) => q.iter().map(|v| format!("{v:>10.4}")).collect::<String>(),
                    None => "   (no evaluation without a fault)".to_owned(),
                };
                println!("{:<28}{cells}", format!("{kind} {id}"));
            }
        };
        print("term", &terms);
        print("descriptor", &descriptors);
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_order_statistics() {
        let mut v: Vec<f32> = (0..=100).rev().map(|x| x as f32).collect();
        assert_eq!(
            quantiles(&mut v),
            Some([0.0, 5.0, 25.0, 50.0, 75.0, 95.0, 100.0])
        );
        assert_eq!(quantiles(&mut [2.0]), Some([2.0; 7]));
        assert_eq!(quantiles(&mut []), None);
    }
}
