//! `cet gui --screenshot` in a real window under Xvfb (software OpenGL).

use std::process::Command;

use cet_e2e::{arg, artifacts};

/// Runs the real window under Xvfb for a few frames with these arguments
/// after `gui` and returns its screenshot's path (in `dir`).
fn run_window(dir: &std::path::Path, name: &str, args: &[&str]) -> std::path::PathBuf {
    let shot = dir.join(format!("{name}.png"));
    let runtime = dir.join("xdg");
    std::fs::create_dir_all(&runtime).unwrap();
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x900x24"])
        .arg(&artifacts().cet)
        .args(["--plugins-only", "--plugins", arg(&artifacts().dir)])
        .arg("gui")
        .args(args)
        .args(["--frames", "20", "--screenshot", arg(&shot)])
        .env("XDG_RUNTIME_DIR", &runtime)
        .env("XDG_DATA_HOME", dir.join("data"))
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("xvfb-run runs");
    assert!(
        out.status.success(),
        "cet gui failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    shot
}

#[test]
fn the_real_window_saves_its_session_and_finds_it_after_a_restart() {
    let dir = tempfile::tempdir().unwrap();
    // The default folder, under XDG_DATA_HOME.
    let folder = dir.path().join("data/cet/session");
    run_window(dir.path(), "first", &["--species", "tree", "--seed", "1"]);
    let first = std::fs::read_to_string(folder.join("tree.toml")).expect("tree saved on quit");
    // Restarted with another seed: the population is restored, not new.
    run_window(dir.path(), "second", &["--seed", "2"]);
    let second = std::fs::read_to_string(folder.join("tree.toml")).unwrap();
    assert_eq!(first, second);
    let session = std::fs::read_to_string(folder.join("session.toml")).unwrap();
    assert!(session.contains("shown = \"tree\""), "{session}");
    // --fresh starts anew (and saves over it).
    run_window(
        dir.path(),
        "third",
        &["--seed", "2", "--fresh", "--species", "tree"],
    );
    let third = std::fs::read_to_string(folder.join("tree.toml")).unwrap();
    assert_ne!(first, third);
}

#[test]
fn the_window_renders_a_non_blank_screenshot() {
    let xvfb = Command::new("xvfb-run").arg("--help").output();
    assert!(
        xvfb.is_ok(),
        "xvfb-run is missing: run scripts/install-gui-deps.sh (the README's test command does)"
    );
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("window.png");
    let runtime = dir.path().join("xdg");
    std::fs::create_dir(&runtime).unwrap();
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x900x24"])
        .arg(&artifacts().cet)
        .args(["--plugins-only", "--plugins", arg(&artifacts().dir)])
        .args([
            "gui",
            "--species",
            "tree",
            "--frames",
            "20",
            "--screenshot",
            arg(&shot),
        ])
        .env("XDG_RUNTIME_DIR", &runtime)
        .env("XDG_DATA_HOME", dir.path().join("data"))
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("xvfb-run runs");
    assert!(
        out.status.success(),
        "cet gui failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let image = image::open(&shot).expect("a PNG was written").to_rgba8();
    assert!(
        image.width() >= 1000 && image.height() >= 600,
        "{}x{}",
        image.width(),
        image.height()
    );
    // Not blank: many distinct colours (panels, text, twelve trees).
    let mut colours: Vec<[u8; 4]> = image.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 200,
        "only {} colours: a blank window?",
        colours.len()
    );
    // Trees are green: their leaves must be on screen.
    let green = image
        .pixels()
        .filter(|p| {
            let [r, g, b, _] = p.0.map(i32::from);
            g > 120 && g > r + 40 && g > b + 40
        })
        .count();
    assert!(green > 500, "only {green} green pixels: no trees drawn?");
}
