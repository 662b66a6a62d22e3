//! The phenotypes on screen, in their species' own process.
//!
//! With isolation on, the interface never calls a species' code itself. Each
//! species gets a *stage*: a plugin host (see [`super`]) that
//! holds the phenotypes the windows show, by handle. The host side is
//! [`Stage`]; a [`crate::Phenotype`] of an isolated species is a handle into
//! it, so every caller (the grid, the previews, export) works unchanged.
//! The grid's frame is one message for all its windows: [`Stage::frame`]
//! builds the phenotypes not built yet, steps every one and returns every
//! drawing.
//!
//! Who calls what, on which thread: building and dropping a phenotype
//! ([`Stage::build`], [`Stage::forget`]) only write down what to do and
//! never wait for the child, so the interface thread can rebuild a whole
//! generation while a frame is in flight. [`Stage::frame`] is called by the
//! session's frame worker, one frame at a time; single calls (a preview, an
//! export worker) may come from any thread and wait for the frame in flight.
//! The stage owns its child; the child owns the phenotypes; the host owns a
//! [`Drawing`] once it arrives and checks it like any plugin output.
//!
//! A fault: before each call into the plugin the child writes the handle it
//! is about to call, and which call, into its [`Progress`](crate::progress::Progress) file. When the child crashes, exits or misses the deadline, the
//! stage kills it, reads that file, and blames that phenotype alone: it
//! becomes a [`Fault`] naming what happened ("crashed with SIGSEGV during
//! step"). The next message starts a fresh child, which builds every other
//! phenotype again from its genes, seed and gesture, so the other windows go
//! on (from the start of their motion). A child that dies while no
//! phenotype is in a call (killed from outside) blames nobody: the frame
//! runs again in a fresh child, and only if that one dies the same way is
//! every phenotype of the frame blamed.

//!
//! The child's side of a stage is [`crate::child::shown`].

use std::{
    collections::HashMap,
    path::{Path, PathBuf},
    sync::{Mutex, MutexGuard, TryLockError},
    time::Duration,
};

use phenotype_api::{Gesture, Manifest};

use super::{probe::handshake, HostProcess, Isolation, Silence};
use crate::protocol::brief;
use crate::{
    protocol::{
        Answer, Attachments, BuildOrder, Call, Reply, Request, StageReply, StageRequest, WireFault,
        PROGRESS_CALLS,
    },
    DrawLimits, Drawing, Fault,
};

/// How long the child may take to answer one message of the interface
/// before it is stopped as hung.
pub const DISPLAY_DEADLINE: Duration = Duration::from_secs(5);

impl Drawing {
    /// The checks every plugin drawing gets in the host: capped to
    /// `limits`, every point finite, a finite head.
    fn checked(mut self, limits: &DrawLimits) -> Result<Self, Fault> {
        let warning = crate::output::check_drawing(&mut self.list, limits)?;
        self.warning = warning.or(self.warning);
        self.head = crate::output::check_head(self.head)?;
        Ok(self)
    }
}

// ---- the host ----------------------------------------------------------------

/// How to build a phenotype (again, in a fresh child).
#[derive(Debug, Clone)]
struct Recipe {
    genes: Vec<f32>,
    seed: u64,
    gesture: Option<Gesture>,
    /// The child (by [`Book::epoch`]) it was built in; 0 for none yet.
    built_in: u64,
}

impl Recipe {
    /// Whether it is built in the running child `epoch` (a stopped child
    /// has advanced the epoch, so nothing counts as built in it).
    fn built_in_child(&self, epoch: u64) -> bool {
        self.built_in != 0 && self.built_in == epoch
    }
}

/// What the stage knows of its phenotypes: locked only briefly, never while
/// waiting for the child.
#[derive(Default)]
struct Book {
    next_handle: u64,
    recipes: HashMap<u64, Recipe>,
    dead: HashMap<u64, Fault>,
    /// Dropped since the last message, built in the current child.
    forgotten: Vec<u64>,
    /// Counts the children started and stopped: the running child's, or
    /// one no phenotype is built in.
    epoch: u64,
}

impl Book {
    /// How to build `handle` in child `epoch`, if it is not built there yet
    /// (it counts as built from now on).
    fn order(&mut self, handle: u64, epoch: u64) -> Option<BuildOrder> {
        let r = self.recipes.get_mut(&handle)?;
        if r.built_in == epoch {
            return None;
        }
        r.built_in = epoch;
        Some(BuildOrder {
            handle,
            genes: r.genes.clone(),
            seed: r.seed,
            gesture: r.gesture.clone(),
        })
    }

