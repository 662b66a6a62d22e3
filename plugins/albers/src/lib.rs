//! # Homage to the Square
//!
//! Josef Albers' series of paintings: four nested squares, each a flat colour,
//! the inner ones sitting lower than centre. The genes set the colour of every
//! region and the squares' placement; the thesis lists it among the behavior
//! objects whose evolving attributes are not motions but colours.
//!
//! Albers' canonical four-square format divides the panel into tenths: each
//! square is two tenths narrower than the one around it, with a margin of one
//! tenth at its sides, half a tenth below and one and a half above. Here the
//! `scale` gene sets how small the innermost square is (the sizes step down
//! evenly, as in Albers) and the `offset` gene how far each square drops
//! inside its parent; both genes at 0.5 give Albers' proportions.
//!
//! The picture is static: built once from the genes, `step` does nothing.

#![warn(missing_docs)]

use phenotype_api::{
    export_species, Bounds, Declared, Descriptor, DrawList, FitnessInfo, Gene, GeneInfo, Genes,
    Manifest, Phenotype, Rgba, Species, Term, View,
};

/// The picture space, a square; the outermost square fills it.
pub const BOUNDS: Bounds = Bounds::new(-1.0, -1.0, 1.0, 1.0);

/// Number of nested squares (and of colour regions).
pub const SQUARES: usize = 4;

/// The regions, outermost first: gene id prefix, label prefix, name in docs.
const REGIONS: [(&str, &str, &str); SQUARES] = [
    ("outer", "Outer", "outer panel"),
    ("second", "Second", "second square"),
    ("third", "Third", "third square"),
    ("inner", "Inner", "innermost square"),
];

/// The painting's genes, its fitness term and its behaviour descriptors,
/// each declared once, in [`SLOTS`]: the manifest lists them in that order
/// and each handle is its slot.
pub struct Slots {
    /// Region `k`'s red, green and blue, 0 to 255, outermost region first.
    pub colors: [[Gene<i32>; 3]; SQUARES],
    /// Size of the innermost square relative to the outermost.
    pub scale: Gene<f32>,
    /// How far each square drops inside its parent.
    pub offset: Gene<f32>,
    /// The contrast reward.
    pub contrast: Term,
    /// Area-weighted mean CIELAB lightness.
    pub lightness: Descriptor,
    /// Area-weighted mean CIELAB chroma.
    pub colourfulness: Descriptor,
    /// Innermost square's lightness against the outer panel's.
    pub glow: Descriptor,
}

/// Number of genes.
pub const GENES: usize = 3 * SQUARES + 2;

/// Number of behaviour descriptors.
pub const DESCRIPTORS: usize = 3;

/// Smallest and largest inner-square side, as a fraction of the panel:
/// 0.4 (Albers' 4 tenths) sits in the middle of the range.
const INNER_MIN: f32 = 0.15;
const INNER_MAX: f32 = 0.65;

/// The declarations (see [`Slots`]): the one place each gene's range is
/// written.
pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    colors: REGIONS.map(|(id, label, doc)| {
        [("r", "red"), ("g", "green"), ("b", "blue")].map(|(channel, name)| {
            d.gene(
                GeneInfo::integer(
                    &format!("{id}-{channel}"),
                    &format!("{label} {name}"),
                    0,
                    255,
                )
                .doc(&format!("Amount of {name} in the {doc}")),
            )
        })
    }),
    scale: d.gene(
        GeneInfo::real("scale", "Scale", INNER_MIN, INNER_MAX)
            .doc("Side of the innermost square over the panel's (Albers' is 0.4)"),
    ),
    offset: d.gene(GeneInfo::real("offset", "Offset", 0.0, 1.0).doc(
        "How far each square drops inside the one around it: 0 centred, 0.5 Albers', 1 \
         resting on its bottom edge",
    )),
    contrast: d.term(FitnessInfo::reward(
        "contrast",
        "Contrast",
        1.0,
        "Mean CIELAB difference between adjacent squares / 100 (black against white is 1)",
    )),
    lightness: d.descriptor(
        "lightness",
        "Lightness",
        "How light the painting looks, by area: 0 all black, 1 all white (CIELAB L*)",
    ),
    colourfulness: d.descriptor(
        "colourfulness",
        "Colourfulness",
        "How vivid its colours are, by area: 0 greys, 1 the most saturated sRGB colours \
         (CIELAB chroma over 134)",
    ),
    glow: d.descriptor(
        "glow",
        "Glow",
        "Innermost square against the outer panel: 0 a black centre on white, 0.5 equally \
         light, 1 a white centre on black",
    ),
});

