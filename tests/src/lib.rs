//! Helpers shared by the end-to-end tests: they build the real `cet` binary and
//! the real species plugins (once per test process) and find them on disk.

use std::{
    fs,
    path::{Path, PathBuf},
    process::{Command, Output},
    sync::{Mutex, OnceLock},
};

/// The two species most end-to-end tests run against (tree and albers), by
/// package and library file stem; `species_packages` lists them all.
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

/// Builds the plugin crate `package` (e.g. `"species-swarm"`) with the test
/// binary's profile, once per test process, and returns its library's path.
pub fn plugin(package: &str) -> PathBuf {
    static BUILT: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let dir = &artifacts().dir;
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if !built.iter().any(|p| p == package) {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.current_dir(workspace_root())
            .args(["build", "-p", package]);
        if dir.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("cargo runs");
        assert!(status.success(), "building {package} failed");
        built.push(package.to_owned());
    }
    dir.join(library_file_name(&package.replace('-', "_")))
}

/// Every species plugin package in the workspace (`plugins/*` whose package
/// name starts with `species-`), sorted.
pub fn species_packages() -> Vec<String> {
    let mut found = Vec::new();
    if let Ok(dirs) = fs::read_dir(workspace_root().join("plugins")) {
        for d in dirs.flatten() {
            let Ok(text) = fs::read_to_string(d.path().join("Cargo.toml")) else {
                continue;
            };
            let name = text
                .lines()
                .find_map(|l| l.strip_prefix("name = \""))
                .and_then(|rest| rest.strip_suffix('"'));
            if let Some(name) = name.filter(|n| n.starts_with("species-")) {
                found.push(name.to_owned());
            }
        }
    }
    found.sort();
    found
}

/// A fresh folder holding copies of the built plugins of `packages` (e.g.
/// `"species-vertebrates"`), for `--plugins-only --plugins DIR`.
pub fn plugin_folder(packages: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a scratch folder");
    for p in packages {
        let lib = plugin(p);
        let name = lib.file_name().expect("a library file name");
        fs::copy(&lib, dir.path().join(name)).expect("copy a plugin");
    }
    dir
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
    // A data folder of the tests' own: a window opened here never restores
    // (or overwrites) the user's saved session.
    let data = artifacts().dir.join("test-data-home");
    // And a cache of the tests' own (the plugins' probes, see
    // `cet::plugin::parent::probe_cache`).
    let cache = artifacts().dir.join("test-cache-home");
    Command::new(&artifacts().cet)
        .args(args)
        .env("XDG_DATA_HOME", data)
        .env("XDG_CACHE_HOME", cache)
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

/// How to alter the scratch copy of phenotype-api a faulty plugin is built
/// against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ApiChange {
    /// The real phenotype-api, unchanged.
    None,
    /// Its ABI version set to 0.3.0: the next, incompatible ABI series.
    NextSeries,
    /// Its ABI version set to 0.1.0: the previous series, as a plugin that
    /// was never rebuilt for 0.2 declares it.
    PreviousSeries,
    /// Same version, but `FitnessSense` widened from u8 to u16: a layout the
    /// host must refuse.
    Layout,
    /// A later 0.2.x: one more module field appended after `build`
    /// (`extra_info`, returning 42) and one more phenotype method with a
    /// default body appended after `pose` (`wobble`, 7 by default, 42 in this
    /// SDK's wrapper). Both directions must load: see [`build_newer_host`].
    Appended,
}

