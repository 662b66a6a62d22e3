//! # Swarm
//!
//! Swarming, schooling and flocking bits, after the thesis' "bits which
//! exhibit collective behavior: variations in number and interactive forces
//! create many varieties in the overall dynamic form" (section 4). Each bit is
//! a boid in Reynolds' sense: it steers toward its neighbours' centre
//! (cohesion), away from those too close (separation) and along their mean
//! heading (alignment), plus a random wander and the pull of a moving
//! attractor. The genes set the number of bits ([`MIN_BITS`] to
//! [`MAX_BITS`]), every force's
//! weight, the ranges, speed and agility, so one population holds loose
//! swarms, tight schools, streaming flocks and milling tori.
//!
//! Neighbours are found with a uniform grid (a spatial hash with cells as
//! wide as the interaction range), rebuilt every step by a counting sort into
//! buffers allocated once at build; each bit looks at the 3 × 3 cells around
//! its own and at most [`MAX_NEIGHBOURS`] bits in range (a *topological*
//! limit, like a starling's handful of neighbours), so a step costs time
//! linear in the number of bits even when the whole swarm packs together.
//!
//! The world wraps around (a torus): positions, neighbour offsets and the
//! swarm's centroid (a circular mean on each axis) all take the short way
//! round, so a flock streams on across an edge instead of piling into a wall.

#![warn(missing_docs)]

use std::f32::consts::{PI, TAU};

use phenotype_api::{
    export_species, Bounds, Capabilities, Declared, Descriptor, DrawList, FitnessInfo, Gene,
    GeneInfo, Genes, Manifest, Phenotype, Point3, Rgba, Rng, Species, Term, View,
};

/// The world spans `[-HALF, HALF]` on both axes and wraps around.
pub const HALF: f32 = 1.0;

/// The picture: the world and a margin for bits straddling an edge.
pub const BOUNDS: Bounds = Bounds::new(-1.1, -1.1, 1.1, 1.1);

/// Fewest bits.
pub const MIN_BITS: usize = 20;

/// Most bits.
pub const MAX_BITS: usize = 300;

/// Most neighbours a bit takes into account per step.
pub const MAX_NEIGHBOURS: usize = 16;

/// Most grid cells along a side (the smallest range needs 2 / 0.06 = 33).
pub const MAX_CELLS: usize = 32;

/// Mean distance from the centre of the 2 × 2 world to a uniformly random
/// point, the distance to the centroid of a swarm scattered evenly over the
/// torus: `(√2 + ln(1 + √2)) / 3`.
pub const UNIFORM_SPREAD: f32 = 0.765_196;

/// Compactness is sampled every this many steps (it costs four
/// trigonometric calls a bit); coherence every step.
pub const COMPACTNESS_EVERY: u32 = 4;

/// The strongest pull of the attractor (the top of the `attractor` gene;
/// the attractor's mark is drawn the brighter the nearer it comes).
pub const MAX_ATTRACTOR: f32 = 1.5;

/// The attractor's fastest angular rate, radians per second (the top of the
/// `orbit` gene; its path loops the wider the faster it goes, up to this).
pub const MAX_ORBIT: f32 = 0.8;

/// The `turning` descriptor is `r / (r + TURNING_HALF)`, `r` a bit's mean
/// turning rate in radians a second: about the median random swarm turns
/// 2 radians a second and scores 1/2.
pub const TURNING_HALF: f32 = 2.0;

/// Every gene, fitness term and behaviour descriptor of the species, by
/// name: each is declared once, in [`SLOTS`], and the manifest lists them
/// in that order, so a handle is its slot.
pub struct Slots {
    /// Number of bits.
    pub bits: Gene<i32>,
    /// Pull toward the neighbours' centre.
    pub cohesion: Gene<f32>,
    /// Push away from neighbours too close.
    pub separation: Gene<f32>,
    /// Turn to the neighbours' mean heading.
    pub alignment: Gene<f32>,
    /// How far a bit sees its neighbours.
    pub range: Gene<f32>,
    /// Personal space, as a fraction of the range.
    pub space: Gene<f32>,
    /// Cruising speed.
    pub speed: Gene<f32>,
    /// How fast a bit answers the forces.
    pub agility: Gene<f32>,
    /// Random wander.
    pub noise: Gene<f32>,
    /// Pull of the attractor.
    pub attractor: Gene<f32>,
    /// How fast the attractor moves.
    pub orbit: Gene<f32>,
    /// Base colour.
    pub hue: Gene<f32>,
    /// Spread of colours across the bits.
    pub palette: Gene<f32>,
    /// Bit size.
    pub size: Gene<f32>,
    /// Bit shape.
    pub shape: Gene<usize>,
    /// Tail length.
    pub tail: Gene<f32>,
    /// The `coherence` fitness term.
    pub coherence: Term,
    /// The `compactness` fitness term.
    pub compactness: Term,
    /// The `milling` behaviour descriptor.
    pub milling: Descriptor,
    /// The `spacing` behaviour descriptor.
    pub spacing: Descriptor,
    /// The `turning` behaviour descriptor.
    pub turning: Descriptor,
}

/// Number of genes.
pub const GENES: usize = 16;

