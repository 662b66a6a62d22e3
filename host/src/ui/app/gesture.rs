//! The gesture tool: recording a stroke drawn into a window, and painting the stroke and the heads that follow it.

use super::*;

impl CetApp {
    /// Records the gesture tool's stroke in window `i`: press, drag, release.
    pub(super) fn record_stroke(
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
    pub(super) fn paint_gesture(&self, painter: &egui::Painter, projection: &Projection, i: usize) {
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
}
