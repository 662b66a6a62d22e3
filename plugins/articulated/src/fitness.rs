//! The fitness functions every articulated species shares: the thesis' five
//! (section 4, "The Darwin Level"), the three gait terms that tell a walker
//! that steps from one that skates or drags (see [`crate::gait`]), and the
//! heading of a figure with a front; their bookkeeping, and the manifest
//! entries that declare them and the two motion scanning genes.

use std::f32::consts::TAU;

use glam::Vec3;
use phenotype_api::{Declarations, FitnessInfo, Manifest, Term};

/// Fitness term indices, in manifest order.
pub mod term {
    /// `travel`: reward, horizontal distance from start to end.
    pub const TRAVEL: usize = 0;
    /// `head-up`: reward, mean head height over the figure's reach.
    pub const HEAD_UP: usize = 1;
    /// `gesture`: reward, how well the head followed the user's stroke.
    pub const GESTURE: usize = 2;
    /// `flip`: penalty, accumulated angular velocity of the body, in turns.
    pub const FLIP: usize = 3;
    /// `head-bump`: penalty, number of head contacts with the ground.
    pub const HEAD_BUMP: usize = 4;
    /// `foot-slip`: penalty, the median over the feet that touched the
    /// ground of the distance each slid while down, units.
    pub const FOOT_SLIP: usize = 5;
    /// `drag`: penalty, share of the time a part that is not a foot lay on
    /// the ground.
    pub const DRAG: usize = 6;
    /// `stepping`: reward, share of the feet that step.
    pub const STEPPING: usize = 7;
    /// Number of terms every articulated species declares (the length of
    /// its weights).
    pub const COUNT: usize = 8;
    /// `heading`: reward, share of the travel that went the way the figure
    /// faces; declared only by species whose figures have a front
    /// ([`super::declare_front`]).
    pub const HEADING: usize = 8;
    /// Number of terms with the heading.
    pub const ALL: usize = 9;
}

/// The terms' stable ids, in manifest order (the heading's last).
pub const IDS: [&str; term::ALL] = [
    "travel",
    "head-up",
    "gesture",
    "flip",
    "head-bump",
    "foot-slip",
    "drag",
    "stepping",
    "heading",
];

/// The shared baseline of the weights: travel drives plain `cet evolve`
/// towards locomotion and a drawn gesture counts as much; a turn of the
/// whole body costs as much as a unit of travel; head bumps cost a little.
/// Every species sets its own flip weight on top of it (3 to 5: at 1 their
/// winners rolled), so a walker's rocking costs a little and a roller's
/// rolling a lot, while the user can still breed tumblers by lowering it.
///
/// The gait terms weigh 0 here. Weighted (foot slip 1, so that a skater's
/// travel is worth nothing; drag 2; stepping 1) under the default physics
/// they breed figures that step but barely travel in 30 generations; every
/// articulated species weighs them with feet that grip (`Params::planted`),
/// and all but stick figure 2D count them from [`WALKER_TRAVEL`] (the gait
/// report, `cargo run --release -p cet-e2e --bin gait-report`, measures
/// it). Users can weigh them in.
pub const DEFAULT_WEIGHTS: [f32; term::COUNT] = [1.0, 0.0, 1.0, 1.0, 0.05, 0.0, 0.0, 0.0];

/// A walker's travel, units in 10 s: issue 22's target for a population's
/// mean, and the travel from which the species that judge the gait from a
/// travel ([`crate::Figure::gait_judged_from`]) count its terms in full.
pub const WALKER_TRAVEL: f32 = 3.0;

/// The head counts as touching the ground below this height.
pub const HEAD_TOUCH: f32 = 0.02;

/// After a bump the head must rise above this height before another counts,
/// so one contact that jitters is one bump.
pub const HEAD_REARM: f32 = 0.1;

/// The two motion scanning genes' ids.
pub const SCAN_GENE_IDS: [&str; 2] = crate::gesture::Scan::GENE_IDS;

/// The paragraph about fitness and scanning that every species' explanation
/// ends with.
pub const EXPLANATION: &str = "Its fitness functions can drive automatic evolution. Travel \
    rewards the horizontal distance between where a figure starts and where it is at the end of \
    the evaluation: it breeds walkers, crawlers, hoppers and rollers. Head up rewards keeping the \
    head high (its mean height over the figure's reach). Gesture rewards a head whose motion \
    follows the stroke you draw: by its shape (the head moving as the stroke does, in time with \
    it, anywhere in the view), by its direction and speed, or by its distance from a point moving \
    along the stroke. Flip penalises rotation of the whole body (turns accumulated over the \
    evaluation), and head bump penalises every time the head hits the ground. Three judge the \
    feet: foot slip penalises feet that slide along the ground while down (skating), drag \
    penalises knees, body or head lying on the ground, and stepping rewards feet that lift off \
    again and again; the footprints on the ground show them, a dot where a foot planted, a red \
    streak where it slid. A figure with a front also has heading, which rewards travelling the \
    way it faces. The last two genes are the motion scanning genes: Scan delay sets when \
    the gesture starts being read (0 to 4 seconds after it is set) and Scan rate how fast it is \
    read (half to twice the pace it was drawn at), so a figure whose head does the right thing \
    later, or slower, can still match. The physics is qualitative: gravity, momentum, friction \
    and damping act on a body that only its own joints can bend; the ground changes only its \
    overall velocity and spin.";

