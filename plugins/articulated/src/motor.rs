//! The motor program: one sine function per joint angle (thesis section 4,
//! "Motor Control" and "Periodicity"), and appendix B's periodic series
//! generator that spreads a few genes over any number of joints.
//!
//! Every joint of a figure runs at the figure's base frequency `F`, at `F / 2`
//! or at `2 F` ([`Ratio`]), so the whole motion repeats every `2 / F`
//! seconds: "every gesture the figure makes is certain to be repeated over and
//! over again".

use std::f32::consts::TAU;

use phenotype_api::{Genes, Manifest};

/// The range of every articulated species' base frequency gene, Hz: from a
/// slow stroll to a brisk trot for a figure about a unit tall.
pub const FREQUENCY: (f32, f32) = (0.3, 1.5);

/// The base frequency (Hz) that gene `index` stands for, in [`FREQUENCY`].
pub fn base_frequency(genes: &Genes<'_>, index: usize) -> f32 {
    genes.range(index, FREQUENCY.0, FREQUENCY.1)
}

/// The doc of a base frequency gene: what `drives` (for example "every
/// joint") and the range, from [`FREQUENCY`].
pub fn base_frequency_doc(drives: &str) -> String {
    format!(
        "Base rhythm of {drives}, {} to {} swings per second",
        FREQUENCY.0, FREQUENCY.1
    )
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
}

/// One sinusoidal joint-angle motion: `amplitude * sin(2π F ratio t + phase)`
/// radians added to the joint's rest angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sine {
    /// Half the swing, radians (0: the angle stays at rest).
    pub amplitude: f32,
    /// Frequency relative to the figure's base frequency.
    pub ratio: Ratio,
    /// Phase offset, radians.
    pub phase: f32,
}

impl Sine {
    /// No motion.
    pub const STILL: Sine = Sine {
        amplitude: 0.0,
        ratio: Ratio::One,
        phase: 0.0,
    };

    /// A sine of this amplitude, ratio and phase.
    pub const fn new(amplitude: f32, ratio: Ratio, phase: f32) -> Self {
        Self {
            amplitude,
            ratio,
            phase,
        }
    }

    /// The angle offset at `t` seconds for base frequency `frequency` (Hz).
    pub fn at(&self, frequency: f32, t: f32) -> f32 {
        if self.amplitude == 0.0 {
            return 0.0;
        }
        self.amplitude * (TAU * frequency * self.ratio.factor() * t + self.phase).sin()
    }

    /// The sine and cosine of the phase, for [`Sine::at_clock`].
    pub fn phase_sin_cos(&self) -> (f32, f32) {
        self.phase.sin_cos()
    }

    /// The same as [`Sine::at`] at the instant `clock` was made for, with
    /// `phase` from [`Sine::phase_sin_cos`]: no trigonometry per joint.
    pub fn at_clock(&self, clock: &Clock, phase: (f32, f32)) -> f32 {
        let (s, c) = clock.sin_cos(self.ratio);
        self.amplitude * (s * phase.1 + c * phase.0)
    }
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
            sin_cos: Ratio::ALL.map(|r| (TAU * frequency * r.factor() * t).sin_cos()),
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

    /// Reads the five genes from index `first`: `size` an integer 1 to 8,
    /// `start` and `step` integers 0 to 7, `low` and `high` scaled onto
    /// `[lo, hi]` (low may exceed high: the series then descends).
    pub fn from_genes(genes: &Genes<'_>, first: usize, lo: f32, hi: f32) -> Self {
        Self {
            size: genes.int(first, 1, Self::SIZE_MAX) as u32,
            start: genes.int(first + 1, 0, Self::SIZE_MAX - 1) as u32,
            step: genes.int(first + 2, 0, Self::SIZE_MAX - 1) as u32,
            low: genes.range(first + 3, lo, hi),
            high: genes.range(first + 4, lo, hi),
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

/// Appends the five genes of one [`Series`] to a manifest: ids
/// `{id}-size`, `{id}-start`, `{id}-step`, `{id}-low`, `{id}-high`, labels
/// starting with `label`; `what` names the attribute the series sets and
/// `range` says what low and high span, for the sliders' tooltips.
pub fn declare_series(
    manifest: Manifest,
    id: &str,
    label: &str,
    what: &str,
    range: &str,
) -> Manifest {
    manifest
        .gene(
            &format!("{id}-size"),
            &format!("{label} size"),
            &format!(
                "Periodic series for the {what} of every joint: how many joints before the \
                 pattern repeats, 1 to 8"
            ),
        )
        .gene(
            &format!("{id}-start"),
            &format!("{label} start"),
            &format!("Periodic series for the {what}: where the counter starts, 0 to 7"),
        )
        .gene(
            &format!("{id}-step"),
            &format!("{label} step"),
            &format!(
                "Periodic series for the {what}: what the counter adds per joint, 0 to 7 \
                 (0: every joint alike)"
            ),
        )
        .gene(
            &format!("{id}-low"),
            &format!("{label} low"),
            &format!("Periodic series for the {what}: the value at a count of 0, {range}"),
        )
        .gene(
            &format!("{id}-high"),
            &format!("{label} high"),
            &format!(
                "Periodic series for the {what}: the value the count approaches at its top, \
                 {range}"
            ),
        )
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
        let mut rng = Rng::new(3);
        for _ in 0..500 {
            let genes: Vec<f32> = (0..5).map(|_| rng.unit()).collect();
            let s = Series::from_genes(&Genes::new(&genes), 0, -2.0, 2.0);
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
}
