//! `reference-motion`, a fitness plugin: a reward for moving the head along
//! a reference trajectory loaded from a file.
//!
//! The file is a gesture file, as the window's "Save gesture..." and `cet
//! evolve --gesture` use it: `points = [[x, y, t], ...]` in the species'
//! view coordinates and seconds, with, for 3D species, the view plane it was
//! drawn on (`origin`, `right`, `up`). Set it with `--fitness-setting
//! reference-motion.file=PATH`; with no file set, the term is 0 for every
//! individual.
//!
//! At every step the reference is read at the same time since the start
//! (looping, so a short cycle stands for a repeated motion), and the head's
//! distance to it counts as `1 / (1 + (d / s)^2)`, `s` a tenth of the view's
//! diagonal. The raw value is the mean of that, 1 for a perfect match.
//! With `relative = true` both start from the same point, so the shape of
//! the motion counts and not where in the picture it happens.

use phenotype_api::{
    export_fitness, Context, Declared, Ending, Evaluator, FitnessInfo, FitnessManifest,
    FitnessPlugin, Needs, Observation, Point3, Term,
};
use serde::Deserialize;

/// The plugin.
pub struct ReferenceMotion;

/// The parts of a gesture file this plugin reads (others, such as the
/// comparison algorithm, are ignored).
#[derive(Debug, Deserialize)]
struct GestureFile {
    points: Vec<[f32; 3]>,
    #[serde(default)]
    origin: Option<[f32; 3]>,
    #[serde(default)]
    right: Option<[f32; 3]>,
    #[serde(default)]
    up: Option<[f32; 3]>,
}

/// A reference trajectory on a view plane.
#[derive(Debug, Clone)]
struct Reference {
    /// (x, y, seconds since the first point).
    points: Vec<[f32; 3]>,
    origin: [f32; 3],
    right: [f32; 3],
    up: [f32; 3],
}

impl Reference {
    fn parse(text: &str) -> Result<Self, String> {
        let file: GestureFile = toml::from_str(text).map_err(|e| e.to_string())?;
        if file.points.len() < 2 {
            return Err("it needs at least two points".into());
        }
        if file.points.iter().flatten().any(|v| !v.is_finite()) {
            return Err("a point is not a finite number".into());
        }
        let t0 = file.points[0][2];
        if file.points.windows(2).any(|w| w[1][2] < w[0][2]) {
            return Err("the points' times decrease".into());
        }
        let points: Vec<[f32; 3]> = file
            .points
            .iter()
            .map(|p| [p[0], p[1], p[2] - t0])
            .collect();
        if points.last().map_or(0.0, |p| p[2]) <= 0.0 {
            return Err("the points span no time".into());
        }
        Ok(Self {
            points,
            origin: file.origin.unwrap_or([0.0; 3]),
            right: file.right.unwrap_or([1.0, 0.0, 0.0]),
            up: file.up.unwrap_or([0.0, 1.0, 0.0]),
        })
    }

    /// The reference at `t` seconds, looping.
    fn at(&self, t: f32) -> (f32, f32) {
        let span = self.points[self.points.len() - 1][2];
        let t = t.rem_euclid(span);
        let k = self
            .points
            .partition_point(|p| p[2] <= t)
            .clamp(1, self.points.len() - 1);
        let (a, b) = (self.points[k - 1], self.points[k]);
        let f = if b[2] > a[2] {
            (t - a[2]) / (b[2] - a[2])
        } else {
            0.0
        };
        (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f)
    }

    /// A head position on the reference's plane.
    fn project(&self, p: Point3) -> (f32, f32) {
        let d = [
            p.x - self.origin[0],
            p.y - self.origin[1],
            p.z - self.origin[2],
        ];
        let dot = |v: [f32; 3]| d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
        (dot(self.right), dot(self.up))
    }
}

/// One phenotype's measurement.
pub struct Measure {
    reference: Option<Reference>,
    relative: bool,
    scale: f32,
    /// The head's and the reference's first positions (relative mode).
    start: Option<((f32, f32), (f32, f32))>,
    sum: f64,
    seen: u32,
}

/// The plugin's one function, the reference-motion reward, declared once: the handle is
/// its slot in `finish`'s `out`.
static REFERENCE_MOTION: Declared<Term> = Declared::new(|d| {
    d.term(FitnessInfo::reward(
        "reference-motion",
        "Reference motion",
        0.0,
        "Mean closeness of the head to the reference trajectory, 0 to 1",
    ))
});

impl FitnessPlugin for ReferenceMotion {
    type Evaluator = Measure;

    fn manifest() -> FitnessManifest {
        FitnessManifest::new("reference-motion", "Reference motion", "1.0.0")
            .explanation(
                "A reward for moving the head along a trajectory loaded from a gesture file \
                 (points = [[x, y, t], ...]), read at the same time since the start and looped: \
                 1 for a perfect match. Set the file with --fitness-setting \
                 reference-motion.file=PATH.",
            )
            .needs(Needs::HEAD)
            .declare(&REFERENCE_MOTION)
            .setting(
                "file",
                "Reference file",
                "",
                "A gesture file (TOML) holding the reference trajectory; empty for none",
            )
            .setting(
                "relative",
                "Relative",
                "false",
                "true to compare the motion from a common start, not positions in the picture",
            )
    }

