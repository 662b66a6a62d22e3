//! # Vertebrates
//!
//! The most complex articulated species of the thesis (section 4, figures 9
//! and 10; appendices A and B): 3D stick animals built on a segmented,
//! bilaterally symmetric scheme, a "constrained embryology" in which a few
//! genes control powerful features.
//!
//! Morphology (appendix A). A backbone of one to four segments runs back from
//! the head; opposing pairs of limbs (one to three pairs) branch from it, one
//! pair at the rear end of each body segment; every limb has one to four
//! segments; all segments have the same length. Ten genes set, in the
//! appendix's order: the number of body segments, the pitch of the joints
//! between body segments, the number of limb pairs, the pitch and the yaw
//! (veer) at the branch point of each pair, how that pitch and that veer
//! change from one pair to the next, the number of segments in a limb, and
//! the pitch and veer of the joints between limb segments. A right limb is
//! its left twin mirrored. The quirk is kept: when there are fewer body
//! segments than limb pairs, the extra pairs grow out of the left limb of an
//! earlier pair (at the end of its first segment), which breaks the symmetry
//! and sometimes helps a gait.
//!
//! Motion (appendix B). The joints are numbered along the whole figure (the
//! backbone's joints, then each pair's, segment by segment, left then right)
//! and appendix B's periodic series generator, run six times with five genes
//! each, gives every joint its pitch amplitude, veer amplitude, pitch phase,
//! veer phase, and the on/off switches of its pitch and veer motions. A base
//! frequency gene and a veer frequency ratio complete the motor program. With
//! the two motion scanning genes: 44 genes.
//!
//! A right limb moves as its left twin does, mirrored and in antiphase (half
//! a cycle of each motion later), as the two sides of a walking or trotting
//! animal do; the series values at the right joints' numbers go unused. This
//! is version 2: before, each right joint took its own series values, and
//! the two sides' motions were unrelated. Most random animals then pushed
//! harder with one side than the other and evolution bred crabs: the best
//! of every run of seeds 1-20 went sideways or backwards (not one within
//! 45 degrees of its head). In antiphase, every half cycle is the previous
//! one mirrored, so the sideways pushes of a whole cycle cancel and an
//! animal travels along its backbone: the best of 15 of seeds 1-20 go head
//! first (see [`WEIGHTS`] for the gait report).

#![warn(missing_docs)]

use std::f32::consts::{FRAC_PI_2, PI};

use articulated::{
    phase_gene, Dim, Figure, FigureSlots, Limb, Plan, Ratio, Scan, ScanGenes, Series, SeriesGenes,
    Sine, Style,
};
use phenotype_api::{
    export_species, Bounds, Declared, Gene, GeneInfo, Genes, Manifest, Rgba, Species, View,
};

/// The ground region (x by z) the camera frames at the start, and the size
/// of the ground grid drawn around the figure: 4 units across (it was 5),
/// so the small animals evolution breeds (a body segment and a pair of
/// legs, under a unit long) show larger, while most random ones, up to four
/// segments of body and of limb, still fit their window (scroll to zoom).
/// It is also the frame the `stay-in-frame` fitness plugin holds a
/// vertebrate to: 2 units from the start.
pub const GROUND: Bounds = Bounds::new(-2.0, -2.0, 2.0, 2.0);

/// Every segment's length, body and limb alike (appendix A: "All segment
/// lengths are set to be equal").
pub const SEGMENT: f32 = 0.3;

/// The default fitness weights: travel, head-up 0, gesture, flip 4, head
/// bumps 0.05, and the gait terms: foot slip 0.25, drag 2, stepping 1 (and
/// [`HEADING_WEIGHT`] 1). With flip at 1 (the shared baseline) the winners
/// of most runs were fast rollers and cartwheels; at 4 they stay upright,
/// at 5 the populations mostly stood still.
///
/// The gait terms, measured with the gait report (population 100, 30
/// generations, seeds 1-20): walkers (the population's mean travel 3 or
/// more, flip 1 or less) / runs whose best steps well (slip at most a
/// quarter of its travel, half its feet stepping, drag at most 10%, 70%
/// of its travel head first) / both:
///
/// | motor program, weights | walkers | best steps well | both |
/// | --- | --- | --- | --- |
/// | version 1, gait terms 0 | 10 | 0 | 0 |
/// | version 1, these weights | 6 | 3 | 0 |
/// | version 2, gait terms 0 | 7 | 3 | 1 |
/// | version 2, these weights | 8 | 6 | 2 |
/// | version 2, foot slip 0.5, drag 4 | 5 | 9 | 2 |
/// | version 2, these weights, counted in full from 3 units of travel ([`GAIT_TRAVEL`]) | 10 | 4 | 0 |
/// | the same, feet that grip (`Params::planted`): version 2.0.0 | 7 | 7 | 4 |
///
/// With the grip (friction 2, the limbs pushing up to 10 units a second,
/// rotation damped more) the best's feet slide less (at most a quarter of
/// its travel on 8 seeds, against 5) and more runs meet every target, for
/// fewer walkers: most populations travel 2 to 3.2 units.
///
/// Heavier penalties breed better gaits in fewer walkers: a population
/// that cannot yet step finds standing still, or lying on its belly with
/// its feet in the air, safer than sliding.
pub const WEIGHTS: [f32; articulated::term::COUNT] = [1.0, 0.0, 1.0, 4.0, 0.05, 0.25, 2.0, 1.0];

