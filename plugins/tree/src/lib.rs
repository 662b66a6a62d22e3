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

use std::f32::consts::FRAC_PI_2;

use phenotype_api::{
    export_species, Bounds, Declared, Descriptor, DrawList, FitnessInfo, Gene, GeneInfo, Genes,
    Manifest, Phenotype, Rgba, Species, Term, View,
};

/// The picture space (y up). The space-filling fitness only counts vertices
/// inside it; the drawing is the whole tree, which may reach past it (the
/// window then shows the branches outside on its margin).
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

/// The tree's genes in the thesis' order, its fitness term and its
/// behaviour descriptors, each declared once, in [`SLOTS`]: the manifest
/// lists them in that order and each handle is its slot.
pub struct Slots {
    /// Trunk base x.
    pub x: Gene<f32>,
    /// Trunk base y.
    pub y: Gene<f32>,
    /// Left branching angle, degrees.
    pub angle1: Gene<f32>,
    /// Right branching angle, degrees.
    pub angle2: Gene<f32>,
    /// Trunk length.
    pub size: Gene<f32>,
    /// Recursion depth.
    pub levels: Gene<i32>,
    /// Branch length ratio per level.
    pub length_ratio: Gene<f32>,
    /// Trunk line width.
    pub thickness: Gene<f32>,
    /// The space-filling reward.
    pub space_filling: Term,
    /// Width of the whole tree over its width plus its height.
    pub width: Descriptor,
    /// Whether the crown rises or hangs.
    pub rise: Descriptor,
    /// Which side the crown leans to.
    pub lean: Descriptor,
}

/// The declarations (see [`Slots`]): the one place each gene's range is
/// written. Lengths are in view units, the picture being 2 wide.
pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    x: d.gene(GeneInfo::real("x", "X", -0.8, 0.8).doc("Horizontal position of the trunk's base")),
    y: d.gene(
        GeneInfo::real("y", "Y", -1.0, 0.5)
            .doc("Vertical position of the trunk's base (-1 is the bottom edge)"),
    ),
    // Bounded, not cyclic: 0 and 135 degrees are opposite shapes, so
    // mutation must reflect at the ends rather than wrap.
    angle1: d.gene(
        GeneInfo::real("angle1", "Angle 1", 0.0, MAX_ANGLE_DEGREES)
            .unit("°")
            .doc("Counter-clockwise turn of every left branch from its parent"),
    ),
    angle2: d.gene(
        GeneInfo::real("angle2", "Angle 2", 0.0, MAX_ANGLE_DEGREES)
            .unit("°")
            .doc("Clockwise turn of every right branch from its parent"),
    ),
    size: d.gene(
        GeneInfo::real("size", "Size", 0.05, 0.6)
            .doc("Length of the trunk, in picture half-widths"),
    ),
    levels: d.gene(
        GeneInfo::integer("levels", "Levels", 1, MAX_LEVELS)
            .doc("How many times the tree forks (1 is a bare trunk)"),
    ),
    length_ratio: d.gene(
        GeneInfo::real("length-ratio", "Length ratio", 0.5, 0.9)
            .doc("Each level's branch length over its parent's"),
    ),
    thickness: d.gene(
        GeneInfo::real("thickness", "Thickness", 0.004, 0.05)
            .doc("Width of the trunk's line, in picture half-widths; branches taper from it"),
    ),
    space_filling: d.term(FitnessInfo::reward(
        "space-filling",
        "Space filling",
        1.0,
        "Sum S of the distances between every pair of tree vertices inside the picture, \
         reported as log10(1 + S) / 5: a bare trunk under 0.05, a middling random tree \
         0.15 to 0.75, a bushy tree filling the frame 1 or a little more",
    )),
    width: d.descriptor(
        "width",
        "Width",
        "The tree's width over its width plus height: 0 a bare upright trunk, 0.5 as \
         wide as tall, 1 flat",
    ),
    rise: d.descriptor(
        "rise",
        "Rise",
        "Where the crown grows from the trunk's tip: 0 hanging straight down, 0.5 level, \
         1 straight up",
    ),
    lean: d.descriptor(
        "lean",
        "Lean",
        "Which side of the trunk's tip the crown grows: 0 all left, 0.5 balanced, 1 all \
         right",
    ),
});

