//! Forward kinematics: joint angles at a time to node positions in the body
//! frame, in 2D and 3D with the same code.
//!
//! Positions are relative to the figure's centre of mass (limbs are uniform
//! rods whose mass is their length), so changing the shape never moves the
//! centre of mass: internal motion alone cannot make a figure travel, only
//! pushing against the ground can.

use glam::{Mat3, Mat3A, Quat, Vec3, Vec3A};

use crate::motor::{swing_sin_cos, Clock};
use crate::plan::{Dim, Plan};

/// The shape of a figure at one instant, in its body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    nodes: Vec<Vec3>,
    /// Per limb, its frame as a rotation matrix: its x axis is the limb's
    /// unit direction, start to end. SIMD matrices, not quaternions:
    /// composing them and reading the direction off them is what a step
    /// does most.
    frames: Vec<Mat3A>,
    /// Per limb, its midpoint relative to the centre of mass.
    mids: Vec<Vec3A>,
    root: Vec3,
    /// The distance of the node furthest from the centre of mass.
    radius: f32,
    /// Per limb, the (yaw, pitch) motions' phase sines and cosines.
    phases: Vec<[(f32, f32); 2]>,
    /// Per limb, the sines and cosines of its rest (yaw, pitch): a joint's
    /// angle is its rest turned by its swing, so a step needs the swing's
    /// sine and cosine only ([`swing_sin_cos`]).
    rests: Vec<[(f32, f32); 2]>,
    /// Per limb, whether its joint moves (a swing in use); a still joint
    /// keeps its rest's sines and cosines, and a step only composes them.
    moves: Vec<bool>,
}

