//! # Sine biomorph
//!
//! Closed curves made of sine functions, the thesis' "biomorphs consisting
//! of curves defined by multiple sine functions". Each axis is three sines
//! (integer frequency, amplitude, phase) combined one of three ways:
//!
//! - **sum**: `s1 + a2·s2 + a3·s3`, normalised (harmonograph and Lissajous
//!   figures);
//! - **product**: `s1 · (1 - a2 + a2·s2) · (1 - a3 + a3·s3)`, an amplitude
//!   modulation (beaded, pinched loops);
//! - **nested**: `sin(n1·t + p1 + M·a2·sin(n2·t + p2 + M·a3·sin(n3·t + p3)))`,
//!   a phase modulation (curls and knots);
//!
//! and drawn either in a Cartesian frame (x and y are the two axes: closed
//! Lissajous-like curves) or a polar one (the first axis is the radius, the
//! second bends the angle: roses and spirals). Every frequency is a whole
//! number, so the curve always closes after one turn of its parameter.
//!
//! The first amplitude of each axis sets its extent (or, for the polar
//! angle, how much it bends); every value is kept in `[-1, 1]` by
//! construction, so the curve stays inside the picture for any genes. The
//! phases drift slowly, each at its own rate, so the curve morphs without
//! ever leaving its family. The seed is not needed: nothing is random, so
//! fitness does not depend on luck.
//!
//! Two fitness functions, both measured on the moving curve every quarter
//! second and averaged: `intricacy` (how much of the picture the curve's ink
//! passes through) and `symmetry` (how well it matches its own mirror image
//! or half-turn).

#![warn(missing_docs)]

use std::f32::consts::{PI, TAU};

use phenotype_api::{
    export_species, Bounds, Declared, Descriptor, DrawList, FitnessInfo, Gene, GeneInfo, Genes,
    Manifest, Phenotype, Rgba, Species, View,
};

/// The picture space (y up).
pub const BOUNDS: Bounds = Bounds::new(-1.0, -1.0, 1.0, 1.0);

/// Sines per axis.
pub const TERMS: usize = 3;

/// Highest frequency of any sine (whole turns per turn of the curve).
pub const MAX_FREQUENCY: i32 = 7;

/// Points along the curve: enough for the fastest nested curve to look smooth.
pub const SAMPLES: usize = 960;

/// Coloured stretches the curve is drawn in (for the hue spread).
pub const SEGMENTS: usize = 12;

/// Cells per side of the grid the fitness functions rasterise the curve on
/// (one `u64` bit per cell).
pub const GRID: usize = 64;

/// Seconds between two fitness measurements of the drifting curve.
pub const MEASURE_EVERY: f32 = 0.25;

/// The reported intricacy is the share of grid cells the curve passes
/// through times this: a circle filling the picture scores about 0.3, the
/// median random curve 0.3, one in twenty random curves over 0.9, a dense
/// knot about 2.
pub const INTRICACY_GAIN: f32 = 5.0;

/// The curve's largest extent, a fraction of the picture's half-width.
const MARGIN: f32 = 0.94;

/// Phase modulation index of the nested combination at full amplitude.
const MODULATION: f32 = 2.5;

/// How far the second axis bends the angle in the polar frame at most, radians.
const SWIRL: f32 = 1.2;

/// Smallest radius share in the polar frame, so roses keep a heart.
const POLAR_CORE: f32 = 0.15;

/// Each phase drifts at the drift gene times its own multiplier: unequal
/// and not proportional to the frequencies, so the shape really morphs
/// (equal drifts per frequency would only slide points along the curve).
const DRIFT: [[f32; TERMS]; 2] = [[1.0, -0.62, 0.37], [-0.81, 0.53, -0.29]];

/// Mirror axes the symmetry measure tries, evenly spaced over half a turn
/// (2 degrees apart, so a reflected point is never more than a cell from
/// where the best axis would put it).
const MIRROR_AXES: usize = 90;

/// The symmetry measure reflects every this many of the curve's samples.
const SYMMETRY_STRIDE: usize = 4;

/// Every gene, fitness term and behaviour descriptor of the species, by
/// name: each is declared once, in [`SLOTS`], and the manifest lists them
/// in that order, so a handle is its slot.
pub struct Slots {
    /// Sum, product or nested.
    pub combine: Gene<usize>,
    /// Cartesian or polar.
    pub frame: Gene<usize>,
    /// Each axis' sines (x or radius first), each sine's three genes.
    pub sines: [[SineGenes; TERMS]; 2],
    /// Phase drift speed.
    pub drift: Gene<f32>,
    /// Line hue.
    pub hue: Gene<f32>,
    /// Hue change along the curve.
    pub hue_spread: Gene<f32>,
    /// Line width.
    pub width: Gene<f32>,
    /// The intricacy reward.
    pub intricacy: phenotype_api::Term,
    /// The symmetry reward.
    pub symmetry: phenotype_api::Term,
    /// How long and thin the curve is.
    pub elongation: Descriptor,
    /// How much the curve turns along its length.
    pub curl: Descriptor,
    /// How much of the ink changes over time.
    pub morph: Descriptor,
}

