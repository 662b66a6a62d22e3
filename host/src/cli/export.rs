//! `cet export`: one individual of a genotype file as an animation,
//! picture or skeletal motion file.

use std::{path::PathBuf, process::ExitCode};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use super::{find_species, run_args::initial_population};
use crate::{
    genotype::{Population, MAX_POPULATION},
    plugin::Catalog,
};

/// The options of an export that say what to write: the clip, the
/// picture and the file (shared by `cet export` and `cet library export`).
#[derive(Debug, Clone, Args)]
pub struct OutputOptions {
    /// Seconds of animation (stills show the moment this many seconds in).
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f32,
    /// Frames per second.
    #[arg(long, default_value_t = 25.0)]
    pub fps: f32,
    /// Picture size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "480x360", value_name = "WxH")]
    pub size: String,
    /// gif, apng, png, svg, bvh or gltf [default: from --out's extension;
    /// .png is a still, .glb and .gltf are glTF].
    #[arg(long)]
    pub format: Option<String>,
    /// Paint on the window's light theme instead of its dark one.
    #[arg(long)]
    pub light: bool,
    /// The file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// Options of `cet export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The species id (see `cet species`).
    #[arg(long)]
    pub species: String,
    /// Take the individual from this genotype file (else from the random
    /// population of --seed, exactly as `cet evolve --seed` starts).
    #[arg(long, value_name = "FILE")]
    pub init: Option<PathBuf>,
    /// The run's seed: it picks the random population (without --init) and
    /// the phenotype's own seed, as in `cet evolve`.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Which individual: its place counting from 0, or `best`, the fittest
    /// the --init file records.
    #[arg(long, default_value = "0", value_name = "N|best")]
    pub individual: String,
    /// What to write, and how.
    #[command(flatten)]
    pub output: OutputOptions,
    /// A gesture file to hand the phenotype (as `cet evolve --gesture`).
    #[arg(long, value_name = "FILE")]
    pub gesture: Option<PathBuf>,
}

pub(super) fn export(catalog: &Catalog, args: &ExportArgs) -> Result<ExitCode, String> {
    use crate::export::{Format, Options, Phase, Timing};
    let species = find_species(catalog, &args.species)?;
    let manifest = species.manifest();
    let format = match &args.output.format {
        Some(name) => name
            .parse::<Format>()
            .map_err(|e| format!("--format: {e}"))?,
        None => {
            let ext = args
                .output
                .out
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("")
                .to_ascii_lowercase();
            match ext.as_str() {
                "glb" | "gltf" => Format::Gltf,
                other => other.parse::<Format>().map_err(|_| {
                    format!(
                        "--out {}: cannot tell the format from the extension; give --format \
                         (gif, apng, png, svg, bvh or gltf)",
                        args.output.out.display()
                    )
                })?,
            }
        }
    };
    let size = parse_size(&args.output.size)?;
    let (population, index) =
        select_individual(manifest, args.init.as_deref(), &args.individual, args.seed)?;
    let generation = population.generation;
    let individual = &population.individuals[index];
    let gesture = match &args.gesture {
        Some(file) => Some(crate::gesture_file::load(file)?),
        None => None,
    };
    let options = Options {
        format,
        timing: Timing {
            seconds: args.output.seconds,
            fps: args.output.fps,
        },
        size,
        camera: None,
        dark: !args.output.light,
    };
    options.check(&species)?;
    // The seed it was evaluated with, if the file says; else its place's.
    let seed = individual
        .seed
        .unwrap_or_else(|| crate::engine::phenotype_seed(args.seed, generation, index));
    let bar = ProgressBar::new(options.timing.frames() as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg:10} {bar:30} {pos}/{len} frames")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let started = std::time::Instant::now();
    let summary = crate::export::export(
        &species,
        &individual.genes,
        seed,
        gesture.as_ref(),
        &options,
        &args.output.out,
        |phase, done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            bar.set_message(match phase {
                Phase::Recording => "recording",
                Phase::Encoding => "encoding",
            });
        },
    )?;
    bar.finish_and_clear();
    eprintln!(
        "{}: {} frame{} of {} individual {} as {}, {} bytes in {:.2} s",
        args.output.out.display(),
        summary.frames,
        if summary.frames == 1 { "" } else { "s" },
        species.id(),
        index,
        format,
        summary.bytes,
        started.elapsed().as_secs_f32()
    );
    Ok(ExitCode::SUCCESS)
}

/// `WIDTHxHEIGHT` in pixels.
pub(super) fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("--size `{text}`: expected WIDTHxHEIGHT in pixels, e.g. 480x360");
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    Ok((w, h))
}

/// The individual `which` (`N` or `best`) of the genotype file `init`, or
/// of the random population of `seed` without one: the population and its
/// place in it.
pub(super) fn select_individual(
    manifest: &phenotype_api::Manifest,
    init: Option<&std::path::Path>,
    which: &str,
    seed: u64,
) -> Result<(Population, usize), String> {
    let best = which.trim().eq_ignore_ascii_case("best");
    let wanted: usize = if best {
        0
    } else {
        which.trim().parse().map_err(|_| {
            format!(
                "--individual `{}`: expected a number from 0 or `best`",
                which
            )
        })?
    };
    if best && init.is_none() {
        return Err(
            "--individual best needs --init FILE: a random population has no fitness yet".into(),
        );
    }
    let population = match init {
        Some(file) => Population::load(file, manifest).map_err(|e| e.to_string())?,
        None => initial_population(manifest, wanted.saturating_add(1).min(MAX_POPULATION), seed),
    };
    let index = if best {
        population
            .individuals
            .iter()
            .enumerate()
            .filter_map(|(i, ind)| ind.fitness.filter(|f| f.is_finite()).map(|f| (i, f)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
            .ok_or_else(|| {
                format!(
                    "--individual best: {} records no fitness",
                    init.map_or_else(String::new, |f| f.display().to_string())
                )
            })?
    } else {
        wanted
    };
    if population.individuals.get(index).is_none() {
        return Err(format!(
            "--individual {}: {} has {} individuals (0 to {})",
            index,
            init.map_or_else(
                || "the random population".to_owned(),
                |f| f.display().to_string()
            ),
            population.len(),
            population.len().saturating_sub(1)
        ));
    }
    Ok((population, index))
}
