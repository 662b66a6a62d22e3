//! # Tree biomorph
//!
//! Fractal trees in the spirit of Dawkins' *Blind Watchmaker* biomorphs, with
//! the extra asymmetry of the Character Evolution Tool's version (thesis
//! section 4, figures 14 and 15): every fork turns its left branch by one
//! angle and its right branch by another, so trees lean, curl and spiral.
//!
//! Eight genes, in the thesis' order: x, y, angle 1, angle 2, size, levels,
//! length ratio, thickness. One fitness function, `space-filling`, rewards
//! trees whose vertices spread over the picture.
//!
//! The tree is static: it is built once from the genes, and its vertices and
//! fitness are computed then, so `step` and `fitness` cost nothing.

#![warn(missing_docs)]

use std::f32::consts::{FRAC_PI_2, PI};

use phenotype_api::{
    export_species, Bounds, DrawList, FitnessInfo, Genes, Manifest, Phenotype, Rgba, Species, View,
};

/// The picture space (y up). The space-filling fitness only counts vertices
/// inside it, and drawing clips to it.
pub const BOUNDS: Bounds = Bounds::new(-1.0, -1.0, 1.0, 1.0);

/// The deepest recursion the `levels` gene can ask for. A tree of `L` levels
/// has `2^L - 1` segments and `2^L` vertices, so 10 keeps the O(V²) fitness at
/// about half a million distances.
pub const MAX_LEVELS: i32 = 10;

/// The reported space-filling value is `log10(1 + S) / SPACE_FILLING_DECADES`,
/// `S` being the thesis' raw sum in view units.
///
/// Why a logarithm and not a plain divisor: `S` grows with the square of the
/// vertex count, which spans 2 to 1024, so over uniformly random genes it
/// ranges over six orders of magnitude (5% quantile 0.25, median about 140,
/// 95% about 120 000, best seen about 400 000). No single divisor gives both
/// a tiny and a bushy tree a readable score, and a linear score in the
/// hundreds would swamp the user's interactive fitness (at most 1). The
/// logarithm is monotone, so it ranks trees exactly as `S` does (and the host
/// mates by rank); with 5 decades a bare trunk scores under 0.05, the median
/// random tree 0.43, the middle half of random trees 0.15 to 0.75, and a
/// spread-out 10-level tree (S = 100 000) 1.0.
pub const SPACE_FILLING_DECADES: f64 = 5.0;

/// Gene indices, in genome order.
pub mod gene {
    /// Trunk base x.
    pub const X: usize = 0;
    /// Trunk base y.
    pub const Y: usize = 1;
    /// Left branching angle.
    pub const ANGLE1: usize = 2;
    /// Right branching angle.
    pub const ANGLE2: usize = 3;
    /// Trunk length.
    pub const SIZE: usize = 4;
    /// Recursion depth.
    pub const LEVELS: usize = 5;
    /// Branch length ratio per level.
    pub const LENGTH_RATIO: usize = 6;
    /// Trunk line width.
    pub const THICKNESS: usize = 7;
    /// Number of genes.
    pub const COUNT: usize = 8;
}

/// The largest branching angle, 135 degrees: beyond it branches fold back
/// onto their parents and the tree stops reading as a tree.
const MAX_ANGLE: f32 = 0.75 * PI;

/// Trunk colour (bark brown) and tip colour (leaf green).
const TRUNK: [f32; 3] = [110.0, 72.0, 40.0];
const TIP: [f32; 3] = [84.0, 170.0, 62.0];

/// Tips are drawn this fraction as thick as the trunk.
const TIP_WIDTH: f32 = 0.3;

/// The tree biomorph species.
pub struct Tree;

/// The shape the genes describe, in view units and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TreeParams {
    /// Trunk base.
    pub base: [f32; 2],
    /// Counter-clockwise turn of each left branch from its parent.
    pub angle1: f32,
    /// Clockwise turn of each right branch from its parent.
    pub angle2: f32,
    /// Trunk length.
    pub size: f32,
    /// Recursion depth, 1 (a bare trunk) to [`MAX_LEVELS`].
    pub levels: u32,
    /// Each level's branches are this fraction of their parent's length.
    pub length_ratio: f32,
    /// Trunk line width.
    pub thickness: f32,
}

