//! The phenotypes on screen, in their species' own process.
//!
//! With isolation on, the interface never calls a species' code itself. Each
//! species gets a *stage*: a plugin host (see [`super::isolation`]) that
//! holds the phenotypes the windows show, by handle. The host side is
//! [`Stage`]; a [`super::Phenotype`] of an isolated species is a handle into
//! it, so every caller (the grid, the previews, export) works unchanged,
//! one message per call. The grid's frame is one message for all its
//! windows: [`Stage::frame`] steps every phenotype and returns every drawing.
//!
//! Who calls what: the interface thread calls [`Stage::frame`] once per frame
//! per species shown; a preview, an export worker or a gene edit may call
//! the single calls from any thread (a stage serialises its messages). The
//! stage owns its child; the child owns the phenotypes; the host owns a
//! [`Drawing`] once it arrives and checks it like any plugin output.
//!
//! A fault: before each call into the plugin the child writes the handle it
//! is about to call, and which call, into a small shared file
//! (`--progress`). When the child
//! crashes, exits or misses the deadline, the stage kills it, reads that
//! file, and blames that phenotype alone: it becomes a [`Fault`] naming what
//! happened ("crashed with SIGSEGV during step"). The next message starts a
//! fresh child and builds every other phenotype again from its genes, seed
//! and gesture, so the other windows go on (from the start of their motion).

use std::{
    collections::HashMap,
    io::Write,
    path::{Path, PathBuf},
    sync::Mutex,
    time::Duration,
};

use memmap2::MmapMut;
use phenotype_api::{DrawList, Gesture, Joint, Point3, Rotation};
use serde::{Deserialize, Serialize};

use super::{
    isolation::{
        handshake, Attachments, HostProcess, Isolation, Reply, Request, Silence, WireFault,
    },
    DrawLimits, Fault, Phenotype, Species,
};

/// How long the child may take to answer one message of the interface
/// before it is stopped as hung.
pub const DISPLAY_DEADLINE: Duration = Duration::from_secs(5);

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

/// A message from the interface to a stage's child.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) enum StageRequest {
    /// Build phenotype `handle` (and hand it `gesture`).
    Build {
        /// The host's name for it.
        handle: u64,
        /// Its genes.
        genes: Vec<f32>,
        /// Its seed.
        seed: u64,
        /// The user's gesture, if any.
        gesture: Option<Gesture>,
    },
    /// Drop these phenotypes (no answer).
    Forget(Vec<u64>),
    /// Step each of `handles` `steps` times by `dt`, then draw it.
    Frame {
        /// Which phenotypes, in the order of the answer.
        handles: Vec<u64>,
        /// Steps per phenotype (0 draws only).
        steps: u32,
        /// Seconds per step.
        dt: f32,
        /// The drawing limits.
        limits: DrawLimits,
    },
    /// One call on one phenotype.
    Call {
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
    fn name(&self) -> &'static str {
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
    /// The phenotype was built, or why not.
    Built(Result<(), WireFault>),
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

// ---- the child ---------------------------------------------------------------

/// The child's side: the phenotypes it holds for the interface.
pub(super) struct Shown<'a> {
    species: &'a Species,
    phenotypes: HashMap<u64, Phenotype>,
    progress: Option<MmapMut>,
}

impl<'a> Shown<'a> {
    /// Phenotypes of `species`, telling the host which one it calls through
    /// `progress` (when given and mappable).
    pub(super) fn new(species: &'a Species, progress: Option<&Path>) -> Self {
        let progress = progress.and_then(|p| {
            let file = std::fs::OpenOptions::new()
                .read(true)
                .write(true)
                .open(p)
                .ok()?;
            // SAFETY: the file is private to this child and its host, which
            // only reads it after this process has ended.
            unsafe { MmapMut::map_mut(&file).ok() }.filter(|m| m.len() >= PROGRESS_BYTES)
        });
        Self {
            species,
            phenotypes: HashMap::new(),
            progress,
        }
    }

    /// Records that `call` of `handle` (or, with `None`, nothing) is
    /// being made.
    fn mark(&mut self, handle: Option<u64>, call: &str) {
        if let Some(m) = &mut self.progress {
            let v = handle.map_or(0, |h| h.wrapping_add(1));
            m[..8].copy_from_slice(&v.to_le_bytes());
            m[8] = PROGRESS_CALLS
                .iter()
                .position(|c| *c == call)
                .map_or(0, |k| k as u8 + 1);
        }
    }

