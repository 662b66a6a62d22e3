//! Renders a phenotype's [`DrawList`] into a window of the grid through a
//! [`crate::view::Projection`] (the mapping exported pictures use too), text
//! laid out by egui.
//!
//! Painting uses egui shapes that need no heap allocation (segments, circles,
//! rectangles); polylines are drawn segment by segment for that reason. Only
//! filled polygons and text allocate, once per primitive.
//!
//! What is drawn where is decided once, in [`crate::view::marks`], for the
//! window and exported pictures alike; this module only paints marks.

use eframe::egui::{self, Color32, FontId, Painter, Pos2, Rect, Stroke};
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

/// Paints `list` into the window; text species lay their text out as
/// paragraphs wrapped to the window. `scratch` is reused between frames.
pub fn paint(painter: &Painter, projection: &Projection, list: &DrawList, scratch: &mut Vec<Vec2>) {
    let vp = projection.viewport();
    let text_area = Rect::from_min_max(pos(vp.min), pos(vp.max)).shrink(marks::PARAGRAPH_MARGIN);
    let mut y = text_area.top() + marks::PARAGRAPH_TOP;
    for_each_mark(projection, list, scratch, |mark| match mark {
        Mark::Stroke {
            points,
            width,
            color: c,
        } => {
            let stroke = Stroke::new(width, color(c));
            for pair in points.windows(2) {
                painter.line_segment([pos(pair[0]), pos(pair[1])], stroke);
            }
        }
        Mark::Fill { points, color: c } => {
            let pts: Vec<Pos2> = points.iter().map(|p| pos(*p)).collect();
            painter.add(egui::Shape::convex_polygon(pts, color(c), Stroke::NONE));
        }
        Mark::Rect { a, b, color: c } => {
            painter.rect_filled(Rect::from_two_pos(pos(a), pos(b)), 0.0, color(c));
        }
        Mark::Circle {
            center,
            radius,
            width,
            color: c,
        } => {
            painter.circle_stroke(pos(center), radius, Stroke::new(width, color(c)));
        }
        Mark::Disc {
            center,
            radius,
            color: c,
        } => {
            painter.circle_filled(pos(center), radius, color(c));
        }
        Mark::Text {
            anchor,
            size,
            color: c,
            text,
        } => {
            painter.text(
                pos(anchor),
                egui::Align2::LEFT_TOP,
                text,
                FontId::proportional(size),
                color(c),
            );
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
            painter.galley(Pos2::new(text_area.left(), y), galley, color(c));
            y += h + size * marks::PARAGRAPH_GAP;
        }
    });
}
