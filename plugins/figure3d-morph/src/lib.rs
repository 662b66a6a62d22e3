//! # Stick figure 3D, variable morphology
//!
//! The third articulated species of the thesis (section 4, figure 9, third
//! row): 3D stick figures whose limbs, lengths and joint angles evolve, and
//! whose joints move in two angular coordinates, yaw (veer, about the parent
//! limb's up axis) and pitch (up and down), as the thesis' "I deal with yaw
//! and pitch only". A torso carries the head; one to [`MAX_LEGS`] legs hang
//! from the hip (the root), spaced evenly around it like the legs of a
//! stool, each a chain of one to [`MAX_SEGMENTS`] limbs, so the body is a
//! tree.
//!
//! The legs share their build (the k-th limb of every leg has the same length
//! and bend). This is the "constrained embryology" that appendix A found the
//! Vertebrates' open-ended predecessor lacked: when every limb had its own
//! length, attachment and direction, legs came out of unequal reach, the
//! figure leaned on its longest limb and dragged itself (a population bred
//! under travel went about half a unit in 10 s); with legs of one build
//! around the hip the feet reach the ground alike and can take turns.
//!
//! Motion comes from appendix B's periodic series generator: four series of
//! five genes give every joint its pitch amplitude, yaw amplitude, pitch
//! phase and yaw phase; pitch runs at the base frequency and yaw at half,
//! equal or twice it (one gene). 35 genes in all.

#![warn(missing_docs)]

use std::f32::consts::{FRAC_PI_2, PI, TAU};

use articulated::{
    amplitude_gene, phase_gene, term, Dim, Figure, FigureSlots, Limb, Plan, Ratio, Scan, ScanGenes,
    Series, SeriesGenes, Sine, Style,
};
use phenotype_api::{
    export_species, Bounds, Declared, Gene, GeneInfo, Genes, Manifest, Rgba, Species, View,
};

/// The ground region (x by z) the camera frames at the start, and the size
/// of the ground grid drawn around the figure.
pub const GROUND: Bounds = Bounds::new(-2.0, -2.0, 2.0, 2.0);

/// The most legs a figure can grow.
pub const MAX_LEGS: usize = 6;

/// The most limbs in a leg.
pub const MAX_SEGMENTS: usize = 3;

/// The most limbs a figure has: the torso and every leg's.
pub const MAX_LIMBS: usize = 1 + MAX_LEGS * MAX_SEGMENTS;

/// The fewest: the torso and one leg of one limb.
pub const MIN_LIMBS: usize = 2;

/// Limb length range.
pub const LENGTH: (f32, f32) = (0.2, 0.8);

/// The largest joint swing in either angle, radians either side of rest
/// (60 degrees).
pub const MAX_AMPLITUDE: f32 = PI / 3.0;

/// The default fitness weights: as the shared defaults, with a turn of the
/// body costing three units of travel, about what a body half a unit across
/// gains by rolling over once, and a raised head rewarded as for bipeds. At
/// the shared flip weight 1 evolution bred rollers and rockers; with flip
/// alone at 3 or 4, some populations rocked past a turn in 10 s and others
/// shuffled on feet that never left the ground (a still body costs no flip);
/// holding the head up favours figures that stand on their legs and step.
/// Raising travel or lowering flip breeds tumblers again.
///
/// The gait terms: foot slip 0.5, drag 2, stepping 1, counted in full from
/// a walker's travel (`articulated::fitness::WALKER_TRAVEL`, 3 units), with feet that grip (`Params::planted`),
/// from version 2.2.0. Gait report, population 100, 30 generations, seeds
/// 1-20, walkers (mean travel 3 or more, flip 1 or less) / runs whose best
/// steps well (slip at most a quarter of its travel, half its feet
/// stepping, drag at most 10%) / runs meeting every target of issue 22:
///
/// | gait terms, physics | walkers | best steps well | every target |
/// | --- | --- | --- | --- |
/// | weighted 0, default physics (version 2.1.0) | 20 | 4 | 4 |
/// | foot slip 0.25, in full from 3 units, default physics | 19 | 3 | 3 |
/// | foot slip 0.25, from 3 units, grip | 17 | 8 | 6 |
/// | **foot slip 0.5, from 3 units, grip** | 18 | 10 | 10 |
/// | foot slip 0.5, always in full, grip | 17 | 7 | 7 |
/// | foot slip 0.75, from 3 units, grip | 8 | 7 | 1 |
/// | foot slip 1, from 3 units, grip | 4 | 8 | 2 |
///
/// Heavier slip penalties teach the populations to stand still.
pub const WEIGHTS: [f32; term::COUNT] = [1.0, 0.5, 1.0, 3.0, 0.05, 0.5, 2.0, 1.0];