/// The travel (units in 10 s) from which the gait terms count in full
/// ([`Figure::gait_judged_from`]): a walker's. Measured over seeds 1-20
/// (the gait report, see [`WEIGHTS`]) and seeds 1-10 of its gestures (the
/// bob, the sweep and the loop, each learnt or not):
///
/// | gait terms | walkers | best steps well | gestures learnt |
/// | --- | --- | --- | --- |
/// | version 1, weighted 0 | 10 | 0 | 17 of 30 |
/// | version 2, weighted 0 | 7 | 3 | 19 |
/// | version 2, weighted, in full | 8 | 6 | 13 |
/// | version 2, weighted, in full from 1 unit | 11 | 6 | 14 |
/// | version 2, weighted, in full from 2 units | 9 | 5 | 14 |
/// | version 2, weighted, in full from 3 units | 10 | 4 | 18 |
/// | the same, feet that grip: version 2.0.0 | 7 | 7 | 21 |
///
/// In full, the foot slip an animal makes bobbing its head in place costs
/// it the gesture: with the bob drawn, seeds 1-3 ended at a mean gesture
/// term of 0.46, 0.77 and 0.48 (from 0.41), and 0.72, 0.85 and 0.80 from
/// 3 units.
pub const GAIT_TRAVEL: f32 = articulated::fitness::WALKER_TRAVEL;

/// The heading's default weight: 1 (see [`WEIGHTS`]). At 2 the populations
/// travelled less (walkers on 7 of seeds 1-20, against 8) and stepped worse
/// (3 runs whose best steps well, against 6), measured with the gait terms
/// in full and without the grip.
pub const HEADING_WEIGHT: f32 = 1.0;

/// The base frequency's range, Hz: brisker than the shared 0.3 to 1.5 (as
/// stick figure 2D's). Legs of one 0.3-unit segment stride short, so the
/// slow half of the shared range only shuffled; small animals step fast.
pub const FREQUENCY: (f32, f32) = (0.8, 2.5);

/// The range of the branch pitch, degrees: from straight down to 30
/// degrees below the horizontal, so limb pairs are legs (the pair-to-pair
/// change and the limb joints still bend them anywhere). Up to 45 degrees
/// above, as before, most random animals lay on sideways limbs and rolled.
pub const BRANCH_PITCH: (f32, f32) = (-90.0, -30.0);

/// The widest joint swing, degrees either side of rest: 40, less than the
/// shared 60. At 60 random animals flailed over several turns in
/// 10 s, and populations took most of their 30 generations to stop; with 40,
/// 7 of seeds 1-10 breed walkers, 4 with 30 and 2 with 60 (flip weight 4).
pub const SWING_DEGREES: f32 = 40.0;

/// The largest swing of a joint angle, radians either side of rest
/// ([`SWING_DEGREES`]).
pub const MAX_AMPLITUDE: f32 = SWING_DEGREES * PI / 180.0;

/// Body segments: 1 to 4.
pub const MAX_BODY_SEGMENTS: usize = 4;
/// Limb pairs: 1 to 3.
pub const MAX_LIMB_PAIRS: usize = 3;
/// Segments per limb: 1 to 4.
pub const MAX_LIMB_SEGMENTS: usize = 4;

/// The animal's genes and the shared terms and descriptors, each declared
/// once, in [`SLOTS`]: the manifest lists them in that order, so a handle
/// is its slot.
pub struct Slots {
    /// Number of body segments.
    pub body_segments: Gene<i32>,
    /// Pitch of the joints between body segments.
    pub body_pitch: Gene<f32>,
    /// Number of opposing limb pairs.
    pub limb_pairs: Gene<i32>,
    /// Pitch at the branch point of each limb pair.
    pub branch_pitch: Gene<f32>,
    /// Veer (yaw) at the branch point of each limb pair.
    pub branch_veer: Gene<f32>,
    /// Change of the branch pitch from one pair to the next.
    pub pair_pitch_change: Gene<f32>,
    /// Change of the branch veer from one pair to the next.
    pub pair_veer_change: Gene<f32>,
    /// Number of segments in a limb.
    pub limb_segments: Gene<i32>,
    /// Pitch of the joints between limb segments.
    pub limb_pitch: Gene<f32>,
    /// Veer of the joints between limb segments.
    pub limb_veer: Gene<f32>,
    /// Base frequency of the motor program (the pitch motions').
    pub frequency: Gene<f32>,
    /// Frequency of the veer motions relative to the pitch motions'.
    pub veer_ratio: Gene<usize>,
    /// Series: pitch amplitude (five genes).
    pub pitch_amplitude: SeriesGenes,
    /// Series: veer amplitude.
    pub veer_amplitude: SeriesGenes,
    /// Series: pitch phase.
    pub pitch_phase: SeriesGenes,
    /// Series: veer phase.
    pub veer_phase: SeriesGenes,
    /// Series: pitch on/off switch.
    pub pitch_switch: SeriesGenes,
    /// Series: veer on/off switch.
    pub veer_switch: SeriesGenes,
    /// Motion scanning genes: delay, then rate.
    pub scan: ScanGenes,
    /// The shared fitness terms and behaviour descriptors, and the heading.
    pub figure: FigureSlots,
}

/// Number of genes.
pub const GENES: usize = 44;

/// The side of a limb.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The left limb of a pair (the one extra pairs grow from).
    Left,
    /// Its mirror image.
    Right,
}

/// What a limb of the plan is, in the vertebrate's anatomy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Backbone segment `i`, from the head back.
    Body(usize),
    /// Segment `segment` (0 at the branch point) of a limb of pair `pair`.
    Limb {
        /// Which pair, 0 first.
        pair: usize,
        /// Which side.
        side: Side,
        /// Segment along the limb, 0 at the branch.
        segment: usize,
    },
}

