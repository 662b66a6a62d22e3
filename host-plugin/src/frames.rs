//! The windows' frame pump: steps a grid of live phenotypes and collects
//! what they drew, the same call whether the species runs here or apart.
//!
//! Here, a frame is stepped and drawn at once on the caller's thread.
//! Apart, the whole grid goes to the species' [`Stage`] as one message from
//! a worker thread while the caller paints earlier drawings, so a hung
//! plugin never freezes the interface: it only stops its windows until the
//! stage's deadline. Up to [`FRAMES_IN_FLIGHT`] frames are queued at the
//! worker, so the species' process starts the next frame as soon as it has
//! sent one instead of when the interface next looks; the steps the clock
//! takes while the queue is full are owed and sent with the next frame.

use std::{
    collections::VecDeque,
    sync::{mpsc, Arc},
    thread,
};

use crate::{
    fault::Fault, output::DrawLimits, parent::stage::Stage, protocol::Drawing, species::Phenotype,
    STEP_DT,
};

/// Most steps a species' windows catch up by in one frame after its
/// process was slow: beyond, the motion slows instead of jumping.
pub const MAX_OWED_STEPS: u32 = 30;

/// Frames a species' process may have queued: two, so that it works on the
/// next while the interface takes the last. With one, a process that needed
/// 12 ms of a 16.7 ms frame waited for the interface's next frame before
/// starting, and any frame a little late cost a whole frame (100 sine
/// windows: 0.55-0.93 of the frames drawn; with two, 0.98-1.00). The drawings
/// shown are then two frames old, 33 ms at 60 Hz.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// One window's phenotype and what it last drew.
pub struct Window {
    /// The running phenotype; `None` once it faulted.
    pub phenotype: Option<Phenotype>,
    /// What went wrong, shown on the window.
    pub fault: Option<String>,
    /// What it drew after the last step (empty before its first frame).
    pub drawing: Drawing,
}

impl Window {
    /// A window showing `phenotype`, or the fault that kept it from being
    /// built.
    pub fn new(built: Result<Phenotype, Fault>) -> Self {
        match built {
            Ok(p) => Self {
                phenotype: Some(p),
                fault: None,
                drawing: Drawing::default(),
            },
            Err(f) => Self::faulted(f.to_string()),
        }
    }

    /// A window with no phenotype, showing `why`.
    pub fn faulted(why: impl Into<String>) -> Self {
        Self {
            phenotype: None,
            fault: Some(why.into()),
            drawing: Drawing::default(),
        }
    }

    /// Takes a stage's frame result: the drawing, or the fault that ends
    /// the phenotype. True when it faulted.
    fn take(&mut self, result: Result<Drawing, Fault>) -> bool {
        match result {
            Ok(d) => {
                self.drawing = d;
                false
            }
            Err(f) => {
                self.fault = Some(f.to_string());
                self.phenotype = None;
                true
            }
        }
    }
}

/// A frame in flight in a species' stage: per result, the window and its
/// phenotype's handle in the stage.
type Owners = Vec<(usize, u64)>;

/// One frame for a stage's worker to run.
struct FrameJob {
    handles: Vec<u64>,
    steps: u32,
    limits: DrawLimits,
}

/// The thread that carries one stage's frames, in the order they were
/// sent, and the frames it has not answered yet.
struct StageWorker {
    stage: Arc<Stage>,
    jobs: mpsc::Sender<FrameJob>,
    results: mpsc::Receiver<Vec<Result<Drawing, Fault>>>,
    in_flight: VecDeque<Owners>,
}

impl StageWorker {
    /// Starts the thread. It ends when the worker is dropped, after the
    /// frame it is running (a hung one ends at the stage's deadline).
    fn start(stage: Arc<Stage>) -> Self {
        let (jobs, queue) = mpsc::channel::<FrameJob>();
        let (answers, results) = mpsc::channel();
        let worker_stage = stage.clone();
        thread::spawn(move || {
            for job in queue {
                let drawn = worker_stage.frame(&job.handles, job.steps, STEP_DT, &job.limits);
                if answers.send(drawn).is_err() {
                    break;
                }
            }
        });
        Self {
            stage,
            jobs,
            results,
            in_flight: VecDeque::with_capacity(FRAMES_IN_FLIGHT),
        }
    }
}

/// Drives a grid of [`Window`]s frame by frame. Owned by the interface
/// thread; the worker it starts for a stage only carries one message.
#[derive(Default)]
pub struct FramePump {
    /// Set when a window was (re)built and has not drawn yet.
    undrawn: bool,
    /// The stage the windows are in and the frames it is stepping and
    /// drawing.
    worker: Option<StageWorker>,
    /// Steps the clock took that a stage's windows were not stepped yet
    /// (its queue was full).
    owed_steps: u32,
    /// Frames of drawings that reached the windows.
    frames_drawn: u64,
}