/// The figure's genes and the shared terms and descriptors, each declared
/// once, in [`SLOTS`]: the manifest lists them in that order, so a handle
/// is its slot.
pub struct Slots {
    /// How many legs hang from the hip.
    pub legs: Gene<i32>,
    /// How many limbs make a leg.
    pub segments: Gene<i32>,
    /// Base frequency of the motor program (the pitch motions').
    pub frequency: Gene<f32>,
    /// The yaw motions' frequency relative to the pitch motions'.
    pub yaw_ratio: Gene<usize>,
    /// The torso's (the head's limb's) length.
    pub torso_length: Gene<f32>,
    /// The torso's rest lean, degrees.
    pub torso_lean: Gene<f32>,
    /// Where the ring of legs starts, turned about the vertical, degrees.
    pub turn: Gene<f32>,
    /// How far the legs lean out from straight down, degrees.
    pub splay: Gene<f32>,
    /// The length of the first limb of every leg.
    pub first_length: Gene<f32>,
    /// The k-th limb of every leg for k >= 1 (`limbs[k - 1]`).
    pub limbs: [LimbGenes; MAX_SEGMENTS - 1],
    /// The pitch amplitude series' five genes.
    pub pitch_amplitude: SeriesGenes,
    /// The yaw amplitude series' five genes.
    pub yaw_amplitude: SeriesGenes,
    /// The pitch phase series' five genes.
    pub pitch_phase: SeriesGenes,
    /// The yaw phase series' five genes.
    pub yaw_phase: SeriesGenes,
    /// The motion scanning genes.
    pub scan: ScanGenes,
    /// The shared fitness terms and behaviour descriptors.
    pub figure: FigureSlots,
}

/// The two genes of a limb after the first of every leg.
pub struct LimbGenes {
    /// Its length.
    pub length: Gene<f32>,
    /// Its rest bend up or down from the limb above, degrees.
    pub bend: Gene<f32>,
}

/// Number of genes.
pub const GENES: usize = 9 + 2 * (MAX_SEGMENTS - 1) + 4 * Series::GENES + 2;

/// The declarations, in genome (and slot) order: the body (legs, limbs per
/// leg, rhythm, torso, the ring of legs, each limb of a leg), the four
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
    frequency: d.gene(articulated::frequency_gene("the pitch motions")),
    yaw_ratio: d.gene(articulated::ratio_gene(
        "yaw-frequency",
        "Yaw frequency",
        "The yaw motions'",
    )),
    torso_length: d.gene(length_gene(
        "torso-length",
        "Torso length",
        "Length of the torso, the limb that carries the head",
    )),
    torso_lean: d.gene(degrees_gene(
        "torso-lean",
        "Torso lean",
        -30.0,
        30.0,
        "Rest lean of the torso from straight up (positive leans forward, along x)",
    )),
    // A heading: -180 and 180 degrees are the same direction.
    turn: d.gene(
        GeneInfo::angle("legs-turn", "Legs turn", -180.0, 180.0)
            .doc("Heading of the first leg around the hip; the others follow evenly"),
    ),
    splay: d.gene(degrees_gene(
        "splay",
        "Leg splay",
        0.0,
        60.0,
        "How far every leg's first limb leans out from straight down",
    )),
    first_length: d.gene(length_gene(
        "segment0-length",
        "Leg limb 1 length",
        "Length of the first limb of every leg, at the hip",
    )),
    limbs: std::array::from_fn(|i| {
        let (k, n) = (i + 1, i + 2);
        LimbGenes {
            length: d.gene(length_gene(
                &format!("segment{k}-length"),
                &format!("Leg limb {n} length"),
                &format!("Length of limb {n} of every leg, counting from the hip"),
            )),
            bend: d.gene(degrees_gene(
                &format!("segment{k}-bend"),
                &format!("Leg limb {n} bend"),
                -90.0,
                90.0,
                &format!("Rest bend of every leg's limb {n} up or down from the limb above"),
            )),
        }
    }),
    pitch_amplitude: SeriesGenes::declare(
        d,
        "pitch-amplitude",
        "Pitch amplitude",
        "pitch swing amplitude",
        amplitude_gene,
    ),
    yaw_amplitude: SeriesGenes::declare(
        d,
        "yaw-amplitude",
        "Yaw amplitude",
        "yaw swing amplitude",
        amplitude_gene,
    ),
    pitch_phase: SeriesGenes::declare(d, "pitch-phase", "Pitch phase", "pitch phase", phase_gene),
    yaw_phase: SeriesGenes::declare(d, "yaw-phase", "Yaw phase", "yaw phase", phase_gene),
    scan: Scan::declare(d),
    figure: FigureSlots::declare(d, WEIGHTS),
});