impl Role {
    /// The name of this limb's joint in the skeleton: `body_{i}` along the
    /// backbone, `leg_l{pair}_{segment}` and `leg_r{pair}_{segment}` in the
    /// limbs.
    pub fn joint_name(&self) -> String {
        match *self {
            Role::Body(i) => format!("body_{i}"),
            Role::Limb {
                pair,
                side,
                segment,
            } => {
                let s = match side {
                    Side::Left => 'l',
                    Side::Right => 'r',
                };
                format!("leg_{s}{pair}_{segment}")
            }
        }
    }
}

/// A grown vertebrate: its plan and what each limb of the plan is.
#[derive(Debug, Clone, PartialEq)]
pub struct Vertebrate {
    /// The body plan.
    pub plan: Plan,
    /// Per limb of the plan, in order.
    pub roles: Vec<Role>,
    /// Body segments, 1 to 4.
    pub body_segments: usize,
    /// Limb pairs, 1 to 3.
    pub limb_pairs: usize,
    /// Segments per limb, 1 to 4.
    pub limb_segments: usize,
}

/// The motor program's six series and two frequency genes.
struct Motor {
    pitch_amp: Series,
    veer_amp: Series,
    pitch_phase: Series,
    veer_phase: Series,
    pitch_on: Series,
    veer_on: Series,
    veer_ratio: Ratio,
}

impl Motor {
    fn from_genes(genes: &Genes<'_>) -> Self {
        Self {
            pitch_amp: Series::read_radians(genes, &SLOTS.pitch_amplitude),
            veer_amp: Series::read_radians(genes, &SLOTS.veer_amplitude),
            pitch_phase: Series::read_radians(genes, &SLOTS.pitch_phase),
            veer_phase: Series::read_radians(genes, &SLOTS.veer_phase),
            pitch_on: Series::read(genes, &SLOTS.pitch_switch),
            veer_on: Series::read(genes, &SLOTS.veer_switch),
            veer_ratio: Ratio::read(genes, SLOTS.veer_ratio),
        }
    }

    /// Joint `j`'s (counting from 1) pitch and veer motions, or, for a
    /// right limb's joint, its left twin's (joint `j - 1`) half a cycle
    /// later: in antiphase. (The limb mirrors them: see [`Limb::mirrored`].)
    fn joint_on(&self, j: usize, side: Side) -> (Sine, Sine) {
        match side {
            Side::Left => self.joint(j),
            Side::Right => {
                let (mut pitch, mut veer) = self.joint(j.saturating_sub(1).max(1));
                pitch.phase += PI;
                veer.phase += PI;
                (pitch, veer)
            }
        }
    }

    /// Joint `j`'s (counting from 1) pitch and veer motions.
    fn joint(&self, j: usize) -> (Sine, Sine) {
        let switch = |s: &Series| if s.value(j) >= 0.5 { 1.0 } else { 0.0 };
        let pitch = Sine::new(
            self.pitch_amp.value(j) * switch(&self.pitch_on),
            Ratio::One,
            self.pitch_phase.value(j),
        );
        let veer = Sine::new(
            self.veer_amp.value(j) * switch(&self.veer_on),
            self.veer_ratio,
            self.veer_phase.value(j),
        );
        (pitch, veer)
    }
}

/// Grows the vertebrate the genes describe.
pub fn grow(genes: &Genes<'_>) -> Result<Vertebrate, String> {
    let s = &*SLOTS;
    let count = |gene: Gene<i32>, max: usize| genes.get(gene).clamp(1, max as i32) as usize;
    let body_segments = count(s.body_segments, MAX_BODY_SEGMENTS);
    let limb_pairs = count(s.limb_pairs, MAX_LIMB_PAIRS);
    let limb_segments = count(s.limb_segments, MAX_LIMB_SEGMENTS);
    let body_pitch = genes.get_radians(s.body_pitch);
    let branch_pitch = genes.get_radians(s.branch_pitch);
    let branch_veer = genes.get_radians(s.branch_veer);
    let pitch_change = genes.get_radians(s.pair_pitch_change);
    let veer_change = genes.get_radians(s.pair_veer_change);
    let limb_pitch = genes.get_radians(s.limb_pitch);
    let limb_veer = genes.get_radians(s.limb_veer);
    let motor = Motor::from_genes(genes);

    let mut plan = Plan::new(Dim::Spatial, genes.get(s.frequency));
    let mut roles = Vec::new();
    let mut joint = 0;
    // The backbone, from the head (the root) backwards along -x: the first
    // segment is the body frame itself; each later one bends at a joint.
    let mut spine = Vec::with_capacity(body_segments);
    for i in 0..body_segments {
        let limb = if i == 0 {
            Limb::new(None, SEGMENT, PI, 0.0)
        } else {
            joint += 1;
            let (pitch, veer) = motor.joint(joint);
            Limb::new(spine.last().copied(), SEGMENT, 0.0, body_pitch)
                .pitching(pitch)
                .yawing(veer)
        };
        spine.push(plan.add_named(&Role::Body(i).joint_name(), limb)?);
        roles.push(Role::Body(i));
    }
    // The limb pairs: pair k on the rear end of body segment k, or, when the
    // body is too short, on the left limb of pair k - body_segments.
    let mut first_left = Vec::with_capacity(limb_pairs);
    let mut feet = Vec::with_capacity(2 * limb_pairs);
    for k in 0..limb_pairs {
        let host = if k < body_segments {
            spine[k]
        } else {
            first_left[k - body_segments]
        };
        // Sideways (a quarter turn from the host's direction), then the
        // branch veer and pitch, changing pair by pair.
        let yaw = FRAC_PI_2 + branch_veer + k as f32 * veer_change;
        let pitch = branch_pitch + k as f32 * pitch_change;
        let mut parents = [host, host];
        for s in 0..limb_segments {
            for (side, parent) in [Side::Left, Side::Right]
                .into_iter()
                .zip(parents.iter_mut())
            {
                joint += 1;
                let (pitch_motion, veer_motion) = motor.joint_on(joint, side);
                let (y, p) = if s == 0 {
                    (yaw, pitch)
                } else {
                    (limb_veer, limb_pitch)
                };
                let left = Limb::new(Some(*parent), SEGMENT, y, p)
                    .pitching(pitch_motion)
                    .yawing(veer_motion);
                let limb = match side {
                    Side::Left => left,
                    Side::Right => left.mirrored(),
                };
                let role = Role::Limb {
                    pair: k,
                    side,
                    segment: s,
                };
                *parent = plan.add_named(&role.joint_name(), limb)?;
                roles.push(role);
                if s == 0 && side == Side::Left {
                    first_left.push(*parent);
                }
            }
        }
        feet.extend(parents.map(|limb| plan.end_node(limb)));
    }
    // The head: the front end of the backbone.
    plan.set_head(0)?;
    // It stands on its limbs' tips (a backbone's end is a tail, not a foot)
    // and faces along its first body segment, towards the head.
    plan.set_feet(&feet)?;
    plan.set_front(plan.end_node(spine[0]), 0)?;
    Ok(Vertebrate {
        plan,
        roles,
        body_segments,
        limb_pairs,
        limb_segments,
    })
}

