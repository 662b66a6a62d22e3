//! # Bouncing balls
//!
//! Balls in a room under gravity, with the thesis' "simple physics
//! constraints determining their motions, and some autonomy: they can jump in
//! a variety of ways" (section 4). The physics is a ballistic flight, a bounce
//! that keeps a fraction of the speed (elasticity), friction that brakes the
//! horizontal motion on the floor, and elastic collisions between balls. The
//! autonomy is a jump: the genes say when a ball jumps (on a timer, on every
//! landing, at the top of a hop, once it has settled, at random moments), how
//! high and which way (straight up, or at an angle always the same way,
//! alternating, at random, or back toward the middle).
//!
//! The room has walls and a ceiling, and balls bounce off them: a ball that
//! travels sideways stays in view, turning back at each wall. The `distance`
//! fitness therefore accumulates horizontal displacement (`|Δx|` every step),
//! not net progress, so a ball racing back and forth between the walls scores
//! as far as one on an endless floor would.
//!
//! Nothing allocates once built: every ball, with its trail, lives in a
//! fixed array inside the phenotype.

#![warn(missing_docs)]

use std::f32::consts::{PI, TAU};

use phenotype_api::{
    export_species, Bounds, Capabilities, Declared, Descriptor, DrawList, FitnessInfo, Gene,
    GeneInfo, Genes, Manifest, Phenotype, Point3, Rgba, Rng, Species, Term, View,
};

/// The picture space, in metres, y up: the floor is y = 0, the walls'
/// inner faces are at x = ±[`WALL`], the ceiling's at y = [`CEILING`].
pub const BOUNDS: Bounds = Bounds::new(-2.0, -0.25, 2.0, 3.2);

/// Inner face of each side wall.
pub const WALL: f32 = 1.85;

/// Underside of the ceiling.
pub const CEILING: f32 = 3.05;

/// Earth's gravity, m/s²; the `gravity` gene scales it.
pub const EARTH_GRAVITY: f32 = 9.81;

/// The most balls a phenotype has.
pub const MAX_BALLS: usize = 6;

/// The longest trail, in samples (one sample every [`TRAIL_EVERY`] steps).
pub const MAX_TRAIL: usize = 40;

/// A trail sample is taken every this many steps.
pub const TRAIL_EVERY: u32 = 2;

/// The height fitness is the mean height of the balls' bottoms over the
/// floor divided by this (metres): a ball that always hops to its highest
/// (1.6 m) averages about 2/3 of it, near 0.7; one bouncing off the ceiling
/// comes close to 1.
pub const HEIGHT_SCALE: f32 = 1.5;

/// The distance fitness is the mean horizontal speed (accumulated `|Δx|` per
/// ball per second) divided by this (m/s): a ball racing wall to wall at the
/// top speed a jump gives (5 m/s) scores about 1.2, a random room about 0.2.
pub const SPEED_SCALE: f32 = 4.0;

/// A ball whose bottom is more than this over the floor (metres) counts as
/// airborne for the `airborne` descriptor: above the floor's own jitter.
pub const AIRBORNE: f32 = 0.01;

/// The `tempo` descriptor is `r / (r + TEMPO_HALF)`, `r` the landings per
/// ball per second: a ball landing one and a half times a second, about the
/// median random room, scores 1/2.
pub const TEMPO_HALF: f32 = 1.5;

/// Fastest horizontal speed a jump or a collision leaves a ball with, m/s.
const MAX_VX: f32 = 5.0;

/// Fastest vertical speed, m/s: a safety net, well above any jump.
const MAX_VY: f32 = 12.0;

/// Below this bounce speed (at Earth's gravity, m/s; scaled by √g) a ball
/// stops bouncing and rests on the floor.
const REST_SPEED: f32 = 0.5;

/// Seconds the squash of an impact takes to spring back.
const SQUASH_TIME: f32 = 0.12;

/// Points of each drawn ellipse.
const ELLIPSE_POINTS: usize = 20;

/// Every gene, fitness term and behaviour descriptor of the species, by
/// name: each is declared once, in [`SLOTS`], and the manifest lists them
/// in that order, so a handle is its slot.
pub struct Slots {
    /// Number of balls.
    pub balls: Gene<i32>,
    /// Ball radius.
    pub size: Gene<f32>,
    /// How much the balls' radii differ.
    pub size_spread: Gene<f32>,
    /// Hue of the first ball.
    pub hue: Gene<f32>,
    /// How far the other balls' hues step from it.
    pub hue_spread: Gene<f32>,
    /// Fraction of the speed kept at a bounce.
    pub elasticity: Gene<f32>,
    /// Floor friction.
    pub friction: Gene<f32>,
    /// Strength of gravity.
    pub gravity: Gene<f32>,
    /// When a ball jumps: see [`crate::trigger`].
    pub trigger: Gene<usize>,
    /// How high a jump goes.
    pub power: Gene<f32>,
    /// Seconds between timed jumps.
    pub period: Gene<f32>,
    /// Angle of a jump from the vertical.
    pub angle: Gene<f32>,
    /// Which way an angled jump goes: see [`crate::side`].
    pub side: Gene<usize>,
    /// How much the balls are out of step with each other.
    pub stagger: Gene<f32>,
    /// Squash and stretch of the drawing.
    pub squash: Gene<f32>,
    /// Length of the trail.
    pub trail: Gene<i32>,
    /// The `height` fitness term.
    pub height: Term,
    /// The `distance` fitness term.
    pub distance: Term,
    /// The `airborne` behaviour descriptor.
    pub airborne: Descriptor,
    /// The `sideways` behaviour descriptor.
    pub sideways: Descriptor,
    /// The `tempo` behaviour descriptor.
    pub tempo: Descriptor,
}

/// Number of genes.
pub const GENES: usize = 16;