/// The stick figure 3D species with variable morphology.
pub struct Figure3dMorph;

/// The body plan the genes describe. Joints count from the torso (1), then
/// leg by leg from the hip down, for the periodic series.
pub fn plan(genes: &Genes<'_>) -> Result<Plan, String> {
    let s = &*SLOTS;
    let legs = genes.get(s.legs).clamp(1, MAX_LEGS as i32) as usize;
    let segments = genes.get(s.segments).clamp(1, MAX_SEGMENTS as i32) as usize;
    let mut p = Plan::new(Dim::Spatial, genes.get(s.frequency));
    let yaw_ratio = Ratio::read(genes, s.yaw_ratio);
    let pitch_amp = Series::read_radians(genes, &s.pitch_amplitude);
    let yaw_amp = Series::read_radians(genes, &s.yaw_amplitude);
    let pitch_phase = Series::read_radians(genes, &s.pitch_phase);
    let yaw_phase = Series::read_radians(genes, &s.yaw_phase);
    let moving = |limb: Limb, joint: usize| {
        limb.pitching(Sine::new(
            pitch_amp.value(joint),
            Ratio::One,
            pitch_phase.value(joint),
        ))
        .yawing(Sine::new(
            yaw_amp.value(joint),
            yaw_ratio,
            yaw_phase.value(joint),
        ))
    };
    p.set_root_name("hip")?;
    let torso = p.add_named(
        "torso",
        moving(
            Limb::new(
                None,
                genes.get(s.torso_length),
                0.0,
                FRAC_PI_2 - genes.get_radians(s.torso_lean),
            ),
            1,
        ),
    )?;
    let turn = genes.get_radians(s.turn);
    let down = -FRAC_PI_2 + genes.get_radians(s.splay);
    let mut joint = 2;
    for leg in 0..legs {
        let mut parent = None;
        for k in 0..segments {
            // The first limb leans out from the hip along its heading around
            // the ring; the others bend from the limb above.
            let (length, yaw, pitch) = if k == 0 {
                let heading = turn + TAU * leg as f32 / legs as f32;
                (genes.get(s.first_length), heading, down)
            } else {
                let g = &s.limbs[k - 1];
                (genes.get(g.length), 0.0, genes.get_radians(g.bend))
            };
            let limb = moving(Limb::new(parent, length, yaw, pitch), joint);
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

/// A bounded angle gene in degrees (its ends are different directions, so
/// it does not wrap).
fn degrees_gene(id: &str, label: &str, min: f32, max: f32, doc: &str) -> GeneInfo {
    GeneInfo::real(id, label, min, max).unit("°").doc(doc)
}

impl Species for Figure3dMorph {
    type Phenotype = Figure;

    fn manifest() -> Manifest {
        Manifest::new(
            "figure3d-morph",
            "Stick figure 3D, variable morphology",
            "2.2.0",
        )
        .explanation(&format!(
            "3D stick figures whose bodies evolve along with their motion. A torso carries \
                 the head; one to six legs hang from the hip, spaced evenly around it like the \
                 legs of a stool, each a chain of one to three limbs: pogo sticks, bipeds, \
                 tripods, four- and six-legged walkers, spiders with bent knees. The legs share \
                 one build (the first limb of every leg has the same length, the second the \
                 same length and bend, and so on), so their feet reach the ground alike; how \
                 far they lean out from straight down, where the ring of legs starts, and the \
                 torso's length and lean are genes too. Every joint moves in two angles: two \
                 sine motions, one in yaw (turning left or right) and one in pitch (up or \
                 down). Since the number of joints varies, four periodic series (the thesis' \
                 appendix B) hand out the motion: five genes each (size, start, step, low and \
                 high) give every joint in turn (the torso's first, then leg by leg from the \
                 hip down) its pitch amplitude, yaw amplitude, pitch phase and yaw phase. Pitch \
                 swings at the base frequency and yaw at half, the same or twice it. The ground \
                 grid and the shadow show where the figure is and where its feet touch; the \
                 red cross marks where it started. {}",
            articulated::fitness::EXPLANATION
        ))
        .declare(&SLOTS)
        .capability(articulated::CAPABILITIES)
        .duration(10.0)
        .view(View::space(GROUND))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<Figure, String> {
        // Nothing about this figure is random: the seed is not needed.
        let style = Style::new(Rgba::rgb(170, 80, 40), GROUND);
        // Stepped at 1/60 s: one physics step per host step, and feet that
        // slide less (`Params::coarse`); from version 2.1.0. Feet that grip
        // (`Params::planted`) from version 2.2.0: see `WEIGHTS`.
        Ok(Figure::with_params(
            plan(genes)?,
            Scan::read(genes, &SLOTS.scan),
            style,
            articulated::Params::planted().coarse(),
        )?
        .gait_judged_from(articulated::fitness::WALKER_TRAVEL)
        .in_slots(SLOTS.figure))
    }
}

export_species!(Figure3dMorph);

#[cfg(test)]
mod tests {
    use super::*;
    use articulated::checks;
    use phenotype_api::{testing, Capabilities, GeneKind, Phenotype, Rng, Space};

    fn figure(g: &[f32]) -> Figure {
        testing::build::<Figure3dMorph>(g, 5)
    }

    fn plan_of(g: &[f32]) -> Plan {
        plan(&Genes::new(&Figure3dMorph::manifest().genes, g)).unwrap()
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

    fn with_plain_scan(mut g: Vec<f32>) -> Vec<f32> {
        g[SLOTS.scan.delay.index()] = 0.0;
        g[SLOTS.scan.rate.index()] = 0.5;
        g
    }

    fn random(seed: u64) -> Vec<f32> {
        with_plain_scan(testing::random_genes(&mut Rng::new(seed), GENES))
    }

    /// A four-legged genome: the torso leans forward, four stilts lean out
    /// 20 degrees at the four diagonals, swinging in yaw and pitch with
    /// diagonal pairs together (a trot); yaw a quarter turn behind pitch.
    fn quadruped() -> Vec<f32> {
        let mut g = vec![0.5; GENES];
        let unit = |v: f32, lo: f32, hi: f32| (v - lo) / (hi - lo);
        g[SLOTS.legs.index()] = 3.5 / 6.0; // 4 legs
        g[SLOTS.segments.index()] = 0.1; // of one limb
        g[SLOTS.frequency.index()] = 0.5;
        g[SLOTS.yaw_ratio.index()] = 0.5;
        g[SLOTS.torso_length.index()] = unit(0.5, LENGTH.0, LENGTH.1);
        g[SLOTS.torso_lean.index()] = unit(20.0, -30.0, 30.0);
        g[SLOTS.turn.index()] = unit(45.0, -180.0, 180.0);
        g[SLOTS.splay.index()] = unit(20.0, 0.0, 60.0);
        g[SLOTS.first_length.index()] = unit(0.7, LENGTH.0, LENGTH.1);
        // Amplitudes: every joint 30 degrees in pitch and yaw.
        for s in [&SLOTS.pitch_amplitude, &SLOTS.yaw_amplitude] {
            set_series(&mut g, s, [0.0, 0.0, 0.0, 0.5, 0.5]);
        }
        // Phases: size 2, step 1: joints alternate 0 / 180 degrees, so legs
        // 1 and 3 (one diagonal) swing against legs 2 and 4.
        set_series(&mut g, &SLOTS.pitch_phase, [0.2, 0.0, 0.2, 0.0, 1.0]);
        set_series(&mut g, &SLOTS.yaw_phase, [0.2, 0.0, 0.2, 0.25, 1.0]);
        with_plain_scan(g)
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Figure3dMorph::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "figure3d-morph");
        assert_eq!(m.genes.len(), GENES);
        assert!(m.genes.len() <= phenotype_api::MAX_GENES);
        assert_eq!(
            m.gene_index("pitch-amplitude-size"),
            Some(SLOTS.pitch_amplitude.size.index())
        );
        assert_eq!(
            m.gene_index("segment2-bend"),
            Some(SLOTS.limbs[MAX_SEGMENTS - 2].bend.index())
        );
        assert_eq!(m.gene_index("splay"), Some(SLOTS.splay.index()));
        assert_eq!(
            m.gene_index("yaw-phase-high"),
            Some(SLOTS.yaw_phase.high.index())
        );
        assert_eq!(m.gene_index("scan-rate"), Some(SLOTS.scan.rate.index()));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, articulated::fitness::IDS[..term::COUNT]);
        let weights: Vec<f32> = m.fitness.iter().map(|f| f.default_weight).collect();
        assert_eq!(weights, WEIGHTS);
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
        assert_eq!(info("legs").kind, GeneKind::INTEGER);
        assert_eq!((info("legs").min, info("legs").max), (1.0, 6.0));
        assert_eq!((info("segments").min, info("segments").max), (1.0, 3.0));
        assert_eq!(info("yaw-frequency").kind, GeneKind::CHOICE);
        assert_eq!(info("legs-turn").kind, GeneKind::ANGLE);
        assert_eq!(info("splay").kind, GeneKind::CONTINUOUS);
        assert_eq!((info("splay").min, info("splay").max), (0.0, 60.0));
        assert_eq!(
            (info("segment1-bend").min, info("segment1-bend").max),
            (-90.0, 90.0)
        );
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
            let g = testing::random_genes(&mut rng, GENES);
            let p = plan_of(&g);
            let n = p.limbs().len();
            assert!((MIN_LIMBS..=MAX_LIMBS).contains(&n));
            counts[n] += 1;
            assert_eq!(p.dim(), Dim::Spatial);
            assert_eq!(p.limbs()[0].parent, None);
            assert_eq!(p.head(), 1);
            // Legs: chains from the hip, all of one build, evenly around it.
            let roots: Vec<usize> = (1..n).filter(|&i| p.limbs()[i].parent.is_none()).collect();
            let segments = (n - 1) / roots.len();
            assert_eq!(roots.len() * segments, n - 1);
            let build = |r: usize| -> Vec<(f32, f32)> {
                (r..r + segments)
                    .map(|i| (p.limbs()[i].length, p.limbs()[i].pitch))
                    .collect()
            };
            assert!(roots.iter().all(|&r| build(r) == build(roots[0])));
            if let [a, b, ..] = roots[..] {
                let step = p.limbs()[b].yaw - p.limbs()[a].yaw;
                assert!((step - TAU / roots.len() as f32).abs() < 1e-4);
            }
            for (i, l) in p.limbs().iter().enumerate() {
                assert!(l.parent.is_none_or(|q| q < i));
                assert!(l.length >= LENGTH.0 && l.length <= LENGTH.1);
                assert!(l.pitch_motion.amplitude <= MAX_AMPLITUDE + 1e-6);
                assert!(l.yaw_motion.amplitude <= MAX_AMPLITUDE + 1e-6);
                assert_eq!(l.pitch_motion.ratio, Ratio::One);
            }
        }
        // Every leg count and build comes up: 1 + legs x limbs.
        for n in [2, 3, 4, 5, 7, 9, 10, 13, 16, 19] {
            assert!(counts[n] > 5, "{n} limbs: {counts:?}");
        }
        // The quadruped's joints move in both angles.
        let p = plan_of(&quadruped());
        assert_eq!(p.limbs().len(), 5);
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
        // limb (torso and four legs), and the start cross.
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
        for s in [&SLOTS.pitch_amplitude, &SLOTS.yaw_amplitude] {
            still[s.low.index()] = 0.0;
            still[s.high.index()] = 0.0;
        }
        let mut s = figure(&still);
        testing::run(&mut s, 10.0);
        assert!(s.terms()[term::TRAVEL] < 0.01, "{:?}", s.terms());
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