    /// Serves one request; `None` for those without an answer.
    pub(super) fn serve(&mut self, request: StageRequest) -> Option<StageReply> {
        let reply = match request {
            StageRequest::Build {
                handle,
                genes,
                seed,
                gesture,
            } => {
                self.mark(Some(handle), "build");
                let built = self.species.build(&genes, seed).and_then(|mut p| {
                    if let Some(g) = &gesture {
                        p.set_gesture(g)?;
                    }
                    Ok(p)
                });
                StageReply::Built(match built {
                    Ok(p) => {
                        self.phenotypes.insert(handle, p);
                        Ok(())
                    }
                    Err(f) => Err(WireFault::from(&f)),
                })
            }
            StageRequest::Forget(handles) => {
                for h in handles {
                    self.mark(Some(h), "drop");
                    self.phenotypes.remove(&h);
                }
                self.mark(None, "");
                return None;
            }
            StageRequest::Frame {
                handles,
                steps,
                dt,
                limits,
            } => {
                let mut out = Vec::with_capacity(handles.len());
                for h in handles {
                    let drawn = match self.phenotypes.remove(&h) {
                        Some(mut p) => {
                            let mut d = Drawing::default();
                            self.mark(Some(h), "step");
                            let mut r = (0..steps).try_for_each(|_| p.step(dt));
                            if r.is_ok() {
                                self.mark(Some(h), "draw");
                                r = p.draw(&mut d.list, &limits).map(|w| d.warning = w);
                            }
                            if r.is_ok() {
                                self.mark(Some(h), "head");
                                r = p.head().map(|head| d.head = head);
                            }
                            if r.is_ok() {
                                self.phenotypes.insert(h, p);
                            } else {
                                // Dropped here, where a panic in its drop
                                // is blamed on it too.
                                self.mark(Some(h), "drop");
                                drop(p);
                            }
                            r.map(|()| d)
                        }
                        None => Err(Fault::Plugin {
                            call: "step",
                            message: "no such phenotype in the plugin's process".into(),
                        }),
                    };
                    out.push(drawn.map_err(|f| WireFault::from(&f)));
                }
                StageReply::Framed(out)
            }
            StageRequest::Call { handle, call } => {
                self.mark(Some(handle), call.name());
                let answer = match self.phenotypes.get_mut(&handle) {
                    Some(p) => answer(p, call),
                    None => Err(Fault::Plugin {
                        call: call.name(),
                        message: "no such phenotype in the plugin's process".into(),
                    }),
                };
                StageReply::Answer(answer.map_err(|f| WireFault::from(&f)))
            }
        };
        self.mark(None, "");
        Some(reply)
    }
}

/// The progress file: the handle + 1 (0: none) as a little-endian `u64`,
/// then the call, as its index in [`PROGRESS_CALLS`] + 1.
const PROGRESS_BYTES: usize = 9;

