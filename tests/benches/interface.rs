//! `cargo bench -p cet-e2e --bench interface`: the interface's frame time with
//! 12 and with 100 visible individuals of every species built, measured by
//! driving the real app through egui_kittest (stepping, plugin drawing, egui
//! layout and tessellation-free painting; no GPU rasterisation), first with
//! the plugins in this process, then isolated (each species' windows
//! stepped and drawn by its own process, as `cet gui` runs by default; the
//! bench runs itself again for that, since isolation is set per process).
//! Frames are paced at 60 a second, as on a screen, because an isolated
//! species' process works beside the interface thread: the figure is the
//! interface thread's time per frame, and `drawn` says how many frames'
//! drawings arrived from the species' process in time. Prints figures;
//! asserts nothing about time. Species ids after `--` measure only those.

use std::{
    process::Command,
    time::{Duration, Instant},
};

use cet::{
    plugin::{Catalog, PluginPath},
    ui::{CetApp, GuiOptions},
};
use eframe::egui;
use egui_kittest::Harness;

/// The flag the bench runs itself again with, to measure isolated.
const ISOLATED: &str = "--isolated";

/// Frames measured, after as many again of warm-up.
const FRAMES: u32 = 120;

/// A frame's time on a 60 Hz screen.
const FRAME: Duration = Duration::from_micros(16_667);

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let only: Vec<String> = args
        .iter()
        .filter(|a| !a.starts_with('-'))
        .cloned()
        .collect();
    if args.iter().any(|a| a == ISOLATED) {
        let binary = cet_e2e::artifacts().cet.clone();
        cet::plugin::parent::enable(binary, cet::plugin::parent::DEFAULT_MEMORY_LIMIT_MB);
        for row in measure(&only) {
            println!("{row}");
        }
        return;
    }
    let here = measure(&only);
    let isolated = Command::new(std::env::current_exe().expect("the bench's path"))
        .arg(ISOLATED)
        .args(&only)
        .output()
        .expect("the bench runs itself isolated");
    let isolated: Vec<Row> = String::from_utf8_lossy(&isolated.stdout)
        .lines()
        .filter_map(Row::parse)
        .collect();
    println!(
        "interface frame time (ms of the interface thread per frame, mean of {FRAMES} frames \
         at 60 Hz after {FRAMES} of warm-up)"
    );
    println!(
        "{:<16} {:>8} {:>8} {:>10} {:>10} {:>12} {:>8}",
        "species", "12", "100", "12 isol.", "100 isol.", "100: +ms", "drawn"
    );
    for row in here {
        let Some(iso) = isolated.iter().find(|r| r.id == row.id) else {
            println!(
                "{:<16} {:>8.2} {:>8.2}   (isolated run missing)",
                row.id, row.ms[0], row.ms[1]
            );
            continue;
        };
        println!(
            "{:<16} {:>8.2} {:>8.2} {:>10.2} {:>10.2} {:>+12.2} {:>8.2}",
            row.id,
            row.ms[0],
            row.ms[1],
            iso.ms[0],
            iso.ms[1],
            iso.ms[1] - row.ms[1],
            iso.drawn[1],
        );
    }
    println!(
        "drawn: frames of the 100 windows' drawings that arrived per interface frame, \
         isolated (1.00: every frame)"
    );
}

/// One species' figures: ms per frame and drawings per frame, at 12 and 100.
struct Row {
    id: String,
    ms: [f64; 2],
    drawn: [f64; 2],
}

impl Row {
    fn parse(line: &str) -> Option<Row> {
        let mut words = line.split_whitespace();
        let id = words.next()?.to_owned();
        let mut v = [0.0; 4];
        for x in &mut v {
            *x = words.next()?.parse().ok()?;
        }
        Some(Row {
            id,
            ms: [v[0], v[1]],
            drawn: [v[2], v[3]],
        })
    }
}

impl std::fmt::Display for Row {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} {} {} {}",
            self.id, self.ms[0], self.ms[1], self.drawn[0], self.drawn[1]
        )
    }
}

/// Runs `frames` frames at 60 Hz and returns the time spent in them.
fn paced(h: &mut Harness<'static, CetApp>, frames: u32) -> Duration {
    let mut busy = Duration::ZERO;
    for _ in 0..frames {
        let start = Instant::now();
        h.run_steps(1);
        let took = start.elapsed();
        busy += took;
        if let Some(rest) = FRAME.checked_sub(took) {
            std::thread::sleep(rest);
        }
    }
    busy
}

fn measure(only: &[String]) -> Vec<Row> {
    let packages = cet_e2e::species_packages();
    let mut dirs = Vec::new();
    for p in &packages {
        let lib = cet_e2e::plugin(p);
        if let Some(d) = lib.parent() {
            dirs.push(d.to_path_buf());
        }
    }
    dirs.dedup();
    let ids: Vec<String> = Catalog::load(&PluginPath::only(&dirs))
        .species()
        .iter()
        .map(|s| s.id().to_owned())
        .collect();
    let mut rows = Vec::new();
    for id in ids {
        if !only.is_empty() && !only.contains(&id) {
            continue;
        }
        let mut row = Row {
            id: id.clone(),
            ms: [0.0; 2],
            drawn: [0.0; 2],
        };
        for (k, n) in [12usize, 100].into_iter().enumerate() {
            let path = PluginPath::only(&dirs);
            let catalog = Catalog::load(&path);
            let options = GuiOptions {
                species: Some(id.clone()),
                ..GuiOptions::default()
            };
            let mut session = cet::ui::session(catalog, path, &options).expect("session");
            session.update_settings(|s| s.population_size = n);
            let app = CetApp::new(session);
            let mut h = Harness::builder()
                .with_size(egui::vec2(1600.0, 1000.0))
                .with_step_dt(1.0 / 60.0)
                .build_eframe(move |_cc| app);
            paced(&mut h, FRAMES);
            let drawn = h.state().session.frames_drawn();
            row.ms[k] = paced(&mut h, FRAMES).as_secs_f64() * 1000.0 / f64::from(FRAMES);
            row.drawn[k] = (h.state().session.frames_drawn() - drawn) as f64 / f64::from(FRAMES);
        }
        rows.push(row);
    }
    rows
}
