//! # Stick figure 2D, variable morphology
//!
//! The second articulated species of the thesis (section 4, figure 9, second
//! row): 2D stick figures whose number of limbs, limb lengths, the limbs'
//! points of attachment and their joint angles are genes, as well as their
//! motion. Up to [`MAX_LIMBS`] limbs grow from a root point or from the ends
//! of earlier limbs, so the body is always a tree; the first limb carries the
//! head.
//!
//! Because the number of joints varies, the motion uses appendix B's
//! periodic series generator: three series of five genes give every joint
//! its amplitude, its phase and its frequency ratio (half, equal or twice the
//! base frequency), so a handful of genes sets waves, alternations or
//! synchrony over any number of limbs. 42 genes in all.

#![warn(missing_docs)]

use std::f32::consts::PI;

use articulated::{
    amplitude_gene, declare_figure, declare_series, phase_gene, Dim, Figure, Limb, Plan, Ratio,
    Scan, Series, Sine, Style,
};
use phenotype_api::{export_species, Bounds, GeneInfo, Genes, Manifest, Rgba, Species, View};

/// The picture space; the view follows the figure as it travels.
pub const BOUNDS: Bounds = Bounds::new(-1.6, -0.4, 1.6, 2.8);

/// The most limbs a figure can grow.
pub const MAX_LIMBS: usize = 8;

/// The fewest.
pub const MIN_LIMBS: usize = 2;

/// Limb length range.
pub const LENGTH: (f32, f32) = (0.2, 0.7);

/// The largest joint swing, radians either side of rest (60 degrees).
pub const MAX_AMPLITUDE: f32 = PI / 3.0;

/// Gene indices, in genome order.
pub mod gene {
    use super::MAX_LIMBS;

    /// How many limbs grow.
    pub const LIMBS: usize = 0;
    /// Base frequency of the motor program.
    pub const FREQUENCY: usize = 1;
    /// Limb 0 (the head's limb, always on the root): length, then angle.
    pub const HEAD_LIMB: usize = 2;
    /// Limb `k >= 1`: parent, length, angle at `LIMB + 3 * (k - 1)`.
    pub const LIMB: usize = 4;
    /// Genes per limb after the first.
    pub const PER_LIMB: usize = 3;
    /// The amplitude series' five genes.
    pub const AMPLITUDE: usize = LIMB + PER_LIMB * (MAX_LIMBS - 1);
    /// The phase series' five genes.
    pub const PHASE: usize = AMPLITUDE + 5;
    /// The frequency-ratio series' five genes.
    pub const RATIO: usize = PHASE + 5;
    /// Motion scanning genes: delay, then rate.
    pub const SCAN: usize = RATIO + 5;
    /// Number of genes.
    pub const COUNT: usize = SCAN + 2;
}

/// The stick figure 2D species with variable morphology.
pub struct Figure2dMorph;

