//! The behaviour descriptors every articulated species reports
//! (`Phenotype::descriptor`), for quality-diversity search: four numbers in
//! `[0, 1]` that tell walkers from crawlers, hoppers and limpers.
//!
//! - front feet down: the fraction of the time any of the front feet touched
//!   the ground;
//! - hind feet down: the same for the hind feet;
//! - head height: the head's mean height over the figure's reach (as the
//!   head-up fitness term measures it);
//! - airborne: the fraction of the time no point of the figure touched the
//!   ground (hopping, bouncing).
//!
//! The feet are the plan's ([`Plan::feet`]: unless the species names them,
//! its extremities other than the head), in the rest shape ordered from the
//! front (+x) back: the front half are the front feet, the rest the hind
//! ones. A biped's front foot is the leg that stands forward at rest; a
//! Vertebrate's front feet are its foremost limbs' tips (its tail is not a
//! foot); a figure with one foot has only a front foot.

use glam::Vec3;
use phenotype_api::{Declarations, Descriptor, Manifest};

use crate::fitness::Tracker;
use crate::kinematics::Pose;
use crate::plan::Plan;

/// Descriptor indices, in manifest order.
pub mod index {
    /// `front-feet`: fraction of the time a front foot touched the ground.
    pub const FRONT_FEET: usize = 0;
    /// `hind-feet`: fraction of the time a hind foot touched the ground.
    pub const HIND_FEET: usize = 1;
    /// `head-height`: mean head height over the figure's reach.
    pub const HEAD_HEIGHT: usize = 2;
    /// `airborne`: fraction of the time nothing touched the ground.
    pub const AIRBORNE: usize = 3;
    /// Number of descriptors.
    pub const COUNT: usize = 4;
}

/// The descriptors' stable ids, in manifest order.
pub const IDS: [&str; index::COUNT] = ["front-feet", "hind-feet", "head-height", "airborne"];

/// A point lower than this (units) touches the ground: a little above the
/// physics' contact margin, so a foot resting on the ground always counts.
pub const TOUCH: f32 = 0.01;

