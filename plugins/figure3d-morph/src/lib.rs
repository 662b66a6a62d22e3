//! # Stick figure 3D, variable morphology
//!
//! The third articulated species of the thesis (section 4, figure 9, third
//! row): 3D stick figures whose limbs, lengths and joint angles evolve, and
//! whose joints move in two angular coordinates, yaw (veer, about the parent
//! limb's up axis) and pitch (up and down), as the thesis' "I deal with yaw
//! and pitch only". Up to [`MAX_LIMBS`] limbs grow from a root point or from
//! the ends of earlier limbs, so the body is a tree; the first limb carries
//! the head. This is the open-ended, mostly asymmetric design that appendix A
//! calls the Vertebrates' predecessor.
//!
//! Motion comes from appendix B's periodic series generator: four series of
//! five genes give every joint its pitch amplitude, yaw amplitude, pitch
//! phase and yaw phase; pitch runs at the base frequency and yaw at half,
//! equal or twice it (one gene). 48 genes in all.

#![warn(missing_docs)]

use std::f32::consts::PI;

use articulated::{
    amplitude_gene, declare_figure, declare_series, phase_gene, Dim, Figure, Limb, Plan, Ratio,
    Scan, Series, Sine, Style,
};
use phenotype_api::{export_species, Bounds, GeneInfo, Genes, Manifest, Rgba, Species, View};

/// The ground region (x by z) the camera frames at the start, and the size
/// of the ground grid drawn around the figure.
pub const GROUND: Bounds = Bounds::new(-2.0, -2.0, 2.0, 2.0);

/// The most limbs a figure can grow.
pub const MAX_LIMBS: usize = 6;

/// The fewest.
pub const MIN_LIMBS: usize = 2;

/// Limb length range.
pub const LENGTH: (f32, f32) = (0.2, 0.8);

/// The largest joint swing in either angle, radians either side of rest
/// (60 degrees).
pub const MAX_AMPLITUDE: f32 = PI / 3.0;

/// Gene indices, in genome order.
pub mod gene {
    use super::MAX_LIMBS;

    /// How many limbs grow.
    pub const LIMBS: usize = 0;
    /// Base frequency of the motor program (the pitch motions').
    pub const FREQUENCY: usize = 1;
    /// The yaw motions' frequency relative to the pitch motions'.
    pub const YAW_RATIO: usize = 2;
    /// Limb 0 (the head's limb, always on the root): length, yaw, pitch.
    pub const HEAD_LIMB: usize = 3;
    /// Limb `k >= 1`: parent, length, yaw, pitch at `LIMB + 4 * (k - 1)`.
    pub const LIMB: usize = 6;
    /// Genes per limb after the first.
    pub const PER_LIMB: usize = 4;
    /// The pitch amplitude series' five genes.
    pub const PITCH_AMPLITUDE: usize = LIMB + PER_LIMB * (MAX_LIMBS - 1);
    /// The yaw amplitude series' five genes.
    pub const YAW_AMPLITUDE: usize = PITCH_AMPLITUDE + 5;
    /// The pitch phase series' five genes.
    pub const PITCH_PHASE: usize = YAW_AMPLITUDE + 5;
    /// The yaw phase series' five genes.
    pub const YAW_PHASE: usize = PITCH_PHASE + 5;
    /// Motion scanning genes: delay, then rate.
    pub const SCAN: usize = YAW_PHASE + 5;
    /// Number of genes.
    pub const COUNT: usize = SCAN + 2;
}

/// The stick figure 3D species with variable morphology.
pub struct Figure3dMorph;

