//! Helpers for a species' own unit tests: build, step and draw a phenotype
//! without a host, and one call that checks the rules the host enforces.
//!
//! ```
//! # use phenotype_api::{Bounds, DrawList, GeneInfo, Genes, Manifest, Phenotype, Rgba, Species, View};
//! # struct Dot;
//! # struct DotPhenotype(f32);
//! # impl Species for Dot {
//! #     type Phenotype = DotPhenotype;
//! #     fn manifest() -> Manifest {
//! #         Manifest::new("dot", "Dot", "1.0.0").gene(GeneInfo::real("r", "Radius", 0.1, 0.9))
//! #     }
//! #     fn build(genes: &Genes<'_>, _seed: u64) -> Result<DotPhenotype, String> {
//! #         Ok(DotPhenotype(genes.value(0)))
//! #     }
//! # }
//! # impl Phenotype for DotPhenotype {
//! #     fn step(&mut self, _dt: f32) {}
//! #     fn draw(&self, out: &mut DrawList) { out.disc([0.0, 0.0], self.0, Rgba::BLACK); }
//! # }
//! use phenotype_api::testing;
//!
//! // Valid manifest; genes at 0, at 1 and 30 random genomes give finite
//! // pictures and fitness over 2 simulated seconds; same genes and seed, same
//! // frames.
//! testing::check_species::<Dot>(30, 2.0).unwrap();
//! let dot = testing::build::<Dot>(&[0.5], 7);
//! assert_eq!(testing::draw(&dot).commands().len(), 1);
//! ```

use crate::{
    validate_skeleton, Capabilities, DrawList, Genes, Phenotype, Point3, Rng, Rotation, Species,
};

/// The time step the checks use, the host's (1/60 s).
pub const DT: f32 = 1.0 / 60.0;

/// Builds a phenotype of `S`, panicking with the species' message if it fails
/// (this is for tests).
pub fn build<S: Species>(genes: &[f32], seed: u64) -> S::Phenotype {
    let manifest = S::manifest();
    match S::build(&Genes::new(&manifest.genes, genes), seed) {
        Ok(p) => p,
        Err(e) => panic!("build failed for genes {genes:?}: {e}"),
    }
}

/// The phenotype's current picture.
pub fn draw<P: Phenotype>(phenotype: &P) -> DrawList {
    let mut out = DrawList::new();
    phenotype.draw(&mut out);
    out
}

/// The phenotype's current fitness terms (`count` of them).
pub fn fitness<P: Phenotype>(phenotype: &P, count: usize) -> Vec<f32> {
    let mut terms = vec![0.0; count];
    phenotype.fitness(&mut terms);
    terms
}

/// The phenotype's current behaviour descriptors (`count` of them).
pub fn descriptor<P: Phenotype>(phenotype: &P, count: usize) -> Vec<f32> {
    let mut out = vec![0.0; count];
    phenotype.descriptor(&mut out);
    out
}

/// How far a set of descriptor vectors spreads on each axis (per
/// descriptor, largest minus smallest value), after checking that every
/// value is in `[0, 1]`: for tests that descriptors tell individuals apart.
pub fn descriptor_spread<D: AsRef<[f32]>>(all: &[D]) -> Result<Vec<f32>, String> {
    let count = all.first().map_or(0, |d| d.as_ref().len());
    let mut lo = vec![1.0f32; count];
    let mut hi = vec![0.0f32; count];
    for d in all {
        let d = d.as_ref();
        if d.len() != count || d.iter().any(|v| !(0.0..=1.0).contains(v)) {
            return Err(format!(
                "descriptors {d:?} are not {count} values in [0, 1]"
            ));
        }
        for (k, v) in d.iter().enumerate() {
            lo[k] = lo[k].min(*v);
            hi[k] = hi[k].max(*v);
        }
    }
    Ok(hi.iter().zip(&lo).map(|(h, l)| h - l).collect())
}

/// Steps the phenotype for `seconds` at the host's time step.
pub fn run<P: Phenotype>(phenotype: &mut P, seconds: f32) {
    for _ in 0..(seconds / DT).round() as usize {
        phenotype.step(DT);
    }
}

