//! The gesture reward (thesis section 4, "Gesturing" and "Read my
//! Motion...Now!"): how well a figure's head trajectory matches the stroke
//! the user drew.
//!
//! The stroke is read by a point moving along it. Two *motion scanning genes*
//! set when that reading starts (a delay after the gesture is set) and how
//! fast the point moves (a rate: 2 reads a two-second stroke in one second),
//! so figures whose head motion resembles the stroke, but later or at another
//! pace, can still be recognised. Three comparisons:
//!
//! - [`GestureAlgorithm::ABSOLUTE_DISTANCE`]: the head against the moving
//!   point, distances accumulated; reported as `1 / (1 + mean distance /
//!   scale)`, so 1 is a perfect match and it falls with distance;
//! - [`GestureAlgorithm::DIRECTION_SPEED`]: every [`SAMPLE`] seconds, the
//!   head's velocity against the moving point's velocity: their agreement in
//!   direction (1 to 0 for 0 to 180 degrees apart) times their agreement in
//!   speed (`1 - |a - b| / (a + b)`), averaged over the samples. Where it
//!   happens does not matter: a match at a distance counts.
//! - [`GestureAlgorithm::SHAPE`], the default for strokes drawn now: the
//!   head's path against the moving point's, each about its own mean point
//!   (the root mean square of their difference, less its mean), over the
//!   stroke's own spread about its mean: reported as `exp(-(rms difference /
//!   rms spread)²)`, so 1 is the stroke's motion exactly, a head held still
//!   scores `1/e` (0.37) and one that moves against the stroke less. Its
//!   population mean rises in 20 generations where direction-and-speed's
//!   barely did (gait report: 1.2 to 7 times, against 1.1 to 1.3):
//!   velocities sampled every [`SAMPLE`] are mostly the jolts of a gait, and
//!   the absolute distance asks a figure to be where the stroke was drawn,
//!   which a sweep across the view starting a step away never is. (A rise
//!   is not yet a match: against a small bobbing stroke, populations that
//!   learn to hold the head still rise too.)
//!
//! Each is multiplied by the fraction of the stroke that was read before
//! the evaluation ended, so a figure cannot score by having only an instant
//! of the gesture read. With no gesture the reward is 0.

use glam::Vec2;
use phenotype_api::{Declarations, Gene, GeneInfo, Genes, Gesture, GestureAlgorithm, Point3};

/// Seconds between the velocity samples of the direction/speed comparison:
/// long enough to smooth out the jolt of a single ground contact.
pub const SAMPLE: f32 = 0.1;

/// The longest delay the scan-delay gene can ask for, seconds.
pub const MAX_DELAY: f32 = 4.0;

/// The scan rate spans `[1 / MAX_RATE, MAX_RATE]`, evenly on a log scale.
pub const MAX_RATE: f32 = 2.0;

/// The smallest stroke spread the shape comparison divides by, in scales.
const SHAPE_FLOOR: f32 = 0.05;

/// Below this speed (in scales per second) a motion has no direction.
const STILL: f32 = 0.05;

/// The two motion scanning genes' values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scan {
    /// Seconds between the gesture being set and its reading starting.
    pub delay: f32,
    /// Seconds of stroke read per second of simulation.
    pub rate: f32,
}

impl Default for Scan {
    /// Read at once, at the pace it was drawn.
    fn default() -> Self {
        Self {
            delay: 0.0,
            rate: 1.0,
        }
    }
}

