//! The motor program: one sine function per joint angle (thesis section 4,
//! "Motor Control" and "Periodicity"), and appendix B's periodic series
//! generator that spreads a few genes over any number of joints.
//!
//! Every joint of a figure runs at the figure's base frequency `F`, at `F / 2`
//! or at `2 F` ([`Ratio`]), so the whole motion repeats every `2 / F`
//! seconds: "every gesture the figure makes is certain to be repeated over and
//! over again".
//!
//! The gene declarations ([`frequency_gene`], [`ratio_gene`],
//! [`declare_series`]) are written here once for the four species; the
//! readers ([`Ratio::from_gene`], [`Series::from_genes`]) take every range
//! from them. The trigonometry uses the `libm` crate, not the platform's
//! maths library, so a figure moves the same on every machine.

use std::f32::consts::TAU;

use glam::Vec4;
use phenotype_api::{Declarations, Gene, GeneInfo, Genes};

/// The shared default range of the base frequency gene, Hz: from a slow
/// stroll to a brisk trot for a figure about a unit tall (stick figure 2D
/// and the Vertebrates step faster: they set their own).
pub const FREQUENCY: (f32, f32) = (0.3, 1.5);

/// The base frequency gene (id `frequency`, in Hz over [`FREQUENCY`]);
/// `drives` says what it drives, for example "every joint". Read it with
/// `genes.value(i)`.
pub fn frequency_gene(drives: &str) -> GeneInfo {
    frequency_gene_over(drives, FREQUENCY)
}

/// The same over a species' own range `(min, max)`, Hz.
pub fn frequency_gene_over(drives: &str, (min, max): (f32, f32)) -> GeneInfo {
    GeneInfo::real("frequency", "Frequency", min, max)
        .unit("Hz")
        .doc(&format!("Base rhythm of {drives}: swings per second"))
}

/// The shared default of the largest joint swing, degrees either side of
/// rest (the Vertebrates and stick figure 2D's knees swing less).
pub const MAX_AMPLITUDE_DEGREES: f32 = 60.0;

/// A swing amplitude gene, 0 to [`MAX_AMPLITUDE_DEGREES`]: a bounded real
/// number in degrees (no swing and the widest swing are far apart, so it
/// does not wrap). Read it with [`Genes::radians`].
pub fn amplitude_gene(id: &str, label: &str) -> GeneInfo {
    amplitude_gene_to(id, label, MAX_AMPLITUDE_DEGREES)
}

/// The same up to a species' own widest swing, `max` degrees.
pub fn amplitude_gene_to(id: &str, label: &str, max: f32) -> GeneInfo {
    GeneInfo::real(id, label, 0.0, max).unit("°")
}

/// A phase gene: a full turn, 0 to 360 degrees, cyclic. Read it with
/// [`Genes::radians`].
pub fn phase_gene(id: &str, label: &str) -> GeneInfo {
    GeneInfo::angle(id, label, 0.0, 360.0)
}

/// A joint rhythm gene: a choice of [`Ratio`]s (half, equal, twice), each a
/// third of the stored range as the thesis' genes had it. `what` names the
/// motions it sets, for example "The joint's"; read it with
/// [`Ratio::from_gene`].
pub fn ratio_gene(id: &str, label: &str, what: &str) -> GeneInfo {
    GeneInfo::choice(id, label, &Ratio::LABELS).doc(&format!(
        "{what} rhythm: half, equal to or twice the base frequency"
    ))
}

/// A joint's frequency relative to the figure's base frequency: the thesis
/// allows only equal frequencies and ratios of 2 and 0.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ratio {
    /// Half the base frequency.
    Half,
    /// The base frequency.
    #[default]
    One,
    /// Twice the base frequency.
    Double,
}

impl Ratio {
    /// The three ratios, slowest first.
    pub const ALL: [Ratio; 3] = [Ratio::Half, Ratio::One, Ratio::Double];

