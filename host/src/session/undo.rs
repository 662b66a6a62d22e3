//! Undo and redo: a species' population and state as they were before each
//! of the user's actions, latest last. Restoring a checkpoint is the
//! session's (it shows the species again and rebuilds the windows); this
//! keeps the two stacks and their rules.

use super::SpeciesState;
use crate::genotype::Population;

/// How many actions Undo can take back.
pub const UNDO_DEPTH: usize = 100;

/// A species' population and state as they were before an action.
#[derive(Debug, Clone)]
pub(super) struct Checkpoint {
    /// What the action was ("New generation", "Reset population"...).
    pub(super) action: &'static str,
    pub(super) species: String,
    pub(super) population: Population,
    pub(super) state: SpeciesState,
    /// For a gene edit, which gene of which individual: successive edits of
    /// the same gene (one slider drag) are one action.
    pub(super) gene: Option<(usize, usize)>,
}

/// What Undo brings back and what Redo does again.
#[derive(Debug, Default)]
pub(super) struct UndoStack {
    undo: Vec<Checkpoint>,
    redo: Vec<Checkpoint>,
    /// Counts changes to either stack, so that saving can tell when its
    /// files are still current.
    revision: u64,
}

impl UndoStack {
    /// Whether an edit of `gene` of `species` continues the last action (the
    /// same slider dragged on), so it needs no checkpoint of its own.
    pub(super) fn continues(&self, gene: Option<(usize, usize)>, species: Option<&str>) -> bool {
        gene.is_some()
            && self
                .undo
                .last()
                .is_some_and(|c| c.gene == gene && species == Some(c.species.as_str()))
            && self.redo.is_empty()
    }

    /// A new action: `checkpoint` is what it changes, and what was undone
    /// can no longer be redone. At most [`UNDO_DEPTH`] are kept.
    pub(super) fn push(&mut self, checkpoint: Checkpoint) {
        self.revision += 1;
        self.undo.push(checkpoint);
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// What Undo (`back`) or Redo would restore, taken off its stack.
    pub(super) fn take(&mut self, back: bool) -> Option<Checkpoint> {
        self.revision += 1;
        if back {
            self.undo.pop()
        } else {
            self.redo.pop()
        }
    }

    /// After [`Self::take`]: `now`, the state it replaces, goes on the
    /// other stack, so that the step can be travelled again.
    pub(super) fn keep(&mut self, back: bool, now: Checkpoint) {
        self.revision += 1;
        if back {
            self.redo.push(now);
        } else {
            self.undo.push(now);
        }
    }

    /// Changes so far to either stack.
    pub(super) fn revision(&self) -> u64 {
        self.revision
    }

    /// The steps Undo and Redo would take, each oldest first.
    pub(super) fn steps(&self) -> (&[Checkpoint], &[Checkpoint]) {
        (&self.undo, &self.redo)
    }

    /// Replaces both stacks (a saved session's, oldest first).
    pub(super) fn restore(&mut self, undo: Vec<Checkpoint>, redo: Vec<Checkpoint>) {
        self.revision += 1;
        self.undo = undo;
        self.redo = redo;
    }

    /// What Undo would take back.
    pub(super) fn undo_action(&self) -> Option<&'static str> {
        self.undo.last().map(|c| c.action)
    }

    /// What Redo would do again.
    pub(super) fn redo_action(&self) -> Option<&'static str> {
        self.redo.last().map(|c| c.action)
    }
}

impl super::Session {
    /// The current species as it is now, labelled with `action`.
    pub(super) fn checkpoint_now(
        &self,
        action: &'static str,
        gene: Option<(usize, usize)>,
    ) -> Option<Checkpoint> {
        let species = self.species()?.id().to_owned();
        let population = self.library.get(&species)?.clone();
        let state = self.states.get(&species)?.clone();
        Some(Checkpoint {
            action,
            species,
            population,
            state,
            gene,
        })
    }

    /// Remembers the current species before `action` changes it. Successive
    /// edits of the same gene are one action.
    pub(super) fn checkpoint(&mut self, action: &'static str, gene: Option<(usize, usize)>) {
        // The user's action is on the generation on screen: an evaluation
        // still running would breed from under it, so it is dropped (a
        // gene edit's window re-evaluates when the clock next runs out).
        self.discard_judging();
        if self.background_stopping() {
            self.finish_background();
        }
        if !self.undo.continues(gene, self.species().map(|s| s.id())) {
            if let Some(c) = self.checkpoint_now(action, gene) {
                self.undo.push(c);
            }
        }
    }

