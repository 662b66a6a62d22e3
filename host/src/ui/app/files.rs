//! The in-window file dialog and what each of its purposes does with the chosen file.

use super::*;

impl CetApp {
    pub(super) fn file_dialog(&mut self, ctx: &egui::Context) {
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
}
