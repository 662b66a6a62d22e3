//! Forward kinematics: joint angles at a time to node positions in the body
//! frame, in 2D and 3D with the same code.
//!
//! Positions are relative to the figure's centre of mass (limbs are uniform
//! rods whose mass is their length), so changing the shape never moves the
//! centre of mass: internal motion alone cannot make a figure travel, only
//! pushing against the ground can.

use glam::{Quat, Vec3};

use crate::motor::Clock;
use crate::plan::{Dim, Limb, Plan};

/// A limb's joint angles (yaw, pitch) at the instant of `clock`, rest angle
/// plus motion; `phases` are its (yaw, pitch) motions' phase sines and
/// cosines. Yaw is always 0 in 2D.
pub fn joint_angles(limb: &Limb, dim: Dim, clock: &Clock, phases: [(f32, f32); 2]) -> (f32, f32) {
    let pitch = limb.pitch + limb.pitch_motion.at_clock(clock, phases[1]);
    let yaw = match dim {
        Dim::Planar => 0.0,
        Dim::Spatial => limb.yaw + limb.yaw_motion.at_clock(clock, phases[0]),
    };
    (yaw, pitch)
}

/// The shape of a figure at one instant, in its body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    nodes: Vec<Vec3>,
    frames: Vec<Quat>,
    root: Vec3,
    /// Per limb, the (yaw, pitch) motions' phase sines and cosines.
    phases: Vec<[(f32, f32); 2]>,
}

impl Pose {
    /// The pose of `plan` at time 0. Its buffers are sized once, here;
    /// [`Pose::solve`] reuses them.
    pub fn new(plan: &Plan) -> Self {
        let mut pose = Self {
            nodes: vec![Vec3::ZERO; plan.node_count()],
            frames: vec![Quat::IDENTITY; plan.limbs().len()],
            root: Vec3::ZERO,
            phases: plan
                .limbs()
                .iter()
                .map(|l| [l.yaw_motion.phase_sin_cos(), l.pitch_motion.phase_sin_cos()])
                .collect(),
        };
        pose.solve(plan, 0.0);
        pose
    }

    /// Recomputes every node for time `t` (seconds), without allocating.
    /// `plan` must be the plan this pose was made for.
    pub fn solve(&mut self, plan: &Plan, t: f32) {
        let dim = plan.dim();
        let clock = Clock::new(plan.frequency(), t);
        if let Some(root) = self.nodes.first_mut() {
            *root = Vec3::ZERO;
        }
        for (i, limb) in plan.limbs().iter().enumerate() {
            let phases = self.phases.get(i).copied().unwrap_or_default();
            let (yaw, pitch) = joint_angles(limb, dim, &clock, phases);
            let parent = limb
                .parent
                .and_then(|p| self.frames.get(p).copied())
                .unwrap_or(Quat::IDENTITY);
            // Hierarchical: a child's frame is its parent's frame turned by
            // the child's own joint, so a turning joint carries its subtree.
            let frame = match dim {
                Dim::Planar => parent * Quat::from_rotation_z(pitch),
                Dim::Spatial => parent * Quat::from_rotation_y(yaw) * Quat::from_rotation_z(pitch),
            };
            let start = self
                .nodes
                .get(plan.start_node(i))
                .copied()
                .unwrap_or(Vec3::ZERO);
            let mut end = start + frame * Vec3::new(limb.length, 0.0, 0.0);
            if dim == Dim::Planar {
                end.z = 0.0;
            }
            if let Some(f) = self.frames.get_mut(i) {
                *f = frame;
            }
            if let Some(n) = self.nodes.get_mut(i + 1) {
                *n = end;
            }
        }
        let mut com = Vec3::ZERO;
        let mut mass = 0.0;
        for (i, limb) in plan.limbs().iter().enumerate() {
            let a = self.nodes[plan.start_node(i)];
            let b = self.nodes[plan.end_node(i)];
            com += (a + b) * (0.5 * limb.length);
            mass += limb.length;
        }
        if mass > 0.0 {
            com /= mass;
        }
        for n in &mut self.nodes {
            *n -= com;
        }
        self.root = -com;
    }

