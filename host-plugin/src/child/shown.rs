//! The phenotypes a stage's child holds for the window, by handle: built,
//! stepped and drawn a whole frame per message (the parent's side is
//! [`crate::parent::stage`]).

use std::collections::HashMap;

use crate::{
    progress::Progress,
    protocol::{Answer, BuildOrder, Call, StageReply, StageRequest, WireFault, PROGRESS_CALLS},
    DrawLimits, Drawing, Fault, Phenotype, Species,
};

// ---- the child ---------------------------------------------------------------

/// The child's side: the phenotypes it holds for the interface.
pub(super) struct Shown<'a> {
    species: &'a Species,
    phenotypes: HashMap<u64, Phenotype>,
    progress: Option<&'a Progress>,
}

impl<'a> Shown<'a> {
    /// Phenotypes of `species`, telling the host which one it calls through
    /// `progress` (when given).
    pub(super) fn new(species: &'a Species, progress: Option<&'a Progress>) -> Self {
        Self {
            species,
            phenotypes: HashMap::new(),
            progress,
        }
    }

    /// Records that `call` of `handle` (or, with `None`, nothing) is
    /// being made.
    fn mark(&self, handle: Option<u64>, call: &str) {
        mark(self.progress, handle, call);
    }

    /// Builds one phenotype (replacing any of that handle).
    fn build(&mut self, order: BuildOrder) -> Result<(), WireFault> {
        self.mark(Some(order.handle), "build");
        let built = self
            .species
            .build(&order.genes, order.seed)
            .and_then(|mut p| {
                if let Some(g) = &order.gesture {
                    p.set_gesture(g)?;
                }
                Ok(p)
            });
        match built {
            Ok(p) => {
                self.phenotypes.insert(order.handle, p);
                Ok(())
            }
            Err(f) => Err(WireFault::from(&f)),
        }
    }

    /// Serves one request; `None` for those without an answer.
    pub(super) fn serve(&mut self, request: StageRequest) -> Option<StageReply> {
        let reply = match request {
            StageRequest::Forget(handles) => {
                for h in handles {
                    self.mark(Some(h), "drop");
                    self.phenotypes.remove(&h);
                }
                self.mark(None, "");
                return None;
            }
            StageRequest::Frame {
                builds,
                handles,
                steps,
                dt,
                limits,
            } => {
                let mut failed = HashMap::new();
                for order in builds {
                    let h = order.handle;
                    if let Err(e) = self.build(order) {
                        failed.insert(h, e);
                    }
                }
                let out = handles
                    .into_iter()
                    .map(|h| match failed.remove(&h) {
                        Some(e) => Err(e),
                        None => self.frame_one(h, steps, dt, &limits),
                    })
                    .collect();
                StageReply::Framed(out)
            }
            StageRequest::Call {
                build,
                handle,
                call,
            } => {
                let built = match build {
                    Some(order) => self.build(order),
                    None => Ok(()),
                };
                StageReply::Answer(built.and_then(|()| {
                    self.mark(Some(handle), call.name());
                    let answer = match self.phenotypes.get_mut(&handle) {
                        Some(p) => answer(p, call),
                        None => Err(Fault::Plugin {
                            call: call.name(),
                            message: "no such phenotype in the plugin's process".into(),
                        }),
                    };
                    answer.map_err(|f| WireFault::from(&f))
                }))
            }
        };
        self.mark(None, "");
        Some(reply)
    }

    /// Steps and draws phenotype `h`; a faulted one is dropped (its drop
    /// blamed on it too).
    fn frame_one(
        &mut self,
        h: u64,
        steps: u32,
        dt: f32,
        limits: &DrawLimits,
    ) -> Result<Drawing, WireFault> {
        let progress = self.progress;
        let mark = |call| mark(progress, Some(h), call);
        let Some(p) = self.phenotypes.get_mut(&h) else {
            return Err(WireFault::from(&Fault::Plugin {
                call: "step",
                message: "no such phenotype in the plugin's process".into(),
            }));
        };
        let mut d = Drawing::default();
        mark("step");
        let mut r = (0..steps).try_for_each(|_| p.step(dt));
        if r.is_ok() {
            mark("draw");
            r = p.draw(&mut d.list, limits).map(|w| d.warning = w);
        }
        if r.is_ok() {
            mark("head");
            r = p.head().map(|head| d.head = head);
        }
        if r.is_err() {
            mark("drop");
            self.phenotypes.remove(&h);
        }
        r.map(|()| d).map_err(|f| WireFault::from(&f))
    }
}

/// Records in `progress` (if any) that `call` of `handle` (or, with
/// `None`, nothing) is being made.
fn mark(progress: Option<&Progress>, handle: Option<u64>, call: &str) {
    if let Some(p) = progress {
        let k = PROGRESS_CALLS.iter().position(|c| *c == call);
        p.set_call(handle, k.map_or(0, |k| k as u64 + 1));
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
