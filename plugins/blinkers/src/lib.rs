//! # Blinkers
//!
//! Flashing, shifting rectangles: the thesis' candidates for attention
//! grabbers in a graphical interface. One to four rectangles blink between
//! an "on" and an "off" colour at a rate and duty cycle set by the genes,
//! staggered or in unison, while they sit still, drift, jitter or orbit over
//! a neutral interface-grey panel.
//!
//! Two fitness functions measure the blinking the way it is actually shown,
//! frame by frame (so a flash shorter than a frame that never appears does
//! not count):
//!
//! - `attention` (reward): an effective attention grabber is noticeable but
//!   not frantic. The model, ours and deliberately simple: a flash pulls the
//!   eye in proportion to its luminance contrast, and the rate is best around
//!   [`PEAK_RATE`] (1.5 flashes a second, between a caret's calm blink and
//!   the hazard zone), falling off as a Gaussian in octaves either side
//!   (half an octave away 0.88, one octave 0.61, two octaves 0.14). The term
//!   is `contrast × rate score`, the rate score of each rectangle's measured
//!   flashes per second averaged over the rectangles, the contrast
//!   `ln(ratio) / ln(21)` of the WCAG contrast ratio of the two colours
//!   (black and white 1, equal colours 0).
//! - `flash-rate` (penalty): WCAG 2.3.1 (Three Flashes or Below Threshold)
//!   forbids more than three flashes in any one-second period. A flash is a
//!   pair of opposing changes of relative luminance of at least 10% of the
//!   maximum, the darker state below 0.80 (WCAG's definition). Each
//!   rectangle's changes are kept for the last second; the term is the worst
//!   count of complete flashes in any one-second window of the evaluation,
//!   minus 3, over 3, and 0 when there are 3 or fewer: 4 flashes 0.33,
//!   6 flashes 1, 12 flashes 3.
//!
//! Colour changes that do not qualify as flashes (too little luminance
//! difference) count for neither term; motion does not count as flashing.
//! Each rectangle is measured on its own: rectangles flashing out of step
//! next to each other are not summed as one area, a simplification of the
//! WCAG area rule.

#![warn(missing_docs)]

use std::f32::consts::TAU;

use phenotype_api::{
    export_species, Bounds, Declared, Descriptor, DrawList, FitnessInfo, Gene, GeneInfo, Genes,
    Manifest, Phenotype, Rgba, Rng, Species, Term, View,
};

/// The picture space (y up): an interface panel.
pub const BOUNDS: Bounds = Bounds::new(-1.0, -1.0, 1.0, 1.0);

/// Most rectangles.
pub const MAX_RECTS: usize = 4;

/// Slowest and fastest blink rates, cycles (flashes) per second; the rate
/// gene maps onto them logarithmically, so every octave gets the same share.
pub const MIN_RATE: f32 = 0.25;
/// See [`MIN_RATE`].
pub const MAX_RATE: f32 = 12.0;

/// The attention model's best rate, flashes per second.
pub const PEAK_RATE: f32 = 1.5;

/// Width (standard deviation) of the attention model's rate score, octaves.
pub const RATE_OCTAVES: f32 = 1.0;

/// WCAG 2.3.1: at most this many flashes in any one-second period.
pub const WCAG_FLASHES: u32 = 3;

/// WCAG's flash: a luminance change of at least this (of 1)...
pub const FLASH_DELTA: f32 = 0.1;
/// ...with the darker state below this.
pub const FLASH_DARK: f32 = 0.8;

/// The panel behind the rectangles: a neutral interface grey.
pub const PANEL: Rgba = Rgba::rgb(200, 202, 206);

/// Luminance changes remembered per rectangle: more than the most one
/// second can hold at the host's 60 steps a second.
const RING: usize = 64;

