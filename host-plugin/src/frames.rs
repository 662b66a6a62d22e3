//! The windows' frame pump: steps a grid of live phenotypes and collects
//! what they drew, the same call whether the species runs here or apart.
//!
//! Here, a frame is stepped and drawn at once on the caller's thread.
//! Apart, the whole grid goes to the species' [`Stage`] as one message from
//! a worker thread while the caller paints the last frame's drawings, so a
//! hung plugin never freezes the interface: it only stops its windows until
//! the stage's deadline. The steps the clock takes meanwhile are owed and
//! sent with the next frame.

use std::{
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

/// A frame in flight in a species' stage.
struct PendingFrame {
    stage: Arc<Stage>,
    /// Per result: the window and its phenotype's handle in `stage`.
    owners: Vec<(usize, u64)>,
    results: mpsc::Receiver<Vec<Result<Drawing, Fault>>>,
}

/// Drives a grid of [`Window`]s frame by frame. Owned by the interface
/// thread; the worker it starts for a stage only carries one message.
#[derive(Default)]
pub struct FramePump {
    /// Set when a window was (re)built and has not drawn yet.
    undrawn: bool,
    /// The frame a stage is stepping and drawing.
    pending: Option<PendingFrame>,
    /// Steps the clock took that a stage's windows were not stepped yet
    /// (a frame was in flight).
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

    /// Collects the frame in flight if it is done and, if none is in
    /// flight, sends the next with every step owed since.
    fn advance_apart(
        &mut self,
        windows: &mut [Window],
        stage: Arc<Stage>,
        steps: u32,
        limits: &DrawLimits,
    ) -> usize {
        self.owed_steps = (self.owed_steps + steps).min(MAX_OWED_STEPS);
        // A frame of another species (shown before a switch or a rescan) is
        // not waited for.
        if self
            .pending
            .as_ref()
            .is_some_and(|f| !Arc::ptr_eq(&f.stage, &stage))
        {
            self.pending = None;
        }
        let faults = self.poll(windows);
        if self.pending.is_some() || (self.owed_steps == 0 && !self.undrawn) {
            return faults;
        }
        let owners: Vec<(usize, u64)> = windows
            .iter()
            .enumerate()
            .filter_map(|(i, w)| Some((i, w.phenotype.as_ref()?.stage_handle()?.1)))
            .collect();
        let handles: Vec<u64> = owners.iter().map(|(_, h)| *h).collect();
        let (tx, results) = mpsc::channel();
        let (worker_stage, limits, n) = (stage.clone(), *limits, self.owed_steps);
        thread::spawn(move || {
            let _ = tx.send(worker_stage.frame(&handles, n, STEP_DT, &limits));
        });
        self.pending = Some(PendingFrame {
            stage,
            owners,
            results,
        });
        self.owed_steps = 0;
        self.undrawn = false;
        faults
    }

    /// Takes the frame in flight's drawings and faults if it is done.
    fn poll(&mut self, windows: &mut [Window]) -> usize {
        let Some(pending) = &self.pending else {
            return 0;
        };
        let results = match pending.results.try_recv() {
            Ok(r) => Some(r),
            Err(mpsc::TryRecvError::Empty) => return 0,
            Err(mpsc::TryRecvError::Disconnected) => None,
        };
        let Some(pending) = self.pending.take() else {
            return 0;
        };
        self.frames_drawn += 1;
        let mut faults = 0;
        for ((i, handle), result) in pending.owners.into_iter().zip(results.unwrap_or_default()) {
            let Some(w) = windows.get_mut(i) else {
                continue;
            };
            let same = w
                .phenotype
                .as_ref()
                .and_then(|p| p.stage_handle())
                .is_some_and(|(s, h)| Arc::ptr_eq(s, &pending.stage) && h == handle);
            if same {
                faults += w.take(result) as usize;
            }
        }
        faults
    }
}
