//! One frame as SVG: the marks the window paints, as vector elements
//! (text as `<text>` in the window's font family, so it stays editable).

use std::fmt::Write as _;

use glam::{Vec2, Vec3};
use phenotype_api::{Bounds, DrawList, Rgba, View, ViewKind};

use super::font::Font;
use crate::view::{for_each_mark, marks, Backdrop, Camera, Mark, Projection, Viewport};

/// `list` as a `width` x `height` SVG document, seen as the window shows it
/// (`view`'s bounds the area shown, `paper` a plane view's declared space).
pub fn frame(
    view: &View,
    paper: Bounds,
    list: &DrawList,
    target: Vec3,
    camera: &Camera,
    (width, height): (u32, u32),
    backdrop: Backdrop,
) -> String {
    let (w, h) = (width as f32, height as f32);
    let projection = Projection::new(view, Viewport::sized(w, h), camera, target);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    let _ = writeln!(
        out,
        r#"<rect width="{width}" height="{height}" fill="{}"/>"#,
        hex(backdrop.background)
    );
    match view.kind {
        ViewKind::PLANE => {
            let b = paper;
            let (a, c) = (
                projection.plane(b.min_x, b.min_y),
                projection.plane(b.max_x, b.max_y),
            );
            rect(&mut out, a, c, &hex(backdrop.paper), 1.0);
        }
        ViewKind::TEXT => {
            rect(
                &mut out,
                Vec2::splat(3.0),
                Vec2::new(w - 3.0, h - 3.0),
                &hex(Backdrop::TEXT_PAPER),
                1.0,
            );
        }
        _ => {}
    }
    let font = Font::window();
    let text_left = marks::PARAGRAPH_MARGIN;
    let text_width = w - 2.0 * marks::PARAGRAPH_MARGIN;
    let mut y = marks::PARAGRAPH_MARGIN + marks::PARAGRAPH_TOP;
    let mut scratch = Vec::new();
    for_each_mark(&projection, list, &mut scratch, |mark| match mark {
        Mark::Stroke {
            points,
            width,
            color,
        } => {
            let _ = writeln!(
                out,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-opacity="{}" stroke-width="{width:.2}" stroke-linejoin="round"/>"#,
                point_list(points),
                hex_of(color),
                alpha(color)
            );
        }
        Mark::Fill { points, color } => {
            let _ = writeln!(
                out,
                r#"<polygon points="{}" fill="{}" fill-opacity="{}"/>"#,
                point_list(points),
                hex_of(color),
                alpha(color)
            );
        }
        Mark::Rect { a, b, color } => rect(&mut out, a, b, &hex_of(color), alpha(color)),
        Mark::Circle {
            center,
            radius,
            width,
            color,
        } => {
            let _ = writeln!(
                out,
                r#"<circle cx="{:.2}" cy="{:.2}" r="{radius:.2}" fill="none" stroke="{}" stroke-opacity="{}" stroke-width="{width:.2}"/>"#,
                center.x,
                center.y,
                hex_of(color),
                alpha(color)
            );
        }
        Mark::Disc {
            center,
            radius,
            color,
        } => {
            let _ = writeln!(
                out,
                r#"<circle cx="{:.2}" cy="{:.2}" r="{radius:.2}" fill="{}" fill-opacity="{}"/>"#,
                center.x,
                center.y,
                hex_of(color),
                alpha(color)
            );
        }
        Mark::Text {
            anchor,
            size,
            color,
            text,
        } => {
            let ascent = font.as_ref().map_or(size * 0.93, |f| f.ascent(size));
            text_element(&mut out, anchor.x, anchor.y + ascent, size, color, text);
        }
        Mark::Paragraph { size, color, text } => {
            let Some(font) = font.as_ref() else {
                return;
            };
            for line in font.wrap(text, size, text_width) {
                if y > h - marks::PARAGRAPH_MARGIN {
                    return;
                }
                text_element(
                    &mut out,
                    text_left,
                    y + font.ascent(size),
                    size,
                    color,
                    &line,
                );
                y += font.line_height(size);
            }
            y += size * marks::PARAGRAPH_GAP;
        }
    });
    out.push_str("</svg>\n");
    out
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn hex_of(c: Rgba) -> String {
    hex([c.r, c.g, c.b])
}

fn alpha(c: Rgba) -> f32 {
    (f32::from(c.a) / 255.0 * 1000.0).round() / 1000.0
}

fn point_list(points: &[Vec2]) -> String {
    let mut s = String::with_capacity(points.len() * 14);
    for p in points {
        let _ = write!(s, "{:.2},{:.2} ", p.x, p.y);
    }
    s.pop();
    s
}

fn rect(out: &mut String, a: Vec2, b: Vec2, fill: &str, opacity: f32) {
    let (min, max) = (a.min(b), a.max(b));
    let _ = writeln!(
        out,
        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{fill}" fill-opacity="{opacity}"/>"#,
        min.x,
        min.y,
        max.x - min.x,
        max.y - min.y
    );
}

fn text_element(out: &mut String, x: f32, baseline: f32, size: f32, color: Rgba, text: &str) {
    let escaped = text
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    let _ = writeln!(
        out,
        r#"<text x="{x:.2}" y="{baseline:.2}" font-family="Ubuntu, sans-serif" font-weight="300" font-size="{size:.2}" fill="{}" fill-opacity="{}" xml:space="preserve">{escaped}</text>"#,
        hex_of(color),
        alpha(color)
    );
}