/// Every gene, fitness term and behaviour descriptor of the species, by
/// name: each is declared once, in [`SLOTS`], and the manifest lists them
/// in that order, so a handle is its slot.
pub struct Slots {
    /// Number of rectangles.
    pub rects: Gene<i32>,
    /// Size.
    pub size: Gene<f32>,
    /// Width over height.
    pub aspect: Gene<f32>,
    /// On colour: red, green, blue.
    pub on: [Gene<i32>; 3],
    /// Off colour: red, green, blue.
    pub off: [Gene<i32>; 3],
    /// Blink rate.
    pub rate: Gene<f32>,
    /// Share of each cycle spent on.
    pub duty: Gene<f32>,
    /// Phase offset between rectangles.
    pub stagger: Gene<f32>,
    /// Still, drift, jitter or orbit.
    pub motion: Gene<usize>,
    /// Motion speed.
    pub speed: Gene<f32>,
    /// Motion range.
    pub extent: Gene<f32>,
    /// How far apart the rectangles' homes are.
    pub spread: Gene<f32>,
    /// Turn of the ring of homes.
    pub turn: Gene<f32>,
    /// The attention reward.
    pub attention: Term,
    /// The flash-rate penalty.
    pub flash_rate: Term,
    /// Descriptor `blink`: blink rate as shown.
    pub blink: Descriptor,
    /// Descriptor `motion`: mean speed of the rectangles (named apart from
    /// the motion gene).
    pub moving: Descriptor,
    /// Descriptor `coverage`: share of the panel the rectangles cover.
    pub coverage: Descriptor,
}

/// Number of genes.
pub const GENES: usize = 17;

/// How the rectangles move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// They stay at home.
    Still,
    /// They wander back and forth around home (a triangle wave on each axis).
    Drift,
    /// They jump to a random spot near home several times a second.
    Jitter,
    /// They circle home.
    Orbit,
}

/// What the genes describe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlinkerParams {
    /// 1 to [`MAX_RECTS`].
    pub rects: usize,
    /// Half width and half height.
    pub half: [f32; 2],
    /// Colour when on.
    pub on: Rgba,
    /// Colour when off.
    pub off: Rgba,
    /// Cycles per second.
    pub rate: f32,
    /// Share of each cycle spent on, 0.1 to 0.9.
    pub duty: f32,
    /// Phase offset from one rectangle to the next, in cycles over the count.
    pub stagger: f32,
    /// How they move.
    pub motion: Motion,
    /// Motion speed gene, 0 to 1 (each motion scales it).
    pub speed: f32,
    /// Motion range.
    pub extent: f32,
    /// Radius of the ring of homes.
    pub spread: f32,
    /// Angle of the first home on the ring.
    pub turn: f32,
}

impl BlinkerParams {
    /// Reads a genome, each gene in the units [`SLOTS`] declares.
    pub fn from_genes(genes: &Genes<'_>) -> Self {
        let s = &*SLOTS;
        let size = genes.get(s.size);
        // The aspect gene is a power of 3, so square sits in the middle and
        // 1/3 and 3 are as far from it; the area depends on size alone.
        let aspect = 3f32.powf(genes.get(s.aspect));
        // Channels are declared 0 to 255; the clamp only keeps a
        // mis-declared table from wrapping.
        let byte = |g: Gene<i32>| genes.get(g).clamp(0, 255) as u8;
        let rgb = |[r, g, b]: [Gene<i32>; 3]| Rgba::rgb(byte(r), byte(g), byte(b));
        Self {
            rects: genes.get(s.rects).clamp(1, MAX_RECTS as i32) as usize,
            half: [size * aspect.sqrt(), size / aspect.sqrt()],
            on: rgb(s.on),
            off: rgb(s.off),
            rate: genes.get(s.rate),
            duty: genes.get(s.duty),
            stagger: genes.get(s.stagger),
            motion: MOTIONS[genes.get(s.motion).min(MOTIONS.len() - 1)],
            speed: genes.get(s.speed),
            extent: genes.get(s.extent),
            spread: genes.get(s.spread),
            turn: genes.get_radians(s.turn),
        }
    }
}

/// The motions, in the order of the motion gene's choices.
const MOTIONS: [Motion; 4] = [Motion::Still, Motion::Drift, Motion::Jitter, Motion::Orbit];

