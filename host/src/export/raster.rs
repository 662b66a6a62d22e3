//! Frames as pixels, on the CPU: the raster backend of the painting
//! pipeline ([`crate::view::canvas`]), the picture the window paints filled
//! and stroked anti-aliased by tiny-skia, text traced from the window's
//! font.

use glam::{Vec2, Vec3};
use phenotype_api::{Bounds, DrawList, Rgba, View};
use tiny_skia::{
    Color, FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform,
};

use super::font::{Font, Pen};
use crate::view::{
    canvas::{self, Canvas, Picture},
    Backdrop, Camera, Projection, Viewport,
};

/// Paints frames of one view at one size.
pub struct Painter {
    /// The view as shown (a plane picture's area may be larger than its
    /// declared space).
    view: View,
    /// The declared picture space of a plane view, painted as paper.
    paper: Bounds,
    width: u32,
    height: u32,
    camera: Camera,
    backdrop: Backdrop,
    font: Option<Font>,
    scratch: Vec<Vec2>,
    blank: Pixmap,
}

impl Painter {
    /// A painter of `width` x `height` pictures of `view` (its bounds the
    /// area shown; `paper` the declared picture space of a plane view), seen
    /// by `camera` (3D views), over `backdrop`. `None` when the size is zero or too big
    /// for one picture.
    pub fn new(
        view: View,
        paper: Bounds,
        width: u32,
        height: u32,
        camera: Camera,
        backdrop: Backdrop,
    ) -> Option<Self> {
        let blank = Pixmap::new(width, height)?;
        Some(Self {
            blank,
            view,
            paper,
            width,
            height,
            camera,
            backdrop,
            font: Font::window(),
            scratch: Vec::new(),
        })
    }

    /// The projection of a frame whose camera looks at `target`.
    pub fn projection(&self, target: Vec3) -> Projection {
        Projection::new(
            &self.view,
            Viewport::sized(self.width as f32, self.height as f32),
            &self.camera,
            target,
        )
    }

    /// Paints one frame: `list` as the phenotype drew it, the camera looking
    /// at `target`.
    pub fn paint(&mut self, list: &DrawList, target: Vec3) -> Pixmap {
        let projection = self.projection(target);
        let picture = Picture {
            kind: self.view.kind,
            paper: self.paper,
            backdrop: self.backdrop,
        };
        let mut canvas = PixmapCanvas {
            pixmap: self.blank.clone(),
            font: self.font.as_ref(),
        };
        canvas::paint(&mut canvas, &picture, &projection, list, &mut self.scratch);
        canvas.pixmap
    }
}

/// The raster backend of the painting pipeline: anti-aliased by
/// tiny-skia, text traced from the window's font.
struct PixmapCanvas<'a> {
    pixmap: Pixmap,
    font: Option<&'a Font>,
}

impl Canvas for PixmapCanvas<'_> {
    fn stroke(&mut self, points: &[Vec2], width: f32, color: Rgba) {
        if let Some(path) = path_through(points, false) {
            let stroke = Stroke {
                width,
                line_cap: LineCap::Butt,
                line_join: LineJoin::Round,
                ..Stroke::default()
            };
            self.pixmap
                .stroke_path(&path, &paint(color), &stroke, Transform::identity(), None);
        }
    }

    fn fill(&mut self, points: &[Vec2], color: Rgba) {
        if let Some(path) = path_through(points, true) {
            fill(&mut self.pixmap, &path, color);
        }
    }

    fn rect(&mut self, a: Vec2, b: Vec2, color: Rgba) {
        fill_rect(&mut self.pixmap, a, b, rgba(color));
    }

    fn circle(&mut self, center: Vec2, radius: f32, width: f32, color: Rgba) {
        if let Some(path) = PathBuilder::from_circle(center.x, center.y, radius) {
            let stroke = Stroke {
                width,
                ..Stroke::default()
            };
            self.pixmap
                .stroke_path(&path, &paint(color), &stroke, Transform::identity(), None);
        }
    }

    fn disc(&mut self, center: Vec2, radius: f32, color: Rgba) {
        if let Some(path) = PathBuilder::from_circle(center.x, center.y, radius) {
            fill(&mut self.pixmap, &path, color);
        }
    }

    fn text(&mut self, top_left: Vec2, size: f32, color: Rgba, text: &str) {
        if let Some(font) = self.font {
            let baseline = top_left.y + font.ascent(size);
            text_line(
                &mut self.pixmap,
                font,
                text,
                size,
                top_left.x,
                baseline,
                color,
            );
        }
    }

    fn text_width(&mut self, text: &str, size: f32) -> f32 {
        self.font.map_or(0.0, |f| f.layout(text, size).1)
    }

    fn line_height(&mut self, size: f32) -> f32 {
        self.font.map_or(size, |f| f.line_height(size))
    }
}

fn rgba(c: Rgba) -> Color {
    Color::from_rgba8(c.r, c.g, c.b, c.a)
}

fn paint(c: Rgba) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(rgba(c));
    p.anti_alias = true;
    p
}

/// A path through `points`, closed for a polygon.
fn path_through(points: &[Vec2], close: bool) -> Option<tiny_skia::Path> {
    let (first, rest) = points.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first.x, first.y);
    for p in rest {
        pb.line_to(p.x, p.y);
    }
    if close {
        pb.close();
    }
    pb.finish()
}

/// Fills `path` anti-aliased.
fn fill(pixmap: &mut Pixmap, path: &tiny_skia::Path, color: Rgba) {
    pixmap.fill_path(
        path,
        &paint(color),
        FillRule::Winding,
        Transform::identity(),
        None,
    );
}

fn fill_rect(pixmap: &mut Pixmap, a: Vec2, b: Vec2, color: Color) {
    let (min, max) = (a.min(b), a.max(b));
    if let Some(rect) = Rect::from_ltrb(min.x, min.y, max.x, max.y) {
        let mut p = Paint::default();
        p.set_color(color);
        pixmap.fill_rect(rect, &p, Transform::identity(), None);
    }
}

/// Glyph outlines straight into a tiny-skia path.
struct PathPen(PathBuilder);

impl Pen for PathPen {
    fn move_to(&mut self, x: f32, y: f32) {
        self.0.move_to(x, y);
    }
    fn line_to(&mut self, x: f32, y: f32) {
        self.0.line_to(x, y);
    }
    fn quad_to(&mut self, cx: f32, cy: f32, x: f32, y: f32) {
        self.0.quad_to(cx, cy, x, y);
    }
    fn cubic_to(&mut self, c1x: f32, c1y: f32, c2x: f32, c2y: f32, x: f32, y: f32) {
        self.0.cubic_to(c1x, c1y, c2x, c2y, x, y);
    }
    fn close(&mut self) {
        self.0.close();
    }
}

fn text_line(
    pixmap: &mut Pixmap,
    font: &Font,
    text: &str,
    size: f32,
    left: f32,
    baseline: f32,
    color: Rgba,
) {
    let (glyphs, _) = font.layout(text, size);
    let mut pen = PathPen(PathBuilder::new());
    for g in glyphs {
        font.outline(g.glyph, size, left + g.x, baseline, &mut pen);
    }
    if let Some(path) = pen.0.finish() {
        fill(pixmap, &path, color);
    }
}
