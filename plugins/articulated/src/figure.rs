//! [`Figure`]: a body plan brought to life, the phenotype every articulated
//! species builds.
//!
//! It steps the physics at a fixed substep ([`Params::substep`]) whatever
//! the host's step,
//! keeps the fitness measures and the gesture scorer up to date, and draws
//! itself (see [`crate::draw`]). A species only turns genes into a
//! [`Plan`], a [`Scan`] and a [`Style`].

use glam::{Quat, Vec3};
use phenotype_api::{
    Bounds, Capabilities, Declarations, Descriptor, DrawList, Gesture, Joint, Manifest, Phenotype,
    Point3, Rgba, Rotation, Term,
};

use crate::behaviour::{self, Behaviour};
use crate::fitness::{self, term, Tracker};
use crate::gait::Gait;
use crate::gesture::{GestureScorer, Scan};
use crate::physics::{Body, Params};
use crate::plan::{Dim, Plan};
use crate::skeleton::Rig;

/// The default physics time step, seconds: two per host frame at 60 Hz
/// (see [`Params::substep`]).
pub const SUBSTEP: f32 = 1.0 / 120.0;

/// At most this many substeps per call to `step` (five to ten simulated
/// seconds), so a huge `dt` cannot stall the host.
const MAX_SUBSTEPS: usize = 600;

/// The distance (view units) at which the absolute gesture comparison gives
/// half marks: a quarter of a typical figure's height.
pub const GESTURE_SCALE: f32 = 0.35;

/// The 2D view follows the figure with this lag, seconds...
const CAMERA_LAG: f32 = 0.8;

/// ...but never lets it stray further than this from the middle.
const CAMERA_SLACK: f32 = 1.0;

/// How a figure looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Limb colour.
    pub limb: Rgba,
    /// Head colour.
    pub head: Rgba,
    /// Limb line width, view units.
    pub width: f32,
    /// Head disc radius, view units.
    pub head_radius: f32,
    /// For 2D figures: the plane the view shows (the species' view bounds).
    /// For 3D figures: the size of the ground grid around the figure (x by
    /// z, centred on the figure).
    pub bounds: Bounds,
}

impl Style {
    /// A style with this limb colour for a view of `bounds`, dark head.
    pub fn new(limb: Rgba, bounds: Bounds) -> Self {
        Self {
            limb,
            head: Rgba::rgb(40, 40, 48),
            width: 0.035,
            head_radius: 0.07,
            bounds,
        }
    }
}

/// Appends what every articulated species declares after its own genes:
/// the two motion scanning genes, the shared fitness functions with weights
/// `w` (see [`fitness::declare_fitness`]), the four behaviour descriptors
/// ([`behaviour::declare_descriptors`]), and the capabilities a [`Figure`]
/// has: a head for the gesture tool and a skeleton.
pub fn declare_figure(manifest: Manifest, w: [f32; term::COUNT]) -> Manifest {
    let m = fitness::declare_fitness(fitness::declare_scan_genes(manifest), w);
    behaviour::declare_descriptors(m)
        .capability(Capabilities::HEAD)
        .capability(Capabilities::SKELETON)
}

/// The capabilities every [`Figure`] has: a head for the gesture tool and
/// a skeleton. A species that declares through slots adds them itself
/// ([`declare_figure`] does, for the older style).
pub const CAPABILITIES: Capabilities =
    Capabilities(Capabilities::HEAD.0 | Capabilities::SKELETON.0);

/// The slots of the fitness terms and behaviour descriptors every
/// articulated species shares, as its declarations gave them: what
/// [`Figure::in_slots`] fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureSlots {
    /// The shared terms, in [`term`] order.
    pub terms: [Term; term::COUNT],
    /// The heading's slot, for a species whose figures have a front.
    pub heading: Option<Term>,
    /// The four descriptors, in [`behaviour::index`] order.
    pub descriptors: [Descriptor; behaviour::index::COUNT],
}

impl FigureSlots {
    /// Declares the shared fitness terms with default weights `w` (see
    /// [`fitness::DEFAULT_WEIGHTS`]) and the four behaviour descriptors.
    /// Declare the species' own genes and then the motion scanning genes
    /// ([`crate::Scan::declare`]) before, as [`declare_figure`] appends
    /// them, so the genome keeps that order.
    pub fn declare(d: &mut Declarations, w: [f32; term::COUNT]) -> Self {
        Self {
            terms: fitness::declare_terms(d, w),
            heading: None,
            descriptors: behaviour::declare_slots(d),
        }
    }

