//! The window with isolation on, as `cet gui` runs by default: each
//! species' phenotypes on screen live in a process of their own (a stage),
//! so a species that crashes or hangs shows its fault while its other
//! windows and every other species keep animating, and no population is
//! touched. Isolation is set once per process: every test here runs
//! isolated, through the real `cet` binary and the real loader.

use std::time::{Duration, Instant};

use cet::ui::CetApp;
use cet_e2e::{app, artifacts, build_faulty_plugin, copy_shipped_plugins, ApiChange};
use egui_kittest::Harness;

/// How long a stage may take per message here (the window's default is 5 s).
const DEADLINE: Duration = Duration::from_secs(2);

fn isolate() {
    cet::plugin::parent::enable_with(cet::plugin::parent::Isolation {
        binary: artifacts().cet.clone(),
        memory_limit_mb: cet::plugin::parent::DEFAULT_MEMORY_LIMIT_MB,
        display_deadline: DEADLINE,
        jail: true,
    });
}

/// The fault kinds of the faulty fixture that no panic guard can catch,
/// and how the window names them.
const FAULTS: [(&str, &str); 9] = [
    (
        "segv-step",
        "crashed with SIGSEGV (invalid memory access) during step",
    ),
    ("abort-step", "crashed with SIGABRT"),
    ("stack-overflow-step", "crashed with SIGABRT"),
    ("exit-step", "exited with code 3 during step"),
    ("alloc-step", "during step"),
    (
        "loop-step",
        "did not answer within 2 s, stopped during step",
    ),
    (
        "segv-draw",
        "crashed with SIGSEGV (invalid memory access) during draw",
    ),
    (
        "loop-draw",
        "did not answer within 2 s, stopped during draw",
    ),
    (
        "loop-build",
        "did not answer within 2 s, stopped during build",
    ),
];

/// Runs frames until `done` holds (or `limit` passes), in real time, since
/// a stage works beside the interface thread.
fn run_until(
    h: &mut Harness<'static, CetApp>,
    limit: Duration,
    mut done: impl FnMut(&CetApp) -> bool,
) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        h.run_steps(1);
        if done(h.state()) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    false
}

/// Every individual's genes.
fn genes(app: &CetApp) -> Vec<Vec<f32>> {
    app.session
        .population()
        .map(|p| p.individuals.iter().map(|i| i.genes.clone()).collect())
        .expect("a population")
}

/// Waits until the clock has bred a generation and returns the notices.
fn breed_once(h: &mut Harness<'static, CetApp>) -> Vec<String> {
    let bred = run_until(h, Duration::from_secs(60), |a| {
        a.session.population().is_some_and(|p| p.generation >= 1)
    });
    assert!(bred, "no generation was bred");
    h.state()
        .session
        .notices()
        .iter()
        .map(|n| n.text.clone())
        .collect()
}

/// The drawings of the windows whose phenotype still runs.
fn drawings(app: &CetApp) -> Vec<(usize, Vec<phenotype_api::Point3>)> {
    app.session
        .live()
        .iter()
        .enumerate()
        .filter(|(_, l)| l.phenotype.is_some())
        .map(|(i, l)| (i, l.drawing.list.points().to_vec()))
        .collect()
}

/// What the windows that faulted say.
fn window_faults(app: &CetApp) -> Vec<String> {
    app.session
        .live()
        .iter()
        .filter_map(|l| l.fault.clone())
        .collect()
}

#[test]
fn a_species_that_crashes_or_hangs_shows_its_fault_and_the_rest_keep_animating() {
    isolate();
    for (fault, phrase) in FAULTS {
        let lib = build_faulty_plugin(&format!("window-{fault}"), fault, ApiChange::None);
        let dir = lib.parent().expect("a folder");
        copy_shipped_plugins(dir);
        let mut h = app(dir, Some("faulty"), 3, |_| {});
        let genes_before = genes(h.state());
        // The big dots fault once they pass the middle; the small ones never.
        let faulted = run_until(&mut h, Duration::from_secs(60), |a| {
            a.session
                .live()
                .iter()
                .any(|l| l.fault.as_deref().is_some_and(|f| f.contains(phrase)))
        });
        let faults = window_faults(h.state());
        assert!(faulted, "{fault}: no window says {phrase:?}: {faults:?}");
        // The windows that did not fault keep moving.
        let before = drawings(h.state());
        assert!(
            !before.is_empty(),
            "{fault}: every window faulted: {faults:?}"
        );
        let moved = run_until(&mut h, Duration::from_secs(30), |a| {
            let now = drawings(a);
            now.iter().any(|(i, pts)| {
                before
                    .iter()
                    .any(|(j, old)| i == j && !old.is_empty() && !pts.is_empty() && old != pts)
            })
        });
        assert!(moved, "{fault}: the other windows stopped");
        // Nothing of the population changed.
        let genes_after = genes(h.state());
        assert_eq!(genes_before, genes_after, "{fault}");
        // Another species animates in its own process meanwhile.
        assert!(h.state_mut().session.select_id("tree"), "tree is listed");
        let animating = run_until(&mut h, Duration::from_secs(30), |a| {
            let live = a.session.live();
            live.len() == 12
                && live
                    .iter()
                    .all(|l| l.phenotype.is_some() && !l.drawing.list.points().is_empty())
        });
        assert!(animating, "{fault}: tree does not animate beside it");
    }
}