/// `n` uniformly random genes.
pub fn random_genes(rng: &mut Rng, n: usize) -> Vec<f32> {
    (0..n).map(|_| rng.unit()).collect()
}

/// Checks what the host will check, and determinism: the manifest validates;
/// for genes all 0, all 1 and `random` random genomes, the phenotype builds,
/// runs `seconds`, and every frame (drawn each simulated second) and every
/// fitness term is finite with in-range draw data, every declared descriptor
/// is in `[0, 1]`, a declared skeleton is valid and its pose finite; a second
/// phenotype from the same genes and seed draws the same frames and reports
/// the same terms.
pub fn check_species<S: Species>(random: usize, seconds: f32) -> Result<(), String> {
    let manifest = S::manifest();
    manifest.validate()?;
    let n = manifest.genes.len();
    let terms = manifest.fitness.len();
    let mut rng = Rng::new(0x5eed);
    let mut genomes = vec![vec![0.0; n], vec![1.0; n]];
    genomes.extend((0..random).map(|_| random_genes(&mut rng, n)));
    let frames = (seconds.max(DT)).ceil() as usize;
    for (k, genes) in genomes.iter().enumerate() {
        let seed = k as u64;
        let film = |p: &mut S::Phenotype| -> Result<Vec<(DrawList, Vec<f32>)>, String> {
            let mut shots = Vec::with_capacity(frames + 1);
            for f in 0..=frames {
                if f > 0 {
                    run(p, seconds / frames as f32);
                }
                let picture = draw(p);
                check_picture(&picture).map_err(|e| format!("genes {genes:?}, frame {f}: {e}"))?;
                let values = fitness(p, terms);
                if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                    return Err(format!(
                        "genes {genes:?}, frame {f}: fitness term {i} is {}",
                        values[i]
                    ));
                }
                if manifest.capabilities.contains(Capabilities::DESCRIPTORS) {
                    let mut d = vec![0.0; manifest.descriptors.len()];
                    p.descriptor(&mut d);
                    if let Some(i) = d.iter().position(|v| !(0.0..=1.0).contains(v)) {
                        return Err(format!(
                            "genes {genes:?}, frame {f}: descriptor `{}` is {} (outside [0, 1])",
                            manifest.descriptors[i].id, d[i]
                        ));
                    }
                }
                if manifest.capabilities.contains(Capabilities::SKELETON) {
                    let joints = p.skeleton();
                    validate_skeleton(&joints)
                        .map_err(|e| format!("genes {genes:?}: skeleton: {e}"))?;
                    let mut root = Point3::default();
                    let mut rotations = vec![Rotation::IDENTITY; joints.len()];
                    p.pose(&mut root, &mut rotations);
                    if !root.is_finite() || rotations.iter().any(|r| !r.is_finite()) {
                        return Err(format!(
                            "genes {genes:?}, frame {f}: the pose is not finite"
                        ));
                    }
                }
                if let Some(h) = p.head() {
                    if !h.is_finite() {
                        return Err(format!(
                            "genes {genes:?}, frame {f}: head {h:?} is not finite"
                        ));
                    }
                }
                shots.push((picture, values));
            }
            Ok(shots)
        };
        let first = film(&mut build::<S>(genes, seed))?;
        let second = film(&mut build::<S>(genes, seed))?;
        if first != second {
            return Err(format!(
                "genes {genes:?} with seed {seed} drew different frames or fitness on two runs"
            ));
        }
    }
    Ok(())
}

/// Every point finite, every range inside the list.
fn check_picture(list: &DrawList) -> Result<(), String> {
    for (i, c) in list.commands().iter().enumerate() {
        let points = list
            .points_of(c)
            .ok_or_else(|| format!("primitive {i} has an out-of-range point range"))?;
        if let Some(p) = points.iter().find(|p| !p.is_finite()) {
            return Err(format!("primitive {i} has point {p:?}"));
        }
        if !c.width.is_finite() || !c.size.is_finite() {
            return Err(format!(
                "primitive {i} has width {} and size {}",
                c.width, c.size
            ));
        }
    }
    Ok(())
}
