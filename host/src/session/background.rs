//! Work that takes the windows' place: background evolution (generations
//! as fast as the machine allows) and exploration (MAP-Elites), each a
//! [`Worker`] polled once a frame.

use super::{past::Kept, worker::Worker, Background, Exploration, Incoming, Place, Session};
use crate::explore::{Archive, Budget, Progress};

/// What evolves the shown species: one thing at a time. Starting one stops
/// the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Activity {
    /// Nothing: the windows run, the user rates and breeds by hand.
    Idle,
    /// The biological clock: a new generation each time it runs out.
    Clock,
    /// Background evolution: as fast as the machine allows, drawing off.
    Background,
    /// Exploration (MAP-Elites): the map instead of the windows.
    Explore,
}

impl Session {
    /// What is evolving now.
    pub fn activity(&self) -> Activity {
        if self.background.is_some() {
            Activity::Background
        } else if self.exploration.is_some() {
            Activity::Explore
        } else if self.state().is_some_and(|s| s.running) {
            Activity::Clock
        } else {
            Activity::Idle
        }
    }

    /// Stops whatever is evolving except `keep`, waiting for it to finish
    /// its generation or batch, so that two never run (or show) at once.
    pub(super) fn stop_others(&mut self, keep: Activity) {
        if keep != Activity::Background && self.background.is_some() {
            self.stop_background();
            self.finish_background();
        }
        if keep != Activity::Explore && self.exploration.is_some() {
            self.stop_explore();
        }
        if keep != Activity::Clock && self.state().is_some_and(|s| s.running) {
            // The generation being judged is bred first: the clock's work
            // so far is kept.
            self.poll_judging(true);
            if let Some(state) = self.state_mut() {
                state.running = false;
            }
        }
    }

    // ---- background evolution ---------------------------------------------

    /// Whether background evolution is running.
    pub fn background_running(&self) -> bool {
        self.background.is_some()
    }

    /// Stops drawing and evolves the current species as fast as the machine
    /// allows on a worker thread; each generation's statistics join the
    /// history (the graph). Stops the clock and any exploration first.
    pub fn start_background(&mut self) {
        if self.background.is_some() || self.quarantined() {
            return;
        }
        if self.species().is_none() {
            return;
        }
        self.stop_others(Activity::Background);
        self.checkpoint("Background evolution", None);
        let Some((id, mut run)) = self.work() else {
            return;
        };
        let worker = Worker::start("cet-background", move |r| {
            while !r.stopped() {
                let scored = run.evaluate();
                let evaluated = run.population.clone();
                run.breed(&scored, &[]);
                run.select();
                let next = (run.population.clone(), run.reserve.clone());
                if !r.report((scored.stats, evaluated, next)) {
                    break;
                }
            }
        });
        let worker = match worker {
            Ok(w) => w,
            Err(e) => return self.notify(true, e),
        };
        self.live.clear();
        let weighting = self.weighting();
        self.background = Some(Background {
            species: id,
            worker,
            latest: None,
            stopping: false,
            weighting,
        });
    }

    pub(super) fn poll_background(&mut self) {
        if self
            .background
            .as_ref()
            .is_some_and(|bg| bg.stopping && bg.worker.is_finished())
        {
            self.finish_background();
            return;
        }
        let Some(bg) = &mut self.background else {
            return;
        };
        let mut stats = Vec::new();
        let id = bg.species.clone();
        let weighting = bg.weighting.clone();
        for (s, scored, pop) in bg.worker.reports() {
            stats.push(s);
            let kept = Kept {
                weighting: weighting.clone(),
                ..Kept::default()
            };
            super::team::inherit(&mut self.library_links, &id, &scored);
            let shelf = &self.shelf;
            self.past
                .remember(&id, scored, kept, |p| shelf.holds(&id, p));
            bg.latest = Some(pop);
        }
        if let Some(state) = self.states.get_mut(&id) {
            state.history.extend(stats);
        }
    }

    /// Starts exploring the current species (MAP-Elites over its behaviour
    /// descriptors, with its weights and clock, on every core) until
    /// [`Self::stop_explore`]; phenotypes pause meanwhile. Stops the clock
    /// and background evolution first.
    pub fn start_explore(&mut self) {
        self.settle();
        if self.exploration.is_some() || self.quarantined() {
            return;
        }
        self.stop_others(Activity::Explore);
        let Some(species) = self.species().cloned() else {
            return;
        };
        if species.manifest().descriptors.is_empty() {
            self.notify(
                true,
                "this species declares no behaviour descriptors to explore",
            );
            return;
        }
        let id = species.id().to_owned();
        let Some(state) = self.states.get(&id) else {
            return;
        };
        let mut settings = state.settings.clone();
        settings.novelty_weight = 0.0;
        let engine = self.engine.clone();
        let worker = Worker::start("cet-explore", move |r| {
            let budget = Budget {
                evaluations: usize::MAX / 2,
                cells: 1296,
                batch: 100,
                operator: crate::explore::Operator::default(),
                exploit: Default::default(),
            };
            let _ = crate::explore::explore(&engine, &species, &settings, budget, None, |p, a| {
                r.report((*p, a.clone())) && !r.stopped()
            });
        });
        let worker = match worker {
            Ok(w) => w,
            Err(e) => return self.notify(true, e),
        };
        self.exploration = Some(Exploration {
            species: id,
            worker,
            archive: None,
            progress: Vec::new(),
        });
    }