#[test]
fn the_window_never_loads_a_species_and_a_replaced_one_leaves_no_process() {
    isolate();
    let dir = tempfile::tempdir().expect("a scratch folder");
    let files = copy_shipped_plugins(dir.path());
    let mut h = app(dir.path(), Some("tree"), 1, |_| {});
    let running = run_until(&mut h, Duration::from_secs(30), |a| {
        a.session
            .live()
            .iter()
            .all(|l| !l.drawing.list.points().is_empty())
    });
    assert!(running, "tree draws through its stage");
    // The species' code is mapped in its own process, never in this one.
    let maps = std::fs::read_to_string("/proc/self/maps").expect("this process' maps");
    assert!(
        !maps.contains("species_tree"),
        "the tree library is mapped in the interface's process"
    );
    let stage = h
        .state()
        .session
        .species()
        .and_then(|s| s.stage().cloned())
        .expect("an isolated species has a stage");
    let old = stage.child_id().expect("its process runs");
    assert!(std::path::Path::new(&format!("/proc/{old}")).exists());
    drop(stage);
    // A new build of tree dropped in: rescanning replaces it, and the old
    // process ends.
    let tree = files
        .iter()
        .find(|f| f.to_string_lossy().contains("species_tree"))
        .expect("the tree file");
    let bytes = std::fs::read(tree).expect("read the plugin");
    std::thread::sleep(Duration::from_millis(20));
    std::fs::write(tree, bytes).expect("write it again");
    let report = h.state_mut().session.rescan_plugins();
    assert!(report.replaced.iter().any(|id| id == "tree"), "{report:?}");
    let gone = run_until(&mut h, Duration::from_secs(10), |_| {
        // A killed child is reaped when its stage drops: then it is gone.
        !std::path::Path::new(&format!("/proc/{old}")).exists()
    });
    assert!(gone, "the replaced tree's process {old} still runs");
    // The new tree starts a process of its own with its first frame.
    let fresh = run_until(&mut h, Duration::from_secs(10), |a| {
        a.session
            .species()
            .and_then(|s| s.stage().and_then(|st| st.child_id()))
            .is_some_and(|id| id != old)
    });
    assert!(fresh, "no fresh process shows tree");
}

#[test]
fn a_species_process_killed_from_outside_blames_no_window() {
    isolate();
    let dir = tempfile::tempdir().expect("a scratch folder");
    copy_shipped_plugins(dir.path());
    let mut h = app(dir.path(), Some("tree"), 1, |_| {});
    let drawn = |a: &CetApp| {
        let live = a.session.live();
        live.len() == 12
            && live
                .iter()
                .all(|l| l.phenotype.is_some() && !l.drawing.list.points().is_empty())
    };
    assert!(
        run_until(&mut h, Duration::from_secs(30), drawn),
        "tree draws"
    );
    let stage = |a: &CetApp| a.session.species().and_then(|s| s.stage().cloned());
    for round in 0..3 {
        let old = stage(h.state())
            .and_then(|s| s.child_id())
            .expect("its process runs");
        // As the memory killer or a user would.
        let killed = std::process::Command::new("kill")
            .args(["-KILL", &old.to_string()])
            .status()
            .expect("kill runs");
        assert!(killed.success());
        let fresh = run_until(&mut h, Duration::from_secs(30), |a| {
            stage(a)
                .and_then(|s| s.child_id())
                .is_some_and(|id| id != old)
        });
        assert!(fresh, "round {round}: no fresh process");
        assert!(
            run_until(&mut h, Duration::from_secs(10), drawn),
            "round {round}: the windows stopped"
        );
        // A kill that lands inside a phenotype's call blames that one
        // (the child cannot tell a kill from a crash); between calls, none.
        let faults = window_faults(h.state());
        assert!(faults.len() <= 1, "round {round}: {faults:?}");
    }
}

#[test]
fn the_windows_clock_evaluates_in_the_species_sandbox_and_survives_its_crashes() {
    isolate();
    let lib = build_faulty_plugin("window-clock-segv-step", "segv-step", ApiChange::None);
    let dir = lib.parent().expect("a folder");
    copy_shipped_plugins(dir);
    let mut h = app(dir, Some("faulty"), 5, |s| {
        s.update_settings(|settings| settings.duration = 1.0);
        s.set_running(true);
    });
    // The clock runs out after a second; the evaluation of the big dots
    // crashes the sandbox, which faults them and breeds on.
    let notices = breed_once(&mut h);
    let pop = h.state().session.population().expect("a population");
    assert_eq!(pop.individuals.len(), 12);
    // Had the evaluation run in this process, the crash would have ended
    // the test. The faulted individuals were ranked last and said so.
    assert!(
        notices.iter().any(|n| n.contains("crashed with SIGSEGV")),
        "{notices:?}"
    );
}

#[test]
fn the_windows_clock_refuses_a_huge_term_instead_of_ranking_infinities() {
    isolate();
    let lib = build_faulty_plugin("window-huge-fitness", "huge-fitness", ApiChange::None);
    let dir = lib.parent().expect("a folder");
    let mut h = app(dir, Some("faulty"), 2, |s| {
        // 3e38 x 10 does not fit an f32.
        s.update_settings(|settings| {
            settings.duration = 0.5;
            settings.weights[0] = 10.0;
        });
        s.set_running(true);
    });
    let notices = breed_once(&mut h);
    assert!(
        notices.iter().any(|n| n.contains("too large to rank")),
        "{notices:?}"
    );
    let pop = h.state().session.population().expect("a population");
    assert_eq!(pop.individuals.len(), 12);
}
