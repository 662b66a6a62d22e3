//! The window's backend of the painting pipeline (`view::canvas`):
//! a picture painted with egui, through a [`crate::view::Projection`] (the
//! mapping exported pictures use too), text measured and laid out by egui.
//!
//! A window's shapes are collected and handed to egui at once (each
//! `Painter::add` takes the context's lock), and a polyline is one path with
//! the points closer than [`MIN_STEP`] pixels to the last one dropped: a
//! curve of a thousand samples in a window a hundred pixels wide is
//! otherwise a thousand shapes, most of them shorter than a pixel.

use std::sync::Arc;

use eframe::egui::{self, Color32, FontId, Painter, Pos2, Rect, Shape, Stroke};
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

    fn wrap<'t>(&mut self, text: &'t str, size: f32, width: f32) -> Vec<&'t str> {
        // The window wraps the same paragraphs every frame: their lines are
        // kept (as byte ranges) in the context's memory between frames.
        let key = WrapKey::new(text, size, width);
        let id = egui::Id::unique(WRAP_CACHE);
        let ctx = self.painter.ctx().clone();
        let kept = ctx.data_mut(|d| {
            d.get_temp_mut_or_default::<WrapCache>(id)
                .lines
                .get(&key)
                .cloned()
        });
        let ranges = match kept {
            Some(r) => r,
            None => {
                let lines = canvas::wrap(text, width, |t| self.text_width(t, size));
                let ranges: Arc<[(usize, usize)]> = lines
                    .iter()
                    .map(|l| {
                        let start = l.as_ptr() as usize - text.as_ptr() as usize;
                        (start, start + l.len())
                    })
                    .collect();
                ctx.data_mut(|d| {
                    let cache = d.get_temp_mut_or_default::<WrapCache>(id);
                    // Evolving text churns the keys: start again rather than grow.
                    if cache.lines.len() >= WRAP_CACHE_ENTRIES {
                        cache.lines.clear();
                    }
                    cache.lines.insert(key, ranges.clone());
                });
                ranges
            }
        };
        ranges.iter().filter_map(|&(a, b)| text.get(a..b)).collect()
    }

    fn lines(&mut self, top_left: Vec2, size: f32, c: Rgba, lines: &[&str], _: f32) {
        // One galley per paragraph (its rows are the font's row height, the
        // line height), which egui keeps from frame to frame.
        if lines.is_empty() {
            return;
        }
        self.text(top_left, size, c, &lines.join("\n"));
    }
}

/// Where the window keeps wrapped paragraphs in the context's memory.
const WRAP_CACHE: &str = "cet-wrapped-paragraphs";

/// Most paragraphs kept wrapped (a full grid of text windows holds a few
/// hundred).
const WRAP_CACHE_ENTRIES: usize = 4096;

/// A paragraph as wrapped: its text (by hash and length), size and width.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct WrapKey {
    hash: u64,
    len: usize,
    size: u32,
    width: u32,
}

impl WrapKey {
    fn new(text: &str, size: f32, width: f32) -> Self {
        use std::hash::{BuildHasher, BuildHasherDefault};
        let hash = BuildHasherDefault::<std::collections::hash_map::DefaultHasher>::default()
            .hash_one(text);
        Self {
            hash,
            len: text.len(),
            size: size.to_bits(),
            width: width.to_bits(),
        }
    }
}

/// Wrapped paragraphs: each one's lines as byte ranges of its text.
#[derive(Clone, Default)]
struct WrapCache {
    lines: std::collections::HashMap<WrapKey, Arc<[(usize, usize)]>>,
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