/// Applies `api` to the copy of phenotype-api in `api_dir`.
fn alter_api(api_dir: &Path, api: ApiChange) {
    let edit = |file: &str, pairs: &[(&str, &str)]| {
        let path = api_dir.join(file);
        let mut src = fs::read_to_string(&path).expect("phenotype-api source");
        for (from, to) in pairs {
            assert!(src.contains(from), "{file} no longer contains {from:?}");
            src = src.replace(from, to);
        }
        fs::write(path, src).expect("write phenotype-api source");
    };
    const VERSION: &str = "pub const ABI_VERSION: &str = \"0.2.0\";";
    match api {
        ApiChange::None => {}
        ApiChange::NextSeries => edit(
            "src/abi.rs",
            &[(VERSION, "pub const ABI_VERSION: &str = \"0.3.0\";")],
        ),
        ApiChange::PreviousSeries => edit(
            "src/abi.rs",
            &[(VERSION, "pub const ABI_VERSION: &str = \"0.1.0\";")],
        ),
        ApiChange::Layout => edit(
            "src/manifest.rs",
            &[(
                "pub struct FitnessSense(pub u8);",
                "pub struct FitnessSense(pub u16);",
            )],
        ),
        ApiChange::Appended => {
            edit(
                "src/abi.rs",
                &[
                    (
                        "pub drop_panics: extern \"C\" fn() -> u64,\n}",
                        "pub drop_panics: extern \"C\" fn() -> u64,\n\n    /// Appended in a later 0.2.x.\n    \
                         pub extra_info: extern \"C\" fn() -> u32,\n}",
                    ),
                    (
                        "rotations: RSliceMut<'_, Rotation>) -> RResult<(), RString>;\n}",
                        "rotations: RSliceMut<'_, Rotation>) -> RResult<(), RString>;\n\n    \
                         /// Appended in a later 0.2.x.\n    \
                         fn wobble(&self) -> u32 {\n        7\n    }\n}",
                    ),
                ],
            );
            edit(
                "src/sdk.rs",
                &[
                    (
                        "        build: build_entry::<S>,\n",
                        "        build: build_entry::<S>,\n        extra_info: extra_info_entry,\n",
                    ),
                    (
                        "extern \"C\" fn manifest_entry",
                        "extern \"C\" fn extra_info_entry() -> u32 {\n    42\n}\n\n\
                         extern \"C\" fn manifest_entry",
                    ),
                    (
                        "        guard(\"pose\", || self.0.pose(root, rotations.as_mut_slice()))\n    }\n",
                        "        guard(\"pose\", || self.0.pose(root, rotations.as_mut_slice()))\n    }\n\n    \
                         fn wobble(&self) -> u32 {\n        42\n    }\n",
                    ),
                ],
            );
        }
    }
}

/// Copies phenotype-api into `api_dir` as a stand-alone crate, altered by `api`.
fn scratch_api(api_dir: &Path, api: ApiChange) {
    copy_dir(&workspace_root().join("phenotype-api"), api_dir);
    let manifest = fs::read_to_string(api_dir.join("Cargo.toml")).expect("api manifest");
    let manifest = manifest
        .replace("edition.workspace = true", "edition = \"2021\"")
        .replace("license.workspace = true", "")
        .replace("abi_stable.workspace = true", "abi_stable = \"0.11.3\"");
    fs::write(api_dir.join("Cargo.toml"), manifest).expect("write api manifest");
    alter_api(api_dir, api);
}

