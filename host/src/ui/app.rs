//! The eframe application: panels around a grid of animated windows, laid out
//! after the thesis' figure 13. All decisions live in [`Session`]; this module
//! only draws it and turns mouse input into its calls.

use std::{
    collections::{BTreeSet, HashMap},
    path::PathBuf,
    sync::{Arc, Mutex},
};

use eframe::egui::{self, Color32, PointerButton, Rect, RichText, Sense, Stroke, Vec2};
use glam::Vec3;
use phenotype_api::{
    Capabilities, DrawList, FitnessSense, Gesture, GestureAlgorithm, GesturePoint, Point3, ViewKind,
};

use super::{
    file_dialog::{FileDialog, Purpose},
    render::{self, Camera, Projection},
    session::{Session, MAX_INTERFACE_POPULATION},
};
use crate::{
    explore::Progress,
    export::{Format, Options, Timing},
    plugin::DrawLimits,
    view,
};

/// Width of the fitness thermometer at each window's left, in points.
const THERMOMETER: f32 = 9.0;

/// What the window shows besides the session: per-window buffers, cameras,
/// open genome panels, tools and dialogs.
pub struct CetApp {
    /// The interface state and logic.
    pub session: Session,
    cells: Vec<Cell>,
    /// Per species, each window's 3D camera.
    cameras: HashMap<String, Vec<Camera>>,
    /// Orbiting or zooming one 3D window moves every window's camera.
    cameras_together: bool,
    genomes: BTreeSet<usize>,
    asexual_tool: bool,
    gesture_tool: bool,
    gesture_algorithm: GestureAlgorithm,
    stroke: Option<StrokeInProgress>,
    dialog: Option<FileDialog>,
    /// The export settings of the genome windows, and the individual the
    /// open Export dialog is for.
    export: ExportChoice,
    export_index: Option<usize>,
    /// Whether the help window is open.
    help: bool,
    /// The descriptors the Explore map shows across and up.
    explore_axes: (usize, usize),
    /// The elite last hovered on the Explore map, running live.
    preview: Option<Preview>,
    limits: DrawLimits,
    screenshot: Option<Screenshot>,
    frame: u64,
    last_rescan: f64,
}

/// An explored elite running live beside the map.
struct Preview {
    id: u64,
    phenotype: Option<crate::plugin::Phenotype>,
    fault: Option<String>,
    list: DrawList,
    scratch: Vec<glam::Vec2>,
    target: Option<Vec3>,
    accumulator: f32,
}

/// The help window's lines: what, and how.
const HELP: &[(&str, &str)] = &[
    (
        "Rate",
        "hold the mouse in a window, or drag its thermometer (left edge)",
    ),
    (
        "New generation",
        "breed from your ratings (none: equal chances; one: asexual)",
    ),
    (
        "Asexual parent",
        "then click a window: its variations become the next generation",
    ),
    (
        "Genes",
        "a window's genes button: every gene in its own units, and Export…",
    ),
    (
        "Start evolution",
        "the fitness functions breed a generation at each clock's end",
    ),
    (
        "Background",
        "evolve without drawing on every core; click anywhere to stop",
    ),
    (
        "Draw gesture",
        "then drag in a window: characters learn to follow the stroke",
    ),
    (
        "3D windows",
        "right-drag to orbit the camera, scroll to zoom",
    ),
    ("Ctrl+Z", "undo (generations, resets, loads, gene changes)"),
    ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
    (
        "Ctrl+Q",
        "quit; the session is saved and comes back next time",
    ),
    ("F1", "this help"),
];

/// What the genome windows' Export... writes.
#[derive(Debug, Clone, Copy)]
struct ExportChoice {
    format: Format,
    seconds: f32,
    width: u32,
    height: u32,
}

impl Default for ExportChoice {
    fn default() -> Self {
        Self {
            format: Format::Gif,
            seconds: 5.0,
            width: 480,
            height: 360,
        }
    }
}

/// Height of the controls' fitness graph, in points.
const GRAPH_HEIGHT: f32 = 120.0;

/// Frames per second of exports from the window.
const EXPORT_FPS: f32 = 25.0;

/// How often the plugin folders are looked at, in seconds.
const RESCAN_SECONDS: f64 = 2.0;

/// What the controls panel needs of the species' state each frame.
struct Controls {
    settings: crate::engine::Settings,
    running: bool,
}

/// A gesture being drawn into window `cell`, on its view plane.
struct StrokeInProgress {
    cell: usize,
    started: f64,
    origin: Vec3,
    right: Vec3,
    up: Vec3,
    points: Vec<GesturePoint>,
}

/// A window's reused draw buffer and the point its 3D camera follows.
struct Cell {
    list: DrawList,
    /// Projected points, reused from frame to frame.
    scratch: Vec<glam::Vec2>,
    /// Where the picture was painted last, in points.
    picture: Option<Rect>,
    target: Option<Vec3>,
    /// Set when the last frame had to be capped.
    warning: Option<String>,
}

/// `cet gui --screenshot`: after `frames` frames, capture and exit.
struct Screenshot {
    path: PathBuf,
    frames: u64,
    requested: bool,
    image: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
    saved: Option<Result<(), String>>,
}

impl CetApp {
    /// The application over a session.
    pub fn new(session: Session) -> Self {
        Self {
            session,
            cells: Vec::new(),
            cameras: HashMap::new(),
            cameras_together: false,
            genomes: BTreeSet::new(),
            asexual_tool: false,
            gesture_tool: false,
            gesture_algorithm: GestureAlgorithm::DIRECTION_SPEED,
            stroke: None,
            dialog: None,
            export: ExportChoice::default(),
            export_index: None,
            help: false,
            explore_axes: (0, 1),
            preview: None,
            limits: DrawLimits::default(),
            screenshot: None,
            frame: 0,
            last_rescan: 0.0,
        }
    }

    /// Captures the window after `frames` frames into a PNG at `path`, then
    /// closes it.
    pub fn with_screenshot(mut self, path: PathBuf, frames: u64) -> Self {
        self.screenshot = Some(Screenshot {
            path,
            frames: frames.max(1),
            requested: false,
            image: Arc::new(Mutex::new(None)),
            saved: None,
        });
        self
    }

    /// The screenshot's outcome, once written.
    pub fn screenshot_result(&self) -> Option<&Result<(), String>> {
        self.screenshot.as_ref().and_then(|s| s.saved.as_ref())
    }