    /// The choice labels of a [`ratio_gene`], in [`Ratio::ALL`] order.
    pub const LABELS: [&'static str; 3] = ["half", "equal", "twice"];

    /// The multiplier: 0.5, 1 or 2.
    pub fn factor(self) -> f32 {
        match self {
            Ratio::Half => 0.5,
            Ratio::One => 1.0,
            Ratio::Double => 2.0,
        }
    }

    /// A value in `[0, 1]` as a ratio, a third of the range each (values
    /// outside are clamped).
    pub fn from_unit(u: f32) -> Self {
        let u = if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.5
        };
        Ratio::ALL[((u * 3.0) as usize).min(2)]
    }

    /// The ratio a [`ratio_gene`] at `index` chooses (the same thirds as
    /// [`Ratio::from_unit`]).
    pub fn from_gene(genes: &Genes<'_>, index: usize) -> Self {
        Ratio::ALL[genes.choice(index).min(2)]
    }

    /// The ratio a [`ratio_gene`] declared through its handle reads.
    pub fn read(genes: &Genes<'_>, gene: Gene<usize>) -> Self {
        Ratio::ALL[genes.get(gene).min(2)]
    }
}

/// Which way a joint may swing from its rest angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Way {
    /// Either side of rest: the whole wave.
    #[default]
    Both,
    /// Only to positive angles: the negative half of the wave holds the
    /// joint at rest, as a knee that straightens and bends but never
    /// bends backwards.
    Positive,
    /// Only to negative angles (see [`Way::Positive`]).
    Negative,
}

impl Way {
    /// `angle`, limited to this way.
    fn limit(self, angle: f32) -> f32 {
        match self {
            Way::Both => angle,
            Way::Positive => angle.max(0.0),
            Way::Negative => angle.min(0.0),
        }
    }
}

/// One sinusoidal joint-angle motion: `amplitude * sin(2π F ratio t + phase)`
/// radians added to the joint's rest angle (only its half one way, for a
/// joint that swings only [`Way::Positive`] or [`Way::Negative`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sine {
    /// Half the swing, radians (0: the angle stays at rest).
    pub amplitude: f32,
    /// Frequency relative to the figure's base frequency.
    pub ratio: Ratio,
    /// Phase offset, radians.
    pub phase: f32,
    /// Which way the joint swings.
    pub way: Way,
}

impl Sine {
    /// No motion.
    pub const STILL: Sine = Sine {
        amplitude: 0.0,
        ratio: Ratio::One,
        phase: 0.0,
        way: Way::Both,
    };

    /// A sine of this amplitude, ratio and phase.
    pub const fn new(amplitude: f32, ratio: Ratio, phase: f32) -> Self {
        Self {
            amplitude,
            ratio,
            phase,
            way: Way::Both,
        }
    }

    /// The same sine, swinging only `way` from rest.
    pub const fn one_way(mut self, way: Way) -> Self {
        self.way = way;
        self
    }

    /// The angle offset at `t` seconds for base frequency `frequency` (Hz).
    pub fn at(&self, frequency: f32, t: f32) -> f32 {
        if self.amplitude == 0.0 {
            return 0.0;
        }
        self.way.limit(
            self.amplitude * libm::sinf(TAU * frequency * self.ratio.factor() * t + self.phase),
        )
    }

    /// The sine and cosine of the phase, for [`Sine::at_clock`].
    pub fn phase_sin_cos(&self) -> (f32, f32) {
        libm::sincosf(self.phase)
    }

    /// The same as [`Sine::at`] at the instant `clock` was made for, with
    /// `phase` from [`Sine::phase_sin_cos`]: no trigonometry per joint.
    pub fn at_clock(&self, clock: &Clock, phase: (f32, f32)) -> f32 {
        let (s, c) = clock.sin_cos(self.ratio);
        self.way.limit(self.amplitude * (s * phase.1 + c * phase.0))
    }
}

