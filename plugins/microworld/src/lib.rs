//! # Animal microworld
//!
//! A Logo-like turtle in a small world of food and predators, after the
//! thesis' "Animal Microworlds consisting of Logo-like turtles, bits of food,
//! and predators: behaviors in the population of turtles can evolve for
//! better eating and to avoid being eaten" (section 4).
//!
//! The turtle walks forward at its own speed and steers: it turns toward the
//! nearest bit of food it can smell inside its field of view, away from the
//! nearest predator it notices, and wanders a little at random, never turning
//! faster than its turning rate. Every one of those is a gene. It also draws
//! with its pen, as a Logo turtle does, so its path stays on the sand.
//!
//! The world is the same for the same seed: where food appears (the sequence
//! of food positions comes from its own random stream, whatever the turtle
//! does), where the predators start and how they wander. Predators patrol
//! slowly and chase the turtle once it is within their sight; a catch counts
//! against the turtle, which is held in the jaws for [`HOLD`] seconds (no
//! walking, no eating: being caught costs food too, so the two fitness terms
//! pull the same way) and then respawns away from the predators while the
//! catcher rests. Food respawns as soon as it is eaten, so there is always
//! some to find.
//!
//! The arena wraps around (a torus): what leaves one edge comes back at the
//! other, and distances are measured the short way round. The choice is
//! deliberate: with walls, a predator could pin any turtle in a corner, and
//! how well a turtle flees would matter less than where it happened to be.

#![warn(missing_docs)]

use std::f32::consts::{PI, TAU};

use phenotype_api::{
    export_species, Bounds, Capabilities, Declared, Descriptor, DrawList, FitnessInfo, Gene,
    GeneInfo, Genes, Manifest, Phenotype, Point3, Rgba, Rng, Species, Term, View,
};

/// The arena spans `[-HALF, HALF]` on both axes and wraps around.
pub const HALF: f32 = 1.0;

/// The picture: the arena and a margin, so a turtle or predator straddling
/// an edge is drawn whole.
pub const BOUNDS: Bounds = Bounds::new(-1.1, -1.1, 1.1, 1.1);

/// Bits of food in the world at any time.
pub const FOOD_COUNT: usize = 12;

/// Radius of a bit of food.
pub const FOOD_RADIUS: f32 = 0.022;

/// Number of predators.
pub const PREDATORS: usize = 4;

/// Radius of a predator's body; a catch is a touch of bodies.
pub const PREDATOR_RADIUS: f32 = 0.05;

/// How far a predator sees the turtle (all round).
pub const PREDATOR_SIGHT: f32 = 0.55;

/// A predator's chasing speed, arena units per second (each predator
/// differs by up to ±8%).
pub const CHASE_SPEED: f32 = 0.38;

/// A predator's patrolling speed.
pub const PATROL_SPEED: f32 = 0.13;

/// How fast a predator turns, radians per second.
pub const PREDATOR_TURN: f32 = 2.4;

/// Seconds a caught turtle is held in the predator's jaws (it neither moves
/// nor eats) before it respawns: being caught costs feeding time too.
pub const HOLD: f32 = 2.0;

/// Seconds a predator rests after letting a turtle go.
pub const PREDATOR_REST: f32 = 1.5;

/// Seconds after respawning during which the turtle cannot be caught.
pub const GRACE: f32 = 1.0;

/// The `food` fitness is bits eaten per second divided by this: a fast
/// turtle that homes in on food eats about one and a half bits a second and
/// scores near 1; random turtles average about a quarter.
pub const FOOD_RATE_SCALE: f32 = 1.5;

/// The `eaten` fitness is catches per second divided by this: one catch
/// every ten seconds scores 1, about what a random turtle gets.
pub const CATCH_RATE_SCALE: f32 = 0.1;

/// Cells per side of the grid the `roaming` descriptor counts visits in
/// (one `u64` bit per cell).
pub const ROAM_GRID: usize = 8;

/// The `winding` descriptor looks at the turtle's path in windows of this
/// many seconds of free walking: long enough that the jitter of wandering
/// averages out, short enough to tell a circling turtle from a straight one.
pub const WINDING_WINDOW: f32 = 2.0;

/// Pen samples kept (one every [`PEN_EVERY`] steps).
pub const MAX_PEN: usize = 160;

/// A pen sample is taken every this many steps.
pub const PEN_EVERY: u32 = 3;

/// Every gene, fitness term and behaviour descriptor of the species, by
/// name: each is declared once, in [`SLOTS`], and the manifest lists them
/// in that order, so a handle is its slot.
pub struct Slots {
    /// Walking speed.
    pub speed: Gene<f32>,
    /// Fastest turn.
    pub turn: Gene<f32>,
    /// How far it smells food.
    pub smell: Gene<f32>,
    /// How strongly it turns toward food.
    pub appetite: Gene<f32>,
    /// How far it notices predators.
    pub alertness: Gene<f32>,
    /// How strongly it turns away from predators.
    pub fear: Gene<f32>,
    /// Random turning.
    pub wander: Gene<f32>,
    /// Half-width of the field of view in which it notices food.
    pub vision: Gene<f32>,
    /// Speed boost while fleeing.
    pub panic: Gene<f32>,
    /// Body size.
    pub size: Gene<f32>,
    /// Shell colour.
    pub hue: Gene<f32>,
    /// Length of the pen trail.
    pub pen: Gene<i32>,
    /// Pen colour.
    pub pen_hue: Gene<f32>,
    /// Shell pattern.
    pub pattern: Gene<usize>,
    /// The `food` fitness term.
    pub food: Term,
    /// The `eaten` fitness term.
    pub eaten: Term,
    /// The `roaming` behaviour descriptor.
    pub roaming: Descriptor,
    /// The `winding` behaviour descriptor.
    pub winding: Descriptor,
    /// The `fleeing` behaviour descriptor.
    pub fleeing: Descriptor,
}