    /// Ctrl+Z undoes, Ctrl+Shift+Z and Ctrl+Y redo (unless a text field
    /// has the keyboard, where they edit text).
    fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::F1)) {
            self.help = !self.help;
        }
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let redo_y = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Y);
        let redo_z = egui::KeyboardShortcut::new(
            egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
            egui::Key::Z,
        );
        let undo = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Z);
        // The longer shortcut first: Ctrl+Shift+Z also matches Ctrl+Z.
        let (redo, undo) = ctx.input_mut(|i| {
            let redo = i.consume_shortcut(&redo_z) || i.consume_shortcut(&redo_y);
            (redo, i.consume_shortcut(&undo))
        });
        if redo && self.session.redo() || undo && self.session.undo() {
            self.genomes.clear();
        }
    }

    fn rescan(&mut self) {
        let report = self.session.rescan_plugins();
        if !report.replaced.is_empty() {
            self.genomes.clear();
            self.cells.clear();
        }
    }

    /// The whole frame.
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.frame += 1;
        let dt = ctx.input(|i| i.stable_dt).clamp(0.0, 0.1);
        if self.session.background_running() {
            // Any click anywhere stops background evolution.
            if ctx.input(|i| i.pointer.any_pressed()) {
                self.session.stop_background();
            }
        }
        self.session.tick(dt);
        self.shortcuts(&ctx);
        // Watch the plugin folders: a plugin dropped in (or rebuilt) appears
        // without a restart.
        let now = ctx.input(|i| i.time);
        if now - self.last_rescan >= RESCAN_SECONDS && !self.session.background_running() {
            self.last_rescan = now;
            self.rescan();
        }

        egui::Panel::top("status").show(ui, |ui| self.status_bar(ui));
        egui::Panel::left("species")
            .resizable(true)
            .default_size(230.0)
            .show(ui, |ui| self.species_panel(ui));
        egui::Panel::right("controls")
            .resizable(true)
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls_panel(ui));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            if self.session.background_running() {
                self.background_view(ui);
            } else if self.session.exploring() {
                self.explore_view(ui);
            } else {
                self.grid(ui, dt);
            }
        });
        self.genome_windows(&ctx);
        self.help_window(&ctx);
        self.file_dialog(&ctx);
        self.handle_screenshot(&ctx);
        ctx.request_repaint();
    }

    /// The help window: what the mouse and the keys do.
    fn help_window(&mut self, ctx: &egui::Context) {
        let mut open = self.help;
        egui::Window::new("Help")
            .open(&mut open)
            .resizable(false)
            .default_width(420.0)
            .show(ctx, |ui| {
                egui::Grid::new("help").num_columns(2).striped(true).show(ui, |ui| {
                    for (what, how) in HELP {
                        ui.label(RichText::new(*what).strong());
                        ui.label(*how);
                        ui.end_row();
                    }
                });
                ui.separator();
                ui.weak("The README and PHENOTYPES.md explain the species, the command line and how to write a species.");
            });
        self.help = open;
    }

    fn status_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.heading("Character Evolution Tool");
            if ui
                .small_button("?")
                .on_hover_text("Help: what the mouse and the keys do (F1)")
                .clicked()
            {
                self.help = !self.help;
            }
            ui.separator();
            match (self.session.species(), self.session.population()) {
                (Some(s), Some(p)) => {
                    ui.label(RichText::new(s.manifest().name.as_str()).strong());
                    // During Background the shown population is the one it
                    // started from: report the generation it has reached.
                    let generation = if self.session.background_running() {
                        self.session
                            .state()
                            .and_then(|st| st.history.last())
                            .map_or(p.generation, |h| h.generation + 1)
                    } else {
                        p.generation
                    };
                    ui.label(format!("generation {generation}"));
                    ui.label(format!("{} individuals", p.len()));
                }
                _ => {
                    ui.label("no species loaded");
                }
            }
            if let Some(left) = self.session.countdown() {
                ui.separator();
                ui.label(
                    RichText::new(format!("evolving: next generation in {left:.1} s"))
                        .color(Color32::LIGHT_GREEN),
                );
            }
            if self.asexual_tool {
                ui.separator();
                ui.label(RichText::new("asexual parent: click a window").color(Color32::GOLD));
            }
            if self.gesture_tool {
                ui.separator();
                ui.label(
                    RichText::new("gesture: drag a stroke in any window").color(Color32::GOLD),
                );
            }
            if self
                .session
                .species()
                .is_some_and(|s| s.manifest().view.kind == ViewKind::SPACE)
            {
                ui.separator();
                ui.weak("right-drag a window to orbit, scroll to zoom");
                ui.checkbox(&mut self.cameras_together, "all windows")
                    .on_hover_text("Orbit and zoom every window's camera together");
            }
        });
        // The message row is always there and one line high, so a message
        // never moves the windows under the mouse; the whole text is in its
        // tooltip.
        ui.horizontal(|ui| {
            ui.set_min_height(ui.spacing().interact_size.y);
            match self.session.notices().last().cloned() {
                Some(last) => {
                    let color = if last.error {
                        Color32::from_rgb(255, 120, 110)
                    } else {
                        Color32::LIGHT_BLUE
                    };
                    if ui.small_button("dismiss").clicked() {
                        self.session.clear_notices();
                    }
                    ui.add(egui::Label::new(RichText::new(&last.text).color(color)).truncate())
                        .on_hover_text(&last.text);
                }
                None => {
                    ui.weak(
                        "Hold the mouse in a window to rate it · Ctrl+Z undoes, Ctrl+Shift+Z redoes",
                    );
                }
            }
        });
    }

    fn species_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Species");
        let current = self.session.current_index();
        let names: Vec<String> = self
            .session
            .catalog()
            .species()
            .iter()
            .map(|s| s.manifest().name.to_string())
            .collect();
        let mut chosen = None;
        for (i, name) in names.iter().enumerate() {
            if ui.selectable_label(current == Some(i), name).clicked() {
                chosen = Some(i);
            }
        }
        if let Some(i) = chosen {
            if Some(i) != current {
                self.genomes.clear();
                self.asexual_tool = false;
                self.session.select(i);
            }
        }
        ui.separator();
        if let Some(s) = self.session.species() {
            let m = s.manifest();
            // One scroll position per species: a new explanation starts at
            // its top.
            egui::ScrollArea::vertical()
                .id_salt(("explanation", m.id.as_str()))
                .max_height(ui.available_height() * 0.6)
                .show(ui, |ui| {
                    ui.label(RichText::new(m.name.as_str()).strong());
                    ui.label(m.explanation.as_str());
                    ui.add_space(4.0);
                    ui.weak(format!("{} genes · version {}", m.genes.len(), m.version));
                });
        }
        ui.separator();
        let mut rescan = false;
        let catalog = self.session.catalog();
        let problems = catalog.errors().iter().filter(|e| !e.is_note()).count();
        let header = format!(
            "Plugins ({} loaded, {} problems)",
            catalog.species().len() + catalog.fitness_plugins().len(),
            problems
        );
        egui::CollapsingHeader::new(header)
            .id_salt("plugins")
            .default_open(problems > 0)
            .show(ui, |ui| {
                if ui
                    .button("Rescan plugins")
                    .on_hover_text("The plugin folders are also watched every two seconds")
                    .clicked()
                {
                    rescan = true;
                }
                for s in catalog.species() {
                    ui.label(s.id().to_owned())
                        .on_hover_text(s.origin().to_string());
                    // What this host could not honour in a newer plugin.
                    for n in s.notes() {
                        ui.label(RichText::new(n).color(Color32::GRAY).small());
                    }
                }
                for p in catalog.fitness_plugins() {
                    let m = p.manifest();
                    let applies: Vec<&str> = catalog
                        .species()
                        .iter()
                        .filter(|s| s.fitness_plugins().iter().any(|a| a.plugin.id() == p.id()))
                        .map(|s| s.id())
                        .collect();
                    ui.label(format!("{} (fitness)", p.id()))
                        .on_hover_text(format!(
                            "{}\n{}\napplies to: {}\n{}",
                            m.name,
                            m.explanation,
                            if applies.is_empty() {
                                "no loaded species".to_owned()
                            } else {
                                applies.join(", ")
                            },
                            p.origin().display()
                        ));
                }
                for e in catalog.errors() {
                    let color = if e.is_note() {
                        Color32::GRAY
                    } else {
                        Color32::from_rgb(255, 120, 110)
                    };
                    ui.label(
                        RichText::new(format!("{}: {}", e.path.display(), e.reason))
                            .color(color)
                            .small(),
                    );
                }
            });
        if rescan {
            self.rescan();
        }
    }

    fn controls_panel(&mut self, ui: &mut egui::Ui) {
        let Some(species) = self.session.species().cloned() else {
            ui.label("Load a species plugin to begin.");
            return;
        };
        // Settings and flags only: the history can be long, and this runs
        // every frame.
        let Some(state) = self.session.state().map(|st| Controls {
            settings: st.settings.clone(),
            running: st.running,
        }) else {
            return;
        };
        let m = species.manifest();

        ui.heading("Darwin");
        let mut s = state.settings.clone();
        ui.add(
            egui::Slider::new(&mut s.population_size, 1..=MAX_INTERFACE_POPULATION)
                .text("Population"),
        );
        ui.add(egui::Slider::new(&mut s.mutation_rate, 0.0..=1.0).text("Mutation rate"));
        ui.add(egui::Slider::new(&mut s.duration, 0.5..=60.0).text("Clock (s)"))
            .on_hover_text("The biological clock: seconds each generation lives before the engine evaluates it");
        if !m.fitness.is_empty() {
            ui.label(RichText::new("Fitness weights").strong());
            // Where each term after the species' own comes from.
            let own = species.own_fitness_count();
            let sources: Vec<String> = species
                .fitness_plugins()
                .iter()
                .flat_map(|a| {
                    let p = &a.plugin;
                    let source =
                        format!("\n(fitness plugin `{}`, {})", p.id(), p.origin().display());
                    std::iter::repeat_n(source, p.manifest().functions.len())
                })
                .collect();
            for (i, f) in m.fitness.iter().enumerate() {
                if i == own {
                    ui.label(RichText::new("From fitness plugins").small().weak())
                        .on_hover_text(
                            "Fitness functions from fitness plugins that apply to this species; \
                             0 leaves them out",
                        );
                }
                let doc = match i.checked_sub(own).and_then(|k| sources.get(k)) {
                    Some(source) => format!("{}{source}", f.doc),
                    None => f.doc.to_string(),
                };
                let (tag, color) = if f.sense == FitnessSense::PENALTY {
                    ("penalty", Color32::from_rgb(255, 130, 110))
                } else {
                    ("reward", Color32::from_rgb(130, 220, 130))
                };
                ui.horizontal(|ui| {
                    ui.label(RichText::new(tag).color(color).small());
                    if let Some(w) = s.weights.get_mut(i) {
                        ui.add(egui::Slider::new(w, 0.0..=5.0).text(f.label.as_str()))
                            .on_hover_text(doc);
                    }
                });
            }
        }
        // Novelty, for species that say what their behaviour is.
        if !m.descriptors.is_empty() && m.fitness_index(crate::explore::novelty::ID).is_none() {
            if species.own_fitness_count() < m.fitness.len() {
                ui.label(RichText::new("From the tool").small().weak());
            }
            ui.horizontal(|ui| {
                ui.label(
                    RichText::new("reward")
                        .color(Color32::from_rgb(130, 220, 130))
                        .small(),
                );
                ui.add(egui::Slider::new(&mut s.novelty_weight, 0.0..=5.0).text("Novelty"))
                    .on_hover_text(
                        "Behaving unlike the generations before: the mean distance of an \
                         individual's behaviour to the 15 nearest seen so far",
                    );
            });
        }
        ui.add(egui::Slider::new(&mut s.user_weight, 0.0..=1.0).text("Your fitness weight"))
            .on_hover_text(
                "How much the fitness you give counts against the automatic fitness functions",
            );
        if s != state.settings {
            self.session.update_settings(|t| *t = s);
        }
        ui.horizontal(|ui| {
            let label = if state.running {
                "Stop evolution"
            } else {
                "Start evolution"
            };
            if ui.button(label).clicked() {
                self.session.set_running(!state.running);
            }
            if ui
                .button("Background")
                .on_hover_text(
                    "Evolve without drawing, as fast as possible; click anywhere to stop",
                )
                .clicked()
            {
                self.session.start_background();
            }
            if !m.descriptors.is_empty()
                && ui
                    .add_enabled(!self.session.exploring(), egui::Button::new("Explore"))
                    .on_hover_text(
                        "Quality-diversity search (MAP-Elites): keep the best individual of \
                         every kind of behaviour, shown as a map",
                    )
                    .clicked()
            {
                self.genomes.clear();
                self.session.start_explore();
            }
        });
        // Always there, so starting evolution moves nothing below it.
        match self.session.countdown() {
            Some(left) => {
                let frac = 1.0 - left / state.settings.duration.max(1e-3);
                ui.add(
                    egui::ProgressBar::new(frac).text(format!("next generation in {left:.1} s")),
                );
            }
            None => {
                ui.add(egui::ProgressBar::new(0.0).text("evolution stopped"));
            }
        }
        if ui
            .button("Reset population")
            .on_hover_text("New random genes for every individual")
            .clicked()
        {
            self.genomes.clear();
            self.session.reset_population();
        }
        // The graph is there from the start (empty until the first evaluated
        // generation), so that generation pushes nothing down.
        let empty = Vec::new();
        let history = self.session.state().map_or(&empty, |st| &st.history);
        fitness_plot(ui, history, GRAPH_HEIGHT);

        ui.separator();
        ui.heading("Creator");
        ui.label(
            RichText::new(
                "Hold the mouse in a window to raise its fitness; drag its thermometer to set it.",
            )
            .small(),
        );
        ui.horizontal(|ui| {
            if ui
                .button("New generation")
                .on_hover_text("Breed from the fitness you gave: none, equal chances; one, asexual")
                .clicked()
            {
                self.genomes.clear();
                self.session.new_generation();
            }
            if ui
                .selectable_label(self.asexual_tool, "Asexual parent")
                .on_hover_text("Then click a window: its variations become the next generation")
                .clicked()
            {
                self.asexual_tool = !self.asexual_tool;
            }
        });
        ui.horizontal(|ui| {
            let undo = self.session.undo_action();
            let redo = self.session.redo_action();
            let idle = !self.session.background_running();
            if ui
                .add_enabled(undo.is_some() && idle, egui::Button::new("Undo"))
                .on_hover_text(undo.map_or("Nothing to undo".to_owned(), |a| {
                    format!("Undo {a} (Ctrl+Z)")
                }))
                .clicked()
                && self.session.undo()
            {
                self.genomes.clear();
            }
            if ui
                .add_enabled(redo.is_some() && idle, egui::Button::new("Redo"))
                .on_hover_text(redo.map_or("Nothing to redo".to_owned(), |a| {
                    format!("Redo {a} (Ctrl+Shift+Z)")
                }))
                .clicked()
                && self.session.redo()
            {
                self.genomes.clear();
            }
        });

        // The gesture tool needs a tracked head; the species says whether it
        // has one.
        let tracks_head = species.has(Capabilities::HEAD);
        let has_gesture_term = m.fitness.iter().any(|f| f.id.as_str() == "gesture");
        if !tracks_head {
            self.gesture_tool = false;
        }
        ui.add_enabled_ui(tracks_head, |ui| ui.horizontal(|ui| {
            let draw = ui
                .selectable_label(self.gesture_tool, "Draw gesture")
                .on_hover_text("Then drag in any window: the characters learn to move like your stroke (its timing counts)");
            if draw.clicked() {
                self.gesture_tool = !self.gesture_tool;
                self.asexual_tool = false;
            }
            if state.settings.gesture.is_some() && ui.button("Clear gesture").clicked() {
                self.session.set_gesture(None);
            }
        }))
        .response
        .on_disabled_hover_text("This species tracks no head: there is nothing to follow a gesture");
        ui.add_enabled_ui(tracks_head, |ui| {
            ui.horizontal(|ui| {
                let folder = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
                let name = format!("{}-gesture.toml", species.id());
                if ui
                    .add_enabled(
                        state.settings.gesture.is_some(),
                        egui::Button::new("Save gesture…"),
                    )
                    .on_hover_text(
                        "Write the stroke to a file that `cet evolve --gesture` reads too",
                    )
                    .clicked()
                {
                    self.dialog = Some(FileDialog::new(
                        Purpose::SaveGesture,
                        folder.clone(),
                        name.clone(),
                    ));
                }
                if ui
                    .button("Load gesture…")
                    .on_hover_text("Read a stroke saved from here or written by hand")
                    .clicked()
                {
                    self.dialog = Some(FileDialog::new(Purpose::LoadGesture, folder, name));
                }
            })
        })
        .response
        .on_disabled_hover_text(
            "This species tracks no head: there is nothing to follow a gesture",
        );
        ui.horizontal(|ui| {
            ui.label("Compare by");
            let before = self.gesture_algorithm;
            ui.selectable_value(
                &mut self.gesture_algorithm,
                GestureAlgorithm::DIRECTION_SPEED,
                "direction & speed",
            );
            ui.selectable_value(
                &mut self.gesture_algorithm,
                GestureAlgorithm::ABSOLUTE_DISTANCE,
                "distance",
            );
            if before != self.gesture_algorithm {
                if let Some(mut g) = state.settings.gesture.clone() {
                    g.algorithm = self.gesture_algorithm;
                    self.session.set_gesture(Some(g));
                }
            }
        });
        if state.settings.gesture.is_some() && !has_gesture_term {
            ui.label(
                RichText::new("This species has no gesture fitness: the stroke is only shown.")
                    .small()
                    .weak(),
            );
        }

        ui.separator();
        ui.heading("Files");
        ui.horizontal(|ui| {
            let name = format!("{}.toml", species.id());
            let folder = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
            if ui.button("Save population…").clicked() {
                self.dialog = Some(FileDialog::new(Purpose::Save, folder.clone(), name.clone()));
            }
            if ui.button("Load population…").clicked() {
                self.dialog = Some(FileDialog::new(Purpose::Load, folder, name));
            }
        });
    }

    fn grid(&mut self, ui: &mut egui::Ui, dt: f32) {
        let Some(species) = self.session.species().cloned() else {
            ui.centered_and_justified(|ui| {
                ui.label("No species is loaded. See the Plugins panel for why.");
            });
            return;
        };
        if self.session.quarantined() {
            ui.centered_and_justified(|ui| {
                ui.label(RichText::new("This species is quarantined after repeated faults. Reset or load a population to try again.").color(Color32::from_rgb(255, 120, 110)));
            });
            return;
        }
        let view = species.manifest().view;
        let camera_key = species.id().to_owned();
        let n = self.session.live().len().min(MAX_INTERFACE_POPULATION);
        let mut cameras = self.cameras.remove(&camera_key).unwrap_or_default();
        if cameras.len() < n {
            cameras.resize(n, Camera::for_view(&view));
        }
        if self.cells.len() != n {
            self.cells.resize_with(n, || Cell {
                list: DrawList::new(),
                scratch: Vec::new(),
                picture: None,
                target: None,
                warning: None,
            });
        }
        let area = ui.available_rect_before_wrap();
        let (cols, size) = grid_layout(area.size(), n, 8.0);
        let ids: Vec<u64> = self
            .session
            .population()
            .map(|p| p.individuals.iter().map(|i| i.id).collect())
            .unwrap_or_default();
        for i in 0..n {
            let (row, col) = (i / cols, i % cols);
            let min =
                area.min + Vec2::new(col as f32 * (size.x + 8.0), row as f32 * (size.y + 8.0));
            let rect = Rect::from_min_size(min, size);
            let id = ids.get(i).copied().unwrap_or(i as u64);
            let before = cameras[i];
            self.cell(ui, i, id, rect, &view, &mut cameras[i], dt);
            if self.cameras_together && cameras[i] != before {
                let moved = cameras[i];
                cameras.iter_mut().for_each(|c| *c = moved);
            }
        }
        self.cameras.insert(camera_key, cameras);
    }

    /// The 3D camera of window `index` of species `species`, once shown.
    pub fn camera(&self, species: &str, index: usize) -> Option<Camera> {
        self.cameras.get(species)?.get(index).copied()
    }

    /// Makes orbiting one window move every window's camera (or not).
    pub fn set_cameras_together(&mut self, together: bool) {
        self.cameras_together = together;
    }

    #[allow(clippy::too_many_arguments)]
    fn cell(
        &mut self,
        ui: &mut egui::Ui,
        i: usize,
        id: u64,
        rect: Rect,
        view: &phenotype_api::View,
        camera: &mut Camera,
        dt: f32,
    ) {
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        response.widget_info(|| {
            egui::WidgetInfo::labeled(egui::Role::Canvas, true, format!("individual {i}"))
        });
        let painter = ui.painter_at(rect);
        let dark = ui.visuals().dark_mode;
        let background = if dark {
            Color32::from_gray(24)
        } else {
            Color32::from_gray(250)
        };
        painter.rect_filled(rect, 4.0, background);
        let thermo = Rect::from_min_max(rect.min, egui::pos2(rect.min.x + THERMOMETER, rect.max.y));
        let picture = Rect::from_min_max(egui::pos2(thermo.max.x + 2.0, rect.min.y), rect.max);

        let target = self
            .cells
            .get(i)
            .and_then(|c| c.target)
            .unwrap_or(Vec3::ZERO);
        if let Some(cell) = self.cells.get_mut(i) {
            cell.picture = Some(picture);
        }
        let projection = Projection::new(view, render::viewport(picture), camera, target);
        match view.kind {
            ViewKind::PLANE => {
                // Show the picture space itself, so letterboxing reads as margin.
                let b = view.bounds;
                let space = Rect::from_two_pos(
                    render::pos(projection.plane(b.min_x, b.min_y)),
                    render::pos(projection.plane(b.max_x, b.max_y)),
                );
                let paper = if dark {
                    Color32::from_gray(32)
                } else {
                    Color32::WHITE
                };
                painter.rect_filled(space, 0.0, paper);
            }
            // Text reads best as ink on paper, whatever the theme.
            ViewKind::TEXT => {
                painter.rect_filled(picture.shrink(3.0), 2.0, Color32::from_rgb(246, 243, 234));
            }
            _ => {}
        }

        // Interaction: the gesture tool records a stroke; otherwise a
        // thermometer drag sets the rating, holding elsewhere raises it, the
        // asexual tool picks the parent; right-drag orbits a 3D camera.
        if self.gesture_tool {
            self.record_stroke(ui, &response, i, &projection, camera, target);
        } else if response.is_pointer_button_down_on() && ui.input(|inp| inp.pointer.primary_down())
        {
            if let Some(pos) = response.interact_pointer_pos() {
                if thermo.expand2(Vec2::new(3.0, 0.0)).contains(pos) {
                    let v = 1.0 - (pos.y - thermo.top()) / thermo.height();
                    self.session.set_rating(i, v);
                } else if !self.asexual_tool {
                    self.session.hold(i, dt);
                }
            }
        }
        if self.asexual_tool && response.clicked() {
            self.asexual_tool = false;
            self.genomes.clear();
            self.session.asexual(i);
            return;
        }
        if view.kind == ViewKind::SPACE {
            if response.dragged_by(PointerButton::Secondary) {
                let d = response.drag_delta();
                camera.orbit(d.x, d.y);
            }
            if response.hovered() {
                let scroll = ui.input(|inp| inp.smooth_scroll_delta.y);
                if scroll != 0.0 {
                    camera.zoom(scroll);
                }
            }
        }

        // The picture.
        let fault = self.session.live().get(i).and_then(|l| l.fault.clone());
        let mut new_fault = None;
        if let (Some(live), Some(cell)) = (self.session.live().get(i), self.cells.get_mut(i)) {
            if let Some(p) = &live.phenotype {
                match p.draw(&mut cell.list, &self.limits) {
                    Ok(warning) => {
                        cell.warning = warning;
                        if view.kind == ViewKind::SPACE {
                            let head = p.head().ok().flatten();
                            if let Some(seen) = view::camera_subject(head, &cell.list) {
                                cell.target = Some(view::follow(cell.target, seen, dt));
                            }
                        }
                        render::paint(
                            &painter.with_clip_rect(picture),
                            &projection,
                            &cell.list,
                            &mut cell.scratch,
                        );
                    }
                    Err(f) => new_fault = Some(f.to_string()),
                }
            }
        }
        if let Some(f) = new_fault {
            self.session.fault(i, f);
        }

        self.paint_gesture(&painter.with_clip_rect(picture), &projection, i);

        // Thermometer.
        let rating = self.session.rating(i);
        painter.rect_filled(
            thermo,
            2.0,
            if dark {
                Color32::from_gray(50)
            } else {
                Color32::from_gray(215)
            },
        );
        if rating > 0.0 {
            let top = thermo.bottom() - rating * thermo.height();
            painter.rect_filled(
                Rect::from_min_max(egui::pos2(thermo.left(), top), thermo.max),
                2.0,
                Color32::from_rgb(230, 90, 50),
            );
        }
        let border = if response.hovered() {
            Color32::from_gray(140)
        } else {
            Color32::from_gray(70)
        };
        painter.rect_stroke(
            rect,
            4.0,
            Stroke::new(1.0, border),
            egui::StrokeKind::Inside,
        );
        // The id (and the rating, once given) on a dark tag, legible over
        // any picture; fitness and parents in the tooltip.
        let tag_text = if rating > 0.0 {
            format!("#{id} · rated {rating:.2}")
        } else {
            format!("#{id}")
        };
        // Only the hovered window builds its tooltip's text (not every
        // window every frame).
        let about = response
            .hovered()
            .then(|| self.session.population().and_then(|p| p.individuals.get(i)))
            .flatten();
        if let Some(ind) = about {
            let parents = lineage(&ind.parents);
            let fitness = ind.fitness.map_or("not evaluated yet".to_owned(), |f| {
                format!("fitness {f:.4}")
            });
            response.clone().on_hover_text(format!(
                "#{id} · generation {} · {parents}\n{fitness} · your rating {rating:.2}",
                ind.generation
            ));
        }
        let galley = painter.layout_no_wrap(
            tag_text,
            egui::FontId::proportional(10.0),
            Color32::from_gray(210),
        );
        let at = picture.left_top() + Vec2::new(4.0, 3.0);
        let tag = Rect::from_min_size(at, galley.size()).expand2(Vec2::new(3.0, 1.0));
        painter.rect_filled(tag, 3.0, Color32::from_black_alpha(150));
        painter.galley(at, galley, Color32::from_gray(210));
        let fault = fault.or_else(|| self.cells.get(i).and_then(|c| c.warning.clone()));
        if let Some(f) = fault {
            // A label, not paint: screen readers (and tests) see it.
            let area = picture.shrink2(Vec2::new(4.0, 16.0));
            ui.put(
                area,
                egui::Label::new(
                    RichText::new(format!("fault: {f}"))
                        .small()
                        .color(Color32::from_rgb(255, 120, 110)),
                )
                .wrap(),
            );
        }
        let button = Rect::from_min_size(
            egui::pos2(rect.right() - 44.0, rect.top() + 2.0),
            Vec2::new(42.0, 16.0),
        );
        let toggled = ui
            .put(button, egui::Button::new(RichText::new("genes").small()))
            .on_hover_text("Open this genome")
            .clicked();
        if toggled && !self.genomes.remove(&i) {
            self.genomes.insert(i);
        }
    }

    /// Records the gesture tool's stroke in window `i`: press, drag, release.
    fn record_stroke(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        i: usize,
        projection: &Projection,
        camera: &Camera,
        target: Vec3,
    ) {
        let now = ui.input(|inp| inp.time);
        if response.drag_started_by(PointerButton::Primary) {
            let (right, up) = if projection.is_space() {
                camera.plane_axes(target)
            } else {
                (Vec3::X, Vec3::Y)
            };
            let origin = if projection.is_space() {
                target
            } else {
                Vec3::ZERO
            };
            self.stroke = Some(StrokeInProgress {
                cell: i,
                started: now,
                origin,
                right,
                up,
                points: Vec::new(),
            });
        }
        let Some(stroke) = self.stroke.as_mut().filter(|s| s.cell == i) else {
            return;
        };
        if let Some(pos) = response.interact_pointer_pos() {
            let on_plane = if projection.is_space() {
                projection.screen_to_plane(render::vec(pos), stroke.origin, stroke.right, stroke.up)
            } else {
                Some(projection.unplane(render::vec(pos)))
            };
            if let Some((x, y)) = on_plane {
                let t = (now - stroke.started) as f32;
                if stroke.points.last().is_none_or(|p| p.x != x || p.y != y) {
                    stroke.points.push(GesturePoint { x, y, t });
                }
            }
        }
        if response.drag_stopped() {
            let done = self.stroke.take();
            self.gesture_tool = false;
            if let Some(s) = done.filter(|s| s.points.len() >= 2) {
                let p3 = |v: Vec3| Point3::new(v.x, v.y, v.z);
                let gesture = Gesture {
                    points: s.points.into_iter().collect(),
                    origin: p3(s.origin),
                    right: p3(s.right),
                    up: p3(s.up),
                    algorithm: self.gesture_algorithm,
                };
                self.session.set_gesture(Some(gesture));
            }
        }
    }

    /// Draws the current gesture (or the stroke being drawn) over a window.
    fn paint_gesture(&self, painter: &egui::Painter, projection: &Projection, i: usize) {
        let color = Color32::from_rgba_unmultiplied(255, 220, 60, 200);
        let to_screen = |origin: Vec3, right: Vec3, up: Vec3, x: f32, y: f32| {
            if projection.is_space() {
                let w = origin + right * x + up * y;
                projection
                    .world(Point3::new(w.x, w.y, w.z))
                    .map(|(p, _)| render::pos(p))
            } else {
                Some(render::pos(projection.plane(x, y)))
            }
        };
        let draw =
            |origin: Vec3, right: Vec3, up: Vec3, pts: &mut dyn Iterator<Item = (f32, f32)>| {
                let mut last: Option<egui::Pos2> = None;
                for (x, y) in pts {
                    let p = to_screen(origin, right, up, x, y);
                    if let (Some(a), Some(b)) = (last, p) {
                        painter.line_segment([a, b], Stroke::new(2.0, color));
                    } else if let Some(b) = p {
                        painter.circle_filled(b, 3.5, color);
                    }
                    last = p;
                }
            };
        if let Some(s) = self.stroke.as_ref().filter(|s| s.cell == i) {
            draw(
                s.origin,
                s.right,
                s.up,
                &mut s.points.iter().map(|p| (p.x, p.y)),
            );
        } else if let Some(g) = self
            .session
            .state()
            .and_then(|s| s.settings.gesture.as_ref())
        {
            let v = |p: Point3| Vec3::new(p.x, p.y, p.z);
            draw(
                v(g.origin),
                v(g.right),
                v(g.up),
                &mut g.points.iter().map(|p| (p.x, p.y)),
            );
        }
    }

    fn genome_windows(&mut self, ctx: &egui::Context) {
        let Some(species) = self.session.species().cloned() else {
            return;
        };
        let m = species.manifest();
        let open: Vec<usize> = self.genomes.iter().copied().collect();
        for i in open {
            let Some(ind) = self
                .session
                .population()
                .and_then(|p| p.individuals.get(i))
                .cloned()
            else {
                self.genomes.remove(&i);
                continue;
            };
            let mut keep = true;
            // It opens beside its individual, not in a corner.
            let beside = self
                .cells
                .get(i)
                .and_then(|c| c.picture)
                .map_or(egui::pos2(240.0, 40.0), |r| {
                    r.left_top() + Vec2::new(24.0, 24.0)
                });
            egui::Window::new(format!("Genome of #{}", ind.id))
                .id(egui::Id::unique(("genome", i)))
                .default_pos(beside)
                .open(&mut keep)
                .resizable(false)
                .default_width(280.0)
                .show(ctx, |ui| {
                    let parents = lineage(&ind.parents);
                    ui.weak(format!("generation {} · {parents}", ind.generation));
                    self.export_row(ui, i, &species);
                    egui::ScrollArea::vertical()
                        .max_height(420.0)
                        .show(ui, |ui| {
                            for (g, info) in m.genes.iter().enumerate() {
                                let mut v = ind.genes.get(g).copied().unwrap_or(0.0);
                                let changed = ui
                                    .add(gene_slider(&mut v, info))
                                    .on_hover_text(gene_tooltip(info))
                                    .changed();
                                if changed {
                                    self.session.set_gene(i, g, v);
                                }
                            }
                        });
                });
            if !keep {
                self.genomes.remove(&i);
            }
        }
    }

    /// The Export row of individual `i`'s genome window: format, seconds,
    /// size and the button that asks where to write.
    fn export_row(&mut self, ui: &mut egui::Ui, i: usize, species: &crate::plugin::Species) {
        let skeletal = species.has(phenotype_api::Capabilities::SKELETON);
        if self.export.format.is_skeletal() && !skeletal {
            self.export.format = Format::Gif;
        }
        ui.horizontal(|ui| {
            egui::ComboBox::from_id_salt(("export format", i))
                .selected_text(self.export.format.name())
                .width(60.0)
                .show_ui(ui, |ui| {
                    for f in Format::ALL {
                        if f.is_skeletal() && !skeletal {
                            continue;
                        }
                        ui.selectable_value(&mut self.export.format, f, f.name());
                    }
                });
            ui.add(
                egui::DragValue::new(&mut self.export.seconds)
                    .range(0.2..=crate::export::MAX_SECONDS)
                    .speed(0.1)
                    .suffix(" s"),
            )
            .on_hover_text("Seconds of animation (a still shows this moment)");
            if !self.export.format.is_skeletal() {
                ui.add(
                    egui::DragValue::new(&mut self.export.width)
                        .range(16..=crate::export::MAX_SIDE),
                );
                ui.label("×");
                ui.add(
                    egui::DragValue::new(&mut self.export.height)
                        .range(16..=crate::export::MAX_SIDE),
                );
            }
            if ui
                .add_enabled(!self.session.exporting(), egui::Button::new("Export…"))
                .on_hover_text("Write this individual as a picture, an animation or a skeleton")
                .clicked()
            {
                let folder = std::env::current_dir().unwrap_or_default();
                let name = format!("{}-{i}.{}", species.id(), self.export.format.extension());
                self.export_index = Some(i);
                self.dialog = Some(FileDialog::new(Purpose::Export, folder, name));
            }
        });
    }

    fn file_dialog(&mut self, ctx: &egui::Context) {
        let Some(dialog) = &mut self.dialog else {
            return;
        };
        let purpose = dialog.purpose();
        if let Some(choice) = dialog.show(ctx) {
            self.dialog = None;
            if let Some(path) = choice {
                match purpose {
                    Purpose::Save => {
                        self.session.save(&path);
                    }
                    Purpose::Load => {
                        if self.session.load(&path) {
                            self.genomes.clear();
                        }
                    }
                    Purpose::SaveGesture => {
                        self.session.save_gesture(&path);
                    }
                    Purpose::LoadGesture => {
                        if self.session.load_gesture(&path) {
                            self.gesture_tool = false;
                        }
                    }
                    Purpose::Export => {
                        if let Some(i) = self.export_index.take() {
                            let camera =
                                self.session.species().and_then(|s| self.camera(s.id(), i));
                            let options = Options {
                                format: self.export.format,
                                timing: Timing {
                                    seconds: self.export.seconds,
                                    fps: EXPORT_FPS,
                                },
                                size: (self.export.width, self.export.height),
                                camera,
                                dark: ctx.global_style().visuals.dark_mode,
                            };
                            self.session.export(i, &path, options);
                        }
                    }
                }
            }
        }
    }

    /// The exploration's archive as a map over two chosen descriptors, each
    /// cell coloured by the best score of the elites that fall in it; click
    /// a cell to put its best elite into the population.
    fn explore_view(&mut self, ui: &mut egui::Ui) {
        let Some(species) = self.session.species().cloned() else {
            return;
        };
        let descriptors = &species.manifest().descriptors;
        let labels: Vec<&str> = descriptors.iter().map(|d| d.label.as_str()).collect();
        ui.horizontal(|ui| {
            ui.heading("Exploring");
            if ui.button("Stop exploring").clicked() {
                self.session.stop_explore();
            }
            let (x, y) = &mut self.explore_axes;
            for (name, axis) in [("across", x), ("up", y)] {
                *axis = (*axis).min(labels.len().saturating_sub(1));
                egui::ComboBox::from_label(name)
                    .selected_text(labels.get(*axis).copied().unwrap_or("-"))
                    .show_ui(ui, |ui| {
                        for (i, l) in labels.iter().enumerate() {
                            ui.selectable_value(axis, i, *l);
                        }
                    });
            }
        });
        let Some((archive, progress)) = self.session.exploration() else {
            return;
        };
        let Some(last) = progress.last() else {
            ui.label("evaluating the first batch…");
            return;
        };
        ui.label(format!(
            "{} evaluations · {} cells filled ({:.1}%) · QD-score {:.2} · best {:.4}",
            last.evaluations,
            last.filled,
            100.0 * last.coverage,
            last.qd_score,
            last.best
        ));
        let Some(archive) = archive else {
            return;
        };
        let grid = archive.grid();
        let n = grid.per_axis;
        let (ax, ay) = self.explore_axes;
        // The best elite per map cell, over the other descriptors.
        let mut best: Vec<Option<(f32, u64)>> = vec![None; n * n];
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for (cell, e) in archive.elites() {
            let c = grid.coordinates(cell);
            let (Some(&cx), Some(&cy)) = (c.get(ax), c.get(ay)) else {
                continue;
            };
            let slot = &mut best[cy * n + cx];
            if slot.is_none_or(|(s, _)| e.score > s) {
                *slot = Some((e.score, e.individual.id));
            }
            lo = lo.min(e.score);
            hi = hi.max(e.score);
        }
        // The map on the left, the hovered elite and the graphs on the right.
        let panel = (ui.available_width() * 0.36).clamp(180.0, 360.0);
        let side = (ui.available_width() - panel - 12.0)
            .min(ui.available_height() - 30.0)
            .max(60.0);
        let progress: Vec<Progress> = progress.to_vec();
        let mut hovered = None;
        let mut picked = None;
        ui.horizontal_top(|ui| {
            let (rect, response) = ui.allocate_exact_size(Vec2::splat(side), Sense::click());
            let painter = ui.painter_at(rect);
            painter.rect_filled(rect, 0.0, Color32::from_gray(20));
            let cell = side / n as f32;
            for cy in 0..n {
                for cx in 0..n {
                    let r = Rect::from_min_size(
                        egui::pos2(
                            rect.left() + cx as f32 * cell,
                            rect.bottom() - (cy + 1) as f32 * cell,
                        ),
                        Vec2::splat(cell),
                    )
                    .shrink(1.0);
                    if let Some((score, id)) = best[cy * n + cx] {
                        let t = if hi > lo {
                            (score - lo) / (hi - lo)
                        } else {
                            1.0
                        };
                        let color = Color32::from_rgb(
                            (40.0 + 215.0 * t) as u8,
                            (60.0 + 120.0 * (1.0 - (2.0 * t - 1.0).abs())) as u8,
                            (200.0 * (1.0 - t)) as u8,
                        );
                        painter.rect_filled(r, 1.0, color);
                        if response.hovered() && response.hover_pos().is_some_and(|p| r.contains(p))
                        {
                            painter.rect_stroke(
                                r,
                                1.0,
                                Stroke::new(2.0, Color32::WHITE),
                                egui::StrokeKind::Inside,
                            );
                            response.clone().on_hover_text(format!(
                                "elite {id}: score {score:.4}\nclick to add it to the population"
                            ));
                            hovered = Some(id);
                            if response.clicked() {
                                picked = Some(id);
                            }
                        }
                    } else {
                        painter.rect_filled(r, 1.0, Color32::from_gray(34));
                    }
                }
            }
            ui.vertical(|ui| {
                self.preview_elite(ui, &species, archive_elite(&self.session, hovered), panel);
                explore_plot(ui, &progress, panel);
            });
        });
        ui.weak(format!(
            "{} across, {} up; colour: score, blue (low) to red (high); hover a cell to see its \
             best elite run",
            labels.get(ax).copied().unwrap_or("-"),
            labels.get(ay).copied().unwrap_or("-")
        ));
        if let Some(id) = picked {
            self.session.adopt_elite(id);
        }
    }

    /// The hovered elite (or the last one hovered) running live in a
    /// `side`-wide window.
    fn preview_elite(
        &mut self,
        ui: &mut egui::Ui,
        species: &crate::plugin::Species,
        hovered: Option<(u64, Vec<f32>)>,
        side: f32,
    ) {
        if let Some((id, genes)) = hovered {
            if self.preview.as_ref().is_none_or(|p| p.id != id) {
                let (phenotype, fault) = match species.build(&genes, id) {
                    Ok(p) => (Some(p), None),
                    Err(f) => (None, Some(f.to_string())),
                };
                self.preview = Some(Preview {
                    id,
                    phenotype,
                    fault,
                    list: DrawList::new(),
                    scratch: Vec::new(),
                    target: None,
                    accumulator: 0.0,
                });
            }
        }
        let (rect, _) = ui.allocate_exact_size(Vec2::splat(side), Sense::hover());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 4.0, Color32::from_gray(24));
        let Some(preview) = &mut self.preview else {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "hover a cell",
                egui::FontId::proportional(12.0),
                ui.visuals().weak_text_color(),
            );
            return;
        };
        let view = species.manifest().view;
        let dt = ui.input(|i| i.stable_dt).clamp(0.0, 0.1);
        if let Some(p) = &mut preview.phenotype {
            preview.accumulator += dt;
            while preview.accumulator >= crate::engine::STEP_DT {
                preview.accumulator -= crate::engine::STEP_DT;
                if let Err(f) = p.step(crate::engine::STEP_DT) {
                    preview.fault = Some(f.to_string());
                    break;
                }
            }
            if preview.fault.is_some() {
                preview.phenotype = None;
            }
        }
        if let Some(p) = &preview.phenotype {
            if p.draw(&mut preview.list, &self.limits).is_ok() {
                if view.kind == ViewKind::SPACE {
                    if let Some(seen) = view::camera_subject(p.head().ok().flatten(), &preview.list)
                    {
                        preview.target = Some(view::follow(preview.target, seen, dt));
                    }
                }
                let camera = Camera::for_view(&view);
                let projection = Projection::new(
                    &view,
                    render::viewport(rect),
                    &camera,
                    preview.target.unwrap_or(Vec3::ZERO),
                );
                render::paint(&painter, &projection, &preview.list, &mut preview.scratch);
            }
        }
        if let Some(f) = &preview.fault {
            painter.text(
                rect.left_top() + Vec2::new(6.0, 6.0),
                egui::Align2::LEFT_TOP,
                f,
                egui::FontId::proportional(11.0),
                Color32::from_rgb(255, 120, 110),
            );
        }
        painter.text(
            rect.left_top() + Vec2::new(6.0, 4.0),
            egui::Align2::LEFT_TOP,
            format!("elite {}", preview.id),
            egui::FontId::proportional(11.0),
            Color32::from_gray(200),
        );
    }

    fn background_view(&mut self, ui: &mut egui::Ui) {
        ui.vertical_centered(|ui| {
            ui.heading("Evolving in the background");
            ui.label("Drawing is off and every core evaluates. Click anywhere to stop and see the population.");
        });
        if let Some(state) = self.session.state() {
            if let Some(last) = state.history.last() {
                ui.label(format!(
                    "generation {}: mean {:.4}, best {:.4}",
                    last.generation, last.mean, last.best
                ));
            }
            let height = ui.available_height() - 10.0;
            fitness_plot(ui, &state.history, height);
        }
    }

    fn handle_screenshot(&mut self, ctx: &egui::Context) {
        let Some(shot) = &mut self.screenshot else {
            return;
        };
        if shot.saved.is_some() {
            return;
        }
        if !shot.requested && self.frame >= shot.frames {
            shot.requested = true;
            let slot = Arc::clone(&shot.image);
            ctx.request_screenshot(move |image| {
                if let Ok(mut s) = slot.lock() {
                    *s = Some(image);
                }
            });
        }
        let image = shot.image.lock().ok().and_then(|mut s| s.take());
        if let Some(image) = image {
            let pixels_per_point = ctx.pixels_per_point();
            let cells: Vec<_> = self
                .cells
                .iter()
                .map(|c| {
                    c.picture
                        .map(|r| [r.min.x, r.min.y, r.max.x, r.max.y].map(|v| v * pixels_per_point))
                })
                .collect();
            let result = save_png(&shot.path, &image).and_then(|()| save_cells(&shot.path, &cells));
            if let Err(e) = &result {
                eprintln!("cet: error: {e}");
            }
            shot.saved = Some(result);
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

impl eframe::App for CetApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }
}

