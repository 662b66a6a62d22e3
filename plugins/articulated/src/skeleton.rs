//! A figure as a skeleton, for skeletal animation export
//! (`Phenotype::skeleton` and `Phenotype::pose`).
//!
//! A skeleton joint has one rotation, but a node of a figure can have several
//! limbs growing from it, each turned by its own joint angles (the pelvis of
//! a biped carries the torso and both thighs). So the skeleton has a joint
//! per *limb*, at the node the limb starts from, whose rotation turns that
//! limb (and everything beyond it):
//!
//! - joint 0, the root, is the root node (the body or torso node); its
//!   rotation is the body's orientation in the world;
//! - joint `1 + i` is limb `i`'s joint, named by the plan ([`Plan::name`]),
//!   under its parent limb's joint (at that limb's far end) or under the
//!   root;
//! - after them, one end joint (`{name}_end`) per limb that nothing grows
//!   from, at its free end, so that a leaf limb's length is in the skeleton
//!   too.
//!
//! Offsets are the rest shape's (the plan with its motions off,
//! [`Plan::still`]), all joint frames aligned with the body's at rest, so
//! the rest pose (every rotation the identity) is the figure standing as
//! built. Coordinates are the physics' world ones (y up, ground y = 0; 2D
//! figures in the x/y plane): the skeleton travels as the figure does, where
//! a 2D drawing keeps it in view instead.

use glam::{Quat, Vec3};
use phenotype_api::{Joint, Point3, Rotation, NO_PARENT};

use crate::figure::point;
use crate::physics::Body;
use crate::plan::{Plan, END_SUFFIX};

/// What a figure's skeleton needs beyond its plan: its rest shape, worked
/// out once when the figure is built.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    /// Per limb, the inverse of its frame in the rest shape (body frame).
    rest_inverse: Vec<Quat>,
    /// Per limb, its rest vector from start to end (body frame).
    rest_vector: Vec<Vec3>,
    /// The limbs nothing grows from, in plan order: each has an end joint.
    leaves: Vec<usize>,
    /// The root node's rest position in the world: the still figure
    /// standing at the origin.
    root_rest: Vec3,
}

impl Rig {
    /// The rig of `plan`.
    pub fn new(plan: &Plan) -> Self {
        let still = plan.still();
        let mut body = Body::new(&still);
        body.place(0.0, 0.0, 0.0);
        let rest = body.pose();
        let limbs = plan.limbs().len();
        Self {
            rest_inverse: (0..limbs).map(|i| rest.frame(i).inverse()).collect(),
            rest_vector: (0..limbs)
                .map(|i| rest.nodes()[plan.end_node(i)] - rest.nodes()[plan.start_node(i)])
                .collect(),
            leaves: (0..limbs).filter(|&i| plan.is_leaf(i)).collect(),
            root_rest: body.nodes()[0],
        }
    }

    /// Number of joints: the root, one per limb, one per leaf limb's end.
    pub fn joint_count(&self) -> usize {
        1 + self.rest_vector.len() + self.leaves.len()
    }

    /// The joint of limb `i`.
    pub fn limb_joint(i: usize) -> usize {
        1 + i
    }

    /// The limbs with an end joint, in order: the `k`-th has joint
    /// `1 + limbs + k`.
    pub fn leaves(&self) -> &[usize] {
        &self.leaves
    }

    /// The joint hierarchy (see the module doc) of `plan`, the plan this rig
    /// was made for.
    pub fn joints(&self, plan: &Plan) -> Vec<Joint> {
        let mut joints = Vec::with_capacity(self.joint_count());
        joints.push(Joint::new(
            plan.root_name(),
            NO_PARENT,
            point(self.root_rest),
        ));
        for (i, limb) in plan.limbs().iter().enumerate() {
            let (parent, offset) = match limb.parent {
                Some(p) => (Self::limb_joint(p), self.rest_vector[p]),
                None => (0, Vec3::ZERO),
            };
            joints.push(Joint::new(plan.name(i), parent as u32, point(offset)));
        }
        for &i in &self.leaves {
            joints.push(Joint::new(
                &format!("{}{END_SUFFIX}", plan.name(i)),
                Self::limb_joint(i) as u32,
                point(self.rest_vector[i]),
            ));
        }
        joints
    }

    /// How limb `i` is turned from its rest direction, in the body frame.
    fn turn(&self, body: &Body, i: usize) -> Quat {
        body.pose().frame(i) * self.rest_inverse[i]
    }

    /// Writes `body`'s current pose: the root node's world position, the
    /// root's rotation (the body's orientation) and each limb joint's
    /// rotation relative to its parent joint; end joints stay unturned.
    /// Slots past `rotations`' end are skipped; nothing is allocated.
    pub fn pose(&self, plan: &Plan, body: &Body, root: &mut Point3, rotations: &mut [Rotation]) {
        *root = point(body.nodes()[0]);
        let set = |rotations: &mut [Rotation], j: usize, q: Quat| {
            if let Some(slot) = rotations.get_mut(j) {
                *slot = Rotation::new(q.x, q.y, q.z, q.w);
            }
        };
        set(rotations, 0, body.orientation());
        for (i, limb) in plan.limbs().iter().enumerate() {
            let turn = self.turn(body, i);
            // Joint frames are aligned with the body at rest, so a joint's
            // world frame is the body's turned by its limb's turn; relative
            // to the parent joint, that is the parent's turn undone.
            let local = match limb.parent {
                Some(p) => self.turn(body, p).inverse() * turn,
                None => turn,
            };
            set(rotations, Self::limb_joint(i), local);
        }
        for k in 0..self.leaves.len() {
            set(
                rotations,
                Self::limb_joint(plan.limbs().len()) + k,
                Quat::IDENTITY,
            );
        }
    }