/// Number of genes.
pub const GENES: usize = 14;

/// The declarations, in genome (and slot) order: the one place each
/// gene's range and unit are written (see [`Slots`]).
pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    speed: d.gene(
        GeneInfo::real("speed", "Speed", 0.1, 0.55)
            .doc("Walking speed, in arena half-widths a second"),
    ),
    turn: d.gene(
        GeneInfo::real("turn", "Turning rate", 0.5, 8.0)
            .unit("rad/s")
            .doc("Fastest turn"),
    ),
    smell: d.gene(
        GeneInfo::real("smell", "Smell", 0.1, 1.2)
            .doc("How far it smells food, in arena half-widths"),
    ),
    appetite: d.gene(
        GeneInfo::real("appetite", "Appetite", 0.0, 1.0)
            .doc("How strongly it turns toward the food it smells (0: ignores it)"),
    ),
    alertness: d.gene(
        GeneInfo::real("alertness", "Alertness", 0.1, 1.0)
            .doc("How far away it notices a predator, all round, in arena half-widths"),
    ),
    fear: d.gene(
        GeneInfo::real("fear", "Fear", 0.0, 1.0)
            .doc("How strongly it turns away from a predator it notices (0: not at all)"),
    ),
    wander: d.gene(
        GeneInfo::real("wander", "Wander", 0.0, 3.0)
            .unit("rad/√s")
            .doc("Random turning (0: straight lines)"),
    ),
    // Not an angle gene: a narrow and an all-round view are far apart
    // in meaning, so mutation must not wrap from one to the other.
    vision: d.gene(
        GeneInfo::real("vision", "Vision", 20.0, 180.0)
            .unit("°")
            .doc("Half-width of the field of view in which it notices food"),
    ),
    panic: d.gene(
        GeneInfo::real("panic", "Panic", 1.0, 1.6)
            .unit("×")
            .doc("Speed factor while fleeing a predator"),
    ),
    size: d
        .gene(GeneInfo::real("size", "Size", 0.03, 0.06).doc("Body radius, in arena half-widths")),
    hue: d.gene(
        GeneInfo::cyclic("hue", "Hue", 0.0, 1.0)
            .doc("Shell colour, as a share of the way round the colour wheel"),
    ),
    pen: d.gene(
        GeneInfo::integer("pen", "Pen", 0, MAX_PEN as i32)
            .doc("Length of the trail its pen draws, in samples (0: pen up)"),
    ),
    pen_hue: d.gene(
        GeneInfo::cyclic("pen-hue", "Pen colour", 0.0, 1.0)
            .doc("Colour of the pen, as a share of the way round the colour wheel"),
    ),
    pattern: d.gene(
        GeneInfo::choice("pattern", "Pattern", &["plain", "spots", "ring", "stripes"])
            .doc("Shell pattern"),
    ),
    food: d.term(FitnessInfo::reward(
        "food",
        "Food",
        1.0,
        "Bits of food eaten per second, / 1.5 (one and a half bits a second scores 1)",
    )),
    eaten: d.term(FitnessInfo::penalty(
        "eaten",
        "Eaten",
        1.0,
        "Times caught by a predator per second, / 0.1 (one catch every ten seconds \
         scores 1)",
    )),
    roaming: d.descriptor(
        "roaming",
        "Roaming",
        "Share of the arena (an 8 by 8 grid of cells) the turtle walked in: 0 a \
         homebody, 1 everywhere",
    ),
    winding: d.descriptor(
        "winding",
        "Winding",
        "How much its path winds: 1 minus the mean ratio of net displacement to path \
         length over two-second stretches; 0 straight lines, towards 1 circling",
    ),
    fleeing: d.descriptor(
        "fleeing",
        "Fleeing",
        "Share of its free time spent fleeing a predator: 0 never, 1 always",
    ),
});

/// The microworld species.
pub struct Microworld;

/// The turtle the genes describe, in arena units, seconds and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurtleParams {
    /// Walking speed, units per second.
    pub speed: f32,
    /// Fastest turn, radians per second.
    pub turn_rate: f32,
    /// Food sensing range.
    pub smell: f32,
    /// Weight of the pull toward food, 0 to 1.
    pub appetite: f32,
    /// Predator sensing range.
    pub alertness: f32,
    /// Weight of the push away from predators, 0 to 1.
    pub fear: f32,
    /// Random turning, radians per √second.
    pub wander: f32,
    /// Half-width of the field of view for food, radians.
    pub vision: f32,
    /// Speed factor while a predator is noticed and feared.
    pub panic: f32,
    /// Body radius.
    pub size: f32,
    /// Shell hue, 0 to 1.
    pub hue: f32,
    /// Pen trail length in samples, 0 (pen up) to [`MAX_PEN`].
    pub pen: usize,
    /// Pen hue, 0 to 1.
    pub pen_hue: f32,
    /// Shell pattern: 0 plain, 1 spots, 2 ring, 3 stripes.
    pub pattern: usize,
}

