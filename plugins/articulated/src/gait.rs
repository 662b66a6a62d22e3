//! How a figure's feet meet the ground: the gait measures an animator
//! looks at first.
//!
//! A walker *steps*: each foot is planted (down, not moving) while it
//! carries the body, then lifts and swings forward. A figure that travels
//! with its feet sliding along the ground *skates* (foot skate, the artifact
//! motion editors clean up with foot-plant constraints). [`Gait`] follows
//! every foot of the plan ([`Plan::feet`]) through the evaluation:
//!
//! - a foot is *down* from when it comes within [`DOWN`] of the ground
//!   until it rises above [`LIFT`] (the gap is hysteresis, so a foot that
//!   shivers at the ground does not count as stepping); rising above `LIFT`
//!   is a *lift-off*. (The ground is flat at height 0, the lowest a foot
//!   can get.)
//! - its *duty factor* is the share of the time it is down;
//! - its *slip* is the horizontal distance it moves while down: 0 for a
//!   planted foot, about the figure's travel for one that skates;
//! - it is *stepping* when it lifts off at least [`STEP_RATE`] times a
//!   second (5 in a 10 s evaluation);
//! - *drag* is the share of the time any other node (a knee, the backbone,
//!   a tail, the head) lies on the ground: a figure that scoots on its
//!   tail or walks on its knees drags;
//! - *heading*, for a figure with a front ([`Plan::front`]), is the share
//!   of its travel that goes within 45° of the way it faces, measured over
//!   windows of [`HEADING_WINDOW`] so a stride's sway does not count (out
//!   of at least [`HEADING_PATH`] units, so shivering in place earns none).
//!
//! The most recent stances are kept as footprints ([`Print`]: where a foot
//! came down and where it lifted), which the figure draws on the ground:
//! planted feet leave dots, skating feet streaks.

use glam::{Vec2, Vec3};

use crate::plan::Plan;

/// A foot in the air comes down when it gets closer to the ground than
/// this (units).
pub const DOWN: f32 = 0.01;

/// A foot that is down lifts off when it rises above this (units): a foot
/// is down while within 0.02 of the ground, and must come back below
/// [`DOWN`] to be down again.
pub const LIFT: f32 = 0.02;

/// A node other than a foot that is lower than this (units) drags.
pub const DRAG: f32 = 0.02;

/// A foot steps when it lifts off at least this many times a second.
pub const STEP_RATE: f64 = 0.5;

/// The heading is judged over windows of this many seconds.
pub const HEADING_WINDOW: f64 = 0.5;

/// Travel within this angle (radians) of the way the figure faces is
/// head-first.
pub const HEADING_CONE: f32 = std::f32::consts::FRAC_PI_4;

/// The heading's share is out of at least this many units of travel.
pub const HEADING_PATH: f64 = 1.0;

/// How many footprints are kept (the oldest go first).
pub const PRINTS: usize = 48;

/// One foot's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Foot {
    /// The foot's node.
    pub node: usize,
    down: bool,
    touched: bool,
    lift_offs: u32,
    down_time: f64,
    slip: f64,
    /// Where it was (x, z) at the last step.
    at: Vec2,
    /// The footprint of the stance it is in, when down.
    print: Option<usize>,
}

impl Foot {
    fn new(node: usize) -> Self {
        Self {
            node,
            down: false,
            touched: false,
            lift_offs: 0,
            down_time: 0.0,
            slip: 0.0,
            at: Vec2::ZERO,
            print: None,
        }
    }

    /// Whether it is down now.
    pub fn is_down(&self) -> bool {
        self.down
    }

    /// Whether it was ever down.
    pub fn touched(&self) -> bool {
        self.touched
    }

    /// How many times it lifted off.
    pub fn lift_offs(&self) -> u32 {
        self.lift_offs
    }

    /// Horizontal distance it moved while down, units.
    pub fn slip(&self) -> f32 {
        self.slip as f32
    }
}

/// A footprint: one stance of one foot, world (x, z) from where it came
/// down to where it was last seen down (or lifted off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Print {
    /// Index of the foot in [`Gait::feet`].
    pub foot: usize,
    /// Where it came down.
    pub from: Vec2,
    /// Where it is, or where it lifted off.
    pub to: Vec2,
}

/// Accumulates the gait measures while a figure moves, with no allocation
/// per step.
#[derive(Debug, Clone, PartialEq)]
pub struct Gait {
    feet: Vec<Foot>,
    /// Nodes that are not feet.
    others: Vec<usize>,
    front: Option<(usize, usize)>,
    time: f64,
    drag_time: f64,
    /// The heading window: seconds in it, centre of mass at its start, the
    /// sum of the facing directions seen in it.
    window: f64,
    window_start: Option<Vec2>,
    facing: Vec2,
    head_first: f64,
    path: f64,
    prints: Vec<Print>,
    next_print: usize,
}

