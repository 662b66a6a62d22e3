//! An individual's family tree: its parents, their parents, and so on as far
//! as the generations kept reach, laid out for drawing.
//!
//! Crossover gives an individual two parents and two lines may meet in a
//! shared ancestor, so the tree is a directed acyclic graph, laid out in
//! layers by Sugiyama's method (the `rust-sugiyama` crate: layering,
//! crossing reduction, then coordinates), the oldest ancestors on top and
//! the individual at the bottom, like generations read down a page.
//!
//! Nothing here draws: the window's genealogy view draws the members live.

use std::collections::HashMap;

use crate::genotype::Individual;

/// How many generations back a family tree goes at most.
pub const MAX_DEPTH: usize = 8;

/// One member of a family tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Its id.
    pub id: u64,
    /// The individual as it was last kept (genes, parents, generation,
    /// fitness); `None` for an ancestor no kept generation holds any more
    /// (its genes are gone, only its id is known).
    pub individual: Option<Individual>,
    /// Generations between it and the tree's individual along the shortest
    /// line (0 for the individual itself, 1 for a parent).
    pub depth: usize,
}

/// An individual's ancestors as a graph: `members[0]` is the individual.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyTree {
    /// The individual first, then its ancestors, nearest first.
    pub members: Vec<Member>,
    /// `(parent, child)` pairs of indices into `members`.
    pub links: Vec<(usize, usize)>,
}

/// Where a member goes in the drawn tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    /// Horizontal position, in member widths from the left edge.
    pub x: f32,
    /// The layer, 0 for the top (the oldest ancestors).
    pub row: usize,
}

impl FamilyTree {
    /// The family tree of `individual`, `depth` generations back at most
    /// (clamped to `1..=`[`MAX_DEPTH`]), its ancestors looked up among
    /// `kept` (the current population and the earlier generations kept,
    /// latest first) by id and as born before their child: ids can repeat
    /// after a reset or a load, and an id found twice is taken from its
    /// latest appearance that is older than the child.
    pub fn of<'a>(
        individual: &Individual,
        kept: impl IntoIterator<Item = &'a Individual>,
        depth: usize,
    ) -> Self {
        let depth = depth.clamp(1, MAX_DEPTH);
        let mut by_id: HashMap<u64, Vec<&Individual>> = HashMap::new();
        for i in kept {
            by_id.entry(i.id).or_default().push(i);
        }
        let mut tree = Self {
            members: vec![Member {
                id: individual.id,
                individual: Some(individual.clone()),
                depth: 0,
            }],
            links: Vec::new(),
        };
        let mut index: HashMap<u64, usize> = HashMap::from([(individual.id, 0)]);
        // Breadth first, so each member's depth is its shortest line.
        let mut next = 0;
        while next < tree.members.len() {
            let member = &tree.members[next];
            let child = next;
            next += 1;
            if member.depth >= depth {
                continue;
            }
            let member_depth = member.depth;
            let (parents, born) = member
                .individual
                .as_ref()
                .map(|i| (i.parents.clone(), i.generation))
                .unwrap_or_default();
            for parent in parents {
                let (at, new) = match index.get(&parent) {
                    Some(&at) => (at, false),
                    None => {
                        let at = tree.members.len();
                        tree.members.push(Member {
                            id: parent,
                            individual: by_id
                                .get(&parent)
                                .and_then(|c| c.iter().find(|i| i.generation < born))
                                .map(|i| (*i).clone()),
                            depth: member_depth + 1,
                        });
                        index.insert(parent, at);
                        (at, true)
                    }
                };
                // A parent listed twice (a genotype file may say so) is one
                // line, and an individual cannot be its own ancestor.
                // Only a member already in the tree can close a loop.
                if new
                    || (at != child
                        && !tree.links.contains(&(at, child))
                        && !tree.reaches(child, at))
                {
                    tree.links.push((at, child));
                }
            }
        }
        tree
    }

    /// Whether `to` descends from `from` along the links so far (then
    /// linking `to` as a parent of `from` would close a loop).
    fn reaches(&self, from: usize, to: usize) -> bool {
        let mut stack = vec![from];
        let mut seen = vec![false; self.members.len()];
        while let Some(m) = stack.pop() {
            if m == to {
                return true;
            }
            if std::mem::replace(&mut seen[m], true) {
                continue;
            }
            stack.extend(self.links.iter().filter(|&&(p, _)| p == m).map(|&(_, c)| c));
        }
        false
    }

    /// How many members are known only by id (their generation is no
    /// longer kept).
    pub fn missing(&self) -> usize {
        self.members
            .iter()
            .filter(|m| m.individual.is_none())
            .count()
    }

    /// Where each member goes (in `members`' order), with `gap` member
    /// widths between neighbours in a row: a layered layout with few
    /// crossings, ancestors above descendants.
    pub fn layout(&self, gap: f32) -> Vec<Place> {
        layered(self.members.len(), &self.links, gap)
    }
}

