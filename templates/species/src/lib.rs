//! {{species_name}}: a species for the Character Evolution Tool.
//!
//! This file is a complete species you can build and load as it is: a
//! firefly circling on an epicycle (a circle riding on a circle), leaving a
//! trail. Change it into your own. The parts:
//!
//! 1. the genes: what the GA evolves, each declared once in the manifest
//!    with its kind, range and unit (the gene table);
//! 2. [`Species::manifest`]: what the tool shows users about the species;
//! 3. [`Species::build`]: genes + seed -> a phenotype;
//! 4. [`Phenotype`]: `step` (animate), `draw` (primitives), `fitness`
//!    (raw terms; the tool weights and sums them), `head` (for gestures),
//!    `descriptor` (what kind of behaviour it showed, for exploration);
//! 5. `export_species!`: the one line that makes this a plugin.

use phenotype_api::{
    export_species, Bounds, Capabilities, DrawList, FitnessInfo, GeneInfo, Genes, Manifest,
    Phenotype, Rgba, Rng, Species, View,
};

/// The gene indices, in genome order (the order of `.gene(...)` in the
/// manifest). Keep ids in the manifest stable once people have saved genotype
/// files: files refer to genes by id.
mod gene {
    pub const RADIUS: usize = 0;
    pub const SPEED: usize = 1;
    pub const EPICYCLE: usize = 2;
    pub const RATIO: usize = 3;
    pub const HUE: usize = 4;
    pub const SIZE: usize = 5;
}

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
            // The gene table: one declaration per gene, with its kind, range
            // and unit. The tool's sliders show these values, the GA mutates
            // by kind (angles and hues wrap around, bounded genes do not),
            // and `build` reads them back with `genes.value(i)`.
            .gene(GeneInfo::real("radius", "Radius", 0.1, 0.7).doc("Size of the big circle"))
            .gene(
                GeneInfo::real("speed", "Speed", 0.05, 0.6)
                    .unit("turns/s")
                    .doc("How fast the big circle turns"),
            )
            .gene(
                GeneInfo::real("epicycle", "Epicycle", 0.0, 0.3)
                    .doc("Size of the small circle riding on it"),
            )
            .gene(
                GeneInfo::integer("ratio", "Ratio", 2, 7)
                    .doc("How many times faster the small circle turns"),
            )
            .gene(GeneInfo::cyclic("hue", "Hue", 0.0, 360.0).unit("°").doc("Colour of the firefly"))
            .gene(GeneInfo::real("size", "Size", 0.02, 0.08).doc("Size of the firefly itself"))
            .fitness(FitnessInfo::reward(
                "coverage",
                "Coverage",
                1.0,
                "Fraction of the picture the trail has visited (0 to 1)",
            ))
            // Behaviour descriptors: numbers in [0, 1] saying what kind of
            // firefly this was, so exploration keeps one of every kind.
            .descriptor("reach", "Reach", "0: stays at the centre, 1: reaches the edge")
            .descriptor("loopiness", "Loopiness", "0: plain circle, 1: big loops")
            // It tracks a point: the gesture tool can make it follow a stroke.
            .capability(Capabilities::HEAD)
            .duration(6.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, seed: u64) -> Result<FireflyPhenotype, String> {
        // Each gene in its declared units: `value` for numbers, `int`,
        // `choice`, `toggle` and `radians` for the other kinds.
        let radius = genes.value(gene::RADIUS);
        let epicycle = genes.value(gene::EPICYCLE);
        // Everything random comes from the seed, so the same genes and seed
        // always give the same firefly.
        let phase = Rng::new(seed).range(0.0, std::f32::consts::TAU);
        Ok(FireflyPhenotype {
            radius,
            speed: genes.value(gene::SPEED),
            epicycle,
            ratio: genes.int(gene::RATIO) as f32,
            color: Rgba::from_hsv(genes.value(gene::HUE) / 360.0, 0.8, 1.0),
            size: genes.value(gene::SIZE),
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
        // One slot per fitness function in the manifest, in that order.
        // Report the raw value; the tool applies the weights.
        let covered = self.visited.iter().filter(|v| **v).count();
        terms[0] = covered as f32 / (GRID * GRID) as f32;
    }

    fn head(&self) -> Option<phenotype_api::Point3> {
        // The point the gesture tool follows.
        let [x, y] = self.position(self.time);
        Some(phenotype_api::Point3::new(x, y, 0.0))
    }

    fn descriptor(&self, out: &mut [f32]) {
        // One slot per `.descriptor(...)` in the manifest, each in [0, 1].
        // These two follow from the genes; a species whose behaviour emerges
        // (a walker, a swarm) would measure them while stepping.
        out[0] = ((self.radius + self.epicycle) / 1.0).min(1.0);
        out[1] = (self.epicycle / (self.radius + self.epicycle).max(1e-6)).min(1.0);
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
        let (s, w) = (testing::fitness(&small, 1)[0], testing::fitness(&wide, 1)[0]);
        assert!(w > s, "wide {w} should beat small {s}");
    }

    #[test]
    fn genes_read_in_their_declared_units() {
        let f = testing::build::<Firefly>(&[1.0, 0.0, 0.5, 1.0, 0.5, 0.0], 1);
        assert_eq!((f.radius, f.speed, f.ratio, f.size), (0.7, 0.05, 7.0, 0.02));
    }
}