/// Columns and window size that fit `n` windows in `area` as large as
/// possible, counting only the part of each window within a 3:2 aspect (a
/// long thin window shows no more of a picture).
pub fn grid_layout(area: Vec2, n: usize, gap: f32) -> (usize, Vec2) {
    let n = n.max(1);
    let mut best = (1, Vec2::splat(1.0));
    let mut best_area = -1.0;
    for cols in 1..=n {
        let rows = n.div_ceil(cols);
        let w = ((area.x - gap * (cols - 1) as f32) / cols as f32).max(1.0);
        let h = ((area.y - gap * (rows - 1) as f32) / rows as f32).max(1.0);
        let useful = w.min(1.5 * h) * h.min(1.5 * w);
        if useful > best_area {
            best_area = useful;
            best = (cols, Vec2::new(w, h));
        }
    }
    best
}

/// Where an individual came from, as the window says it: "random",
/// "asexual from #4", "from #4 × #7".
fn lineage(parents: &[u64]) -> String {
    match parents {
        [] => "random".to_owned(),
        [a] => format!("asexual from #{a}"),
        ps => format!(
            "from {}",
            ps.iter()
                .map(|p| format!("#{p}"))
                .collect::<Vec<_>>()
                .join(" × ")
        ),
    }
}

/// The genes of elite `id` of the running exploration, if any.
fn archive_elite(session: &Session, id: Option<u64>) -> Option<(u64, Vec<f32>)> {
    let id = id?;
    let (archive, _) = session.exploration()?;
    archive?
        .elites()
        .find(|(_, e)| e.individual.id == id)
        .map(|(_, e)| (id, e.individual.genes.clone()))
}

