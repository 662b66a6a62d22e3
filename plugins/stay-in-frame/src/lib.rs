//! `stay-in-frame`, a fitness plugin: a penalty for the time a figure's head
//! spends outside the species' view.
//!
//! Evolved walkers travel: rewarded for distance alone, the best of them
//! leave the picture a storyboard needs them in. Weight this penalty to keep
//! them in frame while they move.
//!
//! The frame is the species' declared view: the picture space of a plane
//! species, or for a 3D species the ground region (x by z) its camera
//! starts framing. The raw value is the fraction of the evaluated time the
//! head was outside it, 0 (always inside) to 1 (always outside).

use phenotype_api::{
    export_fitness, Bounds, Context, Declared, Ending, Evaluator, FitnessInfo, FitnessManifest,
    FitnessPlugin, Needs, Observation, Term, ViewKind,
};

/// The plugin.
pub struct StayInFrame;

/// One phenotype's measurement.
pub struct Measure {
    frame: Bounds,
    /// A 3D species' frame is on the ground: compare the head's x and z.
    ground: bool,
    seen: u32,
    outside: u32,
}

/// The plugin's one function, the out-of-frame penalty, declared once: the handle is
/// its slot in `finish`'s `out`.
static STAY_IN_FRAME: Declared<Term> = Declared::new(|d| {
    d.term(FitnessInfo::penalty(
        "stay-in-frame",
        "Out of frame",
        0.0,
        "Share of the time the head was outside the view, 0 to 1",
    ))
});

impl FitnessPlugin for StayInFrame {
    type Evaluator = Measure;

    fn manifest() -> FitnessManifest {
        FitnessManifest::new("stay-in-frame", "Stay in frame", "1.0.0")
            .explanation(
                "A penalty for the share of time the head spends outside the species' view (the \
                 picture space, or the ground region a 3D camera starts on). Weight it to keep \
                 travelling figures where the camera is.",
            )
            .needs(Needs::HEAD)
            .declare(&STAY_IN_FRAME)
    }

    fn begin(context: &Context) -> Result<Measure, String> {
        Ok(Measure {
            frame: context.view.bounds,
            ground: context.view.kind == ViewKind::SPACE,
            seen: 0,
            outside: 0,
        })
    }
}

impl Evaluator for Measure {
    fn observe(&mut self, o: &Observation<'_>) {
        let Some(head) = o.head() else {
            return;
        };
        let (u, v) = if self.ground {
            (head.x, head.z)
        } else {
            (head.x, head.y)
        };
        self.seen += 1;
        if !self.frame.contains(u, v) {
            self.outside += 1;
        }
    }

    fn finish(&self, _: &Ending<'_>, out: &mut [f32]) {
        out[*STAY_IN_FRAME] = if self.seen == 0 {
            0.0
        } else {
            self.outside as f32 / self.seen as f32
        };
    }
}

export_fitness!(StayInFrame);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::{Point3, View};

    fn observe_head(m: &mut Measure, x: f32, y: f32, z: f32) {
        m.observe(&Observation::at(0.0).with_head(Point3::new(x, y, z)));
    }

    #[test]
    fn counts_the_share_of_time_outside() {
        let context = Context::for_view(View::plane(Bounds::new(-1.0, -1.0, 1.0, 1.0)));
        let mut m = StayInFrame::begin(&context).unwrap();
        for x in [0.0, 0.5, 1.5, 2.0] {
            observe_head(&mut m, x, 0.0, 0.0);
        }
        let mut out = [0.0];
        m.finish(&Ending::empty(), &mut out);
        assert_eq!(out[*STAY_IN_FRAME], 0.5);
    }

    #[test]
    fn a_3d_frame_is_on_the_ground() {
        let context = Context::for_view(View::space(Bounds::new(-1.0, -1.0, 1.0, 1.0)));
        let mut m = StayInFrame::begin(&context).unwrap();
        // High above the ground but over the framed region: inside.
        observe_head(&mut m, 0.0, 5.0, 0.0);
        observe_head(&mut m, 0.0, 0.5, 3.0);
        let mut out = [0.0];
        m.finish(&Ending::empty(), &mut out);
        assert_eq!(out[*STAY_IN_FRAME], 0.5);
    }

    #[test]
    fn the_manifest_is_valid() {
        assert!(StayInFrame::manifest().validate().is_ok());
    }
}