    /// Declares the heading reward with this default weight, for a species
    /// whose figures have a front: right after [`FigureSlots::declare`],
    /// so it is the last term, as [`fitness::declare_front`] appends it.
    pub fn with_front(mut self, d: &mut Declarations, weight: f32) -> Self {
        self.heading = Some(d.term(fitness::heading_info(weight)));
        self
    }

    /// Writes `values` (the figure's terms, in [`term`] order) into the
    /// slots they were declared with.
    fn fill_terms(&self, values: &[f32; term::ALL], out: &mut [f32]) {
        for (slot, v) in self.terms.iter().zip(values) {
            out[*slot] = *v;
        }
        if let Some(slot) = self.heading {
            out[slot] = values[term::HEADING];
        }
    }

    /// Writes `values` (the descriptors, in [`behaviour::index`] order)
    /// into the slots they were declared with.
    fn fill_descriptors(&self, values: &[f32; behaviour::index::COUNT], out: &mut [f32]) {
        for (slot, v) in self.descriptors.iter().zip(values) {
            out[*slot] = *v;
        }
    }
}

/// A living articulated figure.
#[derive(Debug, Clone)]
pub struct Figure {
    plan: Plan,
    body: Body,
    params: Params,
    steps: u64,
    pending: f32,
    tracker: Tracker,
    behaviour: Behaviour,
    gait: Gait,
    rig: Rig,
    scorer: GestureScorer,
    camera: f32,
    camera_gain: f32,
    /// The 2D camera's offset when the gesture was set: see
    /// [`Figure::head_for_gesture`].
    gesture_camera: f32,
    start: Vec3,
    style: Style,
    slots: Option<FigureSlots>,
    /// See [`Figure::gait_judged_from`].
    gait_travel: Option<f32>,
}

impl Figure {
    /// A figure standing (its lowest point on the ground) at the origin,
    /// at rest, with the default physics.
    pub fn new(plan: Plan, scan: Scan, style: Style) -> Result<Self, String> {
        Self::with_params(plan, scan, style, Params::default())
    }

    /// The same with other physics constants.
    pub fn with_params(
        plan: Plan,
        scan: Scan,
        style: Style,
        params: Params,
    ) -> Result<Self, String> {
        plan.validate()?;
        let h = params.substep;
        if !(h.is_finite() && (1.0 / 1000.0..=1.0 / 30.0).contains(&h)) {
            return Err(format!(
                "the physics substep is {h} s; it must be between 1/1000 and 1/30 of a second"
            ));
        }
        let mut body = Body::new(&plan);
        body.place(0.0, 0.0, 0.0);
        let head = body.nodes()[plan.head()];
        let start = body.position();
        let tracker = Tracker::new(start, head, plan.reach(plan.head()));
        Ok(Self {
            body,
            params,
            steps: 0,
            pending: 0.0,
            tracker,
            behaviour: Behaviour::new(&plan),
            gait: Gait::new(&plan),
            rig: Rig::new(&plan),
            scorer: GestureScorer::new(scan, GESTURE_SCALE),
            camera: start.x,
            gesture_camera: start.x,
            camera_gain: 1.0 - libm::expf(-params.substep / CAMERA_LAG),
            start,
            style,
            plan,
            slots: None,
            gait_travel: None,
        })
    }

    /// The gait terms (foot slip, drag, stepping, heading) count in full
    /// once the figure has travelled `travel` units, and in proportion to
    /// its travel below that. They judge a walk: a figure that barely
    /// travels, one bred to follow a drawn gesture in place say, is then
    /// judged by its other terms, and a population that cannot walk yet
    /// is not taught that standing still is safest. Without this they
    /// always count in full.
    pub fn gait_judged_from(mut self, travel: f32) -> Self {
        self.gait_travel = (travel.is_finite() && travel > 0.0).then_some(travel);
        self
    }

    /// Fills the shared terms and descriptors into the slots their
    /// declarations gave ([`FigureSlots::declare`]), instead of the older
    /// positional order (the terms from slot 0 in [`term`] order, the
    /// descriptors likewise).
    pub fn in_slots(mut self, slots: FigureSlots) -> Self {
        self.slots = Some(slots);
        self
    }

    /// Lifts the figure `height` above the ground and turns it to
    /// `orientation` (about z only in 2D) before it has moved, as if dropped
    /// from there; measurements start over from this pose.
    pub fn drop_from(&mut self, height: f32, orientation: Quat) {
        self.body.set_orientation(orientation);
        self.body.set_velocity(Vec3::ZERO);
        self.body.set_angular_velocity(Vec3::ZERO, &self.plan);
        self.body.place(0.0, 0.0, height);
        self.restart_measures();
    }

