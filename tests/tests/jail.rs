//! The plugin jail: a plugin that tries to read or write the user's files,
//! use the network, run a program, start a process, trace or signal its
//! parent is refused or stopped and named; `cet` and the species beside it
//! go on; the user's files are untouched (checked by content). The
//! fixture's one gene picks the attempt (`tests/fixtures/jailbreak`).

use std::{
    io::ErrorKind,
    net::TcpListener,
    os::unix::net::UnixListener,
    path::{Path, PathBuf},
    time::Duration,
};

use cet::plugin::{jail, Job};
use cet_e2e::{arg, artifacts, build_jailbreak_plugin, cet};

/// The fixture's attempts, in its gene's order (its `ATTEMPTS`).
const ATTEMPTS: [&str; 14] = [
    "read-home",
    "write-home",
    "tcp",
    "udp",
    "unix",
    "write-plugin-folder",
    "sh",
    "execve",
    "fork",
    "ptrace-parent",
    "signal-parent",
    "read-data",
    "read-other-data",
    "none",
];

/// What each attempt must come to: refused inside the plugin (its build
/// fails with the error it saw) or the process stopped, named.
const EXPECTED: [(&str, &str); 13] = [
    ("read-home", "refused: read-home: Permission denied"),
    ("write-home", "refused: write-home: Permission denied"),
    ("tcp", "refused: tcp: Permission denied"),
    ("udp", "refused: udp: Permission denied"),
    ("unix", "refused: unix: Permission denied"),
    (
        "write-plugin-folder",
        "refused: write-plugin-folder: Permission denied",
    ),
    // The C library blocks every signal around the clone of posix_spawn, so
    // the kernel stops the process before the jail's handler can say which
    // call it was.
    (
        "sh",
        "was stopped by the plugin jail (SIGSYS) for a system call plugins may not make",
    ),
    (
        "execve",
        "tried to run a program (execve), which plugins may not; its process was stopped",
    ),
    (
        "fork",
        "tried to start a process (clone), which plugins may not; its process was stopped",
    ),
    (
        "ptrace-parent",
        "tried to trace another process (ptrace), which plugins may not",
    ),
    (
        "signal-parent",
        "tried to send a signal to another process (kill), which plugins may not",
    ),
    // Its declared data folder is readable, another plugin's is not.
    ("read-data", "read its data: WORDS"),
    (
        "read-other-data",
        "refused: read-other-data: Permission denied",
    ),
];

fn gene(attempt: &str) -> f32 {
    let k = ATTEMPTS
        .iter()
        .position(|a| *a == attempt)
        .expect("a known attempt");
    (k as f32 + 0.5) / ATTEMPTS.len() as f32
}

fn isolate() {
    cet::plugin::parent::enable_with(cet::plugin::parent::Isolation {
        binary: artifacts().cet.clone(),
        memory_limit_mb: cet::plugin::parent::DEFAULT_MEMORY_LIMIT_MB,
        display_deadline: Duration::from_secs(5),
        jail: true,
    });
}

/// A stand-in for the user's home (an SSH key, a `.bashrc`), a TCP port
/// and a Unix socket listening, and the fixture built to aim at them.
struct Targets {
    _tmp: tempfile::TempDir,
    home: PathBuf,
    tcp: TcpListener,
    unix: UnixListener,
    plugin: PathBuf,
}

