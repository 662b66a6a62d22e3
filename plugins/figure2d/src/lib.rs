//! # Stick figure 2D
//!
//! The simplest articulated figure of the thesis (section 4, "Motor
//! Control", figure 11): five limbs with a fixed topology, a torso with the
//! head on top and two legs of two segments each, joined at four joints (two
//! hips, two knees). Each joint angle swings on its own sine function whose
//! amplitude, frequency and phase are genes; the frequencies are the
//! figure's base frequency, half or twice it, so every motion repeats.
//!
//! The figure lives in the x/y plane under the shared qualitative physics of
//! the `articulated` library (appendix C) and is scored by its five fitness
//! functions. Fifteen genes: the base frequency, three per joint, and the two
//! motion scanning genes.

#![warn(missing_docs)]

use std::f32::consts::{FRAC_PI_2, PI};

use articulated::{
    term, Dim, Figure, FigureSlots, Limb, Params, Plan, Ratio, Scan, ScanGenes, Sine, Style, Way,
};
use phenotype_api::{export_species, Bounds, Declared, Gene, Genes, Manifest, Rgba, Species, View};

/// The picture space: the figure stands at x = 0 on the ground line y = 0;
/// the view follows it as it travels.
pub const BOUNDS: Bounds = Bounds::new(-1.5, -0.4, 1.5, 2.6);

/// Torso length (the head sits on its top end).
pub const TORSO: f32 = 0.55;
/// Thigh length.
pub const THIGH: f32 = 0.45;
/// Shin length.
pub const SHIN: f32 = 0.45;

/// Each thigh's rest angle away from straight down, radians: the legs stand
/// a little apart.
pub const HIP_SPREAD: f32 = 0.2;

/// The largest hip swing, radians either side of rest (60 degrees).
pub const MAX_AMPLITUDE: f32 = PI / 3.0;

/// The largest knee bend, degrees from straight (a knee bends one way:
/// [`KNEE`]): 40, less than the hips' 60. Wider knee swings mostly fold the legs under the figure;
/// with them the population's mean travel at generation 30 reached 3 units
/// on fewer runs (seeds 1-10: 5 of 10, against 9 of 10 at 40 degrees, with
/// the physics of the time).
pub const MAX_KNEE_DEGREES: f32 = 40.0;

/// The base frequency's range, Hz. Brisker than the shared default (0.3 to
/// 1.5 Hz), whose slow half bred shufflers; slower than the 0.8 to 2.5 Hz
/// of the knees that bent both ways: evolution drives the rhythm to the top
/// of the range, and the fastest bounders rock (with the gait terms
/// weighed and `Params::planted`, seeds 1-20: 10 meet every target of
/// issue 22 at 0.6 to 1.3 Hz, 4 at 0.6 to 1.6 Hz, where mean flip ended
/// 1.02 to 1.10 turns on 12). Since version 1.4.0, 0.6 to 1.2 Hz: most
/// runs that missed were fast walkers rocking just over a turn of flip,
/// and a slower top keeps them under it (gait report, held-out seeds
/// 21-100 and 101-200: 65 of 80 and 83 of 100 meet every target, against
/// 61 and 72 at 0.6 to 1.3 Hz: flip missed on 3 and 3 against 14 and
/// 21, a slow population or a sliding best on a few more). Raising the
/// bottom too (0.8 to 1.2 Hz: 70 and 84) halved the runs that learnt a
/// bobbing gesture (14 of seeds 1-30 against 24; 22 here).
pub const FREQUENCY: (f32, f32) = (0.6, 1.2);

/// The default fitness weights: travel, head-up 0.5, gesture, flip 3.5,
/// head bumps 0.05, and the gait terms: foot slip 1 (a unit of sliding
/// costs what a unit of travel earns, so skating earns nothing), drag 2,
/// stepping 1. Flip is bistable against the fast gaits' rocking: at 3 more
/// populations ended just over a turn, at 3.75 and more, more runs settled
/// on slow gaits that slid. Gait report, seeds 1-20, generation 30: 10 meet
/// every target of issue 22 (the best's slip 0.05 to 0.21 of its travel on
/// those); of the others, five are fast (mean travel 8.6 to 14) and miss by
/// a mean flip of 1.01 to 1.10, four are slow (mean travel 1.6 to 2.2) and
/// one's best slid 0.26 of its travel.
pub const WEIGHTS: [f32; term::COUNT] = [1.0, 0.5, 1.0, 3.5, 0.05, 1.0, 2.0, 1.0];

