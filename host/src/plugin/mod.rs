//! Plugins, species and fitness plugins: where they are found, how they are
//! loaded, and the checked wrappers through which the rest of the host calls
//! them.

pub mod fitness;
pub mod isolation;
pub mod loader;
pub mod output;
pub mod path;
pub mod progress;
pub mod species;
pub mod stage;
pub mod wire;

pub use fitness::{Attached, FitnessPlugin};
pub use isolation::Sandbox;
pub use loader::{
    open_in_process, open_plugin, open_species, Catalog, LoadError, LoadErrorKind, Plugin, Rescan,
};
pub use output::{cap_draw_list, check_draw_list, DrawLimits};
pub use path::{PluginPath, PLUGIN_PATH_VAR};
pub use species::{Fault, Origin, Phenotype, Species};
pub use stage::{Drawing, Stage};