/// The declarations, in genome (and slot) order: the one place each gene's
/// range is written. Lengths are in view units, the panel being 2 wide.
pub static SLOTS: Declared<Slots> = Declared::new(|d| {
    let rects = d.gene(
        GeneInfo::integer("rects", "Rectangles", 1, MAX_RECTS as i32)
            .doc("How many rectangles blink"),
    );
    let size = d.gene(
        GeneInfo::real("size", "Size", 0.06, 0.42)
            .doc("Size of each rectangle, in panel half-widths"),
    );
    let aspect = d.gene(GeneInfo::real("aspect", "Aspect", -1.0, 1.0).doc(
        "Width over height as a power of 3: -1 three times as tall as wide, 0 square, 1 \
         three times as wide",
    ));
    let [on, off] = [("on", "On"), ("off", "Off")].map(|(state, label)| {
        [
            ("r", "red", "Red"),
            ("g", "green", "Green"),
            ("b", "blue", "Blue"),
        ]
        .map(|(channel, name, amount)| {
            d.gene(
                GeneInfo::integer(
                    &format!("{state}-{channel}"),
                    &format!("{label} {name}"),
                    0,
                    255,
                )
                .doc(&format!("{amount} of the {state} colour")),
            )
        })
    });
    Slots {
        rects,
        size,
        aspect,
        on,
        off,
        rate: d.gene(
            GeneInfo::logarithmic("rate", "Blink rate", MIN_RATE, MAX_RATE)
                .unit("Hz")
                .doc("Flashes a second; each octave gets an equal share of the gene"),
        ),
        duty: d.gene(
            GeneInfo::real("duty", "Duty cycle", 0.1, 0.9).doc("Share of each cycle spent on"),
        ),
        stagger: d.gene(
            GeneInfo::real("stagger", "Stagger", 0.0, 1.0)
                .doc("How far out of step the rectangles blink: 0 together, 1 evenly out of step"),
        ),
        motion: d.gene(
            GeneInfo::choice("motion", "Motion", &["still", "drift", "jitter", "orbit"])
                .doc("How the rectangles move around their homes"),
        ),
        speed: d.gene(
            GeneInfo::real("speed", "Speed", 0.0, 1.0)
                .doc("How fast they drift, jitter or orbit: 0 slowest, 1 fastest"),
        ),
        extent: d
            .gene(GeneInfo::real("extent", "Extent", 0.0, 0.4).doc("How far they move from home")),
        spread: d.gene(
            GeneInfo::real("spread", "Spread", 0.0, 0.6)
                .doc("How far the homes are from the centre, on a ring"),
        ),
        turn: d.gene(
            GeneInfo::angle("turn", "Turn", 0.0, 360.0).doc("Angle of the first home on the ring"),
        ),
        attention: d.term(FitnessInfo::reward(
            "attention",
            "Attention",
            1.0,
            "On/off contrast (ln of the WCAG ratio over ln 21) times a rate score peaking at \
             1.5 measured flashes a second (1 octave away 0.61, 2 octaves 0.14)",
        )),
        flash_rate: d.term(FitnessInfo::penalty(
            "flash-rate",
            "Flash rate",
            1.0,
            "WCAG 2.3.1: flashes in the worst one-second window above 3, over 3 (4 flashes \
             0.33, 6 flashes 1, 12 flashes 3)",
        )),
        blink: d.descriptor(
            "blink",
            "Blink rate",
            "Flashes a second as shown, on the rate gene's log scale: 0 no visible blinking \
             (or 0.25 a second), 0.5 about 1.7, 1 twelve",
        ),
        moving: d.descriptor(
            "motion",
            "Motion",
            "Mean speed of the rectangles: 0 still, 0.5 about 0.3 view units a second, \
             nearing 1 for frantic jitter",
        ),
        coverage: d.descriptor(
            "coverage",
            "Coverage",
            "Square root of the rectangles' total area over the panel's (overlaps counted \
             twice): 0.06 one of the smallest, 0.84 four of the largest",
        ),
    }
});

/// WCAG relative luminance of an sRGB colour, 0 (black) to 1 (white).
pub fn luminance(c: Rgba) -> f32 {
    let lin = |v: u8| {
        let v = f32::from(v) / 255.0;
        if v <= 0.040_45 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b)
}

/// Whether switching between `a` and `b` is a change WCAG counts towards a
/// flash: luminance differs by at least [`FLASH_DELTA`], the darker below
/// [`FLASH_DARK`].
pub fn qualifies_as_flash(a: Rgba, b: Rgba) -> bool {
    let (la, lb) = (luminance(a), luminance(b));
    (la - lb).abs() >= FLASH_DELTA && la.min(lb) < FLASH_DARK
}

/// `ln(ratio) / ln(21)` of the WCAG contrast ratio `(L1 + 0.05) / (L2 + 0.05)`:
/// 0 for equal colours, 1 for black and white.
pub fn contrast(a: Rgba, b: Rgba) -> f32 {
    let (la, lb) = (luminance(a), luminance(b));
    let ratio = (la.max(lb) + 0.05) / (la.min(lb) + 0.05);
    ratio.ln() / 21f32.ln()
}