    /// Every node's world position as the skeleton places it: for each
    /// joint, the node it stands for, in joint order (the root node, each
    /// limb's start node, each leaf limb's end node).
    pub fn nodes_of_joints(&self, plan: &Plan) -> Vec<usize> {
        let mut nodes = vec![0];
        nodes.extend((0..plan.limbs().len()).map(|i| plan.start_node(i)));
        nodes.extend(self.leaves.iter().map(|&i| plan.end_node(i)));
        nodes
    }
}

/// Forward kinematics: each joint's world position for a skeleton posed
/// with `root` and `rotations` (parents before children, as
/// `Phenotype::skeleton` promises). What an animation tool does with an
/// exported skeleton; the checks compare it with the figure.
pub fn forward_kinematics(joints: &[Joint], root: Point3, rotations: &[Rotation]) -> Vec<Vec3> {
    let quat = |r: &Rotation| Quat::from_xyzw(r.x, r.y, r.z, r.w);
    let vec = |p: Point3| Vec3::new(p.x, p.y, p.z);
    let mut frames: Vec<Quat> = Vec::with_capacity(joints.len());
    let mut positions: Vec<Vec3> = Vec::with_capacity(joints.len());
    for (j, joint) in joints.iter().enumerate() {
        let rotation = rotations.get(j).map_or(Quat::IDENTITY, quat);
        let parent = joint.parent as usize;
        if joint.parent == NO_PARENT || parent >= j {
            frames.push(rotation);
            positions.push(vec(root));
        } else {
            positions.push(positions[parent] + frames[parent] * vec(joint.offset));
            frames.push(frames[parent] * rotation);
        }
    }
    positions
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::{Ratio, Sine};
    use crate::plan::{Dim, Limb};
    use crate::{Figure, Scan, Style};
    use phenotype_api::{Bounds, Phenotype, Rgba};
    use std::f32::consts::FRAC_PI_2;

    fn figure(dim: Dim) -> Figure {
        let mut p = Plan::new(dim, 1.0);
        p.set_root_name("pelvis").unwrap();
        let torso = p
            .add_named("torso", Limb::new(None, 0.5, 0.0, FRAC_PI_2))
            .unwrap();
        for (side, yaw) in [("l", 0.4f32), ("r", -0.4)] {
            let thigh = p
                .add_named(
                    &format!("thigh_{side}"),
                    Limb::new(None, 0.45, yaw, -FRAC_PI_2 + 0.2)
                        .pitching(Sine::new(0.6, Ratio::One, yaw))
                        .yawing(Sine::new(0.3, Ratio::Double, 1.0)),
                )
                .unwrap();
            p.add_named(
                &format!("shin_{side}"),
                Limb::new(Some(thigh), 0.45, 0.1, -0.3).pitching(Sine::new(0.8, Ratio::Half, 2.0)),
            )
            .unwrap();
        }
        p.set_head(p.end_node(torso)).unwrap();
        let style = Style::new(Rgba::rgb(0, 0, 0), Bounds::new(-2.0, -1.0, 2.0, 2.0));
        Figure::new(p, Scan::default(), style).unwrap()
    }

    #[test]
    fn joints_are_named_and_ordered_with_end_joints_for_the_leaves() {
        let f = figure(Dim::Spatial);
        let joints = f.skeleton();
        let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "pelvis",
                "torso",
                "thigh_l",
                "shin_l",
                "thigh_r",
                "shin_r",
                "torso_end",
                "shin_l_end",
                "shin_r_end"
            ]
        );
        let parents: Vec<u32> = joints.iter().map(|j| j.parent).collect();
        assert_eq!(parents, [NO_PARENT, 0, 0, 2, 0, 4, 1, 3, 5]);
        // The torso stands straight up at rest: its end is half a unit
        // above the pelvis, in the pelvis' (the body's) frame.
        let up = joints[6].offset;
        assert!(up.x.abs() < 1e-6 && (up.y - 0.5).abs() < 1e-6, "{up:?}");
        // The rest pose is the figure standing as built, on the ground.
        let at_rest = vec![Rotation::IDENTITY; joints.len()];
        let rest = forward_kinematics(&joints, joints[0].offset, &at_rest);
        let low = rest.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
        assert!(low.abs() < 1e-5, "{low}");
    }

    #[test]
    fn forward_kinematics_of_the_pose_is_the_figure_in_2d_and_3d() {
        for dim in [Dim::Planar, Dim::Spatial] {
            let mut f = figure(dim);
            f.spin(glam::Vec3::new(0.5, 1.0, 2.0));
            assert_eq!(crate::checks::skeleton_follows(&mut f, 4.0), Ok(()));
        }
    }
}