    fn begin(context: &Context) -> Result<Measure, String> {
        let file = context.setting("file").unwrap_or("").trim();
        let reference = if file.is_empty() {
            None
        } else {
            let text = std::fs::read_to_string(file)
                .map_err(|e| format!("cannot read the reference file {file}: {e}"))?;
            Some(
                Reference::parse(&text)
                    .map_err(|e| format!("the reference file {file} is not a gesture file: {e}"))?,
            )
        };
        let relative = match context.setting("relative").unwrap_or("false").trim() {
            "true" => true,
            "false" | "" => false,
            other => {
                return Err(format!(
                    "setting `relative` is `{other}`: expected true or false"
                ))
            }
        };
        let b = context.view.bounds;
        let diagonal = ((b.max_x - b.min_x).powi(2) + (b.max_y - b.min_y).powi(2)).sqrt();
        Ok(Measure {
            reference,
            relative,
            scale: (0.1 * diagonal).max(1e-6),
            start: None,
            sum: 0.0,
            seen: 0,
        })
    }
}

impl Evaluator for Measure {
    fn observe(&mut self, o: &Observation<'_>) {
        let (Some(reference), Some(head)) = (&self.reference, o.head()) else {
            return;
        };
        let mut h = reference.project(head);
        let mut r = reference.at(o.time);
        if self.relative {
            let (h0, r0) = *self.start.get_or_insert((h, r));
            h = (h.0 - h0.0, h.1 - h0.1);
            r = (r.0 - r0.0, r.1 - r0.1);
        }
        let d = ((h.0 - r.0).powi(2) + (h.1 - r.1).powi(2)).sqrt() / self.scale;
        self.sum += f64::from(1.0 / (1.0 + d * d));
        self.seen += 1;
    }

    fn finish(&self, _: &Ending<'_>, out: &mut [f32]) {
        out[*REFERENCE_MOTION] = if self.seen == 0 {
            0.0
        } else {
            (self.sum / f64::from(self.seen)) as f32
        };
    }
}

export_fitness!(ReferenceMotion);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::{Bounds, View};

    const BOB: &str = "points = [[0.0, 1.0, 0.0], [0.0, 1.2, 0.5], [0.0, 1.0, 1.0]]\n";

    fn context(file: &std::path::Path) -> Context {
        Context::for_view(View::plane(Bounds::new(-1.0, 0.0, 1.0, 2.0)))
            .with_setting("file", &file.display().to_string())
    }

    fn run(m: &mut Measure, head: impl Fn(f32) -> (f32, f32)) -> f32 {
        for k in 1..=600 {
            let t = k as f32 / 60.0;
            let (x, y) = head(t);
            m.observe(&Observation::at(t).with_head(Point3::new(x, y, 0.0)));
        }
        let mut out = [0.0];
        m.finish(&Ending::empty(), &mut out);
        out[*REFERENCE_MOTION]
    }

    fn bob(t: f32) -> (f32, f32) {
        let p = t.rem_euclid(1.0);
        (0.0, 1.0 + 0.2 * (1.0 - (2.0 * p - 1.0).abs()))
    }

    #[test]
    fn following_the_reference_scores_near_one_and_better_than_standing() {
        let dir = std::env::temp_dir().join(format!("cet-refmotion-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("bob.toml");
        std::fs::write(&file, BOB).unwrap();
        let follow = run(&mut ReferenceMotion::begin(&context(&file)).unwrap(), bob);
        let stand = run(
            &mut ReferenceMotion::begin(&context(&file)).unwrap(),
            |_| (0.5, 0.5),
        );
        assert!(follow > 0.99, "{follow}");
        assert!(stand < 0.5 * follow, "{stand} vs {follow}");
        // Relative: the same motion elsewhere in the picture matches too.
        let moved = |t| {
            let (x, y) = bob(t);
            (x + 0.7, y - 0.6)
        };
        let absolute = run(&mut ReferenceMotion::begin(&context(&file)).unwrap(), moved);
        let relative = run(
            &mut ReferenceMotion::begin(&context(&file).with_setting("relative", "true")).unwrap(),
            moved,
        );
        assert!(relative > 0.95 && absolute < 0.5, "{relative} {absolute}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn no_file_scores_zero_and_a_bad_file_is_a_clear_error() {
        let none = Context::for_view(View::plane(Bounds::new(-1.0, 0.0, 1.0, 2.0)));
        assert_eq!(run(&mut ReferenceMotion::begin(&none).unwrap(), bob), 0.0);
        let missing = none.clone().with_setting("file", "/no/such/reference.toml");
        let err = ReferenceMotion::begin(&missing).err().unwrap();
        assert!(err.contains("/no/such/reference.toml"), "{err}");
        assert!(Reference::parse("points = [[0.0, 0.0, 0.0]]").is_err());
        assert!(Reference::parse("points = [[0.0, 0.0, 1.0], [0.0, 0.0, 0.5]]").is_err());
        let bad = none.with_setting("relative", "maybe");
        assert!(ReferenceMotion::begin(&bad)
            .err()
            .unwrap()
            .contains("maybe"));
    }

    #[test]
    fn the_manifest_is_valid() {
        assert!(ReferenceMotion::manifest().validate().is_ok());
    }
}