/// When a ball jumps (the `trigger` gene).
pub mod trigger {
    /// Every `period` seconds, on the floor or (once per flight) in the air.
    pub const TIMER: usize = 0;
    /// On every landing, pushing off as it bounces.
    pub const LANDING: usize = 1;
    /// A small hop off the floor, then a full jump at the top of each flight.
    pub const APEX: usize = 2;
    /// Once its bounces have died out and it has rested a quarter period.
    pub const SETTLED: usize = 3;
    /// At random moments, `period` seconds apart on average.
    pub const RANDOM: usize = 4;
    /// Number of triggers.
    pub const COUNT: usize = 5;
}

/// Which way an angled jump goes (the `side` gene).
pub mod side {
    /// On in the direction it is already moving (a wall turns it back).
    pub const ONWARD: usize = 0;
    /// Left, right, left, right.
    pub const ALTERNATE: usize = 1;
    /// Left or right at random.
    pub const RANDOM: usize = 2;
    /// Back toward the middle of the room.
    pub const CENTRE: usize = 3;
    /// Number of side rules.
    pub const COUNT: usize = 4;
}

/// The declarations, in genome (and slot) order: the one place each
/// gene's range and unit are written (see [`Slots`]).
pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    balls: d.gene(GeneInfo::integer("balls", "Balls", 1, MAX_BALLS as i32).doc("How many balls")),
    size: d.gene(
        GeneInfo::real("size", "Size", 0.06, 0.2)
            .unit("m")
            .doc("Mean ball radius"),
    ),
    size_spread: d.gene(GeneInfo::real("size-spread", "Size spread", 0.0, 0.5).doc(
        "How much the balls' radii differ, as a fraction of the mean either way (0: all alike)",
    )),
    hue: d.gene(
        GeneInfo::cyclic("hue", "Hue", 0.0, 1.0)
            .doc("Colour of the first ball, as a share of the way round the colour wheel"),
    ),
    hue_spread: d.gene(
        GeneInfo::real("hue-spread", "Hue spread", 0.0, 0.3).doc(
            "Hue step from each ball to the next, as a share of the colour wheel (0: all alike)",
        ),
    ),
    elasticity: d.gene(
        GeneInfo::real("elasticity", "Elasticity", 0.2, 0.92)
            .doc("Fraction of its speed a ball keeps at a bounce: low is dead, high a superball"),
    ),
    friction: d
        .gene(GeneInfo::real("friction", "Friction", 0.0, 1.0).doc(
            "Floor friction, from ice (0) to sticky (1): brakes sideways motion on the floor",
        )),
    gravity: d.gene(
        GeneInfo::real("gravity", "Gravity", 0.4, 1.6)
            .unit("g")
            .doc("Strength of gravity: low is floaty and slow, high heavy and quick"),
    ),
    trigger: d.gene(
        GeneInfo::choice(
            "trigger",
            "Trigger",
            &["timer", "landing", "apex", "settled", "random"],
        )
        .doc(
            "When a ball jumps: on a timer, on every landing, at the top of each hop, once \
             settled, or at random",
        ),
    ),
    power: d.gene(
        GeneInfo::real("power", "Power", 0.05, 1.6)
            .unit("m")
            .doc("How high a jump from rest rises, whatever the gravity"),
    ),
    period: d.gene(
        GeneInfo::real("period", "Period", 0.3, 3.0)
            .unit("s")
            .doc("Seconds between timed jumps (the mean, for random ones)"),
    ),
    // Not an angle gene: -10 and 60 degrees are far apart in meaning,
    // so mutation must not wrap from one to the other.
    angle: d.gene(GeneInfo::real("angle", "Angle", -10.0, 60.0).unit("°").doc(
        "Jump angle from straight up; below 0° a jump is vertical, so vertical jumpers \
         are common",
    )),
    side: d.gene(
        GeneInfo::choice("side", "Side", &["onward", "alternate", "random", "centre"])
            .doc("Which way angled jumps go: onward, alternating, at random or back to the middle"),
    ),
    stagger: d.gene(
        GeneInfo::real("stagger", "Stagger", 0.0, 1.0)
            .doc("0: the balls start and jump together; 1: evenly out of step"),
    ),
    squash: d.gene(
        GeneInfo::real("squash", "Squash", 0.0, 1.0)
            .doc("Squash on impact and stretch in flight, from rigid (0) to rubbery (1)"),
    ),
    trail: d.gene(
        GeneInfo::integer("trail", "Trail", 0, MAX_TRAIL as i32)
            .doc("Length of the trail each ball leaves, in samples (0: none)"),
    ),
    height: d.term(FitnessInfo::reward(
        "height",
        "Height",
        1.0,
        "Mean height of the balls' bottoms over the floor during the evaluation, / 1.5 m",
    )),
    distance: d.term(FitnessInfo::reward(
        "distance",
        "Distance",
        1.0,
        "Horizontal travel (every sideways movement, either way) per ball per second, \
         / 4 m/s",
    )),
    airborne: d.descriptor(
        "airborne",
        "Airborne",
        "Share of the time the balls spent off the floor: 0 resting or rolling, 1 always \
         in flight",
    ),
    sideways: d.descriptor(
        "sideways",
        "Sideways",
        "Share of the balls' movement that was horizontal: 0 straight up and down, 1 \
         rolling or sliding",
    ),
    tempo: d.descriptor(
        "tempo",
        "Tempo",
        "How often the balls land: 0 never, 1/2 one and a half times a second, towards 1 \
         a rapid patter of hops",
    ),
});

/// The bouncing balls species.
pub struct Balls;

