//! The one painting pipeline: a picture (its backdrop, then every mark of
//! its draw list, then a text view's paragraphs laid out and wrapped)
//! painted through a small [`Canvas`]. The window (egui), the raster
//! exports (tiny-skia) and SVG each implement the canvas and nothing else,
//! so what is drawn where is decided here once and every backend shows the
//! same picture.
//!
//! Paragraphs are wrapped here too, by [`wrap`], with the backend's own
//! measure of its font (the window's and the exports' font is the same,
//! Ubuntu Light from egui's defaults), so a text species breaks its lines
//! at the same words in the window and in an export.

use glam::Vec2;
use phenotype_api::{Bounds, DrawList, Rgba, ViewKind};

use super::{
    for_each_mark,
    marks::{PARAGRAPH_GAP, PARAGRAPH_MARGIN, PARAGRAPH_TOP},
    Backdrop, Mark, Projection,
};

/// Where a picture is painted: the few primitives every backend draws, in
/// pixels (y down). Implemented by the window's egui painter, the raster
/// exports' pixmap and the SVG writer.
pub trait Canvas {
    /// An open polyline of at least two points.
    fn stroke(&mut self, points: &[Vec2], width: f32, color: Rgba);
    /// A filled polygon of at least three points.
    fn fill(&mut self, points: &[Vec2], color: Rgba);
    /// A filled axis-aligned rectangle between two corners.
    fn rect(&mut self, a: Vec2, b: Vec2, color: Rgba);
    /// A circle outline.
    fn circle(&mut self, center: Vec2, radius: f32, width: f32, color: Rgba);
    /// A filled disc.
    fn disc(&mut self, center: Vec2, radius: f32, color: Rgba);
    /// One line of text at `size` pixels, its top-left corner at `top_left`.
    fn text(&mut self, top_left: Vec2, size: f32, color: Rgba, text: &str);
    /// How wide `text` is at `size` pixels, for wrapping paragraphs.
    fn text_width(&mut self, text: &str, size: f32) -> f32;
    /// The distance from one wrapped line to the next at `size` pixels.
    fn line_height(&mut self, size: f32) -> f32;

    /// `text` broken into lines no wider than `width` at `size` pixels
    /// ([`wrap`] measured by [`Self::text_width`]). A backend that paints
    /// the same paragraphs every frame may keep the lines between frames.
    fn wrap<'t>(&mut self, text: &'t str, size: f32, width: f32) -> Vec<&'t str> {
        wrap(text, width, |t| self.text_width(t, size))
    }

    /// Paints a paragraph's `lines`, the first with its top-left corner at
    /// `top_left` and each `line_height` below the one before. A backend
    /// may lay them out as one piece of text.
    fn lines(&mut self, top_left: Vec2, size: f32, color: Rgba, lines: &[&str], line_height: f32) {
        let mut at = top_left;
        for line in lines {
            self.text(at, size, color, line);
            at.y += line_height;
        }
    }
}

/// What a picture is painted over: its view kind, the declared picture
/// space of a plane view (painted as paper, so letterboxing reads as
/// margin), and the theme's colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Picture {
    /// The view's kind.
    pub kind: ViewKind,
    /// A plane view's declared picture space (ignored for other kinds).
    pub paper: Bounds,
    /// The colours behind the marks.
    pub backdrop: Backdrop,
}

/// How far a text view's paper is inset from the picture's edge, in pixels.
pub const TEXT_PAPER_INSET: f32 = 3.0;

fn opaque([r, g, b]: [u8; 3]) -> Rgba {
    Rgba::rgb(r, g, b)
}