/// The sines and cosines of a joint's two swings (yaw and pitch, radians),
/// for the joint's rest angles turned by them: `[(sin a, cos a), (sin b,
/// cos b)]`.
///
/// Swings are at most [`MAX_AMPLITUDE_DEGREES`] either side, where a short
/// Taylor series is exact to float precision (within 3e-7). The four
/// series are evaluated side by side in one SIMD vector, far cheaper than
/// four library calls with their range reduction; larger angles take the
/// library's way. A swing of 0 gives exactly (0, 1).
pub fn swing_sin_cos(a: f32, b: f32) -> [(f32, f32); 2] {
    if a.abs() > 1.6 || b.abs() > 1.6 {
        return [libm::sincosf(a), libm::sincosf(b)];
    }
    // Lanes: sin a, cos a, sin b, cos b. Each is a polynomial in x²
    // (sine's then times x): the Taylor coefficients 1/k! with alternating
    // signs, to x¹³ for the sines and x¹² for the cosines.
    const fn k(sin: f64, cos: f64) -> Vec4 {
        Vec4::new(sin as f32, cos as f32, sin as f32, cos as f32)
    }
    const K: [Vec4; 7] = [
        k(1.0, 1.0),
        k(-1.0 / 6.0, -1.0 / 2.0),
        k(1.0 / 120.0, 1.0 / 24.0),
        k(-1.0 / 5040.0, -1.0 / 720.0),
        k(1.0 / 362_880.0, 1.0 / 40_320.0),
        k(-1.0 / 39_916_800.0, -1.0 / 3_628_800.0),
        k(1.0 / 6_227_020_800.0, 1.0 / 479_001_600.0),
    ];
    let x = Vec4::new(a, a, b, b);
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    // Estrin's scheme: the terms in pairs, computed side by side instead of
    // in one long chain.
    let p = (K[0] + x2 * K[1]) + x4 * (K[2] + x2 * K[3]) + x8 * ((K[4] + x2 * K[5]) + x4 * K[6]);
    let v = p * Vec4::new(a, 1.0, b, 1.0);
    [(v.x, v.y), (v.z, v.w)]
}

/// The three joint rhythms of a figure at one instant: the sine and cosine of
/// `2π F r t` for each ratio `r`. Every joint runs on one of them, so a step
/// computes them once and each joint's motion is `A (sin a cos φ + cos a
/// sin φ)`: the trigonometry was most of a step's cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    sin_cos: [(f32, f32); 3],
}

impl Clock {
    /// The rhythms for base frequency `frequency` (Hz) at `t` seconds.
    pub fn new(frequency: f32, t: f32) -> Self {
        Self {
            sin_cos: Ratio::ALL.map(|r| libm::sincosf(TAU * frequency * r.factor() * t)),
        }
    }

    /// The sine and cosine of the rhythm at `ratio`.
    pub fn sin_cos(&self, ratio: Ratio) -> (f32, f32) {
        self.sin_cos[match ratio {
            Ratio::Half => 0,
            Ratio::One => 1,
            Ratio::Double => 2,
        }]
    }
}

/// Appendix B's periodic series generator: five genes give a value for each
/// of any number of joints.
///
/// The thesis' pseudo-code, for joints `1..=n`:
///
/// ```text
/// number = start
/// LOOP index = 1 .. number_of_joints:
///     number = number + step
///     output[index] = low + (number MOD size) / size * (high - low)
/// ```
///
/// so the series repeats every `size / gcd(size, step)` joints: all joints
/// alike (`step` 0), alternating (`size` 2, `step` 1), waves, or irregular
/// polyrhythms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Series {
    /// The period of the counter, at least 1.
    pub size: u32,
    /// The counter's starting value.
    pub start: u32,
    /// What the counter adds per joint.
    pub step: u32,
    /// The value for a counter of 0 (mod `size`).
    pub low: f32,
    /// The value a counter of `size` would reach (never quite reached).
    pub high: f32,
}

impl Series {
    /// Genes one series takes: size, start, step, low, high.
    pub const GENES: usize = 5;

    /// The largest `size` the genes can ask for; `start` and `step` range
    /// over `0..SIZE_MAX`.
    pub const SIZE_MAX: i32 = 8;

    /// Reads the five genes a [`declare_series`] declared from index
    /// `first`: `size`, `start` and `step` as whole numbers, `low` and
    /// `high` in their declared units (low may exceed high: the series then
    /// descends).
    pub fn from_genes(genes: &Genes<'_>, first: usize) -> Self {
        Self {
            size: genes.int(first).max(1) as u32,
            start: genes.int(first + 1).max(0) as u32,
            step: genes.int(first + 2).max(0) as u32,
            low: genes.value(first + 3),
            high: genes.value(first + 4),
        }
    }

