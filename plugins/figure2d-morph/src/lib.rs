//! # Stick figure 2D, variable morphology
//!
//! The second articulated species of the thesis (section 4, figure 9, second
//! row): 2D stick figures whose number of limbs, limb lengths and joint
//! angles are genes, as well as their motion. A torso carries the head; one
//! to [`MAX_LEGS`] legs hang from the hip (the root), each a chain of one to
//! [`MAX_SEGMENTS`] limbs, so the body is always a tree.
//!
//! The legs share their build: the k-th limb of every leg has the same
//! length and bend, and the legs fan out evenly at the hip. This is the
//! thesis' "constrained embryology" (appendix A): the open-ended predecessor
//! of the Vertebrates, where every limb had its own length, attachment and
//! angle, gave mostly legs of unequal reach, so a figure leaned on its
//! longest limb and could only drag itself (a population bred under travel
//! did about one unit in 10 s); with legs of one build the feet can take
//! turns on the ground.
//!
//! Because the number of joints varies, the motion uses appendix B's
//! periodic series generator: three series of five genes give every joint
//! its amplitude, its phase and its frequency ratio (half, equal or twice the
//! base frequency), so a handful of genes sets waves, alternations or
//! synchrony over any number of limbs. 29 genes in all.

#![warn(missing_docs)]

use articulated::{
    amplitude_gene, phase_gene, term, Dim, Figure, FigureSlots, Limb, Plan, Ratio, Scan, ScanGenes,
    Series, SeriesGenes, Sine, Style,
};
use phenotype_api::{
    export_species, Bounds, Declared, Gene, GeneInfo, Genes, Manifest, Rgba, Species, View,
};
use std::f32::consts::FRAC_PI_2;

/// The picture space; the view follows the figure as it travels.
pub const BOUNDS: Bounds = Bounds::new(-1.6, -0.4, 1.6, 2.8);

/// The most legs a figure can grow.
pub const MAX_LEGS: usize = 6;

/// The most limbs in a leg.
pub const MAX_SEGMENTS: usize = 3;

/// The most limbs a figure has: the torso and every leg's.
pub const MAX_LIMBS: usize = 1 + MAX_LEGS * MAX_SEGMENTS;

/// The fewest: the torso and one leg of one limb.
pub const MIN_LIMBS: usize = 2;

/// Limb length range, torso and leg limbs alike.
pub const LENGTH: (f32, f32) = (0.2, 0.7);

/// The largest joint swing, radians either side of rest (60 degrees).
pub const MAX_AMPLITUDE: f32 = std::f32::consts::PI / 3.0;

/// The base frequency's range, Hz. Since version 2.4.0 0.8 to 1.5 Hz: the
/// shared range's slow half (0.3 to 1.5 Hz before) left populations that
/// had not found a stride by generation 30 (gait report, held-out seeds
/// 21-100 and 101-200: 59 of 80 and 65 of 100 meet every target, against
/// 50 and 59; mean travel missed on 13 and 24 against 24 and 33, the
/// best's slip on 2 and 11 against 7 and 5; 0.6 to 1.5 Hz 54 of 80, 1.0 to
/// 1.5 54, 0.8 to 1.8 52).
pub const FREQUENCY: (f32, f32) = (0.8, 1.5);

/// The default fitness weights: as the shared defaults, with a turn of the
/// body costing five units of travel. Many legs make fast runners that rock
/// as they go: at the shared weight 1 evolution bred rockers turning more
/// than a turn in 10 s, and at 3 or 4 some populations still did (5: 16 of
/// seeds 1-16 under a turn with at least 3 units of travel). Raising travel
/// or lowering flip breeds tumblers again. The gait terms weigh as stick
/// figure 2D's (foot slip 1, drag 2, stepping 1), with its feet that grip
/// (`Params::planted`): gait report, generation 30, 11 of seeds 1-20 meet
/// every target of issue 22, against 8 with the default physics and the
/// gait terms at 0 (whose best slid up to 0.49 of its travel); at the
/// window's population of 12, 2 of seeds 1-10 walk either way.
///
/// From version 2.2.0 the gait terms count in full from a walker's travel
/// (`articulated::fitness::WALKER_TRAVEL`, `Figure::gait_judged_from`), as
/// the Vertebrates': a figure that barely moves is not punished for its
/// feet, so a population that cannot walk yet is not taught to stand
/// still. Gait report, seeds 1-20: 16 meet every target of issue 22,
/// against 11 with the terms always in full.
pub const WEIGHTS: [f32; term::COUNT] = [1.0, 0.0, 1.0, 5.0, 0.05, 1.0, 2.0, 1.0];