/// What the genes describe, scaled to physical units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallParams {
    /// Number of balls, 1 to [`MAX_BALLS`].
    pub count: usize,
    /// Mean radius, metres.
    pub radius: f32,
    /// Relative spread of the radii either way (0: all equal).
    pub size_spread: f32,
    /// Hue of the first ball, in turns of the colour wheel.
    pub hue: f32,
    /// Hue step from one ball to the next.
    pub hue_spread: f32,
    /// Coefficient of restitution at the floor, walls, ceiling and between balls.
    pub elasticity: f32,
    /// Floor friction, from 0 (ice) up to 1 (sticky).
    pub friction: f32,
    /// Gravity, m/s².
    pub gravity: f32,
    /// One of [`trigger`].
    pub trigger: usize,
    /// How high a jump from rest would rise, metres.
    pub jump_height: f32,
    /// Seconds between timed jumps (mean for random ones).
    pub period: f32,
    /// Jump angle from the vertical, radians.
    pub angle: f32,
    /// One of [`side`].
    pub side: usize,
    /// 0: the balls start and jump together; 1: evenly out of step.
    pub stagger: f32,
    /// Squash and stretch of the drawing, from 0 (rigid) up to 1 (rubbery).
    pub squash: f32,
    /// Trail length in samples, at most [`MAX_TRAIL`].
    pub trail: usize,
}

impl BallParams {
    /// Reads a genome, each gene in the units [`Balls::manifest`] declares.
    pub fn from_genes(genes: &Genes<'_>) -> Self {
        // The angle gene spans -10 to 60 degrees and everything below 0 is
        // exactly vertical, so straight-up jumpers are common, not a
        // measure-zero accident. Degrees to radians as `* PI / 180`, the
        // arithmetic of the 0.1 API, so stored genes jump exactly as before.
        let angle = genes.get(SLOTS.angle).max(0.0) * PI / 180.0;
        Self {
            count: genes.get(SLOTS.balls) as usize,
            radius: genes.get(SLOTS.size),
            size_spread: genes.get(SLOTS.size_spread),
            hue: genes.get(SLOTS.hue),
            hue_spread: genes.get(SLOTS.hue_spread),
            elasticity: genes.get(SLOTS.elasticity),
            friction: genes.get(SLOTS.friction),
            gravity: EARTH_GRAVITY * genes.get(SLOTS.gravity),
            trigger: genes.get(SLOTS.trigger),
            jump_height: genes.get(SLOTS.power),
            period: genes.get(SLOTS.period),
            angle,
            side: genes.get(SLOTS.side),
            stagger: genes.get(SLOTS.stagger),
            squash: genes.get(SLOTS.squash),
            trail: genes.get(SLOTS.trail) as usize,
        }
    }

    /// Take-off speed of a full jump, m/s: the speed that rises
    /// `jump_height` against gravity, so the height gene means the same under
    /// any gravity (which then sets only the tempo).
    pub fn jump_speed(&self) -> f32 {
        (2.0 * self.gravity * self.jump_height).sqrt()
    }
}

/// One ball's state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ball {
    pos: [f32; 2],
    vel: [f32; 2],
    radius: f32,
    /// Proportional to the area: collisions between balls use it.
    mass: f32,
    color: Rgba,
    light: Rgba,
    /// Seconds until the next timed or random jump.
    timer: f32,
    /// Seconds spent resting on the floor.
    rest: f32,
    /// One jump in the air is allowed per landing.
    air_jump: bool,
    /// Resting on the floor (no bounce left).
    grounded: bool,
    /// Last direction of an angled jump, ±1.
    side: f32,
    /// Strength of the last impact's squash, 0 to 1.
    squash: f32,
    /// Seconds since the last impact.
    since_impact: f32,
    /// Ring buffer of past centres.
    trail: [[f32; 2]; MAX_TRAIL],
    trail_head: usize,
    trail_len: usize,
}

impl Ball {
    const EMPTY: Ball = Ball {
        pos: [0.0, 1.0],
        vel: [0.0, 0.0],
        radius: 0.1,
        mass: 1.0,
        color: Rgba::BLACK,
        light: Rgba::WHITE,
        timer: 1.0,
        rest: 0.0,
        air_jump: true,
        grounded: false,
        side: 1.0,
        squash: 0.0,
        since_impact: SQUASH_TIME,
        trail: [[0.0, 1.0]; MAX_TRAIL],
        trail_head: 0,
        trail_len: 0,
    };
}

/// A room of bouncing balls.
#[derive(Debug, Clone)]
pub struct BallsPhenotype {
    params: BallParams,
    balls: [Ball; MAX_BALLS],
    rng: Rng,
    /// Simulated seconds so far.
    time: f32,
    /// Steps since the last trail sample.
    trail_tick: u32,
    /// ∫ mean bottom height dt, metre-seconds.
    height_integral: f64,
    /// Σ |Δx| over every step, summed over balls, metres.
    travel: f64,
    /// Σ |Δy| over every step, summed over balls, metres (the `sideways`
    /// descriptor weighs it against `travel`).
    rise: f64,
    /// ∫ share of the balls off the floor dt, seconds (the `airborne`
    /// descriptor).
    air_time: f64,
    /// Landings so far, summed over balls (the `tempo` descriptor).
    landings: u32,
    background: Rgba,
}

/// Keeps a drawn point inside the picture: a safety net for the squash of a
/// big ball against a wall, never reached by the simulation itself.
fn in_view(p: [f32; 2]) -> [f32; 2] {
    [
        p[0].clamp(BOUNDS.min_x, BOUNDS.max_x),
        p[1].clamp(BOUNDS.min_y, BOUNDS.max_y),
    ]
}

