//! The `cet` command line.

use std::{
    fmt::Write as _,
    fs,
    io::{self, Write},
    path::{Path, PathBuf},
    process::ExitCode,
    sync::Arc,
};

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use phenotype_api::Manifest;

use crate::{
    check,
    engine::{Engine, Settings},
    explore::novelty,
    genotype::{Population, MAX_POPULATION},
    plugin::{Catalog, Origin, PluginPath, Sandbox, Species},
    seed::{self, Stream},
};

/// The Character Evolution Tool: evolve animated characters with a genetic
/// algorithm, guided by fitness functions and by you.
#[derive(Debug, Parser)]
#[command(name = "cet", version, about, long_about = None)]
pub struct Cli {
    /// Where to look for species plugins (repeatable). Searched before
    /// CET_PLUGIN_PATH and the folder of the cet executable.
    #[arg(long = "plugins", value_name = "DIR", global = true)]
    pub plugins: Vec<PathBuf>,

    /// Search only the --plugins folders: not CET_PLUGIN_PATH, not the
    /// executable's folder.
    #[arg(long, global = true)]
    pub plugins_only: bool,

    /// Run plugins inside this process instead of each in its own (to debug
    /// a plugin in a debugger; a crashing plugin then takes cet down).
    #[arg(long, global = true)]
    pub in_process: bool,

    /// The memory limit of each plugin's process, in MiB.
    #[arg(
        long,
        global = true,
        value_name = "MIB",
        default_value_t = crate::plugin::parent::DEFAULT_MEMORY_LIMIT_MB
    )]
    pub plugin_memory_mb: u64,
    /// Seconds a species' process may take to answer the window (one
    /// frame of every window, one build) before it is stopped as hung and
    /// the phenotype it was running faulted [default: 5]
    #[arg(long, global = true, value_name = "SECONDS")]
    pub plugin_deadline: Option<f32>,

    /// A fitness plugin's setting, as PLUGIN.SETTING=VALUE (repeatable), e.g.
    /// `reference-motion.file=walk.toml`. `cet species` lists the settings.
    #[arg(
        long = "fitness-setting",
        value_name = "PLUGIN.SETTING=VALUE",
        global = true
    )]
    pub fitness_settings: Vec<String>,

    /// The command; none opens the interface.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the loaded species and every plugin that failed to load.
    Species {
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Load one plugin file and check it thoroughly: manifest, phenotypes
    /// built from random and extreme genomes, every output.
    CheckPlugin {
        /// The plugin's shared library.
        path: PathBuf,
        /// Seed for the random genomes.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Seconds a genome's check may run without finishing before the
        /// plugin is stopped as hung [default: 5 + twice the evaluation
        /// duration].
        #[arg(long, value_name = "SECONDS")]
        deadline: Option<f32>,
    },
    /// Evolve a species headless, as fast as the machine allows.
    Evolve(EvolveArgs),
    /// Explore a species' behaviours: MAP-Elites over its behaviour
    /// descriptors, keeping the best individual of every kind of behaviour.
    Explore(ExploreArgs),
    /// Export an individual as pictures (gif, apng, png, svg) or skeletal
    /// animation (bvh, gltf) for use in other tools.
    Export(ExportArgs),
    /// Open the interface (the default when no command is given).
    Gui(GuiArgs),
    /// Internal: host one plugin file for a cet process (see
    /// `plugin::isolation`).
    #[command(hide = true)]
    PluginHost {
        /// The plugin's shared library.
        file: PathBuf,
        /// Report the manifest and exit.
        #[arg(long)]
        probe: bool,
        /// Address-space limit, in MiB.
        #[arg(long, default_value_t = crate::plugin::parent::DEFAULT_MEMORY_LIMIT_MB)]
        memory_limit_mb: u64,
        /// A fitness plugin to attach to the species (repeatable, in order).
        #[arg(long = "fitness")]
        fitness: Vec<PathBuf>,
        /// The file through which the host tells which phenotype it is
        /// calling (a display host's).
        #[arg(long)]
        progress: Option<PathBuf>,
    },
}