    /// What Undo would take back, if anything.
    pub fn undo_action(&self) -> Option<&'static str> {
        self.undo.undo_action()
    }

    /// What Redo would do again, if anything.
    pub fn redo_action(&self) -> Option<&'static str> {
        self.undo.redo_action()
    }

    /// Takes back the last action (of any species: it is shown again), so
    /// its population, ratings, settings and graph are as they were before.
    /// Returns whether there was one. Not while evolving in the background.
    pub fn undo(&mut self) -> bool {
        self.travel(true)
    }

    /// Does again what Undo took back.
    pub fn redo(&mut self) -> bool {
        self.travel(false)
    }

    pub(super) fn travel(&mut self, back: bool) -> bool {
        if self.background.is_some() {
            return false;
        }
        self.discard_judging();
        let Some(c) = self.undo.take(back) else {
            return false;
        };
        if self.species().is_none_or(|s| s.id() != c.species) && !self.select_id(&c.species) {
            // The species is no longer loaded: drop the step.
            return false;
        }
        if let Some(now) = self.checkpoint_now(c.action, c.gene) {
            self.undo.keep(back, now);
        }
        let action = c.action;
        let mut state = c.state;
        state.running = false;
        let before = self.population().cloned();
        self.library.set(c.population);
        self.states.insert(c.species, state);
        // Calm: windows whose individual did not change keep running.
        self.rebuild_changed(before.as_ref());
        self.notify(
            false,
            format!("{} {action}", if back { "undid" } else { "redid" }),
        );
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::Settings;

    fn checkpoint(
        action: &'static str,
        generation: u32,
        gene: Option<(usize, usize)>,
    ) -> Checkpoint {
        let manifest = phenotype_api::Manifest::new("s", "S", "1")
            .gene(phenotype_api::GeneInfo::real("a", "A", 0.0, 1.0));
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        let mut population = Population::random(&manifest, 2, &mut rng);
        population.generation = generation;
        Checkpoint {
            action,
            species: "s".into(),
            population,
            state: SpeciesState {
                settings: Settings::for_species(&manifest),
                user_fitness: vec![0.0; 2],
                running: false,
                clock: 0.0,
                history: Vec::new(),
                faults: 0,
            },
            gene,
        }
    }

    #[test]
    fn undo_and_redo_travel_both_ways_and_a_new_action_ends_redo() {
        let mut stack = UndoStack::default();
        stack.push(checkpoint("New generation", 0, None));
        stack.push(checkpoint("Reset population", 1, None));
        assert_eq!(stack.undo_action(), Some("Reset population"));
        let c = stack.take(true).expect("one to undo");
        assert_eq!(c.population.generation, 1);
        stack.keep(true, checkpoint(c.action, 2, None));
        assert_eq!(stack.redo_action(), Some("Reset population"));
        let again = stack.take(false).expect("one to redo");
        assert_eq!(again.population.generation, 2);
        stack.keep(false, checkpoint(again.action, 1, None));
        assert_eq!(stack.undo_action(), Some("Reset population"));
        stack.take(true);
        stack.keep(true, checkpoint("Reset population", 2, None));
        stack.push(checkpoint("Set gene", 1, Some((0, 0))));
        assert_eq!(stack.redo_action(), None, "a new action ends redo");
    }

    #[test]
    fn one_slider_drag_is_one_action_and_depth_is_bounded() {
        let mut stack = UndoStack::default();
        stack.push(checkpoint("Set gene", 0, Some((3, 1))));
        assert!(stack.continues(Some((3, 1)), Some("s")));
        assert!(!stack.continues(Some((3, 2)), Some("s")), "another gene");
        assert!(!stack.continues(Some((3, 1)), Some("t")), "another species");
        assert!(!stack.continues(None, Some("s")), "not a gene edit");
        for n in 0..UNDO_DEPTH as u32 + 3 {
            stack.push(checkpoint("New generation", n, None));
        }
        let mut count = 0;
        while stack.take(true).is_some() {
            count += 1;
        }
        assert_eq!(count, UNDO_DEPTH);
    }
}