    /// Phenotype `handle` faulted: it stays dead, with this fault (unless
    /// it was dropped meanwhile), and the child drops it.
    fn kill(&mut self, handle: u64, fault: &Fault) {
        if let Some(r) = self.recipes.remove(&handle) {
            if r.built_in_child(self.epoch) {
                self.forgotten.push(handle);
            }
            self.dead.insert(handle, fault.clone());
        }
    }
}

/// A running child (with the file it reports its progress through).
struct Running {
    process: HostProcess,
    /// Which child this is ([`Book::epoch`]).
    epoch: u64,
}

/// How often a stage looks at its child's progress while it waits.
const WATCH_EVERY: Duration = Duration::from_millis(50);

/// The phenotype a child was calling when it went silent, and which call.
type Culprit = (u64, &'static str);

/// One species' phenotypes on screen, in a child process of their own (see
/// the module's documentation). The child starts on first use and stops
/// when no phenotype is left, and when the stage drops, so the plugin's
/// library is mapped nowhere once its species is replaced.
pub struct Stage {
    isolation: Isolation,
    file: PathBuf,
    /// The manifest the species was loaded with: a child that reports
    /// another (the file was rebuilt since) is refused.
    manifest: Manifest,
    deadline: Duration,
    book: Mutex<Book>,
    /// Locked for a whole exchange with the child; taken before `book`
    /// when both are.
    child: Mutex<Option<Running>>,
}

impl std::fmt::Debug for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stage").field("file", &self.file).finish()
    }
}

impl Stage {
    /// A stage for the species in `file`, loaded with `manifest` (as its
    /// probe reported it); each call into the plugin may take the
    /// isolation's display deadline ([`DISPLAY_DEADLINE`] unless set).
    pub fn new(isolation: &Isolation, file: &Path, manifest: Manifest) -> Self {
        Self {
            isolation: isolation.clone(),
            file: file.to_path_buf(),
            manifest,
            deadline: isolation.display_deadline,
            book: Mutex::new(Book::default()),
            child: Mutex::new(None),
        }
    }

    fn book(&self) -> MutexGuard<'_, Book> {
        self.book.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn child(&self) -> MutexGuard<'_, Option<Running>> {
        self.child.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The child's process id, if it is running (waits for a frame in
    /// flight).
    pub fn child_id(&self) -> Option<u32> {
        self.child().as_ref().map(|r| r.process.id())
    }

    /// Writes down a phenotype to build and returns its handle. It is built
    /// in the child with the next message that needs it (the next frame, or
    /// a call on it); a build that fails faults that message's answer.
    pub fn build(&self, genes: &[f32], seed: u64, gesture: Option<&Gesture>) -> u64 {
        let mut book = self.book();
        let handle = book.next_handle;
        book.next_handle += 1;
        book.recipes.insert(
            handle,
            Recipe {
                genes: genes.to_vec(),
                seed,
                gesture: gesture.cloned(),
                built_in: 0,
            },
        );
        handle
    }

    /// Starts the child if it is not running.
    fn start(&self, child: &mut Option<Running>) -> Result<(), Fault> {
        if child.is_some() {
            return Ok(());
        }
        let mut process = HostProcess::start(
            &self.isolation,
            &self.file,
            false,
            &Attachments::data_of(&self.file, &self.manifest),
        )
        .map_err(|e| start_fault(&e.to_string()))?;
        match handshake(&mut process, &self.file).map_err(|e| start_fault(&e.reason))? {
            super::probe::Probed::Species(m, _) if *m == self.manifest => {}
            _ => {
                return Err(start_fault(
                    "the plugin file changed since it was loaded (rescan the plugins to load \
                     the new one)",
                ))
            }
        }
        let epoch = {
            let mut book = self.book();
            book.epoch += 1;
            // Those forgotten died with the old child.
            book.forgotten.clear();
            book.epoch
        };
        *child = Some(Running { process, epoch });
        Ok(())
    }

    /// Stops the child ([`kill_child`]) and advances the epoch, so what was
    /// built in it counts as unbuilt: a gesture for one of them then waits
    /// for its next build instead of starting a child. Never called with
    /// the book locked.
    fn stop(&self, child: &mut Option<Running>) -> Option<Culprit> {
        let culprit = kill_child(child);
        self.book().epoch += 1;
        culprit
    }