impl TreeParams {
    /// Scales a genome to a shape.
    pub fn from_genes(genes: &Genes<'_>) -> Self {
        Self {
            base: [
                genes.range(gene::X, -0.8, 0.8),
                genes.range(gene::Y, -1.0, 0.5),
            ],
            angle1: genes.range(gene::ANGLE1, 0.0, MAX_ANGLE),
            angle2: genes.range(gene::ANGLE2, 0.0, MAX_ANGLE),
            size: genes.range(gene::SIZE, 0.05, 0.6),
            levels: genes.int(gene::LEVELS, 1, MAX_LEVELS) as u32,
            length_ratio: genes.range(gene::LENGTH_RATIO, 0.5, 0.9),
            thickness: genes.range(gene::THICKNESS, 0.004, 0.05),
        }
    }
}

/// One branch: a segment and the generation it belongs to (0 = trunk).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    a: [f32; 2],
    b: [f32; 2],
    heading: f32,
    length: f32,
    level: u32,
}

/// A grown tree.
#[derive(Debug, Clone)]
pub struct TreePhenotype {
    /// Breadth first, trunk first, so tips draw on top.
    segments: Vec<Segment>,
    /// The root, then each segment's end point in segment order.
    vertices: Vec<[f32; 2]>,
    levels: u32,
    thickness: f32,
    /// The raw space-filling sum, computed once at build.
    raw: f64,
    /// Its normalised value, see [`normalise_space_filling`].
    space_filling: f32,
}

impl TreePhenotype {
    /// Grows the tree for `params`.
    pub fn grow(params: &TreeParams) -> Self {
        let levels = params.levels.clamp(1, MAX_LEVELS as u32);
        let n_segments = (1usize << levels) - 1;
        let mut segments = Vec::with_capacity(n_segments);
        let trunk_tip = [params.base[0], params.base[1] + params.size];
        segments.push(Segment {
            a: params.base,
            b: trunk_tip,
            heading: FRAC_PI_2,
            length: params.size,
            level: 0,
        });
        // Each level forks every segment of the previous one; the previous
        // level occupies `start..end` because the list is breadth first.
        let mut start = 0;
        for level in 1..levels {
            let end = segments.len();
            for i in start..end {
                let parent = segments[i];
                let length = parent.length * params.length_ratio;
                for heading in [
                    parent.heading + params.angle1,
                    parent.heading - params.angle2,
                ] {
                    let b = [
                        parent.b[0] + length * heading.cos(),
                        parent.b[1] + length * heading.sin(),
                    ];
                    segments.push(Segment {
                        a: parent.b,
                        b,
                        heading,
                        length,
                        level,
                    });
                }
            }
            start = end;
        }
        let mut vertices = Vec::with_capacity(segments.len() + 1);
        vertices.push(params.base);
        vertices.extend(segments.iter().map(|s| s.b));
        let raw = space_filling_raw(&vertices, &BOUNDS);
        Self {
            segments,
            vertices,
            levels,
            thickness: params.thickness,
            raw,
            space_filling: normalise_space_filling(raw),
        }
    }

    /// The tree's vertices: the root, then every branch end point.
    pub fn vertices(&self) -> &[[f32; 2]] {
        &self.vertices
    }

    /// The raw space-filling sum: see [`space_filling_raw`].
    pub fn space_filling_raw(&self) -> f64 {
        self.raw
    }

    /// The reported space-filling value: see [`normalise_space_filling`].
    pub fn space_filling(&self) -> f32 {
        self.space_filling
    }
}

/// Maps the raw sum to the reported scale, `log10(1 + raw) / 5` (see
/// [`SPACE_FILLING_DECADES`]): 0 when no pair is inside, 1 at a raw sum of
/// about 100 000. Monotone in `raw`.
pub fn normalise_space_filling(raw: f64) -> f32 {
    ((1.0 + raw.max(0.0)).log10() / SPACE_FILLING_DECADES) as f32
}

/// The thesis' space-filling measure: the sum of the distances between every
/// pair of `vertices` that both lie inside `bounds` (edges included).
/// Accumulated in `f64` because a 10-level tree adds half a million terms.
pub fn space_filling_raw(vertices: &[[f32; 2]], bounds: &Bounds) -> f64 {
    let mut sum = 0.0f64;
    let inside = |p: &[f32; 2]| bounds.contains(p[0], p[1]);
    for (i, p) in vertices.iter().enumerate() {
        if !inside(p) {
            continue;
        }
        for q in vertices[i + 1..].iter().filter(|q| inside(q)) {
            let dx = f64::from(p[0] - q[0]);
            let dy = f64::from(p[1] - q[1]);
            sum += (dx * dx + dy * dy).sqrt();
        }
    }
    sum
}