impl FramePump {
    /// Asks for a frame even if no step is due, because a window was built
    /// and has not drawn yet.
    pub fn redraw(&mut self) {
        self.undrawn = true;
    }

    /// Like [`Self::redraw`], for a whole new grid: steps owed to the old
    /// one are dropped, so the new generation starts where its clock does.
    pub fn restart(&mut self) {
        self.undrawn = true;
        self.owed_steps = 0;
    }

    /// Whether [`Self::advance`] has work even with no step due.
    pub fn wants_frame(&self) -> bool {
        self.undrawn
    }

    /// How many frames of drawings have reached the windows: one per frame
    /// that stepped, unless a species' process fell behind.
    pub fn frames_drawn(&self) -> u64 {
        self.frames_drawn
    }

    /// Steps every window's phenotype `steps` fixed steps and draws it.
    /// Apart, the drawings of the frame sent last time arrive when its
    /// stage is done, and a window rebuilt meanwhile ignores its old
    /// phenotype's result. Returns how many windows faulted.
    pub fn advance(&mut self, windows: &mut [Window], steps: u32, limits: &DrawLimits) -> usize {
        let stage = windows.iter().find_map(|w| {
            let (stage, _) = w.phenotype.as_ref()?.stage_handle()?;
            Some(stage.clone())
        });
        match stage {
            Some(stage) => self.advance_apart(windows, stage, steps, limits),
            None => self.advance_here(windows, steps, limits),
        }
    }

    fn advance_here(&mut self, windows: &mut [Window], steps: u32, limits: &DrawLimits) -> usize {
        self.undrawn = false;
        self.frames_drawn += 1;
        let mut faults = 0;
        for w in windows {
            let Some(p) = &mut w.phenotype else {
                continue;
            };
            if let Err(f) = p.advance(steps, STEP_DT, limits, &mut w.drawing) {
                w.fault = Some(f.to_string());
                w.phenotype = None;
                faults += 1;
            }
        }
        faults
    }

    /// Collects the frames done and, while the stage's queue has room, sends
    /// the next with every step owed since.
    fn advance_apart(
        &mut self,
        windows: &mut [Window],
        stage: Arc<Stage>,
        steps: u32,
        limits: &DrawLimits,
    ) -> usize {
        self.owed_steps = (self.owed_steps + steps).min(MAX_OWED_STEPS);
        // Frames of another species (shown before a switch or a rescan) are
        // not waited for: its worker is dropped with them.
        if !self
            .worker
            .as_ref()
            .is_some_and(|w| Arc::ptr_eq(&w.stage, &stage))
        {
            self.worker = Some(StageWorker::start(stage));
        }
        let faults = self.poll(windows);
        let Some(worker) = &mut self.worker else {
            return faults;
        };
        if worker.in_flight.len() >= FRAMES_IN_FLIGHT || (self.owed_steps == 0 && !self.undrawn) {
            return faults;
        }
        let owners: Owners = windows
            .iter()
            .enumerate()
            .filter_map(|(i, w)| Some((i, w.phenotype.as_ref()?.stage_handle()?.1)))
            .collect();
        let job = FrameJob {
            handles: owners.iter().map(|(_, h)| *h).collect(),
            steps: self.owed_steps,
            limits: *limits,
        };
        if worker.jobs.send(job).is_ok() {
            worker.in_flight.push_back(owners);
        }
        self.owed_steps = 0;
        self.undrawn = false;
        faults
    }

    /// Takes the drawings and faults of every frame in flight that is done,
    /// oldest first.
    fn poll(&mut self, windows: &mut [Window]) -> usize {
        let mut faults = 0;
        while let Some(faulted) = self.poll_one(windows) {
            faults += faulted;
        }
        faults
    }

    /// Takes the oldest frame in flight if it is done: how many windows
    /// faulted, or `None` when none was done.
    fn poll_one(&mut self, windows: &mut [Window]) -> Option<usize> {
        let worker = self.worker.as_mut()?;
        worker.in_flight.front()?;
        let results = match worker.results.try_recv() {
            Ok(r) => r,
            Err(mpsc::TryRecvError::Empty) => return None,
            // The worker's thread is gone (it panicked): start afresh.
            Err(mpsc::TryRecvError::Disconnected) => {
                self.worker = None;
                return None;
            }
        };
        let owners = worker.in_flight.pop_front()?;
        self.frames_drawn += 1;
        let mut faults = 0;
        for ((i, handle), result) in owners.into_iter().zip(results) {
            let Some(w) = windows.get_mut(i) else {
                continue;
            };
            let same = w
                .phenotype
                .as_ref()
                .and_then(|p| p.stage_handle())
                .is_some_and(|(s, h)| Arc::ptr_eq(s, &worker.stage) && h == handle);
            if same {
                faults += w.take(result) as usize;
            }
        }
        Some(faults)
    }
}