/// The four descriptors (id, label, doc), in [`index`] order: the one
/// place they are written, for [`declare_descriptors`] and [`declare_slots`]
/// alike.
pub fn infos() -> [(&'static str, &'static str, &'static str); index::COUNT] {
    [
        (
            IDS[index::FRONT_FEET],
            "Front feet down",
            "Fraction of the time a front foot touched the ground: 0 never (it crawled on its \
             body or flew), 1 always",
        ),
        (
            IDS[index::HIND_FEET],
            "Hind feet down",
            "Fraction of the time a hind foot touched the ground: 0 never, 1 always (0 too for a \
             figure with no hind feet)",
        ),
        (
            IDS[index::HEAD_HEIGHT],
            "Head height",
            "Mean height of the head over the figure's reach: 0 head on the ground, 1 held as \
             high as the body allows",
        ),
        (
            IDS[index::AIRBORNE],
            "Airborne",
            "Fraction of the time no part of the figure touched the ground: 0 always grounded, \
             higher for hoppers and bouncers",
        ),
    ]
}

/// Appends the four descriptors (and so `Capabilities::DESCRIPTORS`): the
/// older, positional way (see [`declare_slots`]).
pub fn declare_descriptors(manifest: Manifest) -> Manifest {
    infos()
        .into_iter()
        .fold(manifest, |m, (id, label, doc)| m.descriptor(id, label, doc))
}

/// Declares the four descriptors, returning each one's slot, in [`index`]
/// order.
pub fn declare_slots(d: &mut Declarations) -> [Descriptor; index::COUNT] {
    infos().map(|(id, label, doc)| d.descriptor(id, label, doc))
}

/// The front and hind feet of `plan` (see the module doc), as nodes.
pub fn feet(plan: &Plan) -> (Vec<usize>, Vec<usize>) {
    let rest = Pose::new(&plan.still());
    // Forward first; positions a rounding error apart (mirror twins) count
    // as level, and then the earlier node comes first.
    let forward = |n: usize| -(rest.nodes()[n].x * 1e4).round() as i64;
    let mut extremities = plan.feet();
    extremities.sort_by_key(|&n| (forward(n), n));
    let hind = extremities.split_off(extremities.len().div_ceil(2));
    (extremities, hind)
}

/// Accumulates the descriptors while a figure moves, with no allocation
/// per step.
#[derive(Debug, Clone, PartialEq)]
pub struct Behaviour {
    front: Vec<usize>,
    hind: Vec<usize>,
    time: f64,
    front_down: f64,
    hind_down: f64,
    airborne: f64,
}

impl Behaviour {
    /// Nothing observed yet, for a figure of `plan`.
    pub fn new(plan: &Plan) -> Self {
        let (front, hind) = feet(plan);
        Self {
            front,
            hind,
            time: 0.0,
            front_down: 0.0,
            hind_down: 0.0,
            airborne: 0.0,
        }
    }

    /// Forgets what was observed (the feet stay).
    pub fn restart(&mut self) {
        self.time = 0.0;
        self.front_down = 0.0;
        self.hind_down = 0.0;
        self.airborne = 0.0;
    }

    /// The front feet and the hind feet, as nodes.
    pub fn feet(&self) -> (&[usize], &[usize]) {
        (&self.front, &self.hind)
    }

    /// Records `h` seconds with the figure's nodes (world) at `nodes`.
    pub fn observe(&mut self, nodes: &[Vec3], h: f32) {
        let h = f64::from(h);
        let down = |feet: &[usize]| {
            feet.iter()
                .any(|&n| nodes.get(n).is_some_and(|p| p.y < TOUCH))
        };
        self.time += h;
        if down(&self.front) {
            self.front_down += h;
        }
        if down(&self.hind) {
            self.hind_down += h;
        }
        if nodes.iter().all(|p| p.y >= TOUCH) {
            self.airborne += h;
        }
    }

    /// The four descriptors in [`index`] order, each in `[0, 1]` (all 0
    /// before the first step); `tracker` gives the head height.
    pub fn values(&self, tracker: &Tracker) -> [f32; index::COUNT] {
        let share = |t: f64| {
            if self.time > 0.0 {
                (t / self.time) as f32
            } else {
                0.0
            }
        };
        let mut d = [0.0; index::COUNT];
        d[index::FRONT_FEET] = share(self.front_down);
        d[index::HIND_FEET] = share(self.hind_down);
        d[index::HEAD_HEIGHT] = tracker.head_up();
        d[index::AIRBORNE] = share(self.airborne);
        d.map(|v| {
            if v.is_finite() {
                v.clamp(0.0, 1.0)
            } else {
                0.0
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{Dim, Limb};
    use std::f32::consts::FRAC_PI_2;

    #[test]
    fn feet_are_the_extremities_front_first() {
        // A torso up from the root (the head at its top), a leg forward and
        // one back, and an arm on the torso pointing forward.
        let mut p = Plan::new(Dim::Planar, 1.0);
        let torso = p.add(Limb::new(None, 0.5, 0.0, FRAC_PI_2)).unwrap();
        p.add(Limb::new(None, 0.8, 0.0, -FRAC_PI_2 - 0.3)).unwrap();
        p.add(Limb::new(None, 0.8, 0.0, -FRAC_PI_2 + 0.3)).unwrap();
        p.add(Limb::new(Some(torso), 0.4, 0.0, -FRAC_PI_2 + 0.1))
            .unwrap();
        p.set_head(p.end_node(torso)).unwrap();
        // Extremities: the back leg's foot (node 2), the front leg's (3) and
        // the hand (4, the furthest forward). The head is not a foot.
        let (front, hind) = feet(&p);
        assert_eq!((front, hind), (vec![4, 3], vec![2]));
        // One extremity besides the head: a front foot only.
        let mut stick = Plan::new(Dim::Planar, 1.0);
        stick.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        stick.set_head(1).unwrap();
        assert_eq!(feet(&stick), (vec![0], vec![]));
    }

    #[test]
    fn the_shares_add_up_to_what_was_seen() {
        let mut p = Plan::new(Dim::Planar, 1.0);
        p.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        p.add(Limb::new(None, 1.0, 0.0, 3.0)).unwrap();
        let mut b = Behaviour::new(&p);
        let tracker = Tracker::new(Vec3::ZERO, Vec3::ZERO, 1.0);
        assert_eq!(b.values(&tracker), [0.0; index::COUNT]);
        let (front, hind) = (b.feet().0[0], b.feet().1[0]);
        let mut nodes = [Vec3::splat(0.5); 3];
        // A quarter of the time in the air, half on the front foot alone,
        // a quarter on both feet.
        for (front_y, hind_y) in [(0.5, 0.5), (0.0, 0.5), (0.0, 0.0), (0.0, 0.5)] {
            nodes[front].y = front_y;
            nodes[hind].y = hind_y;
            b.observe(&nodes, 0.25);
        }
        let d = b.values(&tracker);
        assert_eq!(d[index::FRONT_FEET], 0.75);
        assert_eq!(d[index::HIND_FEET], 0.25);
        assert_eq!(d[index::AIRBORNE], 0.25);
        b.restart();
        assert_eq!(b.values(&tracker)[index::FRONT_FEET], 0.0);
    }
}