/// The declarations, in genome (and slot) order: the one place each
/// gene's range and unit are written (see [`Slots`]).
pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
    bits: d.gene(
        GeneInfo::integer("bits", "Bits", MIN_BITS as i32, MAX_BITS as i32).doc("How many bits"),
    ),
    cohesion: d.gene(
        GeneInfo::real("cohesion", "Cohesion", 0.0, 2.5)
            .doc("Pull toward the centre of the neighbours in range"),
    ),
    separation: d.gene(
        GeneInfo::real("separation", "Separation", 0.0, 2.5)
            .doc("Push away from neighbours inside the personal space"),
    ),
    alignment: d.gene(
        GeneInfo::real("alignment", "Alignment", 0.0, 2.5)
            .doc("Turn toward the neighbours' mean heading"),
    ),
    range: d.gene(
        GeneInfo::real("range", "Range", 0.06, 0.4)
            .doc("How far a bit sees its neighbours, in world units (the world is 2 across)"),
    ),
    space: d.gene(
        GeneInfo::real("space", "Personal space", 0.15, 0.7)
            .unit("× range")
            .doc("Radius inside which separation acts, as a fraction of the range"),
    ),
    speed: d.gene(
        GeneInfo::real("speed", "Speed", 0.15, 0.6).doc("Cruising speed, in world units a second"),
    ),
    agility: d.gene(
        GeneInfo::real("agility", "Agility", 0.5, 6.0)
            .unit("/s")
            .doc("How quickly a bit answers the forces"),
    ),
    noise: d.gene(GeneInfo::real("noise", "Noise", 0.0, 1.5).doc("Random wander")),
    attractor: d.gene(
        GeneInfo::real("attractor", "Attractor", 0.0, MAX_ATTRACTOR)
            .doc("Pull toward the moving attractor"),
    ),
    orbit: d.gene(
        GeneInfo::real("orbit", "Orbit", 0.0, MAX_ORBIT)
            .unit("rad/s")
            .doc("How fast the attractor moves along its looping path (0: it stands still)"),
    ),
    hue: d.gene(
        GeneInfo::cyclic("hue", "Hue", 0.0, 1.0)
            .doc("Base colour of the bits, as a share of the way round the colour wheel"),
    ),
    palette: d.gene(
        GeneInfo::real("palette", "Palette", 0.0, 0.5).doc(
            "How much the bits' colours differ, as a share of the colour wheel (0: one colour)",
        ),
    ),
    size: d.gene(GeneInfo::real("size", "Size", 0.006, 0.02).doc("Size of a bit, in world units")),
    shape: d.gene(
        GeneInfo::choice("shape", "Shape", &["dots", "darts", "streaks"]).doc("Shape of a bit"),
    ),
    tail: d.gene(
        GeneInfo::real("tail", "Tail", 1.5, 4.0)
            .unit("×")
            .doc("Length of a dart or streak, in multiples of its size"),
    ),
    coherence: d.term(FitnessInfo::reward(
        "coherence",
        "Coherence",
        1.0,
        "How aligned the bits move: the length of the mean of their unit velocities (0 \
         random, 1 all the same way), averaged over the evaluation",
    )),
    compactness: d.term(FitnessInfo::reward(
        "compactness",
        "Compactness",
        1.0,
        "How tight the group is: 1 - mean distance to the centroid / 0.765 (0 evenly \
         scattered, 1 all in one spot), averaged over the evaluation",
    )),
    milling: d.descriptor(
        "milling",
        "Milling",
        "How much the bits circle their centre, all the same way (their mean angular \
         momentum about the centroid): 0 none, 1 a perfect mill",
    ),
    spacing: d.descriptor(
        "spacing",
        "Spacing",
        "How spread out each bit's neighbours are within its range: 0 piled on top of \
         each other, 1 as far apart as if scattered at random",
    ),
    turning: d.descriptor(
        "turning",
        "Turning",
        "How much the bits turn: 0 gliding straight on, 1/2 two radians a second, \
         towards 1 jittery zigzags",
    ),
});

/// The swarm species.
pub struct Swarm;

/// What the genes describe, in world units and seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwarmParams {
    /// Number of bits, [`MIN_BITS`] to [`MAX_BITS`].
    pub count: usize,
    /// Cohesion weight.
    pub cohesion: f32,
    /// Separation weight.
    pub separation: f32,
    /// Alignment weight.
    pub alignment: f32,
    /// Neighbour range.
    pub range: f32,
    /// Personal-space radius (separation acts inside it).
    pub space: f32,
    /// Cruising speed, units per second.
    pub speed: f32,
    /// Steering gain, per second.
    pub agility: f32,
    /// Random wander weight.
    pub noise: f32,
    /// Attractor weight.
    pub attractor: f32,
    /// Attractor's angular rate along its path, radians per second.
    pub orbit: f32,
    /// Base hue, in turns of the colour wheel.
    pub hue: f32,
    /// Hue spread across the bits, in turns of the colour wheel.
    pub palette: f32,
    /// Bit size (radius of a dot, half-width of a dart or streak).
    pub size: f32,
    /// 0 dot, 1 dart, 2 streak.
    pub shape: usize,
    /// Length of a dart or streak over its size.
    pub tail: f32,
}

impl SwarmParams {
    /// Reads a genome, each gene in the units [`Swarm::manifest`] declares.
    pub fn from_genes(genes: &Genes<'_>) -> Self {
        let range = genes.get(SLOTS.range);
        Self {
            count: genes.get(SLOTS.bits) as usize,
            cohesion: genes.get(SLOTS.cohesion),
            separation: genes.get(SLOTS.separation),
            alignment: genes.get(SLOTS.alignment),
            range,
            // The gene is a fraction of the range, so personal space scales
            // with it.
            space: range * genes.get(SLOTS.space),
            speed: genes.get(SLOTS.speed),
            agility: genes.get(SLOTS.agility),
            noise: genes.get(SLOTS.noise),
            attractor: genes.get(SLOTS.attractor),
            orbit: genes.get(SLOTS.orbit),
            hue: genes.get(SLOTS.hue),
            palette: genes.get(SLOTS.palette),
            size: genes.get(SLOTS.size),
            shape: genes.get(SLOTS.shape),
            tail: genes.get(SLOTS.tail),
        }
    }
}

