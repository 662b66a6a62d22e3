//! The MAP-Elites archive: a grid over the species' behaviour descriptors
//! holding, per cell, the best individual found whose behaviour falls there.
//!
//! A grid, not a CVT: every species declares at most a handful of
//! descriptors, each already in `[0, 1]` with a meaning (feet on the ground,
//! head height), so equal cells along each axis stay readable as a map in
//! the window and on a plot, cost nothing to look up, and need no sampling
//! to set up. CVT pays off for many descriptor dimensions, which no species
//! has.

use std::collections::BTreeMap;

use crate::genotype::Individual;

/// A grid of `per_axis` cells along each of `dims` axes over `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    /// Number of axes (descriptors).
    pub dims: usize,
    /// Cells along each axis.
    pub per_axis: usize,
}

impl Grid {
    /// The grid of about `cells` cells over `dims` axes: the same number
    /// along each axis, at least two.
    pub fn new(dims: usize, cells: usize) -> Self {
        let dims = dims.max(1);
        let per_axis = (cells.max(1) as f64).powf(1.0 / dims as f64).round() as usize;
        Self {
            dims,
            per_axis: per_axis.max(2),
        }
    }

    /// Total cells.
    pub fn len(&self) -> usize {
        self.per_axis.saturating_pow(self.dims as u32)
    }

    /// Never empty.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The cell a descriptor falls in (values clamped to `[0, 1]`; a value
    /// of 1 is in the last cell); `None` for a descriptor of the wrong
    /// length or with a non-finite value.
    pub fn cell(&self, descriptor: &[f32]) -> Option<usize> {
        if descriptor.len() != self.dims {
            return None;
        }
        let mut index = 0usize;
        for v in descriptor {
            if !v.is_finite() {
                return None;
            }
            let k = ((v.clamp(0.0, 1.0) * self.per_axis as f32) as usize).min(self.per_axis - 1);
            index = index * self.per_axis + k;
        }
        Some(index)
    }

    /// The coordinates of a cell along each axis.
    pub fn coordinates(&self, mut cell: usize) -> Vec<usize> {
        let mut out = vec![0; self.dims];
        for slot in out.iter_mut().rev() {
            *slot = cell % self.per_axis;
            cell /= self.per_axis;
        }
        out
    }
}

/// An archive elite.
#[derive(Debug, Clone, PartialEq)]
pub struct Elite {
    /// The individual (its `fitness` is its score).
    pub individual: Individual,
    /// Where its behaviour lies.
    pub descriptor: Vec<f32>,
    /// Its weighted score.
    pub score: f32,
}

/// The archive: at most one elite per cell.
#[derive(Debug, Clone)]
pub struct Archive {
    grid: Grid,
    elites: BTreeMap<usize, Elite>,
}

impl Archive {
    /// An empty archive over `grid`.
    pub fn new(grid: Grid) -> Self {
        Self {
            grid,
            elites: BTreeMap::new(),
        }
    }

    /// The grid.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// Offers a candidate: it takes its cell when the cell is empty or its
    /// occupant scores lower (a tie keeps the occupant). Returns whether it
    /// went in.
    pub fn offer(&mut self, elite: Elite) -> bool {
        if !elite.score.is_finite() {
            return false;
        }
        let Some(cell) = self.grid.cell(&elite.descriptor) else {
            return false;
        };
        match self.elites.get(&cell) {
            Some(old) if old.score >= elite.score => false,
            _ => {
                self.elites.insert(cell, elite);
                true
            }
        }
    }

    /// The elites by cell.
    pub fn elites(&self) -> impl Iterator<Item = (usize, &Elite)> {
        self.elites.iter().map(|(c, e)| (*c, e))
    }

    /// Cells filled.
    pub fn filled(&self) -> usize {
        self.elites.len()
    }

    /// Share of cells filled.
    pub fn coverage(&self) -> f64 {
        self.filled() as f64 / self.grid.len() as f64
    }

    /// The QD-score: the sum over elites of their score above `floor` (a
    /// score below it counts 0), so it only grows as the archive fills and
    /// improves.
    pub fn qd_score(&self, floor: f32) -> f64 {
        self.elites
            .values()
            .map(|e| f64::from((e.score - floor).max(0.0)))
            .sum()
    }

    /// The best elite.
    pub fn best(&self) -> Option<&Elite> {
        self.elites
            .values()
            .max_by(|a, b| a.score.total_cmp(&b.score))
    }

    /// The elites, best first (ties by cell).
    pub fn ranked(&self) -> Vec<&Elite> {
        let mut v: Vec<&Elite> = self.elites.values().collect();
        v.sort_by(|a, b| b.score.total_cmp(&a.score));
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn elite(id: u64, descriptor: &[f32], score: f32) -> Elite {
        Elite {
            individual: Individual {
                id,
                genes: vec![0.5],
                parents: Vec::new(),
                generation: 0,
                fitness: Some(score),
                seed: None,
            },
            descriptor: descriptor.to_vec(),
            score,
        }
    }

    #[test]
    fn the_grid_has_about_the_cells_asked_for_and_maps_the_unit_cube() {
        let g = Grid::new(4, 1296);
        assert_eq!((g.per_axis, g.len()), (6, 1296));
        assert_eq!(Grid::new(2, 1000).per_axis, 32);
        assert_eq!(Grid::new(3, 1).per_axis, 2, "at least two per axis");
        assert_eq!(g.cell(&[0.0, 0.0, 0.0, 0.0]), Some(0));
        assert_eq!(g.cell(&[1.0, 1.0, 1.0, 1.0]), Some(1295));
        assert_eq!(g.cell(&[0.0, 0.0, 0.0, 0.99]), Some(5));
        assert_eq!(g.cell(&[0.0, 0.0, 0.2, 0.0]), Some(6));
        assert_eq!(g.coordinates(6), vec![0, 0, 1, 0]);
        assert_eq!(g.cell(&[0.5, 0.5]), None, "wrong length");
        assert_eq!(g.cell(&[f32::NAN, 0.0, 0.0, 0.0]), None);
    }

    #[test]
    fn one_elite_per_cell_and_only_a_better_one_replaces_it() {
        let mut a = Archive::new(Grid::new(2, 4));
        assert!(a.offer(elite(1, &[0.1, 0.1], 1.0)));
        assert!(!a.offer(elite(2, &[0.2, 0.2], 0.5)), "worse, same cell");
        assert!(
            !a.offer(elite(3, &[0.2, 0.2], 1.0)),
            "a tie keeps the occupant"
        );
        assert_eq!(a.elites().next().unwrap().1.individual.id, 1);
        assert!(a.offer(elite(4, &[0.3, 0.3], 2.0)), "better replaces");
        assert_eq!(a.filled(), 1);
        assert_eq!(a.elites().next().unwrap().1.individual.id, 4);
        assert!(
            a.offer(elite(5, &[0.9, 0.1], -1.0)),
            "an empty cell takes anything"
        );
        assert_eq!(a.filled(), 2);
        assert!(!a.offer(elite(6, &[0.9, 0.9], f32::NAN)));
        assert_eq!(a.coverage(), 0.5);
        assert_eq!(
            a.qd_score(0.0),
            2.0,
            "negative scores count 0 above the floor"
        );
        assert_eq!(a.best().unwrap().individual.id, 4);
        let ranked: Vec<u64> = a.ranked().iter().map(|e| e.individual.id).collect();
        assert_eq!(ranked, [4, 5]);
    }
}
