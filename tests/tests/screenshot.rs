//! `cet gui --screenshot` in a real window under Xvfb (software OpenGL).

use std::process::Command;

use cet_e2e::{arg, artifacts};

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