/// Coverage (%) and QD-score of an exploration over its evaluations.
fn explore_plot(ui: &mut egui::Ui, progress: &[Progress], width: f32) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    let coverage: PlotPoints = progress
        .iter()
        .map(|p| [p.evaluations as f64, 100.0 * p.coverage])
        .collect();
    let top = progress.last().map_or(1.0, |p| p.qd_score.max(1e-9));
    let qd: PlotPoints = progress
        .iter()
        .map(|p| [p.evaluations as f64, 100.0 * p.qd_score / top])
        .collect();
    Plot::new("explore")
        .width(width)
        .height(width * 0.6)
        .legend(Legend::default())
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(Line::new("coverage %", coverage).color(Color32::from_rgb(100, 180, 255)));
            plot.line(Line::new("QD-score (% of now)", qd).color(Color32::from_rgb(255, 180, 80)));
        });
}

fn fitness_plot(ui: &mut egui::Ui, history: &[crate::engine::Stats], height: f32) {
    use egui_plot::{Line, Plot, PlotPoints};
    let mean: PlotPoints = history
        .iter()
        .filter(|s| s.mean.is_finite())
        .map(|s| [s.generation as f64, s.mean as f64])
        .collect();
    let best: PlotPoints = history
        .iter()
        .filter(|s| s.best.is_finite())
        .map(|s| [s.generation as f64, s.best as f64])
        .collect();
    // A legend would cover the small graph's lines: the colours are named
    // above it instead.
    ui.horizontal(|ui| {
        ui.label(
            RichText::new("mean")
                .small()
                .color(Color32::from_rgb(100, 180, 255)),
        );
        ui.label(
            RichText::new("best")
                .small()
                .color(Color32::from_rgb(255, 180, 80)),
        );
        ui.weak(RichText::new("fitness by generation").small());
    });
    Plot::new("fitness")
        .height((height - 20.0).max(60.0))
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(Line::new("mean fitness", mean).color(Color32::from_rgb(100, 180, 255)));
            plot.line(Line::new("best fitness", best).color(Color32::from_rgb(255, 180, 80)));
        });
}