    /// The same for a series whose low and high genes are declared in
    /// degrees: its values in radians (read with [`Genes::radians`]).
    pub fn radians(genes: &Genes<'_>, first: usize) -> Self {
        Self {
            low: genes.radians(first + 3),
            high: genes.radians(first + 4),
            ..Self::from_genes(genes, first)
        }
    }

    /// Reads the five genes [`SeriesGenes::declare`] declared: `size`,
    /// `start` and `step` as whole numbers, `low` and `high` in their
    /// declared units.
    pub fn read(genes: &Genes<'_>, series: &SeriesGenes) -> Self {
        Self {
            size: genes.get(series.size).max(1) as u32,
            start: genes.get(series.start).max(0) as u32,
            step: genes.get(series.step).max(0) as u32,
            low: genes.get(series.low),
            high: genes.get(series.high),
        }
    }

    /// The same for a series whose low and high genes are declared in
    /// degrees: its values in radians (read with [`Genes::get_radians`]).
    pub fn read_radians(genes: &Genes<'_>, series: &SeriesGenes) -> Self {
        Self {
            low: genes.get_radians(series.low),
            high: genes.get_radians(series.high),
            ..Self::read(genes, series)
        }
    }

    /// The value for joint `index`, counting from 1 as the pseudo-code does.
    pub fn value(&self, index: usize) -> f32 {
        let size = u64::from(self.size.max(1));
        let number = u64::from(self.start) + index as u64 * u64::from(self.step);
        let fraction = (number % size) as f32 / size as f32;
        self.low + fraction * (self.high - self.low)
    }

    /// Writes the values for joints `1..=out.len()` into `out`.
    pub fn fill(&self, out: &mut [f32]) {
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = self.value(i + 1);
        }
    }
}

/// The handles of one [`Series`]' five genes (read them with
/// [`Series::read`] or [`Series::read_radians`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeriesGenes {
    /// The counter's period.
    pub size: Gene<i32>,
    /// The counter's starting value.
    pub start: Gene<i32>,
    /// What the counter adds per joint.
    pub step: Gene<i32>,
    /// The value at a count of 0.
    pub low: Gene<f32>,
    /// The value the count approaches at its top.
    pub high: Gene<f32>,
}

impl SeriesGenes {
    /// Declares the five genes [`declare_series`] describes, in its order.
    pub fn declare(
        d: &mut Declarations,
        id: &str,
        label: &str,
        what: &str,
        value: impl Fn(&str, &str) -> GeneInfo,
    ) -> Self {
        let [size, start, step, low, high] = declare_series(id, label, what, value);
        Self {
            size: d.gene(size),
            start: d.gene(start),
            step: d.gene(step),
            low: d.gene(low),
            high: d.gene(high),
        }
    }
}