/// Paints `list` as `picture` through `projection` onto `canvas`: the
/// backdrop over the projection's viewport, then each mark in order, then
/// (text views) each paragraph wrapped to the viewport, as many as fit.
/// `scratch` holds projected points between calls.
pub fn paint(
    canvas: &mut impl Canvas,
    picture: &Picture,
    projection: &Projection,
    list: &DrawList,
    scratch: &mut Vec<Vec2>,
) {
    let vp = projection.viewport();
    canvas.rect(vp.min, vp.max, opaque(picture.backdrop.background));
    match picture.kind {
        ViewKind::PLANE => {
            let b = picture.paper;
            let a = projection.plane(b.min_x, b.min_y);
            let c = projection.plane(b.max_x, b.max_y);
            canvas.rect(a, c, opaque(picture.backdrop.paper));
        }
        // Text reads best as ink on paper, whatever the theme.
        ViewKind::TEXT => {
            let inset = Vec2::splat(TEXT_PAPER_INSET);
            canvas.rect(vp.min + inset, vp.max - inset, opaque(Backdrop::TEXT_PAPER));
        }
        _ => {}
    }
    let left = vp.min.x + PARAGRAPH_MARGIN;
    let width = vp.width() - 2.0 * PARAGRAPH_MARGIN;
    let bottom = vp.max.y - PARAGRAPH_MARGIN;
    let mut y = vp.min.y + PARAGRAPH_MARGIN + PARAGRAPH_TOP;
    for_each_mark(projection, list, scratch, |mark| match mark {
        Mark::Stroke {
            points,
            width,
            color,
        } => canvas.stroke(points, width, color),
        Mark::Fill { points, color } => canvas.fill(points, color),
        Mark::Rect { a, b, color } => canvas.rect(a, b, color),
        Mark::Circle {
            center,
            radius,
            width,
            color,
        } => canvas.circle(center, radius, width, color),
        Mark::Disc {
            center,
            radius,
            color,
        } => canvas.disc(center, radius, color),
        Mark::Text {
            anchor,
            size,
            color,
            text,
        } => canvas.text(anchor, size, color, text),
        Mark::Paragraph { size, color, text } => {
            if y > bottom {
                return;
            }
            let line_height = canvas.line_height(size);
            let lines = canvas.wrap(text, size, width);
            // As many lines as start above the bottom.
            let top = y;
            let mut fit = 0;
            while fit < lines.len() && y <= bottom {
                fit += 1;
                y += line_height;
            }
            canvas.lines(
                Vec2::new(left, top),
                size,
                color,
                &lines[..fit],
                line_height,
            );
            y += size * PARAGRAPH_GAP;
        }
    });
}