impl Scan {
    /// The two motion scanning genes' ids.
    pub const GENE_IDS: [&'static str; 2] = ["scan-delay", "scan-rate"];

    /// The two motion scanning genes, delay then rate (read them with
    /// [`Scan::from_genes`]).
    ///
    /// The rate is on a log scale: half the pace at one end, twice at the
    /// other, the pace it was drawn at in the middle.
    pub fn genes() -> [GeneInfo; 2] {
        [
            GeneInfo::real(Self::GENE_IDS[0], "Scan delay", 0.0, MAX_DELAY)
                .unit("s")
                .doc("When the gesture starts being read, after it is set"),
            GeneInfo::logarithmic(Self::GENE_IDS[1], "Scan rate", 1.0 / MAX_RATE, MAX_RATE)
                .unit("×")
                .doc(
                    "How fast the gesture is read, relative to the pace it was drawn at (the \
                     middle of the slider is the same pace)",
                ),
        ]
    }

    /// Reads the scan-delay gene at `first` and the scan-rate gene after it
    /// (the older, positional way: see [`Scan::read`]).
    pub fn from_genes(genes: &Genes<'_>, first: usize) -> Self {
        Self {
            delay: genes.value(first),
            rate: genes.value(first + 1),
        }
    }

    /// Declares the two motion scanning genes, delay then rate, and returns
    /// their handles.
    pub fn declare(d: &mut Declarations) -> ScanGenes {
        let [delay, rate] = Self::genes();
        ScanGenes {
            delay: d.gene(delay),
            rate: d.gene(rate),
        }
    }

    /// Reads the two motion scanning genes [`Scan::declare`] declared.
    pub fn read(genes: &Genes<'_>, scan: &ScanGenes) -> Self {
        Self {
            delay: genes.get(scan.delay),
            rate: genes.get(scan.rate),
        }
    }
}

/// The handles of the two motion scanning genes (see [`Scan::declare`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanGenes {
    /// When the gesture starts being read, seconds.
    pub delay: Gene<f32>,
    /// How fast it is read, relative to the pace it was drawn at.
    pub rate: Gene<f32>,
}

/// Compares a tracked point with a gesture as the figure moves.
#[derive(Debug, Clone)]
pub struct GestureScorer {
    gesture: Option<Gesture>,
    scan: Scan,
    scale: f32,
    clock: f32,
    scanned: f32,
    distance: f64,
    weight: f64,
    anchor: Option<(Vec2, Vec2, f32)>,
    difference: f64,
    samples: u32,
    shape: ShapeSums,
}

/// Time-weighted sums of the head-minus-stroke difference `d` and of the
/// stroke `s` as read, for [`GestureAlgorithm::SHAPE`]: each path's spread
/// about its mean is `E|x|² - |E x|²`, so one pass suffices.
#[derive(Debug, Clone, Copy, Default)]
struct ShapeSums {
    weight: f64,
    d: [f64; 2],
    dd: f64,
    s: [f64; 2],
    ss: f64,
}

impl ShapeSums {
    fn add(&mut self, d: Vec2, s: Vec2, h: f32) {
        let (d, s, h) = (d.as_dvec2(), s.as_dvec2(), f64::from(h));
        self.weight += h;
        self.d[0] += d.x * h;
        self.d[1] += d.y * h;
        self.dd += d.length_squared() * h;
        self.s[0] += s.x * h;
        self.s[1] += s.y * h;
        self.ss += s.length_squared() * h;
    }

    /// The spread (root mean square about the mean) of the sums `x`, `xx`.
    fn spread(&self, x: [f64; 2], xx: f64) -> f64 {
        let w = self.weight;
        let mean2 = (x[0] / w).powi(2) + (x[1] / w).powi(2);
        (xx / w - mean2).max(0.0).sqrt()
    }

    /// `exp(-(spread of d / spread of s)²)`, 0 when nothing was read. A
    /// stroke that barely moves (a tap) is measured against a spread of at
    /// least `floor`, so its ratio cannot explode.
    fn matched(&self, floor: f64) -> f32 {
        if self.weight <= 0.0 {
            return 0.0;
        }
        let difference = self.spread(self.d, self.dd);
        let stroke = self.spread(self.s, self.ss).max(floor);
        (-(difference / stroke).powi(2)).exp() as f32
    }
}

impl GestureScorer {
    /// A scorer with no gesture yet. `scale` is the distance (in view units)
    /// at which the absolute comparison gives 0.5.
    pub fn new(scan: Scan, scale: f32) -> Self {
        Self {
            gesture: None,
            scan,
            scale: scale.max(1e-6),
            clock: 0.0,
            scanned: 0.0,
            distance: 0.0,
            weight: 0.0,
            anchor: None,
            difference: 0.0,
            samples: 0,
            shape: ShapeSums::default(),
        }
    }

