//! Text for exported pictures: the window's own font (egui's default,
//! Ubuntu Light), laid out and wrapped the simple way (no shaping: the
//! species draw short labels and plain sentences), its glyph outlines handed
//! to the rasteriser.

use skrifa::{
    instance::{LocationRef, Size},
    outline::{DrawSettings, OutlinePen},
    FontRef, GlyphId, MetadataProvider,
};

/// The window's proportional font.
pub struct Font {
    font: FontRef<'static>,
}

/// One placed glyph of a line: its id and its left edge, in pixels from the
/// line's start.
#[derive(Debug, Clone, Copy)]
pub struct Placed {
    /// The glyph.
    pub glyph: GlyphId,
    /// Left edge in pixels.
    pub x: f32,
}

impl Font {
    /// The window's font, or `None` if it cannot be read (it is compiled
    /// in, so only a broken build gets there).
    pub fn window() -> Option<Self> {
        FontRef::new(epaint_default_fonts::UBUNTU_LIGHT)
            .ok()
            .map(|font| Self { font })
    }

    /// The distance from a line's top to its baseline at `size` pixels.
    pub fn ascent(&self, size: f32) -> f32 {
        self.font
            .metrics(Size::new(size), LocationRef::default())
            .ascent
    }

    /// The height of a line at `size` pixels (ascent, descent and gap).
    pub fn line_height(&self, size: f32) -> f32 {
        let m = self.font.metrics(Size::new(size), LocationRef::default());
        m.ascent - m.descent + m.leading
    }

    /// The glyphs of `text` on one line at `size` pixels, and its width.
    pub fn layout(&self, text: &str, size: f32) -> (Vec<Placed>, f32) {
        let charmap = self.font.charmap();
        let metrics = self
            .font
            .glyph_metrics(Size::new(size), LocationRef::default());
        let mut x = 0.0;
        let mut placed = Vec::with_capacity(text.len());
        for ch in text.chars() {
            let glyph = charmap.map(ch).unwrap_or(GlyphId::NOTDEF);
            placed.push(Placed { glyph, x });
            x += metrics.advance_width(glyph).unwrap_or(size * 0.5);
        }
        (placed, x)
    }

    /// Traces `glyph` at `size` pixels with its origin at `(x, baseline)`
    /// (pixels, y down) into `pen`.
    pub fn outline(&self, glyph: GlyphId, size: f32, x: f32, baseline: f32, pen: &mut impl Pen) {
        let Some(outline) = self.font.outline_glyphs().get(glyph) else {
            return;
        };
        let mut flip = Flipped { pen, x, baseline };
        // A glyph that cannot be drawn is left out, as a missing glyph.
        let _ = outline.draw(
            DrawSettings::unhinted(Size::new(size), LocationRef::default()),
            &mut flip,
        );
    }
}

/// Receives glyph outlines in pixels, y down.
pub trait Pen {
    /// Starts a contour.
    fn move_to(&mut self, x: f32, y: f32);
    /// A straight segment.
    fn line_to(&mut self, x: f32, y: f32);
    /// A quadratic curve.
    fn quad_to(&mut self, cx: f32, cy: f32, x: f32, y: f32);
    /// A cubic curve.
    fn cubic_to(&mut self, c1x: f32, c1y: f32, c2x: f32, c2y: f32, x: f32, y: f32);
    /// Closes the contour.
    fn close(&mut self);
}

/// Font units are y up from the baseline; pictures are y down.
struct Flipped<'p, P: Pen> {
    pen: &'p mut P,
    x: f32,
    baseline: f32,
}

impl<P: Pen> OutlinePen for Flipped<'_, P> {
    fn move_to(&mut self, x: f32, y: f32) {
        self.pen.move_to(self.x + x, self.baseline - y);
    }
    fn line_to(&mut self, x: f32, y: f32) {
        self.pen.line_to(self.x + x, self.baseline - y);
    }
    fn quad_to(&mut self, cx0: f32, cy0: f32, x: f32, y: f32) {
        self.pen.quad_to(
            self.x + cx0,
            self.baseline - cy0,
            self.x + x,
            self.baseline - y,
        );
    }
    fn curve_to(&mut self, cx0: f32, cy0: f32, cx1: f32, cy1: f32, x: f32, y: f32) {
        self.pen.cubic_to(
            self.x + cx0,
            self.baseline - cy0,
            self.x + cx1,
            self.baseline - cy1,
            self.x + x,
            self.baseline - y,
        );
    }
    fn close(&mut self) {
        self.pen.close();
    }
}
