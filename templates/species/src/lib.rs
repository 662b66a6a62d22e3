//! {{species_name}}: a species for the Character Evolution Tool.
//!
//! This file is a complete species you can build and load as it is: a
//! firefly circling on an epicycle (a circle riding on a circle), leaving a
//! trail. Change it into your own. The parts:
//!
//! 1. the slots: the genes (what the GA evolves, each with its kind, range
//!    and unit: the gene table), the fitness terms and the behaviour
//!    descriptors, each declared once; every declaration returns the handle
//!    the rest of the code uses, so no position is written by hand;
//! 2. [`Species::manifest`]: what the tool shows users about the species;
//! 3. [`Species::build`]: genes + seed -> a phenotype;
//! 4. [`Phenotype`]: `step` (animate), `draw` (primitives), `fitness`
//!    (raw terms; the tool weights and sums them), `head` (for gestures),
//!    `descriptor` (what kind of behaviour it showed, for exploration);
//! 5. `export_species!`: the one line that makes this a plugin.

use phenotype_api::{
    export_species, Bounds, Capabilities, Declared, Descriptor, DrawList, FitnessInfo, Gene,
    GeneInfo, Genes, Manifest, Phenotype, Rgba, Rng, Species, Term, View,
};

/// Everything the firefly declares, by name: its genes (a `Gene<f32>` reads
/// a number in its declared units, a `Gene<i32>` a whole number), its
/// fitness term and its behaviour descriptors.
struct Slots {
    radius: Gene<f32>,
    speed: Gene<f32>,
    epicycle: Gene<f32>,
    ratio: Gene<i32>,
    hue: Gene<f32>,
    size: Gene<f32>,
    coverage: Term,
    reach: Descriptor,
    loopiness: Descriptor,
}

/// The declarations, made once (the first time they are needed) and in the
/// order written here: that order is the genome's, the fitness slots' and
/// the descriptor slots'. Keep ids stable once people have saved genotype
/// files (files refer to genes by id), and add new genes at the end.
static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    // The gene table: one declaration per gene, with its kind, range and
    // unit. The tool's sliders show these values, the GA mutates by kind
    // (angles and hues wrap around, bounded genes do not), and `build`
    // reads them back with `genes.get(SLOTS.radius)`.
    radius: d.gene(GeneInfo::real("radius", "Radius", 0.1, 0.7).doc("Size of the big circle")),
    speed: d.gene(
        GeneInfo::real("speed", "Speed", 0.05, 0.6)
            .unit("turns/s")
            .doc("How fast the big circle turns"),
    ),
    epicycle: d.gene(
        GeneInfo::real("epicycle", "Epicycle", 0.0, 0.3)
            .doc("Size of the small circle riding on it"),
    ),
    ratio: d.gene(
        GeneInfo::integer("ratio", "Ratio", 2, 7)
            .doc("How many times faster the small circle turns"),
    ),
    hue: d.gene(GeneInfo::cyclic("hue", "Hue", 0.0, 360.0).unit("°").doc("Colour of the firefly")),
    size: d.gene(GeneInfo::real("size", "Size", 0.02, 0.08).doc("Size of the firefly itself")),
    coverage: d.term(FitnessInfo::reward(
        "coverage",
        "Coverage",
        1.0,
        "Fraction of the picture the trail has visited (0 to 1)",
    )),
    // Behaviour descriptors: numbers in [0, 1] saying what kind of firefly
    // this was, so exploration keeps one of every kind.
    reach: d.descriptor("reach", "Reach", "0: stays at the centre, 1: reaches the edge"),
    loopiness: d.descriptor("loopiness", "Loopiness", "0: plain circle, 1: big loops"),
});

/// The picture space: `[-1, 1]` on both axes, y up.
const BOUNDS: Bounds = Bounds::new(-1.0, -1.0, 1.0, 1.0);

/// Trail length in samples. Allocated once in `build`: `step` must not
/// allocate, it runs sixty times a second for every individual.
const TRAIL: usize = 90;

/// The coverage fitness divides the picture into GRID x GRID cells.
const GRID: usize = 10;

/// The species: a unit struct; everything about it is in the trait.
pub struct Firefly;

/// One living firefly.
pub struct FireflyPhenotype {
    radius: f32,
    speed: f32,
    epicycle: f32,
    ratio: f32,
    color: Rgba,
    size: f32,
    phase: f32,
    time: f32,
    trail: Vec<[f32; 2]>,
    next: usize,
    visited: [bool; GRID * GRID],
}

impl Species for Firefly {
    type Phenotype = FireflyPhenotype;