/// The body plan the genes describe.
pub fn plan(genes: &Genes<'_>) -> Result<Plan, String> {
    let n = genes
        .int(gene::LIMBS)
        .clamp(MIN_LIMBS as i32, MAX_LIMBS as i32) as usize;
    let mut p = Plan::new(Dim::Spatial, genes.value(gene::FREQUENCY));
    let yaw_ratio = Ratio::from_gene(genes, gene::YAW_RATIO);
    let pitch_amp = Series::radians(genes, gene::PITCH_AMPLITUDE);
    let yaw_amp = Series::radians(genes, gene::YAW_AMPLITUDE);
    let pitch_phase = Series::radians(genes, gene::PITCH_PHASE);
    let yaw_phase = Series::radians(genes, gene::YAW_PHASE);
    for k in 0..n {
        let (parent, g) = if k == 0 {
            (None, gene::HEAD_LIMB)
        } else {
            let g = gene::LIMB + gene::PER_LIMB * (k - 1);
            // 0: the root; j: the end of limb j - 1. Always an earlier limb
            // (the choice has k + 1 entries; clamped in case of a bad table).
            (genes.choice(g).min(k).checked_sub(1), g + 1)
        };
        let limb = Limb::new(
            parent,
            genes.value(g),
            genes.radians(g + 1),
            genes.radians(g + 2),
        )
        .pitching(Sine::new(
            pitch_amp.value(k + 1),
            Ratio::One,
            pitch_phase.value(k + 1),
        ))
        .yawing(Sine::new(
            yaw_amp.value(k + 1),
            yaw_ratio,
            yaw_phase.value(k + 1),
        ));
        p.add_named(&format!("limb_{k}"), limb)?;
    }
    p.set_head(p.end_node(0))?;
    Ok(p)
}

/// Limb `k`'s attach gene: the root or the end of one of the `k` limbs
/// before it.
fn attach_gene(k: usize) -> GeneInfo {
    let places: Vec<String> = std::iter::once("root".to_owned())
        .chain((1..=k).map(|j| format!("end of limb {j}")))
        .collect();
    let places: Vec<&str> = places.iter().map(String::as_str).collect();
    GeneInfo::choice(
        &format!("limb{k}-attach"),
        &format!("Limb {} attach", k + 1),
        &places,
    )
    .doc("Where the limb grows: the root point or the end of one of the limbs before it")
}

/// Limb `k`'s length, yaw and pitch genes (`k` 0 is the head's limb).
fn limb_genes(k: usize, whose: &str, yaw_doc: &str, pitch_doc: &str) -> [GeneInfo; 3] {
    let n = k + 1;
    [
        GeneInfo::real(
            &format!("limb{k}-length"),
            &format!("Limb {n} length"),
            LENGTH.0,
            LENGTH.1,
        )
        .unit("m")
        .doc(&format!("Length of {whose}")),
        // A heading: -180 and 180 degrees are the same direction.
        GeneInfo::angle(
            &format!("limb{k}-yaw"),
            &format!("Limb {n} yaw"),
            -180.0,
            180.0,
        )
        .doc(yaw_doc),
        // An elevation from straight down to straight up: the ends are
        // opposite, so a bounded number, not a cyclic angle.
        GeneInfo::real(
            &format!("limb{k}-pitch"),
            &format!("Limb {n} pitch"),
            -90.0,
            90.0,
        )
        .unit("°")
        .doc(pitch_doc),
    ]
}

impl Species for Figure3dMorph {
    type Phenotype = Figure;

