//! The window's backend of the painting pipeline (`view::canvas`):
//! a picture painted with egui, through a [`crate::view::Projection`] (the
//! mapping exported pictures use too), text measured and laid out by egui.
//!
//! A window's shapes are collected and handed to egui at once (each
//! `Painter::add` takes the context's lock), and a polyline is one path with
//! the points closer than [`MIN_STEP`] pixels to the last one dropped: a
//! curve of a thousand samples in a window a hundred pixels wide is
//! otherwise a thousand shapes, most of them shorter than a pixel.

use eframe::egui::{Color32, FontId, Painter, Pos2, Rect, Shape, Stroke};
use glam::Vec2;
use phenotype_api::{DrawList, Rgba};

use crate::view::canvas::{self, Canvas, Picture};
pub use crate::view::{Camera, Projection, Viewport};

/// The egui point of a view pixel.
pub fn pos(v: Vec2) -> Pos2 {
    Pos2::new(v.x, v.y)
}

/// The view pixel of an egui point.
pub fn vec(p: Pos2) -> Vec2 {
    Vec2::new(p.x, p.y)
}

/// The viewport of an egui rectangle.
pub fn viewport(rect: Rect) -> Viewport {
    Viewport::new(vec(rect.min), vec(rect.max))
}

fn color(c: Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c.r, c.g, c.b, c.a)
}

/// Polyline points closer than this (in pixels) to the last point kept are
/// dropped when painting: invisible, and each costs a tessellated segment.
pub const MIN_STEP: f32 = 0.75;

/// `points` as a path to stroke, without the points closer than
/// [`MIN_STEP`] to the last one kept (the last point is always kept, so the
/// line ends where it should).
fn thinned(points: &[Vec2]) -> Vec<Pos2> {
    let mut out: Vec<Pos2> = Vec::with_capacity(points.len().min(256));
    let Some((&last, rest)) = points.split_last() else {
        return out;
    };
    for &p in rest {
        match out.last() {
            Some(&q) if vec(q).distance_squared(p) < MIN_STEP * MIN_STEP => {}
            _ => out.push(pos(p)),
        }
    }
    if out.len() > 1
        && out
            .last()
            .is_some_and(|&q| vec(q).distance_squared(last) < MIN_STEP * MIN_STEP)
    {
        out.pop();
    }
    out.push(pos(last));
    out
}

/// The canvas of one window: shapes gathered for one `Painter::extend`.
struct EguiCanvas<'a> {
    painter: &'a Painter,
    shapes: Vec<Shape>,
}

impl Canvas for EguiCanvas<'_> {
    fn stroke(&mut self, points: &[Vec2], width: f32, c: Rgba) {
        let path = thinned(points);
        let stroke = Stroke::new(width, color(c));
        if let [a, b] = path[..] {
            self.shapes.push(Shape::line_segment([a, b], stroke));
        } else {
            self.shapes.push(Shape::line(path, stroke));
        }
    }

    fn fill(&mut self, points: &[Vec2], c: Rgba) {
        let pts: Vec<Pos2> = points.iter().map(|p| pos(*p)).collect();
        self.shapes
            .push(Shape::convex_polygon(pts, color(c), Stroke::NONE));
    }

    fn rect(&mut self, a: Vec2, b: Vec2, c: Rgba) {
        self.shapes.push(Shape::rect_filled(
            Rect::from_two_pos(pos(a), pos(b)),
            0.0,
            color(c),
        ));
    }

    fn circle(&mut self, center: Vec2, radius: f32, width: f32, c: Rgba) {
        self.shapes.push(Shape::circle_stroke(
            pos(center),
            radius,
            Stroke::new(width, color(c)),
        ));
    }

    fn disc(&mut self, center: Vec2, radius: f32, c: Rgba) {
        self.shapes
            .push(Shape::circle_filled(pos(center), radius, color(c)));
    }

    fn text(&mut self, top_left: Vec2, size: f32, c: Rgba, text: &str) {
        let galley =
            self.painter
                .layout_no_wrap(text.to_owned(), FontId::proportional(size), color(c));
        self.shapes
            .push(Shape::galley(pos(top_left), galley, color(c)));
    }

    fn text_width(&mut self, text: &str, size: f32) -> f32 {
        // egui keeps laid-out text from frame to frame: measuring the same
        // word again is a lookup (cheaper than summing glyph widths under
        // the fonts' lock, measured).
        self.painter
            .layout_no_wrap(text.to_owned(), FontId::proportional(size), Color32::WHITE)
            .size()
            .x
    }

    fn line_height(&mut self, size: f32) -> f32 {
        self.painter
            .ctx()
            .fonts_mut(|f| f.row_height(&FontId::proportional(size)))
    }
}

/// Paints `list` as `picture` into the window through `projection`: its
/// backdrop, its marks, a text species' paragraphs wrapped to the window.
/// `scratch` is reused between frames.
pub fn paint(
    painter: &Painter,
    picture: &Picture,
    projection: &Projection,
    list: &DrawList,
    scratch: &mut Vec<Vec2>,
) {
    let mut canvas = EguiCanvas {
        painter,
        shapes: Vec::new(),
    };
    canvas::paint(&mut canvas, picture, projection, list, scratch);
    painter.extend(canvas.shapes);
}