    fn manifest() -> Manifest {
        Manifest::new("{{species_id}}", "{{species_name}}", env!("CARGO_PKG_VERSION"))
            .explanation(
                "A firefly circling on a circle that itself circles, leaving a trail. \
                 Its genes set the sizes and speeds of the two circles, its colour and \
                 its size. The coverage fitness rewards fireflies whose trail visits \
                 much of the picture.",
            )
            // The genes, the fitness term and the descriptors, in the
            // order `SLOTS` declares them (so the handles are their slots).
            .declare(&SLOTS)
            // It tracks a point: the gesture tool can make it follow a stroke.
            .capability(Capabilities::HEAD)
            .duration(6.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, seed: u64) -> Result<FireflyPhenotype, String> {
        // Each gene in its declared units, typed by its handle: `f32` for
        // numbers, `i32` for integers (`usize` choices, `bool` toggles;
        // `genes.get_radians` for a gene declared in degrees).
        let radius = genes.get(SLOTS.radius);
        let epicycle = genes.get(SLOTS.epicycle);
        // Everything random comes from the seed, so the same genes and seed
        // always give the same firefly.
        let phase = Rng::new(seed).range(0.0, std::f32::consts::TAU);
        Ok(FireflyPhenotype {
            radius,
            speed: genes.get(SLOTS.speed),
            epicycle,
            ratio: genes.get(SLOTS.ratio) as f32,
            color: Rgba::from_hsv(genes.get(SLOTS.hue) / 360.0, 0.8, 1.0),
            size: genes.get(SLOTS.size),
            phase,
            time: 0.0,
            trail: vec![[0.0, 0.0]; TRAIL],
            next: 0,
            visited: [false; GRID * GRID],
        })
    }
}

impl FireflyPhenotype {
    /// Where the firefly is at time `t`.
    fn position(&self, t: f32) -> [f32; 2] {
        let a = std::f32::consts::TAU * self.speed * t + self.phase;
        let b = a * self.ratio;
        [
            self.radius * a.cos() + self.epicycle * b.cos(),
            self.radius * a.sin() + self.epicycle * b.sin(),
        ]
    }
}

impl Phenotype for FireflyPhenotype {
    fn step(&mut self, dt: f32) {
        self.time += dt;
        let p = self.position(self.time);
        self.trail[self.next] = p;
        self.next = (self.next + 1) % TRAIL;
        // Mark the grid cell under the firefly (coverage fitness).
        let cell = |v: f32| (((v + 1.0) * 0.5 * GRID as f32) as usize).min(GRID - 1);
        self.visited[cell(p[1]) * GRID + cell(p[0])] = true;
    }

    fn draw(&self, out: &mut DrawList) {
        // The trail, oldest first, fading out.
        for k in 1..TRAIL {
            let a = self.trail[(self.next + k - 1) % TRAIL];
            let b = self.trail[(self.next + k) % TRAIL];
            let alpha = (255 * k / TRAIL) as u8;
            let c = Rgba::new(self.color.r, self.color.g, self.color.b, alpha);
            out.line(a, b, c, self.size * 0.3);
        }
        out.disc(self.position(self.time), self.size, self.color);
    }

    fn fitness(&self, terms: &mut [f32]) {
        // `terms[handle]` fills the slot of the term that handle was
        // declared with. Report the raw value; the tool applies the weights.
        let covered = self.visited.iter().filter(|v| **v).count();
        terms[SLOTS.coverage] = covered as f32 / (GRID * GRID) as f32;
    }

    fn head(&self) -> Option<phenotype_api::Point3> {
        // The point the gesture tool follows.
        let [x, y] = self.position(self.time);
        Some(phenotype_api::Point3::new(x, y, 0.0))
    }

    fn descriptor(&self, out: &mut [f32]) {
        // One slot per declared descriptor, each in [0, 1]. These two
        // follow from the genes; a species whose behaviour emerges (a
        // walker, a swarm) would measure them while stepping.
        out[SLOTS.reach] = ((self.radius + self.epicycle) / 1.0).min(1.0);
        out[SLOTS.loopiness] = (self.epicycle / (self.radius + self.epicycle).max(1e-6)).min(1.0);
    }
}

export_species!(Firefly);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::testing;

    #[test]
    fn passes_the_checks_the_tool_makes() {
        // Valid manifest; genes at 0, at 1 and random give finite pictures
        // and fitness; the same genes and seed give the same frames.
        assert_eq!(testing::check_species::<Firefly>(30, 3.0), Ok(()));
    }

    #[test]
    fn a_wider_firefly_covers_more() {
        let mut small = testing::build::<Firefly>(&[0.0, 0.5, 0.0, 0.5, 0.5, 0.5], 1);
        let mut wide = testing::build::<Firefly>(&[1.0, 0.5, 1.0, 0.5, 0.5, 0.5], 1);
        testing::run(&mut small, 6.0);
        testing::run(&mut wide, 6.0);
        let coverage = |p: &FireflyPhenotype| testing::fitness(p, 1)[SLOTS.coverage.index()];
        let (s, w) = (coverage(&small), coverage(&wide));
        assert!(w > s, "wide {w} should beat small {s}");
    }

    #[test]
    fn genes_read_in_their_declared_units() {
        let f = testing::build::<Firefly>(&[1.0, 0.0, 0.5, 1.0, 0.5, 0.0], 1);
        assert_eq!((f.radius, f.speed, f.ratio, f.size), (0.7, 0.05, 7.0, 0.02));
    }
}