impl BallsPhenotype {
    /// Builds the room for `params`, placing the balls with `seed`.
    pub fn new(params: BallParams, seed: u64) -> Self {
        let mut rng = Rng::new(seed ^ 0xba11_5eed);
        let mut balls = [Ball::EMPTY; MAX_BALLS];
        let n = params.count.clamp(1, MAX_BALLS);
        // Out-of-step balls start at different heights; in-step ones together.
        let start_height = rng.range(0.6, 1.6);
        for (i, b) in balls.iter_mut().enumerate().take(n) {
            let spread = if n > 1 {
                i as f32 / (n - 1) as f32 * 2.0 - 1.0
            } else {
                0.0
            };
            b.radius = params.radius * (1.0 + params.size_spread * spread);
            b.mass = b.radius * b.radius;
            let lane = (WALL - b.radius) * 0.9;
            // Evenly spaced across the room, jittered a little.
            let x = if n > 1 {
                -lane + 2.0 * lane * i as f32 / (n - 1) as f32
            } else {
                0.0
            } + rng.range(-0.1, 0.1);
            let y = start_height + params.stagger * rng.range(-0.5, 1.0);
            b.pos = [x.clamp(-lane, lane), y.max(b.radius + 0.05)];
            b.vel = [rng.range(-0.3, 0.3), 0.0];
            let hue = params.hue + params.hue_spread * i as f32;
            b.color = Rgba::from_hsv(hue, 0.75, 0.9);
            b.light = Rgba::from_hsv(hue, 0.25, 1.0);
            b.side = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
            b.timer = 0.15 + params.period * params.stagger * i as f32 / n as f32;
            if params.trigger == trigger::RANDOM {
                b.timer = params.period * rng.range(0.1, 1.0);
            }
            b.trail = [b.pos; MAX_TRAIL];
        }
        Self {
            params,
            balls,
            rng,
            time: 0.0,
            trail_tick: 0,
            height_integral: 0.0,
            travel: 0.0,
            rise: 0.0,
            air_time: 0.0,
            landings: 0,
            background: Rgba::from_hsv(params.hue + 0.5, 0.12, 0.97),
        }
    }

    /// The scaled genes.
    pub fn params(&self) -> &BallParams {
        &self.params
    }

    /// Number of balls.
    pub fn count(&self) -> usize {
        self.params.count.clamp(1, MAX_BALLS)
    }

    /// Centre of ball `i`, metres (floor at y = 0).
    pub fn position(&self, i: usize) -> [f32; 2] {
        self.balls[i.min(MAX_BALLS - 1)].pos
    }

    /// Radius of ball `i`, metres.
    pub fn radius(&self, i: usize) -> f32 {
        self.balls[i.min(MAX_BALLS - 1)].radius
    }

    /// Mean height of the balls' bottoms over the floor, averaged over the
    /// time so far, divided by [`HEIGHT_SCALE`].
    pub fn height(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        (self.height_integral / f64::from(self.time) / f64::from(HEIGHT_SCALE)) as f32
    }

    /// Accumulated horizontal travel per ball per second (every `|Δx|`
    /// counts, whichever way), divided by [`SPEED_SCALE`].
    pub fn distance(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        let n = self.count() as f64;
        (self.travel / n / f64::from(self.time) / f64::from(SPEED_SCALE)) as f32
    }

    /// The `airborne` descriptor: the share of the time so far the balls
    /// spent off the floor, 0 (resting or rolling) to 1 (always in flight).
    pub fn airborne(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        (self.air_time / f64::from(self.time)).clamp(0.0, 1.0) as f32
    }

    /// The `sideways` descriptor: the share of the balls' movement that was
    /// horizontal, `Σ|Δx| / (Σ|Δx| + Σ|Δy|)`: 0 for pure vertical bouncing,
    /// 1 for pure rolling or sliding; 0 before anything moved.
    pub fn sideways(&self) -> f32 {
        let total = self.travel + self.rise;
        if total <= 0.0 {
            return 0.0;
        }
        (self.travel / total).clamp(0.0, 1.0) as f32
    }

    /// The `tempo` descriptor: landings per ball per second `r`, as
    /// `r / (r + TEMPO_HALF)`: 0 for balls that never come down (or never
    /// leave the floor), towards 1 for a rapid patter of little hops.
    pub fn tempo(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        let r = self.landings as f32 / self.count() as f32 / self.time;
        (r / (r + TEMPO_HALF)).clamp(0.0, 1.0)
    }

    /// Pushes ball `b` off: vertical speed at least the jump's, horizontal
    /// speed set by the angle and the side rule. `strength` scales the jump.
    fn jump(b: &mut Ball, p: &BallParams, rng: &mut Rng, strength: f32) {
        let v = p.jump_speed() * strength;
        if p.angle > 0.0 {
            let side = match p.side {
                side::ONWARD if b.vel[0].abs() > 0.05 => b.vel[0].signum(),
                side::ONWARD => b.side,
                side::ALTERNATE => -b.side,
                side::RANDOM if rng.unit() < 0.5 => -1.0,
                side::RANDOM => 1.0,
                _ if b.pos[0] > 0.0 => -1.0,
                _ => 1.0,
            };
            b.side = side;
            b.vel[0] = (side * v * p.angle.sin()).clamp(-MAX_VX, MAX_VX);
        }
        b.vel[1] = b.vel[1].max(v * p.angle.cos());
        if !b.grounded && b.pos[1] - b.radius > 0.01 {
            b.air_jump = false;
        }
        b.grounded = false;
        b.rest = 0.0;
    }

    /// Whether `b` may jump now: from the floor always, in the air once per
    /// landing.
    fn can_jump(b: &Ball) -> bool {
        b.grounded || b.pos[1] - b.radius <= 0.01 || b.air_jump
    }

    /// Timer, random and settled triggers, which fire between landings.
    fn autonomy(b: &mut Ball, p: &BallParams, rng: &mut Rng, dt: f32) {
        match p.trigger {
            trigger::TIMER | trigger::RANDOM => {
                b.timer -= dt;
                if b.timer <= 0.0 {
                    if Self::can_jump(b) {
                        Self::jump(b, p, rng, 1.0);
                        b.timer += if p.trigger == trigger::RANDOM {
                            p.period * rng.range(0.2, 1.8)
                        } else {
                            p.period
                        };
                        // Never let a backlog of missed jumps pile up.
                        b.timer = b.timer.max(0.05);
                    } else {
                        b.timer = 0.0;
                    }
                }
            }
            trigger::SETTLED if b.grounded => {
                b.rest += dt;
                if b.rest >= 0.25 * p.period {
                    Self::jump(b, p, rng, 1.0);
                }
            }
            trigger::APEX if b.grounded => Self::jump(b, p, rng, 0.4),
            _ => {}
        }
    }

