//! The Character Evolution Tool's host: the plugin loader, the genotype
//! library, the genetic algorithm, the automatic evolution engine and the
//! command line. See ARCHITECTURE.md at the repository root for the map.

#![deny(missing_docs)]

mod check;
pub mod cli;
pub mod engine;
pub mod explore;
mod export;
pub mod ga;
mod genealogy;
pub mod genotype;
pub mod gesture_file;
pub mod seed;
pub mod session;
pub mod sharing;
#[cfg(feature = "gui")]
pub mod ui;
// Parts of `view` only the window uses (screen-to-plane, framing) are
// unused in the headless build (the fuzz targets).
#[cfg_attr(not(feature = "gui"), allow(dead_code))]
mod view;

/// The team library (its own crate): published characters in SQLite or
/// PostgreSQL.
pub use cet_library as library;
/// Plugins: finding, loading and checking them, and running them here or
/// in child processes (the `cet-plugin` crate, below everything else here).
pub use cet_plugin as plugin;
/// Every joint's place and rotation in the world for one pose of a
/// species' skeleton, as the skeletal exports place them (the gait report
/// replays heads on the ground with it).
pub use export::skeletal::forward_kinematics;