/// The declarations, in genome (and slot) order: the ten morphology genes
/// of appendix A, in its order, the two frequency genes, the six motion
/// series, the two scanning genes, then the shared terms and descriptors
/// and the heading. The joint
/// angles are bounded (their ends are far apart in meaning), so they are
/// real numbers in degrees, not cyclic angles.
pub static SLOTS: Declared<Slots> = Declared::new(|d| {
    let count = |id: &str, label: &str, max: usize, doc: &str| {
        GeneInfo::integer(id, label, 1, max as i32).doc(doc)
    };
    let degrees = |id: &str, label: &str, lo: f32, hi: f32, doc: &str| {
        GeneInfo::real(id, label, lo, hi).unit("°").doc(doc)
    };
    // A joint's motion is on where the switch series is at 0.5 or more.
    let switch = |id: &str, label: &str| GeneInfo::real(id, label, 0.0, 1.0);
    let swing = |id: &str, label: &str| articulated::amplitude_gene_to(id, label, SWING_DEGREES);
    Slots {
        body_segments: d.gene(count(
            "body-segments",
            "Body segments",
            MAX_BODY_SEGMENTS,
            "Segments in the backbone",
        )),
        body_pitch: d.gene(degrees(
            "body-pitch",
            "Body pitch",
            -45.0,
            45.0,
            "Pitch of the joints between body segments: negative down, positive up",
        )),
        limb_pairs: d.gene(count(
            "limb-pairs",
            "Limb pairs",
            MAX_LIMB_PAIRS,
            "Opposing pairs of limbs",
        )),
        branch_pitch: d.gene(degrees(
            "branch-pitch",
            "Branch pitch",
            BRANCH_PITCH.0,
            BRANCH_PITCH.1,
            "Pitch at which a limb pair branches off: -90 is straight down",
        )),
        branch_veer: d.gene(degrees(
            "branch-veer",
            "Branch veer",
            -60.0,
            60.0,
            "Veer at which a limb pair branches off, from sideways: negative forward, positive \
             back",
        )),
        pair_pitch_change: d.gene(degrees(
            "pair-pitch-change",
            "Pair pitch change",
            -30.0,
            30.0,
            "How the branch pitch changes from one limb pair to the next",
        )),
        pair_veer_change: d.gene(degrees(
            "pair-veer-change",
            "Pair veer change",
            -45.0,
            45.0,
            "How the branch veer changes from one limb pair to the next",
        )),
        limb_segments: d.gene(count(
            "limb-segments",
            "Limb segments",
            MAX_LIMB_SEGMENTS,
            "Segments in every limb",
        )),
        limb_pitch: d.gene(degrees(
            "limb-pitch",
            "Limb pitch",
            -90.0,
            90.0,
            "Pitch of the joints between limb segments",
        )),
        limb_veer: d.gene(degrees(
            "limb-veer",
            "Limb veer",
            -60.0,
            60.0,
            "Veer of the joints between limb segments",
        )),
        frequency: d.gene(articulated::frequency_gene_over(
            "the pitch motions",
            FREQUENCY,
        )),
        veer_ratio: d.gene(articulated::ratio_gene(
            "veer-frequency",
            "Veer frequency",
            "The veer motions'",
        )),
        pitch_amplitude: SeriesGenes::declare(
            d,
            "pitch-amplitude",
            "Pitch amplitude",
            "pitch swing",
            swing,
        ),
        veer_amplitude: SeriesGenes::declare(
            d,
            "veer-amplitude",
            "Veer amplitude",
            "veer swing",
            swing,
        ),
        pitch_phase: SeriesGenes::declare(
            d,
            "pitch-phase",
            "Pitch phase",
            "pitch phase",
            phase_gene,
        ),
        veer_phase: SeriesGenes::declare(d, "veer-phase", "Veer phase", "veer phase", phase_gene),
        pitch_switch: SeriesGenes::declare(
            d,
            "pitch-switch",
            "Pitch switch",
            "pitch on/off switch (on from 0.5)",
            switch,
        ),
        veer_switch: SeriesGenes::declare(
            d,
            "veer-switch",
            "Veer switch",
            "veer on/off switch (on from 0.5)",
            switch,
        ),
        scan: Scan::declare(d),
        figure: FigureSlots::declare(d, WEIGHTS).with_front(d, HEADING_WEIGHT),
    }
});

/// The Vertebrates species.
pub struct Vertebrates;