/// The figure's genes and the shared terms and descriptors, each declared
/// once, in [`SLOTS`]: the manifest lists them in that order, so a handle
/// is its slot.
pub struct Slots {
    /// Base frequency of the motor program.
    pub frequency: Gene<f32>,
    /// Each joint's sine, joints in [`JOINTS`] order.
    pub joints: [JointGenes; 4],
    /// The motion scanning genes.
    pub scan: ScanGenes,
    /// The shared fitness terms and behaviour descriptors.
    pub figure: FigureSlots,
}

/// The three genes of one joint's sine.
pub struct JointGenes {
    /// How far it swings, degrees.
    pub amplitude: Gene<f32>,
    /// Its rhythm against the base frequency.
    pub ratio: Gene<usize>,
    /// Where in its swing it starts, degrees.
    pub phase: Gene<f32>,
}

/// Number of genes: the base frequency, three per joint, the two scanning
/// genes.
pub const GENES: usize = 15;

/// The declarations, in genome (and slot) order: the base frequency, each
/// joint's amplitude, rhythm and phase, the two scanning genes, then the
/// shared terms and descriptors.
pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    frequency: d.gene(articulated::frequency_gene_over("every joint", FREQUENCY)),
    joints: JOINTS.map(|(id, label)| {
        let knee = id.ends_with("knee");
        let widest = if knee {
            MAX_KNEE_DEGREES
        } else {
            articulated::motor::MAX_AMPLITUDE_DEGREES
        };
        JointGenes {
            amplitude: d.gene(
                articulated::amplitude_gene_to(
                    &format!("{id}-amplitude"),
                    &format!("{label} amplitude"),
                    widest,
                )
                .doc(if knee {
                    "How far the knee bends back from straight"
                } else {
                    "How far the joint swings either side of rest"
                }),
            ),
            ratio: d.gene(articulated::ratio_gene(
                &format!("{id}-frequency"),
                &format!("{label} frequency"),
                "The joint's",
            )),
            phase: d.gene(
                articulated::phase_gene(&format!("{id}-phase"), &format!("{label} phase"))
                    .doc("Where in its swing the joint starts"),
            ),
        }
    }),
    scan: Scan::declare(d),
    figure: FigureSlots::declare(d, WEIGHTS),
});

/// The four joints, in gene order: id stem and label stem.
pub const JOINTS: [(&str, &str); 4] = [
    ("left-hip", "Left hip"),
    ("left-knee", "Left knee"),
    ("right-hip", "Right hip"),
    ("right-knee", "Right knee"),
];

/// The skeleton's joint names: the root (the pelvis), then the limbs in
/// plan order (torso, then each leg's thigh and shin, left first).
pub const JOINT_NAMES: [&str; 6] = ["pelvis", "torso", "thigh_l", "shin_l", "thigh_r", "shin_r"];

/// Which way the knees bend: the shin folds back under the thigh, and the
/// other half of its sine holds the leg straight. A knee that bent both
/// ways shortened the leg twice a swing, once while it carried the figure,
/// and the evolved walkers dragged a foot instead (seeds 1-10, feet that
/// grip, the gait terms weighed, 0.8 to 2.5 Hz: the best's slip 0.16 to
/// 0.42 of its travel and the mean travel 1.2 to 2.7 with knees both ways,
/// 0.05 to 0.32 and 2.2 to 15 one way).
pub const KNEE: Way = Way::Negative;

/// The stick figure 2D species.
pub struct Figure2d;

/// Joint `j`'s sine from its three genes.
fn joint_sine(genes: &Genes<'_>, j: usize) -> Sine {
    let joint = &SLOTS.joints[j];
    Sine::new(
        genes.get_radians(joint.amplitude),
        Ratio::read(genes, joint.ratio),
        genes.get_radians(joint.phase),
    )
}

/// The body plan the genes describe: pelvis at the root, torso up, two
/// two-segment legs down, head at the torso's top.
pub fn plan(genes: &Genes<'_>) -> Result<Plan, String> {
    let mut p = Plan::new(Dim::Planar, genes.get(SLOTS.frequency));
    let names = JOINT_NAMES;
    p.set_root_name(names[0])?;
    let torso = p.add_named(names[1], Limb::new(None, TORSO, 0.0, FRAC_PI_2))?;
    for (side, spread) in [(0, HIP_SPREAD), (1, -HIP_SPREAD)] {
        // Positive x is forward: the left thigh rests a little forward.
        let thigh = p.add_named(
            names[2 + 2 * side],
            Limb::new(None, THIGH, 0.0, -FRAC_PI_2 + spread).pitching(joint_sine(genes, 2 * side)),
        )?;
        p.add_named(
            names[3 + 2 * side],
            Limb::new(Some(thigh), SHIN, 0.0, 0.0)
                .pitching(joint_sine(genes, 2 * side + 1).one_way(KNEE)),
        )?;
    }
    p.set_head(p.end_node(torso))?;
    Ok(p)
}

