//! The `cet` command line: the clap types and the dispatch here, one
//! module per subcommand.

mod calibrate;
mod check_plugin;
mod csv_log;
mod evolve;
mod explore;
mod export;
mod gui;
mod library;
mod run_args;
mod species_list;

pub use calibrate::CalibrateArgs;
pub use evolve::EvolveArgs;
pub use explore::ExploreArgs;
pub use export::ExportArgs;
pub use gui::GuiArgs;
pub use library::{LibraryArgs, LibraryCommand};
pub use run_args::RunArgs;

use std::{fmt::Write as _, path::PathBuf, process::ExitCode, sync::Arc};

use clap::{Parser, Subcommand};

use calibrate::calibrate;
use check_plugin::{check_plugin, check_plugin_isolated};
use evolve::evolve;
use explore::explore;
use export::export;
use gui::gui;
use species_list::list_species;

use crate::plugin::{Catalog, PluginPath, Species};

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

    /// Run plugins' processes without their jail (to debug a plugin that
    /// needs more than the jail allows). Plugins then run with your user's
    /// rights: they can read and write your files, use the network and run
    /// programs.
    #[arg(long, global = true)]
    pub no_jail: bool,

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
        /// The jail's layers, for the checker child that `check-plugin`
        /// starts (see `plugin::jail`).
        #[arg(long, hide = true)]
        jail: Option<String>,
        /// A file or folder the jailed checker may read (repeatable).
        #[arg(long = "read", hide = true)]
        read: Vec<PathBuf>,
        /// The jailed checker's scratch folder.
        #[arg(long, hide = true)]
        scratch: Option<PathBuf>,
    },
    /// Evolve a species headless, as fast as the machine allows.
    Evolve(EvolveArgs),
    /// Explore a species' behaviours: MAP-Elites over its behaviour
    /// descriptors, keeping the best individual of every kind of behaviour.
    Explore(ExploreArgs),
    /// How a species' fitness terms and behaviour descriptors spread over
    /// random genomes (quantiles), to set scales and weights by.
    Calibrate(CalibrateArgs),
    /// Export an individual as pictures (gif, apng, png, svg) or skeletal
    /// animation (bvh, gltf) for use in other tools.
    Export(ExportArgs),
    /// Open the interface (the default when no command is given).
    Gui(GuiArgs),
    /// The team library: publish characters, browse the team's, pull,
    /// follow lineages, rate (a SQLite file, or a team's PostgreSQL server).
    Library(LibraryArgs),
    /// Internal: host one plugin file for a cet process (see
    /// `plugin::child`).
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
        /// The jail's layers (`files,calls`, `files`, `calls`, `none`).
        #[arg(long, default_value = "none")]
        jail: String,
        /// A file or folder the jailed host may read (repeatable).
        #[arg(long = "read")]
        read: Vec<PathBuf>,
        /// The jailed host's scratch folder, which it may read and write.
        #[arg(long)]
        scratch: Option<PathBuf>,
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

/// Runs the command line; the error text is printed by `main`.
pub fn run(cli: Cli) -> Result<ExitCode, String> {
    let fitness_settings = parse_fitness_settings(&cli.fitness_settings)?;
    if let Some(Command::PluginHost {
        file,
        probe,
        memory_limit_mb,
        fitness,
        progress,
        jail,
        read,
        scratch,
    }) = &cli.command
    {
        let jail = crate::plugin::jail::Plan {
            layers: crate::plugin::jail::Layers::parse(jail)?,
            read: read.clone(),
            scratch: scratch.clone(),
        };
        let attachments = crate::plugin::Attachments {
            files: fitness.clone(),
            settings: fitness_settings,
            data: None,
        };
        let code = crate::plugin::child::serve(
            file,
            *probe,
            *memory_limit_mb,
            &attachments,
            progress.as_deref(),
            &jail,
        );
        return Ok(ExitCode::from(u8::try_from(code).unwrap_or(1)));
    }
    let checker = matches!(
        &cli.command,
        Some(Command::CheckPlugin { jail: Some(_), .. })
    );
    if cli.in_process && !checker {
        eprintln!("cet: warning: {}", crate::plugin::parent::jail_summary());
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
            jail: !cli.no_jail,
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
            jail,
            read,
            scratch,
        }) => match crate::plugin::parent::isolation() {
            Some(isolation) => check_plugin_isolated(isolation, &path, seed, deadline, &cli_path),
            None => {
                if let Some(layers) = jail {
                    // The checker child: jailed before any plugin is opened.
                    let plan = crate::plugin::jail::Plan {
                        layers: crate::plugin::jail::Layers::parse(&layers)?,
                        read,
                        scratch,
                    };
                    crate::plugin::jail::enter_echoing(&plan)?;
                }
                check_plugin(&path, seed, &load_catalog(&cli_path, &fitness_settings)?)
            }
        },
        Some(Command::Evolve(args)) => evolve(&load_catalog(&path, &fitness_settings)?, &args),
        Some(Command::Export(args)) => export(&load_catalog(&path, &fitness_settings)?, &args),
        Some(Command::Library(args)) => {
            library::library(&args, || load_catalog(&path, &fitness_settings))
        }
        Some(Command::Explore(args)) => explore(&load_catalog(&path, &fitness_settings)?, &args),
        Some(Command::Calibrate(args)) => {
            calibrate(&load_catalog(&path, &fitness_settings)?, &args)
        }
        Some(Command::PluginHost { .. }) => Ok(ExitCode::SUCCESS),
    }
}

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
