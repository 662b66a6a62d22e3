//! A clip: an individual simulated for some seconds exactly as the window
//! and `cet evolve` simulate it (the same seed, fixed steps of
//! [`STEP_DT`]), with what each exported frame needs recorded at a frame
//! rate: its draw list, where the following camera looks, and its pose.

use glam::{Quat, Vec3};
use phenotype_api::{DrawList, Gesture, Joint, Point3, Rotation, View};

use crate::{
    plugin::STEP_DT,
    plugin::{DrawLimits, Fault, Phenotype, Species},
    view::framing::Framing,
};

/// What to record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Seconds of simulated time.
    pub seconds: f32,
    /// Frames per second.
    pub fps: f32,
}

impl Timing {
    /// The number of frames: one at time 0 and one every `1 / fps` seconds
    /// before `seconds`, at least one.
    pub fn frames(&self) -> usize {
        ((self.seconds * self.fps).round() as usize).max(1)
    }
}

/// One recorded frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Simulated seconds since the phenotype was built: `k / fps` for
    /// frame `k`, or the time of the step it shows when its picture could
    /// not be blended between two steps.
    pub time: f32,
    /// The fixed step whose picture this frame shows, when it could not be
    /// blended between two (its `time` is then that step's); `None` for a
    /// frame at exactly `k / fps`.
    pub step: Option<usize>,
    /// What the phenotype drew.
    pub list: DrawList,
    /// Where a following 3D camera looks.
    pub target: Vec3,
    /// The root position and joint rotations, for species with a skeleton
    /// when a pose was asked for.
    pub pose: Option<(Point3, Vec<Rotation>)>,
}

/// A recorded clip.
#[derive(Debug, Clone)]
pub struct Clip {
    /// The species' view.
    pub view: View,
    /// The timing it was recorded with.
    pub timing: Timing,
    /// The joint hierarchy, when poses were recorded.
    pub skeleton: Option<Vec<Joint>>,
    /// The frames, in time order.
    pub frames: Vec<Frame>,
    /// How the whole clip is framed: a plane picture's area holds every
    /// frame.
    pub framing: Framing,
}

impl Clip {
    /// Each frame's time in seconds, exactly (`k / fps`, or its step's
    /// time), and the time the clip ends: one frame after the last.
    pub fn times(&self) -> (Vec<f64>, f64) {
        let fps = f64::from(self.timing.fps);
        let steps_per_second = f64::from(1.0 / STEP_DT).round();
        let times = (self.frames.iter().enumerate())
            .map(|(k, f)| {
                f.step
                    .map_or(k as f64 / fps, |s| s as f64 / steps_per_second)
            })
            .collect();
        (times, self.frames.len() as f64 / fps)
    }

    /// The view as the clip is shown: for a plane picture that draws past
    /// its declared space in any frame, the area that holds all of it (see
    /// [`crate::view::fit_plane`]); otherwise the species' view.
    pub fn shown_view(&self) -> View {
        self.framing.shown(&self.view)
    }
}

/// What the phenotype shows after one fixed step.
#[derive(Clone)]
struct Sample {
    list: DrawList,
    head: Option<Point3>,
    pose: Option<(Point3, Vec<Rotation>)>,
}

impl Sample {
    fn of(
        phenotype: &Phenotype,
        skeleton: Option<&[Joint]>,
        limits: &DrawLimits,
    ) -> Result<Self, Fault> {
        let mut list = DrawList::new();
        phenotype.draw(&mut list, limits)?;
        Ok(Self {
            list,
            head: phenotype.head()?,
            pose: match skeleton {
                Some(joints) => Some(phenotype.pose(joints.len())?),
                None => None,
            },
        })
    }

    /// The sample a fraction `t` of a step from `self` to `next`: poses
    /// always (root positions linearly, rotations by slerp), pictures when
    /// both steps draw the same things. `None` for a picture that cannot
    /// be blended.
    fn blend(&self, next: &Sample, t: f32) -> Option<Sample> {
        let lerp = |a: Point3, b: Point3| {
            Point3::new(
                a.x + (b.x - a.x) * t,
                a.y + (b.y - a.y) * t,
                a.z + (b.z - a.z) * t,
            )
        };
        let pose = match (&self.pose, &next.pose) {
            (Some((ra, qa)), Some((rb, qb))) => Some((
                lerp(*ra, *rb),
                qa.iter().zip(qb).map(|(a, b)| slerp(*a, *b, t)).collect(),
            )),
            _ => None,
        };
        Some(Sample {
            list: self.list.blend(&next.list, t)?,
            head: match (self.head, next.head) {
                (Some(a), Some(b)) => Some(lerp(a, b)),
                (a, _) => a,
            },
            pose,
        })
    }
}

/// The rotation a fraction `t` of the way from `a` to `b`, the short way.
fn slerp(a: Rotation, b: Rotation, t: f32) -> Rotation {
    let q = |r: Rotation| Quat::from_xyzw(r.x, r.y, r.z, r.w).normalize();
    let r = q(a).slerp(q(b), t);
    Rotation {
        x: r.x,
        y: r.y,
        z: r.z,
        w: r.w,
    }
}

