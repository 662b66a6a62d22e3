//! How a phenotype's picture space maps to pixels, shared by the window and
//! by exported pictures so that both show the same thing: plane coordinates
//! fitted into a viewport (aspect kept, y up), world coordinates projected
//! through an orbiting camera that follows the figure.
//!
//! No egui here: screen points are [`Vec2`] pixels, y down.

pub mod canvas;
pub mod framing;
pub mod marks;

pub use marks::{for_each_mark, Mark};

use glam::{Mat4, Vec2, Vec3, Vec4};
use phenotype_api::{Bounds, DrawList, Point3, Space, View, ViewKind};

/// A rectangle of pixels on screen (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewport {
    /// Top-left corner.
    pub min: Vec2,
    /// Bottom-right corner.
    pub max: Vec2,
}

impl Viewport {
    /// The viewport from `min` to `max`.
    pub fn new(min: Vec2, max: Vec2) -> Self {
        Self { min, max }
    }

    /// A `width` x `height` picture with its corner at the origin.
    pub fn sized(width: f32, height: f32) -> Self {
        Self::new(Vec2::ZERO, Vec2::new(width, height))
    }

    /// Width in pixels.
    pub fn width(&self) -> f32 {
        self.max.x - self.min.x
    }

    /// Height in pixels.
    pub fn height(&self) -> f32 {
        self.max.y - self.min.y
    }

    /// The centre.
    pub fn center(&self) -> Vec2 {
        (self.min + self.max) * 0.5
    }
}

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

/// How quickly a following camera catches up with its figure: the share of
/// the remaining distance left after one second.
const FOLLOW_LEFT_AFTER_ONE_SECOND: f32 = 0.046;

impl Camera {
    /// The default camera of a view: it frames the view's ground region.
    pub fn for_view(view: &View) -> Self {
        let b = view.bounds;
        let extent = (b.max_x - b.min_x).max(b.max_y - b.min_y).max(0.1);
        Self {
            yaw: 0.6,
            pitch: 0.45,
            distance: extent * 0.65,
        }
    }

    /// Orbits by a mouse drag of `(dx, dy)` pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.01;
        self.pitch = (self.pitch + dy * 0.01).clamp(-0.2, 1.5);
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

/// Where a following camera looks after `dt` seconds: from `previous` (none
/// at the first frame) smoothly towards `seen`, the figure's head on the
/// ground (or the centre of its drawing), so a walker stays in view without
/// the picture jerking with every step.
pub fn follow(previous: Option<Vec3>, seen: Vec3, dt: f32) -> Vec3 {
    let Some(previous) = previous else {
        return seen;
    };
    let keep = FOLLOW_LEFT_AFTER_ONE_SECOND.powf(dt.clamp(0.0, 1.0));
    seen.lerp(previous, keep)
}

/// What a following camera should look at in a frame: the head (projected to
/// the ground) when the species tracks one, else the centre of the frame's
/// world points.
pub fn camera_subject(head: Option<Point3>, list: &DrawList) -> Option<Vec3> {
    head.map(|h| Vec3::new(h.x, 0.0, h.z))
        .or_else(|| world_center(list))
}

/// Maps one frame's coordinates to screen points.
#[derive(Debug, Clone)]
pub struct Projection {
    kind: ViewKind,
    viewport: Viewport,
    // Plane: screen = origin + (x, -y) * scale.
    origin: Vec2,
    scale: f32,
    bounds_min: (f32, f32),
    // Space.
    view_proj: Mat4,
}

impl Projection {
    /// The projection of `viewport` for `view`; `camera` and `target`
    /// matter for 3D views only.
    pub fn new(view: &View, viewport: Viewport, camera: &Camera, target: Vec3) -> Self {
        let b = view.bounds;
        let (w, h) = (b.max_x - b.min_x, b.max_y - b.min_y);
        let scale = (viewport.width() / w).min(viewport.height() / h);
        // Centre the picture space in the viewport (letterbox).
        let c = viewport.center();
        let origin = Vec2::new(c.x - 0.5 * w * scale, c.y + 0.5 * h * scale);
        let aspect = viewport.width() / viewport.height().max(1.0);
        let eye = camera.eye(target);
        let view_m = glam::camera::rh::view::look_at_mat4(eye, target, Vec3::Y);
        let proj = glam::camera::rh::proj::opengl::perspective(0.8, aspect.max(0.01), 0.05, 1000.0);
        Self {
            kind: view.kind,
            viewport,
            origin,
            scale,
            bounds_min: (b.min_x, b.min_y),
            view_proj: proj * view_m,
        }
    }

    /// The viewport this projects into.
    pub fn viewport(&self) -> Viewport {
        self.viewport
    }

    /// The view's kind (plane, space or text).
    pub fn kind(&self) -> ViewKind {
        self.kind
    }

    /// Pixels per plane unit.
    pub fn scale(&self) -> f32 {
        self.scale
    }

    /// A plane point on screen.
    pub fn plane(&self, x: f32, y: f32) -> Vec2 {
        Vec2::new(
            self.origin.x + (x - self.bounds_min.0) * self.scale,
            self.origin.y - (y - self.bounds_min.1) * self.scale,
        )
    }

    /// The plane point under a screen position (the inverse of [`Self::plane`]).
    pub fn unplane(&self, p: Vec2) -> (f32, f32) {
        (
            self.bounds_min.0 + (p.x - self.origin.x) / self.scale,
            self.bounds_min.1 + (self.origin.y - p.y) / self.scale,
        )
    }

