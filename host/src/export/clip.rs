//! A clip: an individual simulated for some seconds exactly as the window
//! and `cet evolve` simulate it (the same seed, fixed steps of
//! [`STEP_DT`]), with what each exported frame needs recorded at a frame
//! rate: its draw list, where the following camera looks, and its pose.

use glam::Vec3;
use phenotype_api::{DrawList, Gesture, Joint, Point3, Rotation, View};

use crate::{
    plugin::STEP_DT,
    plugin::{DrawLimits, Fault, Species},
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
    /// Simulated seconds since the phenotype was built.
    pub time: f32,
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
    /// The view as the clip is shown: for a plane picture that draws past
    /// its declared space in any frame, the area that holds all of it (see
    /// [`crate::view::fit_plane`]); otherwise the species' view.
    pub fn shown_view(&self) -> View {
        self.framing.shown(&self.view)
    }
}

/// Builds individual `genes` with phenotype seed `seed`, steps it and
/// records [`Timing::frames`] frames; `poses` also records its skeleton and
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
    let mut steps = 0usize;
    let view = species.manifest().view;
    let mut framing = Framing::default();
    for k in 0..count {
        let time = k as f32 / timing.fps;
        // Step until the simulation reaches the frame's time (to within
        // half a step, so 30 fps takes exactly two 60 Hz steps a frame).
        while (steps as f32 + 0.5) * STEP_DT <= time {
            phenotype.step(STEP_DT)?;
            steps += 1;
        }
        let mut list = DrawList::new();
        phenotype.draw(&mut list, &limits)?;
        let head = phenotype.head()?;
        framing.update(&view, &list, head, 1.0 / timing.fps);
        let pose = match &skeleton {
            Some(joints) => Some(phenotype.pose(joints.len())?),
            None => None,
        };
        frames.push(Frame {
            time: steps as f32 * STEP_DT,
            list,
            target: framing.target(),
            pose,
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