/// Builds the scratch crate at `crate_dir` in the fixtures' shared target
/// folder and returns that folder's `debug` directory.
fn build_scratch(crate_dir: &Path, what: &str) -> PathBuf {
    let target = artifacts().dir.parent().expect("target/").join("fixtures");
    // Same dependency versions as the workspace: no new downloads.
    fs::copy(
        workspace_root().join("Cargo.lock"),
        crate_dir.join("Cargo.lock"),
    )
    .expect("copy lock");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .arg("build")
        .arg("--quiet")
        .arg("--manifest-path")
        .arg(crate_dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(target.join("target"))
        // The scratch crates are workspaces of their own, outside our
        // profile: no debug info keeps their shared target small.
        .env("CARGO_PROFILE_DEV_DEBUG", "false")
        .status()
        .expect("cargo runs");
    assert!(status.success(), "building fixture {what} failed");
    target.join("target/debug")
}

/// Builds `tests/fixtures/newer_host` (a minimal host that loads one plugin
/// with abi_stable, reads the appended module field and calls the appended
/// method) against phenotype-api altered by [`ApiChange::Appended`], and
/// returns the program's path. It prints `extra_info=<Some(42)|None>` and
/// `wobble=<n>` and the fitness after one simulated second.
pub fn build_newer_host() -> PathBuf {
    let target = artifacts().dir.parent().expect("target/").join("fixtures");
    let root = target.join("newer-host");
    let _ = fs::remove_dir_all(&root);
    scratch_api(&root.join("phenotype-api"), ApiChange::Appended);
    let crate_dir = root.join("host");
    fs::create_dir_all(crate_dir.join("src")).expect("scratch crate");
    fs::write(
        crate_dir.join("Cargo.toml"),
        "[package]\nname = \"newer_host\"\nversion = \"0.0.1\"\nedition = \"2021\"\n\n\
         [dependencies]\nphenotype-api = { path = \"../phenotype-api\" }\n\
         abi_stable = \"0.11.3\"\n\n[workspace]\n",
    )
    .expect("write host manifest");
    fs::copy(
        workspace_root().join("tests/fixtures/newer_host.rs"),
        crate_dir.join("src/main.rs"),
    )
    .expect("copy host source");
    let debug = build_scratch(&crate_dir, "newer-host");
    debug.join(format!("newer_host{}", std::env::consts::EXE_SUFFIX))
}

/// Builds `tests/fixtures/faulty/lib.rs` with `FAULT = fault` against
/// phenotype-api altered by `api`, in a scratch crate under
/// `target/fixtures/`, and returns the library's path (named
/// `libfaulty_<name>`).
pub fn build_faulty_plugin(name: &str, fault: &str, api: ApiChange) -> PathBuf {
    build_fixture(name, "tests/fixtures/faulty/lib.rs", fault, api)
}

/// Builds `tests/fixtures/faulty_fitness/lib.rs` (a fitness plugin) with
/// `FAULT = fault` in a scratch crate under `target/fixtures/` and returns
/// the library's path (named `libfaulty_<name>`).
pub fn build_faulty_fitness(name: &str, fault: &str) -> PathBuf {
    build_fixture(
        name,
        "tests/fixtures/faulty_fitness/lib.rs",
        fault,
        ApiChange::None,
    )
}

/// Builds `tests/fixtures/jailbreak/lib.rs` (a species whose one gene picks
/// a way out of its jail, see the file) with `TARGETS = targets` and
/// returns the library's path (named `libfaulty_<name>`).
pub fn build_jailbreak_plugin(name: &str, targets: &str) -> PathBuf {
    build_fixture_with(
        name,
        "tests/fixtures/jailbreak/lib.rs",
        ("TARGETS", targets),
        ApiChange::None,
    )
}

fn build_fixture(name: &str, source: &str, fault: &str, api: ApiChange) -> PathBuf {
    build_fixture_with(name, source, ("FAULT", fault), api)
}

/// Builds the fixture `source` with its `const NAME: &str = "none";` set to
/// `value`, against phenotype-api altered by `api`.
fn build_fixture_with(
    name: &str,
    source: &str,
    (constant, value): (&str, &str),
    api: ApiChange,
) -> PathBuf {
    let target = artifacts().dir.parent().expect("target/").join("fixtures");
    let root = target.join(name);
    let crate_dir = root.join("plugin");
    let _ = fs::remove_dir_all(&root);
    scratch_api(&root.join("phenotype-api"), api);
    fs::create_dir_all(crate_dir.join("src")).expect("scratch crate");
    let package = format!("faulty_{}", name.replace('-', "_"));
    fs::write(
        crate_dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"{package}\"\nversion = \"0.0.1\"\nedition = \"2021\"\n\n\
             [lib]\ncrate-type = [\"cdylib\"]\n\n[dependencies]\n\
             phenotype-api = {{ path = \"../phenotype-api\" }}\n\n[workspace]\n"
        ),
    )
    .expect("write plugin manifest");
    let src = fs::read_to_string(workspace_root().join(source)).expect("fixture");
    let src = src.replace(
        &format!("const {constant}: &str = \"none\";"),
        &format!("const {constant}: &str = {value:?};"),
    );
    fs::write(crate_dir.join("src/lib.rs"), src).expect("write plugin source");
    let built = build_scratch(&crate_dir, name).join(library_file_name(&package));
    let out = root.join(library_file_name(&package));
    fs::copy(&built, &out).expect("copy the fixture library");
    out
}

fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).expect("create dir");
    for entry in fs::read_dir(from).expect("read dir") {
        let entry = entry.expect("dir entry");
        let path = entry.path();
        if path.is_dir() {
            copy_dir(&path, &to.join(entry.file_name()));
        } else {
            fs::copy(&path, to.join(entry.file_name())).expect("copy file");
        }
    }
}

/// Starts `session`'s biological clock, of `seconds`, and ticks it at 60
/// frames a second until it runs out and the generation is being evaluated
/// (then `settle` waits for it). Panics if it has not run out after twice
/// its duration.
pub fn run_out_clock(session: &mut cet::session::Session, seconds: f32) {
    session.set_running(true);
    let most = (2.0 * seconds * 60.0).ceil() as usize + 60;
    let mut ticks = 0;
    while !session.judging() {
        session.tick(1.0 / 60.0);
        ticks += 1;
        assert!(ticks < most, "the clock of {seconds} s never ran out");
    }
}

/// Parses a `cet evolve --log` CSV into its header and rows.
pub fn read_log(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).expect("the log exists");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("the log has a header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    (header, rows)
}

/// Which way a fitness term should move under evolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// It should rise.
    Reward,
    /// It should fall.
    Penalty,
}