/// The three genes of one sine.
pub struct SineGenes {
    /// Whole turns per turn of the curve.
    pub frequency: Gene<i32>,
    /// Amplitude, 0 to 1.
    pub amplitude: Gene<f32>,
    /// Phase, radians.
    pub phase: Gene<f32>,
}

/// Number of genes.
pub const GENES: usize = 24;

/// How an axis' three sines combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// Weighted sum.
    Sum,
    /// Amplitude modulation of the first by the others.
    Product,
    /// Phase modulation, each sine inside the one before.
    Nested,
}

/// How the two axes become a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// x and y.
    Cartesian,
    /// Radius and bent angle.
    Polar,
}

/// One sine: `amplitude · sin(frequency · t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// Whole turns per turn of the curve, 1 to [`MAX_FREQUENCY`].
    pub frequency: f32,
    /// 0 to 1 (the first term's sets the axis' extent).
    pub amplitude: f32,
    /// Radians at time 0.
    pub phase: f32,
}

/// The curve the genes describe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineParams {
    /// How each axis' sines combine.
    pub combine: Combine,
    /// Cartesian or polar.
    pub frame: Frame,
    /// The sines of the first axis (x or radius) and the second (y or angle).
    pub terms: [[Term; TERMS]; 2],
    /// Phase drift, radians per second (before each term's multiplier).
    pub drift: f32,
    /// Hue at the curve's start, in turns.
    pub hue: f32,
    /// Hue change from start to end, in turns.
    pub hue_spread: f32,
    /// Line width.
    pub width: f32,
}

impl SineParams {
    /// Reads a genome as a curve, each gene in the units [`Sine::manifest`]
    /// declares.
    pub fn from_genes(genes: &Genes<'_>) -> Self {
        let terms = std::array::from_fn(|axis| {
            std::array::from_fn(|k| {
                let sine = &SLOTS.sines[axis][k];
                Term {
                    frequency: genes.get(sine.frequency) as f32,
                    amplitude: genes.get(sine.amplitude),
                    phase: genes.get(sine.phase),
                }
            })
        });
        // `get` rather than indexing: a choice index comes from the genes.
        let combine = [Combine::Sum, Combine::Product, Combine::Nested]
            .get(genes.get(SLOTS.combine))
            .copied()
            .unwrap_or(Combine::Sum);
        let frame = [Frame::Cartesian, Frame::Polar]
            .get(genes.get(SLOTS.frame))
            .copied()
            .unwrap_or(Frame::Cartesian);
        Self {
            combine,
            frame,
            terms,
            drift: genes.get(SLOTS.drift),
            hue: genes.get(SLOTS.hue),
            hue_spread: genes.get(SLOTS.hue_spread),
            width: genes.get(SLOTS.width),
        }
    }

    /// One axis' value in `[-1, 1]` at curve parameter `t` and time `time`,
    /// its sines combined by `combine` (always `self.combine`: a parameter
    /// so that [`Self::samples`] can fix it outside its loop).
    #[inline(always)]
    fn axis(&self, combine: Combine, axis: usize, t: f32, time: f32) -> f32 {
        let [a, b, c] = self.terms[axis];
        let drift = self.drift * time;
        let arg = |term: Term, k: usize| term.frequency * t + term.phase + drift * DRIFT[axis][k];
        match combine {
            Combine::Sum => {
                let sum =
                    sin(arg(a, 0)) + b.amplitude * sin(arg(b, 1)) + c.amplitude * sin(arg(c, 2));
                sum / (1.0 + b.amplitude + c.amplitude)
            }
            Combine::Product => {
                let m = |term: Term, k| 1.0 - term.amplitude + term.amplitude * sin(arg(term, k));
                sin(arg(a, 0)) * m(b, 1) * m(c, 2)
            }
            Combine::Nested => {
                let inner = MODULATION * c.amplitude * sin(arg(c, 2));
                let middle = MODULATION * b.amplitude * sin(arg(b, 1) + inner);
                sin(arg(a, 0) + middle)
            }
        }
    }

    /// The curve's point at parameter `t` (one turn is `0..TAU`) and time
    /// `time`, inside [`BOUNDS`].
    pub fn point(&self, t: f32, time: f32) -> [f32; 2] {
        self.point_as(self.combine, self.frame, t, time)
    }

