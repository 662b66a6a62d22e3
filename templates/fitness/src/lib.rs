//! {{plugin_name}}: a fitness plugin for the Character Evolution Tool.
//!
//! This file is a complete fitness plugin you can build and load as it is:
//! `head-bob`, a reward for a head that bobs up and down (the standard
//! deviation of its height over the evaluation). Change it into your own.
//! The parts:
//!
//! 1. [`FitnessPlugin::manifest`]: the functions (id, label, reward or
//!    penalty, default weight, one line of doc; each declared once in a
//!    [`Declared`] static, which hands back its slot's [`Term`]), what they
//!    need from a phenotype ([`Needs`]: the head, the pose, the picture, the
//!    species' own terms, the behaviour descriptor) and any settings;
//! 2. [`FitnessPlugin::begin`]: one evaluator per phenotype, told about
//!    the species ([`Context`]: its view, skeleton, terms, your settings);
//! 3. [`Evaluator::observe`]: called after every step with what the
//!    phenotype exposed ([`Observation`]);
//! 4. [`Evaluator::finish`]: one raw value per function, for what was
//!    observed (the tool applies reward or penalty and the user's weight);
//! 5. `export_fitness!`: the one line that makes this a plugin.
//!
//! The tool runs a plugin only while one of its functions has a weight
//! above 0, so a default weight of 0 costs nothing until a user asks for
//! it.

use phenotype_api::{
    export_fitness, Context, Declared, Ending, Evaluator, FitnessInfo, FitnessManifest,
    FitnessPlugin, Needs, Observation, Term,
};

/// The plugin's functions, each declared once: the declaration returns the
/// handle of its slot in `finish`'s `out`, so no position is written by
/// hand. Function ids must be unique across every loaded plugin.
static HEAD_BOB: Declared<Term> = Declared::new(|d| {
    d.term(FitnessInfo::reward(
        "head-bob",
        "Head bob",
        0.0,
        "Standard deviation of the head's height, in view units",
    ))
});

/// The plugin: a unit struct; its functions are the trait's.
pub struct Plugin;

/// One phenotype's running measurement. It must not allocate in
/// `observe`: that runs sixty times a simulated second.
#[derive(Debug, Default)]
pub struct HeadBob {
    /// Sum and sum of squares of the head's height, and how many heights.
    sum: f64,
    squares: f64,
    seen: u32,
}

impl FitnessPlugin for Plugin {
    type Evaluator = HeadBob;

    fn manifest() -> FitnessManifest {
        FitnessManifest::new("{{plugin_id}}", "{{plugin_name}}", env!("CARGO_PKG_VERSION"))
            .explanation(
                "A reward for a head that bobs up and down: the standard deviation of its \
                 height over the evaluation.",
            )
            // Applies to every species with a tracked head (the stick
            // figures, vertebrates, balls, swarm, microworld).
            .needs(Needs::HEAD)
            // The functions `HEAD_BOB` declares, in its order.
            .declare(&HEAD_BOB)
    }

    fn begin(_context: &Context) -> Result<HeadBob, String> {
        // `_context.view` says how the species is shown, and
        // `_context.setting(..)` reads a setting declared with
        // `FitnessManifest::setting` (users set it with
        // `cet --fitness-setting {{plugin_id}}.ID=VALUE`).
        Ok(HeadBob::default())
    }
}

impl Evaluator for HeadBob {
    fn observe(&mut self, observation: &Observation<'_>) {
        if let Some(head) = observation.head() {
            let y = f64::from(head.y);
            self.sum += y;
            self.squares += y * y;
            self.seen += 1;
        }
    }

    fn finish(&self, _ending: &Ending<'_>, out: &mut [f32]) {
        // `out[handle]` fills that function's slot. Values must be finite.
        out[*HEAD_BOB] = if self.seen < 2 {
            0.0
        } else {
            let n = f64::from(self.seen);
            let mean = self.sum / n;
            (self.squares / n - mean * mean).max(0.0).sqrt() as f32
        };
    }
}

export_fitness!(Plugin);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::{Bounds, Point3, View};

    /// The value after the head followed `height` for ten seconds.
    fn run(height: impl Fn(f32) -> f32) -> f32 {
        let context = Context::for_view(View::plane(Bounds::new(-1.0, -1.0, 1.0, 1.0)));
        let mut e = Plugin::begin(&context).expect("begins");
        for k in 1..=600 {
            let t = k as f32 / 60.0;
            e.observe(&Observation::at(t).with_head(Point3::new(0.0, height(t), 0.0)));
        }
        let mut out = [0.0];
        e.finish(&Ending::empty(), &mut out);
        out[*HEAD_BOB]
    }

    #[test]
    fn a_bobbing_head_scores_more_than_a_still_one() {
        let still = run(|_| 0.5);
        let bobbing = run(|t| 0.5 + 0.2 * (t * 6.0).sin());
        assert!(still < 1e-4, "{still}");
        assert!(bobbing > 0.1, "{bobbing}");
    }

    #[test]
    fn the_manifest_is_valid() {
        assert!(Plugin::manifest().validate().is_ok());
    }
}