/// The five genes of one [`Series`]: ids `{id}-size`, `{id}-start`,
/// `{id}-step`, `{id}-low`, `{id}-high`, labels starting with `label`;
/// `what` names the attribute the series sets, for the sliders' tooltips.
/// `value(id, label)` declares the low and high genes (their kind, range and
/// unit: what the series' values are); size is a whole number from 1 to
/// [`Series::SIZE_MAX`], start and step from 0 to one less.
pub fn declare_series(
    id: &str,
    label: &str,
    what: &str,
    value: impl Fn(&str, &str) -> GeneInfo,
) -> [GeneInfo; Series::GENES] {
    let counter = |part: &str, lo: i32, hi: i32, doc: &str| {
        GeneInfo::integer(&format!("{id}-{part}"), &format!("{label} {part}"), lo, hi).doc(doc)
    };
    let max = Series::SIZE_MAX;
    [
        counter(
            "size",
            1,
            max,
            &format!(
                "Periodic series for the {what} of every joint: how many joints before the \
                 pattern repeats"
            ),
        ),
        counter(
            "start",
            0,
            max - 1,
            &format!("Periodic series for the {what}: where the counter starts"),
        ),
        counter(
            "step",
            0,
            max - 1,
            &format!(
                "Periodic series for the {what}: what the counter adds per joint (0: every \
                 joint alike)"
            ),
        ),
        value(&format!("{id}-low"), &format!("{label} low")).doc(&format!(
            "Periodic series for the {what}: the value at a count of 0"
        )),
        value(&format!("{id}-high"), &format!("{label} high")).doc(&format!(
            "Periodic series for the {what}: the value the count approaches at its top"
        )),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::Rng;

    /// The pseudo-code of appendix B, transcribed line by line (its
    /// 1-based index loop kept on purpose).
    #[allow(clippy::needless_range_loop)]
    fn pseudo_code(size: u32, start: u32, step: u32, low: f32, high: f32, n: usize) -> Vec<f32> {
        let mut output = vec![0.0; n + 1];
        let mut number = start;
        for index in 1..=n {
            number += step;
            output[index] = low + (number % size) as f32 / size as f32 * (high - low);
        }
        output.remove(0);
        output
    }

    fn series(size: u32, start: u32, step: u32, low: f32, high: f32, n: usize) -> Vec<f32> {
        let s = Series {
            size,
            start,
            step,
            low,
            high,
        };
        let mut out = vec![f32::NAN; n];
        s.fill(&mut out);
        out
    }

    #[test]
    fn worked_examples_match_the_pseudo_code() {
        // A rising wave: 1, 2, 3, 0, 1, 2 (mod 4) quarters.
        assert_eq!(
            series(4, 0, 1, 0.0, 1.0, 6),
            [0.25, 0.5, 0.75, 0.0, 0.25, 0.5]
        );
        // Alternation: 2, 3, 4, 5 mod 2 = 0, 1, 0, 1 halves of the range.
        assert_eq!(series(2, 1, 1, 10.0, 20.0, 4), [10.0, 15.0, 10.0, 15.0]);
        // An irregular order: 5, 7, 9, 11, 13 mod 5 = 0, 2, 4, 1, 3.
        assert_eq!(
            series(5, 3, 2, 10.0, 20.0, 5),
            [10.0, 14.0, 18.0, 12.0, 16.0]
        );
        // Step 0: total synchrony, every joint at start mod size.
        assert_eq!(series(3, 2, 0, 0.0, 3.0, 4), [2.0, 2.0, 2.0, 2.0]);
        // Low above high: a descending series.
        assert_eq!(series(4, 0, 1, 1.0, 0.0, 4), [0.75, 0.5, 0.25, 1.0]);
        // Size 1: everything at low.
        assert_eq!(series(1, 5, 3, 0.3, 0.9, 3), [0.3, 0.3, 0.3]);
        for (size, start, step, low, high, n) in [
            (4, 0, 1, 0.0, 1.0, 6),
            (2, 1, 1, 10.0, 20.0, 4),
            (5, 3, 2, 10.0, 20.0, 5),
            (3, 2, 0, 0.0, 3.0, 4),
            (7, 6, 5, -1.0, 2.0, 30),
        ] {
            assert_eq!(
                series(size, start, step, low, high, n),
                pseudo_code(size, start, step, low, high, n)
            );
        }
    }

    #[test]
    fn random_parameters_match_the_pseudo_code_and_are_periodic() {
        let table = declare_series("s", "S", "test", |id, label| {
            GeneInfo::real(id, label, -2.0, 2.0)
        });
        let mut rng = Rng::new(3);
        for _ in 0..500 {
            let genes: Vec<f32> = (0..5).map(|_| rng.unit()).collect();
            let s = Series::from_genes(&Genes::new(&table, &genes), 0);
            assert!((1..=8).contains(&s.size) && s.start < 8 && s.step < 8);
            let n = 30;
            let ours = series(s.size, s.start, s.step, s.low, s.high, n);
            assert_eq!(ours, pseudo_code(s.size, s.start, s.step, s.low, s.high, n));
            for (i, v) in ours.iter().enumerate() {
                let (lo, hi) = (s.low.min(s.high), s.low.max(s.high));
                assert!(*v >= lo - 1e-6 && *v <= hi + 1e-6);
                if i + (s.size as usize) < n {
                    assert_eq!(*v, ours[i + s.size as usize], "period size");
                }
            }
        }
    }

    #[test]
    fn the_declared_genes_read_as_the_thirds_and_counts_they_always_were() {
        // The gene tables moved into the declarations; the same stored genes
        // must still give the same ratios and counters.
        let table: Vec<GeneInfo> = std::iter::once(ratio_gene("r", "R", "The"))
            .chain(declare_series("s", "S", "test", phase_gene))
            .collect();
        let mut rng = Rng::new(8);
        for _ in 0..2000 {
            let values: Vec<f32> = (0..6).map(|_| rng.unit()).collect();
            let genes = Genes::new(&table, &values);
            assert_eq!(Ratio::from_gene(&genes, 0), Ratio::from_unit(values[0]));
            let s = Series::radians(&genes, 1);
            let old_int = |u: f32, lo: u32, hi: u32| {
                let span = (hi - lo + 1) as f32;
                lo + ((u * span).floor() as u32).min(hi - lo)
            };
            assert_eq!(s.size, old_int(values[1], 1, 8));
            assert_eq!(s.start, old_int(values[2], 0, 7));
            assert_eq!(s.step, old_int(values[3], 0, 7));
            assert_eq!(s.low, TAU * values[4]);
            assert_eq!(s.high, TAU * values[5]);
        }
        assert_eq!(table[0].choices.len(), 3);
        let f = frequency_gene("every joint");
        assert_eq!((f.min, f.max, f.unit.as_str()), (0.3, 1.5, "Hz"));
    }

    #[test]
    fn ratios_and_sines_keep_the_motion_periodic() {
        assert_eq!(Ratio::from_unit(0.0), Ratio::Half);
        assert_eq!(Ratio::from_unit(0.5), Ratio::One);
        assert_eq!(Ratio::from_unit(1.0), Ratio::Double);
        assert_eq!(Ratio::from_unit(f32::NAN), Ratio::One);
        let f = 1.25;
        let period = 2.0 / f;
        for ratio in Ratio::ALL {
            let s = Sine::new(0.7, ratio, 1.1);
            for k in 0..20 {
                let t = k as f32 * 0.173;
                assert!((s.at(f, t) - s.at(f, t + period)).abs() < 1e-4);
                assert!(s.at(f, t).abs() <= 0.7 + 1e-6);
            }
        }
        assert_eq!(Sine::STILL.at(3.0, 0.4), 0.0);
        // The clock gives the same motion without per-joint trigonometry.
        for (i, r) in Ratio::ALL.into_iter().enumerate() {
            let s = Sine::new(0.6, r, 0.9 + i as f32);
            for k in 0..50 {
                let t = k as f32 * 0.037;
                let by_clock = s.at_clock(&Clock::new(1.3, t), s.phase_sin_cos());
                assert!((by_clock - s.at(1.3, t)).abs() < 1e-5, "{r:?} {t}");
            }
        }
    }

    #[test]
    fn a_swing_has_the_library_sine_and_cosine() {
        let close = |(s, c): (f32, f32), x: f32| {
            let (ls, lc) = libm::sincosf(x);
            assert!(
                (s - ls).abs() < 3e-7 && (c - lc).abs() < 3e-7,
                "{x}: {s} {c}"
            );
        };
        // Each lane over the series' whole range, the other lane elsewhere.
        for k in -1600..=1600 {
            let x = k as f32 * 0.001;
            let [a, b] = swing_sin_cos(x, 0.7);
            close(a, x);
            close(b, 0.7);
            let [a, b] = swing_sin_cos(-0.3, x);
            close(a, -0.3);
            close(b, x);
        }
        // Beyond it, both lanes take the library's way.
        for x in [1.7f32, -2.5, 3.1] {
            let [a, b] = swing_sin_cos(x, 0.2);
            close(a, x);
            close(b, 0.2);
        }
        assert_eq!(swing_sin_cos(0.0, 0.0), [(0.0, 1.0); 2]);
    }
}