impl Species for Vertebrates {
    type Phenotype = Figure;

    fn manifest() -> Manifest {
        Manifest::new("vertebrates", "Vertebrates", "2.0.0")
            .explanation(&format!(
                "3D animals built on a segmented, bilaterally symmetric plan, the most complex \
                 articulated figures of the Character Evolution Tool. A backbone of one to four \
                 segments runs back from the head; one to three opposing pairs of limbs branch \
                 from it, one pair behind each body segment; each limb has one to four \
                 segments, and every segment has the same length. A few genes control a lot: \
                 how the backbone bends, at what pitch and veer (sideways turn) each pair \
                 branches off and how that changes from pair to pair, and how the limbs bend \
                 at their joints. A right limb mirrors its left twin and moves as it does half a \
                 cycle later, as the two sides of a walking animal do. The animals come out \
                 like spiders, birds, four-legged mammals and many monsters. \
                 When there are more limb pairs than body segments, the extra pairs grow out \
                 of other limbs, an embryological quirk that breaks the symmetry and sometimes \
                 finds a gait. Motion: the joints, counted along the whole body, get their \
                 pitch amplitude, veer amplitude, pitch phase, veer phase and the on/off \
                 switches of both motions from six periodic series (five genes each: size, \
                 start, step, low and high), so the joints can move in synchrony, in waves, \
                 alternately or in irregular rhythms. Pitch swings at the base frequency, veer \
                 at half, the same or twice it. The ground grid and the shadow show where the \
                 animal is and where its feet touch; the red cross marks where it started. {}",
                articulated::fitness::EXPLANATION
            ))
            .declare(&SLOTS)
            .capability(articulated::CAPABILITIES)
            .duration(10.0)
            .view(View::space(GROUND))
    }

    fn build(genes: &Genes<'_>, _seed: u64) -> Result<Figure, String> {
        // Nothing about this figure is random: the seed is not needed.
        let style = Style::new(Rgba::rgb(120, 60, 150), GROUND);
        // Stepped at 1/60 s: one physics step per host step, gaits as good
        // (`Params::coarse`); from version 1.3.0. Feet that grip
        // (`Params::planted`) from version 2.0.0: see `WEIGHTS`.
        Ok(Figure::with_params(
            grow(genes)?.plan,
            Scan::read(genes, &SLOTS.scan),
            style,
            articulated::Params::planted().coarse(),
        )?
        .gait_judged_from(GAIT_TRAVEL)
        .in_slots(SLOTS.figure))
    }
}

export_species!(Vertebrates);

#[cfg(test)]
mod tests {
    use super::*;
    use articulated::{checks, term, Pose};
    use phenotype_api::{testing, Capabilities, GeneKind, Phenotype, Rng};

    fn figure(g: &[f32]) -> Figure {
        testing::build::<Vertebrates>(g, 2)
    }

    fn grow_from(g: &[f32]) -> Vertebrate {
        grow(&Genes::new(&Vertebrates::manifest().genes, g)).unwrap()
    }

    fn with_plain_scan(mut g: Vec<f32>) -> Vec<f32> {
        g[SLOTS.scan.delay.index()] = 0.0;
        g[SLOTS.scan.rate.index()] = 0.5;
        g
    }

    fn random(seed: u64) -> Vec<f32> {
        with_plain_scan(testing::random_genes(&mut Rng::new(seed), GENES))
    }

    /// The gene value in the middle of integer `v`'s bucket of `lo..=hi`.
    fn count(v: usize, lo: usize, hi: usize) -> f32 {
        (v - lo) as f32 / (hi - lo + 1) as f32 + 0.5 / (hi - lo + 1) as f32
    }