    /// Whether an exploration is running.
    pub fn exploring(&self) -> bool {
        self.exploration.is_some()
    }

    /// The running exploration's archive so far and its progress, batch by
    /// batch.
    pub fn exploration(&self) -> Option<(Option<&Archive>, &[Progress])> {
        self.exploration
            .as_ref()
            .map(|e| (e.archive.as_ref(), e.progress.as_slice()))
    }

    pub(super) fn poll_exploration(&mut self) {
        if let Some(e) = &mut self.exploration {
            for (p, a) in e.worker.reports() {
                e.progress.push(p);
                e.archive = Some(a);
            }
        }
    }

    /// Stops exploring (after the batch in progress) and shows the
    /// population again.
    pub fn stop_explore(&mut self) {
        let Some(mut e) = self.exploration.take() else {
            return;
        };
        e.worker.ask_to_stop();
        if let Err(why) = e.worker.join() {
            self.notify(true, format!("exploring: {why}"));
        }
        self.rebuild_all();
    }

    /// Elite `id` of the exploration's archive, ready to be placed, its
    /// origin naming its cell's descriptor values.
    pub fn incoming_elite(&self, id: u64) -> Option<Incoming> {
        let exploration = self.exploration.as_ref()?;
        let elite = exploration
            .archive
            .as_ref()?
            .elites()
            .map(|(_, e)| e)
            .find(|e| e.individual.id == id)?;
        let species = self.catalog.get(&exploration.species)?;
        let cell = species
            .manifest()
            .descriptors
            .iter()
            .zip(&elite.descriptor)
            .map(|(d, v)| format!("{} {v:.2}", d.label))
            .collect::<Vec<_>>()
            .join(", ");
        Some(Incoming {
            species: exploration.species.clone(),
            genes: elite.individual.genes.clone(),
            seed: elite.individual.seed,
            id,
            parents: Vec::new(),
            generation: elite.individual.generation,
            fitness: Some(elite.score),
            origin: format!("from Explore ({cell})"),
            action: "Adopt an explored individual",
            library: None,
        })
    }

    /// Puts elite `id` of the exploration's archive into the population in
    /// place of its last individual (Undo takes it back).
    pub fn adopt_elite(&mut self, id: u64) -> bool {
        let Some(incoming) = self.incoming_elite(id) else {
            return false;
        };
        let last = self
            .library
            .get(&incoming.species)
            .map_or(0, |p| p.len().saturating_sub(1));
        self.place(&incoming, Place::Replace(last)).is_some()
    }

    /// Asks background evolution to stop after the generation in progress,
    /// without waiting for it (a generation of a hundred vertebrates takes a
    /// good part of a second): the next ticks show the evolved population
    /// once the worker is done. See [`Self::background_stopping`].
    pub fn stop_background(&mut self) {
        if let Some(bg) = &mut self.background {
            bg.worker.ask_to_stop();
            bg.stopping = true;
        }
    }

    /// Whether background evolution was asked to stop and is finishing its
    /// generation.
    pub fn background_stopping(&self) -> bool {
        self.background.as_ref().is_some_and(|bg| bg.stopping)
    }

    /// Stops background evolution, waiting for the generation in progress,
    /// and shows the evolved population again.
    pub(super) fn finish_background(&mut self) {
        let Some(mut bg) = self.background.take() else {
            return;
        };
        bg.worker.ask_to_stop();
        let mut latest = bg.latest.take();
        let mut stats = Vec::new();
        if let Err(why) = bg.worker.join() {
            self.notify(true, format!("background evolution: {why}"));
        }
        for (s, scored, pop) in bg.worker.reports() {
            stats.push(s);
            let kept = Kept {
                weighting: bg.weighting.clone(),
                ..Kept::default()
            };
            super::team::inherit(&mut self.library_links, &bg.species, &scored);
            let shelf = &self.shelf;
            let species = &bg.species;
            self.past
                .remember(species, scored, kept, |p| shelf.holds(species, p));
            latest = Some(pop);
        }
        let size = latest.as_ref().map_or(0, |(p, _)| p.len());
        if let Some(state) = self.states.get_mut(&bg.species) {
            state.history.extend(stats);
            if latest.is_some() {
                state.user_fitness = vec![0.0; size];
            }
        }
        if let Some((pop, reserve)) = latest {
            self.keep_chosen(&bg.species, &pop, reserve);
            self.library.set(pop);
        }
        self.rebuild_all();
    }
}
