//! Where a species finds the files shipped beside its plugin.

use std::path::PathBuf;

/// The environment variable through which the host tells a plugin's
/// process where its data folder is.
pub const DATA_FOLDER_VAR: &str = "CET_PLUGIN_DATA";

/// The species' data folder (`libmy_species.data/` beside
/// `libmy_species.so`), readable in its jail, if the species declares
/// [`crate::Capabilities::DATA_FOLDER`] and the folder exists. Read it
/// from `build` (or from the manifest's code, for a sprite sheet you load
/// once); never write to it.
///
/// ```
/// let sprites = phenotype_api::data_folder().map(|d| d.join("sprites.png"));
/// # let _ = sprites;
/// ```
///
/// With `cet --in-process` (debugging), the host runs every plugin inside
/// itself, unjailed, and sets nothing: set `CET_PLUGIN_DATA` yourself.
pub fn data_folder() -> Option<PathBuf> {
    let folder = PathBuf::from(std::env::var_os(DATA_FOLDER_VAR)?);
    folder.is_dir().then_some(folder)
}