    /// Floor, walls and ceiling; a landing may trigger a jump. Returns
    /// whether the ball landed (came down onto the floor from the air).
    fn constrain(b: &mut Ball, p: &BallParams, rng: &mut Rng, dt: f32) -> bool {
        let mut landed = false;
        let e = p.elasticity;
        let r = b.radius;
        if b.pos[0] < -WALL + r {
            b.pos[0] = -WALL + r;
            b.vel[0] = b.vel[0].abs() * e;
        } else if b.pos[0] > WALL - r {
            b.pos[0] = WALL - r;
            b.vel[0] = -b.vel[0].abs() * e;
        }
        if b.pos[1] > CEILING - r {
            b.pos[1] = CEILING - r;
            b.vel[1] = -b.vel[1].abs() * e;
        }
        if b.pos[1] < r {
            b.pos[1] = r;
            if b.vel[1] < 0.0 {
                let impact = -b.vel[1];
                let was_grounded = b.grounded;
                let rest_speed = REST_SPEED * (p.gravity / EARTH_GRAVITY).sqrt();
                b.vel[1] = impact * e;
                if b.vel[1] < rest_speed {
                    b.vel[1] = 0.0;
                    b.grounded = true;
                }
                if !was_grounded {
                    // A real landing, not the floor holding up a resting ball.
                    landed = true;
                    b.air_jump = true;
                    b.vel[0] *= 1.0 - 0.6 * p.friction;
                    b.squash = (impact / 6.0).min(1.0);
                    b.since_impact = 0.0;
                    if p.trigger == trigger::LANDING {
                        Self::jump(b, p, rng, 1.0);
                    }
                }
            }
        }
        if b.grounded {
            // Rolling friction: a sticky floor stops a ball within a second.
            b.vel[0] *= (-4.0 * p.friction * dt).exp();
        }
        landed
    }

    /// Elastic collisions between balls, by mass, with positional correction.
    fn collide(&mut self) {
        let n = self.count();
        let e = self.params.elasticity;
        for i in 0..n {
            for j in i + 1..n {
                let (left, right) = self.balls.split_at_mut(j);
                let (a, b) = (&mut left[i], &mut right[0]);
                let d = [b.pos[0] - a.pos[0], b.pos[1] - a.pos[1]];
                let dist2 = d[0] * d[0] + d[1] * d[1];
                let reach = a.radius + b.radius;
                if dist2 >= reach * reach || dist2 <= 1e-12 {
                    continue;
                }
                let dist = dist2.sqrt();
                let nrm = [d[0] / dist, d[1] / dist];
                let overlap = reach - dist;
                let total = a.mass + b.mass;
                let (wa, wb) = (b.mass / total, a.mass / total);
                a.pos[0] -= nrm[0] * overlap * wa;
                a.pos[1] -= nrm[1] * overlap * wa;
                b.pos[0] += nrm[0] * overlap * wb;
                b.pos[1] += nrm[1] * overlap * wb;
                let closing = (b.vel[0] - a.vel[0]) * nrm[0] + (b.vel[1] - a.vel[1]) * nrm[1];
                if closing < 0.0 {
                    let impulse = -(1.0 + e) * closing / (1.0 / a.mass + 1.0 / b.mass);
                    for (k, n) in nrm.iter().enumerate() {
                        a.vel[k] -= impulse / a.mass * n;
                        b.vel[k] += impulse / b.mass * n;
                    }
                    a.grounded = false;
                    b.grounded = false;
                }
            }
        }
    }

    /// Appends ball `b`'s body: an ellipse squashed on impact and stretched
    /// along its flight, and a highlight.
    fn draw_ball(&self, b: &Ball, out: &mut DrawList) {
        let r = b.radius;
        let squashing = b.since_impact < SQUASH_TIME;
        let (center, axis, k) = if squashing {
            let k = self.params.squash * 0.5 * b.squash * (1.0 - b.since_impact / SQUASH_TIME);
            // Wide and short, the bottom staying where the ball's bottom is.
            let tall = r / (1.0 + k);
            ([b.pos[0], b.pos[1] - r + tall], [1.0, 0.0], k)
        } else {
            let speed = (b.vel[0] * b.vel[0] + b.vel[1] * b.vel[1]).sqrt();
            let k = self.params.squash * 0.3 * (speed / 8.0).min(1.0);
            let axis = if speed > 1e-4 {
                [b.vel[0] / speed, b.vel[1] / speed]
            } else {
                [1.0, 0.0]
            };
            (b.pos, axis, k)
        };
        let (major, minor) = (r * (1.0 + k), r / (1.0 + k));
        let normal = [-axis[1], axis[0]];
        out.polygon(
            (0..ELLIPSE_POINTS).map(|i| {
                let t = i as f32 / ELLIPSE_POINTS as f32 * TAU;
                let (c, s) = (t.cos() * major, t.sin() * minor);
                in_view([
                    center[0] + axis[0] * c + normal[0] * s,
                    center[1] + axis[1] * c + normal[1] * s,
                ])
            }),
            b.color,
        );
        let h = minor.min(major);
        out.disc(
            in_view([center[0] - 0.35 * h, center[1] + 0.35 * h]),
            0.3 * h,
            b.light,
        );
    }
}

impl Species for Balls {
    type Phenotype = BallsPhenotype;

