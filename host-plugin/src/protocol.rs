//! The messages the two sides of the process boundary exchange, one
//! postcard message each way per request (see [`crate::wire`]): what a
//! plugin host is asked (`Request`, `StageRequest`) and what it answers
//! (`Reply`, `StageReply`), a fault as it crosses (`WireFault`), and
//! what a child loads besides its species ([`Attachments`]).

use std::path::PathBuf;

use phenotype_api::{DrawList, FitnessManifest, Gesture, Joint, Manifest, Point3, Rotation};
use serde::{Deserialize, Serialize};

use crate::{DrawLimits, Fault, Job, Measured};

/// A fault as it crosses the process boundary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct WireFault {
    call: String,
    bad_output: bool,
    message: String,
}

impl From<&Fault> for WireFault {
    fn from(f: &Fault) -> Self {
        match f {
            Fault::Plugin { call, message } => Self {
                call: (*call).to_owned(),
                bad_output: false,
                message: message.clone(),
            },
            Fault::BadOutput { call, problem } => Self {
                call: (*call).to_owned(),
                bad_output: true,
                message: problem.clone(),
            },
            Fault::Process { what } => Self {
                call: "process".to_owned(),
                bad_output: false,
                message: what.clone(),
            },
        }
    }
}

impl WireFault {
    /// The fault it stands for.
    pub(crate) fn into_fault(self) -> Fault {
        // `Fault` names calls with static strings: map back to them.
        const CALLS: [&str; 13] = [
            "build",
            "step",
            "draw",
            "fitness",
            "head",
            "set_gesture",
            "descriptor",
            "skeleton",
            "pose",
            "manifest",
            "begin",
            "observe",
            "finish",
        ];
        let call = CALLS
            .iter()
            .find(|c| **c == self.call)
            .copied()
            .unwrap_or("plugin");
        if self.bad_output {
            Fault::BadOutput {
                call,
                problem: self.message,
            }
        } else {
            Fault::Plugin {
                call,
                message: self.message,
            }
        }
    }
}

/// A request to a plugin host.
#[derive(Debug, Serialize, Deserialize)]
pub(super) enum Request {
    /// Run these evaluations (in parallel on `threads` threads), with the
    /// attached fitness plugins of `active` measuring.
    Evaluate {
        jobs: Vec<Job>,
        threads: usize,
        active: Vec<bool>,
    },
    /// One of the interface's requests about the phenotypes it shows (see
    /// [`super::stage`]).
    Stage(crate::protocol::StageRequest),
}

/// A message from a plugin host.
#[derive(Debug, Serialize, Deserialize)]
pub(super) enum Reply {
    /// The plugin loaded; its manifest and the notes the host made about it.
    Loaded(Box<Manifest>, Vec<String>),
    /// The file is a fitness plugin and loaded; its manifest.
    LoadedFitness(Box<FitnessManifest>),
    /// The plugin did not load, for this reason.
    LoadFailed { kind: String, reason: String },
    /// Per evaluation of the batch, in order, its measurements or its
    /// fault. (While they run, the progress file says which runs where.)
    Evaluated(Vec<Result<Measured, WireFault>>),
    /// The answer to a [`Request::Stage`].
    Stage(crate::protocol::StageReply),
}
// ---- the child ---------------------------------------------------------------

/// What a plugin host loads besides its species: the fitness plugins
/// attached to it in the parent, with their settings, so that the child's
/// species reports the same terms.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Attachments {
    /// The fitness plugin files, in the order their terms come.
    pub files: Vec<PathBuf>,
    /// Their settings: (plugin id, setting id, value).
    pub settings: Vec<(String, String, String)>,
    /// The species' data folder, when it declares one and it exists
    /// ([`phenotype_api::Capabilities::DATA_FOLDER`]): the child may read
    /// it and is told where it is.
    pub data: Option<PathBuf>,
}

impl Attachments {
    /// Only the data folder of the species in `file` with `manifest`.
    pub fn data_of(file: &std::path::Path, manifest: &phenotype_api::Manifest) -> Self {
        Self {
            data: crate::jail::data_folder(file, manifest),
            ..Self::default()
        }
    }

    /// What `species` has attached.
    pub fn of(species: &crate::Species) -> Self {
        let mut a = match species.origin() {
            crate::Origin::File(file) => Self::data_of(file, species.manifest()),
            _ => Self::default(),
        };
        for attached in species.fitness_plugins() {
            a.files.push(attached.plugin.origin().clone());
            for (id, value) in &attached.settings {
                a.settings
                    .push((attached.plugin.id().to_owned(), id.clone(), value.clone()));
            }
        }
        a
    }