/// The attention model's rate score: a Gaussian in octaves around
/// [`PEAK_RATE`] of width [`RATE_OCTAVES`]; 0 for no flashing.
pub fn rate_score(flashes_per_second: f32) -> f32 {
    if flashes_per_second <= 0.0 || !flashes_per_second.is_finite() {
        return 0.0;
    }
    let octaves = (flashes_per_second / PEAK_RATE).log2() / RATE_OCTAVES;
    (-0.5 * octaves * octaves).exp()
}

/// The flash-rate penalty for a worst one-second count of `flashes`:
/// the excess over [`WCAG_FLASHES`], over [`WCAG_FLASHES`].
pub fn flash_penalty(flashes: u32) -> f32 {
    flashes.saturating_sub(WCAG_FLASHES) as f32 / WCAG_FLASHES as f32
}

/// The times of one rectangle's luminance changes within the last second: a
/// fixed ring, so counting costs no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Window {
    times: [f32; RING],
    first: usize,
    len: usize,
}

impl Window {
    const EMPTY: Self = Self {
        times: [0.0; RING],
        first: 0,
        len: 0,
    };

    fn push(&mut self, t: f32) {
        if self.len == RING {
            // Full (more than a frame's worth of changes per step): forget
            // the oldest; the count stays at its maximum.
            self.first = (self.first + 1) % RING;
            self.len -= 1;
        }
        self.times[(self.first + self.len) % RING] = t;
        self.len += 1;
    }

    /// Forgets changes at or before `t - 1`: the window is `(t - 1, t]`.
    fn expire(&mut self, t: f32) {
        while self.len > 0 && self.times[self.first] <= t - 1.0 {
            self.first = (self.first + 1) % RING;
            self.len -= 1;
        }
    }
}

/// One rectangle's state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Blinker {
    home: [f32; 2],
    /// Blink phase offset, cycles.
    phase: f32,
    /// Drift phases on x and y, cycles.
    wander: [f32; 2],
    /// The latest jitter offset.
    jolt: [f32; 2],
    on: bool,
    changes: u32,
    window: Window,
    /// Where the centre was after the last step, for the motion descriptor.
    at: [f32; 2],
}

/// The blinkers species.
pub struct Blinkers;

/// A set of blinking rectangles and their flash measurements.
#[derive(Debug, Clone)]
pub struct BlinkerPhenotype {
    params: BlinkerParams,
    blinkers: [Blinker; MAX_RECTS],
    qualifies: bool,
    contrast: f32,
    time: f32,
    rng: Rng,
    next_jolt: f32,
    /// Orbit direction: +1 or -1, from the seed.
    spin: f32,
    worst_flashes: u32,
    /// Visible on/off switches of all rectangles so far (any colour change,
    /// flash or not), for the blink-rate descriptor.
    switches: u32,
    /// Distance all rectangles' centres have moved so far, view units.
    travelled: f32,
}

/// A triangle wave of period 1 in `[-1, 1]`.
fn triangle(x: f32) -> f32 {
    4.0 * (x - (x + 0.5).floor()).abs() - 1.0
}

impl BlinkerPhenotype {
    /// The rectangles for `params`; `seed` sets their wandering phases, the
    /// orbit's direction and the jitter.
    pub fn new(params: BlinkerParams, seed: u64) -> Self {
        let mut rng = Rng::new(seed);
        let n = params.rects.clamp(1, MAX_RECTS);
        let blinkers = std::array::from_fn(|i| {
            let a = params.turn + TAU * i as f32 / n as f32;
            let mut b = Blinker {
                home: [params.spread * a.cos(), params.spread * a.sin()],
                phase: params.stagger * i as f32 / n as f32,
                wander: [rng.unit(), rng.unit()],
                jolt: [0.0; 2],
                on: false,
                changes: 0,
                window: Window::EMPTY,
                at: [0.0; 2],
            };
            b.on = is_on(&params, b.phase, 0.0);
            b
        });
        let spin = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
        let mut p = Self {
            qualifies: qualifies_as_flash(params.on, params.off),
            contrast: contrast(params.on, params.off),
            params,
            blinkers,
            time: 0.0,
            rng,
            next_jolt: 0.0,
            spin,
            worst_flashes: 0,
            switches: 0,
            travelled: 0.0,
        };
        for i in 0..n {
            p.blinkers[i].at = p.centre(&p.blinkers[i]);
        }
        p
    }