/// Where each of `n` members of a connected family goes, given its
/// `(parent, child)` links by index, with `gap` member widths between
/// neighbours in a row: a layered layout with few crossings (Sugiyama's),
/// parents above children. Family trees and the library's lineages across
/// people are both drawn with it.
pub fn layered(n: usize, links: &[(usize, usize)], gap: f32) -> Vec<Place> {
    let vertices: Vec<(u32, (f64, f64))> = (0..n as u32).map(|i| (i, (1.0, 1.0))).collect();
    let edges: Vec<(u32, u32)> = links.iter().map(|&(p, c)| (p as u32, c as u32)).collect();
    let config = rust_sugiyama::configure::Config {
        vertex_spacing: f64::from(gap.max(0.0)),
        ..Default::default()
    };
    let mut raw = vec![(0.0f64, 0.0f64); n];
    // The family is connected, so this is one component.
    for (component, _, _) in rust_sugiyama::from_vertices_and_edges(&vertices, &edges, &config) {
        for (v, xy) in component {
            if let Some(slot) = raw.get_mut(v) {
                *slot = xy;
            }
        }
    }
    // Rows from the distinct heights, top first; x from the left edge.
    let mut heights: Vec<f64> = raw.iter().map(|&(_, y)| y).collect();
    heights.sort_by(f64::total_cmp);
    heights.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    let left = raw.iter().map(|&(x, _)| x).fold(f64::INFINITY, f64::min);
    let step = 1.0 + f64::from(gap.max(0.0));
    raw.iter()
        .map(|&(x, y)| Place {
            x: ((x - left) / step * f64::from(1.0 + gap.max(0.0))) as f32,
            row: heights
                .iter()
                .position(|h| (h - y).abs() < 1e-6)
                .unwrap_or(0),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ind(id: u64, parents: &[u64], generation: u32) -> Individual {
        Individual {
            id,
            genes: vec![id as f32 / 100.0],
            parents: parents.to_vec(),
            generation,
            fitness: Some(id as f32),
            seed: None,
        }
    }

    /// Three generations: 1..=4 random, 5 = 1x2, 6 = 2x3, 7 = 4 (asexual),
    /// then 8 = 5x6 (sharing grandparent 2), 9 = 7.
    fn kept() -> Vec<Individual> {
        vec![
            ind(8, &[5, 6], 2),
            ind(9, &[7], 2),
            ind(5, &[1, 2], 1),
            ind(6, &[2, 3], 1),
            ind(7, &[4], 1),
            ind(1, &[], 0),
            ind(2, &[], 0),
            ind(3, &[], 0),
            ind(4, &[], 0),
        ]
    }

    #[test]
    fn a_crossover_child_has_two_parents_and_shared_grandparents_once() {
        let all = kept();
        let tree = FamilyTree::of(&all[0], &all, 4);
        let ids: Vec<u64> = tree.members.iter().map(|m| m.id).collect();
        assert_eq!(ids, vec![8, 5, 6, 1, 2, 3]);
        let depths: Vec<usize> = tree.members.iter().map(|m| m.depth).collect();
        assert_eq!(depths, vec![0, 1, 1, 2, 2, 2]);
        assert_eq!(tree.links.len(), 6, "{:?}", tree.links);
        assert_eq!(tree.missing(), 0);
        // Grandparent 2 is a parent of both parents.
        let two = ids.iter().position(|&i| i == 2).unwrap_or(usize::MAX);
        assert_eq!(tree.links.iter().filter(|&&(p, _)| p == two).count(), 2);
    }

    #[test]
    fn depth_limits_the_tree_and_lost_ancestors_are_known_by_id() {
        let all = kept();
        let tree = FamilyTree::of(&all[0], &all, 1);
        assert_eq!(tree.members.len(), 3);
        // Generation 0 is no longer kept: its members are ids only.
        let recent: Vec<Individual> = all.iter().filter(|i| i.generation > 0).cloned().collect();
        let tree = FamilyTree::of(&all[0], &recent, 4);
        assert_eq!(tree.missing(), 3);
        assert!(tree.members[1].individual.is_some());
        assert!(tree.members[3].individual.is_none());
    }

    #[test]
    fn a_random_individual_is_a_tree_of_one() {
        let all = kept();
        let tree = FamilyTree::of(&all[5], &all, 4);
        assert_eq!(tree.members.len(), 1);
        assert!(tree.links.is_empty());
        let places = tree.layout(0.3);
        assert_eq!(places, vec![Place { x: 0.0, row: 0 }]);
    }

    #[test]
    fn a_parent_is_found_among_those_born_before_its_child() {
        // After a reset, ids start again: #1 of generation 5 is not the
        // parent of #8 of generation 2.
        let mut all = kept();
        all.insert(0, ind(1, &[], 5));
        let tree = FamilyTree::of(&all[1], &all, 4);
        let one = tree.members.iter().find(|m| m.id == 1).expect("#1");
        assert_eq!(one.individual.as_ref().map(|i| i.generation), Some(0));
    }

    #[test]
    fn a_file_claiming_a_cycle_gives_a_tree_not_a_loop() {
        // A hand-edited file may say 11 is 12's parent and 12 is 11's.
        let all = vec![ind(11, &[12, 12], 3), ind(12, &[11], 2)];
        let tree = FamilyTree::of(&all[0], &all, MAX_DEPTH);
        assert_eq!(tree.members.len(), 2);
        assert_eq!(tree.links, vec![(1, 0)]);
        assert_eq!(tree.layout(0.3).len(), 2);
    }

    #[test]
    fn the_layout_puts_parents_above_children_and_no_two_members_together() {
        let all = kept();
        let tree = FamilyTree::of(&all[0], &all, 4);
        let places = tree.layout(0.3);
        assert_eq!(places.len(), tree.members.len());
        for &(p, c) in &tree.links {
            assert!(places[p].row < places[c].row, "{places:?}");
        }
        let bottom = places.iter().map(|p| p.row).max();
        assert_eq!(
            Some(places[0].row),
            bottom,
            "the individual is at the bottom"
        );
        for (i, a) in places.iter().enumerate() {
            for b in &places[i + 1..] {
                assert!(a.row != b.row || (a.x - b.x).abs() >= 1.0, "{places:?}");
            }
        }
    }
}
