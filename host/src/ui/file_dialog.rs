//! A small file dialog drawn with egui: a folder listing, a file name field,
//! and OK/Cancel. It runs inside the window (so it works the same everywhere,
//! under test too) and shows folders and the files it is for: TOML files
//! (genotype and gesture files), or pictures and animations when exporting.

use std::{
    fs,
    path::{Path, PathBuf},
};

use eframe::egui;

/// What the dialog is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Choose a genotype file to load.
    Load,
    /// Choose where to save a genotype file.
    Save,
    /// Choose a gesture file to load.
    LoadGesture,
    /// Choose where to save the gesture.
    SaveGesture,
    /// Choose where to export an individual (pictures or animation).
    Export,
}

/// Files an export can write, listed by the Export dialog.
const EXPORT_EXTENSIONS: [&str; 6] = ["gif", "png", "svg", "bvh", "glb", "gltf"];

/// An open file dialog.
#[derive(Debug, Clone)]
pub struct FileDialog {
    purpose: Purpose,
    folder: PathBuf,
    name: String,
    entries: Vec<(String, bool)>,
    error: Option<String>,
}

impl FileDialog {
    /// A dialog starting in `folder`, suggesting `name` (a loading dialog
    /// suggests it only if that file is there).
    pub fn new(purpose: Purpose, folder: PathBuf, name: String) -> Self {
        let loading = matches!(purpose, Purpose::Load | Purpose::LoadGesture);
        let name = if loading && !folder.join(&name).is_file() {
            String::new()
        } else {
            name
        };
        let mut d = Self {
            purpose,
            folder,
            name,
            entries: Vec::new(),
            error: None,
        };
        d.refresh();
        d
    }

    /// What the dialog is for.
    pub fn purpose(&self) -> Purpose {
        self.purpose
    }

    fn refresh(&mut self) {
        self.entries.clear();
        self.error = None;
        match fs::read_dir(&self.folder) {
            Ok(list) => {
                for e in list.flatten() {
                    let name = e.file_name().to_string_lossy().into_owned();
                    let dir = e.path().is_dir();
                    if name.starts_with('.') {
                        continue;
                    }
                    let wanted = |x: &std::ffi::OsStr| match self.purpose {
                        Purpose::Export => {
                            EXPORT_EXTENSIONS.iter().any(|e| x.eq_ignore_ascii_case(e))
                        }
                        _ => x == "toml",
                    };
                    if dir || Path::new(&name).extension().is_some_and(wanted) {
                        self.entries.push((name, dir));
                    }
                }
                self.entries
                    .sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
            }
            Err(e) => self.error = Some(format!("cannot list {}: {e}", self.folder.display())),
        }
    }

    /// Shows the dialog. Returns `Some(Some(path))` when the user confirms,
    /// `Some(None)` when they cancel, `None` while it stays open.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<Option<PathBuf>> {
        let title = match self.purpose {
            Purpose::Load => "Load genotype file",
            Purpose::Save => "Save genotype file",
            Purpose::LoadGesture => "Load gesture file",
            Purpose::SaveGesture => "Save gesture file",
            Purpose::Export => "Export",
        };
        let mut result = None;
        // Above every other window (genome, family, help), so nothing
        // covers it.
        egui::Window::new(title)
            .order(egui::Order::Foreground)
            .collapsible(false)
            .resizable(true)
            .default_width(420.0)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("Up").clicked() {
                        if let Some(parent) = self.folder.parent() {
                            self.folder = parent.to_path_buf();
                            self.refresh();
                        }
                    }
                    ui.label(self.folder.display().to_string());
                });
                ui.separator();
                egui::ScrollArea::vertical()
                    .max_height(240.0)
                    .show(ui, |ui| {
                        let mut enter = None;
                        for (name, dir) in &self.entries {
                            let label = if *dir {
                                format!("{name}/")
                            } else {
                                name.clone()
                            };
                            let item = ui.selectable_label(!*dir && self.name == *name, label);
                            if item.clicked() {
                                if *dir {
                                    enter = Some(name.clone());
                                } else {
                                    self.name = name.clone();
                                }
                            }
                            // Double-clicking a file chooses it at once.
                            if item.double_clicked() && !*dir {
                                self.name = name.clone();
                                result = Some(Some(self.folder.join(name)));
                            }
                        }
                        if self.entries.is_empty() {
                            ui.weak(match self.purpose {
                                Purpose::Export => "no pictures or animations here",
                                _ => "no genotype files here",
                            });
                        }
                        if let Some(dir) = enter {
                            self.folder.push(dir);
                            self.refresh();
                        }
                    });
                if let Some(e) = &self.error {
                    ui.colored_label(egui::Color32::LIGHT_RED, e);
                }
                ui.separator();
                let mut submitted = false;
                ui.horizontal(|ui| {
                    ui.label("File name:");
                    let field =
                        ui.add(egui::TextEdit::singleline(&mut self.name).desired_width(260.0));
                    // Enter in the name box confirms, as in any file dialog.
                    submitted = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                });
                ui.horizontal(|ui| {
                    let ok = match self.purpose {
                        Purpose::Load | Purpose::LoadGesture => "Load",
                        Purpose::Save | Purpose::SaveGesture => "Save",
                        Purpose::Export => "Export",
                    };
                    let named = !self.name.trim().is_empty();
                    if ui.add_enabled(named, egui::Button::new(ok)).clicked()
                        || (submitted && named)
                    {
                        let name = self.name.trim();
                        let path = if Path::new(name).is_absolute() {
                            PathBuf::from(name)
                        } else {
                            self.folder.join(name)
                        };
                        result = Some(Some(path));
                    }
                    if ui.button("Cancel").clicked() {
                        result = Some(None);
                    }
                });
            });
        result
    }
}