    /// Lifts and turns the figure like [`Figure::drop_from`], but keeps
    /// measuring: the fall and landing count towards its fitness.
    pub fn lift(&mut self, height: f32, orientation: Quat) {
        self.body.set_orientation(orientation);
        self.body.set_velocity(Vec3::ZERO);
        self.body.set_angular_velocity(Vec3::ZERO, &self.plan);
        let p = self.body.position();
        self.body.place(p.x, p.z, height);
    }

    /// Starts the body turning at `omega` (rad/s, world axes), for tests and
    /// demonstrations of tumbling.
    pub fn spin(&mut self, omega: Vec3) {
        self.body.set_angular_velocity(omega, &self.plan);
    }

    /// Sets the body's velocity.
    pub fn push(&mut self, velocity: Vec3) {
        self.body.set_velocity(velocity);
    }

    fn restart_measures(&mut self) {
        self.start = self.body.position();
        self.camera = self.start.x;
        self.tracker = Tracker::new(
            self.start,
            self.head_world(),
            self.plan.reach(self.plan.head()),
        );
        self.behaviour.restart();
        self.gait.restart();
    }

    /// The body plan.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The physical state.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The physics constants.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The fitness measures.
    pub fn tracker(&self) -> &Tracker {
        &self.tracker
    }

    /// The behaviour descriptors' bookkeeping.
    pub fn behaviour(&self) -> &Behaviour {
        &self.behaviour
    }

    /// The gait measures: feet, slip, drag, heading, footprints.
    pub fn gait(&self) -> &Gait {
        &self.gait
    }

    /// The skeleton's rest shape.
    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// The look.
    pub fn style(&self) -> &Style {
        &self.style
    }

    /// Where the centre of mass started.
    pub fn start(&self) -> Vec3 {
        self.start
    }

    /// Simulated seconds so far.
    pub fn time(&self) -> f64 {
        self.steps as f64 * f64::from(self.params.substep)
    }

    /// Advances `dt` seconds in fixed substeps (the remainder carries over
    /// to the next call). Non-positive or non-finite `dt` does nothing.
    pub fn advance(&mut self, dt: f32) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let h = self.params.substep;
        self.pending += dt.min(MAX_SUBSTEPS as f32 * h);
        let mut n = 0;
        while self.pending >= h * 0.999 && n < MAX_SUBSTEPS {
            self.substep();
            self.pending -= h;
            n += 1;
        }
        self.pending = self.pending.max(0.0);
    }

    /// The physics time step, seconds ([`Params::substep`]).
    pub fn substep_seconds(&self) -> f32 {
        self.params.substep
    }

    fn substep(&mut self) {
        let h = self.params.substep;
        self.steps += 1;
        // The motor's clock, folded into one period: exact (the motion
        // repeats every period) and keeps sin's argument small forever.
        let period = f64::from(self.plan.period());
        let t = (self.time() % period) as f32;
        self.body.step(&self.plan, t, h, &self.params);
        if self.plan.dim() == Dim::Planar {
            let x = self.body.position().x;
            self.camera += (x - self.camera) * self.camera_gain;
            self.camera = self.camera.clamp(x - CAMERA_SLACK, x + CAMERA_SLACK);
        }
        let head = self.head_world();
        self.tracker
            .observe(self.body.position(), self.body.angular_velocity(), head, h);
        self.behaviour.observe(self.body.nodes(), h);
        self.gait
            .observe(self.body.nodes(), self.body.position(), h);
        let seen = self.head_for_gesture();
        self.scorer.observe(point(seen), h);
    }

    /// The head node, world coordinates.
    pub fn head_world(&self) -> Vec3 {
        self.body.nodes()[self.plan.head()]
    }

    /// A world point in the coordinates the figure is drawn in: for 2D
    /// figures relative to the camera that follows the figure along x, for
    /// 3D figures the world itself.
    pub fn to_view(&self, p: Vec3) -> Vec3 {
        match self.plan.dim() {
            Dim::Planar => Vec3::new(p.x - self.camera, p.y, 0.0),
            Dim::Spatial => p,
        }
    }

    /// The 2D view's horizontal offset: world x at the middle of the view.
    pub fn camera(&self) -> f32 {
        self.camera
    }

    /// The head where the gesture is judged: in 3D the world, in 2D the
    /// ground as the view showed it when the gesture was set (world x less
    /// the camera's offset then). Not the view itself: it trails a walker
    /// by 0.8 s (`CAMERA_LAG`), so there a steady walker's head stands still and
    /// a stroke across the view could only be followed by the first second
    /// of a start. A figure that stays in place sees no difference.
    pub fn head_for_gesture(&self) -> Vec3 {
        let head = self.head_world();
        match self.plan.dim() {
            Dim::Planar => Vec3::new(head.x - self.gesture_camera, head.y, 0.0),
            Dim::Spatial => head,
        }
    }

    /// The head in drawing coordinates (what [`Phenotype::head`] reports).
    pub fn head_view(&self) -> Vec3 {
        self.to_view(self.head_world())
    }

    /// Every fitness term, in [`term`] order (the heading last: a species
    /// without a front does not declare it, and the host never asks for
    /// it).
    pub fn terms(&self) -> [f32; term::ALL] {
        let mut t = [0.0; term::ALL];
        t[term::TRAVEL] = self.tracker.travel();
        t[term::HEAD_UP] = self.tracker.head_up();
        t[term::GESTURE] = self.scorer.score();
        t[term::FLIP] = self.tracker.flip();
        t[term::HEAD_BUMP] = self.tracker.head_bumps() as f32;
        t[term::FOOT_SLIP] = self.gait.median_slip();
        t[term::DRAG] = self.gait.drag();
        t[term::STEPPING] = self.gait.stepping_share();
        t[term::HEADING] = self.gait.heading().unwrap_or(0.0);
        if let Some(full) = self.gait_travel {
            let share = (t[term::TRAVEL] / full).clamp(0.0, 1.0);
            for gait in [term::FOOT_SLIP, term::DRAG, term::STEPPING, term::HEADING] {
                t[gait] *= share;
            }
        }
        t.map(|v| if v.is_finite() { v } else { 0.0 })
    }

    /// The four behaviour descriptors, in [`behaviour::index`] order.
    pub fn descriptors(&self) -> [f32; behaviour::index::COUNT] {
        self.behaviour.values(&self.tracker)
    }

    /// The gesture scorer.
    pub fn gesture(&self) -> &GestureScorer {
        &self.scorer
    }
}