    /// Takes a copy of `gesture` and starts over: the delay counts from now.
    /// A stroke of fewer than two points, or with a point that is not
    /// finite, is ignored (the reward is then 0).
    pub fn set(&mut self, gesture: &Gesture) {
        let usable = gesture.points.len() >= 2
            && gesture
                .points
                .iter()
                .all(|p| p.x.is_finite() && p.y.is_finite() && p.t.is_finite())
            && [gesture.origin, gesture.right, gesture.up]
                .iter()
                .all(Point3::is_finite);
        *self = Self::new(self.scan, self.scale);
        self.gesture = usable.then(|| gesture.clone());
    }

    /// Whether a gesture is set.
    pub fn has_gesture(&self) -> bool {
        self.gesture.is_some()
    }

    /// Advances `h` seconds with the tracked point at `point` (where the
    /// figure judges its gesture, `Figure::head_for_gesture`: the world in
    /// 3D, the ground in 2D; the gesture projects it onto its plane).
    pub fn observe(&mut self, point: Point3, h: f32) {
        let Some(g) = &self.gesture else {
            return;
        };
        self.clock += h;
        let tau = (self.clock - self.scan.delay) * self.scan.rate;
        let duration = g.duration();
        // A small tolerance so the stroke's last sample is read.
        if tau < 0.0 || tau > duration + 0.5 * h * self.scan.rate {
            return;
        }
        let tau = tau.min(duration);
        let Some((sx, sy)) = g.at(tau) else {
            return;
        };
        let (hx, hy) = g.project(point);
        let (head, stroke) = (Vec2::new(hx, hy), Vec2::new(sx, sy));
        self.scanned = self.scanned.max(tau);
        if g.algorithm == GestureAlgorithm::SHAPE {
            self.shape.add(head - stroke, stroke, h);
        } else if g.algorithm == GestureAlgorithm::DIRECTION_SPEED {
            match self.anchor {
                None => self.anchor = Some((head, stroke, self.clock)),
                Some((h0, s0, c0)) => {
                    let dt = self.clock - c0;
                    if dt >= SAMPLE * 0.999 {
                        let diff = difference((head - h0) / dt, (stroke - s0) / dt, self.scale);
                        self.difference += f64::from(diff);
                        self.samples += 1;
                        self.anchor = Some((head, stroke, self.clock));
                    }
                }
            }
        } else {
            // ABSOLUTE_DISTANCE, and any comparison this version does not know.
            self.distance += f64::from(head.distance(stroke) * h);
            self.weight += f64::from(h);
        }
    }

    /// The reward so far, 0 to 1.
    pub fn score(&self) -> f32 {
        let Some(g) = &self.gesture else {
            return 0.0;
        };
        let duration = g.duration();
        let coverage = if duration > 0.0 {
            (self.scanned / duration).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let matched = if g.algorithm == GestureAlgorithm::SHAPE {
            self.shape.matched(f64::from(SHAPE_FLOOR * self.scale))
        } else if g.algorithm == GestureAlgorithm::DIRECTION_SPEED {
            if self.samples == 0 {
                return 0.0;
            }
            1.0 - (self.difference / f64::from(self.samples)) as f32
        } else {
            if self.weight <= 0.0 {
                return 0.0;
            }
            let mean = (self.distance / self.weight) as f32;
            1.0 / (1.0 + mean / self.scale)
        };
        (matched * coverage).clamp(0.0, 1.0)
    }
}

/// How different two velocities are, 0 (same) to 1: one minus the product
/// of their agreement in direction and in speed, so that matching only one
/// of the two earns little.
fn difference(head: Vec2, stroke: Vec2, scale: f32) -> f32 {
    let (a, b) = (head.length(), stroke.length());
    let speed = if a + b > 1e-9 {
        (a - b).abs() / (a + b)
    } else {
        0.0
    };
    let still = STILL * scale;
    let direction = match (a > still, b > still) {
        (true, true) => {
            libm::atan2f(head.perp_dot(stroke), head.dot(stroke)).abs() / std::f32::consts::PI
        }
        (false, false) => 0.0,
        _ => 1.0,
    };
    1.0 - (1.0 - speed) * (1.0 - direction)
}

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::GesturePoint;