/// The figure's genes and the shared terms and descriptors, each declared
/// once, in [`SLOTS`]: the manifest lists them in that order, so a handle
/// is its slot.
pub struct Slots {
    /// How many legs hang from the hip.
    pub legs: Gene<i32>,
    /// How many limbs make a leg.
    pub segments: Gene<i32>,
    /// Base frequency of the motor program.
    pub frequency: Gene<f32>,
    /// The torso's (the head's limb's) length.
    pub torso_length: Gene<f32>,
    /// The torso's rest lean, degrees.
    pub torso_lean: Gene<f32>,
    /// The k-th limb of every leg.
    pub limbs: [LimbGenes; MAX_SEGMENTS],
    /// How far the legs fan out at the hip, degrees.
    pub splay: Gene<f32>,
    /// The amplitude series' five genes.
    pub amplitude: SeriesGenes,
    /// The phase series' five genes.
    pub phase: SeriesGenes,
    /// The frequency-ratio series' five genes.
    pub ratio: SeriesGenes,
    /// The motion scanning genes.
    pub scan: ScanGenes,
    /// The shared fitness terms and behaviour descriptors.
    pub figure: FigureSlots,
}

/// The two genes of the k-th limb of every leg.
pub struct LimbGenes {
    /// Its length.
    pub length: Gene<f32>,
    /// Its rest angle (the first limb's from straight down, the others'
    /// bend from the limb above), degrees.
    pub angle: Gene<f32>,
}

/// Number of genes.
pub const GENES: usize = 5 + 2 * MAX_SEGMENTS + 1 + 3 * Series::GENES + 2;

/// The declarations, in genome (and slot) order: the body (legs, limbs per
/// leg, base frequency, torso, each limb of a leg, splay), the three
/// motion series, the two scanning genes, then the shared terms and
/// descriptors.
pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    legs: d.gene(
        GeneInfo::integer("legs", "Legs", 1, MAX_LEGS as i32)
            .doc("How many legs hang from the hip"),
    ),
    segments: d.gene(
        GeneInfo::integer("segments", "Leg limbs", 1, MAX_SEGMENTS as i32)
            .doc("How many limbs make each leg: 1 a stilt, 2 a thigh and a shin, 3 a foot too"),
    ),
    frequency: d.gene(articulated::frequency_gene_over("every joint", FREQUENCY)),
    torso_length: d.gene(length_gene(
        "torso-length",
        "Torso length",
        "Length of the torso, the limb that carries the head",
    )),
    torso_lean: d.gene(degrees_gene(
        "torso-lean",
        "Torso lean",
        30.0,
        "Rest lean of the torso from straight up (positive leans forward)",
    )),
    limbs: std::array::from_fn(|k| {
        let n = k + 1;
        LimbGenes {
            length: d.gene(length_gene(
                &format!("segment{k}-length"),
                &format!("Leg limb {n} length"),
                &format!("Length of limb {n} of every leg, counting from the hip"),
            )),
            angle: d.gene(if k == 0 {
                degrees_gene(
                    "segment0-angle",
                    "Leg limb 1 angle",
                    45.0,
                    "Rest angle of every leg's first limb from straight down (positive forward), \
                     before the leg's own angle",
                )
            } else {
                degrees_gene(
                    &format!("segment{k}-angle"),
                    &format!("Leg limb {n} bend"),
                    90.0,
                    &format!("Rest bend of every leg's limb {n} from the limb above it"),
                )
            }),
        }
    }),
    splay: d.gene(
        GeneInfo::real("splay", "Leg splay", 0.0, 45.0)
            .unit("°")
            .doc(
            "How far the legs fan out at the hip: the back leg turns this far back and the front \
             leg this far forward, the others evenly between",
        ),
    ),
    amplitude: SeriesGenes::declare(
        d,
        "amplitude",
        "Amplitude",
        "swing amplitude",
        amplitude_gene,
    ),
    phase: SeriesGenes::declare(d, "phase", "Phase", "phase", phase_gene),
    ratio: SeriesGenes::declare(
        d,
        "ratio",
        "Frequency ratio",
        "frequency ratio (the lower third half the base frequency, the middle equal, the top \
         third twice)",
        |id, label| GeneInfo::real(id, label, 0.0, 1.0),
    ),
    scan: Scan::declare(d),
    figure: FigureSlots::declare(d, WEIGHTS),
});