/// Number of genes.
pub const GENES: usize = 8;

/// Number of behaviour descriptors.
pub const DESCRIPTORS: usize = 3;

/// The largest branching angle, in degrees: beyond it branches fold back
/// onto their parents and the tree stops reading as a tree.
const MAX_ANGLE_DEGREES: f32 = 135.0;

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
    /// Reads a genome as a shape, each gene in the units [`SLOTS`]
    /// declares.
    pub fn from_genes(genes: &Genes<'_>) -> Self {
        let s = &*SLOTS;
        Self {
            base: [genes.get(s.x), genes.get(s.y)],
            // Declared in degrees (a bounded range, not a full turn), used in radians.
            angle1: genes.get(s.angle1).to_radians(),
            angle2: genes.get(s.angle2).to_radians(),
            size: genes.get(s.size),
            levels: genes.get(s.levels) as u32,
            length_ratio: genes.get(s.length_ratio),
            thickness: genes.get(s.thickness),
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
    /// The behaviour descriptors, in slot order, computed once at build.
    descriptors: [f32; DESCRIPTORS],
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
        let descriptors = describe(&vertices);
        Self {
            segments,
            vertices,
            levels,
            thickness: params.thickness,
            raw,
            space_filling: normalise_space_filling(raw),
            descriptors,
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

// The behaviour descriptors ([`Slots::width`], `rise` and `lean`).
//
// A tree does not move, so its behaviour is its form: these say how it
// spreads, in ways a user would call different shapes (a tall spire
// against a flat umbrella, a crown that rises against one that weeps or
// curls back down, a tree blown to the left against one blown to the
// right). None of them measures size, which the fitness already rewards,
// and none depends on where the trunk stands (genes X and Y).

/// The descriptors of the tree whose vertices are `vertices` (the root,
/// the trunk's tip, then the crown's branch points), each in `[0, 1]`, in
/// slot order.
///
/// Width is the bounding box's width over width plus height (0 a bare
/// trunk, 0.5 as wide as tall, 1 flat; random trees reach about 0.65, the
/// upright trunk keeping them from being much wider than tall). Rise and
/// lean are the crown's mean vertical and horizontal offset from the
/// trunk's tip over its mean distance from it,
/// mapped from `[-1, 1]` to `[0, 1]` (rise 0 hanging straight down, 1
/// straight up; lean 0 all to the left, 1 all to the right). They are
/// measured from the trunk's tip rather than the root because the trunk,
/// the longest line, would otherwise make every tree rise. A bare trunk has
/// no crown: it counts as rising straight up, leaning nowhere.
pub fn describe(vertices: &[[f32; 2]]) -> [f32; DESCRIPTORS] {
    let s = &*SLOTS;
    let mut out = [0.0; DESCRIPTORS];
    (out[s.width], out[s.rise], out[s.lean]) = (0.0, 1.0, 0.5);
    let Some(&root) = vertices.first() else {
        return out;
    };
    let (mut lo, mut hi) = (root, root);
    for v in vertices {
        for k in 0..2 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
    if w + h > 0.0 {
        out[s.width] = w / (w + h);
    }
    if let [_, tip, crown @ ..] = vertices {
        // f64 sums: a 10-level crown has a thousand points.
        let (mut dx, mut dy, mut dist) = (0.0f64, 0.0f64, 0.0f64);
        for v in crown {
            let (x, y) = (f64::from(v[0] - tip[0]), f64::from(v[1] - tip[1]));
            dx += x;
            dy += y;
            dist += x.hypot(y);
        }
        if dist > 0.0 {
            out[s.rise] = (0.5 + 0.5 * dy / dist) as f32;
            out[s.lean] = (0.5 + 0.5 * dx / dist) as f32;
        }
    }
    out.map(|d| {
        if d.is_finite() {
            d.clamp(0.0, 1.0)
        } else {
            0.5
        }
    })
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
            .declare(&SLOTS)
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
            let (a, b) = (s.a, s.b);
            // Colour and width follow the generation: brown thick trunk, thin green tips.
            let t = s.level as f32 / last;
            let mix = |i: usize| (TRUNK[i] + (TIP[i] - TRUNK[i]) * t).round() as u8;
            let color = Rgba::rgb(mix(0), mix(1), mix(2));
            let width = self.thickness * (1.0 - (1.0 - TIP_WIDTH) * t);
            out.line(a, b, color, width);
        }
    }

    fn fitness(&self, terms: &mut [f32]) {
        terms[SLOTS.space_filling] = self.space_filling;
    }

    fn descriptor(&self, out: &mut [f32]) {
        // Already in slot order (see `describe`).
        out.copy_from_slice(&self.descriptors);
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
        testing::random_genes(rng, GENES)
    }

    /// Genes as the values they stand for (angles in radians): the inverse
    /// of `from_genes`, through the declared gene table.
    fn genes_for(x: f32, y: f32, a1: f32, a2: f32, size: f32, levels: u32, ratio: f32) -> Vec<f32> {
        let table = SLOTS.declarations().genes();
        let values = [
            x,
            y,
            a1.to_degrees(),
            a2.to_degrees(),
            size,
            // The middle of the level's share, safe from rounding.
            levels as f32,
            ratio,
        ];
        let mut g: Vec<f32> = table
            .iter()
            .zip(values)
            .map(|(t, v)| t.unit_of(v))
            .collect();
        g.push(0.5);
        g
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
        assert_eq!(m.genes.len(), GENES);
        assert_eq!(m.descriptors.len(), DESCRIPTORS);
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        assert_eq!(m.fitness.len(), 1);
        assert_eq!(m.fitness[0].id.as_str(), "space-filling");
        assert_eq!(m.fitness[0].sense.sign(), Some(1.0));
        assert_eq!(m.view.bounds, BOUNDS);
    }

    #[test]
    fn the_gene_table_reads_genes_as_before() {
        // The ranges moved from `from_genes` into the table; a stored genome
        // must still grow the same tree (the angles up to rounding, as they
        // are now declared in degrees).
        let m = Tree::manifest();
        let s = &*SLOTS;
        assert_eq!(
            m.genes[s.levels.index()].kind,
            phenotype_api::GeneKind::INTEGER
        );
        for i in [s.angle1.index(), s.angle2.index()] {
            assert_eq!(m.genes[i].kind, phenotype_api::GeneKind::CONTINUOUS);
            assert_eq!(m.genes[i].unit.as_str(), "°");
        }
        let mut rng = Rng::new(99);
        for _ in 0..200 {
            let u = random_genes(&mut rng);
            let p = TreeParams::from_genes(&Genes::new(&m.genes, &u));
            let range = |g: Gene<f32>, lo: f32, hi: f32| lo + (hi - lo) * u[g.index()];
            assert_eq!(p.base, [range(s.x, -0.8, 0.8), range(s.y, -1.0, 0.5)]);
            for (got, g) in [(p.angle1, s.angle1), (p.angle2, s.angle2)] {
                assert!((got - range(g, 0.0, 0.75 * std::f32::consts::PI)).abs() < 1e-6);
            }
            assert_eq!(p.size, range(s.size, 0.05, 0.6));
            let levels = 1 + ((u[s.levels.index()] * 10.0).floor() as u32).min(9);
            assert_eq!(p.levels, levels);
            assert_eq!(p.length_ratio, range(s.length_ratio, 0.5, 0.9));
            assert_eq!(p.thickness, range(s.thickness, 0.004, 0.05));
        }
    }

    #[test]
    fn every_genome_draws_its_whole_tree_in_finite_lines_and_fitness() {
        let mut rng = Rng::new(42);
        let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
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
            assert_eq!(out.commands().len(), p.segments.len(), "every branch");
            for q in out.points() {
                assert!(q.is_finite(), "{g:?}");
            }
            let mut terms = [0.0f32];
            p.fitness(&mut terms);
            let t = terms[SLOTS.space_filling];
            assert!(t.is_finite() && t >= 0.0, "{g:?}");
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
        assert_eq!(terms[SLOTS.space_filling], p.space_filling());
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

    fn descriptors_of(p: &TreePhenotype) -> [f32; DESCRIPTORS] {
        let mut d = [0.0; DESCRIPTORS];
        p.descriptor(&mut d);
        d
    }

    #[test]
    fn descriptors_are_in_range_and_tell_random_trees_apart() {
        let m = Tree::manifest();
        let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
        assert_eq!(ids, ["width", "rise", "lean"]);
        assert!(m
            .capabilities
            .contains(phenotype_api::Capabilities::DESCRIPTORS));
        let mut rng = Rng::new(17);
        let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
        genomes.extend((0..300).map(|_| random_genes(&mut rng)));
        let all: Vec<[f32; DESCRIPTORS]> = genomes
            .iter()
            .map(|g| {
                let mut p = build(g);
                testing::run(&mut p, 1.0);
                descriptors_of(&p)
            })
            .collect();
        for (d, g) in all.iter().zip(&genomes) {
            assert!(d.iter().all(|v| (0.0..=1.0).contains(v)), "{d:?} {g:?}");
        }
        // Ten random trees already spread over a good part of each axis.
        let spread = testing::descriptor_spread(&all[2..12]).unwrap_or_else(|e| panic!("{e}"));
        for (k, s) in spread.iter().enumerate() {
            assert!(*s > 0.1, "descriptor {k}: spread {s}");
        }
    }

    #[test]
    fn descriptors_read_the_trees_form() {
        // A bare trunk: no width, rising, balanced.
        let trunk = build(&genes_for(0.0, -0.5, 0.3, 0.3, 0.4, 1, 0.7));
        assert_eq!(descriptors_of(&trunk), [0.0, 1.0, 0.5]);
        // Mirror-image angles: balanced. Wider angles: wider and lower.
        let narrow = descriptors_of(&build(&genes_for(0.0, -0.8, 0.3, 0.3, 0.3, 6, 0.7)));
        let wide = descriptors_of(&build(&genes_for(0.0, -0.8, 1.2, 1.2, 0.3, 6, 0.7)));
        for d in [narrow, wide] {
            assert!((d[SLOTS.lean] - 0.5).abs() < 1e-4, "{d:?}");
        }
        assert!(wide[SLOTS.width] > narrow[SLOTS.width] + 0.1);
        assert!(wide[SLOTS.rise] < narrow[SLOTS.rise] - 0.1);
        // Branches hanging down past the horizontal on both sides.
        let weeping = descriptors_of(&build(&genes_for(0.0, 0.0, 2.2, 2.2, 0.3, 2, 0.7)));
        assert!(weeping[SLOTS.rise] < 0.3, "{weeping:?}");
        // Left branches turning further than right ones lean the crown left.
        let left = descriptors_of(&build(&genes_for(0.0, -0.8, 1.2, 0.1, 0.3, 6, 0.7)));
        let right = descriptors_of(&build(&genes_for(0.0, -0.8, 0.1, 1.2, 0.3, 6, 0.7)));
        assert!(left[SLOTS.lean] < 0.4 && right[SLOTS.lean] > 0.6);
        assert!((left[SLOTS.lean] + right[SLOTS.lean] - 1.0).abs() < 1e-3);
        // Where the trunk stands is not form.
        let moved = descriptors_of(&build(&genes_for(0.5, -0.2, 1.2, 0.1, 0.3, 6, 0.7)));
        for (a, b) in moved.iter().zip(left) {
            assert!((a - b).abs() < 1e-4, "{moved:?} {left:?}");
        }
    }
}