/// Runs `cet evolve` of species `id` with only the plugins in `dir`, a
/// population of `population` for `generations`, the `extra` options added
/// and its log written to `log`; returns the log's header and rows.
pub fn evolve(
    dir: &Path,
    id: &str,
    population: usize,
    generations: usize,
    extra: &[&str],
    log: &Path,
) -> (Vec<String>, Vec<Vec<f64>>) {
    let (population, generations) = (population.to_string(), generations.to_string());
    let mut args = vec![
        "--plugins-only",
        "--plugins",
        arg(dir),
        "evolve",
        "--species",
        id,
        "--population",
        &population,
        "--generations",
        &generations,
        "--log",
        arg(log),
    ];
    args.extend(extra);
    cet_ok(&args);
    read_log(log)
}

/// Checks the plugin of `package` with `cet check-plugin`, evolves species
/// `id` for 20 generations of 40 (with `duration` seconds per evaluation, or
/// the species' default) and asserts that the mean score rose and each of
/// `terms` moved its way between generation 0 and 20 by a clear margin.
/// Returns the first and last rows of the log.
pub fn check_and_evolve(
    package: &str,
    id: &str,
    duration: Option<&str>,
    terms: &[(&str, Sense)],
) -> (Vec<f64>, Vec<f64>) {
    let lib = plugin(package);
    let report = cet_ok(&["check-plugin", arg(&lib)]);
    assert!(report.contains("ok:"), "{report}");
    let dir = lib.parent().expect("the plugin lives in a folder");
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let log = tmp.path().join(format!("{id}.csv"));
    let extra = duration.map_or(vec![], |d| vec!["--duration", d]);
    let (header, rows) = evolve(dir, id, 40, 20, &extra, &log);
    let mut expected: Vec<String> = ["generation", "mean", "best"]
        .into_iter()
        .map(str::to_owned)
        .collect();
    expected.extend(terms.iter().map(|(t, _)| format!("mean_{t}")));
    // The species' own terms first; fitness plugins beside cet add columns.
    assert_eq!(header[..expected.len()], expected[..], "{header:?}");
    assert_eq!(rows.len(), 21);
    let (first, last) = (rows[0].clone(), rows[20].clone());
    assert!(
        last[1] > first[1],
        "{id}: mean score {} -> {}",
        first[1],
        last[1]
    );
    for (k, (term, sense)) in terms.iter().enumerate() {
        let (a, b) = (first[3 + k], last[3 + k]);
        match sense {
            Sense::Reward => assert!(
                b > a * 1.15 && b > a + 0.05,
                "{id}: mean {term} {a} -> {b} should rise"
            ),
            Sense::Penalty => assert!(
                b < a * 0.8 && b < a - 0.05,
                "{id}: mean {term} {a} -> {b} should fall"
            ),
        }
    }
    for r in &rows {
        assert!(r[2] >= r[1], "{id}: best below mean in {r:?}");
    }
    (first, last)
}

/// The real interface over the plugins in `dir`, driven by egui_kittest at
/// 60 steps a second in a 1280x800 window, showing `species` (or the first),
/// after `setup` has changed the session; two frames already run.
pub fn app(
    dir: &Path,
    species: Option<&str>,
    seed: u64,
    setup: impl FnOnce(&mut cet::ui::Session),
) -> egui_kittest::Harness<'static, cet::ui::CetApp> {
    let path = cet::plugin::PluginPath::only(&[dir.to_path_buf()]);
    let catalog = cet::plugin::Catalog::load(&path);
    let options = cet::ui::GuiOptions {
        seed,
        species: species.map(str::to_owned),
        ..cet::ui::GuiOptions::default()
    };
    let mut session = cet::ui::session(catalog, path, &options).expect("the session opens");
    setup(&mut session);
    let app = cet::ui::CetApp::new(session);
    let mut h = egui_kittest::Harness::builder()
        .with_size(eframe::egui::vec2(1280.0, 800.0))
        .with_step_dt(1.0 / 60.0)
        .build_eframe(move |_cc| app);
    h.run_steps(2);
    h
}

/// Seeds as the report binaries take them: `1-10`, `1,4,7` or a mix.
pub fn parse_seeds(s: &str) -> Result<Vec<u64>, String> {
    let mut seeds = Vec::new();
    for part in s.split(',') {
        let bad = || format!("--seeds `{s}`: expected e.g. 1-10 or 1,4,7");
        if let Some((a, b)) = part.split_once('-') {
            let (a, b): (u64, u64) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
            seeds.extend(a..=b);
        } else {
            seeds.push(part.parse().map_err(|_| bad())?);
        }
    }
    Ok(seeds)
}