/// A glam vector as an SDK point.
pub fn point(v: Vec3) -> Point3 {
    Point3::new(v.x, v.y, v.z)
}

impl Phenotype for Figure {
    fn step(&mut self, dt: f32) {
        self.advance(dt);
    }

    fn draw(&self, out: &mut DrawList) {
        match self.plan.dim() {
            Dim::Planar => crate::draw::plane(self, out),
            Dim::Spatial => crate::draw::space(self, out),
        }
    }

    fn fitness(&self, terms: &mut [f32]) {
        match &self.slots {
            Some(slots) => slots.fill_terms(&self.terms(), terms),
            // The older style: the terms in [`term`] order from slot 0.
            None => {
                for (slot, v) in terms.iter_mut().zip(self.terms()) {
                    *slot = v;
                }
            }
        }
    }

    fn head(&self) -> Option<Point3> {
        Some(point(self.head_view()))
    }

    fn set_gesture(&mut self, gesture: &Gesture) {
        self.gesture_camera = self.camera;
        self.scorer.set(gesture);
    }

    fn descriptor(&self, out: &mut [f32]) {
        match &self.slots {
            Some(slots) => slots.fill_descriptors(&self.descriptors(), out),
            None => {
                for (slot, v) in out.iter_mut().zip(self.descriptors()) {
                    *slot = v;
                }
            }
        }
    }

    fn skeleton(&self) -> Vec<Joint> {
        self.rig.joints(&self.plan)
    }

    fn pose(&self, root: &mut Point3, rotations: &mut [Rotation]) {
        self.rig.pose(&self.plan, &self.body, root, rotations);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::GeneInfo;

    #[test]
    fn the_shared_declaration_has_the_capabilities_a_figure_has() {
        let m = declare_figure(
            Manifest::new("x", "X", "1.0.0").gene(GeneInfo::real("a", "A", 0.0, 1.0)),
            fitness::DEFAULT_WEIGHTS,
        );
        assert_eq!(m.validate(), Ok(()));
        for c in [
            Capabilities::HEAD,
            Capabilities::SKELETON,
            Capabilities::DESCRIPTORS,
        ] {
            assert!(m.capabilities.contains(c), "{c:?}");
        }
        assert_eq!(m.descriptors.len(), behaviour::index::COUNT);
        assert_eq!(m.fitness.len(), term::COUNT);
        assert_eq!(m.genes.len(), 3);
        assert!(m.genes.iter().skip(1).all(|g| !g.doc.is_empty()));
    }
}

#[cfg(test)]
mod slot_tests {
    use super::*;
    use crate::{Limb, Ratio, Sine};
    use phenotype_api::{Declarations, FitnessInfo};