/// `--fitness-setting PLUGIN.SETTING=VALUE` flags as (plugin, setting, value).
fn parse_fitness_settings(given: &[String]) -> Result<Vec<(String, String, String)>, String> {
    given
        .iter()
        .map(|g| {
            let parsed = g.split_once('=').and_then(|(key, value)| {
                let (plugin, setting) = key.split_once('.')?;
                Some((
                    plugin.trim().to_owned(),
                    setting.trim().to_owned(),
                    value.to_owned(),
                ))
            });
            parsed.ok_or_else(|| {
                format!("--fitness-setting `{g}` is not of the form PLUGIN.SETTING=VALUE")
            })
        })
        .collect()
}

/// Loads every plugin on `path` and applies the fitness plugin settings.
fn load_catalog(
    path: &PluginPath,
    settings: &[(String, String, String)],
) -> Result<Catalog, String> {
    let mut catalog = Catalog::load(path);
    if !settings.is_empty() {
        catalog.set_fitness_settings(settings.to_vec())?;
    }
    Ok(catalog)
}

/// Options of `cet gui`.
#[derive(Debug, Args, Default)]
pub struct GuiArgs {
    /// The run's seed: every random population and mutation derives from it.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The species to show first.
    #[arg(long)]
    pub species: Option<String>,
    /// Start with this genotype file as the population of the --species
    /// shown first (a bad file is refused with its error, as in the window).
    #[arg(long, value_name = "FILE")]
    pub init: Option<PathBuf>,
    /// Render some frames, write a PNG of the window here (and beside it,
    /// NAME.cells.json: where each individual's picture is), and exit.
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// Frames to render before the screenshot.
    #[arg(long, default_value_t = 30)]
    pub frames: u64,
    /// Start afresh instead of restoring the last session (which is then
    /// saved over).
    #[arg(long)]
    pub fresh: bool,
    /// Where the session is saved continually and restored from
    /// [default: $XDG_DATA_HOME/cet/session, i.e. ~/.local/share/cet/session].
    #[arg(long, value_name = "DIR")]
    pub session_folder: Option<PathBuf>,
}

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
    /// A gesture file to hand the phenotype (as `cet evolve --gesture`).
    #[arg(long, value_name = "FILE")]
    pub gesture: Option<PathBuf>,
    /// The file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// Options of `cet evolve`.
