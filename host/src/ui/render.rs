//! Renders a phenotype's [`DrawList`] into a window of the grid through a
//! [`crate::view::Projection`] (the mapping exported pictures use too), text
//! laid out by egui.
//!
//! A window's shapes are collected and handed to egui at once (each
//! `Painter::add` takes the context's lock), and a polyline is one path with
//! the points closer than [`MIN_STEP`] pixels to the last one dropped: a
//! curve of a thousand samples in a window a hundred pixels wide is
//! otherwise a thousand shapes, most of them shorter than a pixel.
//!
//! What is drawn where is decided once, in [`crate::view::marks`], for the
//! window and exported pictures alike; this module only paints marks.

use eframe::egui::{Color32, FontId, Painter, Pos2, Rect, Shape, Stroke};
use glam::Vec2;
use phenotype_api::{DrawList, Rgba};

use crate::view::{for_each_mark, marks, Mark};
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

/// Paints `list` into the window; text species lay their text out as
/// paragraphs wrapped to the window. `scratch` is reused between frames.
pub fn paint(painter: &Painter, projection: &Projection, list: &DrawList, scratch: &mut Vec<Vec2>) {
    let vp = projection.viewport();
    let text_area = Rect::from_min_max(pos(vp.min), pos(vp.max)).shrink(marks::PARAGRAPH_MARGIN);
    let mut y = text_area.top() + marks::PARAGRAPH_TOP;
    let mut shapes: Vec<Shape> = Vec::new();
    for_each_mark(projection, list, scratch, |mark| match mark {
        Mark::Stroke {
            points,
            width,
            color: c,
        } => {
            let path = thinned(points);
            let stroke = Stroke::new(width, color(c));
            if let [a, b] = path[..] {
                shapes.push(Shape::line_segment([a, b], stroke));
            } else {
                shapes.push(Shape::line(path, stroke));
            }
        }
        Mark::Fill { points, color: c } => {
            let pts: Vec<Pos2> = points.iter().map(|p| pos(*p)).collect();
            shapes.push(Shape::convex_polygon(pts, color(c), Stroke::NONE));
        }
        Mark::Rect { a, b, color: c } => {
            shapes.push(Shape::rect_filled(
                Rect::from_two_pos(pos(a), pos(b)),
                0.0,
                color(c),
            ));
        }
        Mark::Circle {
            center,
            radius,
            width,
            color: c,
        } => {
            shapes.push(Shape::circle_stroke(
                pos(center),
                radius,
                Stroke::new(width, color(c)),
            ));
        }
        Mark::Disc {
            center,
            radius,
            color: c,
        } => {
            shapes.push(Shape::circle_filled(pos(center), radius, color(c)));
        }
        Mark::Text {
            anchor,
            size,
            color: c,
            text,
        } => {
            let galley =
                painter.layout_no_wrap(text.to_owned(), FontId::proportional(size), color(c));
            shapes.push(Shape::galley(pos(anchor), galley, color(c)));
        }
        Mark::Paragraph {
            size,
            color: c,
            text,
        } => {
            if y > text_area.bottom() {
                return;
            }
            let galley = painter.layout(
                text.to_owned(),
                FontId::proportional(size),
                color(c),
                text_area.width(),
            );
            let h = galley.size().y;
            shapes.push(Shape::galley(
                Pos2::new(text_area.left(), y),
                galley,
                color(c),
            ));
            y += h + size * marks::PARAGRAPH_GAP;
        }
    });
    painter.extend(shapes);
}
