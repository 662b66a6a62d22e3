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

/// Each frame's GIF delay in hundredths of a second, for frames shown at
/// `times` (seconds) in a clip that ends at `end`. GIF delays are whole
/// hundredths, so they are spread: each frame lasts from its time to the
/// next, both rounded to a hundredth (30 fps alternates 3 and 4), and the
/// delays add up to the clip's length within one hundredth.
pub fn gif_delays(times: &[f64], end: f64) -> Vec<u16> {
    let cs = |t: f64| (t * 100.0).round() as i64;
    (0..times.len())
        .map(|k| {
            let until = times.get(k + 1).copied().unwrap_or(end);
            (cs(until) - cs(times[k])).clamp(1, i64::from(u16::MAX)) as u16
        })
        .collect()
}

/// Writes `frames` (at least one, all one size), shown at `times` in a
/// clip that ends at `end` (see [`gif_delays`]), as an endlessly looping
/// GIF.
pub fn write_gif(
    out: impl Write,
    frames: &[Pixmap],
    times: &[f64],
    end: f64,
) -> Result<(), String> {
    let Some(first) = frames.first() else {
        return Err("no frames to write".into());
    };
    let (w, h) = (dimension(first.width())?, dimension(first.height())?);
    let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(|e| e.to_string())?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| e.to_string())?;
    let delays = gif_delays(times, end);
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
        frame.delay = delays.get(k).copied().unwrap_or(1);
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

/// Writes `frames`, shown at `times` in a clip that ends at `end`, as an
/// endlessly looping animated PNG (each frame's delay the exact fraction
/// of a second to the next), or as a still PNG when there is one frame.
pub fn write_png(
    out: impl Write,
    frames: &[Pixmap],
    times: &[f64],
    end: f64,
) -> Result<(), String> {
    let Some(first) = frames.first() else {
        return Err("no frames to write".into());
    };
    let mut encoder = png::Encoder::new(out, first.width(), first.height());
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let animated = frames.len() > 1;
    if animated {
        let count = u32::try_from(frames.len()).map_err(|e| e.to_string())?;
        encoder.set_animated(count, 0).map_err(|e| e.to_string())?;
    }
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    for (k, pixmap) in frames.iter().enumerate() {
        if animated {
            let from = times.get(k).copied().unwrap_or(end);
            let until = times.get(k + 1).copied().unwrap_or(end);
            let (num, den) = fraction(until - from);
            writer
                .set_frame_delay(num, den)
                .map_err(|e| e.to_string())?;
        }
        writer
            .write_image_data(&rgba(pixmap))
            .map_err(|e| e.to_string())?;
    }
    writer.finish().map_err(|e| e.to_string())
}

/// `seconds` as an APNG delay fraction (numerator, denominator, each at
/// most 65535): exact for 1/fps at whole rates and for whole numbers of
/// fixed steps, else the closest such fraction (a continued fraction's
/// last convergent that fits).
pub fn fraction(seconds: f64) -> (u16, u16) {
    let max = f64::from(u16::MAX);
    if !(seconds.is_finite() && seconds > 0.0) {
        return (0, 1);
    }
    // Convergents h/k of the continued fraction of `seconds`.
    let (mut h0, mut h1, mut k0, mut k1) = (0.0, 1.0, 1.0, 0.0);
    let mut best = ((seconds * 1000.0).round().clamp(1.0, max), 1000.0);
    let mut v = seconds;
    for _ in 0..32 {
        let a = v.floor();
        let (h2, k2) = (a * h1 + h0, a * k1 + k0);
        if h2 > max || k2 > max {
            break;
        }
        if h2 >= 1.0 {
            best = (h2, k2);
        }
        // Within what the times' own rounding can tell apart.
        let rest = v - a;
        if (seconds - h2 / k2).abs() <= 1e-9 * seconds || rest < 1e-9 {
            break;
        }
        v = 1.0 / rest;
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
    }
    (best.0 as u16, best.1 as u16)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gif_delays_add_up_to_the_sample_times_within_a_hundredth() {
        for fps in [24.0f64, 25.0, 30.0, 7.0] {
            let n = (3.0 * fps) as usize;
            let times: Vec<f64> = (0..n).map(|k| k as f64 / fps).collect();
            let delays = gif_delays(&times, n as f64 / fps);
            let mut shown = 0u32;
            for (k, d) in delays.iter().enumerate() {
                assert!(
                    (f64::from(shown) / 100.0 - times[k]).abs() <= 0.01,
                    "{fps} fps, frame {k}"
                );
                shown += u32::from(*d);
            }
            assert!((f64::from(shown) / 100.0 - 3.0).abs() <= 0.01);
        }
        assert_eq!(gif_delays(&[0.0, 0.1], 0.2), [10, 10]);
    }

    #[test]
    fn apng_delays_are_exact_fractions() {
        assert_eq!(fraction(1.0 / 25.0), (1, 25));
        assert_eq!(fraction(1.0 / 24.0), (1, 24));
        assert_eq!(fraction(1.0 / 12.5), (2, 25));
        assert_eq!(fraction(3.0 / 60.0), (1, 20));
        assert_eq!(fraction(1001.0 / 24000.0), (1001, 24000));
        // f32 times, as clips keep them, still find the fraction.
        assert_eq!(
            fraction(f64::from(2.0f32 / 30.0) - f64::from(1.0f32 / 30.0)),
            (1, 30)
        );
    }
}