#[derive(Debug, Args)]
pub struct EvolveArgs {
    /// The species id (see `cet species`).
    #[arg(long)]
    pub species: String,
    /// Individuals per generation [default: 24, or the --init file's size].
    #[arg(long)]
    pub population: Option<usize>,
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

/// Runs the command line; the error text is printed by `main`.
pub fn run(cli: Cli) -> Result<ExitCode, String> {
    let fitness_settings = parse_fitness_settings(&cli.fitness_settings)?;
    if let Some(Command::PluginHost {
        file,
        probe,
        memory_limit_mb,
        fitness,
        progress,
    }) = &cli.command
    {
        let attachments = crate::plugin::Attachments {
            files: fitness.clone(),
            settings: fitness_settings,
        };
        let code = crate::plugin::child::serve(
            file,
            *probe,
            *memory_limit_mb,
            &attachments,
            progress.as_deref(),
        );
        return Ok(ExitCode::from(u8::try_from(code).unwrap_or(1)));
    }
    if !cli.in_process {
        let binary = std::env::current_exe()
            .map_err(|e| format!("cannot find this cet binary to run plugins with: {e}"))?;
        let display_deadline = match cli.plugin_deadline {
            None => crate::plugin::parent::stage::DISPLAY_DEADLINE,
            Some(d) if d.is_finite() && d > 0.0 && d <= 3600.0 => {
                std::time::Duration::from_secs_f32(d)
            }
            Some(d) => {
                return Err(format!(
                    "--plugin-deadline {d} must be a number of seconds above 0, at most 3600"
                ))
            }
        };
        crate::plugin::parent::enable_with(crate::plugin::parent::Isolation {
            binary,
            memory_limit_mb: cli.plugin_memory_mb,
            display_deadline,
        });
    }
    let path = if cli.plugins_only {
        PluginPath::only(&cli.plugins)
    } else {
        PluginPath::from_env(&cli.plugins)
    };
    let cli_path = path.clone();
    match cli.command {
        None => gui(
            path,
            &fitness_settings,
            &GuiArgs {
                frames: 30,
                ..GuiArgs::default()
            },
        ),
        Some(Command::Gui(args)) => gui(path, &fitness_settings, &args),
        Some(Command::Species { json }) => {
            list_species(&load_catalog(&path, &fitness_settings)?, json)
        }
        Some(Command::CheckPlugin {
            path,
            seed,
            deadline,
        }) => match crate::plugin::parent::isolation() {
            Some(isolation) => {
                let mut forward: Vec<String> = Vec::new();
                for p in &cli.plugins {
                    forward.push("--plugins".into());
                    forward.push(p.display().to_string());
                }
                if cli.plugins_only {
                    forward.push("--plugins-only".into());
                }
                check_plugin_isolated(isolation, &path, seed, deadline, &forward)
            }
            None => check_plugin(&path, seed, &load_catalog(&cli_path, &fitness_settings)?),
        },
        Some(Command::Evolve(args)) => evolve(&load_catalog(&path, &fitness_settings)?, &args),
        Some(Command::Export(args)) => export(&load_catalog(&path, &fitness_settings)?, &args),
        Some(Command::Explore(args)) => explore(&load_catalog(&path, &fitness_settings)?, &args),
        Some(Command::PluginHost { .. }) => Ok(ExitCode::SUCCESS),
    }
}

#[cfg(not(feature = "gui"))]
fn gui(
    _path: PluginPath,
    _settings: &[(String, String, String)],
    _args: &GuiArgs,
) -> Result<ExitCode, String> {
    Err("this cet was built without the interface (feature `gui`)".into())
}

#[cfg(feature = "gui")]
fn gui(
    path: PluginPath,
    settings: &[(String, String, String)],
    args: &GuiArgs,
) -> Result<ExitCode, String> {
    let catalog = load_catalog(&path, settings)?;
    for e in catalog.errors() {
        eprintln!("{}: {e}", if e.is_note() { "note" } else { "error" });
    }
    let options = crate::ui::GuiOptions {
        seed: args.seed,
        species: args.species.clone(),
        init: args.init.clone(),
        screenshot: args.screenshot.clone(),
        frames: args.frames,
        autosave: args
            .session_folder
            .clone()
            .or_else(crate::session::autosave::default_folder),
        fresh: args.fresh,
    };
    crate::ui::run(catalog, path, options)?;
    Ok(ExitCode::SUCCESS)
}

fn list_species(catalog: &Catalog, json: bool) -> Result<ExitCode, String> {
    let mut out = String::new();
    if json {
        let species: Vec<_> = catalog
            .species()
            .iter()
            .map(|s| {
                let m = s.manifest();
                serde_json::json!({
                    "id": m.id.as_str(),
                    "name": m.name.as_str(),
                    "version": m.version.as_str(),
                    "genes": m.genes.iter().map(gene_json).collect::<Vec<_>>(),
                    "fitness": m.fitness.iter().map(|f| f.id.as_str()).collect::<Vec<_>>(),
                    "capabilities": capability_names(s),
                    "descriptors": m.descriptors.iter().map(|d| serde_json::json!({
                        "id": d.id.as_str(),
                        "label": d.label.as_str(),
                        "doc": d.doc.as_str(),
                    })).collect::<Vec<_>>(),
                    "notes": s.notes(),
                    "path": s.origin().to_string(),
                })
            })
            .collect();
        let errors: Vec<_> = catalog
            .errors()
            .iter()
            .map(|e| {
                serde_json::json!({
                    "path": e.path.display().to_string(),
                    "kind": format!("{:?}", e.kind),
                    "reason": e.reason,
                })
            })
            .collect();
        let fitness: Vec<_> = catalog
            .fitness_plugins()
            .iter()
            .map(|p| {
                let m = p.manifest();
                serde_json::json!({
                    "id": m.id.as_str(),
                    "name": m.name.as_str(),
                    "version": m.version.as_str(),
                    "functions": m.functions.iter().map(|f| f.id.as_str()).collect::<Vec<_>>(),
                    "settings": m.settings.iter().map(|s| serde_json::json!({
                        "id": s.id.as_str(),
                        "default": s.default.as_str(),
                        "doc": s.doc.as_str(),
                    })).collect::<Vec<_>>(),
                    "applies_to": catalog.applied_to(p.id()),
                    "not_applied": catalog.unapplied().iter()
                        .filter(|(id, _, _)| id == p.id())
                        .map(|(_, s, why)| serde_json::json!({ "species": s, "reason": why }))
                        .collect::<Vec<_>>(),
                    "path": p.origin().display().to_string(),
                })
            })
            .collect();
        let doc = serde_json::json!({
            "species": species,
            "fitness_plugins": fitness,
            "errors": errors,
        });
        out = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())? + "\n";
    } else {
        for s in catalog.species() {
            let m = s.manifest();
            let fitness: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
            let _ = writeln!(
                out,
                "{:<16} {:<38} {:<8} {:>2} genes  fitness: {}",
                m.id.as_str(),
                m.name.as_str(),
                m.version.as_str(),
                m.genes.len(),
                if fitness.is_empty() {
                    "-".to_owned()
                } else {
                    fitness.join(", ")
                }
            );
        }
        if catalog.species().is_empty() {
            out.push_str("no species loaded\n");
        }
        for p in catalog.fitness_plugins() {
            let m = p.manifest();
            let ids: Vec<&str> = m.functions.iter().map(|f| f.id.as_str()).collect();
            let applies = catalog.applied_to(p.id());
            let _ = writeln!(
                out,
                "fitness plugin {:<16} {:<24} {:<8} functions: {}; applies to: {}",
                m.id.as_str(),
                m.name.as_str(),
                m.version.as_str(),
                ids.join(", "),
                if applies.is_empty() {
                    "no loaded species".to_owned()
                } else {
                    applies.join(", ")
                }
            );
            for s in m.settings.iter() {
                let _ = writeln!(
                    out,
                    "  setting {}.{} (default {:?}): {}",
                    m.id,
                    s.id,
                    s.default.as_str(),
                    s.doc
                );
            }
        }
        for s in catalog.species() {
            for n in s.notes() {
                let _ = writeln!(out, "note: {}: {n}", s.id());
            }
        }
        for e in catalog.errors() {
            let _ = writeln!(out, "{}: {e}", if e.is_note() { "note" } else { "error" });
        }
    }
    print!("{out}");
    Ok(if catalog.species().is_empty() {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// A gene as `cet species --json` lists it.
fn gene_json(g: &phenotype_api::GeneInfo) -> serde_json::Value {
    // The shortest decimal that reads back as the declared f32 (0.8, not the
    // f64 widening 0.800000011920929).
    let number = |v: f32| v.to_string().parse::<f64>().unwrap_or(f64::from(v));
    let mut v = serde_json::json!({
        "id": g.id.as_str(),
        "label": g.label.as_str(),
        "doc": g.doc.as_str(),
        "kind": g.known_kind().name().unwrap_or("continuous"),
        "min": number(g.min),
        "max": number(g.max),
        "unit": g.unit.as_str(),
    });
    if !g.choices.is_empty() {
        v["choices"] = g.choices.iter().map(|c| c.as_str()).collect();
    }
    v
}

/// The capabilities a species declares, as lowercase words.
fn capability_names(s: &Species) -> Vec<&'static str> {
    use phenotype_api::Capabilities;
    [
        (Capabilities::HEAD, "head"),
        (Capabilities::SKELETON, "skeleton"),
        (Capabilities::DESCRIPTORS, "descriptors"),
    ]
    .into_iter()
    .filter(|(c, _)| s.has(*c))
    .map(|(_, name)| name)
    .collect()
}

/// `cet check-plugin` with isolation: the checks run in a child `cet
/// check-plugin --in-process`, watched. It reports each genome as it starts;
/// a child that crashes, exits or hangs on one is stopped and the fault is
/// reported with the genome it was checking.
fn check_plugin_isolated(
    isolation: &crate::plugin::parent::Isolation,
    path: &Path,
    seed: u64,
    deadline: Option<f32>,
    forward: &[String],
) -> Result<ExitCode, String> {
    use crate::plugin::parent::probe::Probed;
    use std::io::BufRead;
    // Loading is checked first, in a probe with its own deadline.
    let probed = crate::plugin::parent::probe::probe(isolation, path).map_err(|e| e.to_string())?;
    let deadline = match deadline {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(d) => {
            return Err(format!(
                "--deadline {d} must be a positive number of seconds"
            ))
        }
        None => match probed {
            Probed::Species(manifest, _) => 5.0 + 2.0 * manifest.default_duration,
            // Each genome runs on a species' default duration, 10 s at most
            // among the shipped ones.
            Probed::Fitness(_) => 60.0,
        },
    };
    let mut child = std::process::Command::new(&isolation.binary)
        .args(forward)
        .args(["--in-process", "check-plugin"])
        .arg(path)
        .args(["--seed", &seed.to_string()])
        .env(check::PROGRESS_VAR, "1")
        .stdout(std::process::Stdio::inherit())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the checker: {e}"))?;
    let Some(stderr) = child.stderr.take() else {
        let _ = child.kill();
        return Err("no pipe to the checker".into());
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let mut checking = "loading".to_owned();
    let mut last_error = None;
    let limit = std::time::Duration::from_secs_f32(deadline);
    loop {
        match rx.recv_timeout(limit) {
            Ok(line) => match line.strip_prefix(check::PROGRESS_PREFIX) {
                Some(genome) => checking = genome.to_owned(),
                None => {
                    // The checker's own verdict: keep it for the end.
                    match line.strip_prefix("cet: error: ") {
                        Some(error) => last_error = Some(error.to_owned()),
                        None => eprintln!("{line}"),
                    }
                }
            },
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "{}: did not finish checking {checking} within {deadline} s (an endless \
                     loop?): stopped",
                    path.display()
                ));
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let status = child.wait().map_err(|e| format!("the checker: {e}"))?;
    if status.success() {
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(error) = last_error {
        return Err(error);
    }
    Err(format!(
        "{}: the plugin {} while checking {checking}",
        path.display(),
        crate::plugin::parent::describe_exit(status)
    ))
}

fn check_plugin(path: &Path, seed: u64, catalog: &Catalog) -> Result<ExitCode, String> {
    if let crate::plugin::Plugin::Fitness(plugin) =
        crate::plugin::open_plugin(path).map_err(|e| e.to_string())?
    {
        return check_fitness_plugin(path, Arc::new(plugin), seed, catalog);
    }
    let report = check::check_plugin(path, seed)?;
    let m = report.species.manifest();
    println!(
        "{}: species `{}` ({} {}), {} genes, {} fitness functions, {} s evaluations",
        path.display(),
        m.id,
        m.name,
        m.version,
        m.genes.len(),
        m.fitness.len(),
        m.default_duration
    );
    let caps = capability_names(&report.species);
    if !caps.is_empty() {
        println!("capabilities: {}", caps.join(", "));
    }
    for n in report.species.notes() {
        println!("note: {n}");
    }
    let mut ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
    let terms = ids.len();
    ids.extend(m.descriptors.iter().map(|d| d.id.as_str()));
    println!("{:<18} {}", "genome", ids.join("  "));
    for t in &report.trials {
        match &t.result {
            Ok(values) => {
                let cells: Vec<String> = values
                    .iter()
                    .chain(&t.descriptors)
                    .zip(&ids)
                    .map(|(v, id)| format!("{v:>width$.4}", width = id.len().max(8)))
                    .collect();
                println!("{:<18} {}", t.label, cells.join("  "));
            }
            Err(f) => println!("{:<18} FAULT: {f}", t.label),
        }
    }
    if !m.descriptors.is_empty() {
        println!("(the first {terms} columns are fitness terms, the rest behaviour descriptors)");
    }
    let faults = report.faults().count();
    if let Some((label, frame)) = report
        .trials
        .iter()
        .find_map(|t| t.nondeterministic_frame.map(|f| (&t.label, f)))
    {
        return Err(format!(
            "{}: species `{}` is not deterministic: frame {frame} differs between two runs \
             with the same genes and seed ({label}); every random choice must come from \
             build's seed, with no global state or clocks",
            path.display(),
            m.id
        ));
    }
    if faults == 0 {
        println!(
            "ok: {} phenotypes built, run and checked",
            report.trials.len()
        );
        Ok(ExitCode::SUCCESS)
    } else {
        let (label, first) = report
            .faults()
            .next()
            .map(|(l, f)| (l.to_owned(), f.to_string()))
            .unwrap_or_default();
        Err(format!(
            "{}: {faults} of {} phenotypes faulted; first, on {label}: {first}",
            path.display(),
            report.trials.len()
        ))
    }
}

/// `cet check-plugin` of a fitness plugin: its terms on every loaded
/// species it applies to, every genome run twice and compared.
fn check_fitness_plugin(
    path: &Path,
    plugin: Arc<crate::plugin::FitnessPlugin>,
    seed: u64,
    catalog: &Catalog,
) -> Result<ExitCode, String> {
    let m = plugin.manifest();
    let ids: Vec<&str> = m.functions.iter().map(|f| f.id.as_str()).collect();
    println!(
        "{}: fitness plugin `{}` ({} {}), functions: {}",
        path.display(),
        m.id,
        m.name,
        m.version,
        ids.join(", ")
    );
    let report = check::check_fitness(Arc::clone(&plugin), catalog.species(), seed);
    for (species, why) in &report.unapplied {
        println!("{species:<16} does not apply: {why}");
    }
    if report.checked.is_empty() {
        return Err(format!(
            "{}: fitness plugin `{}` applies to none of the {} loaded species{}",
            path.display(),
            m.id,
            catalog.species().len(),
            report
                .unapplied
                .first()
                .map(|(s, why)| format!(" ({s}: {why})"))
                .unwrap_or_default()
        ));
    }
    let mut faults = 0;
    for (species, trials) in &report.checked {
        let own = species.own_fitness_count();
        let mut lo = vec![f32::INFINITY; ids.len()];
        let mut hi = vec![f32::NEG_INFINITY; ids.len()];
        for t in trials {
            match &t.result {
                Ok(values) => {
                    for (k, v) in values[own..].iter().enumerate() {
                        lo[k] = lo[k].min(*v);
                        hi[k] = hi[k].max(*v);
                    }
                }
                Err(f) => {
                    faults += 1;
                    println!("{:<16} FAULT on {}: {f}", species.id(), t.label);
                }
            }
            if let Some(frame) = t.nondeterministic_frame {
                return Err(format!(
                    "{}: fitness plugin `{}` is not deterministic on `{}`: frame {frame}                      differs between two runs of {} with the same genes and seed",
                    path.display(),
                    m.id,
                    species.id(),
                    t.label
                ));
            }
        }
        let ranges: Vec<String> = ids
            .iter()
            .enumerate()
            .filter(|(k, _)| lo[*k] <= hi[*k])
            .map(|(k, id)| format!("{id} {:.4}..{:.4}", lo[k], hi[k]))
            .collect();
        println!(
            "{:<16} {} genomes: {}",
            species.id(),
            trials.len(),
            ranges.join(", ")
        );
    }
    if faults == 0 {
        println!("ok: checked on {} species", report.checked.len());
        Ok(ExitCode::SUCCESS)
    } else {
        Err(format!(
            "{}: fitness plugin `{}` faulted on {faults} phenotypes (see above)",
            path.display(),
            m.id
        ))
    }
}

/// `--freeze-gene ID=VALUE` flags as (gene index, stored value) pairs, VALUE
/// read in the gene's declared units.
fn parse_frozen(manifest: &Manifest, given: &[String]) -> Result<Vec<(usize, f32)>, String> {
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
fn parse_weights(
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

/// The loaded species `id`, or an error listing what is loaded and what
/// failed to.
fn find_species(catalog: &Catalog, id: &str) -> Result<Arc<Species>, String> {
    if let Some(s) = catalog.get(id) {
        return Ok(Arc::clone(s));
    }
    let ids: Vec<&str> = catalog.species().iter().map(|s| s.id()).collect();
    let mut msg = format!(
        "no species `{id}` is loaded (loaded: {})",
        if ids.is_empty() {
            "none".to_owned()
        } else {
            ids.join(", ")
        }
    );
    for e in catalog.errors() {
        let _ = write!(msg, "\n  {e}");
    }
    Err(msg)
}

/// The random population `cet evolve --seed` starts from.
fn initial_population(manifest: &Manifest, size: usize, run_seed: u64) -> Population {
    Population::random(manifest, size, &mut seed::rng(run_seed, Stream::Init, 0))
}

fn export(catalog: &Catalog, args: &ExportArgs) -> Result<ExitCode, String> {
    use crate::export::{Format, Options, Phase, Timing};
    let species = find_species(catalog, &args.species)?;
    let manifest = species.manifest();
    let format = match &args.format {
        Some(name) => name
            .parse::<Format>()
            .map_err(|e| format!("--format: {e}"))?,
        None => {
            let ext = args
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
                        args.out.display()
                    )
                })?,
            }
        }
    };
    let size = parse_size(&args.size)?;
    let best = args.individual.trim().eq_ignore_ascii_case("best");
    let wanted: usize = if best {
        0
    } else {
        args.individual.trim().parse().map_err(|_| {
            format!(
                "--individual `{}`: expected a number from 0 or `best`",
                args.individual
            )
        })?
    };
    if best && args.init.is_none() {
        return Err(
            "--individual best needs --init FILE: a random population has no fitness yet".into(),
        );
    }
    let (population, generation) = match &args.init {
        Some(file) => {
            let p = Population::load(file, manifest).map_err(|e| e.to_string())?;
            let g = p.generation;
            (p, g)
        }
        None => (
            initial_population(
                manifest,
                wanted.saturating_add(1).min(MAX_POPULATION),
                args.seed,
            ),
            0,
        ),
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
                    args.init
                        .as_ref()
                        .map_or_else(String::new, |f| f.display().to_string())
                )
            })?
    } else {
        wanted
    };
    let Some(individual) = population.individuals.get(index) else {
        return Err(format!(
            "--individual {}: {} has {} individuals (0 to {})",
            index,
            args.init.as_ref().map_or_else(
                || "the random population".to_owned(),
                |f| f.display().to_string()
            ),
            population.len(),
            population.len().saturating_sub(1)
        ));
    };
    let gesture = match &args.gesture {
        Some(file) => Some(crate::gesture_file::load(file)?),
        None => None,
    };
    let options = Options {
        format,
        timing: Timing {
            seconds: args.seconds,
            fps: args.fps,
        },
        size,
        camera: None,
        dark: !args.light,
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
        &args.out,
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
        args.out.display(),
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
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("--size `{text}`: expected WIDTHxHEIGHT in pixels, e.g. 480x360");
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    Ok((w, h))
}

