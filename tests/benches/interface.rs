//! `cargo bench -p cet-e2e --bench interface`: the interface's frame time with
//! 12 and with 100 visible individuals of every species built, measured by
//! driving the real app through egui_kittest (stepping, plugin drawing, egui
//! layout and tessellation-free painting; no GPU rasterisation). Prints
//! figures; asserts nothing about time. Species ids after `--` measure only
//! those.

use std::time::Instant;

use cet::{
    plugin::{Catalog, PluginPath},
    ui::{CetApp, GuiOptions},
};
use eframe::egui;
use egui_kittest::Harness;

fn main() {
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
    println!("interface frame time (ms per frame, mean of 120 frames after 30 of warm-up)");
    println!("{:<16} {:>10} {:>10}", "species", "12", "100");
    // `cargo bench --bench interface -- sine swarm` measures only those.
    let only: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    for id in ids {
        if !only.is_empty() && !only.contains(&id) {
            continue;
        }
        let mut cells = Vec::new();
        for n in [12usize, 100] {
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
            h.run_steps(30);
            let start = Instant::now();
            h.run_steps(120);
            cells.push(start.elapsed().as_secs_f64() * 1000.0 / 120.0);
        }
        println!("{id:<16} {:>10.2} {:>10.2}", cells[0], cells[1]);
    }
}
