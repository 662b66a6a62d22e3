//! `upright`, a fitness plugin: a reward for a skeleton whose body keeps its
//! rest orientation, upright for a biped, level for a quadruped.
//!
//! The raw value is the mean over the evaluation of `(1 + cos tilt) / 2`,
//! where the tilt is the angle between the world's up and the root joint's
//! up: 1 for a body that never tilts, 0.5 for one lying on its side, 0 for
//! one upside down. A figure that rolls over scores about 0.5; one that
//! walks without tipping scores close to 1.

use phenotype_api::{
    export_fitness, Context, Declared, Ending, Evaluator, FitnessInfo, FitnessManifest,
    FitnessPlugin, Needs, Observation, Term,
};

/// The plugin.
pub struct Upright;

/// One phenotype's measurement.
#[derive(Debug, Default)]
pub struct Measure {
    sum: f64,
    seen: u32,
}

/// The plugin's one function, the upright reward, declared once: the handle is
/// its slot in `finish`'s `out`.
static UPRIGHT: Declared<Term> = Declared::new(|d| {
    d.term(FitnessInfo::reward(
        "upright",
        "Upright",
        0.0,
        "Mean of (1 + cos tilt)/2 of the body, 1 never tilted, 0 upside down",
    ))
});

impl FitnessPlugin for Upright {
    type Evaluator = Measure;

    fn manifest() -> FitnessManifest {
        FitnessManifest::new("upright", "Upright", "1.0.0")
            .explanation(
                "A reward for a body that keeps its rest orientation (the root joint of the \
                 skeleton): upright for a biped, level for a quadruped. Lying on the side \
                 scores half, upside down nothing.",
            )
            .needs(Needs::POSE)
            .declare(&UPRIGHT)
    }

    fn begin(_: &Context) -> Result<Measure, String> {
        Ok(Measure::default())
    }
}

impl Evaluator for Measure {
    fn observe(&mut self, o: &Observation<'_>) {
        let Some(root) = o.rotations.first() else {
            return;
        };
        // The y component of the world's up rotated by the unit quaternion.
        let cos_tilt = 1.0 - 2.0 * (root.x * root.x + root.z * root.z);
        self.sum += f64::from((1.0 + cos_tilt.clamp(-1.0, 1.0)) / 2.0);
        self.seen += 1;
    }

    fn finish(&self, _: &Ending<'_>, out: &mut [f32]) {
        out[*UPRIGHT] = if self.seen == 0 {
            0.0
        } else {
            (self.sum / f64::from(self.seen)) as f32
        };
    }
}

export_fitness!(Upright);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::{Point3, Rotation};

    fn score(rotations: &[Rotation]) -> f32 {
        let mut m = Measure::default();
        for r in rotations {
            m.observe(&Observation::at(0.0).with_pose(Point3::default(), std::slice::from_ref(r)));
        }
        let mut out = [0.0];
        m.finish(&Ending::empty(), &mut out);
        out[*UPRIGHT]
    }

    #[test]
    fn upright_lying_and_upside_down() {
        let half = std::f32::consts::FRAC_1_SQRT_2;
        assert!((score(&[Rotation::IDENTITY]) - 1.0).abs() < 1e-6);
        // 90 degrees about z: on its side.
        assert!((score(&[Rotation::new(0.0, 0.0, half, half)]) - 0.5).abs() < 1e-6);
        // 180 degrees about x: upside down.
        assert!(score(&[Rotation::new(1.0, 0.0, 0.0, 0.0)]).abs() < 1e-6);
        // Turning about the vertical is not tilting.
        assert!((score(&[Rotation::new(0.0, half, 0.0, half)]) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn nothing_observed_scores_zero() {
        assert_eq!(score(&[]), 0.0);
    }

    #[test]
    fn the_manifest_is_valid() {
        assert!(Upright::manifest().validate().is_ok());
    }
}