/// The stick figure 2D species with variable morphology.
pub struct Figure2dMorph;

/// The body plan the genes describe. Joints count from the torso (1), then
/// leg by leg from the hip down, for the periodic series.
pub fn plan(genes: &Genes<'_>) -> Result<Plan, String> {
    let s = &*SLOTS;
    let legs = genes.get(s.legs).clamp(1, MAX_LEGS as i32) as usize;
    let segments = genes.get(s.segments).clamp(1, MAX_SEGMENTS as i32) as usize;
    let mut p = Plan::new(Dim::Planar, genes.get(s.frequency));
    let amplitude = Series::read_radians(genes, &s.amplitude);
    let phase = Series::read_radians(genes, &s.phase);
    let ratio = Series::read(genes, &s.ratio);
    let motion = |joint: usize| {
        Sine::new(
            amplitude.value(joint),
            Ratio::from_unit(ratio.value(joint)),
            phase.value(joint),
        )
    };
    p.set_root_name("hip")?;
    let torso = p.add_named(
        "torso",
        Limb::new(
            None,
            genes.get(s.torso_length),
            0.0,
            FRAC_PI_2 + genes.get_radians(s.torso_lean),
        )
        .pitching(motion(1)),
    )?;
    let splay = genes.get_radians(s.splay);
    let mut joint = 2;
    for leg in 0..legs {
        // The legs fan out evenly, back to front, from -splay to +splay.
        let fan = if legs > 1 {
            splay * (2.0 * leg as f32 / (legs - 1) as f32 - 1.0)
        } else {
            0.0
        };
        let mut parent = None;
        for k in 0..segments {
            let g = &s.limbs[k];
            // The first limb hangs from straight down, turned by its place
            // in the fan; the others bend from the limb above.
            let angle = if k == 0 {
                -FRAC_PI_2 + genes.get_radians(g.angle) + fan
            } else {
                genes.get_radians(g.angle)
            };
            let limb = Limb::new(parent, genes.get(g.length), 0.0, angle).pitching(motion(joint));
            parent = Some(p.add_named(&format!("leg{leg}_{k}"), limb)?);
            joint += 1;
        }
    }
    p.set_head(p.end_node(torso))?;
    Ok(p)
}

/// A limb length gene over [`LENGTH`].
fn length_gene(id: &str, label: &str, doc: &str) -> GeneInfo {
    GeneInfo::real(id, label, LENGTH.0, LENGTH.1)
        .unit("m")
        .doc(doc)
}

/// A bounded angle gene in degrees (the ends are far apart, not the same
/// direction, so it does not wrap).
fn degrees_gene(id: &str, label: &str, range: f32, doc: &str) -> GeneInfo {
    GeneInfo::real(id, label, -range, range).unit("°").doc(doc)
}

impl Species for Figure2dMorph {
    type Phenotype = Figure;

