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
};
use crate::{
    explore::Progress,
    export::{Format, Options, Timing},
    plugin::DrawLimits,
    session::{Session, MAX_INTERFACE_POPULATION},
    view::{canvas::Picture, framing::Framing, Backdrop},
};

mod explore;
mod family;
mod files;
mod genome;
mod gesture;
mod grid;
mod library;
mod panels;
mod preview;
mod screenshot;

use preview::Preview;

/// Width of the fitness thermometer at each window's left, in points.
const THERMOMETER: f32 = 9.0;

/// What the window shows besides the session: per-window buffers, cameras,
/// open genome panels, tools and dialogs.
pub struct CetApp {
    /// The interface state and logic.
    pub session: Session,
    cells: Vec<Cell>,
    /// The species the cells last showed (their fitted areas are its).
    cells_species: Option<String>,
    /// Per species, each window's 3D camera.
    cameras: HashMap<String, Vec<Camera>>,
    /// Orbiting or zooming one 3D window moves every window's camera.
    cameras_together: bool,
    /// Whether the grid shows the best scored first.
    sort_by_fitness: bool,
    /// An individual coming back (from History, a family tree, Explore,
    /// the favourites), waiting for the user to pick its window.
    placing: Option<crate::session::Incoming>,
    /// The individual "Show the best so far" found, outlined for a while:
    /// its id and the time it was found.
    highlight: Option<(u64, f64)>,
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
    /// The History panel: the earlier generation picked (its place in
    /// `Session::past_generations`; none: the latest) and the individual
    /// hovered there, running live.
    history_pick: Option<usize>,
    history_preview: Option<Preview>,
    /// The hovered favourite's live preview.
    favourite_preview: Option<Preview>,
    /// The open family tree window, if any.
    family: Option<family::FamilyView>,
    screenshot: Option<Screenshot>,
    /// The Library window, its filters, thumbnails and Publish form.
    library: library::LibraryView,
    frame: u64,
    last_rescan: f64,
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
        "Family tree",
        "a window's family button, or Family tree… in its genome: its ancestors, live; right-click one to bring it back",
    ),
    (
        "History",
        "Files panel: earlier generations; click one to bring it back",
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
        "Explore",
        "a map of kinds of behaviour, the best of each; click a cell to bring it into the population",
    ),
    (
        "Fitness",
        "each window's tag shows its score once evaluated; the best has a gold frame; Sort by fitness puts it first",
    ),
    (
        "Show the best so far",
        "finds the run's best under the current weights; one from History comes back in place of the last window",
    ),
    (
        "Library",
        "the team's published characters: Branch brings one in; a window's publish button or a genome's Publish… adds yours",
    ),
    (
        "Export",
        "a window's genes button, Export…: GIF, APNG, PNG, SVG, or BVH and glTF for a skeleton; frames at exact 1/fps",
    ),
    (
        "Start marker",
        "the walkers' cross or flag marks where the figure started, the ticks along the ground every metre",
    ),
    (
        "Draw gesture",
        "then drag in a window: characters learn to follow the stroke",
    ),
    (
        "3D windows",
        "right-drag to orbit the camera, scroll to zoom",
    ),
    ("Space", "start or stop evolution"),
    ("N", "new generation from your ratings"),
    ("Ctrl+S, Ctrl+O", "save or load the population"),
    ("Ctrl+Z", "undo (generations, resets, loads, gene changes)"),
    ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
    (
        "Ctrl+Q",
        "quit; the session is saved and comes back next time",
    ),
    ("F1", "this help"),
    ("Escape", "closes this help and the file dialogs, cancels bringing one back"),
];