/// The Homage to the Square species.
pub struct Albers;

/// One square: its corners and its colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Square {
    /// Bottom-left corner.
    pub min: [f32; 2],
    /// Top-right corner.
    pub max: [f32; 2],
    /// Fill colour.
    pub color: Rgba,
}

/// A painting: four squares, outermost first.
#[derive(Debug, Clone, PartialEq)]
pub struct AlbersPhenotype {
    squares: [Square; SQUARES],
    /// The contrast fitness, computed once at build.
    contrast: f32,
    /// The behaviour descriptors, in slot order, computed once at build.
    descriptors: [f32; DESCRIPTORS],
}

impl AlbersPhenotype {
    /// Paints the picture the genes describe.
    pub fn paint(genes: &Genes<'_>) -> Self {
        let s = &*SLOTS;
        let inner = genes.get(s.scale);
        // Drop 0 centres each square in its parent, 0.5 is Albers' (bottom
        // margin half the side margin), 1 rests it on its parent's bottom edge.
        let drop = genes.get(s.offset);
        let panel = BOUNDS.max_x - BOUNDS.min_x;
        // Sides shrink by equal steps, as in Albers' tenths.
        let step = panel * (1.0 - inner) / (SQUARES - 1) as f32;
        let mut center = [
            (BOUNDS.min_x + BOUNDS.max_x) / 2.0,
            (BOUNDS.min_y + BOUNDS.max_y) / 2.0,
        ];
        let squares = std::array::from_fn(|k| {
            let side = panel - step * k as f32;
            if k > 0 {
                // The side margin is step / 2; the square drops by drop * margin.
                center[1] -= drop * step / 2.0;
            }
            // Channels are declared 0 to 255; the clamp only keeps a
            // mis-declared table from wrapping.
            let byte = |i: usize| genes.get(s.colors[k][i]).clamp(0, 255) as u8;
            Square {
                min: [center[0] - side / 2.0, center[1] - side / 2.0],
                max: [center[0] + side / 2.0, center[1] + side / 2.0],
                color: Rgba::rgb(byte(0), byte(1), byte(2)),
            }
        });
        let contrast = contrast(&squares);
        let descriptors = describe(&squares);
        Self {
            squares,
            contrast,
            descriptors,
        }
    }

    /// The squares, outermost first.
    pub fn squares(&self) -> &[Square; SQUARES] {
        &self.squares
    }

    /// The contrast fitness value: see [`contrast`].
    pub fn contrast(&self) -> f32 {
        self.contrast
    }
}

/// The mean CIE76 colour difference between each square and the one around
/// it, divided by 100 (so black against white is 1; the most different sRGB
/// colours, blue against green, reach about 2.6).
///
/// CIELAB rather than RGB distance because it roughly follows what the eye
/// sees: equal steps of lightness or hue read as equal contrasts.
pub fn contrast(squares: &[Square]) -> f32 {
    let pairs = squares.windows(2);
    let n = pairs.len();
    if n == 0 {
        return 0.0;
    }
    let sum: f32 = pairs
        .map(|w| {
            let (a, b) = (lab(w[0].color), lab(w[1].color));
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        })
        .sum();
    sum / n as f32 / 100.0
}