    /// Sends `request` (after any pending forgets) and waits for the
    /// answer. On silence the child is stopped and the phenotype it was
    /// calling (read from the progress file) comes back with the silence.
    fn exchange(
        &self,
        child: &mut Option<Running>,
        request: StageRequest,
    ) -> Result<StageReply, (Silence, Option<Culprit>)> {
        let Some(running) = child.as_mut() else {
            return Err((Silence::Ended("was not running".into()), None));
        };
        // Drops go after the request: one written down while this
        // request's builds were being gathered is then dropped after it is
        // built, not before.
        let forgotten = std::mem::take(&mut self.book().forgotten);
        let mut outcome = running.process.request(&Request::Stage(request));
        if !forgotten.is_empty() {
            outcome = outcome.and_then(|()| {
                running
                    .process
                    .request(&Request::Stage(StageRequest::Forget(forgotten)))
            });
        }
        // The deadline is per call into the plugin: the progress file says
        // when the child moves on to the next.
        let outcome = outcome.and_then(|()| {
            let mut seen = running.process.progress().call();
            let mut since = std::time::Instant::now();
            loop {
                match running.process.next(WATCH_EVERY) {
                    Err(Silence::TimedOut(_)) => {
                        let now = running.process.progress().call();
                        if now != seen {
                            (seen, since) = (now, std::time::Instant::now());
                        } else if since.elapsed() > self.deadline {
                            break Err(Silence::TimedOut(self.deadline));
                        }
                    }
                    other => break other,
                }
            }
        });
        match outcome {
            Ok(Reply::Stage(reply)) => Ok(reply),
            Ok(other) => Err((Silence::Garbled(brief(&other)), self.stop(child))),
            Err(silence) => Err((silence, self.stop(child))),
        }
    }

    /// One call on phenotype `handle`.
    pub(crate) fn call(&self, handle: u64, call: Call) -> Result<Answer, Fault> {
        let name = call.name();
        {
            let mut book = self.book();
            if let Some(f) = book.dead.get(&handle) {
                return Err(f.clone());
            }
            let epoch = book.epoch;
            let Some(recipe) = book.recipes.get_mut(&handle) else {
                return Err(Fault::Plugin {
                    call: name,
                    message: "no such phenotype".into(),
                });
            };
            // A gesture is part of the recipe; one not built yet gets it
            // when it is built.
            if let Call::SetGesture(g) = &call {
                recipe.gesture = Some(g.clone());
                if !recipe.built_in_child(epoch) {
                    return Ok(Answer::Done);
                }
            }
        }
        let mut child = self.child();
        // A second try when the child died dropping another phenotype.
        for _ in 0..2 {
            self.start(&mut child)?;
            let epoch = child.as_ref().map_or(0, |r| r.epoch);
            let build = self.book().order(handle, epoch);
            let request = StageRequest::Call {
                build,
                handle,
                call: call.clone(),
            };
            let result = match self.exchange(&mut child, request) {
                Ok(StageReply::Answer(Ok(a))) => Ok(a),
                Ok(StageReply::Answer(Err(w))) => Err(w.into_fault()),
                Ok(other) => Err(protocol_fault(name, &other)),
                Err((_, Some((other, _)))) if other != handle => continue,
                Err((silence, culprit)) => {
                    Err(process_fault(&silence, culprit.map_or(name, |(_, c)| c)))
                }
            };
            if let Err(f) = &result {
                self.book().kill(handle, f);
            }
            return result;
        }
        let f = Fault::Process {
            what: "the species' process kept crashing while dropping other phenotypes".into(),
        };
        self.book().kill(handle, &f);
        Err(f)
    }