    fn manifest() -> Manifest {
        let mut m = Manifest::new(
            "figure3d-morph",
            "Stick figure 3D, variable morphology",
            "1.0.0",
        )
        .explanation(&format!(
            "3D stick figures whose bodies evolve along with their motion. A figure has 2 to \
                 6 limbs: the first grows from a root point and carries the head; each of the \
                 others grows from the root or from the end of an earlier limb (its Attach gene \
                 chooses which), with a length and a rest direction given as yaw (turning left \
                 or right from the limb it grows on) and pitch (up or down). Every joint moves \
                 in both: two sine motions, one in yaw and one in pitch. Since the number of \
                 joints varies, four periodic series (the thesis' appendix B) hand out the \
                 motion: five genes each (size, start, step, low and high) give every joint in \
                 turn its pitch amplitude, yaw amplitude, pitch phase and yaw phase. Pitch \
                 swings at the base frequency and yaw at half, the same or twice it. These are \
                 mostly asymmetric creatures, the open-ended design that came before the \
                 Vertebrates. The ground grid and the shadow show where the figure is and where \
                 its feet touch; the red cross marks where it started. {}",
            articulated::fitness::EXPLANATION
        ))
        .gene(
            GeneInfo::integer("limbs", "Limbs", MIN_LIMBS as i32, MAX_LIMBS as i32)
                .doc("How many limbs grow"),
        )
        .gene(articulated::frequency_gene("the pitch motions"))
        .gene(articulated::ratio_gene(
            "yaw-frequency",
            "Yaw frequency",
            "The yaw motions'",
        ))
        .genes(limb_genes(
            0,
            "the head's limb",
            "Rest heading of the head's limb",
            "Rest elevation of the head's limb: -90 straight down, 90 straight up",
        ));
        for k in 1..MAX_LIMBS {
            m = m.gene(attach_gene(k)).genes(limb_genes(
                k,
                "the limb",
                "Rest turn from the limb it grows on",
                "Rest bend up or down from the limb it grows on",
            ));
        }
        m = m
            .genes(declare_series(
                "pitch-amplitude",
                "Pitch amplitude",
                "pitch swing amplitude",
                amplitude_gene,
            ))
            .genes(declare_series(
                "yaw-amplitude",
                "Yaw amplitude",
                "yaw swing amplitude",
                amplitude_gene,
            ))
            .genes(declare_series(
                "pitch-phase",
                "Pitch phase",
                "pitch phase",
                phase_gene,
            ))
            .genes(declare_series(
                "yaw-phase",
                "Yaw phase",
                "yaw phase",
                phase_gene,
            ));
        declare_figure(m, articulated::fitness::DEFAULT_WEIGHTS)
            .duration(10.0)
            .view(View::space(GROUND))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<Figure, String> {
        // Nothing about this figure is random: the seed is not needed.
        let style = Style::new(Rgba::rgb(170, 80, 40), GROUND);
        Figure::new(plan(genes)?, Scan::from_genes(genes, gene::SCAN), style)
    }
}

export_species!(Figure3dMorph);

#[cfg(test)]
mod tests {
    use super::*;
    use articulated::{checks, term};
    use phenotype_api::{testing, Capabilities, GeneKind, Phenotype, Rng, Space};
    use std::f32::consts::FRAC_PI_2;

    fn figure(g: &[f32]) -> Figure {
        testing::build::<Figure3dMorph>(g, 5)
    }

    fn plan_of(g: &[f32]) -> Plan {
        plan(&Genes::new(&Figure3dMorph::manifest().genes, g)).unwrap()
    }

    fn with_plain_scan(mut g: Vec<f32>) -> Vec<f32> {
        g[gene::SCAN] = 0.0;
        g[gene::SCAN + 1] = 0.5;
        g
    }

    fn random(seed: u64) -> Vec<f32> {
        with_plain_scan(testing::random_genes(&mut Rng::new(seed), gene::COUNT))
    }