/// The calls the progress file names.
const PROGRESS_CALLS: [&str; 11] = [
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

/// Steps `p` `steps` times by `dt` and draws it into `out` (reusing its
/// space), in whichever process it lives.
pub fn advance(
    p: &mut Phenotype,
    steps: u32,
    dt: f32,
    limits: &DrawLimits,
    out: &mut Drawing,
) -> Result<(), Fault> {
    for _ in 0..steps {
        p.step(dt)?;
    }
    out.warning = p.draw(&mut out.list, limits)?;
    out.head = p.head()?;
    Ok(())
}

impl Drawing {
    /// The checks every plugin drawing gets in the host: capped to
    /// `limits`, every point finite, a finite head.
    fn checked(mut self, limits: &DrawLimits) -> Result<Self, Fault> {
        let warning = super::species::check_drawing(&mut self.list, limits)?;
        self.warning = warning.or(self.warning);
        self.head = super::species::check_head(self.head)?;
        Ok(self)
    }
}

fn answer(p: &mut Phenotype, call: Call) -> Result<Answer, Fault> {
    Ok(match call {
        Call::Step(dt) => {
            p.step(dt)?;
            Answer::Done
        }
        Call::Draw(limits) => {
            let mut d = Drawing::default();
            d.warning = p.draw(&mut d.list, &limits)?;
            Answer::Drawing(d)
        }
        Call::Head => Answer::Head(p.head()?),
        Call::SetGesture(g) => {
            p.set_gesture(&g)?;
            Answer::Done
        }
        Call::Skeleton => Answer::Skeleton(p.skeleton()?),
        Call::Pose(joints) => {
            let (root, rotations) = p.pose(joints)?;
            Answer::Pose(root, rotations)
        }
        Call::Descriptor => Answer::Values(p.descriptor()?),
        Call::Fitness(n) => {
            let mut out = vec![0.0; n];
            p.fitness(&mut out)?;
            Answer::Values(out)
        }
    })
}

// ---- the host ----------------------------------------------------------------

/// How to build a phenotype again in a fresh child.
#[derive(Debug, Clone)]
struct Recipe {
    genes: Vec<f32>,
    seed: u64,
    gesture: Option<Gesture>,
}

/// The phenotype a child was calling when it went silent, and which call.
type Culprit = (u64, &'static str);

/// A running child and the file it reports its progress through.
struct Running {
    process: HostProcess,
    progress: MmapMut,
    // Removed with the child's progress file when the child is replaced.
    _folder: tempfile::TempDir,
}

#[derive(Default)]
struct State {
    running: Option<Running>,
    next_handle: u64,
    recipes: HashMap<u64, Recipe>,
    dead: HashMap<u64, Fault>,
    forgotten: Vec<u64>,
}

/// One species' phenotypes on screen, in a child process of their own (see
/// the module's documentation). Started on first use; dropping it stops the
/// child, so the plugin's library is mapped nowhere once its species is
/// replaced.
pub struct Stage {
    isolation: Isolation,
    file: PathBuf,
    deadline: Duration,
    state: Mutex<State>,
}

impl std::fmt::Debug for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stage").field("file", &self.file).finish()
    }
}

impl Stage {
    /// A stage for the species in `file`; each message may take the
    /// isolation's display deadline ([`DISPLAY_DEADLINE`] unless set).
    pub fn new(isolation: &Isolation, file: &Path) -> Self {
        Self {
            isolation: isolation.clone(),
            file: file.to_path_buf(),
            deadline: isolation.display_deadline,
            state: Mutex::new(State::default()),
        }
    }

    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Whether the child is running (it starts on first use).
    pub fn is_running(&self) -> bool {
        self.state().running.is_some()
    }

    /// The child's process id, if it is running.
    pub fn child_id(&self) -> Option<u32> {
        self.state().running.as_ref().map(|r| r.process.id())
    }

    /// Builds a phenotype in the child and returns its handle.
    pub fn build(&self, genes: &[f32], seed: u64, gesture: Option<&Gesture>) -> Result<u64, Fault> {
        let mut state = self.state();
        let handle = state.next_handle;
        state.next_handle += 1;
        let recipe = Recipe {
            genes: genes.to_vec(),
            seed,
            gesture: gesture.cloned(),
        };
        // A fresh child builds every recipe, this one included.
        let fresh = state.running.is_none();
        state.recipes.insert(handle, recipe.clone());
        self.ensure_running(&mut state)?;
        if fresh {
            return match state.dead.get(&handle) {
                Some(f) => Err(f.clone()),
                None => Ok(handle),
            };
        }
        match self.build_in_child(&mut state, handle, &recipe) {
            Ok(()) => Ok(handle),
            Err(f) => Err(f),
        }
    }

    /// Sends one build; on a fault the handle is dead.
    fn build_in_child(&self, state: &mut State, handle: u64, r: &Recipe) -> Result<(), Fault> {
        let request = StageRequest::Build {
            handle,
            genes: r.genes.clone(),
            seed: r.seed,
            gesture: r.gesture.clone(),
        };
        let result = match self.exchange(state, request) {
            Ok(StageReply::Built(Ok(()))) => Ok(()),
            Ok(StageReply::Built(Err(w))) => Err(w.into_fault()),
            Ok(other) => Err(protocol_fault("build", &other)),
            Err((silence, _)) => Err(process_fault(&silence, "build")),
        };
        if let Err(f) = &result {
            state.recipes.remove(&handle);
            state.dead.insert(handle, f.clone());
        }
        result
    }