impl Pose {
    /// The pose of `plan` at time 0. Its buffers are sized once, here;
    /// [`Pose::solve`] reuses them.
    pub fn new(plan: &Plan) -> Self {
        let mut pose = Self {
            nodes: vec![Vec3::ZERO; plan.node_count()],
            frames: vec![Mat3A::IDENTITY; plan.limbs().len()],
            mids: vec![Vec3A::ZERO; plan.limbs().len()],
            root: Vec3::ZERO,
            radius: 0.0,
            phases: plan
                .limbs()
                .iter()
                .map(|l| [l.yaw_motion.phase_sin_cos(), l.pitch_motion.phase_sin_cos()])
                .collect(),
            rests: plan
                .limbs()
                .iter()
                .map(|l| {
                    let yaw = match plan.dim() {
                        Dim::Planar => (0.0, 1.0),
                        Dim::Spatial => libm::sincosf(l.yaw),
                    };
                    [yaw, libm::sincosf(l.pitch)]
                })
                .collect(),
            moves: plan
                .limbs()
                .iter()
                .map(|l| match plan.dim() {
                    Dim::Planar => l.pitch_motion.amplitude != 0.0,
                    Dim::Spatial => {
                        l.pitch_motion.amplitude != 0.0 || l.yaw_motion.amplitude != 0.0
                    }
                })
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
        let limbs = plan.limbs();
        // Every buffer has one entry per limb (nodes one more): checked once
        // here, so the loops below index without bounds checks failing.
        let n = limbs
            .len()
            .min(self.frames.len())
            .min(self.phases.len())
            .min(self.rests.len())
            .min(self.mids.len())
            .min(self.moves.len())
            .min(self.nodes.len().saturating_sub(1));
        if let Some(root) = self.nodes.first_mut() {
            *root = Vec3::ZERO;
        }
        let mut com = Vec3::ZERO;
        let mut mass = 0.0;
        for (i, limb) in limbs.iter().enumerate().take(n) {
            let [yaw_rest, pitch_rest] = self.rests[i];
            let (yaw, pitch) = if self.moves[i] {
                let [yaw_phase, pitch_phase] = self.phases[i];
                let yaw_swing = match dim {
                    Dim::Planar => 0.0,
                    Dim::Spatial => limb.yaw_motion.at_clock(&clock, yaw_phase),
                };
                let pitch_swing = limb.pitch_motion.at_clock(&clock, pitch_phase);
                // sin and cos of rest + swing (in 2D the yaw's rest is 0
                // and its swing 0: sin 0, cos 1).
                let [yaw_turn, pitch_turn] = swing_sin_cos(yaw_swing, pitch_swing);
                (turned(yaw_rest, yaw_turn), turned(pitch_rest, pitch_turn))
            } else {
                // A still joint: its rest (turned by sin 0, cos 1 exactly).
                (yaw_rest, pitch_rest)
            };
            let parent = limb
                .parent
                .and_then(|p| self.frames.get(p).copied())
                .unwrap_or(Mat3A::IDENTITY);
            // Hierarchical: a child's frame is its parent's frame turned by
            // the child's own joint (yaw about y, then pitch about z), so a
            // turning joint carries its subtree.
            let frame = match dim {
                Dim::Planar => {
                    let mut frame = pitched(&parent, pitch);
                    // Exactly in the plane (0 already, but possibly -0).
                    frame.x_axis.z = 0.0;
                    frame
                }
                Dim::Spatial => turned_frame(&parent, yaw, pitch),
            };
            let start = self.nodes[plan.start_node(i)];
            let end = start + Vec3::from(frame.x_axis) * limb.length;
            self.frames[i] = frame;
            self.nodes[i + 1] = end;
            // Limbs are uniform rods whose mass is their length.
            let mid = (start + end) * 0.5;
            self.mids[i] = mid.into();
            com += mid * limb.length;
            mass += limb.length;
        }
        if mass > 0.0 {
            com /= mass;
        }
        let mut radius = 0.0f32;
        for n in &mut self.nodes {
            *n -= com;
            radius = radius.max(n.length_squared());
        }
        self.radius = radius.sqrt();
        let com_a = Vec3A::from(com);
        for m in &mut self.mids {
            *m -= com_a;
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

    /// How far the node furthest from the centre of mass is from it.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// Per limb, its midpoint relative to the centre of mass, body frame.
    pub fn mids(&self) -> &[Vec3A] {
        &self.mids
    }

    /// Per limb, its unit direction from start to end, body frame (its
    /// frame's x axis).
    pub fn dirs(&self) -> impl Iterator<Item = Vec3A> + '_ {
        self.frames.iter().map(|f| f.x_axis)
    }

    /// Limb `i`'s frame (its direction is the frame's x axis), body frame.
    pub fn frame(&self, i: usize) -> Quat {
        self.frames.get(i).map_or(Quat::IDENTITY, |m| {
            Quat::from_mat3(&Mat3::from(*m)).normalize()
        })
    }
}

/// The sine and cosine of an angle turned by another, from theirs: the
/// angle-sum rule.
fn turned((s0, c0): (f32, f32), (s, c): (f32, f32)) -> (f32, f32) {
    (s0 * c + c0 * s, c0 * c - s0 * s)
}

/// `parent` turned by a joint from the sines and cosines of its yaw and
/// pitch: yaw about y, then pitch about the new z (`parent · Ry(yaw) ·
/// Rz(pitch)`). The products and sums of building the joint's matrix and
/// multiplying by it, in the same order, so the figures move bit for bit as
/// they did when it was built. (As two plane rotations it would cost a
/// third less but round differently, and the walkers' evolution is chaotic:
/// that re-rolls every gait report seed, see the README's gait section.)
fn turned_frame(parent: &Mat3A, (sy, cy): (f32, f32), (sp, cp): (f32, f32)) -> Mat3A {
    let [x, y, z] = [parent.x_axis, parent.y_axis, parent.z_axis];
    Mat3A::from_cols(
        x * (cy * cp) + y * sp + z * (-sy * cp),
        x * (-cy * sp) + y * cp + z * (sy * sp),
        x * sy + y * 0.0 + z * cy,
    )
}

/// `parent` turned by a pitch alone, about its z axis (`parent · Rz(pitch)`):
/// a 2D joint, whose yaw is 0. [`turned_frame`] without its terms in the
/// yaw's sine, which are zero (the results differ at most in the sign of a
/// zero), and a third of its work.
fn pitched(parent: &Mat3A, (sp, cp): (f32, f32)) -> Mat3A {
    let [x, y, z] = [parent.x_axis, parent.y_axis, parent.z_axis];
    Mat3A::from_cols(x * cp + y * sp, x * (-sp) + y * cp, z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::{Ratio, Sine};
    use crate::plan::Limb;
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
    fn a_joint_without_swing_keeps_its_rest_angle_under_a_moving_parent() {
        let mut p = Plan::new(Dim::Spatial, 1.3);
        let a = p
            .add(Limb::new(None, 1.0, 0.2, 0.1).pitching(Sine::new(0.6, Ratio::One, 0.4)))
            .unwrap();
        // Still: it keeps its rest's sines and cosines.
        p.add(Limb::new(Some(a), 0.7, 0.3, -0.5)).unwrap();
        let mut pose = Pose::new(&p);
        let relative = |pose: &Pose| {
            let parent = Mat3::from(pose.frames[0]);
            parent.transpose() * Mat3::from(pose.frames[1])
        };
        let rest = relative(&pose);
        let expected = Mat3::from(turned_frame(
            &Mat3A::IDENTITY,
            libm::sincosf(0.3),
            libm::sincosf(-0.5),
        ));
        assert!(rest.abs_diff_eq(expected, 1e-6), "{rest:?}");
        for t in [0.1, 0.37, 0.9] {
            pose.solve(&p, t);
            assert!(relative(&pose).abs_diff_eq(rest, 1e-5), "at {t}");
        }
        // While the parent itself turns.
        assert_ne!(Pose::new(&p).frames[0], pose.frames[0]);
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