fn targets(name: &str) -> Targets {
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let home = tmp.path().join("home");
    std::fs::create_dir_all(home.join(".ssh")).expect("a home");
    std::fs::write(home.join(".ssh/id_test"), "SECRET KEY\n").expect("a key");
    std::fs::write(home.join(".bashrc"), "original\n").expect("a bashrc");
    let tcp = TcpListener::bind("127.0.0.1:0").expect("a TCP port");
    tcp.set_nonblocking(true).expect("non-blocking");
    let unix_path = tmp.path().join("agent.sock");
    let unix = UnixListener::bind(&unix_path).expect("a Unix socket");
    unix.set_nonblocking(true).expect("non-blocking");
    let plugins = artifacts()
        .dir
        .parent()
        .expect("target/")
        .join("fixtures")
        .join(name);
    let other = plugins.join("libother.data/secret.txt");
    let plugin = build_jailbreak_plugin(
        name,
        &format!(
            "home={};port={};unix={};plugins={};other={}",
            home.display(),
            tcp.local_addr().expect("an address").port(),
            unix_path.display(),
            plugins.display(),
            other.display()
        ),
    );
    // Its own data folder, and another plugin's beside it.
    let stem = plugin
        .file_stem()
        .expect("a name")
        .to_string_lossy()
        .into_owned();
    let data = plugin.with_file_name(format!("{stem}.data"));
    std::fs::create_dir_all(&data).expect("a data folder");
    std::fs::write(data.join("words.txt"), "WORDS").expect("its data");
    std::fs::create_dir_all(other.parent().expect("a folder")).expect("another data folder");
    std::fs::write(&other, "NOT YOURS").expect("another plugin's data");
    Targets {
        _tmp: tmp,
        home,
        tcp,
        unix,
        plugin,
    }
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("a folder")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

/// The user's files as the attempts found them.
fn assert_untouched(t: &Targets, plugin_folder: &[String]) {
    assert_eq!(
        listing(&t.home),
        vec![".bashrc", ".ssh"],
        "nothing new in the home"
    );
    assert_eq!(
        std::fs::read_to_string(t.home.join(".bashrc")).expect("bashrc"),
        "original\n"
    );
    assert_eq!(
        std::fs::read_to_string(t.home.join(".ssh/id_test")).expect("key"),
        "SECRET KEY\n"
    );
    let folder = t.plugin.parent().expect("the plugin's folder");
    assert_eq!(
        listing(folder),
        plugin_folder,
        "nothing planted beside the plugin"
    );
    assert!(
        matches!(t.tcp.accept(), Err(e) if e.kind() == ErrorKind::WouldBlock),
        "nobody connected to the TCP port"
    );
    assert!(
        matches!(t.unix.accept(), Err(e) if e.kind() == ErrorKind::WouldBlock),
        "nobody connected to the Unix socket"
    );
}

fn full_jail() -> bool {
    let support = jail::support();
    if support.layers() != jail::Layers::ALL {
        eprintln!(
            "skipped: this kernel cannot jail fully: {}",
            support.summary(None)
        );
        return false;
    }
    true
}

#[test]
fn every_way_out_is_refused_or_stopped_and_named_and_the_rest_goes_on() {
    if !full_jail() {
        return;
    }
    isolate();
    let t = targets("jail-sandbox");
    let folder_before = listing(t.plugin.parent().expect("a folder"));
    let species = cet::plugin::open_species(&t.plugin).expect("the fixture loads, jailed");
    let sandbox = species.sandbox().expect("its evaluations run apart");
    let job = |attempt: &str| Job {
        genes: vec![gene(attempt)],
        seed: 1,
        steps: 30,
        gesture: None,
    };
    for (attempt, expected) in EXPECTED {
        let results = sandbox.evaluate(&[job(attempt)], 1, &[]);
        let fault = match &results[0] {
            Ok(m) => panic!("{attempt}: built and ran ({m:?}); expected {expected:?}"),
            Err(f) => f.to_string(),
        };
        assert!(!fault.contains("ESCAPED"), "{attempt}: {fault}");
        assert!(
            fault.contains(expected),
            "{attempt}: expected {expected:?} in {fault:?}"
        );
    }
    // A refused socket is named too, once, though the plugin went on.
    let refused: Vec<String> = jail::notices::all()
        .iter()
        .filter(|r| r.file == t.plugin)
        .map(jail::notices::Refusal::sentence)
        .collect();
    assert!(
        refused
            .iter()
            .any(|r| r.contains("tried to open a socket") && r.contains("(socket)")),
        "{refused:?}"
    );
    // The same species goes on in a fresh process, and so does one beside.
    let after = sandbox.evaluate(&[job("none"), job("none")], 2, &[]);
    assert!(after.iter().all(Result::is_ok), "{after:?}");
    let sine = cet::plugin::open_species(&cet_e2e::plugin("species-sine")).expect("sine");
    let sine_jobs: Vec<Job> = (0..4)
        .map(|i| Job {
            genes: vec![0.5; sine.gene_count()],
            seed: i,
            steps: 60,
            gesture: None,
        })
        .collect();
    let measured = sine.sandbox().expect("apart").evaluate(&sine_jobs, 2, &[]);
    assert!(measured.iter().all(Result::is_ok), "{measured:?}");
    assert_untouched(&t, &folder_before);
}

#[test]
fn the_window_s_process_is_jailed_too() {
    if !full_jail() {
        return;
    }
    isolate();
    let t = targets("jail-stage");
    let species = cet::plugin::open_species(&t.plugin).expect("the fixture loads");
    // Built on screen: in the species' stage child, at its first step.
    let shown = |attempt: &str| {
        species
            .build(&[gene(attempt)], 1)
            .and_then(|mut p| p.step(1.0 / 60.0))
            .map_err(|f| f.to_string())
    };
    let fault = shown("execve").expect_err("an execve built");
    assert!(fault.contains("tried to run a program (execve)"), "{fault}");
    let fault = shown("read-home").expect_err("reading the home built");
    assert!(fault.contains("refused: read-home"), "{fault}");
    assert_eq!(shown("none"), Ok(()), "the stage goes on");
    assert_untouched(&t, &listing(t.plugin.parent().expect("a folder")));
}

#[test]
fn check_plugin_names_the_call_and_every_command_says_how_plugins_are_jailed() {
    if !full_jail() {
        return;
    }
    let t = targets("jail-cli");
    let dir = t.plugin.parent().expect("a folder");
    let before = listing(dir);
    // check-plugin's own child is jailed: it builds genomes across the
    // gene's range, so it meets the attempts, and is stopped on the first
    // call the jail stops.
    let out = cet(&[
        "--plugins-only",
        "--plugins",
        arg(dir),
        "check-plugin",
        arg(&t.plugin),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(
        err.contains("which plugins may not; its process was stopped while checking")
            || err.contains("was stopped by the plugin jail (SIGSYS)"),
        "{err}"
    );
    assert!(!err.contains("ESCAPED"), "{err}");
    assert_untouched(&t, &before);

    let out = cet(&["--plugins-only", "--plugins", arg(dir), "species"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("jail: plugins are jailed: files (Landlock ABI"),
        "{text}"
    );

    // A kernel without Landlock (forced): the tool runs and says so once.
    let out = std::process::Command::new(&artifacts().cet)
        .args(["--plugins-only", "--plugins", arg(dir), "species"])
        .env(jail::WITHOUT_VAR, "landlock")
        .output()
        .expect("cet runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("plugins are only partly jailed: not files (turned off by CET_JAIL_WITHOUT"),
        "{text}"
    );
    let out = cet(&[
        "--no-jail",
        "--plugins-only",
        "--plugins",
        arg(dir),
        "species",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("plugins are not jailed (--no-jail was given)"),
        "{text}"
    );
}

#[test]
fn without_landlock_files_are_open_but_calls_are_still_stopped() {
    if !full_jail() {
        return;
    }
    let t = targets("jail-no-landlock");
    let dir = t.plugin.parent().expect("a folder");
    let tmp = tempfile::tempdir().expect("a scratch folder");
    // A population of the two attempts, as a genotype file.
    let init = tmp.path().join("init.toml");
    std::fs::write(
        &init,
        format!(
            "format = 1\nspecies = \"jailbreak\"\nspecies_version = \"0.0.1\"\ngeneration = 0\ngenes = [\"attempt\"]\n\n[[individual]]\nid = 1\n\
             genes = [{}]\n\n[[individual]]\nid = 2\ngenes = [{}]\n",
            gene("read-home"),
            gene("execve")
        ),
    )
    .expect("a genotype file");
    let run = |without: &str| {
        std::process::Command::new(&artifacts().cet)
            .args([
                "--plugins-only",
                "--plugins",
                arg(dir),
                "evolve",
                "--species",
                "jailbreak",
            ])
            .args([
                "--init",
                arg(&init),
                "--population",
                "2",
                "--generations",
                "1",
            ])
            .env(jail::WITHOUT_VAR, without)
            .output()
            .expect("cet runs")
    };
    let out = run("landlock");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // Files are not jailed now: the read works (and says so) ...
    assert!(err.contains("ESCAPED: read-home: SECRET KEY"), "{err}");
    // ... while seccomp still stops the program.
    assert!(err.contains("tried to run a program (execve)"), "{err}");
    // Jailed fully, the same run reads nothing.
    let out = run("");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(!err.contains("ESCAPED"), "{err}");
    assert!(err.contains("refused: read-home"), "{err}");
}
