//! The interface: the whole Character Evolution Tool in an egui/eframe window.
//!
//! [`crate::session`] holds the state and every action (no egui, and no
//! `gui` feature needed), [`app`] draws it, [`render`] turns draw lists into
//! pixels, [`file_dialog`] picks files.

pub mod app;
pub mod file_dialog;
pub mod render;

use std::path::PathBuf;

pub use crate::session::Session;
pub use app::CetApp;

use crate::plugin::{Catalog, PluginPath};

/// How to open the window.
#[derive(Debug, Clone, Default)]
pub struct GuiOptions {
    /// The run seed.
    pub seed: u64,
    /// The species to show first (its id); the first loaded otherwise.
    pub species: Option<String>,
    /// A genotype file to load as that species' population at the start.
    pub init: Option<PathBuf>,
    /// Write a PNG of the window after `frames` frames, then exit.
    pub screenshot: Option<PathBuf>,
    /// Frames to render before the screenshot.
    pub frames: u64,
    /// Where the session is saved and restored from; `None`: not saved.
    pub autosave: Option<PathBuf>,
    /// Start afresh instead of restoring the saved session (it is still
    /// saved, over the old one).
    pub fresh: bool,
    /// The team library to open at the start (a SQLite file or a
    /// PostgreSQL URL); `None`: the Library window opens the default one
    /// when first shown.
    pub library: Option<String>,
    /// Who the user is in the library; `None`: the OS user.
    pub author: Option<String>,
}

/// Builds the session for a catalog loaded from `path`, and options.
pub fn session(
    catalog: Catalog,
    path: PluginPath,
    options: &GuiOptions,
) -> Result<Session, String> {
    let mut session = Session::new(catalog, path, options.seed)?;
    if let Some(folder) = &options.autosave {
        session.enable_autosave(folder.clone(), !options.fresh);
    }
    if let Some(at) = &options.library {
        session.connect_library(
            crate::library::Location::parse(at),
            crate::sharing::member(options.author.as_deref()),
        );
    }
    if let Some(id) = &options.species {
        if !session.select_id(id) {
            return Err(format!("no species `{id}` is loaded"));
        }
    }
    if let Some(file) = &options.init {
        if options.species.is_none() {
            return Err("--init needs --species: the species the file is for".into());
        }
        if !session.load(file) {
            let why = session.notices().last().map(|n| n.text.clone());
            return Err(why.unwrap_or_else(|| format!("cannot load {}", file.display())));
        }
    }
    Ok(session)
}

/// Opens the window and runs until it is closed (or the screenshot is taken).
pub fn run(catalog: Catalog, path: PluginPath, options: GuiOptions) -> Result<(), String> {
    let session = session(catalog, path, &options)?;
    let mut app = CetApp::new(session).with_library_member(options.author.clone());
    if let Some(path) = &options.screenshot {
        app = app.with_screenshot(path.clone(), options.frames);
    }
    let native = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_title("Character Evolution Tool")
            .with_inner_size([1280.0, 800.0]),
        renderer: eframe::Renderer::Glow,
        ..Default::default()
    };
    let outcome = std::sync::Arc::new(std::sync::Mutex::new(None));
    let slot = std::sync::Arc::clone(&outcome);
    eframe::run_native(
        "Character Evolution Tool",
        native,
        Box::new(move |_cc| Ok(Box::new(Reporting { app, slot }))),
    )
    .map_err(|e| format!("cannot open the window: {e}"))?;
    let result = outcome.lock().ok().and_then(|mut s| s.take());
    match result {
        Some(Err(e)) => Err(e),
        _ => Ok(()),
    }
}

/// Passes the screenshot's outcome out of eframe, which owns the app.
struct Reporting {
    app: CetApp,
    slot: std::sync::Arc<std::sync::Mutex<Option<Result<(), String>>>>,
}

impl eframe::App for Reporting {
    fn ui(&mut self, ui: &mut eframe::egui::Ui, _frame: &mut eframe::Frame) {
        self.app.frame_ui(ui);
        if let Some(r) = self.app.screenshot_result() {
            if let Ok(mut s) = self.slot.lock() {
                if s.is_none() {
                    *s = Some(r.clone());
                }
            }
        }
    }
}