impl TurtleParams {
    /// Reads a genome, each gene in the units [`Microworld::manifest`]
    /// declares.
    pub fn from_genes(genes: &Genes<'_>) -> Self {
        Self {
            speed: genes.get(SLOTS.speed),
            turn_rate: genes.get(SLOTS.turn),
            smell: genes.get(SLOTS.smell),
            appetite: genes.get(SLOTS.appetite),
            alertness: genes.get(SLOTS.alertness),
            fear: genes.get(SLOTS.fear),
            wander: genes.get(SLOTS.wander),
            // Degrees to radians as `* PI / 180`, the arithmetic of the 0.1
            // API, so stored genes see exactly as before.
            vision: genes.get(SLOTS.vision) * PI / 180.0,
            panic: genes.get(SLOTS.panic),
            size: genes.get(SLOTS.size),
            hue: genes.get(SLOTS.hue),
            pen: genes.get(SLOTS.pen) as usize,
            pen_hue: genes.get(SLOTS.pen_hue),
            pattern: genes.get(SLOTS.pattern),
        }
    }
}

/// One predator.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Predator {
    pos: [f32; 2],
    heading: f32,
    /// Current random turning, radians per second, while patrolling.
    swerve: f32,
    /// Seconds of rest left after a catch.
    rest: f32,
    /// This predator's chase speed.
    chase: f32,
    /// Chasing this step (for the picture).
    chasing: bool,
}

/// The turtle and its world.
#[derive(Debug, Clone)]
pub struct MicroworldPhenotype {
    params: TurtleParams,
    pos: [f32; 2],
    heading: f32,
    /// Walk cycle of the legs, radians.
    gait: f32,
    /// Seconds of respawn grace left.
    grace: f32,
    /// Seconds left in a predator's jaws, 0 when free.
    held: f32,
    /// The predator holding the turtle.
    captor: usize,
    /// Fleeing this step (for the picture).
    fleeing: bool,
    food: [[f32; 2]; FOOD_COUNT],
    predators: [Predator; PREDATORS],
    /// Food positions: its own stream, so the world does not depend on the turtle.
    food_rng: Rng,
    /// Predators' starting places and wandering.
    world_rng: Rng,
    /// The turtle's respawn points: apart from `world_rng`, so catches do
    /// not change how the predators wander.
    respawn_rng: Rng,
    /// The turtle's wandering.
    turtle_rng: Rng,
    pen: [[f32; 2]; MAX_PEN],
    pen_head: usize,
    pen_len: usize,
    /// Steps since the last pen sample.
    pen_tick: u32,
    time: f32,
    eaten_food: u32,
    caught: u32,
    /// Seconds spent free (not held in a predator's jaws).
    free_time: f32,
    /// Seconds spent fleeing (the `fleeing` descriptor).
    flee_time: f32,
    /// The current winding window: displacement so far (unwrapped), path
    /// length so far, seconds so far.
    window_net: [f32; 2],
    window_path: f32,
    window_time: f32,
    /// Σ straightness (net displacement / path length) over the finished
    /// windows, and their number (the `winding` descriptor).
    straightness_sum: f32,
    windows: u32,
    /// One bit per cell of a [`ROAM_GRID`]² grid over the arena, set once
    /// the turtle has walked in it (the `roaming` descriptor).
    visited: u64,
}

/// The short way from `a` to `b` on the torus.
fn offset(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    let w = 2.0 * HALF;
    let d = |v: f32| v - w * (v / w).round();
    [d(b[0] - a[0]), d(b[1] - a[1])]
}

/// A position wrapped back into the arena.
fn wrap(p: [f32; 2]) -> [f32; 2] {
    let w = 2.0 * HALF;
    let f = |v: f32| {
        let v = (v + HALF).rem_euclid(w) - HALF;
        if v.is_finite() {
            v.clamp(-HALF, HALF)
        } else {
            0.0
        }
    };
    [f(p[0]), f(p[1])]
}

fn length(v: [f32; 2]) -> f32 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}

