//! The gesture tool's input: a stroke the user drew, with its timing.
//!
//! The host hands a phenotype the current gesture with
//! `Phenotype::set_gesture`, right after building it and whenever the user
//! draws a new one. A species with a `gesture` fitness term compares its
//! tracked point's trajectory with the stroke while it steps.
//!
//! Coordinates: a gesture lives on a *view plane*. For plane species that is
//! the species' own picture space (`right` = x, `up` = y). For space species
//! it is the plane of the camera the stroke was drawn with: a world point `p`
//! maps to `((p - origin) · right, (p - origin) · up)` on it, which is where
//! the user saw it.

use abi_stable::{std_types::RVec, StableAbi};

use crate::Point3;

/// One sample of the stroke.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GesturePoint {
    /// Horizontal position on the view plane.
    pub x: f32,
    /// Vertical position on the view plane (up).
    pub y: f32,
    /// Seconds since the stroke began (non-decreasing): speed matters.
    pub t: f32,
}

/// Which comparison the user chose. A newtype so more can be added.
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GestureAlgorithm(pub u8);

impl GestureAlgorithm {
    /// The head against a point moving along the gesture; distances add up
    /// as a penalty (less distance, better match).
    pub const ABSOLUTE_DISTANCE: Self = Self(0);
    /// Direction and speed of consecutive points compared, wherever the
    /// motion happens: a match at a distance counts.
    pub const DIRECTION_SPEED: Self = Self(1);
    /// The shape of the head's path against the stroke's, each taken about
    /// its own mean point: the head must move as the stroke does, in time
    /// with it, but may do so anywhere. The default for strokes drawn now.
    pub const SHAPE: Self = Self(2);
}

/// A gesture: the stroke, its view plane and the chosen comparison.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gesture {
    /// The samples, in drawing order (at least two when set by the host).
    pub points: RVec<GesturePoint>,
    /// A world point on the view plane (its 0, 0).
    pub origin: Point3,
    /// The plane's unit x axis in world coordinates.
    pub right: Point3,
    /// The plane's unit y axis in world coordinates.
    pub up: Point3,
    /// How to compare.
    pub algorithm: GestureAlgorithm,
}

impl Gesture {
    /// A gesture on the plane of a flat species (x right, y up).
    pub fn on_plane(
        points: impl IntoIterator<Item = GesturePoint>,
        algorithm: GestureAlgorithm,
    ) -> Self {
        Self {
            points: points.into_iter().collect(),
            origin: Point3::new(0.0, 0.0, 0.0),
            right: Point3::new(1.0, 0.0, 0.0),
            up: Point3::new(0.0, 1.0, 0.0),
            algorithm,
        }
    }

    /// Where a world point falls on the gesture's view plane.
    pub fn project(&self, p: Point3) -> (f32, f32) {
        let d = [
            p.x - self.origin.x,
            p.y - self.origin.y,
            p.z - self.origin.z,
        ];
        let dot = |a: Point3| d[0] * a.x + d[1] * a.y + d[2] * a.z;
        (dot(self.right), dot(self.up))
    }

    /// The stroke's duration in seconds.
    pub fn duration(&self) -> f32 {
        match (self.points.first(), self.points.last()) {
            (Some(a), Some(b)) => (b.t - a.t).max(0.0),
            _ => 0.0,
        }
    }

    /// The stroke's position at `t` seconds after it began, interpolated
    /// between samples (clamped to its ends); `None` if it has no point.
    pub fn at(&self, t: f32) -> Option<(f32, f32)> {
        let pts = &self.points;
        let first = pts.first()?;
        let t = first.t + t.max(0.0);
        let i = pts.partition_point(|p| p.t <= t);
        if i == 0 {
            return Some((first.x, first.y));
        }
        let a = pts[i - 1];
        let Some(b) = pts.get(i) else {
            return Some((a.x, a.y));
        };
        let span = b.t - a.t;
        let f = if span > 0.0 { (t - a.t) / span } else { 1.0 };
        Some((a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f32, y: f32, t: f32) -> GesturePoint {
        GesturePoint { x, y, t }
    }

    #[test]
    fn a_gesture_is_sampled_in_time_and_projected() {
        let g = Gesture::on_plane(
            [p(0.0, 0.0, 1.0), p(1.0, 0.0, 2.0), p(1.0, 2.0, 4.0)],
            GestureAlgorithm::DIRECTION_SPEED,
        );
        assert_eq!(g.duration(), 3.0);
        assert_eq!(g.at(0.0), Some((0.0, 0.0)));
        assert_eq!(g.at(0.5), Some((0.5, 0.0)));
        assert_eq!(g.at(2.0), Some((1.0, 1.0)));
        assert_eq!(g.at(10.0), Some((1.0, 2.0)));
        assert_eq!(g.project(Point3::new(3.0, 4.0, 5.0)), (3.0, 4.0));
        let side = Gesture {
            right: Point3::new(0.0, 0.0, 1.0),
            origin: Point3::new(0.0, 1.0, 0.0),
            ..g
        };
        assert_eq!(side.project(Point3::new(3.0, 4.0, 5.0)), (5.0, 3.0));
    }
}
