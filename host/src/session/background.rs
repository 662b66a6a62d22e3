//! Work that takes the windows' place: background evolution (generations
//! as fast as the machine allows) and exploration (MAP-Elites), each a
//! [`Worker`] polled once a frame.

use super::{worker::Worker, Background, Exploration, Session};
use crate::{
    explore::{Archive, Budget, Progress},
    genotype::Population,
};

impl Session {
    // ---- background evolution ---------------------------------------------

    /// Whether background evolution is running.
    pub fn background_running(&self) -> bool {
        self.background.is_some()
    }

    /// Stops drawing and evolves the current species as fast as the machine
    /// allows on a worker thread; each generation's statistics join the
    /// history (the graph).
    pub fn start_background(&mut self) {
        if self.background.is_some() || self.quarantined() {
            return;
        }
        if self.species().is_none() {
            return;
        }
        self.checkpoint("Background evolution", None);
        let Some((id, mut run)) = self.work() else {
            return;
        };
        let worker = Worker::start("cet-background", move |r| {
            while !r.stopped() {
                let scored = run.evaluate();
                let evaluated = run.population.clone();
                run.breed(&scored, &[]);
                if !r.report((scored.stats, evaluated, run.population.clone())) {
                    break;
                }
            }
        });
        let worker = match worker {
            Ok(w) => w,
            Err(e) => return self.notify(true, e),
        };
        self.live.clear();
        self.background = Some(Background {
            species: id,
            worker,
            latest: None,
            stopping: false,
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
        for (s, scored, pop) in bg.worker.reports() {
            stats.push(s);
            self.past.remember(&id, scored);
            bg.latest = Some(pop);
        }
        if let Some(state) = self.states.get_mut(&id) {
            state.history.extend(stats);
        }
    }

    /// Starts exploring the current species (MAP-Elites over its behaviour
    /// descriptors, with its weights and clock, on every core) until
    /// [`Self::stop_explore`]; phenotypes pause meanwhile.
    pub fn start_explore(&mut self) {
        self.settle();
        if self.background.is_some() || self.exploration.is_some() || self.quarantined() {
            return;
        }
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

    /// Puts elite `id` of the exploration's archive into the population in
    /// place of its last individual (Undo takes it back).
    pub fn adopt_elite(&mut self, id: u64) -> bool {
        let Some(elite) = self
            .exploration
            .as_ref()
            .and_then(|e| e.archive.as_ref())
            .and_then(|a| a.elites().map(|(_, e)| e).find(|e| e.individual.id == id))
            .map(|e| (e.individual.genes.clone(), e.individual.seed))
        else {
            return false;
        };
        let (elite, seed) = elite;
        // Into the explored species, shown now if it was not.
        let Some(species) = self.exploration.as_ref().map(|e| e.species.clone()) else {
            return false;
        };
        if self.species().is_none_or(|s| s.id() != species) && !self.select_id(&species) {
            return false;
        }
        let Some(fresh) = self.replace_last(
            &species,
            "Adopt an explored individual",
            elite,
            Vec::new(),
            seed,
        ) else {
            return false;
        };
        self.notify(
            false,
            format!("explored elite {id} joined the population as #{fresh}"),
        );
        true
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
            self.past.remember(&bg.species, scored);
            latest = Some(pop);
        }
        let size = latest.as_ref().map_or(0, Population::len);
        if let Some(state) = self.states.get_mut(&bg.species) {
            state.history.extend(stats);
            if latest.is_some() {
                state.user_fitness = vec![0.0; size];
            }
        }
        if let Some(pop) = latest {
            self.library.set(pop);
        }
        self.rebuild_all();
    }
}