impl Species for Figure2d {
    type Phenotype = Figure;

    fn manifest() -> Manifest {
        // 1.3.0: the gesture is judged on the ground, not in the view that
        // follows the figure (`Figure::head_for_gesture`). 1.4.0: the base
        // frequency spans 0.6 to 1.2 Hz (it was 0.6 to 1.3), so a stored
        // frequency gene plays another rhythm.
        Manifest::new("figure2d", "Stick figure 2D", "1.4.0")
            .explanation(&format!(
                "The simplest of the articulated figures: a stick figure of five limbs, a torso \
                 with the head on top and two legs of two segments each, seen from the side. Its \
                 shape never changes; only its rhythm does. Each of its four joints (the hips and \
                 the knees) swings on a sine function whose amplitude, frequency and phase are \
                 genes: the hips back and forth, the knees only one way, bending the shin back \
                 for half the wave and holding the leg straight for the other half, as knees \
                 do. Frequency sets the base rhythm; each joint runs at that \
                 rhythm, half of it or twice it, so every dance step repeats. Gravity, momentum \
                 and friction do the rest: a leg that sweeps back while its foot is on the \
                 ground pushes the figure forward, a quick kick makes it hop, a bad rhythm makes \
                 it fall on its face. The ground's tick marks scroll as it travels; the red flag \
                 marks where it started. {}",
                articulated::fitness::EXPLANATION
            ))
            .declare(&SLOTS)
            .capability(articulated::CAPABILITIES)
            .duration(10.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<Figure, String> {
        // Nothing about this figure is random: the seed is not needed.
        let style = Style::new(Rgba::rgb(40, 90, 170), BOUNDS);
        Ok(Figure::with_params(
            plan(genes)?,
            Scan::read(genes, &SLOTS.scan),
            style,
            // Stepped at 1/60 s from version 1.2.0 (`Params::coarse`).
            Params::planted().coarse(),
        )?
        .in_slots(SLOTS.figure))
    }
}

export_species!(Figure2d);

#[cfg(test)]
mod tests {
    use super::*;
    use articulated::{checks, term, SUBSTEP};
    use phenotype_api::{
        testing, Capabilities, DrawList, GeneKind, Gesture, GestureAlgorithm, GesturePoint,
        Phenotype, Rng,
    };

    /// Genes for given sines (amplitude as a fraction of the maximum,
    /// ratio gene, phase gene), frequency gene, scan delay 0 and rate 1.
    fn genes(freq: f32, joints: [(f32, f32, f32); 4]) -> Vec<f32> {
        let mut g = vec![freq];
        for (a, r, p) in joints {
            g.extend([a, r, p]);
        }
        g.extend([0.0, 0.5]);
        from_old(&g)
    }

    /// A genome first written for the old gene ranges (base frequency 0.3
    /// to 1.5 Hz, knees swinging up to 60 degrees), read as the same
    /// rhythm in today's ranges (a knee swing beyond today's largest is cut
    /// to it).
    fn from_old(old: &[f32]) -> Vec<f32> {
        let mut g = old.to_vec();
        let frequency = SLOTS.frequency.index();
        let hz = 0.3 + 1.2 * old[frequency];
        g[frequency] = ((hz - FREQUENCY.0) / (FREQUENCY.1 - FREQUENCY.0)).clamp(0.0, 1.0);
        for knee in [1, 3] {
            let at = SLOTS.joints[knee].amplitude.index();
            g[at] = (old[at] * 60.0 / MAX_KNEE_DEGREES).min(1.0);
        }
        g
    }

    fn figure(g: &[f32]) -> Figure {
        testing::build::<Figure2d>(g, 1)
    }

    fn plan_of(g: &[f32]) -> Plan {
        plan(&Genes::new(&Figure2d::manifest().genes, g)).unwrap()
    }

    /// A hand-built walking rhythm: hips in antiphase, knees leading them.
    fn walker() -> Vec<f32> {
        genes(
            0.5,
            [
                (0.5, 0.5, 0.0),
                (0.6, 0.5, 0.25),
                (0.5, 0.5, 0.5),
                (0.6, 0.5, 0.75),
            ],
        )
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Figure2d::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "figure2d");
        assert_eq!(m.genes.len(), GENES);
        assert_eq!(m.gene_index("scan-delay"), Some(SLOTS.scan.delay.index()));
        assert_eq!(m.gene_index("scan-rate"), Some(SLOTS.scan.rate.index()));
        assert_eq!(m.gene_index("right-knee-phase"), Some(12));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, articulated::fitness::IDS[..term::COUNT]);
        assert_eq!(m.fitness[term::TRAVEL].default_weight, 1.0);
        assert_eq!(m.view.kind, phenotype_api::ViewKind::PLANE);
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Figure2d>(30, 10.0), Ok(()));
    }

    #[test]
    fn genes_are_declared_with_their_kinds_and_ranges() {
        let m = Figure2d::manifest();
        let kind = |id: &str| m.genes[m.gene_index(id).unwrap()].kind;
        assert_eq!(kind("frequency"), GeneKind::CONTINUOUS);
        assert_eq!(kind("left-hip-amplitude"), GeneKind::CONTINUOUS);
        assert_eq!(kind("left-hip-frequency"), GeneKind::CHOICE);
        assert_eq!(kind("right-knee-phase"), GeneKind::ANGLE);
        let amplitude = &m.genes[m.gene_index("left-knee-amplitude").unwrap()];
        assert_eq!((amplitude.min, amplitude.max), (0.0, MAX_KNEE_DEGREES));
        let hip = &m.genes[m.gene_index("right-hip-amplitude").unwrap()];
        assert_eq!((hip.min, hip.max), (0.0, 60.0));
        let frequency = &m.genes[m.gene_index("frequency").unwrap()];
        assert_eq!((frequency.min, frequency.max), FREQUENCY);
        let weights: Vec<f32> = m.fitness.iter().map(|f| f.default_weight).collect();
        assert_eq!(weights, WEIGHTS);
        assert!(m.capabilities.contains(Capabilities::HEAD));
        assert!(m.capabilities.contains(Capabilities::SKELETON));
        // The walker's joints read as they did before the gene table.
        let p = plan_of(&walker());
        let hip = p.limbs()[1].pitch_motion;
        assert_eq!(hip.amplitude, 0.5 * MAX_AMPLITUDE);
        assert_eq!(hip.ratio, Ratio::One);
        assert_eq!(
            p.limbs()[2].pitch_motion.phase,
            0.25 * std::f32::consts::TAU
        );
    }

    #[test]
    fn the_skeleton_is_the_stick_figure_and_its_pose_follows_it() {
        let f = figure(&walker());
        let names: Vec<String> = f.skeleton().iter().map(|j| j.name.to_string()).collect();
        assert_eq!(
            names,
            [
                "pelvis",
                "torso",
                "thigh_l",
                "shin_l",
                "thigh_r",
                "shin_r",
                "torso_end",
                "shin_l_end",
                "shin_r_end"
            ]
        );
        assert_eq!(
            checks::skeleton_follows(&mut figure(&bounder()), 5.0),
            Ok(())
        );
        assert_eq!(checks::skeletons_follow::<Figure2d>(6, 5.0), Ok(()));
    }

    #[test]
    fn descriptors_are_in_range_and_tell_genomes_apart() {
        assert_eq!(checks::descriptors_vary::<Figure2d>(6, 10.0), Ok(()));
        // The bounder, upright, touches down with both feet, one foot more
        // (measured by the gait: duty 0.28 and 0.19).
        let mut w = figure(&bounder());
        testing::run(&mut w, 10.0);
        let d = w.descriptors();
        assert!(d[0].max(d[1]) > 0.15 && d[0].min(d[1]) > 0.02, "{d:?}");
        assert!(d[2] > 0.9, "{d:?}");
        assert_eq!(w.behaviour().feet(), (&[3][..], &[5][..]));
    }

    #[test]
    fn five_limbs_four_moving_joints() {
        let p = plan_of(&walker());
        assert_eq!(p.limbs().len(), 5);
        let moving = p
            .limbs()
            .iter()
            .filter(|l| l.pitch_motion.amplitude > 0.0)
            .count();
        assert_eq!(moving, 4);
        // The head is the torso's top: the highest point at rest.
        let f = figure(&walker());
        let head = f.head_world();
        assert!(f.body().nodes().iter().all(|n| n.y <= head.y + 1e-6));
        // Joint frequencies: only F/2, F and 2F.
        let mut rng = Rng::new(5);
        for _ in 0..200 {
            let g = testing::random_genes(&mut rng, GENES);
            let p = plan_of(&g);
            for l in p.limbs() {
                assert!([0.5, 1.0, 2.0].contains(&l.pitch_motion.ratio.factor()));
            }
        }
    }

    /// Seed 7's best after 30 generations of 100 at the default weights
    /// (version 1.2.0, genes rounded to three places; its 1.176 Hz is
    /// 0.960 of 1.4.0's range): hips almost still, knees kicking, it bounds
    /// along upright on both feet.
    fn bounder() -> Vec<f32> {
        vec![
            0.960, 0.010, 0.064, 0.802, 0.048, 0.798, 0.658, 0.090, 0.757, 0.142, 0.955, 0.856,
            0.194, 0.692, 0.846,
        ]
    }

    #[test]
    fn an_evolved_bounder_hops_on_planted_feet_and_a_still_figure_does_not_move() {
        let mut w = figure(&bounder());
        let (mut airborne, mut hops, mut was_up) = (0.0, 0, false);
        for _ in 0..1200 {
            w.advance(SUBSTEP);
            let low = w
                .body()
                .nodes()
                .iter()
                .map(|n| n.y)
                .fold(f32::INFINITY, f32::min);
            let up = low > 0.02;
            if up {
                airborne += SUBSTEP;
            }
            hops += usize::from(up && !was_up);
            was_up = up;
        }
        // (Measured: 5.2 s in the air, 23 hops, travel 19.1, flip 1.14.)
        let t = w.terms();
        assert!(
            airborne > 4.0 && hops >= 20,
            "{airborne} s in the air, {hops} hops"
        );
        assert!(t[term::TRAVEL] > 15.0, "{t:?}");
        assert!(t[term::FLIP] < 2.0, "{t:?}");
        assert!(t[term::HEAD_UP] > 0.9 && t[term::HEAD_BUMP] == 0.0, "{t:?}");
        // It steps: both feet (nodes 3 and 5) lift off again and again and
        // hold while down; nothing but the feet touches the ground.
        let g = w.gait();
        assert_eq!(g.feet().iter().map(|f| f.node).collect::<Vec<_>>(), [3, 5]);
        for (k, foot) in g.feet().iter().enumerate() {
            assert!(
                foot.lift_offs() >= 8 && g.duty(k) > 0.05 && g.stepping(k),
                "foot {k}: {foot:?}, duty {}",
                g.duty(k)
            );
        }
        // (Measured: the median foot slides 1.6 units in all, 0.08 of the
        // travel.)
        assert!(t[term::FOOT_SLIP] < 0.2 * t[term::TRAVEL], "{t:?}");
        assert_eq!(t[term::STEPPING], 1.0, "{t:?}");
        assert!(t[term::DRAG] < 0.01, "{t:?}");
        // Its footprints are on the ground, under the ground line, and
        // short: each stance slides a few hundredths of a unit as the foot
        // lands at speed (drawn as a short red streak past 0.03), never a
        // skater's long trail.
        let mut out = DrawList::new();
        w.draw(&mut out);
        let ground = |rgb: Rgba| {
            out.commands()
                .iter()
                .filter(|c| (c.color.r, c.color.g, c.color.b) == (rgb.r, rgb.g, rgb.b))
                .filter(|c| {
                    out.points_of(c)
                        .is_some_and(|p| p.iter().all(|p| p.y < 0.0))
                })
                .count()
        };
        let (skids, planted) = (
            ground(articulated::draw::SKID),
            ground(articulated::draw::PRINT),
        );
        assert!(skids + planted >= 5, "{skids} {planted}");
        let mut slides: Vec<f32> = g.prints().map(|p| p.from.distance(p.to)).collect();
        slides.sort_by(f32::total_cmp);
        // (Measured: 36 stances, median 0.09, longest 0.20; 7 drawn.)
        let (median, longest) = (slides[slides.len() / 2], slides[slides.len() - 1]);
        assert!(median < 0.15 && longest < 0.5, "stances slid {slides:?}");
        assert_eq!(
            g.prints()
                .map(|p| p.foot)
                .collect::<std::collections::BTreeSet<_>>()
                .len(),
            2
        );

        let mut still = figure(&genes(0.5, [(0.0, 0.5, 0.0); 4]));
        testing::run(&mut still, 10.0);
        assert!(still.terms()[term::TRAVEL] < 1e-3);
        assert!(w.tracker().time() > 9.9 && (w.time() - 10.0).abs() < 2.0 * f64::from(SUBSTEP));
    }

    #[test]
    fn the_view_follows_and_the_ground_scrolls() {
        let mut w = figure(&walker());
        let ticks = |f: &Figure| {
            let d = testing::draw(f);
            d.commands()
                .iter()
                .filter_map(|c| d.points_of(c))
                .filter(|p| p.len() == 2 && p[0].y == 0.0 && p[1].y < 0.0)
                .map(|p| p[0].x)
                .collect::<Vec<f32>>()
        };
        let before = ticks(&w);
        testing::run(&mut w, 10.0);
        let after = ticks(&w);
        assert!(!before.is_empty() && !after.is_empty());
        assert_ne!(before, after, "the tick marks moved");
        // The figure stays in the picture however far it went.
        let out = testing::draw(&w);
        let h = w.head().unwrap();
        assert!(BOUNDS.contains(h.x, h.y.min(BOUNDS.max_y)), "{h:?}");
        for p in out.points() {
            assert!(
                p.x >= BOUNDS.min_x - 0.2 && p.x <= BOUNDS.max_x + 0.2,
                "{p:?}"
            );
        }
    }

    #[test]
    fn a_gesture_is_judged_on_the_ground_not_in_the_view_that_follows_a_walker() {
        const STEPS: usize = 240;
        // The bounder, two seconds on, then its head's next four seconds:
        // on the ground (world x less where the view is when the gesture
        // is set), and in the view, which follows it.
        // Scanning genes neutral: read at once, at the pace drawn.
        let mut genes = bounder();
        genes[GENES - 2..].copy_from_slice(&[0.0, 0.5]);
        let started = || {
            let mut f = figure(&genes);
            f.advance(2.0);
            f
        };
        let mut f = started();
        let (camera, h) = (f.camera(), f.substep_seconds());
        let (mut ground, mut view) = (Vec::new(), Vec::new());
        for k in 0..=STEPS {
            if k > 0 {
                f.advance(h);
            }
            let t = k as f32 * h;
            let (w, v) = (f.head_world(), f.head_view());
            ground.push(GesturePoint {
                x: w.x - camera,
                y: w.y,
                t,
            });
            view.push(GesturePoint { x: v.x, y: v.y, t });
        }
        let panned = f.camera() - camera;
        assert!(panned.abs() > 2.0, "the view moved {panned}");
        for algorithm in [GestureAlgorithm::SHAPE, GestureAlgorithm::ABSOLUTE_DISTANCE] {
            let score = |points: &[GesturePoint]| {
                let mut twin = started();
                twin.set_gesture(&Gesture::on_plane(points.iter().copied(), algorithm));
                for _ in 0..STEPS {
                    twin.advance(h);
                }
                twin.terms()[term::GESTURE]
            };
            // A head that follows the stroke across the ground matches it;
            // the path the view showed is not where the head went.
            let (on_ground, in_view) = (score(&ground), score(&view));
            assert!(on_ground > 0.95, "{algorithm:?}: {on_ground}");
            assert!(in_view < 0.5, "{algorithm:?}: {in_view}");
        }
    }

    #[test]
    fn gesture_rewards_a_head_that_follows_the_stroke() {
        let other = genes(
            1.2,
            [
                (0.9, 0.9, 0.1),
                (0.2, 0.1, 0.7),
                (0.8, 0.1, 0.3),
                (0.0, 0.5, 0.0),
            ],
        );
        assert_eq!(
            checks::gesture_follows(|| figure(&walker()), || figure(&other)),
            Ok(())
        );
    }

    #[test]
    fn head_bumps_are_counted() {
        assert_eq!(checks::head_bumps_count(|| figure(&walker())), Ok(()));
    }

    #[test]
    fn flip_grows_for_a_tumbling_figure() {
        assert_eq!(
            checks::flip_grows_when_tumbling(|| figure(&walker())),
            Ok(())
        );
    }

    #[test]
    fn extreme_genomes_stay_finite_and_above_ground() {
        // Extreme genomes for a long time: finite, on or above the ground.
        for g in [vec![0.0; GENES], vec![1.0; GENES]] {
            let mut f = figure(&g);
            testing::run(&mut f, 30.0);
            assert!(f.terms().iter().all(|t| t.is_finite()));
            assert!(f
                .body()
                .nodes()
                .iter()
                .all(|n| n.is_finite() && n.y > -1e-4));
        }
    }
}
