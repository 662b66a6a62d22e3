//! Favourites and bringing individuals back.
//!
//! A pinned individual is copied onto its species' shelf, with its genes,
//! phenotype seed, lineage and score. Nothing the session does replaces the
//! shelf: Background, Explore, Reset and Undo change the population, never
//! the favourites. The shelf is saved with the session as a genotype file
//! per species (`<id>-favourites.toml`).
//!
//! Every way an individual comes back into the population (from History, a
//! family tree, Explore, the favourites, "Show the best so far") is an
//! [`Incoming`] that the user places: in place of a window they pick, or
//! added to the grid. Each is one undoable action.

use std::collections::{HashMap, HashSet};

use super::Session;
use crate::genotype::{Individual, Population, MAX_ID};

/// Every species' favourites, by species id.
#[derive(Debug, Default)]
pub(super) struct Shelf {
    pub(super) by_species: HashMap<String, Population>,
    /// Species whose saved favourites could not be read: their file is
    /// left alone.
    pub(super) unreadable: HashSet<String>,
}

impl Shelf {
    /// Whether `pop`, a generation of `species`, holds a pinned individual
    /// (History keeps those).
    pub(super) fn holds(&self, species: &str, pop: &Population) -> bool {
        self.by_species.get(species).is_some_and(|shelf| {
            pop.individuals
                .iter()
                .any(|i| shelf.individuals.iter().any(|f| f.id == i.id))
        })
    }
}

/// An individual on its way back into the population.
#[derive(Debug, Clone, PartialEq)]
pub struct Incoming {
    /// The species it belongs to.
    pub species: String,
    /// Its genes.
    pub genes: Vec<f32>,
    /// The phenotype seed it replays with.
    pub seed: Option<u64>,
    /// Its id where it comes from (it gets a fresh one).
    pub id: u64,
    /// The parents it comes back with: its old id when that id means
    /// something in this population's lineage (History, a family tree, the
    /// favourites), none for an explored elite (Explore counts its own).
    pub parents: Vec<u64>,
    /// Its generation there.
    pub generation: u32,
    /// Its score there, if known.
    pub fitness: Option<f32>,
    /// Where it comes from, as its genome window says it ("from Explore
    /// (speed 0.31, height 0.72)", "back from generation 12"); the window
    /// adds its old id.
    pub origin: String,
    /// The undo step's name.
    pub action: &'static str,
    /// The library entry it comes from (branched), if any: what is evolved
    /// from it and published names that entry as its parent.
    pub library: Option<String>,
}

/// Where an [`Incoming`] goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// In place of window `index`.
    Replace(usize),
    /// Added after the last window (in place of the last when the grid is
    /// full).
    Add,
}

impl Session {
    // ---- favourites -------------------------------------------------------

    /// Pins individual `index` of the shown population: a copy goes onto
    /// the species' favourites. False when it is pinned already.
    pub fn pin(&mut self, index: usize) -> bool {
        let Some(pop) = self.population() else {
            return false;
        };
        let Some(ind) = pop.individuals.get(index) else {
            return false;
        };
        let mut ind = ind.clone();
        ind.seed = Some(self.engine.seed_of(pop, index));
        ind.fitness = self.score(index).or(ind.fitness);
        let empty = Population {
            individuals: Vec::new(),
            generation: 0,
            weights: Vec::new(),
            ..pop.clone()
        };
        let shelf = self
            .shelf
            .by_species
            .entry(empty.species.clone())
            .or_insert(empty);
        if shelf.individuals.iter().any(|f| f.id == ind.id) {
            return false;
        }
        shelf.next_id = shelf.next_id.max(ind.id.saturating_add(1)).min(MAX_ID);
        let id = ind.id;
        shelf.individuals.push(ind);
        self.notify(false, format!("#{id} is pinned: it is kept in Favourites"));
        true
    }

    /// Unpins the shown species' favourite `id`. False when it was not
    /// pinned.
    pub fn unpin(&mut self, id: u64) -> bool {
        let Some(species) = self.species().map(|s| s.id().to_owned()) else {
            return false;
        };
        let Some(shelf) = self.shelf.by_species.get_mut(&species) else {
            return false;
        };
        let before = shelf.individuals.len();
        shelf.individuals.retain(|f| f.id != id);
        let removed = shelf.individuals.len() < before;
        if shelf.individuals.is_empty() {
            self.shelf.by_species.remove(&species);
        }
        removed
    }

    /// Whether the shown species' individual `id` is pinned.
    pub fn is_pinned(&self, id: u64) -> bool {
        self.favourites().iter().any(|f| f.id == id)
    }

    /// The shown species' favourites, in the order they were pinned.
    pub fn favourites(&self) -> &[Individual] {
        self.species()
            .and_then(|s| self.shelf.by_species.get(s.id()))
            .map_or(&[], |p| p.individuals.as_slice())
    }

