//! Pictures into files: an animated GIF (the `gif` crate, a palette per
//! frame), an animated PNG (the `png` crate's APNG support, full colour) or
//! a still PNG.

use std::io::Write;

use tiny_skia::Pixmap;

/// Straight (not premultiplied) RGBA bytes of a pixmap.
fn rgba(pixmap: &Pixmap) -> Vec<u8> {
    let mut out = Vec::with_capacity(pixmap.data().len());
    for p in pixmap.pixels() {
        let c = p.demultiply();
        out.extend_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
    }
    out
}

/// A GIF delay in hundredths of a second for frame `k` at `fps`, spread so
/// that the clip's length stays right when `100 / fps` is not whole (30 fps
/// alternates 3 and 4).
pub fn gif_delay(k: usize, fps: f32) -> u16 {
    let at = |k: usize| (k as f64 * 100.0 / f64::from(fps)).round() as i64;
    (at(k + 1) - at(k)).clamp(1, i64::from(u16::MAX)) as u16
}

/// Writes `frames` (at least one, all one size) at `fps` as an endlessly
/// looping GIF.
pub fn write_gif(out: impl Write, frames: &[Pixmap], fps: f32) -> Result<(), String> {
    let Some(first) = frames.first() else {
        return Err("no frames to write".into());
    };
    let (w, h) = (dimension(first.width())?, dimension(first.height())?);
    let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(|e| e.to_string())?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| e.to_string())?;
    let mut previous: Option<Vec<u8>> = None;
    for (k, pixmap) in frames.iter().enumerate() {
        let bytes = rgba(pixmap);
        // After the first frame only the rectangle that changed is stored,
        // over the frame before it: a still background costs nothing.
        let (x, y, cw, ch) = match &previous {
            Some(prev) => changed(prev, &bytes, w, h),
            None => (0, 0, w, h),
        };
        let mut part = crop(&bytes, w, x, y, cw, ch);
        // Speed 10: NeuQuant's usual balance of palette quality and time.
        let mut frame = gif::Frame::from_rgba_speed(cw, ch, &mut part, 10);
        frame.left = x;
        frame.top = y;
        frame.dispose = gif::DisposalMethod::Keep;
        frame.delay = gif_delay(k, fps);
        encoder.write_frame(&frame).map_err(|e| e.to_string())?;
        previous = Some(bytes);
    }
    Ok(())
}

/// The smallest rectangle `(x, y, width, height)` holding every pixel that
/// differs between two `w` x `h` RGBA pictures (one pixel when none does).
fn changed(a: &[u8], b: &[u8], w: u16, h: u16) -> (u16, u16, u16, u16) {
    let (w, h) = (usize::from(w), usize::from(h));
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for y in 0..h {
        let row = y * w * 4..(y + 1) * w * 4;
        let (ra, rb) = (&a[row.clone()], &b[row]);
        if ra == rb {
            continue;
        }
        let first = (0..w).find(|&x| ra[x * 4..x * 4 + 4] != rb[x * 4..x * 4 + 4]);
        let last = (0..w)
            .rev()
            .find(|&x| ra[x * 4..x * 4 + 4] != rb[x * 4..x * 4 + 4]);
        if let (Some(f), Some(l)) = (first, last) {
            x0 = x0.min(f);
            x1 = x1.max(l + 1);
            y0 = y0.min(y);
            y1 = y + 1;
        }
    }
    if x0 >= x1 {
        return (0, 0, 1, 1);
    }
    // Within u16: the picture's own sides are.
    let n = |v: usize| v as u16;
    (n(x0), n(y0), n(x1 - x0), n(y1 - y0))
}

/// The `cw` x `ch` rectangle at `(x, y)` of a `w`-wide RGBA picture.
fn crop(bytes: &[u8], w: u16, x: u16, y: u16, cw: u16, ch: u16) -> Vec<u8> {
    let (w, x, y, cw, ch) = (
        usize::from(w),
        usize::from(x),
        usize::from(y),
        usize::from(cw),
        usize::from(ch),
    );
    let mut out = Vec::with_capacity(cw * ch * 4);
    for row in y..y + ch {
        let start = (row * w + x) * 4;
        out.extend_from_slice(&bytes[start..start + cw * 4]);
    }
    out
}

fn dimension(v: u32) -> Result<u16, String> {
    u16::try_from(v).map_err(|_| format!("{v} pixels is too large for a GIF (at most 65535)"))
}

/// Writes `frames` at `fps` as an endlessly looping animated PNG, or as a
/// still PNG when there is one frame.
pub fn write_png(out: impl Write, frames: &[Pixmap], fps: f32) -> Result<(), String> {
    let Some(first) = frames.first() else {
        return Err("no frames to write".into());
    };
    let mut encoder = png::Encoder::new(out, first.width(), first.height());
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    if frames.len() > 1 {
        let count = u32::try_from(frames.len()).map_err(|e| e.to_string())?;
        encoder.set_animated(count, 0).map_err(|e| e.to_string())?;
        // Delays as a fraction of a second: 1 / fps, exact for whole rates.
        let (num, den) = frame_delay(fps);
        encoder
            .set_frame_delay(num, den)
            .map_err(|e| e.to_string())?;
    }
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    for pixmap in frames {
        writer
            .write_image_data(&rgba(pixmap))
            .map_err(|e| e.to_string())?;
    }
    writer.finish().map_err(|e| e.to_string())
}

/// `1 / fps` as an APNG delay fraction (numerator, denominator).
fn frame_delay(fps: f32) -> (u16, u16) {
    let whole = fps.round();
    if (fps - whole).abs() < 1e-3 && (1.0..=f32::from(u16::MAX)).contains(&whole) {
        (1, whole as u16)
    } else {
        // A rate like 12.5: thousandths of a second.
        (((1000.0 / fps).round() as u16).max(1), 1000)
    }
}
