//! Renders a phenotype's [`DrawList`] into a window of the grid: plane
//! coordinates mapped to the window (aspect kept, y up), world coordinates
//! projected through an orbiting camera, text laid out by egui.
//!
//! Painting uses egui shapes that need no heap allocation (segments, circles,
//! rectangles); polylines are drawn segment by segment for that reason. Only
//! filled polygons and text allocate, once per primitive.

use eframe::egui::{self, Color32, FontId, Painter, Pos2, Rect, Stroke};
use glam::{Mat4, Vec3, Vec4};
use phenotype_api::{DrawCommand, DrawList, Point3, Rgba, Shape, Space, View, ViewKind};

/// An orbiting camera for 3D species: it looks at a target from a distance,
/// turned by yaw about the vertical axis and pitched down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Radians about the vertical axis.
    pub yaw: f32,
    /// Radians above the horizon.
    pub pitch: f32,
    /// Distance from the target.
    pub distance: f32,
}

impl Camera {
    /// A camera framing the view's ground region.
    pub fn for_view(view: &View) -> Self {
        let b = view.bounds;
        let extent = (b.max_x - b.min_x).max(b.max_y - b.min_y).max(0.1);
        Self {
            yaw: 0.6,
            pitch: 0.45,
            distance: extent * 0.65,
        }
    }

    /// Orbits by a mouse drag of `delta` pixels.
    pub fn orbit(&mut self, delta: egui::Vec2) {
        self.yaw -= delta.x * 0.01;
        self.pitch = (self.pitch + delta.y * 0.01).clamp(-0.2, 1.5);
    }

    /// Zooms by a scroll of `amount` pixels.
    pub fn zoom(&mut self, amount: f32) {
        self.distance = (self.distance * (-amount * 0.002).exp()).clamp(0.2, 500.0);
    }

    /// The camera's position for a target.
    pub fn eye(&self, target: Vec3) -> Vec3 {
        let dir = Vec3::new(
            self.pitch.cos() * self.yaw.sin(),
            self.pitch.sin(),
            self.pitch.cos() * self.yaw.cos(),
        );
        target + dir * self.distance
    }

    /// The view plane through `target` facing this camera (for gestures):
    /// its right and up axes in world coordinates.
    pub fn plane_axes(&self, target: Vec3) -> (Vec3, Vec3) {
        let forward = (target - self.eye(target)).normalize_or_zero();
        let right = forward.cross(Vec3::Y).normalize_or_zero();
        let up = right.cross(forward).normalize_or_zero();
        (right, up)
    }
}

/// Maps one frame's coordinates to screen points.
pub struct Projection {
    kind: ViewKind,
    rect: Rect,
    // Plane: screen = origin + (x, -y) * scale.
    origin: Pos2,
    scale: f32,
    bounds_min: (f32, f32),
    // Space.
    view_proj: Mat4,
}

impl Projection {
    /// The projection of a window `rect` for `view`; `camera` and `target`
    /// matter for 3D views only.
    pub fn new(view: &View, rect: Rect, camera: &Camera, target: Vec3) -> Self {
        let b = view.bounds;
        let (w, h) = (b.max_x - b.min_x, b.max_y - b.min_y);
        let scale = (rect.width() / w).min(rect.height() / h);
        // Centre the picture space in the window (letterbox).
        let origin = Pos2::new(
            rect.center().x - 0.5 * w * scale,
            rect.center().y + 0.5 * h * scale,
        );
        let aspect = rect.width() / rect.height().max(1.0);
        let eye = camera.eye(target);
        let view_m = glam::camera::rh::view::look_at_mat4(eye, target, Vec3::Y);
        let proj = glam::camera::rh::proj::opengl::perspective(0.8, aspect.max(0.01), 0.05, 1000.0);
        Self {
            kind: view.kind,
            rect,
            origin,
            scale,
            bounds_min: (b.min_x, b.min_y),
            view_proj: proj * view_m,
        }
    }

    /// A plane point on screen.
    pub fn plane(&self, x: f32, y: f32) -> Pos2 {
        Pos2::new(
            self.origin.x + (x - self.bounds_min.0) * self.scale,
            self.origin.y - (y - self.bounds_min.1) * self.scale,
        )
    }

    /// The plane point under a screen position (the inverse of [`Self::plane`]).
    pub fn unplane(&self, p: Pos2) -> (f32, f32) {
        (
            self.bounds_min.0 + (p.x - self.origin.x) / self.scale,
            self.bounds_min.1 + (self.origin.y - p.y) / self.scale,
        )
    }

    /// A world point on screen and its pixels per world unit there; `None`
    /// behind the camera.
    pub fn world(&self, p: Point3) -> Option<(Pos2, f32)> {
        let clip = self.view_proj * Vec4::new(p.x, p.y, p.z, 1.0);
        if clip.w <= 0.05 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        let pos = Pos2::new(
            self.rect.center().x + ndc.x * 0.5 * self.rect.width(),
            self.rect.center().y - ndc.y * 0.5 * self.rect.height(),
        );
        // Perspective: one world unit spans about this many pixels here.
        let per_unit = self.rect.height() / clip.w;
        Some((pos, per_unit))
    }