/// The horizontal part of a world point.
fn flat(p: Vec3) -> Vec2 {
    Vec2::new(p.x, p.z)
}

impl Gait {
    /// Nothing observed yet, for a figure of `plan`.
    pub fn new(plan: &Plan) -> Self {
        let feet: Vec<usize> = plan.feet();
        let others = (0..plan.node_count())
            .filter(|n| !feet.contains(n))
            .collect();
        Self {
            feet: feet.into_iter().map(Foot::new).collect(),
            others,
            front: plan.front(),
            time: 0.0,
            drag_time: 0.0,
            window: 0.0,
            window_start: None,
            facing: Vec2::ZERO,
            head_first: 0.0,
            path: 0.0,
            prints: Vec::with_capacity(PRINTS),
            next_print: 0,
        }
    }

    /// Forgets what was observed (the feet stay).
    pub fn restart(&mut self) {
        for f in &mut self.feet {
            *f = Foot::new(f.node);
        }
        self.prints.clear();
        self.time = 0.0;
        self.drag_time = 0.0;
        self.window = 0.0;
        self.window_start = None;
        self.facing = Vec2::ZERO;
        self.head_first = 0.0;
        self.path = 0.0;
        self.next_print = 0;
    }

    /// Records `h` seconds with the figure's nodes (world) at `nodes` and
    /// its centre of mass at `centre`.
    pub fn observe(&mut self, nodes: &[Vec3], centre: Vec3, h: f32) {
        let h = f64::from(h);
        self.time += h;
        for i in 0..self.feet.len() {
            let Some(&p) = nodes.get(self.feet[i].node) else {
                continue;
            };
            let at = flat(p);
            let was_down = self.feet[i].down;
            let down = if was_down { p.y <= LIFT } else { p.y < DOWN };
            let foot = &mut self.feet[i];
            if was_down && down {
                foot.slip += f64::from(at.distance(foot.at));
                foot.down_time += h;
            } else if was_down {
                foot.lift_offs += 1;
            }
            foot.at = at;
            foot.down = down;
            match (was_down, down) {
                (false, true) => {
                    foot.touched = true;
                    foot.down_time += h;
                    foot.print = Some(self.next_print);
                    let print = Print {
                        foot: i,
                        from: at,
                        to: at,
                    };
                    if self.prints.len() < PRINTS {
                        self.prints.push(print);
                    } else {
                        // The stance that owned this slot no longer has one.
                        let slot = self.next_print;
                        for other in &mut self.feet {
                            if other.print == Some(slot) {
                                other.print = None;
                            }
                        }
                        self.feet[i].print = Some(slot);
                        self.prints[slot] = print;
                    }
                    self.next_print = (self.next_print + 1) % PRINTS;
                }
                (true, true) => {
                    if let Some(slot) = self.feet[i].print {
                        self.prints[slot].to = at;
                    }
                }
                (true, false) => self.feet[i].print = None,
                (false, false) => {}
            }
        }
        if self
            .others
            .iter()
            .any(|&n| nodes.get(n).is_some_and(|p| p.y < DRAG))
        {
            self.drag_time += h;
        }
        if let Some((back, front)) = self.front {
            if let (Some(&b), Some(&f)) = (nodes.get(back), nodes.get(front)) {
                let facing = flat(f - b).normalize_or_zero();
                let c = flat(centre);
                let start = *self.window_start.get_or_insert(c);
                self.facing += facing;
                self.window += h;
                if self.window >= HEADING_WINDOW * 0.999 {
                    let moved = c - start;
                    let distance = moved.length();
                    self.path += f64::from(distance);
                    if distance > 0.0 && self.facing.length() > 0.0 {
                        let cos = moved.dot(self.facing) / (distance * self.facing.length());
                        if cos >= libm::cosf(HEADING_CONE) {
                            self.head_first += f64::from(distance);
                        }
                    }
                    self.window = 0.0;
                    self.window_start = Some(c);
                    self.facing = Vec2::ZERO;
                }
            }
        }
    }

    /// The feet, in node order.
    pub fn feet(&self) -> &[Foot] {
        &self.feet
    }

    /// Seconds observed.
    pub fn time(&self) -> f32 {
        self.time as f32
    }

    /// Foot `i`'s duty factor: the share of the time it was down.
    pub fn duty(&self, i: usize) -> f32 {
        match self.feet.get(i) {
            Some(f) if self.time > 0.0 => (f.down_time / self.time) as f32,
            _ => 0.0,
        }
    }