/// The engine of a headless run: `threads` evaluation threads and, with
/// isolation on, the species' plugin in its own process, each evaluation
/// allowed `--deadline` seconds (default 5 + twice the clock) without news.
fn engine_for(species: &Species, run: &RunArgs) -> Result<Engine, String> {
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
fn apply_clock_and_rate(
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

fn explore(catalog: &Catalog, args: &ExploreArgs) -> Result<ExitCode, String> {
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
    let budget = Budget {
        evaluations: args.evaluations,
        cells: args.cells,
        batch: args.batch,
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

fn evolve(catalog: &Catalog, args: &EvolveArgs) -> Result<ExitCode, String> {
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
        population
            .individuals
            .sort_by(|a, b| match (a.fitness, b.fitness) {
                (Some(x), Some(y)) => y.total_cmp(&x),
                (Some(_), None) => std::cmp::Ordering::Less,
                (None, Some(_)) => std::cmp::Ordering::Greater,
                (None, None) => std::cmp::Ordering::Equal,
            });
        population.individuals.truncate(size);
    }
    let mut settings = Settings::for_species(manifest);
    settings.population_size = size;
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
        Some(path) => {
            let f = fs::File::create(path)
                .map_err(|e| format!("{}: cannot create the log: {e}", path.display()))?;
            let mut w = io::BufWriter::new(f);
            let mut header = "generation,mean,best".to_owned();
            for f in manifest.fitness.iter() {
                let _ = write!(header, ",mean_{}", f.id);
            }
            if settings.novelty_weight > 0.0 {
                let _ = write!(header, ",mean_{}", novelty::ID);
            }
            for f in manifest.fitness.iter() {
                let _ = write!(header, ",best_{}", f.id);
            }
            writeln!(w, "{header}").map_err(|e| format!("{}: {e}", path.display()))?;
            Some((path.clone(), w))
        }
        None => None,
    };
    Engine::check_settings(&species, &settings)?;
    let engine = engine_for(&species, &args.run)?;

    let mut novelty = novelty::Novelty::new();
    let bar = ProgressBar::new(args.generations as u64 + 1);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} generations  {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut first = None;
    let mut last = None;
    for g in 0..=args.generations {
        for ind in &mut population.individuals {
            for &(gene, value) in &frozen {
                if let Some(v) = ind.genes.get_mut(gene) {
                    *v = value;
                }
            }
        }
        let (evaluated, stats, mean_novelty) =
            engine.evaluate_generation(&species, &mut population, &settings, &mut novelty);
        if let Some((path, w)) = &mut log {
            // A statistic of no individual (every evaluation faulted) is an
            // empty cell, never NaN.
            let cell = |v: f32| {
                if v.is_finite() {
                    v.to_string()
                } else {
                    String::new()
                }
            };
            let mut row = format!(
                "{},{},{}",
                stats.generation,
                cell(stats.mean),
                cell(stats.best)
            );
            for t in &stats.mean_terms {
                let _ = write!(row, ",{}", cell(*t));
            }
            if settings.novelty_weight > 0.0 {
                let _ = write!(row, ",{}", mean_novelty.map_or(String::new(), cell));
            }
            for t in &stats.best_terms {
                let _ = write!(row, ",{}", cell(*t));
            }
            writeln!(w, "{row}").map_err(|e| format!("{}: {e}", path.display()))?;
        }
        bar.set_message(format!("mean {:.4}  best {:.4}", stats.mean, stats.best));
        bar.inc(1);
        if stats.faults > 0 {
            let first_fault = evaluated.first_fault_note();
            bar.suspend(|| {
                eprintln!(
                    "warning: generation {}: {} of {} evaluations faulted{first_fault}",
                    stats.generation,
                    stats.faults,
                    evaluated.outcomes.len()
                );
            });
        }
        if stats.mean.is_finite() {
            first.get_or_insert(stats.mean);
            last = Some(stats.mean);
        }
        if g < args.generations {
            engine.breed(&species, &mut population, &settings, &evaluated, &[]);
        }
    }
    bar.finish_and_clear();
    if let Some((path, mut w)) = log {
        w.flush().map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if let Some(out) = &args.out {
        population.weights = crate::genotype::term_weights(&species, &settings.weights);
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
