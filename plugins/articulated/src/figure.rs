//! [`Figure`]: a body plan brought to life, the phenotype every articulated
//! species builds.
//!
//! It steps the physics at a fixed [`SUBSTEP`] whatever the host's step,
//! keeps the fitness measures and the gesture scorer up to date, and draws
//! itself (see [`crate::draw`]). A species only turns genes into a
//! [`Plan`], a [`Scan`] and a [`Style`].

use glam::{Quat, Vec3};
use phenotype_api::{
    Bounds, Capabilities, DrawList, Gesture, Joint, Manifest, Phenotype, Point3, Rgba, Rotation,
};

use crate::behaviour::{self, Behaviour};
use crate::fitness::{self, term, Tracker};
use crate::gait::Gait;
use crate::gesture::{GestureScorer, Scan};
use crate::physics::{Body, Params};
use crate::plan::{Dim, Plan};
use crate::skeleton::Rig;

/// The physics time step, seconds: two per host frame at 60 Hz.
pub const SUBSTEP: f32 = 1.0 / 120.0;

/// At most this many substeps per call to `step` (five simulated seconds),
/// so a huge `dt` cannot stall the host.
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
    start: Vec3,
    style: Style,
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
            camera_gain: 1.0 - libm::expf(-SUBSTEP / CAMERA_LAG),
            start,
            style,
            plan,
        })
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
        self.steps as f64 * f64::from(SUBSTEP)
    }

    /// Advances `dt` seconds in fixed substeps (the remainder carries over
    /// to the next call). Non-positive or non-finite `dt` does nothing.
    pub fn advance(&mut self, dt: f32) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        self.pending += dt.min(MAX_SUBSTEPS as f32 * SUBSTEP);
        let mut n = 0;
        while self.pending >= SUBSTEP * 0.999 && n < MAX_SUBSTEPS {
            self.substep();
            self.pending -= SUBSTEP;
            n += 1;
        }
        self.pending = self.pending.max(0.0);
    }

    fn substep(&mut self) {
        self.steps += 1;
        // The motor's clock, folded into one period: exact (the motion
        // repeats every period) and keeps sin's argument small forever.
        let period = f64::from(self.plan.period());
        let t = (self.time() % period) as f32;
        self.body.step(&self.plan, t, SUBSTEP, &self.params);
        if self.plan.dim() == Dim::Planar {
            let x = self.body.position().x;
            self.camera += (x - self.camera) * self.camera_gain;
            self.camera = self.camera.clamp(x - CAMERA_SLACK, x + CAMERA_SLACK);
        }
        let head = self.head_world();
        self.tracker.observe(
            self.body.position(),
            self.body.angular_velocity(),
            head,
            SUBSTEP,
        );
        self.behaviour.observe(self.body.nodes(), SUBSTEP);
        self.gait
            .observe(self.body.nodes(), self.body.position(), SUBSTEP);
        let view = self.to_view(head);
        self.scorer.observe(point(view), SUBSTEP);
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
        for (slot, v) in terms.iter_mut().zip(self.terms()) {
            *slot = v;
        }
    }

    fn head(&self) -> Option<Point3> {
        Some(point(self.head_view()))
    }

    fn set_gesture(&mut self, gesture: &Gesture) {
        self.scorer.set(gesture);
    }

    fn descriptor(&self, out: &mut [f32]) {
        for (slot, v) in out.iter_mut().zip(self.descriptors()) {
            *slot = v;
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