    /// The parameters.
    pub fn params(&self) -> &BlinkerParams {
        &self.params
    }

    /// Rectangles in use.
    fn active(&self) -> &[Blinker] {
        &self.blinkers[..self.params.rects.clamp(1, MAX_RECTS)]
    }

    /// Each rectangle's flashes per second so far (changes / 2 / time).
    pub fn measured_rate(&self, i: usize) -> f32 {
        match self.active().get(i) {
            Some(b) if self.time > 0.0 => b.changes as f32 / 2.0 / self.time,
            _ => 0.0,
        }
    }

    /// The most complete flashes any rectangle made in one second so far.
    pub fn worst_flashes(&self) -> u32 {
        self.worst_flashes
    }

    /// The attention reward: see the crate docs.
    pub fn attention(&self) -> f32 {
        let n = self.active().len();
        let mean = (0..n)
            .map(|i| rate_score(self.measured_rate(i)))
            .sum::<f32>()
            / n as f32;
        self.contrast * mean
    }

    /// The flash-rate penalty: see [`flash_penalty`].
    pub fn flash_rate(&self) -> f32 {
        flash_penalty(self.worst_flashes)
    }

    /// The behaviour descriptors so far, in slot order (see [`Slots`]).
    pub fn descriptors(&self) -> [f32; DESCRIPTORS] {
        let n = self.active().len() as f32;
        let (rate, speed) = if self.time > 0.0 {
            (
                self.switches as f32 / 2.0 / n / self.time,
                self.travelled / n / self.time,
            )
        } else {
            (0.0, 0.0)
        };
        // Log scale over the gene's rates, like the rate gene; 0 for none.
        let blink = if rate > 0.0 {
            (rate / MIN_RATE).ln() / (MAX_RATE / MIN_RATE).ln()
        } else {
            0.0
        };
        let motion = speed / (speed + HALF_MOTION);
        let [hw, hh] = self.params.half;
        let panel = (BOUNDS.max_x - BOUNDS.min_x) * (BOUNDS.max_y - BOUNDS.min_y);
        let coverage = (n * 4.0 * hw * hh / panel).sqrt();
        let s = &*SLOTS;
        let mut out = [0.0; DESCRIPTORS];
        (out[s.blink], out[s.moving], out[s.coverage]) = (blink, motion, coverage);
        out.map(|d| {
            if d.is_finite() {
                d.clamp(0.0, 1.0)
            } else {
                0.0
            }
        })
    }

    /// Centre of rectangle `i` now, kept so the rectangle stays inside the
    /// picture.
    fn centre(&self, b: &Blinker) -> [f32; 2] {
        let p = &self.params;
        let t = self.time;
        let offset = match p.motion {
            Motion::Still => [0.0, 0.0],
            Motion::Drift => {
                // 0.05 to 0.5 sweeps a second; y a little slower, so the
                // path is a slow Lissajous rather than a diagonal.
                let f = 0.05 + 0.45 * p.speed;
                [
                    p.extent * triangle(f * t + b.wander[0]),
                    p.extent * triangle(0.71 * f * t + b.wander[1]),
                ]
            }
            Motion::Jitter => b.jolt,
            Motion::Orbit => {
                // 0.3 to 3 radians a second.
                let a = self.spin * (0.3 + 2.7 * p.speed) * t + TAU * b.wander[0];
                [p.extent * a.cos(), p.extent * a.sin()]
            }
        };
        let clamp = |v: f32, lo: f32, hi: f32, half: f32| {
            let (lo, hi) = (lo + half, hi - half);
            if lo < hi {
                v.clamp(lo, hi)
            } else {
                (lo + hi) / 2.0
            }
        };
        [
            clamp(b.home[0] + offset[0], BOUNDS.min_x, BOUNDS.max_x, p.half[0]),
            clamp(b.home[1] + offset[1], BOUNDS.min_y, BOUNDS.max_y, p.half[1]),
        ]
    }
}

// The behaviour descriptors ([`Slots::blink`], `moving` and `coverage`):
// how fast the rectangles are seen to blink, how much they move, and how
// much of the panel they cover, the three things that make one attention
// grabber look unlike another.

/// Number of behaviour descriptors.
pub const DESCRIPTORS: usize = 3;

/// The mean speed (view units a second) at which the motion descriptor is
/// one half: roughly the median speed of random blinkers that move, so that
/// drifts, orbits and jitters spread over the axis instead of crowding its
/// top.
const HALF_MOTION: f32 = 0.3;