    /// Builds those of `handles` not built yet, steps each `steps` times by
    /// `dt` and draws it, in one message: per handle, its checked drawing or
    /// its fault. A phenotype that crashes or hangs the child is blamed
    /// alone; the others are built again in a fresh child and this frame is
    /// run again.
    pub fn frame(
        &self,
        handles: &[u64],
        steps: u32,
        dt: f32,
        limits: &DrawLimits,
    ) -> Vec<Result<Drawing, Fault>> {
        let mut child = self.child();
        let mut results: Vec<Option<Result<Drawing, Fault>>> = vec![None; handles.len()];
        // A process that dies while no phenotype is in a call (killed from
        // outside: the memory killer, a user) gets one more try in a fresh
        // child before every phenotype is blamed.
        let mut spare_try = true;
        // Each round blames one phenotype or ends.
        for _ in 0..=handles.len() {
            let started = self.start(&mut child);
            let epoch = child.as_ref().map_or(0, |r| r.epoch);
            let (pending, builds) = {
                let mut book = self.book();
                let mut pending = Vec::new();
                for (i, h) in handles.iter().enumerate() {
                    if results[i].is_some() {
                        continue;
                    }
                    if let Some(f) = book.dead.get(h) {
                        results[i] = Some(Err(f.clone()));
                    } else if !book.recipes.contains_key(h) {
                        results[i] = Some(Err(Fault::Plugin {
                            call: "step",
                            message: "no such phenotype (dropped)".into(),
                        }));
                    } else if let Err(f) = &started {
                        results[i] = Some(Err(f.clone()));
                    } else {
                        pending.push(i);
                    }
                }
                let builds: Vec<BuildOrder> = pending
                    .iter()
                    .filter_map(|&i| book.order(handles[i], epoch))
                    .collect();
                (pending, builds)
            };
            if pending.is_empty() {
                break;
            }
            let request = StageRequest::Frame {
                builds,
                handles: pending.iter().map(|&i| handles[i]).collect(),
                steps,
                dt,
                limits: *limits,
            };
            match self.exchange(&mut child, request) {
                Ok(StageReply::Framed(drawn)) if drawn.len() == pending.len() => {
                    let mut book = self.book();
                    for (&i, d) in pending.iter().zip(drawn) {
                        let d = d
                            .map_err(WireFault::into_fault)
                            .and_then(|d| d.checked(limits));
                        if let Err(f) = &d {
                            book.kill(handles[i], f);
                        }
                        results[i] = Some(d);
                    }
                    break;
                }
                Ok(other) => {
                    let f = protocol_fault("step", &other);
                    self.stop(&mut child);
                    for &i in &pending {
                        results[i] = Some(Err(f.clone()));
                    }
                    break;
                }
                Err((silence, culprit)) => {
                    let f = process_fault(&silence, culprit.map_or("a frame", |(_, c)| c));
                    let blamed: Vec<usize> = match culprit {
                        Some((c, _)) => match pending.iter().copied().find(|&i| handles[i] == c) {
                            Some(i) => vec![i],
                            // A phenotype being dropped: it is gone; the
                            // frame runs again in a fresh child.
                            None => Vec::new(),
                        },
                        // Nobody to blame: once more in a fresh child,
                        // then all of them.
                        None if std::mem::take(&mut spare_try) => Vec::new(),
                        None => pending,
                    };
                    let mut book = self.book();
                    for i in blamed {
                        book.kill(handles[i], &f);
                        results[i] = Some(Err(f.clone()));
                    }
                }
            }
        }
        // Nothing left to show: the child stops.
        if self.book().recipes.is_empty() {
            self.stop(&mut child);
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

    /// Drops phenotype `handle` (in the child with the next message). With
    /// none left the child stops, unless a frame is in flight (which stops
    /// it as it ends).
    pub fn forget(&self, handle: u64) {
        let empty = {
            let mut book = self.book();
            let removed = book.recipes.remove(&handle);
            book.dead.remove(&handle);
            if removed.is_some_and(|r| r.built_in_child(book.epoch)) {
                book.forgotten.push(handle);
            }
            book.recipes.is_empty()
        };
        if empty {
            let mut child = match self.child.try_lock() {
                Ok(child) => child,
                Err(TryLockError::Poisoned(p)) => p.into_inner(),
                Err(TryLockError::WouldBlock) => return,
            };
            self.stop(&mut child);
            self.book().forgotten.clear();
        }
    }
}

/// Kills the child and returns the phenotype it was calling, if any, and
/// which call. Use [`Stage::stop`], which also retires the child's epoch.
fn kill_child(child: &mut Option<Running>) -> Option<Culprit> {
    let Running { mut process, .. } = child.take()?;
    // Killed and reaped first: then the file says where it stopped.
    process.kill();
    let (handle, call) = process.progress().call()?;
    let call = call
        .checked_sub(1)
        .and_then(|k| PROGRESS_CALLS.get(usize::try_from(k).ok()?))
        .copied()
        .unwrap_or("a call");
    Some((handle, call))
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
        problem: format!("the plugin's process answered {}", brief(reply)),
    }
}

fn start_fault(why: &str) -> Fault {
    Fault::Process {
        what: format!("the species' process could not start: {why}"),
    }
}