    fn manifest() -> Manifest {
        // 2.3.0: the gesture is judged on the ground, not in the view that
        // follows the figure (`Figure::head_for_gesture`). 2.4.0: the base
        // frequency spans 0.8 to 1.5 Hz ([`FREQUENCY`]; it was 0.3 to 1.5).
        Manifest::new(
            "figure2d-morph",
            "Stick figure 2D, variable morphology",
            "2.4.0",
        )
        .explanation(&format!(
            "2D stick figures whose bodies evolve along with their motion. A torso carries \
                 the head; one to six legs hang from the hip, each a chain of one to three \
                 limbs, so bodies come out as one-legged hoppers, bipeds with or without knees, \
                 many-legged walkers with splayed or bunched feet, and stranger things. The \
                 legs share one build (the first limb of every leg has the same length and \
                 angle, the second the same, and so on) and fan out evenly at the hip, so the \
                 feet reach the ground alike and can take turns; the torso has a \
                 length and a lean. Every joint swings on a sine function. Since the number of \
                 joints varies, three periodic series (the thesis' appendix B) hand out the \
                 motion: five genes each (size, start, step, low and high) give every joint in \
                 turn (the torso's first, then leg by leg from the hip down) its amplitude, its \
                 phase, and its frequency (half, equal or twice the base frequency), so the \
                 limbs can move in synchrony, in waves, alternately or in odd polyrhythms. The \
                 view follows the figure: the ground's tick marks scroll as it travels, and the \
                 red flag marks where it started. {}",
            articulated::fitness::EXPLANATION
        ))
        .declare(&SLOTS)
        .capability(articulated::CAPABILITIES)
        .duration(10.0)
        .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<Figure, String> {
        // Nothing about this figure is random: the seed is not needed.
        let style = Style::new(Rgba::rgb(30, 130, 90), BOUNDS);
        Ok(Figure::with_params(
            plan(genes)?,
            Scan::read(genes, &SLOTS.scan),
            style,
            articulated::Params::planted(),
        )?
        .gait_judged_from(articulated::fitness::WALKER_TRAVEL)
        .in_slots(SLOTS.figure))
    }
}

export_species!(Figure2dMorph);

#[cfg(test)]
mod tests {
    use super::*;
    use articulated::checks;
    use phenotype_api::{testing, Capabilities, GeneKind, Phenotype, Rng};
    use std::f32::consts::PI;

    fn figure(g: &[f32]) -> Figure {
        testing::build::<Figure2dMorph>(g, 3)
    }

    fn plan_of(g: &[f32]) -> Plan {
        plan(&Genes::new(&Figure2dMorph::manifest().genes, g)).unwrap()
    }

    /// A genome with the scanning genes at delay 0, rate 1.
    fn with_plain_scan(mut g: Vec<f32>) -> Vec<f32> {
        g[SLOTS.scan.delay.index()] = 0.0;
        g[SLOTS.scan.rate.index()] = 0.5;
        g
    }

    fn random(seed: u64) -> Vec<f32> {
        with_plain_scan(testing::random_genes(&mut Rng::new(seed), GENES))
    }

    /// Sets a series' five genes: size, start, step, low, high.
    fn set_series(g: &mut [f32], series: &SeriesGenes, values: [f32; 5]) {
        let genes = [series.size, series.start, series.step];
        for (gene, v) in genes.iter().zip(&values[..3]) {
            g[gene.index()] = *v;
        }
        g[series.low.index()] = values[3];
        g[series.high.index()] = values[4];
    }