/// Clips segment `a`-`b` to `r` (Liang-Barsky), so nothing is drawn outside the
/// picture space. `None` when the segment misses it entirely.
fn clip(a: [f32; 2], b: [f32; 2], r: &Bounds) -> Option<([f32; 2], [f32; 2])> {
    let dx = b[0] - a[0];
    let dy = b[1] - a[1];
    let mut t0 = 0.0f32;
    let mut t1 = 1.0f32;
    for (p, q) in [
        (-dx, a[0] - r.min_x),
        (dx, r.max_x - a[0]),
        (-dy, a[1] - r.min_y),
        (dy, r.max_y - a[1]),
    ] {
        if p == 0.0 {
            // Parallel to this edge: inside or out for the whole segment.
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let at = |t: f32| [a[0] + t * dx, a[1] + t * dy];
    Some((at(t0), at(t1)))
}

impl Species for Tree {
    type Phenotype = TreePhenotype;

    fn manifest() -> Manifest {
        Manifest::new("tree", "Tree biomorph", "1.0.0")
            .explanation(
                "Fractal trees like the biomorphs of Richard Dawkins' Blind Watchmaker, with more \
                 asymmetry: a trunk forks into two branches, each branch forks again, level after \
                 level, and the left branches turn by one angle while the right branches turn by \
                 another, so trees lean, curl and spiral. X and Y place the trunk's base, Angle 1 \
                 and Angle 2 set the left and right branching angles, Size is the trunk's length, \
                 Levels how many times the tree forks, Length ratio how much shorter each level \
                 is than the one before, and Thickness the width of the lines. The space-filling \
                 fitness adds up the distances between every pair of branch points inside the \
                 picture, so it rewards big, bushy trees that spread out to fill the frame.",
            )
            .gene(
                "x",
                "X",
                "Horizontal position of the trunk's base, -0.8 to 0.8",
            )
            .gene(
                "y",
                "Y",
                "Vertical position of the trunk's base, -1 (bottom) to 0.5",
            )
            .gene(
                "angle1",
                "Angle 1",
                "Turn of every left branch, 0 to 135 degrees",
            )
            .gene(
                "angle2",
                "Angle 2",
                "Turn of every right branch, 0 to 135 degrees",
            )
            .gene(
                "size",
                "Size",
                "Length of the trunk, 0.05 to 0.6 of the picture's half-width",
            )
            .gene(
                "levels",
                "Levels",
                "How many times the tree forks: 1 (bare trunk) to 10 levels",
            )
            .gene(
                "length-ratio",
                "Length ratio",
                "Each level's length over its parent's, 0.5 to 0.9",
            )
            .gene(
                "thickness",
                "Thickness",
                "Width of the trunk's line; branches taper from it",
            )
            .fitness(FitnessInfo::reward(
                "space-filling",
                "Space filling",
                1.0,
                "Sum S of the distances between every pair of tree vertices inside the picture, \
                 reported as log10(1 + S) / 5: a bare trunk under 0.05, a middling random tree \
                 0.15 to 0.75, a bushy tree filling the frame 1 or a little more",
            ))
            .duration(1.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<TreePhenotype, String> {
        // Nothing about a tree is random, so the seed is not needed.
        Ok(TreePhenotype::grow(&TreeParams::from_genes(genes)))
    }
}

impl Phenotype for TreePhenotype {
    fn step(&mut self, _dt: f32) {
        // A static picture: there is nothing to advance.
    }

    fn draw(&self, out: &mut DrawList) {
        let last = (self.levels.max(2) - 1) as f32;
        for s in &self.segments {
            let Some((a, b)) = clip(s.a, s.b, &BOUNDS) else {
                continue;
            };
            // Colour and width follow the generation: brown thick trunk, thin green tips.
            let t = s.level as f32 / last;
            let mix = |i: usize| (TRUNK[i] + (TIP[i] - TRUNK[i]) * t).round() as u8;
            let color = Rgba::rgb(mix(0), mix(1), mix(2));
            let width = self.thickness * (1.0 - (1.0 - TIP_WIDTH) * t);
            out.line(a, b, color, width);
        }
    }

    fn fitness(&self, terms: &mut [f32]) {
        if let Some(t) = terms.first_mut() {
            *t = self.space_filling;
        }
    }
}

export_species!(Tree);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::{testing, testing::draw, Rng, Shape};

    fn build(values: &[f32]) -> TreePhenotype {
        testing::build::<Tree>(values, 7)
    }

    fn random_genes(rng: &mut Rng) -> Vec<f32> {
        testing::random_genes(rng, gene::COUNT)
    }

    /// Genes as the scaled values they stand for (the inverse of `from_genes`).
    fn genes_for(x: f32, y: f32, a1: f32, a2: f32, size: f32, levels: u32, ratio: f32) -> Vec<f32> {
        let unit = |v: f32, lo: f32, hi: f32| (v - lo) / (hi - lo);
        vec![
            unit(x, -0.8, 0.8),
            unit(y, -1.0, 0.5),
            unit(a1, 0.0, MAX_ANGLE),
            unit(a2, 0.0, MAX_ANGLE),
            unit(size, 0.05, 0.6),
            // The middle of the level's bucket, safe from rounding.
            (levels as f32 - 0.5) / MAX_LEVELS as f32,
            unit(ratio, 0.5, 0.9),
            0.5,
        ]
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Tree::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "tree");
        assert_eq!(m.name.as_str(), "Tree biomorph");
        let ids: Vec<&str> = m.genes.iter().map(|g| g.id.as_str()).collect();
        assert_eq!(
            ids,
            [
                "x",
                "y",
                "angle1",
                "angle2",
                "size",
                "levels",
                "length-ratio",
                "thickness"
            ]
        );
        assert_eq!(m.genes.len(), gene::COUNT);
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        assert_eq!(m.fitness.len(), 1);
        assert_eq!(m.fitness[0].id.as_str(), "space-filling");
        assert_eq!(m.fitness[0].sense.sign(), Some(1.0));
        assert_eq!(m.view.bounds, BOUNDS);
    }

    #[test]
    fn every_genome_draws_finite_clipped_lines_and_fitness() {
        let mut rng = Rng::new(42);
        let mut genomes = vec![vec![0.0; gene::COUNT], vec![1.0; gene::COUNT]];
        genomes.extend((0..300).map(|_| random_genes(&mut rng)));
        for g in &genomes {
            let mut p = build(g);
            p.step(1.0 / 60.0);
            let out = draw(&p);
            assert!(out.commands().len() < 1 << MAX_LEVELS);
            for c in out.commands() {
                assert_eq!(c.shape, Shape::LINE);
                assert!(c.width.is_finite() && c.width > 0.0, "{g:?}");
            }
            for q in out.points() {
                assert!(q.is_finite(), "{g:?}");
                let eps = 1e-4;
                assert!(
                    q.x.abs() <= 1.0 + eps && q.y.abs() <= 1.0 + eps,
                    "{q:?} {g:?}"
                );
            }
            let mut terms = [0.0f32];
            p.fitness(&mut terms);
            assert!(terms[0].is_finite() && terms[0] >= 0.0, "{g:?}");
            assert!(p.vertices().len() <= 1 << MAX_LEVELS);
        }
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Tree>(50, 2.0), Ok(()));
    }

    #[test]
    fn a_one_level_tree_is_a_trunk_whose_score_is_its_length() {
        let p = build(&genes_for(0.1, -0.5, 0.3, 0.3, 0.4, 1, 0.7));
        assert_eq!(p.vertices().len(), 2);
        let [root, tip] = [p.vertices()[0], p.vertices()[1]];
        assert!((root[0] - 0.1).abs() < 1e-5 && (root[1] + 0.5).abs() < 1e-5);
        assert!((tip[0] - 0.1).abs() < 1e-5 && (tip[1] + 0.1).abs() < 1e-5);
        assert!((p.space_filling_raw() - 0.4).abs() < 1e-6);
        let expected = (1.4f64.log10() / 5.0) as f32;
        assert!((p.space_filling() - expected).abs() < 1e-6);
        assert_eq!(draw(&p).commands().len(), 1);
    }

    #[test]
    fn a_two_level_tree_matches_a_hand_built_brute_force_sum() {
        let (a1, a2, size, ratio) = (0.5f32, 1.1f32, 0.4f32, 0.6f32);
        let p = build(&genes_for(0.0, -0.6, a1, a2, size, 2, ratio));
        // Root, trunk tip, left tip, right tip, built by hand.
        let l = size * ratio;
        let top = [0.0, -0.6 + size];
        let left_heading = FRAC_PI_2 + a1;
        let right_heading = FRAC_PI_2 - a2;
        let hand = [
            [0.0f32, -0.6f32],
            top,
            [
                top[0] + l * left_heading.cos(),
                top[1] + l * left_heading.sin(),
            ],
            [
                top[0] + l * right_heading.cos(),
                top[1] + l * right_heading.sin(),
            ],
        ];
        assert_eq!(p.vertices().len(), 4);
        for (v, h) in p.vertices().iter().zip(&hand) {
            assert!(
                (v[0] - h[0]).abs() < 1e-4 && (v[1] - h[1]).abs() < 1e-4,
                "{v:?} {h:?}"
            );
        }
        let mut brute = 0.0f64;
        for i in 0..4 {
            for j in 0..4 {
                if i < j {
                    let d = ((hand[i][0] - hand[j][0]).powi(2) + (hand[i][1] - hand[j][1]).powi(2))
                        .sqrt();
                    brute += f64::from(d);
                }
            }
        }
        assert!(
            (p.space_filling_raw() - brute).abs() < 1e-4 * brute,
            "{brute}"
        );
        let expected = ((1.0 + brute).log10() / 5.0) as f32;
        assert!((p.space_filling() - expected).abs() < 1e-5);
        let mut terms = [0.0f32];
        p.fitness(&mut terms);
        assert_eq!(terms[0], p.space_filling());
        // Asymmetry: the two tips are not mirror images.
        assert!((hand[2][0] + hand[3][0]).abs() > 0.01);
    }

    #[test]
    fn vertices_outside_the_picture_are_excluded() {
        // The trunk's tip ends above the top edge: only the root is inside.
        let p = build(&genes_for(0.0, 0.5, 0.3, 0.3, 0.6, 1, 0.7));
        assert_eq!(p.vertices().len(), 2);
        assert!(p.vertices()[1][1] > 1.0);
        assert_eq!(p.space_filling(), 0.0);
        assert_eq!(p.space_filling_raw(), 0.0);
        // A tree that spills over: its score is the inside-only sum, below the all-vertex sum.
        let big = build(&genes_for(0.6, -0.2, 0.4, 0.7, 0.6, 8, 0.85));
        let v = big.vertices();
        let inside: Vec<[f32; 2]> = v
            .iter()
            .copied()
            .filter(|p| p[0].abs() <= 1.0 && p[1].abs() <= 1.0)
            .collect();
        assert!(inside.len() < v.len() && !inside.is_empty());
        let everywhere = Bounds::new(-1e6, -1e6, 1e6, 1e6);
        let inside_sum = space_filling_raw(&inside, &everywhere);
        assert!((space_filling_raw(v, &BOUNDS) - inside_sum).abs() < 1e-6 * inside_sum);
        assert!(space_filling_raw(v, &everywhere) > inside_sum);
    }

    #[test]
    fn bigger_bushier_trees_fill_more_space() {
        let tiny = build(&genes_for(0.0, -0.8, 0.2, 0.2, 0.2, 2, 0.6));
        let deeper = build(&genes_for(0.0, -0.8, 0.2, 0.2, 0.2, 6, 0.6));
        let wider = build(&genes_for(0.0, -0.8, 1.0, 1.2, 0.2, 6, 0.6));
        let bushy = build(&genes_for(0.0, -0.4, 1.0, 1.2, 0.35, 10, 0.75));
        assert!(deeper.space_filling() > tiny.space_filling());
        assert!(wider.space_filling() > deeper.space_filling());
        assert!(bushy.space_filling() > wider.space_filling());
        assert!(bushy.space_filling() > 0.8, "{}", bushy.space_filling());
        assert_eq!(bushy.vertices().len(), 1 << 10);
    }

    #[test]
    fn clipping_keeps_inside_parts_only() {
        let r = BOUNDS;
        assert_eq!(
            clip([0.0, 0.0], [0.5, 0.5], &r),
            Some(([0.0, 0.0], [0.5, 0.5]))
        );
        assert_eq!(clip([2.0, 2.0], [3.0, 2.0], &r), None);
        assert_eq!(
            clip([0.0, 0.0], [0.0, 2.0], &r),
            Some(([0.0, 0.0], [0.0, 1.0]))
        );
        assert_eq!(
            clip([-2.0, 0.0], [2.0, 0.0], &r),
            Some(([-1.0, 0.0], [1.0, 0.0]))
        );
    }

    /// Prints the score distribution of random trees (run with `--ignored --nocapture`),
    /// the evidence behind [`SPACE_FILLING_DECADES`].
    #[test]
    #[ignore]
    fn print_score_distribution() {
        let mut rng = Rng::new(1);
        let mut s: Vec<f32> = (0..2000)
            .map(|_| build(&random_genes(&mut rng)).space_filling_raw() as f32)
            .collect();
        s.sort_by(f32::total_cmp);
        for q in [0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 1.0] {
            let i = ((s.len() - 1) as f32 * q) as usize;
            let raw = f64::from(s[i]);
            println!("q{q}: raw {raw:.3} -> {:.3}", normalise_space_filling(raw));
        }
    }
}