/// The signed smallest angle from `from` to `to`, in `(-π, π]`.
fn angle_to(from: f32, to: f32) -> f32 {
    let d = (to - from).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

/// Turns `heading` toward `target` by at most `max`.
fn turn_toward(heading: f32, target: f32, max: f32) -> f32 {
    let d = angle_to(heading, target);
    (heading + d.clamp(-max, max)).rem_euclid(TAU)
}

/// The bit of `pos`'s cell in the [`ROAM_GRID`]² grid over the arena.
fn roam_cell(pos: [f32; 2]) -> u32 {
    let c = |v: f32| {
        let k = ((v + HALF) / (2.0 * HALF) * ROAM_GRID as f32).floor();
        // NaN, never seen, lands in cell 0 rather than anywhere odd.
        k.clamp(0.0, (ROAM_GRID - 1) as f32) as u32
    };
    c(pos[1]) * ROAM_GRID as u32 + c(pos[0])
}

/// A uniform point in the arena.
fn anywhere(rng: &mut Rng) -> [f32; 2] {
    [rng.range(-HALF, HALF), rng.range(-HALF, HALF)]
}

impl MicroworldPhenotype {
    /// Builds the turtle for `params` in the world of `seed`.
    pub fn new(params: TurtleParams, seed: u64) -> Self {
        let mut world_rng = Rng::new(seed ^ 0x3070_1d00);
        let mut food_rng = Rng::new(seed ^ 0xf00d_f00d);
        let turtle_rng = Rng::new(seed ^ 0x7u64.rotate_left(40));
        let respawn_rng = Rng::new(seed ^ 0x5e7_ba2c);
        let pos = [0.0, 0.0];
        let heading = world_rng.range(0.0, TAU);
        let food = std::array::from_fn(|_| anywhere(&mut food_rng));
        let predators = std::array::from_fn(|i| {
            // Spread round the turtle, out of its sight at first.
            let a =
                world_rng.range(0.0, TAU / PREDATORS as f32) + TAU * i as f32 / PREDATORS as f32;
            let r = world_rng.range(0.65, 0.95);
            Predator {
                pos: wrap([r * a.cos(), r * a.sin()]),
                heading: world_rng.range(0.0, TAU),
                swerve: 0.0,
                rest: 0.0,
                chase: CHASE_SPEED * world_rng.range(0.92, 1.08),
                chasing: false,
            }
        });
        Self {
            params,
            pos,
            heading,
            gait: 0.0,
            grace: 0.0,
            held: 0.0,
            captor: 0,
            fleeing: false,
            food,
            predators,
            food_rng,
            world_rng,
            respawn_rng,
            turtle_rng,
            pen: [pos; MAX_PEN],
            pen_head: 0,
            pen_len: 1,
            pen_tick: 0,
            time: 0.0,
            eaten_food: 0,
            caught: 0,
            free_time: 0.0,
            flee_time: 0.0,
            window_net: [0.0; 2],
            window_path: 0.0,
            window_time: 0.0,
            straightness_sum: 0.0,
            windows: 0,
            visited: 0,
        }
    }

    /// The scaled genes.
    pub fn params(&self) -> &TurtleParams {
        &self.params
    }

    /// The turtle's position.
    pub fn position(&self) -> [f32; 2] {
        self.pos
    }

    /// Bits of food eaten so far.
    pub fn food_eaten(&self) -> u32 {
        self.eaten_food
    }

    /// Times a predator caught the turtle so far.
    pub fn times_caught(&self) -> u32 {
        self.caught
    }

    /// Where the food is.
    pub fn food(&self) -> &[[f32; 2]; FOOD_COUNT] {
        &self.food
    }

    /// Where predator `i` is.
    pub fn predator(&self, i: usize) -> [f32; 2] {
        self.predators[i.min(PREDATORS - 1)].pos
    }

    /// The `food` fitness: bits eaten per second / [`FOOD_RATE_SCALE`].
    pub fn food_score(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        self.eaten_food as f32 / self.time / FOOD_RATE_SCALE
    }

    /// The `eaten` fitness: catches per second / [`CATCH_RATE_SCALE`].
    pub fn eaten_score(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        self.caught as f32 / self.time / CATCH_RATE_SCALE
    }

    /// The `roaming` descriptor: the share of the cells of a
    /// [`ROAM_GRID`]² grid over the arena the turtle has walked in, 0 (a
    /// homebody) to 1 (it has been everywhere).
    pub fn roaming(&self) -> f32 {
        self.visited.count_ones() as f32 / (ROAM_GRID * ROAM_GRID) as f32
    }

    /// The `fleeing` descriptor: the share of its free time the turtle spent
    /// fleeing a predator, 0 (never) to 1 (always).
    pub fn fleeing(&self) -> f32 {
        if self.free_time <= 0.0 {
            return 0.0;
        }
        (self.flee_time / self.free_time).clamp(0.0, 1.0)
    }

    /// The `winding` descriptor: 1 minus the mean straightness of the
    /// turtle's path over windows of [`WINDING_WINDOW`] seconds (net
    /// displacement over path length): 0 for a turtle walking straight
    /// lines, towards 1 for one circling on the spot; 0 before the first
    /// window is done.
    pub fn winding(&self) -> f32 {
        if self.windows == 0 {
            return 0.0;
        }
        (1.0 - self.straightness_sum / self.windows as f32).clamp(0.0, 1.0)
    }

    /// Adds this step's walk (at `speed` along the heading) to the winding
    /// window, closing the window once it is [`WINDING_WINDOW`] long.
    fn wind(&mut self, speed: f32, dt: f32) {
        let step = speed * dt;
        self.window_net[0] += step * self.heading.cos();
        self.window_net[1] += step * self.heading.sin();
        self.window_path += step;
        self.window_time += dt;
        if self.window_time >= WINDING_WINDOW {
            if self.window_path > 0.0 {
                let straight = length(self.window_net) / self.window_path;
                self.straightness_sum += straight.clamp(0.0, 1.0);
                self.windows += 1;
            }
            self.window_net = [0.0; 2];
            self.window_path = 0.0;
            self.window_time = 0.0;
        }
    }

    /// The turtle's senses and steering: the heading it wants and whether it
    /// is fleeing.
    fn steer(&self) -> (Option<f32>, bool) {
        let p = &self.params;
        let mut want = [0.0f32; 2];
        // The nearest bit of food it can smell inside its field of view.
        let mut best = p.smell;
        let mut target = None;
        for f in &self.food {
            let d = offset(self.pos, *f);
            let dist = length(d);
            if dist < best && dist > 1e-6 {
                let bearing = d[1].atan2(d[0]);
                if angle_to(self.heading, bearing).abs() <= p.vision {
                    best = dist;
                    target = Some([d[0] / dist, d[1] / dist]);
                }
            }
        }
        if let Some(t) = target {
            want[0] += p.appetite * t[0];
            want[1] += p.appetite * t[1];
        }
        // The nearest predator it notices, all round: the closer, the stronger the push.
        let mut nearest = p.alertness;
        let mut threat = None;
        for q in &self.predators {
            let d = offset(self.pos, q.pos);
            let dist = length(d);
            if dist < nearest && dist > 1e-6 {
                nearest = dist;
                threat = Some(([d[0] / dist, d[1] / dist], dist));
            }
        }
        let mut fleeing = false;
        if let Some((t, dist)) = threat {
            let push = p.fear * 3.0 * (0.3 + 1.0 - dist / p.alertness);
            want[0] -= push * t[0];
            want[1] -= push * t[1];
            fleeing = p.fear > 0.05;
        }
        if length(want) > 1e-3 {
            (Some(want[1].atan2(want[0])), fleeing)
        } else {
            (None, fleeing)
        }
    }

    /// Moves the predators: chase the turtle in sight, else patrol; rest
    /// after a catch.
    fn move_predators(&mut self, dt: f32) {
        for q in &mut self.predators {
            let d = offset(q.pos, self.pos);
            let dist = length(d);
            q.chasing = q.rest <= 0.0 && dist < PREDATOR_SIGHT;
            let speed = if q.rest > 0.0 {
                q.rest -= dt;
                0.3 * PATROL_SPEED
            } else if q.chasing {
                q.heading = turn_toward(q.heading, d[1].atan2(d[0]), PREDATOR_TURN * dt);
                q.chase
            } else {
                // A smooth random walk of the heading.
                q.swerve += (self.world_rng.range(-12.0, 12.0) - 2.0 * q.swerve) * dt;
                q.heading = (q.heading + q.swerve * dt).rem_euclid(TAU);
                PATROL_SPEED
            };
            q.pos = wrap([
                q.pos[0] + speed * q.heading.cos() * dt,
                q.pos[1] + speed * q.heading.sin() * dt,
            ]);
        }
        // Predators keep out of each other's way rather than stacking up on
        // one chase.
        let gap = 2.5 * PREDATOR_RADIUS;
        for i in 0..PREDATORS {
            for j in i + 1..PREDATORS {
                let d = offset(self.predators[i].pos, self.predators[j].pos);
                let dist = length(d);
                if dist < gap && dist > 1e-6 {
                    let k = 0.5 * (gap - dist) / dist;
                    let (a, b) = (self.predators[i].pos, self.predators[j].pos);
                    self.predators[i].pos = wrap([a[0] - d[0] * k, a[1] - d[1] * k]);
                    self.predators[j].pos = wrap([b[0] + d[0] * k, b[1] + d[1] * k]);
                }
            }
        }
    }

    /// Lifts the pen: the next sample does not join the last one.
    fn lift_pen(&mut self) {
        self.pen_head = (self.pen_head + 1) % MAX_PEN;
        self.pen[self.pen_head] = [f32::NAN, f32::NAN];
        self.pen_len = (self.pen_len + 1).min(MAX_PEN);
    }

    /// Where a held turtle is: in its captor's jaws.
    fn jaws(&self) -> [f32; 2] {
        let q = &self.predators[self.captor.min(PREDATORS - 1)];
        let r = 1.4 * PREDATOR_RADIUS;
        wrap([
            q.pos[0] + r * q.heading.cos(),
            q.pos[1] + r * q.heading.sin(),
        ])
    }

    /// After a hold, puts the turtle back at the best of a few candidate
    /// points, the one farthest from every predator.
    fn respawn(&mut self) {
        let mut best = self.pos;
        let mut best_gap = -1.0;
        for _ in 0..8 {
            let c = anywhere(&mut self.respawn_rng);
            let gap = self
                .predators
                .iter()
                .map(|q| length(offset(c, q.pos)))
                .fold(f32::INFINITY, f32::min);
            if gap > best_gap {
                best_gap = gap;
                best = c;
            }
        }
        self.pos = best;
        self.heading = self.respawn_rng.range(0.0, TAU);
        self.grace = GRACE;
        self.lift_pen();
    }

    /// Appends the turtle: legs, head, shell and its pattern, antennae whose
    /// length and spread show its smell and field of view.
    fn draw_turtle(&self, out: &mut DrawList) {
        let p = &self.params;
        let s = p.size;
        let c = self.pos;
        let (hc, hs) = (self.heading.cos(), self.heading.sin());
        // Local (forward, left) to world.
        let at = |f: f32, l: f32| [c[0] + f * hc - l * hs, c[1] + f * hs + l * hc];
        // A caught turtle goes grey in the jaws.
        let sat = if self.held > 0.0 { 0.15 } else { 1.0 };
        let skin = Rgba::from_hsv(p.hue + 0.08, 0.45 * sat, 0.55);
        let shell = Rgba::from_hsv(p.hue, 0.7 * sat, 0.75);
        let mark = Rgba::from_hsv(p.hue + 0.5, 0.6 * sat, 0.35);
        // Antennae: length from the smell range, spread from the field of view.
        let reach = s * (0.4 + 1.0 * p.smell);
        let spread = p.vision.min(PI * 0.9) * 0.5;
        for side in [-1.0f32, 1.0] {
            let a = self.heading + side * spread;
            let base = at(1.3 * s, 0.0);
            // Clamped: a long antenna at the very edge may reach past the margin.
            let tip = [
                (base[0] + reach * a.cos()).clamp(BOUNDS.min_x, BOUNDS.max_x),
                (base[1] + reach * a.sin()).clamp(BOUNDS.min_y, BOUNDS.max_y),
            ];
            out.line(base, tip, skin, 0.12 * s);
        }
        for (f, l, phase) in [
            (0.6, 0.75, 0.0),
            (0.6, -0.75, PI),
            (-0.6, 0.75, PI),
            (-0.6, -0.75, 0.0),
        ] {
            let swing = 0.25 * (self.gait + phase).sin();
            out.disc(at(s * (f + swing), s * l), 0.32 * s, skin);
        }
        out.disc(at(1.15 * s, 0.0), 0.38 * s, skin);
        out.disc(at(-s, 0.0), 0.15 * s, skin);
        out.disc(c, s, shell);
        match p.pattern {
            1 => {
                for (f, l) in [(0.35, 0.35), (0.35, -0.35), (-0.4, 0.0)] {
                    out.disc(at(f * s, l * s), 0.22 * s, mark);
                }
            }
            2 => out.circle(c, 0.6 * s, mark, 0.18 * s),
            3 => {
                for l in [-0.45, 0.0, 0.45] {
                    out.line(at(0.75 * s, l * s), at(-0.75 * s, l * s), mark, 0.14 * s);
                }
            }
            _ => {}
        }
        if self.grace > 0.0 {
            // Just respawned: a pulsing halo.
            let a = (120.0 * self.grace / GRACE) as u8;
            out.circle(c, 1.8 * s, Rgba::new(230, 40, 40, a), 0.15 * s);
        }
    }
}

impl Species for Microworld {
    type Phenotype = MicroworldPhenotype;

    fn manifest() -> Manifest {
        Manifest::new("microworld", "Animal microworld", "1.0.0")
            .explanation(
                "A Logo-like turtle in a little world of food (green) and predators (red). The \
                 turtle walks at its own Speed and steers: it turns toward the nearest bit of food \
                 it can smell within its Smell range and its field of view (Vision), as strongly \
                 as its Appetite says; it turns away from the nearest predator it notices within \
                 its Alertness range, as strongly as its Fear says, speeding up by its Panic \
                 factor while it flees; it Wanders at random; and it never turns faster than its \
                 Turning rate. Its antennae show its senses: longer for a keener smell, wider for \
                 a wider view. Size is its body (bigger reaches food sooner but is easier to \
                 catch); Hue, Pattern, Pen and Pen colour are its looks and the trail it draws, \
                 as a Logo turtle does. Predators patrol slowly and give chase when the turtle \
                 comes within their sight; a caught turtle is held in the jaws for two seconds, \
                 unable to eat, then set down at a safe spot while the predator rests. Food \
                 reappears as soon as it is eaten. The world is the same for the same seed, and \
                 it wraps around: what leaves one edge comes back at the \
                 other (a design choice, so no predator can corner a turtle against a wall). The \
                 food fitness rewards bits eaten per second; the eaten fitness penalises catches \
                 per second.",
            )
            .declare(&SLOTS)
            // The turtle is the tracked point for the gesture tool.
            .capability(Capabilities::HEAD)
            .duration(30.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, seed: u64) -> Result<MicroworldPhenotype, String> {
        Ok(MicroworldPhenotype::new(
            TurtleParams::from_genes(genes),
            seed,
        ))
    }
}

impl Phenotype for MicroworldPhenotype {
    fn step(&mut self, dt: f32) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        let dt = dt.min(0.05);
        self.time += dt;
        if self.held > 0.0 {
            // Caught: carried along, not eating, until let go.
            self.move_predators(dt);
            self.pos = self.jaws();
            self.held -= dt;
            if self.held <= 0.0 {
                self.held = 0.0;
                self.respawn();
            }
            return;
        }
        let p = self.params;
        let (target, fleeing) = self.steer();
        self.fleeing = fleeing;
        if let Some(t) = target {
            self.heading = turn_toward(self.heading, t, p.turn_rate * dt);
        }
        // Wandering: a random turn whose spread grows with √t, a Brownian heading.
        let jitter = self.turtle_rng.range(-1.0, 1.0) * 1.7;
        self.heading = (self.heading + p.wander * jitter * dt.sqrt()).rem_euclid(TAU);
        let speed = if fleeing { p.speed * p.panic } else { p.speed };
        self.pos = wrap([
            self.pos[0] + speed * self.heading.cos() * dt,
            self.pos[1] + speed * self.heading.sin() * dt,
        ]);
        self.gait = (self.gait + speed / p.size * 0.8 * dt).rem_euclid(TAU);
        self.free_time += dt;
        if fleeing {
            self.flee_time += dt;
        }
        self.wind(speed, dt);
        self.visited |= 1 << roam_cell(self.pos);
        // Eating: a touch of bodies; the bit reappears elsewhere at once.
        let reach = p.size + FOOD_RADIUS;
        for i in 0..FOOD_COUNT {
            if length(offset(self.pos, self.food[i])) < reach {
                self.eaten_food += 1;
                self.food[i] = anywhere(&mut self.food_rng);
            }
        }
        self.move_predators(dt);
        if self.grace > 0.0 {
            self.grace -= dt;
        } else {
            let catch = p.size + PREDATOR_RADIUS;
            let hit = self
                .predators
                .iter()
                .position(|q| q.rest <= 0.0 && length(offset(self.pos, q.pos)) < catch);
            if let Some(i) = hit {
                self.caught += 1;
                self.predators[i].rest = HOLD + PREDATOR_REST;
                self.captor = i;
                self.held = HOLD;
                self.fleeing = false;
                self.pos = self.jaws();
                self.lift_pen();
                // The walk is broken off: the unfinished window does not count.
                self.window_net = [0.0; 2];
                self.window_path = 0.0;
                self.window_time = 0.0;
                return;
            }
        }
        self.pen_tick += 1;
        if self.pen_tick >= PEN_EVERY {
            self.pen_tick = 0;
            self.pen_head = (self.pen_head + 1) % MAX_PEN;
            self.pen[self.pen_head] = self.pos;
            self.pen_len = (self.pen_len + 1).min(MAX_PEN);
        }
    }

    fn draw(&self, out: &mut DrawList) {
        let p = &self.params;
        out.rect([-HALF, -HALF], [HALF, HALF], Rgba::rgb(236, 224, 190));
        // The pen's trail: a segment per pair of samples, none across an edge
        // (the wrap) or a respawn (a lifted pen).
        let len = self.pen_len.min(p.pen);
        if len >= 2 {
            let start = self.pen_head + MAX_PEN + 1 - len;
            let ink = Rgba::from_hsv(p.pen_hue, 0.8, 0.6);
            for k in 1..len {
                let a = self.pen[(start + k - 1) % MAX_PEN];
                let b = self.pen[(start + k) % MAX_PEN];
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                if a[0].is_finite() && b[0].is_finite() && dx * dx + dy * dy < 0.04 {
                    let fade = (60.0 + 160.0 * k as f32 / len as f32) as u8;
                    out.line(a, b, Rgba::new(ink.r, ink.g, ink.b, fade), 0.008);
                }
            }
        }
        for f in &self.food {
            out.disc(*f, FOOD_RADIUS, Rgba::rgb(70, 160, 60));
            out.disc(
                [f[0] - 0.006, f[1] + 0.006],
                FOOD_RADIUS * 0.35,
                Rgba::rgb(150, 220, 120),
            );
        }
        for q in &self.predators {
            let body = if q.rest > 0.0 {
                Rgba::rgb(170, 120, 120)
            } else if q.chasing {
                Rgba::rgb(210, 30, 30)
            } else {
                Rgba::rgb(150, 40, 40)
            };
            let (hc, hs) = (q.heading.cos(), q.heading.sin());
            let r = PREDATOR_RADIUS;
            let at = |f: f32, l: f32| [q.pos[0] + f * hc - l * hs, q.pos[1] + f * hs + l * hc];
            out.polygon(
                [
                    at(1.5 * r, 0.0),
                    at(-0.2 * r, 0.8 * r),
                    at(-0.2 * r, -0.8 * r),
                ],
                body,
            );
            out.disc(q.pos, r, body);
            for l in [-0.4, 0.4] {
                out.disc(at(0.55 * r, l * r), 0.2 * r, Rgba::rgb(255, 230, 90));
            }
        }
        self.draw_turtle(out);
    }

    fn fitness(&self, terms: &mut [f32]) {
        terms[SLOTS.food] = self.food_score();
        terms[SLOTS.eaten] = self.eaten_score();
    }

    fn descriptor(&self, out: &mut [f32]) {
        out[SLOTS.roaming] = self.roaming();
        out[SLOTS.winding] = self.winding();
        out[SLOTS.fleeing] = self.fleeing();
    }

    fn head(&self) -> Option<Point3> {
        Some(Point3::new(self.pos[0], self.pos[1], 0.0))
    }
}

export_species!(Microworld);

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

    /// Total food eaten and catches over `seeds` worlds of `seconds` each.
    fn totals(genes: &[f32], seeds: u64, seconds: f32) -> (u32, u32) {
        let mut food = 0;
        let mut caught = 0;
        for s in 0..seeds {
            let mut p = testing::build::<Microworld>(genes, s);
            testing::run(&mut p, seconds);
            food += p.food_eaten();
            caught += p.times_caught();
        }
        (food, caught)
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Microworld::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "microworld");
        assert_eq!(m.genes.len(), GENES);
        assert_eq!(m.gene_index("appetite"), Some(SLOTS.appetite.index()));
        assert_eq!(m.gene_index("fear"), Some(SLOTS.fear.index()));
        assert_eq!(m.gene_index("pattern"), Some(SLOTS.pattern.index()));
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, ["food", "eaten"]);
        assert_eq!(m.fitness[0].sense.sign(), Some(1.0));
        assert_eq!(m.fitness[1].sense.sign(), Some(-1.0));
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Microworld>(30, 10.0), Ok(()));
    }

    #[test]
    fn every_genome_stays_in_the_arena_and_in_view() {
        let mut rng = Rng::new(8);
        let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
        genomes.extend((0..60).map(|_| testing::random_genes(&mut rng, GENES)));
        for (k, g) in genomes.iter().enumerate() {
            let mut p = testing::build::<Microworld>(g, k as u64);
            for _ in 0..40 {
                testing::run(&mut p, 0.5);
                let inside = |q: [f32; 2]| q.iter().all(|v| v.is_finite() && v.abs() <= HALF);
                assert!(inside(p.position()), "{g:?}");
                assert!(p.food().iter().all(|f| inside(*f)));
                assert!((0..PREDATORS).all(|i| inside(p.predator(i))));
                let out = testing::draw(&p);
                for q in out.points() {
                    assert!(q.is_finite() && BOUNDS.contains(q.x, q.y), "{q:?} {g:?}");
                }
                let t = testing::fitness(&p, 2);
                assert!(t.iter().all(|v| v.is_finite() && *v >= 0.0), "{t:?}");
            }
        }
    }

    #[test]
    fn the_world_is_fixed_by_the_seed_not_by_the_turtle() {
        // Two very different turtles in the same world: same food at the start
        // and the same predators' starting places; another seed, another world.
        let a = testing::build::<Microworld>(&[0.1; GENES], 4);
        let b = testing::build::<Microworld>(&[0.9; GENES], 4);
        assert_eq!(a.food(), b.food());
        assert!((0..PREDATORS).all(|i| a.predator(i) == b.predator(i)));
        let c = testing::build::<Microworld>(&[0.1; GENES], 5);
        assert_ne!(a.food(), c.food());
        // Food reappears: there are always FOOD_COUNT bits inside the arena.
        let mut p = testing::build::<Microworld>(&genes_with(&[(SLOTS.appetite.index(), 1.0)]), 4);
        testing::run(&mut p, 20.0);
        assert!(p.food_eaten() > 0);
        assert_eq!(p.food().len(), FOOD_COUNT);
    }

    #[test]
    fn a_turtle_that_steers_toward_food_eats_more() {
        let hungry = genes_with(&[(SLOTS.appetite.index(), 1.0), (SLOTS.fear.index(), 0.0)]);
        let blind = genes_with(&[(SLOTS.appetite.index(), 0.0), (SLOTS.fear.index(), 0.0)]);
        let (fed, _) = totals(&hungry, 8, 20.0);
        let (starved, _) = totals(&blind, 8, 20.0);
        assert!(fed > 2 * starved, "{fed} vs {starved}");
        // The fitness is the rate: bits per second over the scale.
        let mut p = testing::build::<Microworld>(&hungry, 1);
        testing::run(&mut p, 20.0);
        let t = testing::fitness(&p, 2);
        let expected = p.food_eaten() as f32 / 20.0 / FOOD_RATE_SCALE;
        assert!((t[0] - expected).abs() < 1e-3 * expected.max(1.0), "{t:?}");
    }

    #[test]
    fn a_turtle_that_flees_predators_is_caught_less() {
        let brave = genes_with(&[(SLOTS.fear.index(), 0.0), (SLOTS.alertness.index(), 0.8)]);
        let wary = genes_with(&[(SLOTS.fear.index(), 1.0), (SLOTS.alertness.index(), 0.8)]);
        let (_, bold) = totals(&brave, 8, 30.0);
        let (_, shy) = totals(&wary, 8, 30.0);
        assert!(bold >= 4, "{bold}");
        assert!(2 * shy < bold, "{shy} vs {bold}");
        let mut p = testing::build::<Microworld>(&brave, 2);
        testing::run(&mut p, 30.0);
        let t = testing::fitness(&p, 2);
        let expected = p.times_caught() as f32 / 30.0 / CATCH_RATE_SCALE;
        assert!((t[1] - expected).abs() < 1e-3 * expected.max(1.0), "{t:?}");
    }

    #[test]
    fn descriptors_are_in_range_differ_and_mean_what_they_say() {
        let m = Microworld::manifest();
        let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
        assert_eq!(ids, ["roaming", "winding", "fleeing"]);
        assert!(m.capabilities.contains(Capabilities::DESCRIPTORS));
        assert!(m.capabilities.contains(Capabilities::HEAD));
        let describe = |g: &[f32], seed: u64| {
            let mut p = testing::build::<Microworld>(g, seed);
            testing::run(&mut p, 30.0);
            let mut out = [0.0; 3];
            p.descriptor(&mut out);
            out
        };
        let mut rng = Rng::new(29);
        let found: Vec<[f32; 3]> = (0..6)
            .map(|k| describe(&testing::random_genes(&mut rng, GENES), k))
            .collect();
        // Every descriptor tells random turtles apart.
        let spread = testing::descriptor_spread(&found).unwrap_or_else(|e| panic!("{e}"));
        for (i, s) in spread.iter().enumerate() {
            assert!(*s > 0.1, "descriptor {i}: {found:?}");
        }
        // A fast straight walker roams further and winds less than a slow
        // wanderer; a fearful, alert turtle flees, a fearless one never.
        let straight = genes_with(&[
            (SLOTS.speed.index(), 1.0),
            (SLOTS.wander.index(), 0.0),
            (SLOTS.appetite.index(), 0.0),
            (SLOTS.fear.index(), 0.0),
        ]);
        let wanderer = genes_with(&[
            (SLOTS.speed.index(), 0.0),
            (SLOTS.wander.index(), 1.0),
            (SLOTS.appetite.index(), 0.0),
            (SLOTS.fear.index(), 0.0),
        ]);
        let [roam_s, wind_s, flee_s] = describe(&straight, 3);
        let [roam_w, wind_w, _] = describe(&wanderer, 3);
        assert!(roam_s > roam_w + 0.2, "{roam_s} vs {roam_w}");
        assert!(
            wind_s < 0.05 && wind_w > wind_s + 0.2,
            "{wind_s} vs {wind_w}"
        );
        assert_eq!(flee_s, 0.0);
        let wary = genes_with(&[(SLOTS.fear.index(), 1.0), (SLOTS.alertness.index(), 1.0)]);
        assert!(describe(&wary, 3)[2] > 0.3);
    }

    #[test]
    fn torus_geometry() {
        let d = offset([0.95, 0.0], [-0.95, 0.0]);
        assert!((d[0] - 0.1).abs() < 1e-5 && d[1] == 0.0);
        assert_eq!(
            wrap([1.05, -1.2]).map(|v| (v * 100.0).round()),
            [-95.0, 80.0]
        );
        assert!((angle_to(0.1, TAU - 0.1) + 0.2).abs() < 1e-5);
        assert!((turn_toward(0.0, 1.0, 0.25) - 0.25).abs() < 1e-6);
    }
}