    /// [`Self::point`] with `combine` and `frame` (always the curve's own)
    /// as parameters, for [`Self::samples`].
    #[inline(always)]
    fn point_as(&self, combine: Combine, frame: Frame, t: f32, time: f32) -> [f32; 2] {
        let u = self.axis(combine, 0, t, time);
        let v = self.axis(combine, 1, t, time);
        let extent = |axis: usize| 0.35 + 0.65 * self.terms[axis][0].amplitude;
        let p = match frame {
            Frame::Cartesian => [u * extent(0), v * extent(1)],
            Frame::Polar => {
                let r = extent(0) * (POLAR_CORE + (1.0 - POLAR_CORE) * 0.5 * (u + 1.0));
                // The second axis' first amplitude sets the bend from none
                // (a pure rose) to SWIRL.
                let angle = t + SWIRL * self.terms[1][0].amplitude * v;
                [r * sin(angle + PI / 2.0), r * sin(angle)]
            }
        };
        // Values are in [-1, 1] by construction; the clamp only guards
        // against rounding.
        [
            (MARGIN * p[0]).clamp(BOUNDS.min_x, BOUNDS.max_x),
            (MARGIN * p[1]).clamp(BOUNDS.min_y, BOUNDS.max_y),
        ]
    }

    /// The `i`-th of the `SAMPLES + 1` points of the closed curve at `time`.
    pub fn sample(&self, i: usize, time: f32) -> [f32; 2] {
        self.point(TAU * i as f32 / SAMPLES as f32, time)
    }

    /// Points `first, first + 1, ...` of the curve at `time` into `out`,
    /// the same as [`Self::sample`] gives one by one. How the sines combine
    /// and the frame are fixed outside the loop, so it vectorises: the
    /// window draws every curve's 961 points every frame.
    pub fn samples(&self, first: usize, time: f32, out: &mut [[f32; 2]]) {
        use {Combine::*, Frame::*};
        match (self.combine, self.frame) {
            (Sum, Cartesian) => self.samples_as(Sum, Cartesian, first, time, out),
            (Sum, Polar) => self.samples_as(Sum, Polar, first, time, out),
            (Product, Cartesian) => self.samples_as(Product, Cartesian, first, time, out),
            (Product, Polar) => self.samples_as(Product, Polar, first, time, out),
            (Nested, Cartesian) => self.samples_as(Nested, Cartesian, first, time, out),
            (Nested, Polar) => self.samples_as(Nested, Polar, first, time, out),
        }
    }

    #[inline(always)]
    fn samples_as(
        &self,
        combine: Combine,
        frame: Frame,
        first: usize,
        time: f32,
        out: &mut [[f32; 2]],
    ) {
        for (j, p) in out.iter_mut().enumerate() {
            let t = TAU * (first + j) as f32 / SAMPLES as f32;
            *p = self.point_as(combine, frame, t, time);
        }
    }
}

/// `x.sin()` to within 5e-7 for `|x| < TAU` (1e-5 for `|x| < 100`: the
/// reduction by an `f32` turn loses a little), several times faster than the
/// library's:
/// a window draws its curve from 960 samples of up to seven sines each,
/// every frame, and with a hundred windows the sines were most of the
/// interface's frame time. Range-reduced to `[-PI/2, PI/2]`, then the
/// odd Taylor polynomial of degree 11 (its error there is below 6e-8).
#[inline]
pub fn sin(x: f32) -> f32 {
    // Branch-free, with no call into libm (`round` is one on plain
    // x86-64): adding and taking away 1.5 * 2^23 rounds to a whole number
    // of turns, and sin(x) = sin(PI - x) folds [PI/2, PI] onto [0, PI/2].
    const ROUND: f32 = 12_582_912.0;
    let x = x - TAU * ((x * (1.0 / TAU) + ROUND) - ROUND);
    let x = (PI / 2.0 - (x.abs() - PI / 2.0).abs()).copysign(x);
    let x2 = x * x;
    let p = 1.0 / 39_916_800.0;
    let p = p * -x2 + 1.0 / 362_880.0;
    let p = p * -x2 + 1.0 / 5_040.0;
    let p = p * -x2 + 1.0 / 120.0;
    let p = p * -x2 + 1.0 / 6.0;
    let p = p * -x2 + 1.0;
    x * p
}

/// A rasterised curve: one bit per grid cell, row by row (y down from the
/// top; which way does not matter to the measures).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid([u64; GRID]);

impl Grid {
    /// No cell marked.
    pub const EMPTY: Self = Self([0; GRID]);

    fn cell(p: [f32; 2]) -> (usize, usize) {
        // Truncation is the floor from 0 up, and `floor` is a libm call on
        // plain x86-64: this runs for every sample and every symmetry
        // lookup. (NaN lands in cell 0, as before.)
        let f = |v: f32, lo: f32, hi: f32| {
            let c = (v - lo) / (hi - lo) * GRID as f32;
            (c.max(0.0) as usize).min(GRID - 1)
        };
        (
            f(p[0], BOUNDS.min_x, BOUNDS.max_x),
            f(p[1], BOUNDS.min_y, BOUNDS.max_y),
        )
    }