    fn manifest() -> Manifest {
        Manifest::new("balls", "Bouncing balls", "1.0.0")
            .explanation(
                "Balls bouncing in a room under gravity, with a will of their own: they jump. \
                 Physics sets the bounce (Elasticity is the fraction of speed a bounce keeps), \
                 the slide (Friction brakes them on the floor) and the tempo (Gravity, from \
                 floaty to heavy); the balls also knock each other about. Autonomy \
                 sets the jumps: Trigger says when (on a timer, on every landing, at the top of \
                 each hop, once the bounces have died out, or at random moments), Power how high \
                 (the same under any gravity), Period how often, Angle how far \
                 from straight up, and Side which way an angled jump goes (onward, alternating, \
                 random, or back to the middle). Balls, Size, Size spread, Hue, Hue spread, \
                 Stagger (jumping together or out of step), Squash (rubbery squash and stretch) \
                 and Trail make each room look its own. The room has walls and a ceiling that \
                 the balls bounce off, so they always stay in view. The height fitness rewards \
                 balls that spend their time high up (mean height of the balls' bottoms over the \
                 floor); the distance fitness rewards balls that cover ground sideways: it adds \
                 up every horizontal movement, either way, so running back and forth between the \
                 walls counts as travel.",
            )
            .declare(&SLOTS)
            // The first ball is the tracked point for the gesture tool.
            .capability(Capabilities::HEAD)
            .duration(8.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, seed: u64) -> Result<BallsPhenotype, String> {
        Ok(BallsPhenotype::new(BallParams::from_genes(genes), seed))
    }
}

impl Phenotype for BallsPhenotype {
    fn step(&mut self, dt: f32) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        // Long steps would tunnel through the floor; the host's are 1/60 s.
        let dt = dt.min(1.0 / 30.0);
        let n = self.count();
        let p = self.params;
        let mut x_before = [0.0f32; MAX_BALLS];
        let mut y_before = [0.0f32; MAX_BALLS];
        for ((b, x0), y0) in self
            .balls
            .iter_mut()
            .zip(&mut x_before)
            .zip(&mut y_before)
            .take(n)
        {
            *x0 = b.pos[0];
            *y0 = b.pos[1];
            Self::autonomy(b, &p, &mut self.rng, dt);
            let vy_before = b.vel[1];
            if !b.grounded {
                b.vel[1] -= p.gravity * dt;
            }
            // A little air drag keeps everything bounded.
            b.vel[0] = (b.vel[0] * (1.0 - 0.05 * dt)).clamp(-MAX_VX, MAX_VX);
            b.vel[1] = b.vel[1].clamp(-MAX_VY, MAX_VY);
            b.pos[0] += b.vel[0] * dt;
            b.pos[1] += b.vel[1] * dt;
            b.since_impact += dt;
            if p.trigger == trigger::APEX
                && vy_before > 0.0
                && b.vel[1] <= 0.0
                && b.air_jump
                && b.pos[1] - b.radius > 0.02
            {
                Self::jump(b, &p, &mut self.rng, 1.0);
            }
        }
        self.collide();
        self.trail_tick += 1;
        let sample = self.trail_tick >= TRAIL_EVERY;
        if sample {
            self.trail_tick = 0;
        }
        let mut height = 0.0f64;
        let mut travel = 0.0f64;
        let mut rise = 0.0f64;
        let mut aloft = 0usize;
        for ((b, x0), y0) in self.balls.iter_mut().zip(&x_before).zip(&y_before).take(n) {
            if Self::constrain(b, &p, &mut self.rng, dt) {
                self.landings += 1;
            }
            let bottom = b.pos[1] - b.radius;
            height += f64::from(bottom.max(0.0));
            travel += f64::from((b.pos[0] - x0).abs());
            rise += f64::from((b.pos[1] - y0).abs());
            if bottom > AIRBORNE {
                aloft += 1;
            }
            if sample {
                b.trail_head = (b.trail_head + 1) % MAX_TRAIL;
                b.trail[b.trail_head] = b.pos;
                b.trail_len = (b.trail_len + 1).min(MAX_TRAIL);
            }
        }
        self.height_integral += height / n as f64 * f64::from(dt);
        self.travel += travel;
        self.rise += rise;

        self.air_time += aloft as f64 / n as f64 * f64::from(dt);
        self.time += dt;
    }

    fn draw(&self, out: &mut DrawList) {
        let p = &self.params;
        // The room: back wall, floor, side walls, ceiling.
        out.rect(
            [BOUNDS.min_x, 0.0],
            [BOUNDS.max_x, BOUNDS.max_y],
            self.background,
        );
        let wall = Rgba::rgb(120, 112, 104);
        out.rect([BOUNDS.min_x, BOUNDS.min_y], [BOUNDS.max_x, 0.0], wall);
        out.rect([BOUNDS.min_x, 0.0], [-WALL, BOUNDS.max_y], wall);
        out.rect([WALL, 0.0], [BOUNDS.max_x, BOUNDS.max_y], wall);
        out.rect([-WALL, CEILING], [WALL, BOUNDS.max_y], wall);
        let balls = &self.balls[..self.count()];
        // Shadows shrink and fade as a ball rises.
        for b in balls {
            let lift = ((b.pos[1] - b.radius) / 2.0).clamp(0.0, 1.0);
            let w = b.radius * (1.1 - 0.6 * lift);
            let h = 0.03;
            let shade = Rgba::new(40, 30, 20, (110.0 * (1.0 - 0.7 * lift)) as u8);
            out.polygon(
                (0..ELLIPSE_POINTS).map(|i| {
                    let t = i as f32 / ELLIPSE_POINTS as f32 * TAU;
                    in_view([b.pos[0] + w * t.cos(), h * t.sin()])
                }),
                shade,
            );
        }
        if p.trail > 1 {
            for b in balls {
                let len = b.trail_len.min(p.trail);
                if len < 2 {
                    continue;
                }
                let c = b.color;
                let start = b.trail_head + MAX_TRAIL + 1 - len;
                out.polyline(
                    (0..len).map(|k| b.trail[(start + k) % MAX_TRAIL]),
                    Rgba::new(c.r, c.g, c.b, 110),
                    0.25 * b.radius,
                );
            }
        }
        for b in balls {
            self.draw_ball(b, out);
        }
    }

    fn fitness(&self, terms: &mut [f32]) {
        terms[SLOTS.height] = self.height();
        terms[SLOTS.distance] = self.distance();
    }