    const H: f32 = 1.0 / 120.0;

    /// A stroke: a two-second arc, sampled 20 times a second.
    fn arc(algorithm: GestureAlgorithm) -> Gesture {
        Gesture::on_plane(
            (0..=40).map(|i| {
                let t = i as f32 * 0.05;
                GesturePoint {
                    x: -1.0 + t,
                    y: 1.0 + 0.5 * (t * 2.0).sin(),
                    t,
                }
            }),
            algorithm,
        )
    }

    /// Scores a head path `f(t)` over `seconds`.
    fn score(scan: Scan, g: &Gesture, seconds: f32, f: impl Fn(f32) -> (f32, f32)) -> f32 {
        let mut s = GestureScorer::new(scan, 0.5);
        s.set(g);
        let mut t = 0.0;
        for _ in 0..(seconds / H).round() as usize {
            t += H;
            let (x, y) = f(t);
            s.observe(Point3::new(x, y, 0.0), H);
        }
        s.score()
    }

    fn follow(t: f32) -> (f32, f32) {
        let t = t.min(2.0);
        (-1.0 + t, 1.0 + 0.5 * (t * 2.0).sin())
    }

    #[test]
    fn a_head_on_the_stroke_beats_one_that_is_not() {
        let g = arc(GestureAlgorithm::ABSOLUTE_DISTANCE);
        let on = score(Scan::default(), &g, 3.0, follow);
        let still = score(Scan::default(), &g, 3.0, |_| (0.0, 0.0));
        let near = score(Scan::default(), &g, 3.0, |t| {
            let (x, y) = follow(t);
            (x, y + 0.3)
        });
        assert!(on > 0.98, "{on}");
        assert!(near < on && near > still, "{on} {near} {still}");
        assert!((near - 1.0 / 1.6).abs() < 0.02, "{near}");
    }

    /// The scores of the stroke traced far away, of a still head and of the
    /// stroke traced backwards.
    fn far_still_backwards(g: &Gesture) -> (f32, f32, f32) {
        let far = score(Scan::default(), g, 3.0, |t| {
            let (x, y) = follow(t);
            (x + 5.0, y - 3.0)
        });
        let still = score(Scan::default(), g, 3.0, |_| (0.2, 0.3));
        let backwards = score(Scan::default(), g, 3.0, |t| {
            let (x, y) = follow(t);
            (-x, -y)
        });
        (far, still, backwards)
    }

    #[test]
    fn direction_and_speed_match_at_a_distance() {
        let g = arc(GestureAlgorithm::DIRECTION_SPEED);
        let (far, still, backwards) = far_still_backwards(&g);
        let slow = score(Scan::default(), &g, 3.0, |t| follow(t * 0.5));
        assert!(far > 0.97, "{far}");
        assert!(still < 0.55, "{still}");
        assert!(backwards < 0.2, "{backwards}");
        assert!(slow < far && slow > backwards, "{slow}");
        // The absolute comparison does not forgive the distance.
        let g_abs = arc(GestureAlgorithm::ABSOLUTE_DISTANCE);
        let far_abs = score(Scan::default(), &g_abs, 3.0, |t| {
            let (x, y) = follow(t);
            (x + 5.0, y - 3.0)
        });
        assert!(far_abs < 0.1, "{far_abs}");
    }