// The behaviour descriptors ([`Slots::lightness`], `colourfulness` and
// `glow`).
//
// A painting does not move, so its behaviour is how it looks. Its shape
// hardly varies (four nested squares), so these describe its colour in the
// three ways a viewer of Albers' series tells paintings apart: dark or
// light, greyish or vivid, and whether the centre glows out of a dark
// surround or sinks into a light one. Hue is left out: it is cyclic, and a
// map axis needs ends.

/// The chroma that counts as fully vivid: about the largest an sRGB colour
/// reaches (pure blue, 133.8).
const MAX_CHROMA: f32 = 134.0;

/// The descriptors of a painting whose squares are `squares`, outermost
/// first, each nested in the one before, each in `[0, 1]`: lightness
/// (L* / 100) and colourfulness (chroma / [`MAX_CHROMA`]) averaged over the
/// visible area of each region (a square minus the one inside it), and glow,
/// `0.5 + (L*_inner - L*_outer) / 200`.
pub fn describe(squares: &[Square]) -> [f32; DESCRIPTORS] {
    let area = |s: &Square| (s.max[0] - s.min[0]) * (s.max[1] - s.min[1]);
    let (mut total, mut light, mut chroma) = (0.0f32, 0.0f32, 0.0f32);
    for (k, s) in squares.iter().enumerate() {
        let visible = (area(s) - squares.get(k + 1).map_or(0.0, area)).max(0.0);
        let [l, a, b] = lab(s.color);
        total += visible;
        light += visible * l;
        chroma += visible * a.hypot(b);
    }
    let ends = (squares.first(), squares.last());
    let glow = match ends {
        (Some(outer), Some(inner)) => 0.5 + (lab(inner.color)[0] - lab(outer.color)[0]) / 200.0,
        _ => 0.5,
    };
    let mean = |sum: f32, scale: f32| {
        if total > 0.0 {
            sum / total / scale
        } else {
            0.0
        }
    };
    let s = &*SLOTS;
    let mut out = [0.0; DESCRIPTORS];
    out[s.lightness] = mean(light, 100.0);
    out[s.colourfulness] = mean(chroma, MAX_CHROMA);
    out[s.glow] = glow;
    out.map(|d| {
        if d.is_finite() {
            d.clamp(0.0, 1.0)
        } else {
            0.0
        }
    })
}