/// Where frame `k` at `fps` falls among the fixed steps: the step at or
/// before it and how far towards the next (0 when it falls on a step, as
/// every frame does at a rate that divides the step rate).
fn place(k: usize, fps: f32) -> (usize, f32) {
    let steps_per_second = f64::from(1.0 / STEP_DT).round();
    let at = k as f64 * steps_per_second / f64::from(fps);
    let nearest = at.round();
    if (at - nearest).abs() < 1e-6 {
        return (nearest as usize, 0.0);
    }
    (at.floor() as usize, (at - at.floor()) as f32)
}

/// Builds individual `genes` with phenotype seed `seed`, steps it and
/// records [`Timing::frames`] frames, frame `k` at exactly `k / fps`
/// seconds, whatever the rate: between two fixed steps, poses and pictures
/// are blended from the two (the simulation itself only takes its own
/// steps, so the clip replays the scored run). A picture that cannot be
/// blended (its text changed, a shape appeared) takes the nearer step, and
/// its frame says that step's time. `poses` also records the skeleton and
/// a pose per frame (the species must have one). `progress` is told after
/// each frame.
pub fn record(
    species: &Species,
    genes: &[f32],
    seed: u64,
    gesture: Option<&Gesture>,
    timing: Timing,
    poses: bool,
    mut progress: impl FnMut(usize),
) -> Result<Clip, Fault> {
    let mut phenotype = species.build(genes, seed)?;
    if let Some(g) = gesture {
        phenotype.set_gesture(g)?;
    }
    let skeleton = if poses { phenotype.skeleton()? } else { None };
    let limits = DrawLimits::default();
    let count = timing.frames();
    let mut frames = Vec::with_capacity(count);
    let view = species.manifest().view;
    let mut framing = Framing::default();
    // The samples at step `at` and, once taken, at `at + 1` (the phenotype
    // is then one step further on).
    let mut at = 0usize;
    let mut now = Sample::of(&phenotype, skeleton.as_deref(), &limits)?;
    let mut next: Option<Sample> = None;
    let step = |phenotype: &mut Phenotype| -> Result<Sample, Fault> {
        phenotype.step(STEP_DT)?;
        Sample::of(phenotype, skeleton.as_deref(), &limits)
    };
    for k in 0..count {
        let (base, t) = place(k, timing.fps);
        while at < base {
            now = match next.take() {
                Some(n) => n,
                None => step(&mut phenotype)?,
            };
            at += 1;
        }
        let (sample, step) = if t == 0.0 {
            (now.clone(), None)
        } else {
            if next.is_none() {
                next = Some(step(&mut phenotype)?);
            }
            let after = next.as_ref().unwrap_or(&now);
            match now.blend(after, t) {
                Some(s) => (s, None),
                None if t < 0.5 => (now.clone(), Some(at)),
                None => (after.clone(), Some(at + 1)),
            }
        };
        framing.update(&view, &sample.list, sample.head, 1.0 / timing.fps);
        frames.push(Frame {
            time: step.map_or(k as f32 / timing.fps, |s| s as f32 * STEP_DT),
            step,
            list: sample.list,
            target: framing.target(),
            pose: sample.pose,
        });
        progress(k + 1);
    }
    Ok(Clip {
        view,
        timing,
        skeleton,
        frames,
        framing,
    })
}

#[cfg(test)]
mod tests {
    use phenotype_api::{Bounds, Capabilities, GeneInfo, Genes, Manifest, Point3};

    use super::*;
    use crate::{export::skeletal, plugin::Origin};

    /// Units per second the fixture's root glides at.
    const SPEED: f32 = 0.6;
    /// Radians per second its arm turns at.
    const SPIN: f32 = 1.5;

    /// A fixture whose root moves at constant speed and whose one arm
    /// turns at constant rate; its caption shows the step count, so its
    /// picture cannot be blended between steps.
    struct Glide;
    struct Glider {
        t: f32,
        steps: u32,
        captioned: bool,
    }

    impl phenotype_api::Species for Glide {
        type Phenotype = Glider;
        fn manifest() -> Manifest {
            Manifest::new("glide", "Glide", "1.0.0")
                .gene(GeneInfo::real("caption", "Caption", 0.0, 1.0))
                .capability(Capabilities::HEAD.with(Capabilities::SKELETON))
                .view(View::plane(Bounds::new(-1.0, -1.0, 10.0, 2.0)))
        }
        fn build(genes: &Genes<'_>, _seed: u64) -> Result<Glider, String> {
            Ok(Glider {
                t: 0.0,
                steps: 0,
                captioned: genes.value(0) > 0.5,
            })
        }
    }

    impl Glider {
        fn root(&self) -> Point3 {
            Point3::new(SPEED * self.t, 0.5, 0.0)
        }
    }

