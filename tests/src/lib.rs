//! Helpers shared by the end-to-end tests: they build the real `cet` binary and
//! the real species plugins (once per test process) and find them on disk.

use std::{
    fs,
    path::{Path, PathBuf},
    process::{Command, Output},
    sync::OnceLock,
};

/// The species plugins the workspace ships, by package and library file stem.
pub const SHIPPED: &[(&str, &str)] = &[
    ("species-tree", "species_tree"),
    ("species-albers", "species_albers"),
];

/// Where the built artifacts are.
#[derive(Debug, Clone)]
pub struct Artifacts {
    /// `target/<profile>`: the cet binary and the plugin libraries.
    pub dir: PathBuf,
    /// The `cet` binary.
    pub cet: PathBuf,
}

impl Artifacts {
    /// The built plugin library of a shipped species (`"species_tree"`).
    pub fn plugin(&self, stem: &str) -> PathBuf {
        self.dir.join(library_file_name(stem))
    }
}

/// `libNAME.so`, `libNAME.dylib` or `NAME.dll`.
pub fn library_file_name(stem: &str) -> String {
    format!(
        "{}{stem}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(".."))
}

/// Builds `cet` and the shipped plugins with the profile of the running test
/// binary (a no-op when they are up to date) and returns where they are.
pub fn artifacts() -> &'static Artifacts {
    static BUILT: OnceLock<Artifacts> = OnceLock::new();
    BUILT.get_or_init(|| {
        // The test binary is target/<profile>/deps/NAME-HASH.
        let exe = std::env::current_exe().expect("the test binary has a path");
        let dir = exe
            .parent()
            .and_then(Path::parent)
            .expect("the test binary lives in target/<profile>/deps")
            .to_path_buf();
        let release = dir.file_name().is_some_and(|n| n == "release");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.current_dir(workspace_root())
            .args(["build", "-p", "cet"]);
        for (package, _) in SHIPPED {
            cmd.args(["-p", package]);
        }
        if release {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("cargo runs");
        assert!(status.success(), "building cet and the plugins failed");
        let cet = dir.join(format!("cet{}", std::env::consts::EXE_SUFFIX));
        Artifacts { dir, cet }
    })
}

/// Compiles the fixture `tests/fixtures/not_a_species.rs` into a shared
/// library inside `into` with plain rustc, and returns its path.
pub fn build_not_a_species(into: &Path) -> PathBuf {
    let out = into.join(library_file_name("not_a_species"));
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let status = Command::new(rustc)
        .args(["--crate-type", "cdylib", "--edition", "2021", "-o"])
        .arg(&out)
        .arg(workspace_root().join("tests/fixtures/not_a_species.rs"))
        .status()
        .expect("rustc runs");
    assert!(
        status.success(),
        "building the not-a-species fixture failed"
    );
    out
}

/// Copies the shipped plugins into `dir` (a folder of the test's own).
pub fn copy_shipped_plugins(dir: &Path) -> Vec<PathBuf> {
    SHIPPED
        .iter()
        .map(|(_, stem)| {
            let to = dir.join(library_file_name(stem));
            fs::copy(artifacts().plugin(stem), &to).expect("copy a plugin");
            to
        })
        .collect()
}

/// Runs `cet` with these arguments and returns its output.
pub fn cet(args: &[&str]) -> Output {
    Command::new(&artifacts().cet)
        .args(args)
        .env_remove("CET_PLUGIN_PATH")
        .output()
        .expect("cet runs")
}

/// Runs `cet`, asserting success, and returns stdout.
pub fn cet_ok(args: &[&str]) -> String {
    let out = cet(args);
    assert!(
        out.status.success(),
        "cet {args:?} failed: {}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A path argument as text.
pub fn arg(p: &Path) -> &str {
    p.to_str().expect("test paths are UTF-8")
}