    /// The point of the plane through `origin` spanned by `right` and `up`
    /// under a screen position, in that plane's coordinates (space views; the
    /// gesture tool draws on the camera's view plane this way).
    pub fn screen_to_plane(
        &self,
        pos: Pos2,
        origin: Vec3,
        right: Vec3,
        up: Vec3,
    ) -> Option<(f32, f32)> {
        let ndc_x = (pos.x - self.rect.center().x) / (0.5 * self.rect.width());
        let ndc_y = -(pos.y - self.rect.center().y) / (0.5 * self.rect.height());
        let inverse = self.view_proj.inverse();
        let near = inverse.project_point3(Vec3::new(ndc_x, ndc_y, -1.0));
        let far = inverse.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        let dir = far - near;
        let normal = right.cross(up);
        let denom = dir.dot(normal);
        if denom.abs() < 1e-9 {
            return None;
        }
        let t = (origin - near).dot(normal) / denom;
        let hit = near + dir * t;
        let d = hit - origin;
        Some((d.dot(right), d.dot(up)))
    }

    /// Whether this projects world points through a camera.
    pub fn is_space(&self) -> bool {
        self.kind == ViewKind::SPACE
    }

    /// A point of a command on screen, by its space.
    fn point(&self, space: Space, p: Point3) -> Option<(Pos2, f32)> {
        if space == Space::WORLD && self.kind == ViewKind::SPACE {
            self.world(p)
        } else {
            Some((self.plane(p.x, p.y), self.scale))
        }
    }
}

fn color(c: Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c.r, c.g, c.b, c.a)
}

/// Paints `list` into the window; text species lay their text out as
/// paragraphs wrapped to the window.
pub fn paint(painter: &Painter, projection: &Projection, list: &DrawList) {
    if projection.kind == ViewKind::TEXT {
        paint_text_view(painter, projection, list);
        return;
    }
    for c in list.commands() {
        let Some(points) = list.points_of(c) else {
            continue;
        };
        paint_command(painter, projection, list, c, points);
    }
}

fn paint_command(
    painter: &Painter,
    pr: &Projection,
    list: &DrawList,
    c: &DrawCommand,
    points: &[Point3],
) {
    let col = color(c.color);
    let stroke_at = |per_unit: f32| Stroke::new((c.width * per_unit).max(0.75), col);
    match c.shape {
        Shape::LINE | Shape::POLYLINE => {
            for pair in points.windows(2) {
                if let (Some((a, s)), Some((b, _))) =
                    (pr.point(c.space, pair[0]), pr.point(c.space, pair[1]))
                {
                    painter.line_segment([a, b], stroke_at(s));
                }
            }
        }
        Shape::POLYGON => {
            let pts: Vec<Pos2> = points
                .iter()
                .filter_map(|p| pr.point(c.space, *p).map(|(q, _)| q))
                .collect();
            if pts.len() >= 3 {
                painter.add(egui::Shape::convex_polygon(pts, col, Stroke::NONE));
            }
        }
        Shape::RECT => {
            if let [a, b] = points {
                if let (Some((a, _)), Some((b, _))) = (pr.point(c.space, *a), pr.point(c.space, *b))
                {
                    painter.rect_filled(Rect::from_two_pos(a, b), 0.0, col);
                }
            }
        }
        Shape::CIRCLE | Shape::DISC => {
            if let Some(p) = points.first() {
                if let Some((center, s)) = pr.point(c.space, *p) {
                    let r = (c.size * s).max(0.5);
                    if c.shape == Shape::DISC {
                        painter.circle_filled(center, r, col);
                    } else {
                        painter.circle_stroke(center, r, stroke_at(s));
                    }
                }
            }
        }
        Shape::TEXT => {
            if let (Some(p), Some(text)) = (points.first(), list.text_of(c)) {
                if let Some((anchor, s)) = pr.point(c.space, *p) {
                    let size = (c.size * s).clamp(6.0, 64.0);
                    painter.text(
                        anchor,
                        egui::Align2::LEFT_TOP,
                        text,
                        FontId::proportional(size),
                        col,
                    );
                }
            }
        }
        _ => {} // a shape from a newer ABI: skipped
    }
}

fn paint_text_view(painter: &Painter, pr: &Projection, list: &DrawList) {
    let rect = pr.rect.shrink(8.0);
    // Below the window's id and buttons.
    let mut y = rect.top() + 14.0;
    for c in list.commands() {
        if c.shape != Shape::TEXT {
            continue;
        }
        let Some(text) = list.text_of(c) else {
            continue;
        };
        let size = (c.size * pr.scale).clamp(11.0, 22.0);
        let galley = painter.layout(
            text.to_owned(),
            FontId::proportional(size),
            color(c.color),
            rect.width(),
        );
        let h = galley.size().y;
        painter.galley(Pos2::new(rect.left(), y), galley, color(c.color));
        y += h + size * 0.4;
        if y > rect.bottom() {
            break;
        }
    }
}

/// The centre of a frame's world points (where a 3D camera should look), on
/// the ground; `None` when there are none.
pub fn world_center(list: &DrawList) -> Option<Vec3> {
    let mut sum = Vec3::ZERO;
    let mut n = 0usize;
    for c in list.commands() {
        if c.space != Space::WORLD {
            continue;
        }
        if let Some(points) = list.points_of(c) {
            for p in points {
                sum += Vec3::new(p.x, 0.0, p.z);
                n += 1;
            }
        }
    }
    (n > 0).then(|| sum / n as f32)
}