    impl phenotype_api::Phenotype for Glider {
        fn step(&mut self, dt: f32) {
            self.steps += 1;
            self.t = self.steps as f32 * dt;
        }
        fn draw(&self, out: &mut DrawList) {
            let r = self.root();
            out.line([r.x, r.y], [r.x + 0.3, r.y], Rgba::BLACK, 0.02);
            if self.captioned {
                out.text_at(
                    [0.0, 1.5],
                    0.2,
                    Rgba::BLACK,
                    &format!("step {}", self.steps),
                );
            }
        }
        fn head(&self) -> Option<Point3> {
            Some(self.root())
        }
        fn skeleton(&self) -> Vec<Joint> {
            vec![
                Joint::new("root", phenotype_api::NO_PARENT, Point3::new(0.0, 0.5, 0.0)),
                Joint::new("arm", 0, Point3::new(0.3, 0.0, 0.0)),
            ]
        }
        fn pose(&self, root: &mut Point3, rotations: &mut [Rotation]) {
            *root = self.root();
            let q = Quat::from_rotation_z(SPIN * self.t);
            rotations[0] = Rotation::IDENTITY;
            rotations[1] = Rotation::new(q.x, q.y, q.z, q.w);
        }
    }

    fn glide() -> Species {
        Species::from_module(phenotype_api::module_of::<Glide>(), Origin::Static("glide"))
            .expect("the fixture is valid")
    }

    fn clip(fps: f32, caption: f32) -> Clip {
        let timing = Timing { seconds: 2.0, fps };
        record(&glide(), &[caption], 0, None, timing, true, |_| {}).expect("records")
    }

    use phenotype_api::Rgba;

    #[test]
    fn frames_fall_at_exact_multiples_of_one_over_fps_at_any_rate() {
        for fps in [24.0, 25.0, 30.0, 12.5, 7.0] {
            let clip = clip(fps, 0.0);
            assert_eq!(clip.frames.len(), (2.0 * fps) as usize);
            for (k, f) in clip.frames.iter().enumerate() {
                let t = k as f32 / fps;
                assert!(
                    (f.time - t).abs() < 1e-5,
                    "{fps} fps, frame {k}: {}",
                    f.time
                );
                assert_eq!(f.step, None);
                let (root, rotations) = f.pose.as_ref().expect("a pose");
                // Blended between the steps around `t`: where the motion is
                // at `t` (linear motion is blended exactly, the turn by slerp).
                assert!((root.x - SPEED * t).abs() < 1e-5, "{fps} fps, frame {k}");
                let r = rotations[1];
                let q = Quat::from_xyzw(r.x, r.y, r.z, r.w);
                let angle = 2.0 * q.z.atan2(q.w);
                assert!((angle - SPIN * t).abs() < 1e-4, "{fps} fps, frame {k}");
            }
        }
    }

    #[test]
    fn every_bvh_frame_advances_the_root_by_speed_over_fps() {
        for fps in [24.0f32, 25.0, 30.0] {
            let bvh = skeletal::bvh(&clip(fps, 0.0)).expect("a BVH");
            let (_, motion) = bvh.split_once("MOTION\n").expect("a motion section");
            let frame_time: f32 = motion
                .lines()
                .find_map(|l| l.strip_prefix("Frame Time: "))
                .and_then(|t| t.trim().parse().ok())
                .expect("a frame time");
            assert!((frame_time - 1.0 / fps).abs() < 1e-6);
            let xs: Vec<f32> = motion
                .lines()
                .skip(2)
                .map(|l| l.split(' ').next().and_then(|x| x.parse().ok()).expect("x"))
                .collect();
            assert_eq!(xs.len(), (2.0 * fps) as usize);
            for (k, w) in xs.windows(2).enumerate() {
                let advance = w[1] - w[0];
                let want = SPEED / fps;
                assert!(
                    (advance - want).abs() <= 0.01 * want,
                    "{fps} fps, frame {k}: advance {advance}, want {want}"
                );
            }
        }
    }

    #[test]
    fn a_picture_that_cannot_be_blended_takes_the_nearer_step_and_says_its_time() {
        let clip = clip(25.0, 1.0);
        let mut stepped = 0;
        for (k, f) in clip.frames.iter().enumerate() {
            let t = k as f32 / 25.0;
            match f.step {
                Some(s) => {
                    stepped += 1;
                    assert!((f.time - s as f32 * STEP_DT).abs() < 1e-6);
                    assert!((f.time - t).abs() <= 0.5 * STEP_DT + 1e-6, "frame {k}");
                    assert_eq!(f.list.text(), format!("step {s}"));
                }
                None => assert!((f.time - t).abs() < 1e-5, "frame {k} is on a step"),
            }
        }
        // 25 fps meets a 60 Hz step only every fifth frame.
        assert_eq!(stepped, 40);
        let (times, end) = clip.times();
        assert_eq!(times.len(), 50);
        assert!((end - 2.0).abs() < 1e-9);
        assert!(times.windows(2).all(|w| w[0] < w[1]));
    }
}
