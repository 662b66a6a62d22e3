//! `cet gui --screenshot` in a real window under Xvfb (software OpenGL).

use std::process::Command;

use cet_e2e::{arg, artifacts, build_faulty_plugin, copy_shipped_plugins, ApiChange};

/// Runs the real window under Xvfb for a few frames with these arguments
/// after `gui` and returns its screenshot's path (in `dir`).
fn run_window(dir: &std::path::Path, name: &str, args: &[&str]) -> std::path::PathBuf {
    run_window_with(dir, &artifacts().dir, name, args, 20)
}

/// [`run_window`] over the plugins of `plugins`, for `frames` frames.
fn run_window_with(
    dir: &std::path::Path,
    plugins: &std::path::Path,
    name: &str,
    args: &[&str],
    frames: u32,
) -> std::path::PathBuf {
    let shot = dir.join(format!("{name}.png"));
    let runtime = dir.join("xdg");
    std::fs::create_dir_all(&runtime).unwrap();
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x900x24"])
        .arg(&artifacts().cet)
        .args(["--plugins-only", "--plugins", arg(plugins)])
        .arg("gui")
        .args(args)
        .args(["--frames", &frames.to_string(), "--screenshot", arg(&shot)])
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
fn the_real_window_survives_a_species_that_crashes_and_keeps_its_population() {
    let dir = tempfile::tempdir().unwrap();
    let lib = build_faulty_plugin("xvfb-segv-step", "segv-step", ApiChange::None);
    let plugins = lib.parent().expect("a folder");
    copy_shipped_plugins(plugins);
    // 300 frames: the big dots crash their process after half a second.
    let args = ["--species", "faulty", "--seed", "3", "--fresh"];
    let shot = run_window_with(dir.path(), plugins, "crash", &args, 300);
    assert!(shot.exists(), "the window ran to its screenshot");
    let saved = std::fs::read_to_string(dir.path().join("data/cet/session/faulty.toml"))
        .expect("the faulty species' population is saved on quit");
    assert_eq!(saved.matches("[[individual]]").count(), 12, "{saved}");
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

/// The picture `cet export` paints for an individual matches the real
/// window's picture of it: the same population file in both, the window's
/// picture cut out of its screenshot where the window says it painted it.
#[test]
fn an_exported_picture_looks_like_the_window() {
    let dir = tempfile::tempdir().unwrap();
    let plugins = arg(&artifacts().dir);
    let pop = dir.path().join("pop.toml");
    cet_e2e::cet_ok(&[
        "--plugins-only",
        "--plugins",
        plugins,
        "evolve",
        "--species",
        "tree",
        "--population",
        "12",
        "--generations",
        "0",
        "--seed",
        "0",
        "--out",
        arg(&pop),
    ]);
    let shot = run_window(
        dir.path(),
        "trees",
        &["--species", "tree", "--init", arg(&pop)],
    );
    let cells: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shot.with_extension("cells.json")).unwrap())
            .unwrap();
    let window = image::open(&shot).unwrap().to_rgb8();
    let mut compared = 0;
    for index in [1usize, 4, 7] {
        let rect: Vec<f64> = cells["pictures"][index]
            .as_array()
            .expect("the window painted this individual")
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let (x0, y0) = (rect[0].ceil() as u32, rect[1].ceil() as u32);
        let (x1, y1) = (rect[2].floor() as u32, rect[3].floor() as u32);
        let (w, h) = (x1 - x0, y1 - y0);
        let out = dir.path().join(format!("tree-{index}.png"));
        cet_e2e::cet_ok(&[
            "--plugins-only",
            "--plugins",
            plugins,
            "export",
            "--species",
            "tree",
            "--init",
            arg(&pop),
            "--individual",
            &index.to_string(),
            "--seconds",
            "0.5",
            "--size",
            &format!("{w}x{h}"),
            "--out",
            arg(&out),
        ]);
        let exported = image::open(&out).unwrap().to_rgb8();
        assert_eq!(exported.dimensions(), (w, h));
        // Leave out the window's own marks over the picture: the id tag and
        // the genes button along the top, the pin and the best badge along
        // the bottom, the border (gold on the best) at the edges.
        let (mut diff, mut n) = (0u64, 0u64);
        let (mut ink_window, mut ink_export, mut ink_both) = (0u32, 0u32, 0u32);
        let backdrop = exported.get_pixel(w / 2, h - 6).0;
        let inked = |p: [u8; 3]| p.iter().zip(backdrop).any(|(a, b)| a.abs_diff(b) > 40);
        for y in 24..h - 24 {
            for x in 4..w - 4 {
                let a = window.get_pixel(x0 + x, y0 + y).0;
                let b = exported.get_pixel(x, y).0;
                diff += a
                    .iter()
                    .zip(b)
                    .map(|(p, q)| u64::from(p.abs_diff(q)))
                    .sum::<u64>();
                n += 3;
                let (ia, ib) = (inked(a), inked(b));
                ink_window += u32::from(ia);
                ink_export += u32::from(ib);
                ink_both += u32::from(ia && ib);
            }
        }
        let mean = diff as f64 / n as f64;
        assert!(
            mean < 4.0,
            "#{index}: mean channel difference {mean:.2} of 255"
        );
        if ink_window > 50 {
            let overlap = f64::from(ink_both) / f64::from(ink_window.max(ink_export));
            assert!(
                overlap > 0.6,
                "#{index}: the drawings overlap {overlap:.2} ({ink_window} vs {ink_export} pixels)"
            );
            compared += 1;
        }
    }
    assert!(compared >= 2, "too few trees had ink to compare");
}
