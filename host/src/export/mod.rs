//! Taking a character out of the tool: an individual simulated as the
//! window shows it, written as pictures (animated GIF or PNG, a still PNG,
//! SVG) or as skeletal animation (BVH, glTF) for animators.
//!
//! [`clip`] records the frames, [`raster`] and [`svg`] turn them into
//! pictures through the window's own marks ([`crate::view::marks`]),
//! [`animation`] encodes pictures, [`skeletal`] writes joints and poses.
//! The command line (`cet export`) and the window's Export... both call
//! [`export`].

pub mod animation;
pub mod clip;
pub mod font;
pub mod raster;
pub mod skeletal;
pub mod svg;

use std::{fmt, path::Path, str::FromStr};

use phenotype_api::{Capabilities, Gesture};

use crate::{
    genotype::write_atomically,
    plugin::Species,
    view::{Backdrop, Camera},
};
pub use clip::{Clip, Timing};

/// What an export writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// An endlessly looping animated GIF.
    Gif,
    /// An endlessly looping animated PNG (full colour).
    Apng,
    /// One picture: the moment the clip ends.
    Png,
    /// One picture as vector graphics: the moment the clip ends.
    Svg,
    /// Skeletal animation as BVH (species with a skeleton).
    Bvh,
    /// Skeletal animation as glTF 2.0: `.glb` binary, else `.gltf` with the
    /// buffer embedded (species with a skeleton).
    Gltf,
}

impl Format {
    /// Every format, in the order help lists them.
    pub const ALL: [Format; 6] = [
        Format::Gif,
        Format::Apng,
        Format::Png,
        Format::Svg,
        Format::Bvh,
        Format::Gltf,
    ];

    /// The format's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Format::Gif => "gif",
            Format::Apng => "apng",
            Format::Png => "png",
            Format::Svg => "svg",
            Format::Bvh => "bvh",
            Format::Gltf => "gltf",
        }
    }

    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Apng => "png",
            Format::Gltf => "glb",
            other => other.name(),
        }
    }

    /// Whether it needs the species' skeleton.
    pub fn is_skeletal(self) -> bool {
        matches!(self, Format::Bvh | Format::Gltf)
    }

    /// Whether it is one picture rather than a clip.
    pub fn is_still(self) -> bool {
        matches!(self, Format::Png | Format::Svg)
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Format {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Format::ALL
            .into_iter()
            .find(|f| f.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                let names: Vec<&str> = Format::ALL.iter().map(|f| f.name()).collect();
                format!(
                    "unknown format `{s}`; the formats are: {}",
                    names.join(", ")
                )
            })
    }
}

/// How to export.
#[derive(Debug, Clone)]
pub struct Options {
    /// What to write.
    pub format: Format,
    /// Seconds and frames per second of the clip (stills show the moment
    /// the clip ends).
    pub timing: Timing,
    /// Picture size in pixels (pictures only).
    pub size: (u32, u32),
    /// The camera of 3D pictures; the window's default when `None`.
    pub camera: Option<Camera>,
    /// The window's dark theme (else its light one).
    pub dark: bool,
}

/// Largest picture side, in pixels.
pub const MAX_SIDE: u32 = 4096;
/// Longest clip, in seconds.
pub const MAX_SECONDS: f32 = 600.0;
/// Highest frame rate.
pub const MAX_FPS: f32 = 120.0;

impl Options {
    /// Why these options cannot be exported for `species`, if they cannot.
    pub fn check(&self, species: &Species) -> Result<(), String> {
        let (w, h) = self.size;
        if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE {
            return Err(format!(
                "the size {w}x{h} is outside 1x1 to {MAX_SIDE}x{MAX_SIDE} pixels"
            ));
        }
        let t = self.timing;
        if !(t.seconds.is_finite() && t.seconds > 0.0 && t.seconds <= MAX_SECONDS) {
            return Err(format!(
                "{} seconds is outside (0, {MAX_SECONDS}]",
                t.seconds
            ));
        }
        if !(t.fps.is_finite() && t.fps >= 1.0 && t.fps <= MAX_FPS) {
            return Err(format!(
                "{} frames per second is outside 1 to {MAX_FPS}",
                t.fps
            ));
        }
        if self.format.is_skeletal() && !species.has(Capabilities::SKELETON) {
            return Err(format!(
                "species `{}` has no skeleton, so it cannot be exported as {}; \
                 pictures (gif, apng, png, svg) work for every species",
                species.id(),
                self.format
            ));
        }
        Ok(())
    }
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Frames recorded.
    pub frames: usize,
    /// Bytes written.
    pub bytes: usize,
}

