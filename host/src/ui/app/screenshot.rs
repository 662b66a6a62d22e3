//! `cet gui --screenshot`: capturing the window after a number of frames, with the windows' rectangles beside it.

use super::*;

impl CetApp {
    pub(super) fn handle_screenshot(&mut self, ctx: &egui::Context) {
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

pub(super) fn save_png(path: &std::path::Path, image: &egui::ColorImage) -> Result<(), String> {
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
pub(super) fn save_cells(path: &std::path::Path, cells: &[Option<[f32; 4]>]) -> Result<(), String> {
    let file = path.with_extension("cells.json");
    let json = serde_json::json!({ "pictures": cells });
    std::fs::write(&file, json.to_string() + "\n")
        .map_err(|e| format!("{}: cannot write: {e}", file.display()))
}