fn save_png(path: &std::path::Path, image: &egui::ColorImage) -> Result<(), String> {
    let [w, h] = image.size;
    let mut bytes = Vec::with_capacity(w * h * 4);
    for c in &image.pixels {
        bytes.extend_from_slice(&c.to_srgba_unmultiplied());
    }
    let buffer = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
        .ok_or_else(|| format!("{}: the screenshot has no pixels", path.display()))?;
    buffer
        .save(path)
        .map_err(|e| format!("{}: cannot write the screenshot: {e}", path.display()))
}

/// Beside a screenshot `NAME.png`, `NAME.cells.json`: where each window's
/// picture is in it, in pixels (`[left, top, right, bottom]`, null for a
/// window not shown), so scripts and tests can cut out an individual.
fn save_cells(path: &std::path::Path, cells: &[Option<[f32; 4]>]) -> Result<(), String> {
    let file = path.with_extension("cells.json");
    let json = serde_json::json!({ "pictures": cells });
    std::fs::write(&file, json.to_string() + "\n")
        .map_err(|e| format!("{}: cannot write: {e}", file.display()))
}

/// A gene's slider: it edits the stored value in `[0, 1]` but shows and
/// accepts the gene's meaning (`67.5°`, `3`, `square`, `on`), from the
/// species' declaration.
fn gene_slider<'a>(value: &'a mut f32, info: &'a phenotype_api::GeneInfo) -> egui::Slider<'a> {
    egui::Slider::new(value, 0.0..=1.0)
        .text(info.label.as_str())
        .custom_formatter(move |v, _| info.display(v as f32))
        .custom_parser(move |text| info.parse(text).ok().map(f64::from))
}

/// A gene's tooltip: its doc, then its range and unit.
fn gene_tooltip(info: &phenotype_api::GeneInfo) -> String {
    let range = info.range_text();
    if info.doc.is_empty() {
        range
    } else {
        format!("{}\n{range}", info.doc)
    }
}