    /// Every node, relative to the centre of mass, in the body frame.
    pub fn nodes(&self) -> &[Vec3] {
        &self.nodes
    }

    /// The root node, relative to the centre of mass.
    pub fn root(&self) -> Vec3 {
        self.root
    }

    /// Limb `i`'s frame (its direction is the frame's x axis), body frame.
    pub fn frame(&self, i: usize) -> Quat {
        self.frames.get(i).copied().unwrap_or(Quat::IDENTITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::{Ratio, Sine};
    use std::f32::consts::FRAC_PI_2;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn a_bent_elbow_carries_everything_beyond_it() {
        let mut p = Plan::new(Dim::Planar, 1.0);
        let upper = p.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        let fore = p.add(Limb::new(Some(upper), 1.0, 0.0, FRAC_PI_2)).unwrap();
        p.add(Limb::new(Some(fore), 1.0, 0.0, FRAC_PI_2)).unwrap();
        let pose = Pose::new(&p);
        let at = |n: usize| pose.nodes()[n] - pose.root();
        assert!(close(at(0), Vec3::ZERO));
        assert!(close(at(1), Vec3::new(1.0, 0.0, 0.0)));
        assert!(close(at(2), Vec3::new(1.0, 1.0, 0.0)));
        // Two quarter turns stack: the hand points back along -x.
        assert!(close(at(3), Vec3::new(0.0, 1.0, 0.0)));
        // Centre of mass: mean of the three rod midpoints.
        let com =
            (Vec3::new(0.5, 0.0, 0.0) + Vec3::new(1.0, 0.5, 0.0) + Vec3::new(0.5, 1.0, 0.0)) / 3.0;
        assert!(close(pose.root(), -com));
        assert!(pose.nodes().iter().all(|n| n.z == 0.0));
    }

    #[test]
    fn yaw_then_pitch_in_3d() {
        let mut p = Plan::new(Dim::Spatial, 1.0);
        // Yaw a quarter turn about y (x goes to -z), then pitch up 45 degrees.
        p.add(Limb::new(None, 2.0, FRAC_PI_2, FRAC_PI_2 / 2.0))
            .unwrap();
        let pose = Pose::new(&p);
        let tip = pose.nodes()[1] - pose.root();
        let s = 2.0 * std::f32::consts::FRAC_1_SQRT_2;
        assert!(close(tip, Vec3::new(0.0, s, -s)), "{tip:?}");
        // The same limb in 2D ignores the yaw.
        let mut q = Plan::new(Dim::Planar, 1.0);
        q.add(Limb::new(None, 2.0, FRAC_PI_2, FRAC_PI_2 / 2.0))
            .unwrap();
        let flat = Pose::new(&q);
        assert!(close(flat.nodes()[1] - flat.root(), Vec3::new(s, s, 0.0)));
    }

    #[test]
    fn motion_changes_the_shape_but_not_the_centre_of_mass() {
        let mut p = Plan::new(Dim::Spatial, 1.0);
        let a = p.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        p.add(
            Limb::new(Some(a), 0.7, 0.3, 0.2)
                .pitching(Sine::new(0.8, Ratio::Double, 0.0))
                .yawing(Sine::new(0.5, Ratio::One, 1.0)),
        )
        .unwrap();
        let mut pose = Pose::new(&p);
        let first = pose.clone();
        pose.solve(&p, 0.3);
        assert_ne!(first, pose);
        let com: Vec3 = p
            .limbs()
            .iter()
            .enumerate()
            .map(|(i, l)| {
                (pose.nodes()[p.start_node(i)] + pose.nodes()[p.end_node(i)]) * 0.5 * l.length
            })
            .sum();
        assert!(com.length() < 1e-5);
        // Periodic: one period later the pose is the same.
        let mut later = pose.clone();
        later.solve(&p, 0.3 + p.period());
        for (a, b) in pose.nodes().iter().zip(later.nodes()) {
            assert!(close(*a, *b));
        }
    }
}
