//! Where the host looks for plugins.

use std::{
    env,
    ffi::OsStr,
    path::{Path, PathBuf},
};

/// The environment variable holding extra plugin folders, `:`-separated
/// (`;` on Windows, as `PATH`).
pub const PLUGIN_PATH_VAR: &str = "CET_PLUGIN_PATH";

/// The plugin search path, in priority order: the `--plugins` folders as given,
/// then each entry of `CET_PLUGIN_PATH`, then the folder of the running
/// executable and its `plugins/` subfolder (so a `cargo build` of the workspace
/// finds its own plugins with no set-up). Folders that do not exist are kept:
/// the loader reports the user's own entries as errors and skips the implicit
/// ones.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PluginPath {
    /// Folders the user named (`--plugins`, `CET_PLUGIN_PATH`): a missing one is
    /// an error worth showing.
    pub explicit: Vec<PathBuf>,
    /// Folders the host adds by itself: a missing one is silently skipped.
    pub implicit: Vec<PathBuf>,
}

impl PluginPath {
    /// The search path from the command line's folders, the environment and the
    /// executable's location.
    pub fn from_env(cli_dirs: &[PathBuf]) -> Self {
        let env_value = env::var_os(PLUGIN_PATH_VAR);
        let exe_dir = env::current_exe()
            .ok()
            .and_then(|exe| exe.parent().map(Path::to_path_buf));
        Self::new(cli_dirs, env_value.as_deref(), exe_dir.as_deref())
    }

    /// The search path from explicit parts (testable without the environment).
    pub fn new(cli_dirs: &[PathBuf], env_value: Option<&OsStr>, exe_dir: Option<&Path>) -> Self {
        let mut explicit: Vec<PathBuf> = cli_dirs.to_vec();
        if let Some(v) = env_value {
            explicit.extend(env::split_paths(v).filter(|p| !p.as_os_str().is_empty()));
        }
        let implicit = exe_dir
            .map(|d| vec![d.to_path_buf(), d.join("plugins")])
            .unwrap_or_default();
        Self { explicit, implicit }
    }

    /// Only these folders or files: no environment, no executable folder.
    pub fn only(dirs: &[PathBuf]) -> Self {
        Self {
            explicit: dirs.to_vec(),
            implicit: Vec::new(),
        }
    }
}

impl PluginPath {
    /// Every entry in search order, with whether the user named it.
    pub fn entries(&self) -> impl Iterator<Item = (&Path, bool)> {
        self.explicit
            .iter()
            .map(|p| (p.as_path(), true))
            .chain(self.implicit.iter().map(|p| (p.as_path(), false)))
    }
}

/// Whether a file name looks like a shared library on this platform.
pub fn is_shared_library(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e == env::consts::DLL_EXTENSION)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_is_cli_then_env_then_executable_folder() {
        let cli = [PathBuf::from("/a"), PathBuf::from("/b")];
        let env_value = env::join_paths(["/c", "/d"]).unwrap();
        let path = PluginPath::new(&cli, Some(&env_value), Some(Path::new("/bin/x")));
        let explicit: Vec<_> = path.explicit.iter().map(|p| p.to_str().unwrap()).collect();
        assert_eq!(explicit, ["/a", "/b", "/c", "/d"]);
        assert_eq!(
            path.implicit,
            [PathBuf::from("/bin/x"), PathBuf::from("/bin/x/plugins")]
        );
    }

    #[test]
    fn only_shared_libraries_are_candidates() {
        let ext = env::consts::DLL_EXTENSION;
        assert!(is_shared_library(Path::new(&format!("libtree.{ext}"))));
        assert!(!is_shared_library(Path::new("tree.toml")));
        assert!(!is_shared_library(Path::new("libtree.rlib")));
    }
}