/// The uniform grid: bit indices sorted by cell, in buffers sized at build.
#[derive(Debug, Clone)]
struct Grid {
    /// Cells along a side.
    side: usize,
    /// `start[c]..start[c + 1]` are cell `c`'s entries in `items`.
    start: Vec<u32>,
    /// Fill cursor per cell while sorting.
    cursor: Vec<u32>,
    /// Each bit's cell.
    cell_of: Vec<u32>,
    /// Bit indices, grouped by cell.
    items: Vec<u32>,
}

impl Grid {
    /// A grid with cells at least `range` wide, for `n` bits.
    fn new(range: f32, n: usize) -> Self {
        let side = ((2.0 * HALF / range).floor() as usize).clamp(3, MAX_CELLS);
        let cells = side * side;
        Self {
            side,
            start: vec![0; cells + 1],
            cursor: vec![0; cells],
            cell_of: vec![0; n],
            items: vec![0; n],
        }
    }

    /// The cell coordinate of `v` along one axis.
    fn coord(&self, v: f32) -> usize {
        let t = (v + HALF) / (2.0 * HALF) * self.side as f32;
        if t.is_finite() {
            (t.max(0.0) as usize).min(self.side - 1)
        } else {
            0
        }
    }

    /// Counting sort of the bits into cells: no allocation.
    fn rebuild(&mut self, pos: &[[f32; 2]]) {
        self.start.fill(0);
        for (i, p) in pos.iter().enumerate() {
            let c = self.coord(p[1]) * self.side + self.coord(p[0]);
            self.cell_of[i] = c as u32;
            self.start[c + 1] += 1;
        }
        for c in 0..self.side * self.side {
            self.start[c + 1] += self.start[c];
        }
        self.cursor
            .copy_from_slice(&self.start[..self.side * self.side]);
        for i in 0..pos.len() {
            let c = self.cell_of[i] as usize;
            self.items[self.cursor[c] as usize] = i as u32;
            self.cursor[c] += 1;
        }
    }
}

/// A swarm of bits.
#[derive(Debug, Clone)]
pub struct SwarmPhenotype {
    params: SwarmParams,
    pos: Vec<[f32; 2]>,
    vel: Vec<[f32; 2]>,
    /// The velocities being computed this step (double buffer).
    next: Vec<[f32; 2]>,
    /// Unit headings of `vel`, computed once a step for every neighbour's use.
    heads: Vec<[f32; 2]>,
    grid: Grid,
    rng: Rng,
    /// Phase offset of the attractor's path.
    phase: f32,
    attractor: [f32; 2],
    time: f32,
    steps: u32,
    coherence_sum: f64,
    coherence_samples: u32,
    compactness_sum: f64,
    compactness_samples: u32,
    /// Σ over the compactness samples of the milling order parameter (the
    /// `milling` descriptor; same samples as compactness).
    milling_sum: f64,
    /// Neighbours the bits took into account this step, and Σ of their
    /// squared distances over the range squared.
    neighbours: u32,
    closeness: f32,
    /// Σ over the steps with any neighbours of the mean squared neighbour
    /// distance over the range squared, and the number of such steps (the
    /// `spacing` descriptor).
    spacing_sum: f64,
    spacing_samples: u32,
    /// Σ over steps and bits of |sin| of the heading change, radians for
    /// small turns (the `turning` descriptor).
    turned: f64,
    background: Rgba,
}

/// The short way from `a` to `b` on the torus (both inside the world).
fn offset(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [short(b[0] - a[0]), short(b[1] - a[1])]
}

/// A coordinate difference of two points in the world, the short way round.
/// Branches rather than `round`: this runs for every neighbour pair.
fn short(d: f32) -> f32 {
    if d > HALF {
        d - 2.0 * HALF
    } else if d < -HALF {
        d + 2.0 * HALF
    } else {
        d
    }
}

/// A position wrapped back into the world.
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

/// `v` over its length; zero for a (never seen) zero vector.
fn unit(v: [f32; 2]) -> [f32; 2] {
    let s = length(v);
    if s > 1e-9 {
        [v[0] / s, v[1] / s]
    } else {
        [0.0, 0.0]
    }
}

/// Keeps a drawn point inside the picture (a long tail at the very edge).
fn in_view(p: [f32; 2]) -> [f32; 2] {
    [
        p[0].clamp(BOUNDS.min_x, BOUNDS.max_x),
        p[1].clamp(BOUNDS.min_y, BOUNDS.max_y),
    ]
}

impl SwarmPhenotype {
    /// Builds the swarm for `params`, scattering the bits with `seed`: a disc
    /// of radius 0.5 round the middle, headings at random.
    pub fn new(params: SwarmParams, seed: u64) -> Self {
        let n = params.count.clamp(MIN_BITS, MAX_BITS);
        let mut rng = Rng::new(seed ^ 0x5a_a2e5);
        let mut pos = Vec::with_capacity(n);
        let mut vel = Vec::with_capacity(n);
        for _ in 0..n {
            let r = 0.5 * rng.unit().sqrt();
            let a = rng.range(0.0, TAU);
            pos.push([r * a.cos(), r * a.sin()]);
            let h = rng.range(0.0, TAU);
            vel.push([params.speed * h.cos(), params.speed * h.sin()]);
        }
        let phase = rng.range(0.0, TAU);
        let mut swarm = Self {
            params,
            next: vel.clone(),
            heads: vel.clone(),
            pos,
            vel,
            grid: Grid::new(params.range, n),
            rng,
            phase,
            attractor: [0.0, 0.0],
            time: 0.0,
            steps: 0,
            coherence_sum: 0.0,
            coherence_samples: 0,
            compactness_sum: 0.0,
            compactness_samples: 0,
            milling_sum: 0.0,
            neighbours: 0,
            closeness: 0.0,
            spacing_sum: 0.0,
            spacing_samples: 0,
            turned: 0.0,
            background: Rgba::from_hsv(params.hue + 0.5, 0.35, 0.16),
        };
        swarm.attractor = swarm.attractor_at(0.0);
        swarm
    }