    /// Starts the child if it is not running and builds every recipe in it.
    fn ensure_running(&self, state: &mut State) -> Result<(), Fault> {
        if state.running.is_some() {
            return Ok(());
        }
        let folder = tempfile::Builder::new()
            .prefix("cet-stage-")
            .tempdir()
            .map_err(|e| start_fault(&format!("no scratch folder ({e})")))?;
        let path = folder.path().join("progress");
        let progress = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(&path)
            .and_then(|mut f| {
                f.write_all(&[0; PROGRESS_BYTES])?;
                // SAFETY: the file is private to this stage and its child,
                // which only writes its first PROGRESS_BYTES bytes.
                unsafe { MmapMut::map_mut(&f) }
            })
            .map_err(|e| start_fault(&format!("no progress file ({e})")))?;
        let mut process = HostProcess::start(
            &self.isolation,
            &self.file,
            false,
            &Attachments::default(),
            Some(&path),
        )
        .map_err(|e| start_fault(&e.to_string()))?;
        handshake(&mut process, &self.file).map_err(|e| start_fault(&e.reason))?;
        state.running = Some(Running {
            process,
            progress,
            _folder: folder,
        });
        // Those forgotten died with the old child.
        state.forgotten.clear();
        let mut handles: Vec<u64> = state.recipes.keys().copied().collect();
        handles.sort_unstable();
        for h in handles {
            let Some(recipe) = state.recipes.get(&h).cloned() else {
                continue;
            };
            if state.running.is_none() {
                // A build crashed the child: start again for the rest.
                return self.ensure_running(state);
            }
            let _ = self.build_in_child(state, h, &recipe);
        }
        if state.running.is_none() {
            return self.ensure_running(state);
        }
        Ok(())
    }

    /// Sends `request` (after any pending forgets) and waits for the
    /// answer. On silence the child is stopped; the phenotype it was calling
    /// (read from the progress file) comes back with the silence, and is
    /// dead.
    fn exchange(
        &self,
        state: &mut State,
        request: StageRequest,
    ) -> Result<StageReply, (Silence, Option<Culprit>)> {
        let Some(running) = state.running.as_mut() else {
            return Err((Silence::Ended("was not running".into()), None));
        };
        let forgotten = std::mem::take(&mut state.forgotten);
        let mut outcome = Ok(());
        if !forgotten.is_empty() {
            outcome = running
                .process
                .request(&Request::Stage(StageRequest::Forget(forgotten)));
        }
        let outcome = outcome
            .and_then(|()| running.process.request(&Request::Stage(request)))
            .and_then(|()| running.process.next(self.deadline));
        match outcome {
            Ok(Reply::Stage(reply)) => Ok(reply),
            Ok(other) => {
                let silence = Silence::Garbled(format!("{other:?}"));
                Err((silence, self.stop(state)))
            }
            Err(silence) => Err((silence, self.stop(state))),
        }
    }

    /// Kills the child and returns the handle it was calling, if any, and
    /// which call.
    fn stop(&self, state: &mut State) -> Option<Culprit> {
        let running = state.running.take()?;
        let Running {
            process, progress, ..
        } = running;
        // Killed and reaped first: then the file says where it stopped.
        drop(process);
        let mut v = [0u8; 8];
        v.copy_from_slice(&progress[..8]);
        let v = u64::from_le_bytes(v);
        let call = progress[8]
            .checked_sub(1)
            .and_then(|k| PROGRESS_CALLS.get(usize::from(k)))
            .copied()
            .unwrap_or("a call");
        (v != 0).then(|| (v.wrapping_sub(1), call))
    }

    /// One call on phenotype `handle`.
    pub(crate) fn call(&self, handle: u64, call: Call) -> Result<Answer, Fault> {
        let mut state = self.state();
        if let Some(f) = state.dead.get(&handle) {
            return Err(f.clone());
        }
        if let (Call::SetGesture(g), Some(r)) = (&call, state.recipes.get_mut(&handle)) {
            r.gesture = Some(g.clone());
        }
        self.ensure_running(&mut state)?;
        if let Some(f) = state.dead.get(&handle) {
            return Err(f.clone());
        }
        let name = call.name();
        let result = match self.exchange(&mut state, StageRequest::Call { handle, call }) {
            Ok(StageReply::Answer(Ok(a))) => Ok(a),
            Ok(StageReply::Answer(Err(w))) => Err(w.into_fault()),
            Ok(other) => Err(protocol_fault(name, &other)),
            Err((silence, _)) => Err(process_fault(&silence, name)),
        };
        if let Err(f) = &result {
            state.recipes.remove(&handle);
            state.dead.insert(handle, f.clone());
        }
        result
    }