/// The shared fitness functions (all but the heading) with these default
/// weights (usually [`DEFAULT_WEIGHTS`]), in [`term`] order: the one place
/// they are written, for [`declare_fitness`] and [`declare_terms`] alike.
pub fn infos(w: [f32; term::COUNT]) -> [FitnessInfo; term::COUNT] {
    [
        FitnessInfo::reward(
            IDS[term::TRAVEL],
            "Travel",
            w[term::TRAVEL],
            "Horizontal distance of the centre of mass from start to end, in units (a figure is \
             about one unit tall)",
        ),
        FitnessInfo::reward(
            IDS[term::HEAD_UP],
            "Head up",
            w[term::HEAD_UP],
            "Mean height of the head over the evaluation, divided by the figure's reach: 0 to 1",
        ),
        FitnessInfo::reward(
            IDS[term::GESTURE],
            "Gesture",
            w[term::GESTURE],
            "How well the head's motion follows the drawn gesture, 0 to 1; 0 without a gesture",
        ),
        FitnessInfo::penalty(
            IDS[term::FLIP],
            "Flip",
            w[term::FLIP],
            "Accumulated angular velocity of the body: turns of rotation over the evaluation",
        ),
        FitnessInfo::penalty(
            IDS[term::HEAD_BUMP],
            "Head bump",
            w[term::HEAD_BUMP],
            "Number of times the head hit the ground",
        ),
        FitnessInfo::penalty(
            IDS[term::FOOT_SLIP],
            "Foot slip",
            w[term::FOOT_SLIP],
            "How far the feet slid along the ground while they were down (the median over the \
             feet that touched it), in units: 0 for feet that plant and step, about the travel \
             for feet that skate",
        ),
        FitnessInfo::penalty(
            IDS[term::DRAG],
            "Drag",
            w[term::DRAG],
            "Share of the time a part that is not a foot (a knee, the body, a tail, the head) lay \
             on the ground: 0 to 1",
        ),
        FitnessInfo::reward(
            IDS[term::STEPPING],
            "Stepping",
            w[term::STEPPING],
            "Share of the feet that step: that lift off the ground at least once every two \
             seconds, 0 to 1",
        ),
    ]
}

/// Appends the shared fitness functions (all but the heading) with these
/// default weights (usually [`DEFAULT_WEIGHTS`]): the older, positional
/// way (see [`declare_terms`]).
pub fn declare_fitness(manifest: Manifest, w: [f32; term::COUNT]) -> Manifest {
    infos(w).into_iter().fold(manifest, Manifest::fitness)
}

/// Declares the shared fitness functions (all but the heading) with these
/// default weights, returning each one's slot, in [`term`] order.
pub fn declare_terms(d: &mut Declarations, w: [f32; term::COUNT]) -> [Term; term::COUNT] {
    infos(w).map(|info| d.term(info))
}

/// The heading reward with this default weight.
pub fn heading_info(weight: f32) -> FitnessInfo {
    FitnessInfo::reward(
        IDS[term::HEADING],
        "Heading",
        weight,
        "Share of the travel that went the way the figure faces (within 45 degrees of it), \
         0 to 1",
    )
}

/// Appends the heading reward with this default weight, for a species
/// whose figures have a front (every plan it builds calls
/// [`crate::Plan::set_front`]). Call it after [`declare_fitness`] (or
/// [`crate::declare_figure`]): it is the last term.
pub fn declare_front(manifest: Manifest, weight: f32) -> Manifest {
    manifest.fitness(heading_info(weight))
}

/// Appends the two motion scanning genes (read them with
/// [`crate::Scan::from_genes`]).
pub fn declare_scan_genes(manifest: Manifest) -> Manifest {
    manifest.genes(crate::gesture::Scan::genes())
}

/// Measures travel, head height, rotation and head bumps while a figure
/// moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracker {
    start: Vec3,
    now: Vec3,
    reach: f32,
    time: f64,
    head_height: f64,
    rotation: f64,
    bumps: u32,
    armed: bool,
}