    /// The scaled genes.
    pub fn params(&self) -> &SwarmParams {
        &self.params
    }

    /// Number of bits.
    pub fn count(&self) -> usize {
        self.pos.len()
    }

    /// The bits' positions.
    pub fn positions(&self) -> &[[f32; 2]] {
        &self.pos
    }

    /// The bits' velocities.
    pub fn velocities(&self) -> &[[f32; 2]] {
        &self.vel
    }

    /// Cells along a side of the neighbour grid.
    pub fn grid_side(&self) -> usize {
        self.grid.side
    }

    /// Where the attractor is at time `t`: a Lissajous path round the middle,
    /// standing still when the orbit gene is 0.
    fn attractor_at(&self, t: f32) -> [f32; 2] {
        let w = self.params.orbit;
        let a = w * t + self.phase;
        // A still attractor sits in the middle; a faster one loops wider.
        let amp = 0.55 * (w / MAX_ORBIT).min(1.0);
        [amp * a.sin(), amp * (1.5 * a + 0.7).sin()]
    }

    /// The polarisation order parameter now: the length of the mean of the
    /// bits' unit velocities, 1 when all move the same way, near 0 when
    /// headings are random.
    pub fn polarisation(&self) -> f32 {
        let mut sum = [0.0f32; 2];
        for v in &self.vel {
            let h = unit(*v);
            sum[0] += h[0];
            sum[1] += h[1];
        }
        length(sum) / self.count().max(1) as f32
    }

    /// The swarm's centroid on the torus: on each axis, the circular mean
    /// of the coordinates seen as angles.
    pub fn centroid(&self) -> [f32; 2] {
        let mut acc = [[0.0f32; 2]; 2];
        for p in &self.pos {
            for k in 0..2 {
                let a = p[k] * PI / HALF;
                acc[k][0] += a.cos();
                acc[k][1] += a.sin();
            }
        }
        [0, 1].map(|k| {
            if acc[k][0].abs() + acc[k][1].abs() < 1e-6 {
                0.0
            } else {
                acc[k][1].atan2(acc[k][0]) * HALF / PI
            }
        })
    }

    /// Mean distance from the bits to the centroid, the short way round.
    pub fn spread(&self) -> f32 {
        self.spread_about(self.centroid())
    }

    /// Mean distance from the bits to `c`, the short way round.
    fn spread_about(&self, c: [f32; 2]) -> f32 {
        let sum: f32 = self.pos.iter().map(|p| length(offset(c, *p))).sum();
        sum / self.count().max(1) as f32
    }

    /// Compactness now: `1 - spread / UNIFORM_SPREAD`, clamped to `[0, 1]`:
    /// 1 for bits all in one spot, 0 for bits scattered over the world.
    pub fn compactness_now(&self) -> f32 {
        self.compactness_about(self.centroid())
    }

    /// Compactness about a centroid `c` already computed.
    fn compactness_about(&self, c: [f32; 2]) -> f32 {
        (1.0 - self.spread_about(c) / UNIFORM_SPREAD).clamp(0.0, 1.0)
    }

    /// The milling order parameter now: the length of the mean over the
    /// bits of their angular momentum about the centroid, each from a unit
    /// offset and a unit velocity. 1 when every bit circles the centre the
    /// same way (a mill, a torus), near 0 for a flock or a buzzing swarm.
    pub fn milling_now(&self) -> f32 {
        self.milling_about(self.centroid())
    }

    /// Milling about a centroid `c` already computed.
    fn milling_about(&self, c: [f32; 2]) -> f32 {
        let mut sum = 0.0f32;
        for (p, v) in self.pos.iter().zip(&self.vel) {
            let r = offset(c, *p);
            let dist = length(r);
            if dist > 1e-6 {
                let h = unit(*v);
                sum += (r[0] * h[1] - r[1] * h[0]) / dist;
            }
        }
        (sum.abs() / self.count().max(1) as f32).clamp(0.0, 1.0)
    }

    /// The `milling` descriptor: mean milling order parameter (see
    /// [`SwarmPhenotype::milling_now`]) over the samples so far.
    pub fn milling(&self) -> f32 {
        if self.compactness_samples == 0 {
            return 0.0;
        }
        (self.milling_sum / f64::from(self.compactness_samples)) as f32
    }

    /// The `spacing` descriptor: how spread out a bit's neighbours are
    /// within its range, as twice the mean squared distance to them over the
    /// range squared, clamped to 1, averaged over the steps: 0 for bits
    /// piled on top of each other, about 1 for neighbours scattered at
    /// random over the disc of the range (or kept apart by separation);
    /// 0 while no bit has had a neighbour.
    pub fn spacing(&self) -> f32 {
        if self.spacing_samples == 0 {
            return 0.0;
        }
        (2.0 * self.spacing_sum / f64::from(self.spacing_samples)).clamp(0.0, 1.0) as f32
    }

    /// The `turning` descriptor: each bit's mean turning rate `r`, radians a
    /// second, as `r / (r + TURNING_HALF)`: 0 for bits gliding straight on,
    /// towards 1 for jittery, zigzagging ones.
    pub fn turning(&self) -> f32 {
        if self.time <= 0.0 {
            return 0.0;
        }
        let r = (self.turned / self.count().max(1) as f64 / f64::from(self.time)) as f32;
        (r / (r + TURNING_HALF)).clamp(0.0, 1.0)
    }