/// The first ten minutes, for an animator: an order of work.
const FIRST_STEPS: &[&str] = &[
    "Pick a species on the left; hold the mouse in the windows you like (their thermometers fill).",
    "New generation (N) breeds from your ratings; repeat a few times.",
    "Start evolution lets the fitness functions breed one generation per clock period; Background does it without drawing, as fast as the machine allows.",
    "Stop, then Sort by fitness or Show the best so far to find the best.",
    "Open its genes, choose a format and Export… it (BVH or glTF for rigging, GIF for review).",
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

/// What a window keeps between frames: the point its 3D camera follows,
/// its fitted area and its scratch space (its drawing is the session's).
struct Cell {
    /// Projected points, reused from frame to frame.
    scratch: Vec<glam::Vec2>,
    /// Where the picture was painted last, in points.
    picture: Option<Rect>,
    /// Set when the last frame had to be capped.
    warning: Option<String>,
    /// How the window frames its picture, and the individual it framed.
    framing: Framing,
    framed: Option<u64>,
}

impl Cell {
    /// The framing for individual `id`: a new individual in the window has
    /// its picture's area fitted afresh (the camera goes on).
    fn framing_for(&mut self, id: u64) -> &mut Framing {
        if self.framed != Some(id) {
            self.framing.new_picture();
            self.framed = Some(id);
        }
        &mut self.framing
    }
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
            cells_species: None,
            cameras: HashMap::new(),
            cameras_together: false,
            sort_by_fitness: false,
            placing: None,
            highlight: None,
            genomes: BTreeSet::new(),
            asexual_tool: false,
            gesture_tool: false,
            gesture_algorithm: GestureAlgorithm::SHAPE,
            stroke: None,
            dialog: None,
            export: ExportChoice::default(),
            export_index: None,
            help: false,
            explore_axes: (0, 1),
            preview: None,
            history_pick: None,
            history_preview: None,
            favourite_preview: None,
            family: None,
            screenshot: None,
            library: library::LibraryView::default(),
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

    /// Who the user is in a library the window opens itself (`--author`;
    /// the OS user otherwise).
    pub fn with_library_member(mut self, member: Option<String>) -> Self {
        self.library.member = member;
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
        // Escape closes the topmost of a file dialog and Help, typing or not.
        if ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape)) {
            if self.dialog.take().is_some() {
                self.export_index = None;
            } else if self.placing.take().is_none() {
                self.help = false;
            }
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
        // Open genome windows stay open: Undo and Redo are calm.
        if redo {
            self.session.redo();
        } else if undo {
            self.session.undo();
        }
        let save = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::S);
        let open = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::O);
        let (save, open, space, new) = ctx.input_mut(|i| {
            (
                i.consume_shortcut(&save),
                i.consume_shortcut(&open),
                i.consume_key(egui::Modifiers::NONE, egui::Key::Space),
                i.consume_key(egui::Modifiers::NONE, egui::Key::N),
            )
        });
        if let Some(species) = self.session.species().map(|s| s.id().to_owned()) {
            let name = format!("{species}.toml");
            let folder = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
            if save {
                self.dialog = Some(FileDialog::new(Purpose::Save, folder.clone(), name.clone()));
            } else if open {
                self.dialog = Some(FileDialog::new(Purpose::Load, folder, name));
            }
        }
        if space {
            if let Some(running) = self.session.state().map(|s| s.running) {
                self.session.set_running(!running);
            }
        }
        if new {
            self.genomes.clear();
            self.session.new_generation();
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
        let dt = ctx
            .input(|i| i.stable_dt)
            .clamp(0.0, crate::session::clock::MAX_FRAME_SECONDS);
        if self.session.background_running() {
            // Any click anywhere stops background evolution.
            if ctx.input(|i| i.pointer.any_pressed()) {
                self.session.stop_background();
            }
        }
        self.session.tick(dt);
        match self.session.best_found() {
            Some(crate::session::Best::Shown { id, .. }) => {
                self.highlight = Some((id, ctx.input(|i| i.time)));
            }
            Some(crate::session::Best::InHistory(incoming)) => self.placing = Some(incoming),
            None => {}
        }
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
            self.placing_bar(ui);
            if self.session.background_running() {
                self.background_view(ui);
            } else if self.session.exploring() {
                self.explore_view(ui);
            } else {
                self.grid(ui, dt);
            }
        });
        self.genome_windows(&ctx);
        self.family_window(&ctx);
        self.library_windows(&ctx);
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
                ui.label(RichText::new("Your first ten minutes").strong());
                for (k, step) in FIRST_STEPS.iter().enumerate() {
                    ui.label(format!("{}. {step}", k + 1));
                }
                ui.separator();
                ui.weak("The README and PHENOTYPES.md explain the species, the command line and how to write a species.");
            });
        self.help = open;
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

/// Where `ind` came from, as its window says it: its lineage, or for one
/// brought back by hand where from ("from Explore (...)", "back from
/// generation 12 (#431)").
fn provenance(session: &crate::session::Session, ind: &crate::genotype::Individual) -> String {
    match (session.origin(ind.id), ind.parents.as_slice()) {
        (Some(o), [old]) => format!("{o} (#{old})"),
        (Some(o), _) => o.to_owned(),
        (None, parents) => lineage(parents),
    }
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