    fn descriptor(&self, out: &mut [f32]) {
        out[SLOTS.airborne] = self.airborne();
        out[SLOTS.sideways] = self.sideways();
        out[SLOTS.tempo] = self.tempo();
    }

    fn head(&self) -> Option<Point3> {
        let b = &self.balls[0];
        Some(Point3::new(b.pos[0], b.pos[1], 0.0))
    }
}

export_species!(Balls);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::{testing, Rng};

    /// Mid-range genes with some set: `(gene index, value)`.
    fn genes_with(set: &[(usize, f32)]) -> Vec<f32> {
        let mut g = vec![0.5; GENES];
        for &(i, v) in set {
            g[i] = v;
        }
        g
    }

    /// The gene value that picks choice `k` of `n`.
    fn choice(k: usize, n: usize) -> f32 {
        (k as f32 + 0.5) / n as f32
    }

    fn run_terms(genes: &[f32], seed: u64, seconds: f32) -> Vec<f32> {
        let mut p = testing::build::<Balls>(genes, seed);
        testing::run(&mut p, seconds);
        testing::fitness(&p, 2)
    }

    /// Mean of the terms over a few seeds, to smooth out the start.
    fn mean_terms(genes: &[f32], seconds: f32) -> [f32; 2] {
        let seeds = 6;
        let mut sum = [0.0; 2];
        for s in 0..seeds {
            let t = run_terms(genes, s, seconds);
            sum[0] += t[0] / seeds as f32;
            sum[1] += t[1] / seeds as f32;
        }
        sum
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Balls::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "balls");
        assert_eq!(m.genes.len(), GENES);
        assert_eq!(m.gene_index("trigger"), Some(SLOTS.trigger.index()));
        assert_eq!(m.gene_index("power"), Some(SLOTS.power.index()));
        assert_eq!(m.gene_index("trail"), Some(SLOTS.trail.index()));
        assert_eq!(m.genes[SLOTS.trigger.index()].choices.len(), trigger::COUNT);
        assert_eq!(m.genes[SLOTS.side.index()].choices.len(), side::COUNT);
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, ["height", "distance"]);
        assert!(m.fitness.iter().all(|f| f.sense.sign() == Some(1.0)));
        assert_eq!(m.view.bounds, BOUNDS);
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Balls>(30, 10.0), Ok(()));
    }

    #[test]
    fn every_genome_stays_in_the_room_and_in_view() {
        let mut rng = Rng::new(3);
        let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
        genomes.extend((0..120).map(|_| testing::random_genes(&mut rng, GENES)));
        // Every trigger with the strongest, most elastic, floatiest jumps.
        for t in 0..trigger::COUNT {
            genomes.push(genes_with(&[
                (SLOTS.trigger.index(), choice(t, trigger::COUNT)),
                (SLOTS.power.index(), 1.0),
                (SLOTS.elasticity.index(), 1.0),
                (SLOTS.gravity.index(), 0.0),
                (SLOTS.friction.index(), 0.0),
                (SLOTS.angle.index(), 1.0),
                (SLOTS.balls.index(), 1.0),
                (SLOTS.size.index(), 1.0),
                (SLOTS.size_spread.index(), 1.0),
                (SLOTS.squash.index(), 1.0),
            ]));
        }
        let eps = 1e-4;
        for (k, g) in genomes.iter().enumerate() {
            let mut p = testing::build::<Balls>(g, k as u64);
            for frame in 0..60 {
                testing::run(&mut p, 0.2);
                for i in 0..p.count() {
                    let [x, y] = p.position(i);
                    let r = p.radius(i);
                    assert!(x.is_finite() && y.is_finite(), "{g:?}");
                    assert!(x.abs() <= WALL - r + eps, "ball {i} at x {x}, {g:?}");
                    assert!(y >= r - eps && y <= CEILING - r + eps, "y {y}, {g:?}");
                }
                let out = testing::draw(&p);
                for q in out.points() {
                    assert!(
                        q.is_finite() && BOUNDS.contains(q.x, q.y),
                        "frame {frame}: {q:?} {g:?}"
                    );
                }
                for c in out.commands() {
                    assert!(c.size.is_finite() && c.size >= 0.0 && c.width.is_finite());
                }
                let t = testing::fitness(&p, 2);
                assert!(t.iter().all(|v| v.is_finite() && *v >= 0.0), "{t:?}");
                assert!(t[0] <= 2.0 && t[1] <= MAX_VX / SPEED_SCALE, "{t:?}");
            }
        }
    }

    #[test]
    fn harder_jumps_score_more_height_whatever_the_trigger() {
        for t in 0..trigger::COUNT {
            let genes = |power: f32| {
                genes_with(&[
                    (SLOTS.trigger.index(), choice(t, trigger::COUNT)),
                    (SLOTS.power.index(), power),
                    (SLOTS.angle.index(), 0.0),
                    (SLOTS.elasticity.index(), 0.3),
                    (SLOTS.period.index(), 0.2),
                ])
            };
            let soft = mean_terms(&genes(0.1), 10.0)[0];
            let hard = mean_terms(&genes(0.9), 10.0)[0];
            assert!(hard > soft * 1.5 + 0.05, "trigger {t}: {soft} vs {hard}");
        }
    }

    #[test]
    fn height_is_the_mean_bottom_height_over_time() {
        let g = genes_with(&[
            (SLOTS.balls.index(), 0.6),
            (SLOTS.trigger.index(), choice(1, 5)),
        ]);
        let mut p = testing::build::<Balls>(&g, 5);
        let mut sum = 0.0f64;
        let steps = 300;
        for _ in 0..steps {
            p.step(testing::DT);
            let n = p.count();
            let mean: f32 = (0..n).map(|i| p.position(i)[1] - p.radius(i)).sum::<f32>() / n as f32;
            sum += f64::from(mean);
        }
        let expected = (sum / steps as f64) as f32 / HEIGHT_SCALE;
        assert!((p.height() - expected).abs() < 1e-3, "{}", p.height());
        assert_eq!(testing::fitness(&p, 2)[SLOTS.height.index()], p.height());
        // A single dead ball dropped onto a sticky floor ends up resting at 0.
        let dead = genes_with(&[
            (SLOTS.balls.index(), 0.0),
            (SLOTS.elasticity.index(), 0.0),
            (SLOTS.trigger.index(), choice(trigger::TIMER, 5)),
            (SLOTS.period.index(), 1.0),
            (SLOTS.power.index(), 0.0),
        ]);
        let mut q = testing::build::<Balls>(&dead, 1);
        testing::run(&mut q, 60.0);
        assert!(q.height() < 0.03, "{}", q.height());
    }

    #[test]
    fn distance_accumulates_sideways_travel_either_way() {
        let g = genes_with(&[
            (SLOTS.angle.index(), 1.0),
            (SLOTS.side.index(), choice(side::ALTERNATE, side::COUNT)),
            (SLOTS.trigger.index(), choice(trigger::LANDING, 5)),
        ]);
        let mut p = testing::build::<Balls>(&g, 9);
        let n = p.count();
        let mut travel = 0.0f64;
        let mut net = 0.0f64;
        let steps = 600;
        for _ in 0..steps {
            let before: Vec<f32> = (0..n).map(|i| p.position(i)[0]).collect();
            p.step(testing::DT);
            for (i, x0) in before.iter().enumerate() {
                let dx = f64::from(p.position(i)[0] - x0);
                travel += dx.abs();
                net += dx;
            }
        }
        let seconds = steps as f64 * f64::from(testing::DT);
        let expected = (travel / n as f64 / seconds) as f32 / SPEED_SCALE;
        assert!((p.distance() - expected).abs() < 1e-3, "{}", p.distance());
        // Alternating hops go back and forth: travel counts, net progress would not.
        assert!(travel > 5.0 * net.abs(), "{travel} vs {net}");
        assert!(p.distance() > 0.2, "{}", p.distance());
        assert_eq!(
            testing::fitness(&p, 2)[SLOTS.distance.index()],
            p.distance()
        );
    }

    #[test]
    fn angled_slippery_jumpers_travel_further_than_vertical_ones() {
        let genes = |angle: f32| {
            genes_with(&[
                (SLOTS.angle.index(), angle),
                (SLOTS.friction.index(), 0.1),
                (SLOTS.side.index(), choice(side::ONWARD, side::COUNT)),
                (SLOTS.trigger.index(), choice(trigger::TIMER, 5)),
                (SLOTS.period.index(), 0.2),
            ])
        };
        let vertical = mean_terms(&genes(0.0), 10.0)[1];
        let angled = mean_terms(&genes(1.0), 10.0)[1];
        assert!(angled > 3.0 * vertical + 0.1, "{vertical} vs {angled}");
    }

    #[test]
    fn descriptors_are_in_range_differ_and_mean_what_they_say() {
        let m = Balls::manifest();
        let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
        assert_eq!(ids, ["airborne", "sideways", "tempo"]);
        assert!(m.capabilities.contains(Capabilities::DESCRIPTORS));
        assert!(m.capabilities.contains(Capabilities::HEAD));
        let describe = |g: &[f32], seed: u64| {
            let mut p = testing::build::<Balls>(g, seed);
            testing::run(&mut p, 8.0);
            let mut out = [0.0; 3];
            p.descriptor(&mut out);
            out
        };
        let mut rng = Rng::new(23);
        let found: Vec<[f32; 3]> = (0..6)
            .map(|k| describe(&testing::random_genes(&mut rng, GENES), k))
            .collect();
        // Every descriptor tells random rooms apart.
        let spread = testing::descriptor_spread(&found).unwrap_or_else(|e| panic!("{e}"));
        for (i, s) in spread.iter().enumerate() {
            assert!(*s > 0.1, "descriptor {i}: {found:?}");
        }
        // Straight-up jumpers move vertically, slippery angled ones sideways.
        let jumper = |angle: f32| {
            genes_with(&[
                (SLOTS.angle.index(), angle),
                (SLOTS.friction.index(), 0.1),
                (
                    SLOTS.trigger.index(),
                    choice(trigger::TIMER, trigger::COUNT),
                ),
                (SLOTS.period.index(), 0.2),
            ])
        };
        let [_, vertical, _] = describe(&jumper(0.0), 1);
        let [_, angled, _] = describe(&jumper(1.0), 1);
        assert!(
            vertical < 0.2 && angled > vertical + 0.4,
            "{vertical} vs {angled}"
        );
        // A dead ball with the weakest jump, once every three seconds (the
        // longest period): seldom aloft, a slow tempo.
        let dead = genes_with(&[
            (SLOTS.balls.index(), 0.0),
            (SLOTS.elasticity.index(), 0.0),
            (SLOTS.power.index(), 0.0),
            (
                SLOTS.trigger.index(),
                choice(trigger::TIMER, trigger::COUNT),
            ),
            (SLOTS.period.index(), 1.0),
        ]);
        let mut p = testing::build::<Balls>(&dead, 1);
        testing::run(&mut p, 60.0);
        assert!(p.airborne() < 0.2, "{}", p.airborne());
        assert!(p.tempo() < 0.3, "{}", p.tempo());
    }

    #[test]
    fn random_rooms_look_different() {
        let mut rng = Rng::new(11);
        let pictures: Vec<_> = (0..4)
            .map(|k| {
                let g = testing::random_genes(&mut rng, GENES);
                let mut p = testing::build::<Balls>(&g, k);
                testing::run(&mut p, 2.0);
                testing::draw(&p)
            })
            .collect();
        for i in 0..4 {
            for j in i + 1..4 {
                let a = &pictures[i];
                let b = &pictures[j];
                // Different colours or a different number of primitives.
                let colours =
                    |l: &DrawList| l.commands().iter().map(|c| c.color).collect::<Vec<_>>();
                assert_ne!(colours(a), colours(b), "rooms {i} and {j}");
            }
        }
    }
}