/// Phases an export reports through its progress callback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Simulating and recording frame `n` of the total.
    Recording,
    /// Painting and encoding frame `n` of the total.
    Encoding,
}

/// Simulates individual `genes` (phenotype seed `seed`, as the window and
/// `cet evolve` build it) and writes it to `out` as `options` say, atomically
/// (a failed export leaves an existing file untouched). `progress` hears
/// `(phase, done, total)`.
pub fn export(
    species: &Species,
    genes: &[f32],
    seed: u64,
    gesture: Option<&Gesture>,
    options: &Options,
    out: &Path,
    mut progress: impl FnMut(Phase, usize, usize),
) -> Result<Summary, String> {
    options.check(species)?;
    let mut timing = options.timing;
    if options.format.is_still() {
        // A still is the clip's last moment: record up to and including it.
        timing.seconds += 1.0 / timing.fps;
    }
    let total = timing.frames();
    let clip = clip::record(
        species,
        genes,
        seed,
        gesture,
        timing,
        options.format.is_skeletal(),
        |n| progress(Phase::Recording, n, total),
    )
    .map_err(|f| format!("species `{}` faulted while recording: {f}", species.id()))?;
    let bytes = encode(&clip, species.id(), options, out, &mut progress)?;
    write_atomically(out, &bytes).map_err(|e| format!("{}: cannot write: {e}", out.display()))?;
    Ok(Summary {
        frames: if options.format.is_still() {
            1
        } else {
            clip.frames.len()
        },
        bytes: bytes.len(),
    })
}

/// The bytes of `clip` in the options' format.
fn encode(
    clip: &Clip,
    name: &str,
    options: &Options,
    out: &Path,
    progress: &mut impl FnMut(Phase, usize, usize),
) -> Result<Vec<u8>, String> {
    let camera = options
        .camera
        .unwrap_or_else(|| Camera::for_view(&clip.view));
    let backdrop = Backdrop::for_theme(options.dark);
    let (w, h) = options.size;
    let last = clip.frames.last().ok_or("the clip has no frames")?;
    // A plane picture that draws past its space is shown whole, as the
    // window shows it; the paper still marks the declared space.
    let shown = clip.shown_view();
    let paper = clip.view.bounds;
    match options.format {
        Format::Svg => {
            progress(Phase::Encoding, 1, 1);
            Ok(svg::frame(
                &shown,
                paper,
                &last.list,
                last.target,
                &camera,
                options.size,
                backdrop,
            )
            .into_bytes())
        }
        Format::Png | Format::Gif | Format::Apng => {
            let mut painter = raster::Painter::new(shown, paper, w, h, camera, backdrop)
                .ok_or_else(|| format!("cannot make a {w}x{h} picture"))?;
            let frames: Vec<_> = if options.format.is_still() {
                vec![last]
            } else {
                clip.frames.iter().collect()
            };
            let mut pictures = Vec::with_capacity(frames.len());
            for (k, f) in frames.iter().enumerate() {
                pictures.push(painter.paint(&f.list, f.target));
                progress(Phase::Encoding, k + 1, frames.len());
            }
            let (mut times, end) = clip.times();
            if options.format.is_still() {
                times.drain(..times.len().saturating_sub(1));
            }
            let mut bytes = Vec::new();
            match options.format {
                Format::Gif => animation::write_gif(&mut bytes, &pictures, &times, end)?,
                _ => animation::write_png(&mut bytes, &pictures, &times, end)?,
            }
            Ok(bytes)
        }
        Format::Bvh => {
            progress(Phase::Encoding, 1, 1);
            Ok(skeletal::bvh(clip)?.into_bytes())
        }
        Format::Gltf => {
            progress(Phase::Encoding, 1, 1);
            let (doc, buffer) = skeletal::gltf(clip, name)?;
            let binary = !out
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("gltf"));
            if binary {
                skeletal::glb(&doc, &buffer)
            } else {
                skeletal::gltf_embedded(doc, &buffer)
            }
        }
    }
}