    /// As arguments of the hidden `plugin-host` command.
    pub(crate) fn args(&self) -> Vec<String> {
        let mut args = Vec::new();
        for f in &self.files {
            args.push("--fitness".to_owned());
            args.push(f.display().to_string());
        }
        for (p, s, v) in &self.settings {
            args.push("--fitness-setting".to_owned());
            args.push(format!("{p}.{s}={v}"));
        }
        args
    }
}

/// What one phenotype showed after a frame: its checked drawing, the
/// warning if it was capped, and its head.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Drawing {
    /// The drawing, checked and capped.
    pub list: DrawList,
    /// Why it was capped, if it was.
    pub warning: Option<String>,
    /// The tracked point, if the species has one.
    pub head: Option<Point3>,
}

/// How to build one phenotype.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct BuildOrder {
    /// The host's name for it.
    pub(crate) handle: u64,
    pub(crate) genes: Vec<f32>,
    pub(crate) seed: u64,
    /// The user's gesture, handed over once it is built.
    pub(crate) gesture: Option<Gesture>,
}

/// A message from the interface to a stage's child.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) enum StageRequest {
    /// Drop these phenotypes (no answer).
    Forget(Vec<u64>),
    /// Build `builds`, then step each of `handles` `steps` times by `dt`
    /// and draw it.
    Frame {
        /// Phenotypes to build first.
        builds: Vec<BuildOrder>,
        /// Which phenotypes, in the order of the answer.
        handles: Vec<u64>,
        /// Steps per phenotype (0 draws only).
        steps: u32,
        /// Seconds per step.
        dt: f32,
        /// The drawing limits.
        limits: DrawLimits,
    },
    /// One call on one phenotype (built first, if `build` says how).
    Call {
        /// The phenotype to build first, if it is not yet.
        build: Option<BuildOrder>,
        /// The phenotype.
        handle: u64,
        /// The call.
        call: Call,
    },
}

/// A single call on a phenotype: the entry points of [`Phenotype`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) enum Call {
    /// Advance by this many seconds.
    Step(f32),
    /// Draw within these limits.
    Draw(DrawLimits),
    /// The tracked point.
    Head,
    /// Hand it a gesture.
    SetGesture(Gesture),
    /// The joint hierarchy.
    Skeleton,
    /// The pose of a skeleton of this many joints.
    Pose(usize),
    /// The behaviour descriptors.
    Descriptor,
    /// The species' own fitness terms (this many).
    Fitness(usize),
}

impl Call {
    pub(crate) fn name(&self) -> &'static str {
        match self {
            Call::Step(_) => "step",
            Call::Draw(_) => "draw",
            Call::Head => "head",
            Call::SetGesture(_) => "set_gesture",
            Call::Skeleton => "skeleton",
            Call::Pose(_) => "pose",
            Call::Descriptor => "descriptor",
            Call::Fitness(_) => "fitness",
        }
    }
}

/// A stage child's answer.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) enum StageReply {
    /// Per handle of the frame, its drawing or its fault (a faulted
    /// phenotype is dropped).
    Framed(Vec<Result<Drawing, WireFault>>),
    /// The answer to a [`StageRequest::Call`].
    Answer(Result<Answer, WireFault>),
}

/// What a single call returned.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) enum Answer {
    /// Nothing (step, set_gesture).
    Done,
    /// A drawing.
    Drawing(Drawing),
    /// The tracked point.
    Head(Option<Point3>),
    /// The joints.
    Skeleton(Option<Vec<Joint>>),
    /// The root position and the joint rotations.
    Pose(Point3, Vec<Rotation>),
    /// Numbers (descriptors, fitness terms).
    Values(Vec<f32>),
}

/// The calls a stage's progress file names (by index + 1).
pub(crate) const PROGRESS_CALLS: [&str; 11] = [
    "build",
    "drop",
    "step",
    "draw",
    "head",
    "set_gesture",
    "skeleton",
    "pose",
    "descriptor",
    "fitness",
    "",
];

/// A message as the start of its debug form: a garbled answer can be
/// megabytes of drawings, too long for a fault on a window.
pub(crate) fn brief(message: &impl std::fmt::Debug) -> String {
    let text = format!("{message:?}");
    match text.char_indices().nth(160) {
        Some((cut, _)) => format!("{}...", &text[..cut]),
        None => text,
    }
}