    /// Whether foot `i` steps (lifts off at least [`STEP_RATE`] times a
    /// second).
    pub fn stepping(&self, i: usize) -> bool {
        self.feet
            .get(i)
            .is_some_and(|f| self.time > 0.0 && f64::from(f.lift_offs) >= STEP_RATE * self.time)
    }

    /// The feet that touched the ground.
    fn grounded(&self) -> impl Iterator<Item = (usize, &Foot)> {
        self.feet.iter().enumerate().filter(|(_, f)| f.touched)
    }

    /// Median slip (units) of the feet that touched the ground (the mean of
    /// the middle two for an even count); 0 if none did.
    pub fn median_slip(&self) -> f32 {
        let mut slips: Vec<f64> = self.grounded().map(|(_, f)| f.slip).collect();
        if slips.is_empty() {
            return 0.0;
        }
        slips.sort_by(f64::total_cmp);
        let m = slips.len() / 2;
        let median = if slips.len() % 2 == 1 {
            slips[m]
        } else {
            0.5 * (slips[m - 1] + slips[m])
        };
        median as f32
    }

    /// The share of the feet that touched the ground that step; 0 if none
    /// did.
    pub fn stepping_share(&self) -> f32 {
        let (n, stepping) = self.grounded().fold((0usize, 0usize), |(n, s), (i, _)| {
            (n + 1, s + usize::from(self.stepping(i)))
        });
        if n == 0 {
            0.0
        } else {
            stepping as f32 / n as f32
        }
    }

    /// The share of the time a node that is not a foot lay on the ground.
    pub fn drag(&self) -> f32 {
        if self.time > 0.0 {
            (self.drag_time / self.time) as f32
        } else {
            0.0
        }
    }

    /// For a figure with a front: the share of its travel (over whole
    /// [`HEADING_WINDOW`]s) that went within [`HEADING_CONE`] of the way it
    /// faced, 0 to 1, out of at least [`HEADING_PATH`] units: a figure that
    /// only shivers in place cannot earn it by shivering forwards (it did,
    /// as soon as the heading was weighted). `None` without a front.
    pub fn heading(&self) -> Option<f32> {
        self.front?;
        Some((self.head_first / self.path.max(HEADING_PATH)) as f32)
    }