    /// A world point on screen and its pixels per world unit there; `None`
    /// behind the camera.
    pub fn world(&self, p: Point3) -> Option<(Vec2, f32)> {
        let clip = self.view_proj * Vec4::new(p.x, p.y, p.z, 1.0);
        if clip.w <= 0.05 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        let c = self.viewport.center();
        let pos = Vec2::new(
            c.x + ndc.x * 0.5 * self.viewport.width(),
            c.y - ndc.y * 0.5 * self.viewport.height(),
        );
        // Perspective: one world unit spans about this many pixels here.
        let per_unit = self.viewport.height() / clip.w;
        Some((pos, per_unit))
    }

    /// The point of the plane through `origin` spanned by `right` and `up`
    /// under a screen position, in that plane's coordinates (space views; the
    /// gesture tool draws on the camera's view plane this way).
    pub fn screen_to_plane(
        &self,
        pos: Vec2,
        origin: Vec3,
        right: Vec3,
        up: Vec3,
    ) -> Option<(f32, f32)> {
        let c = self.viewport.center();
        let ndc_x = (pos.x - c.x) / (0.5 * self.viewport.width());
        let ndc_y = -(pos.y - c.y) / (0.5 * self.viewport.height());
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

    /// A point of a command on screen, by its space, and pixels per unit
    /// there.
    pub fn point(&self, space: Space, p: Point3) -> Option<(Vec2, f32)> {
        if space == Space::WORLD && self.kind == ViewKind::SPACE {
            self.world(p)
        } else {
            Some((self.plane(p.x, p.y), self.scale))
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

/// How far past each edge of its declared space a plane picture's shown
/// area may grow, in multiples of that space's width (or height).
pub const MAX_FIT: f32 = 1.5;

/// The area of a plane picture to show in a window: the declared space
/// `declared`, grown to hold every plane point of `list` (with its circle's
/// radius) and never smaller than `previous` (so a moving picture does not
/// pump), at most [`MAX_FIT`] past each edge (a stray point cannot shrink
/// the picture to nothing). A picture that stays inside its space is shown
/// exactly as declared.
pub fn fit_plane(declared: Bounds, previous: Option<Bounds>, list: &DrawList) -> Bounds {
    let mut b = previous.unwrap_or(declared);
    for c in list.commands() {
        if c.space != Space::PLANE {
            continue;
        }
        let r = if c.shape == phenotype_api::Shape::CIRCLE || c.shape == phenotype_api::Shape::DISC
        {
            c.size.max(0.0)
        } else {
            0.0
        };
        for p in list.points_of(c).unwrap_or(&[]) {
            b.min_x = b.min_x.min(p.x - r);
            b.max_x = b.max_x.max(p.x + r);
            b.min_y = b.min_y.min(p.y - r);
            b.max_y = b.max_y.max(p.y + r);
        }
    }
    let (w, h) = (
        declared.max_x - declared.min_x,
        declared.max_y - declared.min_y,
    );
    Bounds {
        min_x: b.min_x.max(declared.min_x - MAX_FIT * w),
        max_x: b.max_x.min(declared.max_x + MAX_FIT * w),
        min_y: b.min_y.max(declared.min_y - MAX_FIT * h),
        max_y: b.max_y.min(declared.max_y + MAX_FIT * h),
    }
}

/// The backdrop colours of a picture, as the window paints them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Backdrop {
    /// Behind everything (the window cell).
    pub background: [u8; 3],
    /// The picture space of plane views.
    pub paper: [u8; 3],
}

impl Backdrop {
    /// The window's colours in its dark or light theme.
    pub fn for_theme(dark: bool) -> Self {
        if dark {
            Self {
                background: [24, 24, 24],
                paper: [32, 32, 32],
            }
        } else {
            Self {
                background: [250, 250, 250],
                paper: [255, 255, 255],
            }
        }
    }

    /// The paper text species are printed on, whatever the theme.
    pub const TEXT_PAPER: [u8; 3] = [246, 243, 234];
}

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::Rgba;

    const SPACE: Bounds = Bounds {
        min_x: -1.0,
        min_y: -1.0,
        max_x: 1.0,
        max_y: 1.0,
    };

    #[test]
    fn a_picture_inside_its_space_is_shown_as_declared() {
        let mut list = DrawList::new();
        list.line([-0.5, 0.0], [0.9, 0.9], Rgba::BLACK, 0.01);
        list.disc([0.0, 0.0], 0.5, Rgba::BLACK);
        assert_eq!(fit_plane(SPACE, None, &list), SPACE);
    }

    #[test]
    fn a_picture_past_its_space_grows_the_area_shown_and_it_never_shrinks() {
        let mut list = DrawList::new();
        list.line([0.0, 0.0], [1.4, -1.2], Rgba::BLACK, 0.01);
        list.disc([-1.0, 0.5], 0.25, Rgba::BLACK);
        let grown = fit_plane(SPACE, None, &list);
        assert_eq!(
            grown,
            Bounds {
                min_x: -1.25,
                min_y: -1.2,
                max_x: 1.4,
                max_y: 1.0
            }
        );
        list.clear();
        list.line([0.0, 0.0], [0.1, 0.1], Rgba::BLACK, 0.01);
        assert_eq!(fit_plane(SPACE, Some(grown), &list), grown);
        // A stray point far away grows it only so far.
        list.line([0.0, 0.0], [1e6, 0.0], Rgba::BLACK, 0.01);
        assert_eq!(fit_plane(SPACE, None, &list).max_x, 1.0 + 2.0 * MAX_FIT);
    }
}