/// The body plan the genes describe.
pub fn plan(genes: &Genes<'_>) -> Result<Plan, String> {
    let n = genes
        .int(gene::LIMBS)
        .clamp(MIN_LIMBS as i32, MAX_LIMBS as i32) as usize;
    let mut p = Plan::new(Dim::Planar, genes.value(gene::FREQUENCY));
    let amplitude = Series::radians(genes, gene::AMPLITUDE);
    let phase = Series::radians(genes, gene::PHASE);
    let ratio = Series::from_genes(genes, gene::RATIO);
    for k in 0..n {
        let (parent, length, angle) = if k == 0 {
            (
                None,
                genes.value(gene::HEAD_LIMB),
                genes.radians(gene::HEAD_LIMB + 1),
            )
        } else {
            let g = gene::LIMB + gene::PER_LIMB * (k - 1);
            // 0: the root; j: the end of limb j - 1. Always an earlier limb
            // (the choice has k + 1 entries; clamped in case of a bad table).
            let at = genes.choice(g).min(k);
            (at.checked_sub(1), genes.value(g + 1), genes.radians(g + 2))
        };
        let motion = Sine::new(
            amplitude.value(k + 1),
            Ratio::from_unit(ratio.value(k + 1)),
            phase.value(k + 1),
        );
        p.add_named(
            &format!("limb_{k}"),
            Limb::new(parent, length, 0.0, angle).pitching(motion),
        )?;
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

/// A limb length gene over [`LENGTH`].
fn length_gene(id: &str, label: &str, doc: &str) -> GeneInfo {
    GeneInfo::real(id, label, LENGTH.0, LENGTH.1)
        .unit("m")
        .doc(doc)
}

impl Species for Figure2dMorph {
    type Phenotype = Figure;

    fn manifest() -> Manifest {
        let mut m = Manifest::new(
            "figure2d-morph",
            "Stick figure 2D, variable morphology",
            "1.0.0",
        )
        .explanation(&format!(
            "2D stick figures whose bodies evolve along with their motion. A figure has 2 to \
                 8 limbs: the first grows from a root point and carries the head; each of the \
                 others grows from the root or from the end of an earlier limb (its Attach gene \
                 chooses which), so bodies come out as snakes, stars, tripods, walkers and \
                 stranger things, always without loops. Each limb has a length and a rest angle \
                 relative to the limb it grows from. Every joint swings on a sine function. \
                 Since the number of joints varies, three periodic series (the thesis' appendix \
                 B) hand out the motion: five genes each (size, start, step, low and high) give \
                 every joint in turn its amplitude, its phase, and its frequency (half, equal \
                 or twice the base frequency), so the limbs can move in synchrony, in waves, \
                 alternately or in odd polyrhythms. Genes of limbs beyond the figure's count lie \
                 dormant until a mutation grows more limbs. The view follows the figure: the \
                 ground's tick marks scroll as it travels, and the red flag marks where it \
                 started. {}",
            articulated::fitness::EXPLANATION
        ))
        .gene(
            GeneInfo::integer("limbs", "Limbs", MIN_LIMBS as i32, MAX_LIMBS as i32)
                .doc("How many limbs grow"),
        )
        .gene(articulated::frequency_gene("every joint"))
        .gene(length_gene(
            "limb0-length",
            "Limb 1 length",
            "Length of the head's limb",
        ))
        .gene(
            GeneInfo::angle("limb0-angle", "Limb 1 angle", -180.0, 180.0)
                .doc("Rest direction of the head's limb from the body's x axis"),
        );
        for k in 1..MAX_LIMBS {
            m = m
                .gene(attach_gene(k))
                .gene(length_gene(
                    &format!("limb{k}-length"),
                    &format!("Limb {} length", k + 1),
                    "Length",
                ))
                .gene(
                    GeneInfo::angle(
                        &format!("limb{k}-angle"),
                        &format!("Limb {} angle", k + 1),
                        -180.0,
                        180.0,
                    )
                    .doc("Rest angle from the limb it grows on"),
                );
        }
        m = m
            .genes(declare_series(
                "amplitude",
                "Amplitude",
                "swing amplitude",
                amplitude_gene,
            ))
            .genes(declare_series("phase", "Phase", "phase", phase_gene))
            .genes(declare_series(
                "ratio",
                "Frequency ratio",
                "frequency ratio (the lower third half the base frequency, the middle equal, \
                 the top third twice)",
                |id, label| GeneInfo::real(id, label, 0.0, 1.0),
            ));
        declare_figure(m, articulated::fitness::DEFAULT_WEIGHTS)
            .duration(10.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<Figure, String> {
        // Nothing about this figure is random: the seed is not needed.
        let style = Style::new(Rgba::rgb(30, 130, 90), BOUNDS);
        Figure::new(plan(genes)?, Scan::from_genes(genes, gene::SCAN), style)
    }
}

export_species!(Figure2dMorph);

#[cfg(test)]
mod tests {
    use super::*;
    use articulated::{checks, term};
    use phenotype_api::{testing, Capabilities, GeneKind, Phenotype, Rng};

    fn figure(g: &[f32]) -> Figure {
        testing::build::<Figure2dMorph>(g, 3)
    }

    fn plan_of(g: &[f32]) -> Plan {
        plan(&Genes::new(&Figure2dMorph::manifest().genes, g)).unwrap()
    }

    /// A genome with the scanning genes at delay 0, rate 1.
    fn with_plain_scan(mut g: Vec<f32>) -> Vec<f32> {
        g[gene::SCAN] = 0.0;
        g[gene::SCAN + 1] = 0.5;
        g
    }

    fn random(seed: u64) -> Vec<f32> {
        with_plain_scan(testing::random_genes(&mut Rng::new(seed), gene::COUNT))
    }

    /// A biped-like genome: limbs 2 and 3 hang from the root as legs, the
    /// others fold into the body; legs swing alternately.
    fn walker() -> Vec<f32> {
        let mut g = vec![0.5; gene::COUNT];
        let unit = |v: f32, lo: f32, hi: f32| (v - lo) / (hi - lo);
        g[gene::LIMBS] = 1.5 / 7.0; // 3 limbs
        g[gene::FREQUENCY] = 0.5;
        g[gene::HEAD_LIMB] = unit(0.6, LENGTH.0, LENGTH.1);
        g[gene::HEAD_LIMB + 1] = unit(PI / 2.0, -PI, PI);
        for k in 1..3 {
            let i = gene::LIMB + gene::PER_LIMB * (k - 1);
            g[i] = 0.0; // on the root
            g[i + 1] = unit(0.65, LENGTH.0, LENGTH.1);
            g[i + 2] = unit(-PI / 2.0 + if k == 1 { 0.2 } else { -0.2 }, -PI, PI);
        }
        // Amplitude: every joint 30 degrees (size 1: all at low).
        g[gene::AMPLITUDE..gene::AMPLITUDE + 5].copy_from_slice(&[0.0, 0.0, 0.0, 0.5, 0.5]);
        // Phase: size 2, step 1, from 0 to 360: joints alternate 0 / 180.
        g[gene::PHASE..gene::PHASE + 5].copy_from_slice(&[0.2, 0.0, 0.2, 0.0, 1.0]);
        // Ratio: all equal.
        g[gene::RATIO..gene::RATIO + 5].copy_from_slice(&[0.0, 0.0, 0.0, 0.5, 0.5]);
        with_plain_scan(g)
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Figure2dMorph::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "figure2d-morph");
        assert_eq!(m.genes.len(), gene::COUNT);
        assert!(m.genes.len() <= phenotype_api::MAX_GENES);
        assert_eq!(m.gene_index("amplitude-size"), Some(gene::AMPLITUDE));
        assert_eq!(m.gene_index("phase-size"), Some(gene::PHASE));
        assert_eq!(m.gene_index("ratio-high"), Some(gene::RATIO + 4));
        assert_eq!(m.gene_index("scan-delay"), Some(gene::SCAN));
        assert_eq!(m.gene_index("limb7-angle"), Some(gene::AMPLITUDE - 1));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, ["travel", "head-up", "gesture", "flip", "head-bump"]);
        assert_eq!(m.view.kind, phenotype_api::ViewKind::PLANE);
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Figure2dMorph>(30, 10.0), Ok(()));
    }

    #[test]
    fn genes_are_declared_with_their_kinds_and_ranges() {
        let m = Figure2dMorph::manifest();
        let info = |id: &str| &m.genes[m.gene_index(id).unwrap()];
        assert_eq!(info("limbs").kind, GeneKind::INTEGER);
        assert_eq!((info("limbs").min, info("limbs").max), (2.0, 8.0));
        assert_eq!(info("limb0-angle").kind, GeneKind::ANGLE);
        assert_eq!(info("limb3-attach").kind, GeneKind::CHOICE);
        assert_eq!(info("limb3-attach").choices.len(), 4);
        assert_eq!(info("limb7-length").kind, GeneKind::CONTINUOUS);
        assert_eq!(info("amplitude-size").kind, GeneKind::INTEGER);
        assert_eq!(info("phase-low").kind, GeneKind::ANGLE);
        assert_eq!(info("amplitude-high").max, 60.0);
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        assert!(m.capabilities.contains(Capabilities::HEAD));
        assert!(m.capabilities.contains(Capabilities::SKELETON));
    }

    #[test]
    fn the_skeleton_has_a_joint_per_limb_and_its_pose_follows_the_figure() {
        let f = figure(&walker());
        let names: Vec<String> = f.skeleton().iter().map(|j| j.name.to_string()).collect();
        assert_eq!(
            names,
            [
                "root",
                "limb_0",
                "limb_1",
                "limb_2",
                "limb_0_end",
                "limb_1_end",
                "limb_2_end"
            ]
        );
        assert_eq!(
            checks::skeleton_follows(&mut figure(&walker()), 5.0),
            Ok(())
        );
        assert_eq!(checks::skeletons_follow::<Figure2dMorph>(10, 5.0), Ok(()));
    }

    #[test]
    fn descriptors_are_in_range_and_tell_genomes_apart() {
        assert_eq!(checks::descriptors_vary::<Figure2dMorph>(6, 10.0), Ok(()));
    }

    #[test]
    fn morphology_varies_and_is_always_a_tree() {
        let mut rng = Rng::new(11);
        let mut counts = [0usize; MAX_LIMBS + 1];
        let mut from_limbs = 0;
        for _ in 0..500 {
            let g = testing::random_genes(&mut rng, gene::COUNT);
            let p = plan_of(&g);
            let n = p.limbs().len();
            assert!((MIN_LIMBS..=MAX_LIMBS).contains(&n));
            counts[n] += 1;
            assert_eq!(p.limbs()[0].parent, None);
            assert_eq!(p.head(), 1);
            for (i, l) in p.limbs().iter().enumerate() {
                assert!(l.parent.is_none_or(|q| q < i), "parent after child");
                assert!(l.length >= LENGTH.0 && l.length <= LENGTH.1);
                from_limbs += usize::from(l.parent.is_some());
                assert!([0.5, 1.0, 2.0].contains(&l.pitch_motion.ratio.factor()));
                assert!(l.pitch_motion.amplitude <= MAX_AMPLITUDE + 1e-6);
            }
        }
        assert!(counts[MIN_LIMBS..].iter().all(|&c| c > 20), "{counts:?}");
        assert!(from_limbs > 200, "limbs also grow on limbs");
    }

    #[test]
    fn the_series_give_the_joints_their_motion() {
        let p = plan_of(&walker());
        assert_eq!(p.limbs().len(), 3);
        let phases: Vec<f32> = p.limbs().iter().map(|l| l.pitch_motion.phase).collect();
        // size 2, start 0, step 1: joints 1, 2, 3 count 1, 2, 3 -> 1, 0, 1.
        assert!((phases[0] - PI).abs() < 1e-5 && phases[1].abs() < 1e-5);
        assert!((phases[2] - PI).abs() < 1e-5);
        assert!(p
            .limbs()
            .iter()
            .all(|l| (l.pitch_motion.amplitude - MAX_AMPLITUDE / 2.0).abs() < 1e-5));
    }

    #[test]
    fn a_two_legged_rhythm_travels_and_a_still_one_does_not() {
        let mut w = figure(&walker());
        testing::run(&mut w, 10.0);
        let mut still = walker();
        still[gene::AMPLITUDE + 3] = 0.0;
        still[gene::AMPLITUDE + 4] = 0.0;
        let mut s = figure(&still);
        testing::run(&mut s, 10.0);
        assert!(s.terms()[term::TRAVEL] < 0.01, "{:?}", s.terms());
        assert!(w.terms()[term::TRAVEL] > 0.3, "{:?}", w.terms());
    }

    #[test]
    fn gesture_rewards_a_head_that_follows_the_stroke() {
        assert_eq!(
            checks::gesture_follows(|| figure(&walker()), || figure(&random(4))),
            Ok(())
        );
    }

    #[test]
    fn head_bumps_are_counted() {
        assert_eq!(checks::head_bumps_count(|| figure(&walker())), Ok(()));
        assert_eq!(checks::head_bumps_count(|| figure(&random(10))), Ok(()));
    }

    #[test]
    fn flip_grows_for_a_tumbling_figure() {
        assert_eq!(
            checks::flip_grows_when_tumbling(|| figure(&walker())),
            Ok(())
        );
        assert_eq!(
            checks::flip_grows_when_tumbling(|| figure(&random(9))),
            Ok(())
        );
    }
}