    // ---- bringing back ----------------------------------------------------

    /// Favourite `id` of the shown species, ready to be placed.
    pub fn incoming_favourite(&self, id: u64) -> Option<Incoming> {
        let f = self.favourites().iter().find(|f| f.id == id)?;
        Some(Incoming {
            species: self.species()?.id().to_owned(),
            genes: f.genes.clone(),
            seed: f.seed,
            id: f.id,
            parents: vec![f.id],
            generation: f.generation,
            fitness: f.fitness,
            origin: format!("a favourite from generation {}", f.generation),
            action: "Bring back a favourite",
            library: None,
        })
    }

    /// Individual `index` of earlier generation `past`, ready to be placed.
    pub fn incoming_from_history(&self, past: usize, index: usize) -> Option<Incoming> {
        let pop = self.past_generations().get(past)?;
        let ind = pop.individuals.get(index)?;
        Some(Incoming {
            species: pop.species.clone(),
            genes: ind.genes.clone(),
            seed: ind.seed,
            id: ind.id,
            parents: vec![ind.id],
            generation: pop.generation,
            fitness: ind.fitness,
            origin: format!("back from generation {}", pop.generation),
            action: "Bring back from history",
            library: None,
        })
    }

    /// An ancestor from a family tree, ready to be placed.
    pub fn incoming_ancestor(&self, ancestor: &Individual) -> Option<Incoming> {
        Some(Incoming {
            species: self.species()?.id().to_owned(),
            genes: ancestor.genes.clone(),
            seed: ancestor.seed,
            id: ancestor.id,
            parents: vec![ancestor.id],
            generation: ancestor.generation,
            fitness: ancestor.fitness,
            origin: format!(
                "back from generation {}, from a family tree",
                ancestor.generation
            ),
            action: "Bring back from history",
            library: None,
        })
    }

    /// Puts `incoming` into its species' population as `place` says, under
    /// a fresh id with its old one as its parent (undoable), shows it, and
    /// returns the fresh id.
    pub fn place(&mut self, incoming: &Incoming, place: Place) -> Option<u64> {
        if self.background.is_some() {
            return None;
        }
        if self.species().is_none_or(|s| s.id() != incoming.species)
            && !self.select_id(&incoming.species)
        {
            return None;
        }
        let fresh = self.put(
            &incoming.species,
            incoming.action,
            incoming.genes.clone(),
            incoming.parents.clone(),
            incoming.seed,
            place,
        )?;
        self.origins
            .entry(incoming.species.clone())
            .or_default()
            .insert(fresh, incoming.origin.clone());
        if let Some(entry) = &incoming.library {
            self.library_links
                .entry(incoming.species.clone())
                .or_default()
                .insert(fresh, entry.clone());
        }
        let verb = match place {
            Place::Add => "joined the grid",
            Place::Replace(_) => "took a window",
        };
        self.notify(
            false,
            format!("#{} ({}) {verb} as #{fresh}", incoming.id, incoming.origin),
        );
        Some(fresh)
    }

    /// Puts `genes` into `species`' population as `place` says, under a
    /// fresh id (undoable as `action`), shows it, and returns the id.
    /// `seed` is the phenotype seed it was evaluated with, so that it
    /// replays the same motion here (`None`: the seed of its new place).
    pub(super) fn put(
        &mut self,
        species: &str,
        action: &'static str,
        genes: Vec<f32>,
        parents: Vec<u64>,
        seed: Option<u64>,
        place: Place,
    ) -> Option<u64> {
        self.checkpoint(action, None);
        let full = self.library.get(species)?.len() >= super::MAX_INTERFACE_POPULATION;
        let pop = self.library.get_mut(species)?;
        let fresh = pop.fresh_id();
        let generation = pop.generation;
        let last = pop.individuals.len().checked_sub(1);
        let index = match place {
            Place::Replace(i) if i < pop.individuals.len() => i,
            Place::Add if !full => pop.individuals.len(),
            _ => last?,
        };
        let seed = seed.unwrap_or_else(|| self.engine.phenotype_seed(generation, index));
        let individual = Individual {
            id: fresh,
            genes,
            parents,
            generation,
            fitness: None,
            seed: Some(seed),
        };
        let grew = index == pop.individuals.len();
        if grew {
            pop.individuals.push(individual);
        } else {
            pop.individuals[index] = individual;
        }
        if grew {
            if let Some(state) = self.states.get_mut(species) {
                state.settings.population_size += 1;
                state
                    .user_fitness
                    .resize(state.settings.population_size, 0.0);
            }
        } else if let Some(r) = self
            .states
            .get_mut(species)
            .and_then(|s| s.user_fitness.get_mut(index))
        {
            *r = 0.0;
        }
        self.rebuild_one(index);
        Some(fresh)
    }
}
