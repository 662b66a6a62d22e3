//! What `cet evolve` and `cet explore` share: the run's flags, their
//! parsing (`--weight`, `--freeze-gene`, the clock and the mutation rate),
//! and the engine a headless run evaluates with.

use std::sync::Arc;

use clap::Args;
use phenotype_api::Manifest;

use crate::{
    engine::{Engine, Settings},
    explore::novelty,
    genotype::Population,
    plugin::{Catalog, Origin, Sandbox, Species},
    seed::{self, Stream},
};

/// The options `cet evolve` and `cet explore` share: how each evaluation
/// runs and is scored, and the run's seed.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Seconds of simulated time per evaluation [default: the species'].
    #[arg(long)]
    pub duration: Option<f32>,
    /// Per-gene mutation probability [default: 1 / the number of genes, at
    /// most 0.1: one changed gene per offspring].
    #[arg(long)]
    pub mutation_rate: Option<f32>,
    /// Weight of a fitness function, as ID=W (repeatable); others keep their
    /// default weights.
    #[arg(long = "weight", value_name = "FITNESS_ID=W")]
    pub weights: Vec<String>,
    /// The run's seed: the same seed and options give the same result.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Evaluation threads [default: one per core]; the result does not depend
    /// on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Seconds one evaluation may run without finishing before the plugin's
    /// process is stopped as hung and the individual faulted [default: 5 +
    /// twice the evaluation duration].
    #[arg(long, value_name = "SECONDS")]
    pub deadline: Option<f32>,
}

/// `--freeze-gene ID=VALUE` flags as (gene index, stored value) pairs, VALUE
/// read in the gene's declared units.
pub(super) fn parse_frozen(
    manifest: &Manifest,
    given: &[String],
) -> Result<Vec<(usize, f32)>, String> {
    given
        .iter()
        .map(|arg| {
            let (id, value) = arg
                .split_once('=')
                .ok_or_else(|| format!("--freeze-gene {arg}: expected GENE_ID=VALUE"))?;
            let gene = manifest.gene_index(id).ok_or_else(|| {
                let ids: Vec<&str> = manifest.genes.iter().map(|g| g.id.as_str()).collect();
                format!(
                    "--freeze-gene {arg}: `{}` has no gene `{id}`; its genes are: {}",
                    manifest.id,
                    ids.join(", ")
                )
            })?;
            let info = &manifest.genes[gene];
            let stored = info
                .parse(value)
                .map_err(|e| format!("--freeze-gene {arg}: {e}"))?;
            Ok((gene, stored))
        })
        .collect()
}

/// `--weight ID=W` flags applied to `settings`: the species' own fitness
/// functions by id, and `novelty` for species with behaviour descriptors.
pub(super) fn parse_weights(
    catalog: &Catalog,
    species: &Species,
    given: &[String],
    settings: &mut Settings,
) -> Result<(), String> {
    let m = species.manifest();
    let mut weights: Vec<f32> = m.fitness.iter().map(|f| f.default_weight).collect();
    let novel = !m.descriptors.is_empty() && m.fitness_index(novelty::ID).is_none();
    let known = || {
        let mut ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        if novel {
            ids.push(novelty::ID);
        }
        ids.join(", ")
    };
    for w in given {
        let (id, value) = w
            .split_once('=')
            .ok_or_else(|| format!("--weight `{w}` is not of the form FITNESS_ID=W"))?;
        let slot = if novel && id.trim() == novelty::ID {
            None
        } else {
            Some(m.fitness_index(id.trim()).ok_or_else(|| {
                // A fitness plugin's function that does not apply here.
                let plugin = catalog.fitness_plugins().iter().find(|p| {
                    p.manifest()
                        .functions
                        .iter()
                        .any(|f| f.id.as_str() == id.trim())
                });
                if let Some(p) = plugin {
                    let why = catalog
                        .unapplied()
                        .iter()
                        .find(|(pid, sid, _)| pid == p.id() && sid == species.id())
                        .map(|(_, _, why)| why.clone())
                        .unwrap_or_else(|| "a term of the same id is the species' own".into());
                    return format!(
                        "--weight: `{id}` comes from fitness plugin `{}` ({}), which does not \
                         apply to species `{}`: {why}",
                        p.id(),
                        p.origin().display(),
                        m.id
                    );
                }
                format!(
                    "--weight: species `{}` has no fitness function `{id}` (it has: {})",
                    m.id,
                    known()
                )
            })?)
        };
        let v: f32 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f32| (0.0..=MAX_WEIGHT).contains(v))
            .ok_or_else(|| {
                format!("--weight `{w}`: the weight must be a number from 0 to {MAX_WEIGHT}")
            })?;
        match slot {
            Some(i) => weights[i] = v,
            None => settings.novelty_weight = v,
        }
    }
    settings.weights = weights;
    Ok(())
}

/// The largest weight `--weight` accepts: far beyond any useful mix (the
/// window's sliders stop at 5), and small enough that weighted scores of
/// sensible terms stay finite.
pub const MAX_WEIGHT: f32 = 1000.0;

/// The random population `cet evolve --seed` starts from.
pub(super) fn initial_population(manifest: &Manifest, size: usize, run_seed: u64) -> Population {
    Population::random(manifest, size, &mut seed::rng(run_seed, Stream::Init, 0))
}

/// The engine of a headless run: `threads` evaluation threads and, with
/// isolation on, the species' plugin in its own process, each evaluation
/// allowed `--deadline` seconds (default 5 + twice the clock) without news.
pub(super) fn engine_for(species: &Species, run: &RunArgs) -> Result<Engine, String> {
    let (threads, deadline) = (run.threads, run.deadline);
    if threads == Some(0) {
        return Err("--threads must be at least 1".into());
    }
    let mut engine = Engine::new(run.seed, threads)?;
    // Without --deadline the species' own sandbox serves, whose deadline
    // follows the clock (5 s plus twice the evaluation).
    if let (Some(isolation), Origin::File(file), Some(deadline)) = (
        crate::plugin::parent::isolation(),
        species.origin(),
        deadline,
    ) {
        if !(deadline.is_finite() && deadline > 0.0) {
            return Err(format!(
                "--deadline {deadline} must be a positive number of seconds"
            ));
        }
        let sandbox = Sandbox::new(
            isolation,
            file,
            crate::plugin::Attachments::of(species),
            std::time::Duration::from_secs_f32(deadline),
        );
        engine = engine.with_sandbox(Arc::new(sandbox));
    }
    Ok(engine)
}

/// The duration and mutation rate flags shared by evolve and explore,
/// checked, applied to `settings`.
pub(super) fn apply_clock_and_rate(
    settings: &mut Settings,
    duration: Option<f32>,
    mutation_rate: Option<f32>,
) -> Result<(), String> {
    if let Some(rate) = mutation_rate {
        if !(0.0..=1.0).contains(&rate) {
            return Err(format!("--mutation-rate {rate} is outside [0, 1]"));
        }
        settings.mutation_rate = rate;
    }
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(format!(
                "--duration {d} must be a positive number of seconds"
            ));
        }
        settings.duration = d;
    }
    Ok(())
}