    /// Marks every cell the polyline through `points` passes through (each
    /// segment is walked in steps of under half a cell).
    pub fn rasterise(points: &[[f32; 2]]) -> Self {
        let mut g = Self::EMPTY;
        let step = (BOUNDS.max_x - BOUNDS.min_x) / GRID as f32 / 2.0;
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let n = ((len / step).ceil() as usize).clamp(1, 4 * GRID);
            for s in 0..=n {
                let f = s as f32 / n as f32;
                g.set(Self::cell([
                    a[0] + f * (b[0] - a[0]),
                    a[1] + f * (b[1] - a[1]),
                ]));
            }
        }
        if let [only] = points {
            g.set(Self::cell(*only));
        }
        g
    }

    fn set(&mut self, (x, y): (usize, usize)) {
        self.0[y] |= 1 << x;
    }

    /// Whether the cell holding `p` is marked.
    pub fn contains(&self, p: [f32; 2]) -> bool {
        let (x, y) = Self::cell(p);
        self.0[y] & (1 << x) != 0
    }

    /// Marked cells.
    pub fn count(&self) -> u32 {
        self.0.iter().map(|r| r.count_ones()).sum()
    }
}

/// The share of the picture's grid cells the curve passes through, times
/// [`INTRICACY_GAIN`].
pub fn intricacy(grid: &Grid) -> f32 {
    grid.count() as f32 / (GRID * GRID) as f32 * INTRICACY_GAIN
}

/// The symmetry score is `exp(-d / SYMMETRY_SCALE)`, `d` the mean distance
/// (view units) between the curve's mirror image and the curve: off by 0.01
/// on average (half a percent of the picture) scores 0.67, by 0.02 0.45, by
/// 0.05 0.14.
pub const SYMMETRY_SCALE: f32 = 0.025;

/// Chamfer distances in thirds of a cell: 3 to a side neighbour, 4 to a
/// diagonal one (within 6% of Euclidean).
const SIDE: u16 = 3;
const DIAGONAL: u16 = 4;

/// Distance from every grid cell to the nearest inked cell: the symmetry
/// measure's lookup table, recomputed into the same buffer each time.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    /// Row by row, in thirds of a cell.
    cells: Vec<u16>,
    /// The same, converted once per computation to what
    /// [`DistanceField::distance`] reports (view units, less one cell): the
    /// symmetry measure looks cells up some twenty thousand times.
    units: Vec<f32>,
    /// Whether there was no ink at all.
    empty: bool,
}

impl Default for DistanceField {
    fn default() -> Self {
        Self::new()
    }
}

impl DistanceField {
    /// A field of the right size (the only allocation).
    pub fn new() -> Self {
        Self {
            cells: vec![u16::MAX; GRID * GRID],
            units: vec![0.0; GRID * GRID],
            empty: true,
        }
    }

    /// Recomputes the field for `ink`: two chamfer passes, no allocation.
    pub fn compute(&mut self, ink: &Grid) {
        let d = &mut self.cells;
        for y in 0..GRID {
            for x in 0..GRID {
                d[y * GRID + x] = if ink.0[y] >> x & 1 == 1 { 0 } else { u16::MAX };
            }
        }
        let relax = |d: &mut [u16], i: usize, j: usize, cost: u16| {
            d[i] = d[i].min(d[j].saturating_add(cost));
        };
        for y in 0..GRID {
            for x in 0..GRID {
                let i = y * GRID + x;
                if x > 0 {
                    relax(d, i, i - 1, SIDE);
                }
                if y > 0 {
                    relax(d, i, i - GRID, SIDE);
                    if x > 0 {
                        relax(d, i, i - GRID - 1, DIAGONAL);
                    }
                    if x + 1 < GRID {
                        relax(d, i, i - GRID + 1, DIAGONAL);
                    }
                }
            }
        }
        for y in (0..GRID).rev() {
            for x in (0..GRID).rev() {
                let i = y * GRID + x;
                if x + 1 < GRID {
                    relax(d, i, i + 1, SIDE);
                }
                if y + 1 < GRID {
                    relax(d, i, i + GRID, SIDE);
                    if x + 1 < GRID {
                        relax(d, i, i + GRID + 1, DIAGONAL);
                    }
                    if x > 0 {
                        relax(d, i, i + GRID - 1, DIAGONAL);
                    }
                }
            }
        }
        let cell = (BOUNDS.max_x - BOUNDS.min_x) / GRID as f32;
        for (u, &v) in self.units.iter_mut().zip(d.iter()) {
            *u = (f32::from(v) / f32::from(SIDE) - 1.0).max(0.0) * cell;
        }
        // With any ink the passes reach every cell.
        self.empty = d[0] == u16::MAX;
    }

    /// Distance in view units from `p` to the nearest ink, less one cell
    /// (the rasterisation's own error); a point outside the picture adds
    /// how far out it is.
    pub fn distance(&self, p: [f32; 2]) -> f32 {
        if self.empty {
            return BOUNDS.max_x - BOUNDS.min_x;
        }
        self.inked_distance(p)
    }

    /// [`Self::distance`] for a field with ink, without the check.
    #[inline(always)]
    fn inked_distance(&self, p: [f32; 2]) -> f32 {
        let (x, y) = Grid::cell(p);
        let out_x = (BOUNDS.min_x - p[0]).max(p[0] - BOUNDS.max_x).max(0.0);
        let out_y = (BOUNDS.min_y - p[1]).max(p[1] - BOUNDS.max_y).max(0.0);
        self.units[y * GRID + x] + out_x + out_y
    }
}