    /// A torso on two swinging legs, walked for two seconds.
    fn walked() -> Figure {
        let mut plan = Plan::new(Dim::Planar, 1.0);
        let torso = plan.add(Limb::new(None, 0.5, 0.0, 1.57)).unwrap();
        for phase in [0.0, 3.0] {
            let leg = Limb::new(None, 0.8, 0.0, -1.57).pitching(Sine::new(0.5, Ratio::One, phase));
            plan.add(leg).unwrap();
        }
        plan.set_head(plan.end_node(torso)).unwrap();
        let style = Style::new(Rgba::rgb(30, 60, 160), Bounds::new(-2.0, -0.5, 2.0, 2.5));
        let mut f = Figure::new(plan, Scan::default(), style).unwrap();
        for _ in 0..120 {
            f.step(1.0 / 60.0);
        }
        f
    }

    #[test]
    fn a_figure_in_slots_fills_the_slots_its_declarations_gave() {
        // A species term declared before the shared ones shifts them all by
        // one; the heading comes last.
        let mut d = Declarations::new();
        let own = d.term(FitnessInfo::reward("own", "Own", 1.0, ""));
        let _ = d.descriptor("own", "Own", "");
        let slots = FigureSlots::declare(&mut d, fitness::DEFAULT_WEIGHTS).with_front(&mut d, 1.0);
        assert_eq!(own.index(), 0);
        assert_eq!(slots.terms[term::TRAVEL].index(), 1);
        assert_eq!(slots.heading.map(Term::index), Some(term::ALL));
        assert_eq!(
            d.terms()[1 + term::FLIP].id.as_str(),
            fitness::IDS[term::FLIP]
        );
        assert_eq!(d.descriptors()[1].id.as_str(), behaviour::IDS[0]);

        let figure = walked().in_slots(slots);
        let values = figure.terms();
        assert!(values[term::TRAVEL] != 0.0 && values[term::HEAD_UP] != 0.0);
        let mut out = [-1.0; term::ALL + 1];
        figure.fitness(&mut out);
        assert_eq!(out[0], -1.0, "the species' own slot is left alone");
        assert_eq!(&out[1..], &values[..]);
        let mut descriptors = [-1.0; 5];
        figure.descriptor(&mut descriptors);
        assert_eq!(descriptors[0], -1.0);
        assert_eq!(&descriptors[1..], &figure.descriptors()[..]);
    }

    #[test]
    fn gait_terms_judged_from_a_travel_count_in_proportion_below_it() {
        let plain = walked().terms();
        let travel = plain[term::TRAVEL];
        assert!(travel > 0.0 && plain[term::FOOT_SLIP] > 0.0, "{plain:?}");
        // Judged from twice its travel: its gait terms count half.
        let judged = walked().gait_judged_from(2.0 * travel).terms();
        for t in 0..term::ALL {
            let gait = [term::FOOT_SLIP, term::DRAG, term::STEPPING, term::HEADING].contains(&t);
            let expected = if gait { plain[t] * 0.5 } else { plain[t] };
            assert!(
                (judged[t] - expected).abs() <= 1e-6 * plain[t].abs(),
                "term {t}"
            );
        }
        // Judged from less than its travel, or from nothing: in full.
        assert_eq!(walked().gait_judged_from(0.5 * travel).terms(), plain);
        assert_eq!(walked().gait_judged_from(0.0).terms(), plain);
        assert_eq!(walked().gait_judged_from(f32::NAN).terms(), plain);
    }

    #[test]
    fn a_figure_without_slots_fills_them_in_order_as_before() {
        let figure = walked();
        let mut out = [0.0; term::COUNT];
        figure.fitness(&mut out);
        assert_eq!(&out[..], &figure.terms()[..term::COUNT]);
        let mut d = Declarations::new();
        let slots = FigureSlots::declare(&mut d, fitness::DEFAULT_WEIGHTS);
        let mut named = [0.0; term::COUNT];
        walked().in_slots(slots).fitness(&mut named);
        assert_eq!(out, named);
    }
}