impl Tracker {
    /// Starts measuring from centre of mass `start` with the head at `head`.
    /// `reach` (the longest path from the head through the body) normalises
    /// the head height.
    pub fn new(start: Vec3, head: Vec3, reach: f32) -> Self {
        Self {
            start,
            now: start,
            reach: reach.max(1e-6),
            time: 0.0,
            head_height: 0.0,
            rotation: 0.0,
            bumps: 0,
            // A head that starts on the ground has not bumped into it.
            armed: head.y > HEAD_REARM,
        }
    }

    /// Records `h` seconds with the centre of mass at `position`, the body
    /// turning at `omega` (rad/s) and the head (world) at `head`.
    pub fn observe(&mut self, position: Vec3, omega: Vec3, head: Vec3, h: f32) {
        self.now = position;
        self.time += f64::from(h);
        self.head_height += f64::from(head.y.max(0.0) * h);
        self.rotation += f64::from(omega.length() * h);
        if head.y < HEAD_TOUCH {
            if self.armed {
                self.bumps += 1;
                self.armed = false;
            }
        } else if head.y > HEAD_REARM {
            self.armed = true;
        }
    }

    /// Horizontal distance from the start.
    pub fn travel(&self) -> f32 {
        let d = self.now - self.start;
        (d.x * d.x + d.z * d.z).sqrt()
    }

    /// Mean head height over the reach, 0 to 1 (0 before the first step).
    pub fn head_up(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        ((self.head_height / self.time) as f32 / self.reach).clamp(0.0, 1.0)
    }

    /// Accumulated rotation, in turns.
    pub fn flip(&self) -> f32 {
        (self.rotation / f64::from(TAU)) as f32
    }

    /// Number of head contacts with the ground.
    pub fn head_bumps(&self) -> u32 {
        self.bumps
    }

    /// Seconds observed.
    pub fn time(&self) -> f32 {
        self.time as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tracker_measures_what_each_term_says() {
        let mut t = Tracker::new(Vec3::new(1.0, 0.5, 2.0), Vec3::new(0.0, 0.8, 0.0), 2.0);
        let h = 0.01;
        // One second: the head bobs down to the ground twice (with jitter
        // near the ground counting once), the body turns at one turn/s.
        for k in 0..100 {
            let phase = k as f32 / 100.0;
            let head_y = if (20..30).contains(&k) || (60..70).contains(&k) {
                if k % 2 == 0 {
                    0.0
                } else {
                    0.03
                }
            } else {
                1.0
            };
            t.observe(
                Vec3::new(1.0 + 3.0 * phase, 0.5, 2.0 + 4.0 * phase),
                Vec3::new(0.0, 0.0, TAU),
                Vec3::new(0.0, head_y, 0.0),
                h,
            );
        }
        assert_eq!(t.head_bumps(), 2);
        assert!((t.flip() - 1.0).abs() < 1e-4);
        assert!((t.travel() - 5.0 * 0.99).abs() < 1e-3, "{}", t.travel());
        let mean = (80.0 * 1.0 + 10.0 * 0.03) / 100.0;
        assert!((t.head_up() - mean / 2.0).abs() < 1e-4, "{}", t.head_up());
    }

    #[test]
    fn a_head_starting_on_the_ground_is_not_a_bump() {
        let mut t = Tracker::new(Vec3::ZERO, Vec3::ZERO, 1.0);
        t.observe(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 0.1);
        assert_eq!(t.head_bumps(), 0);
        t.observe(Vec3::ZERO, Vec3::ZERO, Vec3::new(0.0, 0.5, 0.0), 0.1);
        t.observe(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 0.1);
        assert_eq!(t.head_bumps(), 1);
    }

    #[test]
    fn manifest_entries_have_the_agreed_ids() {
        let m = declare_scan_genes(declare_fitness(
            phenotype_api::Manifest::new("x", "X", "1.0.0")
                .gene(phenotype_api::GeneInfo::real("a", "A", 0.0, 1.0).doc("a")),
            DEFAULT_WEIGHTS,
        ));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, IDS[..term::COUNT]);
        let fronted = declare_front(m.clone(), 2.0);
        assert_eq!(fronted.fitness[term::HEADING].id.as_str(), "heading");
        assert_eq!(fronted.validate(), Ok(()));
        assert_eq!(m.fitness[term::TRAVEL].sense.sign(), Some(1.0));
        assert_eq!(m.fitness[term::FLIP].sense.sign(), Some(-1.0));
        assert_eq!(m.fitness[term::HEAD_BUMP].sense.sign(), Some(-1.0));
        assert_eq!(m.fitness[term::FOOT_SLIP].sense.sign(), Some(-1.0));
        assert_eq!(m.fitness[term::DRAG].sense.sign(), Some(-1.0));
        assert_eq!(m.fitness[term::STEPPING].sense.sign(), Some(1.0));
        assert_eq!(m.genes[1].id.as_str(), "scan-delay");
        assert_eq!(m.genes[2].id.as_str(), "scan-rate");
        assert_eq!(m.validate(), Ok(()));
    }
}