    #[test]
    fn the_shape_matches_anywhere_but_only_in_time() {
        let g = arc(GestureAlgorithm::SHAPE);
        let (far, still, backwards) = far_still_backwards(&g);
        // The same path a second late: the shape, out of time.
        let late = score(Scan::default(), &g, 3.0, |t| follow((t - 1.0).max(0.0)));
        assert!(far > 0.99, "{far}");
        assert!((still - (-1.0f32).exp()).abs() < 0.01, "{still}");
        assert!(backwards < 0.05, "{backwards}");
        assert!(late < 0.8 && late > backwards, "{late}");
        // The scanning genes put it back in time.
        let scan = Scan {
            delay: 1.0,
            rate: 1.0,
        };
        let rescanned = score(scan, &g, 4.0, |t| follow((t - 1.0).max(0.0)));
        assert!(rescanned > 0.99, "{rescanned}");
    }

    #[test]
    fn the_scanning_genes_let_late_and_slow_motion_match() {
        let g = arc(GestureAlgorithm::ABSOLUTE_DISTANCE);
        // The head traces the stroke one second late and at half the pace.
        let late_slow = |t: f32| follow(((t - 1.0) * 0.5).max(0.0));
        let plain = score(Scan::default(), &g, 6.0, late_slow);
        let scanned = score(
            Scan {
                delay: 1.0,
                rate: 0.5,
            },
            &g,
            6.0,
            late_slow,
        );
        assert!(scanned > 0.98, "{scanned}");
        assert!(plain < 0.9, "{plain}");
        // Genes: delay 0..4 s, rate 0.5..2 with 1 in the middle.
        let table = Scan::genes();
        let s = Scan::from_genes(&Genes::new(&table, &[0.25, 0.5]), 0);
        assert_eq!(s.delay, 1.0);
        assert!((s.rate - 1.0).abs() < 1e-6);
        let s = Scan::from_genes(&Genes::new(&table, &[1.0, 0.0]), 0);
        assert_eq!(s.delay, MAX_DELAY);
        assert!((s.rate - 0.5).abs() < 1e-6);
        assert!((Scan::from_genes(&Genes::new(&table, &[0.0, 1.0]), 0).rate - 2.0).abs() < 1e-6);
        // The declared ends are the rates the ends of the gene give.
        assert_eq!((table[1].min, table[1].max), (0.5, 2.0));
    }

    #[test]
    fn no_gesture_or_an_unread_one_scores_nothing() {
        let mut s = GestureScorer::new(Scan::default(), 0.5);
        s.observe(Point3::new(0.0, 0.0, 0.0), H);
        assert_eq!(s.score(), 0.0);
        assert!(!s.has_gesture());
        // Read for only half of the stroke: half the reward at most.
        let g = arc(GestureAlgorithm::ABSOLUTE_DISTANCE);
        let half = score(Scan::default(), &g, 1.0, follow);
        assert!(half > 0.45 && half <= 0.51, "{half}");
        // Too late to read at all.
        let never = score(
            Scan {
                delay: 4.0,
                rate: 1.0,
            },
            &g,
            3.0,
            follow,
        );
        assert_eq!(never, 0.0);
        // A one-point stroke is no gesture.
        let mut s = GestureScorer::new(Scan::default(), 0.5);
        s.set(&Gesture::on_plane(
            [GesturePoint {
                x: 0.0,
                y: 0.0,
                t: 0.0,
            }],
            GestureAlgorithm::ABSOLUTE_DISTANCE,
        ));
        assert!(!s.has_gesture());
    }

    #[test]
    fn a_space_figure_is_projected_onto_the_gesture_plane() {
        // The stroke was drawn on a side view: the plane's x is world z.
        let mut g = arc(GestureAlgorithm::ABSOLUTE_DISTANCE);
        g.right = Point3::new(0.0, 0.0, 1.0);
        let mut s = GestureScorer::new(Scan::default(), 0.5);
        s.set(&g);
        let mut t = 0.0;
        for _ in 0..360 {
            t += H;
            let (x, y) = follow(t);
            // World x is off the plane and free; z carries the stroke's x.
            s.observe(Point3::new(7.0 * t, y, x), H);
        }
        assert!(s.score() > 0.98, "{}", s.score());
    }
}