    /// A four-legged genome: the head's limb points forward and up, four
    /// legs hang from the root at the four diagonals, swinging in yaw with
    /// alternating phases while they lift in pitch.
    fn quadruped() -> Vec<f32> {
        let mut g = vec![0.5; gene::COUNT];
        let unit = |v: f32, lo: f32, hi: f32| (v - lo) / (hi - lo);
        g[gene::LIMBS] = 3.5 / 5.0; // 5 limbs
        g[gene::FREQUENCY] = 0.5;
        g[gene::YAW_RATIO] = 0.5;
        g[gene::HEAD_LIMB] = unit(0.5, LENGTH.0, LENGTH.1);
        g[gene::HEAD_LIMB + 1] = unit(0.0, -PI, PI);
        g[gene::HEAD_LIMB + 2] = unit(0.6, -FRAC_PI_2, FRAC_PI_2);
        for (k, yaw) in [(1, 0.8f32), (2, -0.8), (3, PI - 0.8), (4, 0.8 - PI)] {
            let i = gene::LIMB + gene::PER_LIMB * (k - 1);
            g[i] = 0.0;
            g[i + 1] = unit(0.7, LENGTH.0, LENGTH.1);
            g[i + 2] = unit(yaw, -PI, PI);
            g[i + 3] = unit(-0.9, -FRAC_PI_2, FRAC_PI_2);
        }
        // Amplitudes: every joint 30 degrees in pitch and yaw.
        for s in [gene::PITCH_AMPLITUDE, gene::YAW_AMPLITUDE] {
            g[s..s + 5].copy_from_slice(&[0.0, 0.0, 0.0, 0.5, 0.5]);
        }
        // Phases: size 2, step 1: joints alternate 0 / 180 degrees; yaw a
        // quarter turn behind pitch.
        g[gene::PITCH_PHASE..gene::PITCH_PHASE + 5].copy_from_slice(&[0.2, 0.0, 0.2, 0.0, 1.0]);
        g[gene::YAW_PHASE..gene::YAW_PHASE + 5].copy_from_slice(&[0.2, 0.0, 0.2, 0.25, 1.0]);
        with_plain_scan(g)
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Figure3dMorph::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "figure3d-morph");
        assert_eq!(m.genes.len(), gene::COUNT);
        assert!(m.genes.len() <= phenotype_api::MAX_GENES);
        assert_eq!(
            m.gene_index("pitch-amplitude-size"),
            Some(gene::PITCH_AMPLITUDE)
        );
        assert_eq!(m.gene_index("yaw-phase-high"), Some(gene::SCAN - 1));
        assert_eq!(m.gene_index("scan-rate"), Some(gene::SCAN + 1));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, ["travel", "head-up", "gesture", "flip", "head-bump"]);
        assert_eq!(m.view.kind, phenotype_api::ViewKind::SPACE);
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Figure3dMorph>(30, 10.0), Ok(()));
    }

    #[test]
    fn genes_are_declared_with_their_kinds_and_ranges() {
        let m = Figure3dMorph::manifest();
        let info = |id: &str| &m.genes[m.gene_index(id).unwrap()];
        assert_eq!(info("limbs").kind, GeneKind::INTEGER);
        assert_eq!(info("yaw-frequency").kind, GeneKind::CHOICE);
        assert_eq!(info("limb0-yaw").kind, GeneKind::ANGLE);
        assert_eq!(info("limb2-pitch").kind, GeneKind::CONTINUOUS);
        assert_eq!(
            (info("limb2-pitch").min, info("limb2-pitch").max),
            (-90.0, 90.0)
        );
        assert_eq!(info("limb5-attach").choices.len(), 6);
        assert_eq!(info("yaw-phase-high").kind, GeneKind::ANGLE);
        assert_eq!(info("pitch-amplitude-start").kind, GeneKind::INTEGER);
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        assert!(m.capabilities.contains(Capabilities::HEAD));
        assert!(m.capabilities.contains(Capabilities::SKELETON));
    }

    #[test]
    fn the_skeleton_has_a_joint_per_limb_and_its_pose_follows_the_figure() {
        let f = figure(&quadruped());
        assert_eq!(f.skeleton().len(), 1 + 5 + 5);
        assert_eq!(
            checks::skeleton_follows(&mut figure(&quadruped()), 5.0),
            Ok(())
        );
        assert_eq!(checks::skeletons_follow::<Figure3dMorph>(10, 5.0), Ok(()));
    }

    #[test]
    fn descriptors_are_in_range_and_tell_genomes_apart() {
        assert_eq!(checks::descriptors_vary::<Figure3dMorph>(6, 10.0), Ok(()));
        // The quadruped's four feet: two front, two hind, both pairs down.
        let mut q = figure(&quadruped());
        testing::run(&mut q, 10.0);
        let (front, hind) = q.behaviour().feet();
        assert_eq!((front.len(), hind.len()), (2, 2));
        let d = q.descriptors();
        assert!(d[0] > 0.3 && d[1] > 0.3, "{d:?}");
    }

    #[test]
    fn morphology_varies_and_every_joint_yaws_and_pitches() {
        let mut rng = Rng::new(12);
        let mut counts = [0usize; MAX_LIMBS + 1];
        for _ in 0..500 {
            let g = testing::random_genes(&mut rng, gene::COUNT);
            let p = plan_of(&g);
            let n = p.limbs().len();
            counts[n] += 1;
            assert_eq!(p.dim(), Dim::Spatial);
            assert_eq!(p.limbs()[0].parent, None);
            for (i, l) in p.limbs().iter().enumerate() {
                assert!(l.parent.is_none_or(|q| q < i));
                assert!(l.pitch_motion.amplitude <= MAX_AMPLITUDE + 1e-6);
                assert!(l.yaw_motion.amplitude <= MAX_AMPLITUDE + 1e-6);
                assert_eq!(l.pitch_motion.ratio, Ratio::One);
            }
        }
        assert!(counts[MIN_LIMBS..].iter().all(|&c| c > 40), "{counts:?}");
        // The quadruped's joints move in both angles.
        let p = plan_of(&quadruped());
        assert!(p
            .limbs()
            .iter()
            .all(|l| l.pitch_motion.amplitude > 0.4 && l.yaw_motion.amplitude > 0.4));
    }

    #[test]
    fn it_draws_in_world_space_with_a_grid_and_a_shadow() {
        let mut f = figure(&quadruped());
        testing::run(&mut f, 2.0);
        let d = testing::draw(&f);
        assert!(d.commands().iter().all(|c| c.space == Space::WORLD));
        let on_ground = |c: &phenotype_api::DrawCommand| {
            d.points_of(c)
                .is_some_and(|p| p.iter().all(|q| q.y.abs() < 0.01))
        };
        let flat = d.commands().iter().filter(|c| on_ground(c)).count();
        // A grid line every half unit across 4 units both ways, a shadow per
        // limb, and the start cross.
        assert!(flat >= 18 + 5 + 2, "{flat}");
        let translucent = d
            .commands()
            .iter()
            .filter(|c| on_ground(c) && c.color.a < 128)
            .count();
        assert!(translucent >= 5, "a shadow of every limb: {translucent}");
        let head = f.head().unwrap();
        assert_eq!(head, articulated::figure::point(f.head_world()));
    }

    #[test]
    fn a_four_legged_rhythm_travels_and_a_still_one_does_not() {
        let mut q = figure(&quadruped());
        testing::run(&mut q, 10.0);
        let mut still = quadruped();
        for s in [gene::PITCH_AMPLITUDE, gene::YAW_AMPLITUDE] {
            still[s + 3] = 0.0;
            still[s + 4] = 0.0;
        }
        let mut s = figure(&still);
        testing::run(&mut s, 10.0);
        assert!(s.terms()[term::TRAVEL] < 0.01, "{:?}", s.terms());
        // Under the physics where friction no longer tips the body, this
        // hand-built rhythm shuffles rather than walks (issue 9 is open).
        assert!(q.terms()[term::TRAVEL] > 0.15, "{:?}", q.terms());
    }

    #[test]
    fn gesture_rewards_a_head_that_follows_the_stroke() {
        assert_eq!(
            checks::gesture_follows(|| figure(&quadruped()), || figure(&random(4))),
            Ok(())
        );
    }

    #[test]
    fn head_bumps_are_counted() {
        assert_eq!(checks::head_bumps_count(|| figure(&quadruped())), Ok(()));
    }

    #[test]
    fn flip_grows_for_a_tumbling_figure() {
        assert_eq!(
            checks::flip_grows_when_tumbling(|| figure(&quadruped())),
            Ok(())
        );
        assert_eq!(
            checks::flip_grows_when_tumbling(|| figure(&random(9))),
            Ok(())
        );
    }
}