    /// A four-legged walker: two body segments, two pairs of one-segment
    /// legs pointing down; each leg swings forward and back in veer and
    /// lifts in pitch a quarter cycle ahead, so it is raised while it swings
    /// forward; the four legs step a quarter cycle apart. The backbone's
    /// joint is switched off.
    fn quadruped() -> Vec<f32> {
        let unit = |v: f32, lo: f32, hi: f32| (v - lo) / (hi - lo);
        let mut g = vec![0.5; GENES];
        g[SLOTS.body_segments.index()] = count(2, 1, 4);
        g[SLOTS.limb_pairs.index()] = count(2, 1, 3);
        g[SLOTS.branch_pitch.index()] = unit(-70.0, BRANCH_PITCH.0, BRANCH_PITCH.1);
        g[SLOTS.limb_segments.index()] = count(1, 1, 4);
        g[SLOTS.frequency.index()] = unit(1.02, FREQUENCY.0, FREQUENCY.1);
        let set = |g: &mut Vec<f32>, series: &SeriesGenes, v: [f32; 5]| {
            let genes = [series.size, series.start, series.step];
            for (gene, v) in genes.iter().zip(&v[..3]) {
                g[gene.index()] = *v;
            }
            g[series.low.index()] = v[3];
            g[series.high.index()] = v[4];
        };
        // Amplitudes: pitch 15 degrees, veer 30 (size 1: all at low).
        let (pitch, veer) = (15.0 / SWING_DEGREES, 30.0 / SWING_DEGREES);
        set(
            &mut g,
            &SLOTS.pitch_amplitude,
            [0.0, 0.0, 0.0, pitch, pitch],
        );
        set(&mut g, &SLOTS.veer_amplitude, [0.0, 0.0, 0.0, veer, veer]);
        // Phases: size 4, step 1: joint j at j quarter turns; veer three
        // quarters further on (start 3), i.e. a quarter behind the lift.
        let (four, one, three) = (count(4, 1, 8), count(1, 0, 7), count(3, 0, 7));
        set(&mut g, &SLOTS.pitch_phase, [four, 0.0, one, 0.0, 1.0]);
        set(&mut g, &SLOTS.veer_phase, [four, three, one, 0.0, 1.0]);
        // Switches: size 8, start 2, step 1: joint 1 counts 3/8 (off), the
        // legs 4/8 to 7/8 (on).
        let switch = [count(8, 1, 8), count(2, 0, 7), one, 0.0, 1.0];
        set(&mut g, &SLOTS.pitch_switch, switch);
        set(&mut g, &SLOTS.veer_switch, switch);
        with_plain_scan(g)
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Vertebrates::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "vertebrates");
        assert_eq!(m.genes.len(), GENES);
        assert!((40..=phenotype_api::MAX_GENES).contains(&m.genes.len()));
        for (id, at) in [
            ("body-segments", SLOTS.body_segments.index()),
            ("limb-veer", SLOTS.limb_veer.index()),
            ("pitch-amplitude-size", SLOTS.pitch_amplitude.size.index()),
            ("veer-amplitude-size", SLOTS.veer_amplitude.size.index()),
            ("pitch-phase-size", SLOTS.pitch_phase.size.index()),
            ("veer-phase-size", SLOTS.veer_phase.size.index()),
            ("pitch-switch-size", SLOTS.pitch_switch.size.index()),
            ("veer-switch-high", SLOTS.veer_switch.high.index()),
            ("scan-delay", SLOTS.scan.delay.index()),
        ] {
            assert_eq!(m.gene_index(id), Some(at), "{id}");
        }
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, articulated::fitness::IDS);
        assert_eq!(m.view.kind, phenotype_api::ViewKind::SPACE);
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Vertebrates>(30, 10.0), Ok(()));
    }

    #[test]
    fn genes_are_declared_with_their_kinds_and_ranges() {
        let m = Vertebrates::manifest();
        let info = |id: &str| &m.genes[m.gene_index(id).unwrap()];
        for id in [
            "body-segments",
            "limb-pairs",
            "limb-segments",
            "pitch-phase-size",
        ] {
            assert_eq!(info(id).kind, GeneKind::INTEGER, "{id}");
        }
        assert_eq!((info("limb-pairs").min, info("limb-pairs").max), (1.0, 3.0));
        let branch = info("branch-pitch");
        assert_eq!(
            (branch.kind, branch.min, branch.max),
            (GeneKind::CONTINUOUS, -90.0, -30.0)
        );
        assert_eq!(branch.unit.as_str(), "°");
        assert_eq!(info("veer-frequency").kind, GeneKind::CHOICE);
        assert_eq!(info("veer-phase-low").kind, GeneKind::ANGLE);
        assert_eq!(info("pitch-switch-high").max, 1.0);
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        assert!(m.capabilities.contains(Capabilities::HEAD));
        assert!(m.capabilities.contains(Capabilities::SKELETON));
    }

    #[test]
    fn the_skeleton_names_the_backbone_and_the_legs_and_its_pose_follows_the_figure() {
        let f = figure(&quadruped());
        let names: Vec<String> = f.skeleton().iter().map(|j| j.name.to_string()).collect();
        assert_eq!(
            names,
            [
                "root",
                "body_0",
                "body_1",
                "leg_l0_0",
                "leg_r0_0",
                "leg_l1_0",
                "leg_r1_0",
                "leg_l0_0_end",
                "leg_r0_0_end",
                "leg_l1_0_end",
                "leg_r1_0_end"
            ]
        );
        assert_eq!(
            checks::skeleton_follows(&mut figure(&quadruped()), 5.0),
            Ok(())
        );
        assert_eq!(checks::skeletons_follow::<Vertebrates>(10, 5.0), Ok(()));
    }

    #[test]
    fn descriptors_are_in_range_and_tell_genomes_apart() {
        assert_eq!(checks::descriptors_vary::<Vertebrates>(6, 10.0), Ok(()));
        // The walker's front feet are its first pair's, its hind feet the
        // second's: it leans on the front pair and steps with both; its head
        // stays off the ground.
        let mut q = figure(&quadruped());
        // Limbs 2 and 3 are the first pair, 4 and 5 the second: their ends
        // are nodes 3 to 6.
        assert_eq!(q.behaviour().feet(), (&[3, 4][..], &[5, 6][..]));
        testing::run(&mut q, 10.0);
        let d = q.descriptors();
        assert!(d[0] > 0.5 && d[1] > 0.1, "{d:?}");
        assert!(d[2] > 0.05 && d[3] < 0.1, "{d:?}");
    }

    /// Appendix A's rules, over many random genomes.
    #[test]
    fn appendix_a_holds_for_random_genomes() {
        let mut rng = Rng::new(21);
        let mut seen_extra = 0;
        let mut seen = [[false; 5]; 3];
        for _ in 0..1000 {
            let g = testing::random_genes(&mut rng, GENES);
            let v = grow_from(&g);
            let p = &v.plan;
            assert!((1..=MAX_BODY_SEGMENTS).contains(&v.body_segments));
            assert!((1..=MAX_LIMB_PAIRS).contains(&v.limb_pairs));
            assert!((1..=MAX_LIMB_SEGMENTS).contains(&v.limb_segments));
            seen[0][v.body_segments] = true;
            seen[1][v.limb_pairs] = true;
            seen[2][v.limb_segments] = true;
            assert_eq!(
                p.limbs().len(),
                v.body_segments + 2 * v.limb_pairs * v.limb_segments
            );
            assert_eq!(v.roles.len(), p.limbs().len());
            // Tree: every parent comes first, so there is no loop.
            for (i, l) in p.limbs().iter().enumerate() {
                assert!(l.parent.is_none_or(|q| q < i));
                // Equal segment lengths.
                assert_eq!(l.length, SEGMENT);
                // Swings within the species' widest (a mirrored veer is
                // negative).
                assert!(l.pitch_motion.amplitude.abs() <= MAX_AMPLITUDE + 1e-6);
                assert!(l.yaw_motion.amplitude.abs() <= MAX_AMPLITUDE + 1e-6);
            }
            // One root limb: the first body segment.
            assert_eq!(p.limbs().iter().filter(|l| l.parent.is_none()).count(), 1);
            for (i, role) in v.roles.iter().enumerate() {
                let parent = p.limbs()[i].parent;
                match *role {
                    Role::Body(0) => assert_eq!(parent, None),
                    Role::Body(s) => {
                        assert_eq!(parent.map(|q| v.roles[q]), Some(Role::Body(s - 1)))
                    }
                    Role::Limb {
                        pair,
                        side,
                        segment,
                    } => {
                        let host = parent.map(|q| v.roles[q]);
                        if segment > 0 {
                            assert_eq!(
                                host,
                                Some(Role::Limb {
                                    pair,
                                    side,
                                    segment: segment - 1
                                })
                            );
                        } else if pair < v.body_segments {
                            // A pair on the backbone, behind its segment.
                            assert_eq!(host, Some(Role::Body(pair)));
                        } else {
                            // The quirk: an extra pair grows from a limb.
                            seen_extra += 1;
                            assert_eq!(
                                host,
                                Some(Role::Limb {
                                    pair: pair - v.body_segments,
                                    side: Side::Left,
                                    segment: 0
                                })
                            );
                        }
                    }
                }
            }
            // Each limb has limb_segments segments on each side of each pair.
            for pair in 0..v.limb_pairs {
                for side in [Side::Left, Side::Right] {
                    let n = v
                        .roles
                        .iter()
                        .filter(|r| matches!(r, Role::Limb { pair: p, side: s, .. } if *p == pair && *s == side))
                        .count();
                    assert_eq!(n, v.limb_segments);
                }
            }
            // Bilateral symmetry at rest for the pairs on the backbone.
            let still = Pose::new(&p.still());
            let root = still.root();
            for (i, role) in v.roles.iter().enumerate() {
                if let Role::Limb {
                    pair,
                    side: Side::Left,
                    segment,
                } = *role
                {
                    if pair >= v.body_segments {
                        continue;
                    }
                    let twin = v
                        .roles
                        .iter()
                        .position(|r| {
                            *r == Role::Limb {
                                pair,
                                side: Side::Right,
                                segment,
                            }
                        })
                        .unwrap();
                    let a = still.nodes()[p.end_node(i)] - root;
                    let b = still.nodes()[p.end_node(twin)] - root;
                    assert!((a.x - b.x).abs() < 1e-4 && (a.y - b.y).abs() < 1e-4);
                    assert!((a.z + b.z).abs() < 1e-4, "{a:?} mirrors {b:?}");
                }
            }
        }
        assert!(seen_extra > 0, "the extra-pairs quirk happens");
        for (what, s) in seen.iter().enumerate() {
            let lo = if what == 1 { 1..=3 } else { 1..=4 };
            assert!(lo.clone().all(|k| s[k]), "{what}: {s:?}");
        }
    }

    #[test]
    fn the_series_number_every_joint_along_the_body() {
        let v = grow_from(&quadruped());
        assert_eq!((v.body_segments, v.limb_pairs, v.limb_segments), (2, 2, 1));
        // 1 backbone joint + 2 pairs x 2 sides = 5 joints, numbered along
        // the body: the backbone's, then pair 0 left and right, then pair 1.
        let joints: Vec<&Limb> = v.plan.limbs().iter().skip(1).collect();
        assert_eq!(joints.len(), 5);
        let leg = |pair, side| Role::Limb {
            pair,
            side,
            segment: 0,
        };
        assert_eq!(v.roles[2], leg(0, Side::Left));
        assert_eq!(v.roles[5], leg(1, Side::Right));
        // Joint 1 is switched off in both angles.
        assert_eq!(joints[0].pitch_motion.amplitude, 0.0);
        assert_eq!(joints[0].yaw_motion.amplitude, 0.0);
        let quarter = |k: usize| (k % 4) as f32 * FRAC_PI_2;
        for (i, l) in joints.iter().enumerate().skip(1) {
            let j = i + 1;
            // A right limb (joints 3 and 5) takes its left twin's (2 and 4)
            // values, half a cycle later.
            let (twin, lag) = if j % 2 == 1 { (j - 1, PI) } else { (j, 0.0) };
            assert!(
                (l.pitch_motion.phase - quarter(twin) - lag).abs() < 1e-5,
                "joint {j}"
            );
            assert!(
                (l.yaw_motion.phase - quarter(twin + 3) - lag).abs() < 1e-5,
                "joint {j}"
            );
            assert!((l.pitch_motion.amplitude - 15f32.to_radians()).abs() < 1e-5);
            assert!((l.yaw_motion.amplitude.abs() - 30f32.to_radians()).abs() < 1e-5);
        }
        // A right limb's veer moves opposite to its left twin's: mirrored.
        let (left, right) = (joints[1], joints[2]);
        assert!(left.yaw_motion.amplitude > 0.0 && right.yaw_motion.amplitude < 0.0);
        assert_eq!(left.yaw, -right.yaw);
        assert_eq!(left.pitch, right.pitch);
        // And in antiphase: at every instant the right leg's swings are the
        // left's, negated (the veer's mirrored back).
        let f = v.plan.frequency();
        for t in [0.0, 0.13, 0.4, 0.77] {
            let (lp, rp) = (left.pitch_motion.at(f, t), right.pitch_motion.at(f, t));
            let (ly, ry) = (left.yaw_motion.at(f, t), right.yaw_motion.at(f, t));
            assert!((lp + rp).abs() < 1e-5 && (ly - ry).abs() < 1e-5, "at {t}");
        }
        // Switching the pitch series off stills every pitch motion only.
        let mut off = quadruped();
        off[SLOTS.pitch_switch.low.index()] = 0.0;
        off[SLOTS.pitch_switch.high.index()] = 0.0;
        let v = grow_from(&off);
        assert!(v
            .plan
            .limbs()
            .iter()
            .all(|l| l.pitch_motion.amplitude == 0.0));
        assert!(v
            .plan
            .limbs()
            .iter()
            .skip(2)
            .all(|l| l.yaw_motion.amplitude != 0.0));
    }

    #[test]
    fn the_walker_walks_upright_and_a_still_one_does_not_move() {
        let mut q = figure(&quadruped());
        let mut lowest_up = 1.0f32;
        for _ in 0..100 {
            q.advance(0.1);
            lowest_up = lowest_up.min((q.body().orientation() * glam::Vec3::Y).y);
        }
        assert!(q.terms()[term::TRAVEL] > 0.4, "{:?}", q.terms());
        assert!(lowest_up > 0.8, "it stays on its feet: {lowest_up}");
        assert_eq!(q.terms()[term::HEAD_BUMP], 0.0);
        let mut still = quadruped();
        for s in [&SLOTS.pitch_switch, &SLOTS.veer_switch] {
            still[s.low.index()] = 0.0;
            still[s.high.index()] = 0.0;
        }
        let mut s = figure(&still);
        testing::run(&mut s, 10.0);
        assert!(s.terms()[term::TRAVEL] < 0.01, "{:?}", s.terms());
        assert!(s.terms()[term::HEAD_UP] > 0.1, "{:?}", s.terms());
    }

    /// A hand-built four-legged gait: two body segments, two pairs of
    /// one-segment legs on the backbone (front and hind), the other genes
    /// found by a search (random genomes, then hill climbing) for travel
    /// head first with little flip, the head off the ground and every foot
    /// stepping (version 2's motor program: the right legs in antiphase).
    fn walker() -> Vec<f32> {
        vec![
            0.375,
            0.2401169,
            0.5,
            0.49868315,
            1.0,
            0.7666243,
            0.3217182,
            0.125,
            0.42394084,
            0.028612271,
            0.21472506,
            0.52455837,
            0.8923361,
            0.95398146,
            0.44946593,
            0.21066788,
            0.85872495,
            0.87046105,
            0.35313952,
            0.7421075,
            1.0,
            0.17900144,
            0.87042516,
            0.28347462,
            1.0,
            0.105085894,
            0.8705675,
            0.7045545,
            0.119437695,
            0.18651295,
            0.020888418,
            0.1549985,
            0.24320385,
            0.5779936,
            0.697188,
            0.50947744,
            0.29509333,
            0.76938134,
            0.42188996,
            0.565662,
            0.56270134,
            0.8454295,
            1.0,
            0.1094494,
        ]
    }

    #[test]
    fn four_legs_walk_far_stepping_without_turning_over() {
        let v = grow_from(&walker());
        assert_eq!((v.body_segments, v.limb_pairs, v.limb_segments), (2, 2, 1));
        let mut q = figure(&walker());
        let feet: Vec<usize> = {
            let (front, hind) = q.behaviour().feet();
            front.iter().chain(hind).copied().collect()
        };
        assert_eq!(feet, [3, 4, 5, 6]);
        let mut lowest_up = 1.0f32;
        for _ in 0..1200 {
            q.advance(articulated::SUBSTEP);
            lowest_up = lowest_up.min((q.body().orientation() * glam::Vec3::Y).y);
        }
        let t = q.terms();
        assert!(t[term::TRAVEL] > 3.0, "{t:?}");
        assert!(t[term::FLIP] < 0.25, "{t:?}");
        assert!(
            t[term::HEAD_UP] > 0.25 && t[term::HEAD_BUMP] == 0.0,
            "{t:?}"
        );
        assert!(lowest_up > 0.8, "it stays on its feet: {lowest_up}");
        // It steps: every foot lifts off again and again and carries the
        // animal a good part of the time, and the feet hold, not skate.
        // (Measured: every foot lifts off 11 times or more and is down 2.5 s
        // or more of the 10.)
        let g = q.gait();
        assert_eq!(g.feet().iter().map(|f| f.node).collect::<Vec<_>>(), feet);
        for (k, foot) in g.feet().iter().enumerate() {
            assert!(
                foot.lift_offs() >= 8 && g.duty(k) * g.time() >= 1.75 && g.stepping(k),
                "foot {k}: {foot:?}, duty {}",
                g.duty(k)
            );
        }
        // Down meaning within 0.02 of the ground, the feet skim low: they
        // slide a little while down (measured 0.08 of the travel, the
        // median of the four; 0.12 without the grip).
        assert!(t[term::FOOT_SLIP] < 0.2 * t[term::TRAVEL], "{t:?}");
        assert!(t[term::DRAG] < 0.01, "{t:?}");
        assert_eq!(t[term::STEPPING], 1.0, "{t:?}");
        // And it walks head first: its backbone lies along x, the head at
        // +x, and it travels along +x. (Version 1's walker went sideways, a
        // crab, along -z.) The heading says so.
        let moved = q.body().position() - q.start();
        assert!(moved.x > 4.0 * moved.z.abs(), "{moved:?}");
        assert!(t[term::HEADING] > 0.9, "{t:?}");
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
            checks::flip_grows_when_tumbling(|| figure(&random(6))),
            Ok(())
        );
    }
}
