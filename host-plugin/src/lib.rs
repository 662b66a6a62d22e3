//! The host's side of plugins (species and fitness plugins): where they are
//! found, how they are loaded, the checked wrappers through which the rest
//! of the host calls them, and the process boundary they run behind.
//!
//! The layers, lowest first (`tests/layers.rs` holds the boundaries
//! marked *held*):
//!
//! - [`fault`], [`path`], [`wire`], [`progress`], [`output`]: what a plugin
//!   did wrong, the search path, the pipes' byte format, the progress file
//!   a child writes, draw-list checks;
//! - [`evaluation`] and [`protocol`]: one phenotype's evaluation ([`Job`]
//!   in, [`Measured`] out, the same code wherever it runs) and the messages
//!   the two sides of the process boundary exchange;
//! - [`parent`]: the parent's side of the boundary: isolation settings, the
//!   load probe, the [`Sandbox`] that evaluates generations and the
//!   [`Stage`] that holds the window's phenotypes. It never names the
//!   layers below this line (*held*);
//! - [`loader`], [`species`], [`fitness`]: opening a plugin file (here, or
//!   through the probe), and the checked [`Species`] and [`Phenotype`]
//!   every caller uses, whether the species' code runs here or in a child.
//!   A species evaluates here with [`evaluate`], which builds through it:
//!   the one pair of modules that call each other;
//! - [`frames`]: the windows' frame pump, one call whether a species'
//!   phenotypes step here or in its stage;
//! - [`child`]: the child's side, `cet plugin-host FILE`: it loads the
//!   library and serves the parent's requests. It never imports
//!   [`parent`], and [`parent`] never imports it: they meet only in
//!   [`protocol`] (*held*).
//!
//! This crate knows nothing of populations, the genetic algorithm, the
//! session or the interface (Cargo enforces it: it does not depend on `cet`).

#![deny(missing_docs)]

pub mod child;
pub mod evaluation;
pub mod fault;
pub mod fitness;
pub mod frames;
pub mod jail;
pub mod loader;
pub mod output;
pub mod parent;
pub mod path;
pub mod progress;
pub mod protocol;
pub mod species;
pub mod wire;

pub use evaluation::{evaluate, Job, Measured, STEP_DT};
pub use fault::Fault;
pub use fitness::{Attached, FitnessPlugin};
pub use frames::{FramePump, Window};
pub use loader::{
    open_in_process, open_plugin, open_species, Catalog, LoadError, LoadErrorKind, Plugin, Rescan,
};
pub use output::{cap_draw_list, check_draw_list, DrawLimits};
pub use parent::{sandbox::Sandbox, stage::Stage};
pub use path::{PluginPath, PLUGIN_PATH_VAR};
pub use protocol::{Attachments, Drawing};
pub use species::{Origin, Phenotype, Species};