    /// A biped: a torso up, two legs of a thigh and a shin splayed 15
    /// degrees either way; the legs in antiphase, each knee a quarter turn
    /// ahead of its hip.
    fn walker() -> Vec<f32> {
        let mut g = vec![0.5; GENES];
        let unit = |v: f32, lo: f32, hi: f32| (v - lo) / (hi - lo);
        g[SLOTS.legs.index()] = 0.25; // 2 legs
        g[SLOTS.segments.index()] = 0.5; // 2 limbs each
        g[SLOTS.frequency.index()] = 0.5;
        g[SLOTS.torso_length.index()] = unit(0.6, LENGTH.0, LENGTH.1);
        g[SLOTS.limbs[0].length.index()] = unit(0.45, LENGTH.0, LENGTH.1);
        g[SLOTS.limbs[1].length.index()] = unit(0.45, LENGTH.0, LENGTH.1);
        g[SLOTS.splay.index()] = unit(15.0, 0.0, 45.0);
        // Amplitude: every joint 30 degrees (size 1: all at low).
        set_series(&mut g, &SLOTS.amplitude, [0.0, 0.0, 0.0, 0.5, 0.5]);
        // Phase: size 4, step 1, from 0 to 360: quarter turns from joint to
        // joint.
        set_series(&mut g, &SLOTS.phase, [0.4, 0.0, 0.2, 0.0, 1.0]);
        // Ratio: all equal.
        set_series(&mut g, &SLOTS.ratio, [0.0, 0.0, 0.0, 0.5, 0.5]);
        with_plain_scan(g)
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Figure2dMorph::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "figure2d-morph");
        assert_eq!(m.genes.len(), GENES);
        assert!(m.genes.len() <= phenotype_api::MAX_GENES);
        assert_eq!(
            m.gene_index("amplitude-size"),
            Some(SLOTS.amplitude.size.index())
        );
        assert_eq!(m.gene_index("phase-size"), Some(SLOTS.phase.size.index()));
        assert_eq!(m.gene_index("ratio-high"), Some(SLOTS.ratio.high.index()));
        assert_eq!(m.gene_index("scan-delay"), Some(SLOTS.scan.delay.index()));
        assert_eq!(m.gene_index("splay"), Some(SLOTS.splay.index()));
        assert_eq!(
            m.gene_index("segment2-angle"),
            Some(SLOTS.limbs[2].angle.index())
        );
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, articulated::fitness::IDS[..term::COUNT]);
        let weights: Vec<f32> = m.fitness.iter().map(|f| f.default_weight).collect();
        assert_eq!(weights, WEIGHTS);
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
        assert_eq!(info("legs").kind, GeneKind::INTEGER);
        assert_eq!((info("legs").min, info("legs").max), (1.0, 6.0));
        assert_eq!((info("segments").min, info("segments").max), (1.0, 3.0));
        assert_eq!(info("torso-lean").kind, GeneKind::CONTINUOUS);
        assert_eq!(info("segment0-angle").max, 45.0);
        assert_eq!(info("segment1-angle").max, 90.0);
        assert_eq!((info("splay").min, info("splay").max), (0.0, 45.0));
        assert_eq!(info("segment2-length").kind, GeneKind::CONTINUOUS);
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
                "hip",
                "torso",
                "leg0_0",
                "leg0_1",
                "leg1_0",
                "leg1_1",
                "torso_end",
                "leg0_1_end",
                "leg1_1_end"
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
    fn morphology_varies_and_every_leg_has_the_same_build() {
        let mut rng = Rng::new(11);
        let mut counts = [0usize; MAX_LIMBS + 1];
        for _ in 0..500 {
            let g = testing::random_genes(&mut rng, GENES);
            let p = plan_of(&g);
            let n = p.limbs().len();
            assert!((MIN_LIMBS..=MAX_LIMBS).contains(&n));
            counts[n] += 1;
            assert_eq!(p.limbs()[0].parent, None);
            assert_eq!(p.head(), 1);
            // Legs: chains from the hip, all as long as each other.
            let roots: Vec<usize> = (1..n).filter(|&i| p.limbs()[i].parent.is_none()).collect();
            let segments = (n - 1) / roots.len();
            assert_eq!(roots.len() * segments, n - 1);
            let reach = |r: usize| -> f32 { (r..r + segments).map(|i| p.limbs()[i].length).sum() };
            assert!(roots
                .iter()
                .all(|&r| (reach(r) - reach(roots[0])).abs() < 1e-6));
            for (i, l) in p.limbs().iter().enumerate() {
                assert!(l.parent.is_none_or(|q| q < i), "parent after child");
                assert!(l.length >= LENGTH.0 && l.length <= LENGTH.1);
                assert!([0.5, 1.0, 2.0].contains(&l.pitch_motion.ratio.factor()));
                assert!(l.pitch_motion.amplitude <= MAX_AMPLITUDE + 1e-6);
            }
        }
        // Every leg count and build comes up: 1 + legs x limbs.
        for n in [2, 3, 4, 5, 7, 9, 10, 13, 16, 19] {
            assert!(counts[n] > 10, "{n} limbs: {counts:?}");
        }
    }

    #[test]
    fn the_series_give_the_joints_their_motion() {
        let p = plan_of(&walker());
        assert_eq!(p.limbs().len(), 5);
        let phases: Vec<f32> = p.limbs().iter().map(|l| l.pitch_motion.phase).collect();
        // size 4, start 0, step 1: joints 1 to 5 count 1 to 5 -> 1, 2, 3, 0,
        // 1 quarter turns: torso, hip and knee of one leg, then the other.
        for (ph, quarters) in phases.iter().zip([1.0, 2.0, 3.0, 0.0, 1.0]) {
            assert!((ph - quarters * PI / 2.0).abs() < 1e-5, "{phases:?}");
        }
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
        still[SLOTS.amplitude.low.index()] = 0.0;
        still[SLOTS.amplitude.high.index()] = 0.0;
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