    /// The `coherence` fitness: mean polarisation over the samples so far.
    pub fn coherence(&self) -> f32 {
        if self.coherence_samples == 0 {
            return 0.0;
        }
        (self.coherence_sum / f64::from(self.coherence_samples)) as f32
    }

    /// The `compactness` fitness: mean compactness over the samples so far.
    pub fn compactness(&self) -> f32 {
        if self.compactness_samples == 0 {
            return 0.0;
        }
        (self.compactness_sum / f64::from(self.compactness_samples)) as f32
    }

    /// The steering of bit `i` from its neighbours, the attractor and noise:
    /// its new velocity.
    fn steer(&mut self, i: usize, dt: f32) -> [f32; 2] {
        let p = &self.params;
        let grid = &self.grid;
        let me = self.pos[i];
        let v = self.vel[i];
        let h = match self.heads[i] {
            [0.0, 0.0] => [1.0, 0.0],
            h => h,
        };
        let r2 = p.range * p.range;
        let space2 = p.space * p.space;
        let mut count = 0usize;
        let mut centre = [0.0f32; 2];
        let mut heading = [0.0f32; 2];
        let mut push = [0.0f32; 2];
        // Σ squared distance to the neighbours, for the spacing descriptor.
        let mut near2 = 0.0f32;
        let side = grid.side;
        let (cx, cy) = (grid.coord(me[0]), grid.coord(me[1]));
        'cells: for dy in [0, 1, side - 1] {
            for dx in [0, 1, side - 1] {
                let c = ((cy + dy) % side) * side + (cx + dx) % side;
                let (a, b) = (grid.start[c] as usize, grid.start[c + 1] as usize);
                for &j in &grid.items[a..b] {
                    let j = j as usize;
                    if j == i {
                        continue;
                    }
                    // `offset` by hand: this is the innermost loop, and an
                    // unoptimised build pays for every call.
                    let q = &self.pos[j];
                    let mut d = [q[0] - me[0], q[1] - me[1]];
                    for c in &mut d {
                        if *c > HALF {
                            *c -= 2.0 * HALF;
                        } else if *c < -HALF {
                            *c += 2.0 * HALF;
                        }
                    }
                    let d2 = d[0] * d[0] + d[1] * d[1];
                    if d2 >= r2 || d2 < 1e-12 {
                        continue;
                    }
                    centre[0] += d[0];
                    centre[1] += d[1];
                    near2 += d2;
                    let w = self.heads[j];
                    heading[0] += w[0];
                    heading[1] += w[1];
                    if d2 < space2 {
                        let dist = d2.sqrt();
                        let k = (1.0 - dist / p.space) / dist;
                        push[0] -= d[0] * k;
                        push[1] -= d[1] * k;
                    }
                    count += 1;
                    if count >= MAX_NEIGHBOURS {
                        break 'cells;
                    }
                }
            }
        }
        let mut acc = [0.0f32; 2];
        if count > 0 {
            let n = count as f32;
            let pl = length(push);
            let push_scale = if pl > 3.0 { 3.0 / pl } else { 1.0 };
            for k in 0..2 {
                acc[k] += p.cohesion * centre[k] / n / p.range;
                acc[k] += p.alignment * (heading[k] / n - h[k]);
                acc[k] += p.separation * push[k] * push_scale;
            }
        }
        if p.attractor > 0.0 {
            let d = offset(me, self.attractor);
            let dist = length(d);
            if dist > 1e-6 {
                let pull = p.attractor * (dist / 0.3).min(1.0) / dist;
                acc[0] += d[0] * pull;
                acc[1] += d[1] * pull;
            }
        }
        if p.noise > 0.0 {
            // A random kick, uniform in a square of half-side 1.2 (no
            // trigonometry: this runs for every bit every step).
            acc[0] += p.noise * self.rng.range(-1.2, 1.2);
            acc[1] += p.noise * self.rng.range(-1.2, 1.2);
        }
        // Forces are in units of the cruising speed, so the genes mean the
        // same whatever the speed.
        let gain = p.agility * p.speed * dt;
        let mut nv = [v[0] + acc[0] * gain, v[1] + acc[1] * gain];
        let ns = length(nv);
        let dir = if ns > 1e-9 && ns.is_finite() {
            [nv[0] / ns, nv[1] / ns]
        } else {
            h
        };
        // Relax toward the cruising speed, within half to twice it.
        let ns = if ns.is_finite() { ns } else { p.speed };
        let target =
            (ns + (p.speed - ns) * (2.0 * dt).min(1.0)).clamp(0.5 * p.speed, 2.0 * p.speed);
        nv = [dir[0] * target, dir[1] * target];
        self.neighbours += count as u32;
        self.closeness += near2 / r2;
        nv
    }

    /// Appends bit `i`.
    fn draw_bit(&self, i: usize, out: &mut DrawList) {
        let p = &self.params;
        let q = self.pos[i];
        let v = self.vel[i];
        let s = length(v);
        let h = if s > 1e-9 {
            [v[0] / s, v[1] / s]
        } else {
            [1.0, 0.0]
        };
        let n = [-h[1], h[0]];
        let k = i as f32 / self.count() as f32 - 0.5;
        let color = Rgba::from_hsv(p.hue + p.palette * k, 0.7, 0.95);
        let size = p.size;
        let len = size * p.tail;
        match p.shape {
            1 => out.polygon(
                [
                    in_view([q[0] + h[0] * len * 0.6, q[1] + h[1] * len * 0.6]),
                    in_view([
                        q[0] - h[0] * len * 0.4 + n[0] * size,
                        q[1] - h[1] * len * 0.4 + n[1] * size,
                    ]),
                    in_view([
                        q[0] - h[0] * len * 0.4 - n[0] * size,
                        q[1] - h[1] * len * 0.4 - n[1] * size,
                    ]),
                ],
                color,
            ),
            2 => {
                // The streak stretches with speed: fast bits leave longer tails.
                let stretch = len * (s / p.speed).clamp(0.5, 2.0);
                out.line(
                    in_view([q[0] - h[0] * stretch, q[1] - h[1] * stretch]),
                    q,
                    Rgba::new(color.r, color.g, color.b, 150),
                    size,
                );
                out.disc(q, 0.7 * size, color);
            }
            _ => out.disc(q, size, color),
        }
    }
}

