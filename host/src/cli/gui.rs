//! `cet gui`: the window, and its `--frames`/`--screenshot` mode for CI.

use std::{path::PathBuf, process::ExitCode};

use clap::Args;

#[cfg(feature = "gui")]
use super::load_catalog;
use crate::plugin::PluginPath;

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
    /// The team library: a SQLite file or a PostgreSQL server
    /// (`postgres://user:password@host/db`) [default: CET_LIBRARY, else
    /// $XDG_DATA_HOME/cet/library.sqlite, opened when the Library window
    /// first opens].
    #[arg(long, value_name = "PATH|URL")]
    pub library: Option<String>,
    /// Who you are in the library [default: your OS user name].
    #[arg(long)]
    pub author: Option<String>,
}

#[cfg(not(feature = "gui"))]
pub(super) fn gui(
    _path: PluginPath,
    _settings: &[(String, String, String)],
    _args: &GuiArgs,
) -> Result<ExitCode, String> {
    Err("this cet was built without the interface (feature `gui`)".into())
}

#[cfg(feature = "gui")]
pub(super) fn gui(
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
        // Opened at the start when named (so colleagues' entries are
        // announced from the first minute), else when the window asks.
        library: args
            .library
            .clone()
            .or_else(|| std::env::var(crate::library::location::LIBRARY_VAR).ok())
            .filter(|s| !s.trim().is_empty()),
        author: args.author.clone(),
    };
    crate::ui::run(catalog, path, options)?;
    Ok(ExitCode::SUCCESS)
}