/// An sRGB colour in CIELAB (D65 white).
fn lab(c: Rgba) -> [f32; 3] {
    let linear = |v: u8| {
        let v = f32::from(v) / 255.0;
        if v <= 0.040_45 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    let (r, g, b) = (linear(c.r), linear(c.g), linear(c.b));
    let x = (0.412_456 * r + 0.357_576 * g + 0.180_438 * b) / 0.950_47;
    let y = 0.212_673 * r + 0.715_152 * g + 0.072_175 * b;
    let z = (0.019_334 * r + 0.119_192 * g + 0.950_304 * b) / 1.088_83;
    let f = |t: f32| {
        const D: f32 = 6.0 / 29.0;
        if t > D * D * D {
            t.cbrt()
        } else {
            t / (3.0 * D * D) + 4.0 / 29.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

impl Species for Albers {
    type Phenotype = AlbersPhenotype;

    fn manifest() -> Manifest {
        Manifest::new("albers", "Homage to the Square", "1.0.0").explanation(
            "Josef Albers painted hundreds of variations of one picture, Homage to the Square: \
             nested squares of flat colour, the inner ones sitting lower than centre, to show \
             how colours change each other. Here four squares evolve. Twelve genes set the red, \
             green and blue of each region, from the outer panel to the innermost square; Scale \
             sets how small the innermost square is, the others stepping evenly between, and \
             Offset how far each square drops inside the one around it (both at the middle give \
             Albers' own proportions). The contrast fitness rewards neighbouring squares whose \
             colours differ strongly, as the eye sees them.",
        )
        .declare(&SLOTS)
        .duration(1.0)
        .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<AlbersPhenotype, String> {
        // A painting has nothing random about it, so the seed is not needed.
        Ok(AlbersPhenotype::paint(genes))
    }
}

impl Phenotype for AlbersPhenotype {
    fn step(&mut self, _dt: f32) {
        // A static painting: there is nothing to advance.
    }

    fn draw(&self, out: &mut DrawList) {
        // Outermost first, so each square paints over the one around it.
        for s in &self.squares {
            out.rect(s.min, s.max, s.color);
        }
    }

    fn fitness(&self, terms: &mut [f32]) {
        terms[SLOTS.contrast] = self.contrast;
    }

    fn descriptor(&self, out: &mut [f32]) {
        // Already in slot order (see `describe`).
        out.copy_from_slice(&self.descriptors);
    }
}

export_species!(Albers);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::{testing, testing::draw, Rng, Shape};

    fn build(values: &[f32]) -> AlbersPhenotype {
        testing::build::<Albers>(values, 11)
    }

    fn random_genes(rng: &mut Rng) -> Vec<f32> {
        testing::random_genes(rng, GENES)
    }

    /// Genes with the given region colours (bytes) and placement genes.
    fn with_colors(colors: [[u8; 3]; SQUARES], scale: f32, offset: f32) -> Vec<f32> {
        let mut g: Vec<f32> = colors
            .iter()
            .flatten()
            .map(|&c| f32::from(c) / 255.0)
            .collect();
        g.extend([scale, offset]);
        g
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Albers::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "albers");
        assert_eq!(m.name.as_str(), "Homage to the Square");
        assert_eq!(m.genes.len(), GENES);
        assert_eq!(m.descriptors.len(), DESCRIPTORS);
        let ids: Vec<&str> = m.genes.iter().map(|g| g.id.as_str()).collect();
        assert_eq!(&ids[..4], ["outer-r", "outer-g", "outer-b", "second-r"]);
        assert_eq!(
            &ids[9..],
            ["inner-r", "inner-g", "inner-b", "scale", "offset"]
        );
        assert_eq!(m.gene_index("scale"), Some(SLOTS.scale.index()));
        assert_eq!(m.gene_index("offset"), Some(SLOTS.offset.index()));
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        assert_eq!(m.fitness.len(), 1);
        assert_eq!(m.fitness[0].id.as_str(), "contrast");
        let b = m.view.bounds;
        assert_eq!(b.max_x - b.min_x, b.max_y - b.min_y);
    }

    #[test]
    fn draws_four_rects_outermost_first_in_the_gene_colours() {
        let colors = [[200, 30, 10], [240, 160, 0], [20, 90, 200], [255, 255, 255]];
        let p = build(&with_colors(colors, 0.5, 0.5));
        let out = draw(&p);
        assert_eq!(out.commands().len(), SQUARES);
        let mut parent: Option<[f32; 4]> = None;
        for (c, rgb) in out.commands().iter().zip(colors) {
            assert_eq!(c.shape, Shape::RECT);
            assert_eq!(c.color, Rgba::rgb(rgb[0], rgb[1], rgb[2]));
            let pts = out.points_of(c).unwrap_or_default();
            assert_eq!(pts.len(), 2);
            let r = [pts[0].x, pts[0].y, pts[1].x, pts[1].y];
            // Square, and inside the one drawn before it.
            assert!(((r[2] - r[0]) - (r[3] - r[1])).abs() < 1e-5);
            if let Some(q) = parent {
                assert!(r[0] > q[0] && r[1] >= q[1] && r[2] < q[2] && r[3] < q[3]);
            }
            parent = Some(r);
        }
        assert_eq!(out.points_of(&out.commands()[0]).map(<[_]>::len), Some(2));
    }

    #[test]
    fn middle_placement_genes_give_albers_tenths() {
        let p = build(&with_colors([[0; 3]; SQUARES], 0.5, 0.5));
        // In tenths of the panel: (left, bottom, right, top) margins of each square.
        let expected = [
            [0.0, 0.0, 0.0, 0.0],
            [1.0, 0.5, 1.0, 1.5],
            [2.0, 1.0, 2.0, 3.0],
            [3.0, 1.5, 3.0, 4.5],
        ];
        for (s, e) in p.squares().iter().zip(expected) {
            let tenths = |v: f32| v / 0.2;
            let m = [
                tenths(s.min[0] - BOUNDS.min_x),
                tenths(s.min[1] - BOUNDS.min_y),
                tenths(BOUNDS.max_x - s.max[0]),
                tenths(BOUNDS.max_y - s.max[1]),
            ];
            for (got, want) in m.iter().zip(e) {
                assert!((got - want).abs() < 1e-4, "{m:?} vs {e:?}");
            }
        }
        // Offset 0 centres them; offset 1 rests each on its parent's bottom.
        let centred = build(&with_colors([[0; 3]; SQUARES], 0.5, 0.0));
        assert!(centred
            .squares()
            .iter()
            .all(|s| (s.min[1] + s.max[1]).abs() < 1e-5));
        let resting = build(&with_colors([[0; 3]; SQUARES], 0.5, 1.0));
        assert!(resting
            .squares()
            .iter()
            .all(|s| (s.min[1] - BOUNDS.min_y).abs() < 1e-5));
    }

    #[test]
    fn every_genome_draws_finite_rects_inside_the_picture() {
        let mut rng = Rng::new(5);
        let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
        genomes.extend((0..500).map(|_| random_genes(&mut rng)));
        for g in &genomes {
            let mut p = build(g);
            p.step(1.0 / 60.0);
            let out = draw(&p);
            assert_eq!(out.commands().len(), SQUARES);
            for q in out.points() {
                assert!(q.is_finite(), "{g:?}");
                assert!(
                    q.x.abs() <= 1.0 + 1e-5 && q.y.abs() <= 1.0 + 1e-5,
                    "{q:?} {g:?}"
                );
            }
            let mut terms = [0.0f32];
            p.fitness(&mut terms);
            assert!(
                terms[SLOTS.contrast].is_finite() && (0.0..3.0).contains(&terms[SLOTS.contrast]),
                "{g:?}"
            );
        }
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Albers>(50, 2.0), Ok(()));
    }

    #[test]
    fn contrast_measures_differences_between_neighbours() {
        let grey = [[128; 3]; SQUARES];
        assert!(build(&with_colors(grey, 0.5, 0.5)).contrast() < 1e-6);
        let (k, w) = ([0, 0, 0], [255, 255, 255]);
        let stripes = build(&with_colors([k, w, k, w], 0.5, 0.5)).contrast();
        assert!((stripes - 1.0).abs() < 1e-3, "{stripes}");
        // Only neighbours count: black, black, white, white has one edge of three.
        let halves = build(&with_colors([k, k, w, w], 0.5, 0.5)).contrast();
        assert!((halves - 1.0 / 3.0).abs() < 1e-3, "{halves}");
        // Lightness matters more than a small hue shift.
        let subtle = build(&with_colors(
            [[200, 60, 60], [200, 70, 60], [200, 60, 60], [200, 70, 60]],
            0.5,
            0.5,
        ));
        assert!(subtle.contrast() < 0.1 && subtle.contrast() > 0.0);
        let p = build(&with_colors([k, w, k, w], 0.2, 0.9));
        let mut terms = [0.0f32];
        p.fitness(&mut terms);
        assert_eq!(terms[SLOTS.contrast], p.contrast());
    }

    fn descriptors_of(p: &AlbersPhenotype) -> [f32; DESCRIPTORS] {
        let mut d = [0.0; DESCRIPTORS];
        p.descriptor(&mut d);
        d
    }

    #[test]
    fn the_gene_table_reads_genes_as_before() {
        // The ranges moved from `paint` into the table: placement genes read
        // exactly as before, colour channels as whole numbers 0 to 255 in
        // equal shares of the gene (the old rounding put at most one level
        // of 255 elsewhere for some values).
        let m = Albers::manifest();
        assert!(m.genes[..12]
            .iter()
            .all(|g| g.kind == phenotype_api::GeneKind::INTEGER && g.max == 255.0));
        let mut rng = Rng::new(21);
        for _ in 0..200 {
            let u = random_genes(&mut rng);
            let p = build(&u);
            let side = |s: &Square| s.max[0] - s.min[0];
            let inner = 0.15 + (0.65 - 0.15) * u[SLOTS.scale.index()];
            assert!((side(&p.squares()[SQUARES - 1]) / 2.0 - inner).abs() < 1e-6);
            let drop = u[SLOTS.offset.index()] * (2.0 - 2.0 * inner) / 3.0 / 2.0;
            let centre = |s: &Square| (s.min[1] + s.max[1]) / 2.0;
            assert!((centre(&p.squares()[1]) + drop).abs() < 1e-6);
            for (k, s) in p.squares().iter().enumerate() {
                let byte = |i: usize| {
                    let v = u[SLOTS.colors[k][i].index()];
                    let old = (v * 255.0).round();
                    let new = ((v * 256.0).floor()).min(255.0);
                    assert!((new - old).abs() <= 1.0);
                    new as u8
                };
                assert_eq!(s.color, Rgba::rgb(byte(0), byte(1), byte(2)));
            }
        }
    }

    #[test]
    fn descriptors_are_in_range_and_tell_random_paintings_apart() {
        let m = Albers::manifest();
        let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
        assert_eq!(ids, ["lightness", "colourfulness", "glow"]);
        let mut rng = Rng::new(23);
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
        // Ten random paintings already spread over a good part of each axis.
        let spread = testing::descriptor_spread(&all[2..12]).unwrap_or_else(|e| panic!("{e}"));
        for (k, s) in spread.iter().enumerate() {
            assert!(*s > 0.1, "descriptor {k}: spread {s}");
        }
    }

    #[test]
    fn descriptors_read_the_paintings_colours() {
        let (k, w) = ([0, 0, 0], [255, 255, 255]);
        let d = |colors, scale| descriptors_of(&build(&with_colors(colors, scale, 0.5)));
        let close = |a: [f32; 3], b: [f32; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-3);
        assert!(close(d([k; SQUARES], 0.5), [0.0, 0.0, 0.5]));
        assert!(close(d([w; SQUARES], 0.5), [1.0, 0.0, 0.5]));
        // A white centre glows out of black; the outer panel is most of the area.
        let glowing = d([k, k, k, w], 0.5);
        assert!((glowing[SLOTS.glow] - 1.0).abs() < 1e-3);
        assert!(glowing[SLOTS.lightness] < 0.2);
        assert!(d([w, w, w, k], 0.5)[SLOTS.glow] < 1e-3);
        // A bigger inner square shows more of its colour.
        assert!(d([k, k, k, w], 1.0)[SLOTS.lightness] > glowing[SLOTS.lightness]);
        // Saturated colours are vivid, greys are not, whatever their lightness.
        let vivid = d([[255, 0, 0], [0, 0, 255], [0, 255, 0], [255, 0, 255]], 0.5);
        assert!(vivid[SLOTS.colourfulness] > 0.6, "{vivid:?}");
        assert!(d([[128; 3], w, k, [60; 3]], 0.5)[SLOTS.colourfulness] < 1e-3);
    }

    #[test]
    fn lab_matches_reference_values() {
        let close = |a: [f32; 3], b: [f32; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.1);
        assert!(close(lab(Rgba::WHITE), [100.0, 0.0, 0.0]));
        assert!(close(lab(Rgba::BLACK), [0.0, 0.0, 0.0]));
        // sRGB red, green and blue (reference values from the CIE formulas).
        assert!(close(lab(Rgba::rgb(255, 0, 0)), [53.24, 80.09, 67.20]));
        assert!(close(lab(Rgba::rgb(0, 255, 0)), [87.73, -86.18, 83.18]));
        assert!(close(lab(Rgba::rgb(0, 0, 255)), [32.30, 79.19, -107.86]));
    }
}