impl Species for Swarm {
    type Phenotype = SwarmPhenotype;

    fn manifest() -> Manifest {
        Manifest::new("swarm", "Swarm", "1.0.0")
            .explanation(
                "Swarming, schooling, flocking bits: each bit steers by its neighbours alone, and \
                 the group's shape emerges. Bits sets how many. Each bit sees the \
                 neighbours within its Range and steers toward their centre (Cohesion), away \
                 from any inside its Personal space (Separation) and along their mean heading \
                 (Alignment); Noise makes it wander and the Attractor pulls it toward a point \
                 that moves round the middle (Orbit sets how fast). Speed is its cruising speed, \
                 Agility how quickly it answers the forces. Strong alignment gives streaming \
                 flocks and schools, cohesion without alignment buzzing swarms, both with a \
                 strong attractor milling balls; Hue, Palette, Size, Shape (dots, darts or \
                 streaks) and Tail give each its look. The world wraps around: a flock leaving \
                 one edge comes back at the other. The coherence fitness rewards bits that move \
                 together (the polarisation: the length of the mean of their unit velocities, 1 \
                 when all fly the same way, averaged over the evaluation); the compactness \
                 fitness rewards a tight group (1 minus the mean distance to the swarm's centre \
                 over that of bits scattered evenly, averaged over the evaluation).",
            )
            .declare(&SLOTS)
            // The swarm's centroid is the tracked point for the gesture tool.
            .capability(Capabilities::HEAD)
            .duration(8.0)
            .view(View::plane(BOUNDS))
    }

    fn build(genes: &Genes<'_>, seed: u64) -> Result<SwarmPhenotype, String> {
        Ok(SwarmPhenotype::new(SwarmParams::from_genes(genes), seed))
    }
}

impl Phenotype for SwarmPhenotype {
    fn step(&mut self, dt: f32) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        let dt = dt.min(0.05);
        self.grid.rebuild(&self.pos);
        let mut turned = 0.0f32;
        for (h, v) in self.heads.iter_mut().zip(&self.vel) {
            let now = unit(*v);
            // The last step's heading against this one's: |sin| of the turn.
            turned += (h[0] * now[1] - h[1] * now[0]).abs();
            *h = now;
        }
        self.turned += f64::from(turned);
        self.neighbours = 0;
        self.closeness = 0.0;
        for i in 0..self.pos.len() {
            let v = self.steer(i, dt);
            self.next[i] = v;
        }
        std::mem::swap(&mut self.vel, &mut self.next);
        for (p, v) in self.pos.iter_mut().zip(&self.vel) {
            *p = wrap([p[0] + v[0] * dt, p[1] + v[1] * dt]);
        }
        self.time += dt;
        self.attractor = self.attractor_at(self.time);
        self.steps = self.steps.wrapping_add(1);
        self.coherence_sum += f64::from(self.polarisation());
        self.coherence_samples += 1;
        if self.neighbours > 0 {
            self.spacing_sum += f64::from(self.closeness / self.neighbours as f32);
            self.spacing_samples += 1;
        }
        if self.steps % COMPACTNESS_EVERY == 1 {
            // One centroid (four trigonometric calls a bit) for both measures.
            let c = self.centroid();
            self.compactness_sum += f64::from(self.compactness_about(c));
            self.milling_sum += f64::from(self.milling_about(c));
            self.compactness_samples += 1;
        }
    }

    fn draw(&self, out: &mut DrawList) {
        out.rect([-HALF, -HALF], [HALF, HALF], self.background);
        if self.params.attractor > 0.05 {
            let a = (40.0 + 100.0 * self.params.attractor / MAX_ATTRACTOR) as u8;
            out.circle(self.attractor, 0.03, Rgba::new(255, 255, 255, a), 0.006);
        }
        for i in 0..self.count() {
            self.draw_bit(i, out);
        }
    }

    fn fitness(&self, terms: &mut [f32]) {
        terms[SLOTS.coherence] = self.coherence();
        terms[SLOTS.compactness] = self.compactness();
    }

    fn descriptor(&self, out: &mut [f32]) {
        out[SLOTS.milling] = self.milling();
        out[SLOTS.spacing] = self.spacing();
        out[SLOTS.turning] = self.turning();
    }

    fn head(&self) -> Option<Point3> {
        let c = self.centroid();
        Some(Point3::new(c[0], c[1], 0.0))
    }
}