/// How well the curve matches its own mirror image: for each of
/// [`MIRROR_AXES`] lines through the picture's centre, and for the half turn
/// about it, the mean distance from the images of the curve's `points` to
/// the curve (`field`, see [`DistanceField::distance`]); the smallest, `d`,
/// reported as `exp(-d / SYMMETRY_SCALE)`. 1 for a perfectly symmetric
/// curve, towards 0 for a lopsided one.
pub fn symmetry(points: &[[f32; 2]], field: &DistanceField) -> f32 {
    if points.is_empty() {
        return 0.0;
    }
    if field.empty {
        return (-(BOUNDS.max_x - BOUNDS.min_x) / SYMMETRY_SCALE).exp();
    }
    // Generic, not a `dyn` closure: the lookups inline (some twenty
    // thousand per measurement).
    fn mean(
        points: &[[f32; 2]],
        field: &DistanceField,
        image: impl Fn([f32; 2]) -> [f32; 2],
    ) -> f32 {
        let sum: f32 = points.iter().map(|&p| field.inked_distance(image(p))).sum();
        sum / points.len() as f32
    }
    let half_turn = mean(points, field, |p| [-p[0], -p[1]]);
    let best = (0..MIRROR_AXES)
        .map(|k| {
            // Reflection across the line at angle a: a rotation by 2a of the
            // point's mirror in the x axis.
            let a = PI * k as f32 / MIRROR_AXES as f32;
            let (s, c) = (2.0 * a).sin_cos();
            mean(points, field, |p| {
                [c * p[0] + s * p[1], s * p[0] - c * p[1]]
            })
        })
        .fold(half_turn, f32::min);
    (-best / SYMMETRY_SCALE).exp()
}

/// The declarations, in genome (and slot) order: the one place each gene's
/// range and unit are written ([`SineParams::from_genes`] reads them back).
pub static SLOTS: Declared<Slots> =
    Declared::new(|d| Slots {
        combine: d.gene(
            GeneInfo::choice("combine", "Combine", &["sum", "product", "nested"]).doc(
                "How each axis' sines combine: a sum, a product (amplitude modulation) or nested \
                 (phase modulation)",
            ),
        ),
        frame: d.gene(
            GeneInfo::choice("frame", "Frame", &["cartesian", "polar"])
                .doc("Cartesian (x and y) or polar (radius and bent angle)"),
        ),
        sines: [("x", "x / radius"), ("y", "y / angle")].map(|(axis, name)| {
            let upper = axis.to_uppercase();
            let mut k = 0;
            [(); TERMS].map(|()| {
                k += 1;
                let role = if k == 1 {
                    "sets the axis' extent (polar angle: how much it bends)"
                } else {
                    "says how strongly this sine acts"
                };
                SineGenes {
                    frequency: d.gene(
                        GeneInfo::integer(
                            &format!("{axis}{k}-frequency"),
                            &format!("{upper} frequency {k}"),
                            1,
                            MAX_FREQUENCY,
                        )
                        .doc(&format!(
                            "Sine {k} of the {name} axis: whole turns per turn of the curve"
                        )),
                    ),
                    amplitude: d.gene(
                        GeneInfo::real(
                            &format!("{axis}{k}-amplitude"),
                            &format!("{upper} amplitude {k}"),
                            0.0,
                            1.0,
                        )
                        .doc(&format!(
                            "Sine {k} of the {name} axis: its amplitude {role}"
                        )),
                    ),
                    // Radians, as the curve uses them: 0 and a full turn are the
                    // same phase, so the gene wraps.
                    phase: d.gene(
                        GeneInfo::cyclic(
                            &format!("{axis}{k}-phase"),
                            &format!("{upper} phase {k}"),
                            0.0,
                            TAU,
                        )
                        .unit("rad")
                        .doc(&format!("Sine {k} of the {name} axis: its phase")),
                    ),
                }
            })
        }),
        drift: d.gene(
            GeneInfo::real("drift", "Drift", 0.0, 0.5)
                .unit("rad/s")
                .doc("Speed of the phases' slow drift (0: the curve stands still)"),
        ),
        hue: d.gene(GeneInfo::cyclic("hue", "Hue", 0.0, 1.0).doc(
            "Colour of the line at the curve's start, as a share of the way round the colour wheel",
        )),
        // Not cyclic: no change and a full rainbow are far apart in meaning.
        hue_spread: d.gene(GeneInfo::real("hue-spread", "Hue spread", 0.0, 1.0).doc(
            "Hue change along the curve, in turns of the colour wheel: none to a full rainbow",
        )),
        width: d.gene(
            GeneInfo::real("width", "Width", 0.004, 0.03)
                .doc("Line width, in the picture's half-widths"),
        ),
        intricacy: d.term(FitnessInfo::reward(
            "intricacy",
            "Intricacy",
            1.0,
            "Share of a 64x64 grid's cells the curve passes through, times 5, averaged over \
             time (a circle about 0.3, a dense knot 2)",
        )),
        symmetry: d.term(FitnessInfo::reward(
            "symmetry",
            "Symmetry",
            1.0,
            "exp(-d / 0.025), d the mean distance from the curve's best mirror image (90 \
             axes through the centre, or the half turn) to the curve, averaged over time (1 \
             perfect)",
        )),
        elongation: d.descriptor(
            "elongation",
            "Elongation",
            "How long and thin the curve is (1 minus the ratio of its narrowest to its widest \
             spread): 0 as wide every way, towards 1 a line",
        ),
        curl: d.descriptor(
            "curl",
            "Curl",
            "How much the curve turns along its length, log2 of its turns / 5: 0 a single \
             loop, 1 thirty-two turns or more",
        ),
        morph: d.descriptor(
            "morph",
            "Morph",
            "Share of the ink that changes from one quarter-second measurement to the next: 0 \
             standing still, towards 1 always changing shape",
        ),
    });