/// Whether a rectangle with blink phase `phase` is on at time `t`.
fn is_on(p: &BlinkerParams, phase: f32, t: f32) -> bool {
    (p.rate * t + phase).rem_euclid(1.0) < p.duty
}

impl Species for Blinkers {
    type Phenotype = BlinkerPhenotype;

    fn manifest() -> Manifest {
        Manifest::new("blinkers", "Blinkers", "1.0.0")
            .explanation(
                "Flashing, shifting rectangles: candidates for attention grabbers in a \
                 graphical interface. One to four rectangles blink between an on and an off \
                 colour over a grey panel. The genes set how many there are, their size and \
                 shape, both colours, the blink rate (a quarter to twelve flashes a second, \
                 spread evenly over the octaves), the duty cycle (how long each flash stays \
                 on), how far out of step the rectangles blink, and how they move: still, \
                 drifting back and forth, jittering or orbiting, how fast and how far, and how \
                 widely their homes are spread. Both fitness functions count the flashes as \
                 they are actually shown, frame by frame. Attention rewards blinking that is \
                 noticeable but not frantic: a simple model of ours in which the eye is pulled \
                 in proportion to the on/off luminance contrast (black against white is 1) and \
                 the rate is best at 1.5 flashes a second, falling away smoothly an octave \
                 either side (0.75 or 3 flashes score 0.61, 6 flashes 0.14). Flash rate is a \
                 penalty for breaking the WCAG 2.3.1 rule of at most three flashes in any \
                 one-second period (a flash being a pair of opposing luminance changes of at \
                 least a tenth, the darker state below 0.8): the worst second's flashes above \
                 3, over 3, so 4 flashes cost 0.33 and 12 flashes 3. Colour changes too faint \
                 to be flashes count for neither.",
            )
            .declare(&SLOTS)
            .duration(5.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, seed: u64) -> Result<BlinkerPhenotype, String> {
        Ok(BlinkerPhenotype::new(
            BlinkerParams::from_genes(genes),
            seed,
        ))
    }
}

impl Phenotype for BlinkerPhenotype {
    fn step(&mut self, dt: f32) {
        self.time += dt;
        let t = self.time;
        let n = self.params.rects.clamp(1, MAX_RECTS);
        if self.params.motion == Motion::Jitter && t >= self.next_jolt {
            // 2 to 12 jumps a second.
            self.next_jolt = t + 1.0 / (2.0 + 10.0 * self.params.speed);
            let e = self.params.extent;
            for b in &mut self.blinkers[..n] {
                b.jolt = [self.rng.range(-e, e), self.rng.range(-e, e)];
            }
        }
        let visible = self.params.on != self.params.off;
        for b in &mut self.blinkers[..n] {
            let on = is_on(&self.params, b.phase, t);
            if on != b.on {
                b.on = on;
                if self.qualifies {
                    b.changes += 1;
                    b.window.push(t);
                }
                if visible {
                    self.switches += 1;
                }
            }
            b.window.expire(t);
            // Complete flashes: pairs of opposing changes in the last second.
            self.worst_flashes = self.worst_flashes.max(b.window.len as u32 / 2);
        }
        for i in 0..n {
            let c = self.centre(&self.blinkers[i]);
            let b = &mut self.blinkers[i];
            self.travelled += (c[0] - b.at[0]).hypot(c[1] - b.at[1]);
            b.at = c;
        }
    }

    fn draw(&self, out: &mut DrawList) {
        out.rect(
            [BOUNDS.min_x, BOUNDS.min_y],
            [BOUNDS.max_x, BOUNDS.max_y],
            PANEL,
        );
        let [hw, hh] = self.params.half;
        for b in self.active() {
            let [x, y] = self.centre(b);
            let color = if b.on {
                self.params.on
            } else {
                self.params.off
            };
            out.rect([x - hw, y - hh], [x + hw, y + hh], color);
        }
    }

    fn fitness(&self, terms: &mut [f32]) {
        terms[SLOTS.attention] = self.attention();
        terms[SLOTS.flash_rate] = self.flash_rate();
    }

    fn descriptor(&self, out: &mut [f32]) {
        // Already in slot order (see `descriptors`).
        out.copy_from_slice(&self.descriptors());
    }
}

export_species!(Blinkers);

#[cfg(test)]
mod tests;
