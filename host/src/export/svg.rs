//! One frame as SVG: the SVG backend of the painting pipeline
//! ([`crate::view::canvas`]), the picture the window paints as vector
//! elements (text as `<text>` in the window's font family, so it stays
//! editable).

use std::fmt::Write as _;

use glam::{Vec2, Vec3};
use phenotype_api::{Bounds, DrawList, Rgba, View};

use super::font::Font;
use crate::view::{
    canvas::{self, Canvas, Picture},
    Backdrop, Camera, Projection, Viewport,
};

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
    let mut canvas = SvgCanvas {
        out: String::new(),
        font: Font::window(),
    };
    let _ = writeln!(
        canvas.out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    let picture = Picture {
        kind: view.kind,
        paper,
        backdrop,
    };
    canvas::paint(&mut canvas, &picture, &projection, list, &mut Vec::new());
    canvas.out.push_str("</svg>\n");
    canvas.out
}

/// The SVG backend of the painting pipeline: each mark an element.
struct SvgCanvas {
    out: String,
    font: Option<Font>,
}

impl Canvas for SvgCanvas {
    fn stroke(&mut self, points: &[Vec2], width: f32, color: Rgba) {
        let _ = writeln!(
            self.out,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-opacity="{}" stroke-width="{width:.2}" stroke-linejoin="round"/>"#,
            point_list(points),
            hex_of(color),
            alpha(color)
        );
    }

    fn fill(&mut self, points: &[Vec2], color: Rgba) {
        let _ = writeln!(
            self.out,
            r#"<polygon points="{}" fill="{}" fill-opacity="{}"/>"#,
            point_list(points),
            hex_of(color),
            alpha(color)
        );
    }

    fn rect(&mut self, a: Vec2, b: Vec2, color: Rgba) {
        rect(&mut self.out, a, b, &hex_of(color), alpha(color));
    }

    fn circle(&mut self, center: Vec2, radius: f32, width: f32, color: Rgba) {
        let _ = writeln!(
            self.out,
            r#"<circle cx="{:.2}" cy="{:.2}" r="{radius:.2}" fill="none" stroke="{}" stroke-opacity="{}" stroke-width="{width:.2}"/>"#,
            center.x,
            center.y,
            hex_of(color),
            alpha(color)
        );
    }

    fn disc(&mut self, center: Vec2, radius: f32, color: Rgba) {
        let _ = writeln!(
            self.out,
            r#"<circle cx="{:.2}" cy="{:.2}" r="{radius:.2}" fill="{}" fill-opacity="{}"/>"#,
            center.x,
            center.y,
            hex_of(color),
            alpha(color)
        );
    }

    fn text(&mut self, top_left: Vec2, size: f32, color: Rgba, text: &str) {
        let ascent = self.font.as_ref().map_or(size * 0.93, |f| f.ascent(size));
        text_element(
            &mut self.out,
            top_left.x,
            top_left.y + ascent,
            size,
            color,
            text,
        );
    }

    fn text_width(&mut self, text: &str, size: f32) -> f32 {
        // Without the font's metrics a viewer's would differ anyway: guess
        // half an em per character.
        self.font
            .as_ref()
            .map_or(0.5 * size * text.chars().count() as f32, |f| {
                f.layout(text, size).1
            })
    }

    fn line_height(&mut self, size: f32) -> f32 {
        self.font
            .as_ref()
            .map_or(1.2 * size, |f| f.line_height(size))
    }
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
