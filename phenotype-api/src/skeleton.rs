//! Skeletons: the joint hierarchy of a phenotype that has one, and its pose
//! at any moment, for skeletal animation export (BVH, glTF).
//!
//! A species that sets `Capabilities::SKELETON` describes, once per
//! phenotype, its joints ([`Joint`]: a name, a parent and a rest offset), and
//! at any time after a step its pose: where the root is and how each joint is
//! turned relative to its parent ([`Rotation`]). Coordinates are the
//! phenotype's own (y up; plane species have z = 0 and turn about z), the
//! units those it draws in.

use abi_stable::{std_types::RString, StableAbi};

use crate::Point3;

/// The `parent` of a root joint.
pub const NO_PARENT: u32 = u32::MAX;

/// One joint of a skeleton.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Joint {
    /// A name unique in the skeleton (`[A-Za-z0-9_]+` reads well in every
    /// animation tool), e.g. `"hip_l"`.
    pub name: RString,
    /// Index of the parent joint, always smaller than this joint's own index,
    /// or [`NO_PARENT`] for the root (joint 0, and only it).
    pub parent: u32,
    /// Where the joint sits in its parent's frame when every rotation is the
    /// identity (for the root: its rest position in the world).
    pub offset: Point3,
}

impl Joint {
    /// A joint under `parent` (or [`NO_PARENT`]) at `offset` from it.
    pub fn new(name: &str, parent: u32, offset: Point3) -> Self {
        Self {
            name: name.into(),
            parent,
            offset,
        }
    }
}

/// A rotation as a unit quaternion `(x, y, z, w)`.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rotation {
    /// i component.
    pub x: f32,
    /// j component.
    pub y: f32,
    /// k component.
    pub z: f32,
    /// Real component.
    pub w: f32,
}

impl Default for Rotation {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Rotation {
    /// No rotation.
    pub const IDENTITY: Self = Self {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };

    /// A rotation from quaternion components (normalised here).
    pub fn new(x: f32, y: f32, z: f32, w: f32) -> Self {
        let n = (x * x + y * y + z * z + w * w).sqrt();
        if n > 0.0 && n.is_finite() {
            Self {
                x: x / n,
                y: y / n,
                z: z / n,
                w: w / n,
            }
        } else {
            Self::IDENTITY
        }
    }

    /// All four components finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite() && self.w.is_finite()
    }
}

/// The rule a joint list breaks, if any: at least one joint, joint 0 (and only
/// it) the root, every parent before its child, unique non-empty names,
/// finite offsets. The host refuses a skeleton that fails here; call it from
/// your tests.
pub fn validate_skeleton(joints: &[Joint]) -> Result<(), String> {
    if joints.is_empty() {
        return Err("the skeleton has no joints".into());
    }
    for (i, j) in joints.iter().enumerate() {
        if j.name.trim().is_empty() {
            return Err(format!("joint {i} has an empty name"));
        }
        if joints[..i].iter().any(|o| o.name == j.name) {
            return Err(format!("joint name `{}` is used twice", j.name));
        }
        match (i, j.parent) {
            (0, NO_PARENT) => {}
            (0, p) => return Err(format!("joint 0 must be the root, has parent {p}")),
            (_, NO_PARENT) => return Err(format!("joint {i} `{}` is a second root", j.name)),
            (_, p) if p as usize >= i => {
                return Err(format!(
                    "joint {i} `{}` has parent {p}, which does not come before it",
                    j.name
                ))
            }
            _ => {}
        }
        if !j.offset.is_finite() {
            return Err(format!("joint `{}` has offset {:?}", j.name, j.offset));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skeleton_rules_are_named() {
        let root = Joint::new("root", NO_PARENT, Point3::new(0.0, 1.0, 0.0));
        let arm = Joint::new("arm", 0, Point3::new(0.5, 0.0, 0.0));
        assert_eq!(validate_skeleton(&[root.clone(), arm.clone()]), Ok(()));
        assert!(validate_skeleton(&[]).is_err());
        let forward = Joint::new("arm", 1, Point3::default());
        assert!(validate_skeleton(&[root.clone(), forward])
            .unwrap_err()
            .contains("does not come before"));
        assert!(validate_skeleton(&[root.clone(), arm.clone(), arm])
            .unwrap_err()
            .contains("used twice"));
        assert!(validate_skeleton(&[arm_root()])
            .unwrap_err()
            .contains("root"));
    }

    fn arm_root() -> Joint {
        Joint::new("a", 0, Point3::default())
    }
}
