//! Framing: what part of a picture a window or an export shows, frame
//! after frame. A plane picture that draws past its declared space is shown
//! grown to hold it ([`super::fit_plane`]: it grows, never shrinks, so a
//! moving picture does not pump); a 3D scene's camera follows its subject
//! ([`super::follow`]). The grid's windows, the previews and the exports
//! all frame with this one type.

use glam::Vec3;
use phenotype_api::{Bounds, DrawList, Point3, View, ViewKind};

use super::{camera_subject, fit_plane, follow};

/// How one picture is framed so far.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Framing {
    /// A plane picture's area shown, grown to what it drew.
    fit: Option<Bounds>,
    /// Where a following camera looks.
    target: Option<Vec3>,
}

impl Framing {
    /// Takes in a frame of `view` that drew `list` with its head at `head`,
    /// `dt` seconds after the last: a plane picture's area grows to hold
    /// it, a 3D camera moves towards its subject.
    pub fn update(&mut self, view: &View, list: &DrawList, head: Option<Point3>, dt: f32) {
        match view.kind {
            ViewKind::PLANE => self.fit = Some(fit_plane(view.bounds, self.fit, list)),
            ViewKind::SPACE => {
                if let Some(seen) = camera_subject(head, list) {
                    self.target = Some(follow(self.target, seen, dt));
                }
            }
            _ => {}
        }
    }

    /// `view` as it is shown: a plane picture's bounds grown to the area
    /// fitted so far.
    pub fn shown(&self, view: &View) -> View {
        let mut shown = *view;
        if let (ViewKind::PLANE, Some(fit)) = (view.kind, self.fit) {
            shown.bounds = fit;
        }
        shown
    }

    /// A plane picture's area fitted so far; `None` before its first frame
    /// and for other views.
    pub fn fitted(&self) -> Option<Bounds> {
        self.fit
    }

    /// Another picture in the same place (a window's next individual): its
    /// area is fitted afresh, the camera goes on from where it looks.
    pub fn new_picture(&mut self) {
        self.fit = None;
    }

    /// Where a 3D camera looks (the origin before the first frame).
    pub fn target(&self) -> Vec3 {
        self.target.unwrap_or(Vec3::ZERO)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::Rgba;

    const SPACE: Bounds = Bounds {
        min_x: -1.0,
        min_y: -1.0,
        max_x: 1.0,
        max_y: 1.0,
    };

    #[test]
    fn a_plane_picture_grows_to_what_it_drew_and_keeps_it() {
        let view = View::plane(SPACE);
        let mut framing = Framing::default();
        assert_eq!(framing.shown(&view), view);
        let mut list = DrawList::new();
        list.line([0.0, 0.0], [1.5, 0.0], Rgba::BLACK, 0.01);
        framing.update(&view, &list, None, 0.1);
        assert_eq!(framing.shown(&view).bounds.max_x, 1.5);
        list.clear();
        framing.update(&view, &list, None, 0.1);
        assert_eq!(framing.shown(&view).bounds.max_x, 1.5, "it never shrinks");
        assert_eq!(framing.target(), Vec3::ZERO);
    }

    #[test]
    fn a_space_camera_follows_its_subject_smoothly() {
        let view = View::space(SPACE);
        let mut framing = Framing::default();
        let list = DrawList::new();
        framing.update(&view, &list, Some(Point3::new(4.0, 1.0, 0.0)), 1.0 / 30.0);
        let first = framing.target();
        framing.update(&view, &list, Some(Point3::new(6.0, 1.0, 0.0)), 1.0 / 30.0);
        let second = framing.target();
        assert!(
            second.x > first.x && second.x < 6.0,
            "{first} then {second}"
        );
        assert_eq!(framing.shown(&view), view, "a scene's bounds are its own");
    }
}