/// `text` broken into lines no wider than `width` (as `measure` measures a
/// piece of text), at spaces, each `\n` a break of its own. A word wider
/// than the line stays whole on a line of its own. A line's width is the
/// sum of its words' and spaces' widths, so each word is measured once
/// (the window measures every frame).
pub fn wrap(text: &str, width: f32, mut measure: impl FnMut(&str) -> f32) -> Vec<&str> {
    let space = measure(" ");
    let mut lines = Vec::new();
    for paragraph in text.split('\n') {
        // The line so far, as the byte range of `paragraph` it spans: lines
        // are slices of the text, so wrapping allocates no strings.
        let (mut start, mut end, mut used) = (0, 0, 0.0);
        let mut offset = 0;
        for word in paragraph.split(' ') {
            let at = offset;
            offset += word.len() + 1;
            let w = measure(word);
            if at == start {
                end = at + word.len();
                used = w;
            } else if used + space + w <= width {
                end = at + word.len();
                used += space + w;
            } else {
                lines.push(&paragraph[start..end]);
                (start, end, used) = (at, at + word.len(), w);
            }
        }
        lines.push(&paragraph[start..end]);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::{Camera, Viewport};
    use phenotype_api::View;

    /// Records what is painted; text is 10 pixels per character.
    #[derive(Default)]
    struct Recorder {
        calls: Vec<String>,
    }

    impl Canvas for Recorder {
        fn stroke(&mut self, points: &[Vec2], width: f32, _: Rgba) {
            self.calls.push(format!("stroke {} {width}", points.len()));
        }
        fn fill(&mut self, points: &[Vec2], _: Rgba) {
            self.calls.push(format!("fill {}", points.len()));
        }
        fn rect(&mut self, a: Vec2, b: Vec2, c: Rgba) {
            self.calls
                .push(format!("rect {a} {b} {} {} {}", c.r, c.g, c.b));
        }
        fn circle(&mut self, _: Vec2, radius: f32, _: f32, _: Rgba) {
            self.calls.push(format!("circle {radius}"));
        }
        fn disc(&mut self, _: Vec2, radius: f32, _: Rgba) {
            self.calls.push(format!("disc {radius}"));
        }
        fn text(&mut self, top_left: Vec2, _: f32, _: Rgba, text: &str) {
            self.calls
                .push(format!("text {} {} {text}", top_left.x, top_left.y));
        }
        fn text_width(&mut self, text: &str, _: f32) -> f32 {
            10.0 * text.chars().count() as f32
        }
        fn line_height(&mut self, size: f32) -> f32 {
            size * 1.5
        }
    }

    fn projection(view: &View, w: f32, h: f32) -> Projection {
        Projection::new(
            view,
            Viewport::sized(w, h),
            &Camera::for_view(view),
            glam::Vec3::ZERO,
        )
    }

    #[test]
    fn lines_break_at_spaces_within_the_width_and_a_long_word_stands_alone() {
        let measure = |t: &str| 10.0 * t.chars().count() as f32;
        assert_eq!(
            wrap("the cat sat on the mat", 70.0, measure),
            ["the cat", "sat on", "the mat"]
        );
        assert_eq!(wrap("a\nb c", 1000.0, measure), ["a", "b c"]);
        assert_eq!(
            wrap("extraordinary x", 50.0, measure),
            ["extraordinary", "x"]
        );
    }

    #[test]
    fn a_plane_picture_is_background_then_paper_then_its_marks() {
        let view = View::plane(Bounds {
            min_x: -1.0,
            min_y: -1.0,
            max_x: 1.0,
            max_y: 1.0,
        });
        let mut list = DrawList::new();
        list.line([0.0, 0.0], [0.5, 0.5], Rgba::BLACK, 0.01);
        list.disc([0.0, 0.0], 0.5, Rgba::BLACK);
        let picture = Picture {
            kind: view.kind,
            paper: view.bounds,
            backdrop: Backdrop::for_theme(true),
        };
        let mut canvas = Recorder::default();
        paint(
            &mut canvas,
            &picture,
            &projection(&view, 200.0, 100.0),
            &list,
            &mut Vec::new(),
        );
        let calls = canvas.calls;
        assert_eq!(calls.len(), 4, "{calls:?}");
        assert!(
            calls[0].starts_with("rect [0, 0] [200, 100] 24 24 24"),
            "{calls:?}"
        );
        // The square paper, letterboxed in the middle.
        assert!(
            calls[1].starts_with("rect [50, 100] [150, 0] 32 32 32"),
            "{calls:?}"
        );
        assert!(calls[2].starts_with("stroke 2"), "{calls:?}");
        assert_eq!(calls[3], "disc 25");
    }

    #[test]
    fn paragraphs_flow_down_the_paper_wrapped_and_stop_at_its_foot() {
        let view = View::text(Bounds {
            min_x: 0.0,
            min_y: 0.0,
            max_x: 1.0,
            max_y: 1.0,
        });
        let mut list = DrawList::new();
        list.text_at([0.0, 0.0], 14.0, Rgba::BLACK, "one two three four");
        list.text_at([0.0, 0.0], 14.0, Rgba::BLACK, "five");
        let picture = Picture {
            kind: view.kind,
            paper: view.bounds,
            backdrop: Backdrop::for_theme(false),
        };
        let mut canvas = Recorder::default();
        // 120 pixels wide: 104 for text, 10 characters a line.
        paint(
            &mut canvas,
            &picture,
            &projection(&view, 120.0, 300.0),
            &list,
            &mut Vec::new(),
        );
        let texts: Vec<&String> = canvas
            .calls
            .iter()
            .filter(|c| c.starts_with("text"))
            .collect();
        assert!(
            canvas.calls[1].contains("246 243 234"),
            "text paper: {:?}",
            canvas.calls
        );
        let top = PARAGRAPH_MARGIN + PARAGRAPH_TOP;
        let size = texts.len();
        assert_eq!(size, 3, "{texts:?}");
        assert!(texts[0].ends_with("one two") && texts[0].contains(&format!(" {top} ")));
        assert!(texts[1].ends_with("three four"));
        assert!(texts[2].ends_with("five"));
        // Too short for the second paragraph: it is left out.
        let mut canvas = Recorder::default();
        paint(
            &mut canvas,
            &picture,
            &projection(&view, 120.0, 70.0),
            &list,
            &mut Vec::new(),
        );
        assert!(
            !canvas.calls.iter().any(|c| c.ends_with("five")),
            "{:?}",
            canvas.calls
        );
    }
}