export_species!(Swarm);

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

    /// Mean terms over a few seeds.
    fn mean_terms(genes: &[f32], seconds: f32) -> [f32; 2] {
        let seeds = 4;
        let mut sum = [0.0; 2];
        for s in 0..seeds {
            let mut p = testing::build::<Swarm>(genes, s);
            testing::run(&mut p, seconds);
            let t = testing::fitness(&p, 2);
            sum[0] += t[0] / seeds as f32;
            sum[1] += t[1] / seeds as f32;
        }
        sum
    }

    #[test]
    fn manifest_is_valid_and_as_specified() {
        let m = Swarm::manifest();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.id.as_str(), "swarm");
        assert_eq!(m.genes.len(), GENES);
        assert_eq!(m.gene_index("bits"), Some(SLOTS.bits.index()));
        assert_eq!(m.gene_index("alignment"), Some(SLOTS.alignment.index()));
        assert_eq!(m.gene_index("tail"), Some(SLOTS.tail.index()));
        assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
        let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
        assert_eq!(ids, ["coherence", "compactness"]);
        assert!(m.fitness.iter().all(|f| f.sense.sign() == Some(1.0)));
    }

    #[test]
    fn passes_the_sdk_checks_and_is_deterministic() {
        assert_eq!(testing::check_species::<Swarm>(12, 4.0), Ok(()));
    }

    #[test]
    fn every_genome_stays_in_the_world_and_in_view() {
        let mut rng = Rng::new(21);
        let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
        genomes.extend((0..16).map(|_| testing::random_genes(&mut rng, GENES)));
        for (k, g) in genomes.iter().enumerate() {
            let mut p = testing::build::<Swarm>(g, k as u64);
            let n = p.count();
            assert!((MIN_BITS..=MAX_BITS).contains(&n));
            for _ in 0..8 {
                testing::run(&mut p, 0.5);
                assert_eq!(p.count(), n);
                for (q, v) in p.positions().iter().zip(p.velocities()) {
                    assert!(q.iter().all(|x| x.is_finite() && x.abs() <= HALF), "{q:?}");
                    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
                }
                let out = testing::draw(&p);
                for q in out.points() {
                    assert!(q.is_finite() && BOUNDS.contains(q.x, q.y), "{q:?} {g:?}");
                }
                let t = testing::fitness(&p, 2);
                assert!(
                    t.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
                    "{t:?}"
                );
            }
        }
    }

    #[test]
    fn the_neighbour_grid_finds_exactly_the_bits_in_range() {
        let mut p = testing::build::<Swarm>(&genes_with(&[(SLOTS.bits.index(), 1.0)]), 3);
        testing::run(&mut p, 1.0);
        p.grid.rebuild(&p.pos);
        let n = p.count();
        // Every bit is in exactly one cell, the one its position says.
        let mut seen = vec![false; n];
        for c in 0..p.grid.side * p.grid.side {
            for &j in &p.grid.items[p.grid.start[c] as usize..p.grid.start[c + 1] as usize] {
                let j = j as usize;
                assert!(!seen[j]);
                seen[j] = true;
                let q = p.pos[j];
                assert_eq!(p.grid.coord(q[1]) * p.grid.side + p.grid.coord(q[0]), c);
            }
        }
        assert!(seen.iter().all(|&s| s));
        // Cells are at least a range wide, so the 3 × 3 block holds every
        // neighbour in range (checked against all pairs).
        let cell = 2.0 * HALF / p.grid.side as f32;
        assert!(cell >= p.params.range);
        for i in 0..n {
            let (cx, cy) = (p.grid.coord(p.pos[i][0]), p.grid.coord(p.pos[i][1]));
            for j in 0..n {
                if length(offset(p.pos[i], p.pos[j])) < p.params.range {
                    let (jx, jy) = (p.grid.coord(p.pos[j][0]), p.grid.coord(p.pos[j][1]));
                    let near = |a: usize, b: usize| {
                        let d = (a + p.grid.side - b) % p.grid.side;
                        d <= 1 || d == p.grid.side - 1
                    };
                    assert!(near(cx, jx) && near(cy, jy), "{i} {j}");
                }
            }
        }
    }

    #[test]
    fn polarisation_and_compactness_measure_what_they_say() {
        let mut p = testing::build::<Swarm>(&genes_with(&[(SLOTS.bits.index(), 0.0)]), 1);
        let n = p.count();
        // All the same way: polarisation 1. Half one way, half the other: 0.
        p.vel.iter_mut().for_each(|v| *v = [0.3, 0.4]);
        assert!((p.polarisation() - 1.0).abs() < 1e-5);
        for (i, v) in p.vel.iter_mut().enumerate() {
            *v = if i % 2 == 0 { [0.5, 0.0] } else { [-0.2, 0.0] };
        }
        assert!(p.polarisation() < 1e-5);
        // All in one spot, even across the wrap: compactness 1.
        for (i, q) in p.pos.iter_mut().enumerate() {
            *q = if i % 2 == 0 {
                [0.999, -0.999]
            } else {
                [-0.999, 0.999]
            };
        }
        assert!(p.compactness_now() > 0.99, "{}", p.compactness_now());
        // A ring of radius 0.5 round any point: spread 0.5.
        for (i, q) in p.pos.iter_mut().enumerate() {
            let a = TAU * i as f32 / n as f32;
            *q = wrap([0.8 + 0.5 * a.cos(), 0.5 * a.sin()]);
        }
        assert!((p.spread() - 0.5).abs() < 0.02, "{}", p.spread());
        let expected = 1.0 - 0.5 / UNIFORM_SPREAD;
        assert!((p.compactness_now() - expected).abs() < 0.03);
        // Evenly scattered over the world: compactness near 0.
        let mut rng = Rng::new(4);
        let mut big = testing::build::<Swarm>(&genes_with(&[(SLOTS.bits.index(), 1.0)]), 1);
        for q in big.pos.iter_mut() {
            *q = [rng.range(-HALF, HALF), rng.range(-HALF, HALF)];
        }
        assert!(big.compactness_now() < 0.1, "{}", big.compactness_now());
        // The fitness terms are the means of these samples.
        let mut r = testing::build::<Swarm>(&genes_with(&[]), 2);
        let mut pol = 0.0f64;
        for _ in 0..120 {
            r.step(testing::DT);
            pol += f64::from(r.polarisation());
        }
        let t = testing::fitness(&r, 2);
        assert!((t[0] - (pol / 120.0) as f32).abs() < 1e-4, "{t:?}");
        assert!(t[1] > 0.0 && t[1] <= 1.0);
    }

    #[test]
    fn descriptors_are_in_range_differ_and_mean_what_they_say() {
        let m = Swarm::manifest();
        let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
        assert_eq!(ids, ["milling", "spacing", "turning"]);
        assert!(m.capabilities.contains(Capabilities::DESCRIPTORS));
        assert!(m.capabilities.contains(Capabilities::HEAD));
        // A whole default evaluation: mills take a few seconds to form.
        let describe = |g: &[f32], seed: u64| {
            let mut p = testing::build::<Swarm>(g, seed);
            testing::run(&mut p, 8.0);
            let mut out = [0.0; 3];
            p.descriptor(&mut out);
            out
        };
        let mut rng = Rng::new(31);
        let found: Vec<[f32; 3]> = (0..6)
            .map(|k| describe(&testing::random_genes(&mut rng, GENES), k))
            .collect();
        // Every descriptor tells random swarms apart.
        let spread = testing::descriptor_spread(&found).unwrap_or_else(|e| panic!("{e}"));
        for (i, s) in spread.iter().enumerate() {
            assert!(*s > 0.1, "descriptor {i}: {found:?}");
        }
        // Milling: a ring circling its centre is a mill, the same ring
        // flying one way is not.
        let mut p = testing::build::<Swarm>(&genes_with(&[(SLOTS.bits.index(), 0.0)]), 1);
        let n = p.count();
        for i in 0..n {
            let a = TAU * i as f32 / n as f32;
            p.pos[i] = [0.4 * a.cos(), 0.4 * a.sin()];
            p.vel[i] = [-0.3 * a.sin(), 0.3 * a.cos()];
        }
        assert!(p.milling_now() > 0.99, "{}", p.milling_now());
        p.vel.iter_mut().for_each(|v| *v = [0.3, 0.1]);
        assert!(p.milling_now() < 0.01, "{}", p.milling_now());
        // Spacing: bits piled into one spot against bits scattered evenly.
        let spacing = |spread: f32| {
            let mut p = testing::build::<Swarm>(&genes_with(&[(SLOTS.bits.index(), 1.0)]), 1);
            let mut rng = Rng::new(5);
            for q in p.pos.iter_mut() {
                *q = [rng.range(-spread, spread), rng.range(-spread, spread)];
            }
            p.step(testing::DT);
            p.spacing()
        };
        let (piled, scattered) = (spacing(0.005), spacing(HALF));
        assert!(piled < 0.05 && scattered > 0.7, "{piled} vs {scattered}");
        // Turning: noisy bits zigzag, quiet ones with nothing to answer glide.
        let quiet = [
            (SLOTS.cohesion.index(), 0.0),
            (SLOTS.separation.index(), 0.0),
            (SLOTS.alignment.index(), 0.0),
            (SLOTS.attractor.index(), 0.0),
        ];
        let glide = describe(
            &genes_with(&[&quiet[..], &[(SLOTS.noise.index(), 0.0)]].concat()),
            2,
        )[2];
        let zigzag = describe(
            &genes_with(&[&quiet[..], &[(SLOTS.noise.index(), 1.0)]].concat()),
            2,
        )[2];
        assert!(glide < 0.01 && zigzag > 0.3, "{glide} vs {zigzag}");
    }

    #[test]
    fn strong_alignment_scores_more_coherence_than_none() {
        let genes = |alignment: f32| {
            genes_with(&[
                (SLOTS.alignment.index(), alignment),
                (SLOTS.attractor.index(), 0.0),
                (SLOTS.noise.index(), 0.3),
                (SLOTS.bits.index(), 0.4),
            ])
        };
        let none = mean_terms(&genes(0.0), 8.0)[0];
        let strong = mean_terms(&genes(1.0), 8.0)[0];
        assert!(strong > 0.7, "{strong}");
        assert!(strong > none + 0.3, "{none} vs {strong}");
    }

    #[test]
    fn cohesion_and_an_attractor_make_a_tighter_swarm() {
        let genes = |cohesion: f32, attractor: f32| {
            genes_with(&[
                (SLOTS.cohesion.index(), cohesion),
                (SLOTS.attractor.index(), attractor),
                (SLOTS.separation.index(), 0.2),
                (SLOTS.noise.index(), 0.3),
                (SLOTS.bits.index(), 0.4),
            ])
        };
        let loose = mean_terms(&genes(0.0, 0.0), 8.0)[1];
        let tight = mean_terms(&genes(1.0, 0.0), 8.0)[1];
        let held = mean_terms(&genes(1.0, 1.0), 8.0)[1];
        assert!(tight > loose + 0.05, "{loose} vs {tight}");
        assert!(held > loose + 0.1, "{loose} vs {held}");
    }

    #[test]
    fn random_swarms_look_different() {
        let mut rng = Rng::new(17);
        let pictures: Vec<_> = (0..4)
            .map(|k| {
                let g = testing::random_genes(&mut rng, GENES);
                let mut p = testing::build::<Swarm>(&g, k);
                testing::run(&mut p, 1.0);
                (p.count(), testing::draw(&p))
            })
            .collect();
        for i in 0..4 {
            for j in i + 1..4 {
                assert_ne!(pictures[i].0, pictures[j].0, "bit counts {i} {j}");
                assert_ne!(
                    pictures[i].1.commands()[0].color,
                    pictures[j].1.commands()[0].color
                );
            }
        }
    }
}