/// How elongated the points are: 1 minus the ratio of the smaller to the
/// larger principal axis variance (the eigenvalues of their covariance). 0
/// for a circle or any shape as wide one way as the other, towards 1 for a
/// line; 0 for points all in one place.
pub fn elongation(points: &[[f32; 2]]) -> f32 {
    let n = points.len().max(1) as f32;
    let (mut mx, mut my) = (0.0f32, 0.0f32);
    for p in points {
        mx += p[0];
        my += p[1];
    }
    let (mx, my) = (mx / n, my / n);
    let (mut sxx, mut syy, mut sxy) = (0.0f32, 0.0f32, 0.0f32);
    for p in points {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let half_trace = 0.5 * (sxx + syy);
    if half_trace <= 1e-12 {
        return 0.0;
    }
    // The eigenvalues of [[sxx, sxy], [sxy, syy]]: half_trace ± root.
    let root = (0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy).sqrt();
    let (large, small) = (half_trace + root, (half_trace - root).max(0.0));
    (1.0 - small / large).clamp(0.0, 1.0)
}

/// How many whole turns the direction of the polyline through `points`
/// makes in all, counting left and right turns alike: 1 for a circle, many
/// for a curly knot. Repeated points are skipped.
pub fn turns(points: &[[f32; 2]]) -> f32 {
    let mut total = 0.0f32;
    let mut last: Option<[f32; 2]> = None;
    for w in points.windows(2) {
        let d = [w[1][0] - w[0][0], w[1][1] - w[0][1]];
        if d[0] * d[0] + d[1] * d[1] < 1e-12 {
            continue;
        }
        if let Some(q) = last {
            total += (q[0] * d[1] - q[1] * d[0])
                .atan2(q[0] * d[0] + q[1] * d[1])
                .abs();
        }
        last = Some(d);
    }
    total / TAU
}

/// The `curl` descriptor of a curve that turns `turns` times:
/// `log2(turns) / CURL_OCTAVES`, clamped to `[0, 1]`: 0 for a single loop
/// (a circle), 1 for [`2^CURL_OCTAVES`](CURL_OCTAVES) turns or more.
pub fn curl(turns: f32) -> f32 {
    (turns.max(1.0).log2() / CURL_OCTAVES).clamp(0.0, 1.0)
}

/// The `curl` descriptor spans this many doublings of the number of turns
/// a curve makes: 1 turn scores 0, 32 turns 1 (random curves make 2 to 20).
pub const CURL_OCTAVES: f32 = 5.0;

/// The share of the ink two rasterised curves have in common (cells in
/// both over cells in either): 1 for the same ink, 0 for none shared; 1
/// for two empty grids.
pub fn overlap(a: &Grid, b: &Grid) -> f32 {
    let both: u32 =
        a.0.iter()
            .zip(&b.0)
            .map(|(x, y)| (x & y).count_ones())
            .sum();
    let any: u32 =
        a.0.iter()
            .zip(&b.0)
            .map(|(x, y)| (x | y).count_ones())
            .sum();
    if any == 0 {
        1.0
    } else {
        both as f32 / any as f32
    }
}

/// The sine biomorph species.
pub struct Sine;

/// Steps over which the windows' measurements are spread: a measurement
/// falls due in the same step for every curve started together (a grid of a
/// hundred took one 70 ms frame in fifteen), so each curve takes its due
/// measurements on its own step of every [`SPREAD`], the steps between two
/// measurements at 60 steps a second. A measurement is of the curve at the
/// time it fell due, so when it is taken changes nothing.
pub const SPREAD: u32 = 15;

/// Due measurements a curve holds at most before it takes them at once
/// (only when each step is long).
const MAX_PENDING: usize = 4;

/// A drifting sine curve and its fitness measurements.
#[derive(Debug, Clone)]
pub struct SinePhenotype {
    params: SineParams,
    time: f32,
    next_measure: f32,
    /// Times of the measurements due and not taken yet, oldest first.
    pending: Vec<f32>,
    /// Steps taken, and which step of every [`SPREAD`] this curve measures
    /// on (from its genes, so curves shown together differ).
    steps: u32,
    stagger: u32,
    measures: Measures,
    scratch: Scratch,
}

/// The running sums of the measurements.
#[derive(Debug, Clone)]
struct Measures {
    measurements: u32,
    intricacy_sum: f32,
    symmetry_sum: f32,
    /// Σ over the measurements of the curve's elongation and curl (the
    /// `elongation` and `curl` descriptors).
    elongation_sum: f32,
    curl_sum: f32,
    /// The last measurement's ink, to see how much the next one changed.
    last_grid: Grid,
    /// Σ over pairs of successive measurements of the share of ink that
    /// changed (the `morph` descriptor).
    morph_sum: f32,
}

/// Buffers a measurement reuses.
#[derive(Debug, Clone)]
struct Scratch {
    /// The curve's points at the last measurement.
    points: Vec<[f32; 2]>,
    /// Every [`SYMMETRY_STRIDE`]-th of them, for the symmetry measure.
    sparse: Vec<[f32; 2]>,
    /// The distance field of the last measurement's ink.
    field: DistanceField,
}

impl Scratch {
    fn new() -> Self {
        Self {
            points: vec![[0.0; 2]; SAMPLES + 1],
            sparse: vec![[0.0; 2]; SAMPLES.div_ceil(SYMMETRY_STRIDE)],
            field: DistanceField::new(),
        }
    }
}

impl Measures {
    const NONE: Self = Self {
        measurements: 0,
        intricacy_sum: 0.0,
        symmetry_sum: 0.0,
        elongation_sum: 0.0,
        curl_sum: 0.0,
        last_grid: Grid::EMPTY,
        morph_sum: 0.0,
    };

    /// Samples the curve at `time` and adds its intricacy, symmetry and
    /// descriptors to the sums.
    fn add(&mut self, params: &SineParams, time: f32, scratch: &mut Scratch) {
        let points = &mut scratch.points;
        params.samples(0, time, points);
        let grid = Grid::rasterise(points);
        self.intricacy_sum += intricacy(&grid);
        self.elongation_sum += elongation(&points[..SAMPLES]);
        self.curl_sum += curl(turns(points));
        if self.measurements > 0 {
            self.morph_sum += 1.0 - overlap(&grid, &self.last_grid);
        }
        self.last_grid = grid;
        let every_few = points[..SAMPLES].iter().step_by(SYMMETRY_STRIDE);
        for (slot, p) in scratch.sparse.iter_mut().zip(every_few) {
            *slot = *p;
        }
        scratch.field.compute(&grid);
        self.symmetry_sum += symmetry(&scratch.sparse, &scratch.field);
        self.measurements += 1;
    }

    fn mean(&self, sum: f32) -> f32 {
        sum / self.measurements.max(1) as f32
    }

    fn morph(&self) -> f32 {
        if self.measurements < 2 {
            return 0.0;
        }
        (self.morph_sum / (self.measurements - 1) as f32).clamp(0.0, 1.0)
    }
}

impl SinePhenotype {
    /// The curve for `params`, measured once at time 0. `stagger` picks
    /// the step of every [`SPREAD`] it takes its measurements on.
    pub fn new(params: SineParams, stagger: u32) -> Self {
        let mut p = Self {
            params,
            time: 0.0,
            next_measure: MEASURE_EVERY,
            pending: Vec::with_capacity(MAX_PENDING),
            steps: 0,
            stagger: stagger % SPREAD,
            measures: Measures::NONE,
            scratch: Scratch::new(),
        };
        p.measures.add(&p.params, 0.0, &mut p.scratch);
        p
    }

    /// The curve's parameters.
    pub fn params(&self) -> &SineParams {
        &self.params
    }

    /// Takes the due measurements.
    fn catch_up(&mut self) {
        for &time in &self.pending {
            self.measures.add(&self.params, time, &mut self.scratch);
        }
        self.pending.clear();
    }

    /// The sums with every due measurement in: this curve's own when none
    /// waits, else a copy brought up to date.
    fn settled(&self) -> std::borrow::Cow<'_, Measures> {
        if self.pending.is_empty() {
            return std::borrow::Cow::Borrowed(&self.measures);
        }
        let mut measures = self.measures.clone();
        let mut scratch = Scratch::new();
        for &time in &self.pending {
            measures.add(&self.params, time, &mut scratch);
        }
        std::borrow::Cow::Owned(measures)
    }

    /// Mean intricacy over the measurements so far.
    pub fn intricacy(&self) -> f32 {
        let m = self.settled();
        m.mean(m.intricacy_sum)
    }

    /// Mean symmetry over the measurements so far.
    pub fn symmetry(&self) -> f32 {
        let m = self.settled();
        m.mean(m.symmetry_sum)
    }

    /// The `elongation` descriptor: the mean elongation of the curve over
    /// the measurements (see [`elongation`]): 0 as wide every way, towards
    /// 1 long and thin.
    pub fn elongation(&self) -> f32 {
        let m = self.settled();
        m.mean(m.elongation_sum)
    }

    /// The `curl` descriptor: the mean curl of the curve over the
    /// measurements (see [`curl`]): 0 a single smooth loop, 1 a knot of
    /// tight curls.
    pub fn curl(&self) -> f32 {
        let m = self.settled();
        m.mean(m.curl_sum)
    }

    /// The `morph` descriptor: the mean share of the ink that changed from
    /// one measurement to the next (1 minus their [`overlap`]): 0 for a
    /// curve that stands still, towards 1 for one that changes its shape
    /// all the time; 0 before the second measurement.
    pub fn morph(&self) -> f32 {
        self.settled().morph()
    }

    /// Measurements taken so far (one at build, then one per
    /// [`MEASURE_EVERY`] seconds), the due ones included.
    pub fn measurements(&self) -> u32 {
        self.measures.measurements + self.pending.len() as u32
    }
}