    /// Steps each of `handles` `steps` times by `dt` and draws it, in one
    /// message: per handle, its checked drawing or its fault. A
    /// phenotype that crashes or hangs the child is blamed alone; the
    /// others are built again in a fresh child and this frame is run again.
    pub fn frame(
        &self,
        handles: &[u64],
        steps: u32,
        dt: f32,
        limits: &DrawLimits,
    ) -> Vec<Result<Drawing, Fault>> {
        let mut state = self.state();
        let mut results: Vec<Option<Result<Drawing, Fault>>> = handles
            .iter()
            .map(|h| state.dead.get(h).map(|f| Err(f.clone())))
            .collect();
        // Each round blames one phenotype or ends.
        for _ in 0..=handles.len() {
            if let Err(f) = self.ensure_running(&mut state) {
                for (h, r) in handles.iter().zip(results.iter_mut()) {
                    if r.is_none() {
                        *r = Some(Err(state.dead.get(h).cloned().unwrap_or_else(|| f.clone())));
                    }
                }
                break;
            }
            // Those a rebuild found dead.
            for (h, r) in handles.iter().zip(results.iter_mut()) {
                if r.is_none() {
                    if let Some(f) = state.dead.get(h) {
                        *r = Some(Err(f.clone()));
                    }
                }
            }
            let pending: Vec<usize> = (0..handles.len())
                .filter(|&i| results[i].is_none())
                .collect();
            if pending.is_empty() {
                break;
            }
            let request = StageRequest::Frame {
                handles: pending.iter().map(|&i| handles[i]).collect(),
                steps,
                dt,
                limits: *limits,
            };
            match self.exchange(&mut state, request) {
                Ok(StageReply::Framed(drawn)) if drawn.len() == pending.len() => {
                    for (&i, d) in pending.iter().zip(drawn) {
                        let d = d
                            .map_err(WireFault::into_fault)
                            .and_then(|d| d.checked(limits));
                        if let Err(f) = &d {
                            state.recipes.remove(&handles[i]);
                            state.dead.insert(handles[i], f.clone());
                        }
                        results[i] = Some(d);
                    }
                    break;
                }
                Ok(other) => {
                    let f = protocol_fault("step", &other);
                    self.stop(&mut state);
                    for &i in &pending {
                        results[i] = Some(Err(f.clone()));
                    }
                    break;
                }
                Err((silence, culprit)) => {
                    let call = culprit.map_or("a frame", |(_, call)| call);
                    let f = process_fault(&silence, call);
                    let blamed: Vec<usize> = match culprit
                        .and_then(|(c, _)| pending.iter().copied().find(|&i| handles[i] == c))
                    {
                        Some(i) => vec![i],
                        // Nobody to blame: all of them.
                        None => pending,
                    };
                    for i in blamed {
                        state.recipes.remove(&handles[i]);
                        state.dead.insert(handles[i], f.clone());
                        results[i] = Some(Err(f.clone()));
                    }
                }
            }
        }
        results
            .into_iter()
            .map(|r| {
                r.unwrap_or_else(|| {
                    Err(Fault::Process {
                        what: "the plugin's process never drew this phenotype".into(),
                    })
                })
            })
            .collect()
    }

    /// Drops phenotype `handle` (sent with the next message).
    pub fn forget(&self, handle: u64) {
        let mut state = self.state();
        state.recipes.remove(&handle);
        state.dead.remove(&handle);
        if state.recipes.is_empty() {
            // Nothing left to show: stop the child (a species not on screen
            // costs no process); the next build starts a fresh one.
            state.running = None;
            state.forgotten.clear();
        } else if state.running.is_some() {
            state.forgotten.push(handle);
        }
    }
}

fn process_fault(silence: &Silence, during: &str) -> Fault {
    Fault::Process {
        what: format!(
            "the species' process {} during {during}; its other phenotypes go on in a new one",
            silence.describe()
        ),
    }
}

fn protocol_fault(call: &'static str, reply: &StageReply) -> Fault {
    Fault::BadOutput {
        call,
        problem: format!("the plugin's process answered {reply:?}"),
    }
}

fn start_fault(why: &str) -> Fault {
    Fault::Process {
        what: format!("the species' process could not start: {why}"),
    }
}