    /// The kept footprints, oldest first.
    pub fn prints(&self) -> impl Iterator<Item = &Print> {
        let (newer, older) = if self.prints.len() < PRINTS {
            (&self.prints[..], &self.prints[..0])
        } else {
            let (a, b) = self.prints.split_at(self.next_print);
            (a, b)
        };
        older.iter().chain(newer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{Dim, Limb};
    use std::f32::consts::FRAC_PI_2;

    /// A biped: a torso up (head at its top), two legs down.
    fn biped() -> Plan {
        let mut p = Plan::new(Dim::Planar, 1.0);
        let torso = p.add(Limb::new(None, 0.5, 0.0, FRAC_PI_2)).unwrap();
        p.add(Limb::new(None, 0.8, 0.0, -FRAC_PI_2)).unwrap();
        p.add(Limb::new(None, 0.8, 0.0, -FRAC_PI_2)).unwrap();
        p.set_head(p.end_node(torso)).unwrap();
        p
    }

    /// Nodes of the biped: root at `x` 0.8 up, head above, feet at `a` and
    /// `b` (x, height).
    fn pose(x: f32, a: (f32, f32), b: (f32, f32)) -> [Vec3; 4] {
        [
            Vec3::new(x, 0.8, 0.0),
            Vec3::new(x, 1.3, 0.0),
            Vec3::new(a.0, a.1, 0.0),
            Vec3::new(b.0, b.1, 0.0),
        ]
    }

    #[test]
    fn a_planted_foot_does_not_slip_and_a_skating_one_does() {
        let plan = biped();
        let mut g = Gait::new(&plan);
        assert_eq!(g.feet().iter().map(|f| f.node).collect::<Vec<_>>(), [2, 3]);
        // Two seconds: foot 2 skates along under the body; foot 3 steps,
        // planted for half a second, in the air for the other half.
        let h = 0.01;
        let mut planted = 0.0;
        for k in 0..200 {
            let t = k as f32 * h;
            let x = 0.5 * t;
            let phase = (k / 50) % 2;
            let b = if phase == 0 {
                (planted, 0.0)
            } else {
                planted = x + 0.2;
                (x, 0.1)
            };
            g.observe(&pose(x, (x, 0.0), b), Vec3::new(x, 0.8, 0.0), h);
        }
        let (skater, stepper) = (&g.feet()[0], &g.feet()[1]);
        assert!((skater.slip() - 0.995).abs() < 1e-3, "{}", skater.slip());
        assert_eq!(skater.lift_offs(), 0);
        assert!(stepper.slip() < 1e-6, "{}", stepper.slip());
        assert_eq!(stepper.lift_offs(), 2);
        assert!((g.duty(0) - 1.0).abs() < 1e-6);
        assert!((g.duty(1) - 0.5).abs() < 1e-6, "{}", g.duty(1));
        assert!(!g.stepping(0) && g.stepping(1));
        assert_eq!(g.stepping_share(), 0.5);
        assert!((g.median_slip() - 0.4975).abs() < 1e-3);
        assert_eq!(g.drag(), 0.0);
        assert_eq!(g.heading(), None);
        // Footprints: one streak for the skater, a dot per stance for the
        // stepper.
        let prints: Vec<_> = g.prints().copied().collect();
        assert_eq!(prints.iter().filter(|p| p.foot == 0).count(), 1);
        assert!(prints
            .iter()
            .filter(|p| p.foot == 1)
            .all(|p| p.from == p.to));
        assert_eq!(prints.iter().filter(|p| p.foot == 1).count(), 2);
        g.restart();
        assert_eq!(
            (g.median_slip(), g.drag(), g.prints().count()),
            (0.0, 0.0, 0)
        );
    }

    #[test]
    fn hysteresis_keeps_a_shivering_foot_down() {
        let mut g = Gait::new(&biped());
        for k in 0..100 {
            let y = if k % 2 == 0 { 0.0 } else { 0.015 };
            g.observe(&pose(0.0, (0.0, y), (0.0, 0.5)), Vec3::ZERO, 0.01);
        }
        assert_eq!(g.feet()[0].lift_offs(), 0);
        assert!(g.feet()[0].touched() && !g.feet()[1].touched());
        // Only the foot that touched counts.
        assert_eq!(g.stepping_share(), 0.0);
        assert_eq!(g.median_slip(), 0.0);
    }

    #[test]
    fn knees_and_heads_on_the_ground_drag() {
        let mut g = Gait::new(&biped());
        for k in 0..10 {
            let mut nodes = pose(0.0, (0.0, 0.0), (0.0, 0.0));
            if k < 3 {
                nodes[1].y = 0.0;
            }
            g.observe(&nodes, Vec3::ZERO, 0.1);
        }
        assert!((g.drag() - 0.3).abs() < 1e-6, "{}", g.drag());
    }

    #[test]
    fn heading_counts_travel_the_way_the_figure_faces() {
        // Facing +x (from node 0 to the head, node 1, laid forward).
        let mut plan = Plan::new(Dim::Spatial, 1.0);
        plan.add(Limb::new(None, 0.5, 0.0, 0.0)).unwrap();
        plan.add(Limb::new(None, 0.5, FRAC_PI_2, -0.5)).unwrap();
        plan.set_head(1).unwrap();
        plan.set_front(0, 1).unwrap();
        let mut g = Gait::new(&plan);
        assert_eq!(g.heading(), Some(0.0));
        // A shiver forwards and back earns a little, not all.
        let mut shiver = Gait::new(&plan);
        for k in 0..200 {
            let x = if (k / 50) % 2 == 0 { 0.01 } else { 0.0 };
            let c = Vec3::new(x, 0.0, 0.0);
            shiver.observe(&[c, c + Vec3::X * 0.5, c + Vec3::Z * 0.5], c, 0.01);
        }
        assert!(
            shiver.heading().is_some_and(|h| h < 0.05),
            "{:?}",
            shiver.heading()
        );
        // Two seconds forward, then one sideways (along +z).
        let h = 0.01;
        let mut c = Vec3::ZERO;
        for k in 0..300 {
            c += if k < 200 {
                Vec3::new(0.01, 0.0, 0.0)
            } else {
                Vec3::new(0.0, 0.0, 0.01)
            };
            let nodes = [c, c + Vec3::X * 0.5, c + Vec3::Z * 0.5];
            g.observe(&nodes, c, h);
        }
        let heading = g.heading().unwrap();
        assert!((heading - 2.0 / 3.0).abs() < 0.02, "{heading}");
    }

    #[test]
    fn old_footprints_give_way_to_new() {
        let mut g = Gait::new(&biped());
        for k in 0..(2 * PRINTS + 5) {
            // Foot 2 comes down once per two steps, a little further on.
            let x = k as f32;
            let y = if k % 2 == 0 { 0.0 } else { 0.1 };
            g.observe(&pose(x, (x, y), (0.0, 0.5)), Vec3::ZERO, 0.1);
        }
        let prints: Vec<_> = g.prints().collect();
        assert_eq!(prints.len(), PRINTS);
        assert!(prints.windows(2).all(|w| w[0].from.x < w[1].from.x));
        assert_eq!(
            prints.last().map(|p| p.from.x),
            Some(2.0 * PRINTS as f32 + 4.0)
        );
    }
}