impl Species for Sine {
    type Phenotype = SinePhenotype;

    fn manifest() -> Manifest {
        Manifest::new("sine", "Sine biomorph", "1.0.0")
            .explanation(
                "Closed curves made of sine waves. Each of the two axes adds up three sines, each \
                 with a whole-number frequency (turns per turn of the curve), an amplitude and a \
                 phase, combined one of three ways: a sum (harmonograph and Lissajous figures), a \
                 product (the first sine's amplitude swelling and pinching with the others: beads \
                 and lobes) or nested (each sine shifting the phase of the one before: curls and \
                 knots). In the Cartesian frame the axes are x and y, and the first amplitude of \
                 each sets its extent; in the polar frame the first axis is the radius and the \
                 second bends the angle (by as much as its first amplitude says), giving roses and \
                 spirals. The second and third amplitudes say how strongly those sines act. \
                 Whole-number frequencies make every curve close on itself. The phases drift \
                 slowly at unequal rates, so the curve morphs while it keeps its character; Drift \
                 sets how fast, Hue the colour, Hue spread the rainbow along the curve, Width the \
                 line. Nothing is random: the same genes always draw the same curve. Fitness, \
                 measured every quarter second on the moving curve and averaged: intricacy rewards \
                 curves whose ink passes through much of the picture (the share of a 64 by 64 \
                 grid's cells it touches, times 5: a circle about 0.3, a dense knot 2; retracing a \
                 path adds nothing); symmetry rewards curves that match their own mirror image \
                 across some line through the centre, or their half turn: the mean distance d \
                 between the image and the curve becomes exp(-d / 0.025), so a perfect match \
                 scores 1, a mismatch of half a percent of the picture 0.67, a lopsided curve \
                 under 0.2.",
            )
            .declare(&SLOTS)
            .duration(3.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<SinePhenotype, String> {
        // Nothing is random: the same genes draw the same curve whatever the seed.
        let stagger = genes
            .values()
            .iter()
            .fold(0u32, |h, v| h.rotate_left(5) ^ v.to_bits())
            .wrapping_mul(0x9e37_79b9)
            >> 16;
        Ok(SinePhenotype::new(SineParams::from_genes(genes), stagger))
    }
}

impl Phenotype for SinePhenotype {
    fn step(&mut self, dt: f32) {
        self.time += dt;
        // Measure on a fixed clock, whatever the step: the fitness is a mean
        // over time, not over steps. At most once a step, so a long step
        // costs no more than a short one.
        if self.time >= self.next_measure {
            self.pending.push(self.time);
            while self.next_measure <= self.time {
                self.next_measure += MEASURE_EVERY;
            }
        }
        self.steps = self.steps.wrapping_add(1);
        let turn = self.steps % SPREAD == self.stagger;
        if !self.pending.is_empty() && (turn || self.pending.len() >= MAX_PENDING) {
            self.catch_up();
        }
    }

    fn draw(&self, out: &mut DrawList) {
        const PER: usize = SAMPLES / SEGMENTS;
        let p = &self.params;
        let mut points = [[0.0; 2]; PER + 1];
        for s in 0..SEGMENTS {
            let hue = p.hue + p.hue_spread * s as f32 / SEGMENTS as f32;
            let color = Rgba::from_hsv(hue, 0.8, 0.85);
            p.samples(s * PER, self.time, &mut points);
            out.polyline(points, color, p.width);
        }
    }

    // Each brings the sums up to date once (a due measurement is taken on
    // a copy), not once per value.
    fn descriptor(&self, out: &mut [f32]) {
        let m = self.settled();
        out[SLOTS.elongation] = m.mean(m.elongation_sum);
        out[SLOTS.curl] = m.mean(m.curl_sum);
        out[SLOTS.morph] = m.morph();
    }

    fn fitness(&self, terms: &mut [f32]) {
        let m = self.settled();
        terms[SLOTS.intricacy] = m.mean(m.intricacy_sum);
        terms[SLOTS.symmetry] = m.mean(m.symmetry_sum);
    }
}

export_species!(Sine);

#[cfg(test)]
mod tests;
