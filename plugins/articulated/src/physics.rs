//! Appendix C's qualitative physics: gravity, inertia, translational and
//! angular momentum, friction and damping, with the body rigid against the
//! outside world.
//!
//! The figure is one rigid body whose shape the motor changes. Its state is
//! the position and velocity of its centre of mass, its orientation, and its
//! angular momentum about the centre of mass. Each step:
//!
//! 1. The motor sets the new shape (joint angles at the new time). Shape
//!    changes never move the centre of mass (see [`crate::kinematics`]), and
//!    angular momentum is kept: swinging a limb one way turns the rest of the
//!    body the other way, as a falling cat does.
//! 2. Gravity accelerates the body; air damping slows its translation and
//!    rotation a little.
//! 3. Every node at the ground, or about to pass below it during the step,
//!    is a contact. A contact point's velocity is the body's velocity at
//!    that point plus the motor's motion of it (the latter capped at
//!    [`Params::max_push`]: the motors never give way, so the ground does).
//!    An impulse at the contact changes *only* the figure's overall
//!    velocity and angular velocity (never its joint angles) so that the
//!    point stops going down (and bounces back a little when the body hit
//!    hard: restitution is the thesis' "dampening constant") and stops
//!    sliding as far as Coulomb friction allows. Where the impulse lands relative to the
//!    centre of mass decides what it does, which gives appendix C's four
//!    collision responses:
//!    1. *vertical translational velocity*: a contact right under the centre
//!       of mass turns its downward motion into an upward push of the whole
//!       figure: a bounce;
//!    2. *angular velocity in the vertical planes*: the further the contact
//!       is from straight below the centre of mass, the more of its downward
//!       motion becomes a turn of the figure (tipping) and the less a bounce;
//!    3. *horizontal translational velocity*: friction turns a contact's
//!       horizontal motion into an opposite push of the whole figure (a foot
//!       sweeping back pushes the body forward);
//!    4. *angular velocity about the vertical axis*: when that horizontal
//!       motion is perpendicular to the horizontal line from the contact to
//!       the centre of mass, the push turns the figure about the vertical.
//!
//!    The amount of each is set by how hard the contact moves: the
//!    impulse is what it takes to stop that motion.
//! 4. The body moves and turns; a node left below the ground lifts the whole
//!    figure (it never sinks).
//!
//! The vertical and the horizontal responses are solved apart, as the
//! appendix describes them: vertical impulses lift and tip the figure (1, 2),
//! friction slides it and turns it about the vertical (3, 4) but never tips
//! it, so a planted foot sweeping back pushes the figure along instead of
//! knocking it over. Each is solved over all contacts at once (projected
//! Jacobi with accumulated clamping, to convergence), which is what lets a
//! figure stand on several feet and makes the result independent of the
//! order of the contacts: a mirror-symmetric motion goes nowhere. Contacts
//! are small soles ([`Params::sole`]): they resist tipping as far as their
//! load allows, so a figure can balance over a foot. In 2D everything stays
//! in the x/y plane: positions, velocities and rotations about z only.

use glam::{Mat2, Mat3, Mat3A, Quat, Vec2, Vec3, Vec3A};

use crate::kinematics::Pose;
use crate::plan::{Dim, Plan};

/// The physics constants. The defaults are tuned for figures about a unit
/// tall, in metres and seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Downward acceleration, units per second².
    pub gravity: f32,
    /// Fraction of a hard contact's downward speed given back as a bounce
    /// (the ground and the figure absorb the rest).
    pub restitution: f32,
    /// Contacts slower than this (units per second) do not bounce at all, so
    /// a figure at rest stays at rest.
    pub bounce_speed: f32,
    /// Coulomb friction coefficient: the sideways impulse at a contact is at
    /// most this times its normal impulse.
    pub friction: f32,
    /// Air damping of translation, per second.
    pub linear_damping: f32,
    /// Air damping of rotation, per second.
    pub angular_damping: f32,
    /// The most passes of each contact solve per step (it usually converges
    /// in far fewer: see the solver's `TOLERANCE`).
    pub iterations: u32,
    /// A node lower than this counts as touching the ground.
    pub margin: f32,
    /// Speeds are capped here (units or radians per second): no genome can
    /// make the simulation blow up.
    pub max_speed: f32,
    /// The fastest a limb's own motion can push against the ground (units
    /// per second). Motors are time-based and never give way, so without
    /// this a whipping chain of limbs would launch the figure like a
    /// catapult; beyond it the ground gives (the figure is lifted out
    /// without being thrown).
    pub max_push: f32,
    /// Contacts are small soles, not points: together they resist the
    /// figure tipping with up to this many units times their total vertical
    /// impulse (the half-length of a foot), and twisting about the vertical
    /// with up to `friction` times that. A figure can stand on one foot
    /// while its centre of mass is within this of the foot; beyond it, it
    /// falls.
    pub sole: f32,
    /// The time step of the physics, seconds ([`crate::SUBSTEP`] unless a
    /// species says otherwise): a figure steps at this whatever the host's
    /// step. A coarser step is cheaper; [`Params::coarse`] says what it
    /// does to the gaits.
    pub substep: f32,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            gravity: 9.8,
            restitution: 0.15,
            bounce_speed: 0.5,
            friction: 1.0,
            linear_damping: 0.1,
            angular_damping: 0.4,
            iterations: 16,
            margin: 1e-3,
            max_speed: 60.0,
            max_push: 3.0,
            sole: 0.15,
            substep: crate::SUBSTEP,
        }
    }
}

impl Params {
    /// These constants stepped at 1/60 s, one physics step per host frame
    /// (not two); the contacts, being speculative, stay stable. The
    /// Vertebrates' figure-steps bench runs 20% faster for the largest body
    /// and 60% for random ones (the per-step bookkeeping stays). Measured
    /// with the gait report (default weights, population 100, 30
    /// generations, seeds 1-20), walkers (mean travel 3 or more, flip 1 or
    /// less) / seeds meeting every target of issue 22:
    ///
    /// | species | at 1/120 s | at 1/60 s |
    /// | --- | --- | --- |
    /// | stick figure 2D | 11 / 10 | 16 / 15 |
    /// | stick figure 3D, variable morphology | 19 / 0 | 20 / 4 (its feet slide less) |
    /// | Vertebrates | 12 / 0 | 10 / 0 |
    /// | stick figure 2D, variable morphology | 11 / 11 | 6 / 3 (its bounders land short) |
    ///
    /// The last keeps 1/120 s.
    pub fn coarse(self) -> Self {
        Self {
            substep: 1.0 / 60.0,
            ..self
        }
    }

    /// Feet that grip: the defaults with the limbs pushing against the
    /// ground up to 10 units per second (not 3) and friction 2 (not 1), so a
    /// foot sweeping back under a running figure stays planted instead of
    /// sliding, and rotation damped at 1.5 per second (not 0.4), so a
    /// bounding figure rocks less. Stick figure 2D's evolved walkers slid
    /// 0.19 to 0.58 of their travel with the defaults and 0.05 to 0.32 with
    /// the grip (gait report, seeds 1-10, one-way knees, the gait terms
    /// weighed, 0.8 to 2.5 Hz). Seeds
    /// 1-20 meeting every target: 7 with the grip alone, 10 with the
    /// damping too and the rhythm slowed to 1.3 Hz at most (the damping
    /// alone, at 1.6 Hz, bred faster gaits that rocked: 4). Stick figure
    /// 2D, variable morphology, uses it too (11 of 20, against 8), and so do
    /// the Vertebrates from version 2.0.0 (4 of 20 meet every target,
    /// against none; their best's feet slide at most a quarter of its
    /// travel on 8 seeds, against 5), and stick figure 3D, variable
    /// morphology, from 2.2.0 (10 of 20, against 4).
    pub fn planted() -> Self {
        Self {
            friction: 2.0,
            max_push: 10.0,
            angular_damping: 1.5,
            ..Self::default()
        }
    }
}

/// Limbs are rods with some thickness: this much inertia per unit mass about
/// every axis keeps a straight figure from having none about its length.
const INERTIA_FLOOR: f32 = 0.002;

/// One ground contact during a step.
#[derive(Debug, Clone, Copy, Default)]
struct Contact {
    /// From the centre of mass to the contact, world frame.
    r: Vec3,
    /// The motor's velocity of the contact point, world frame.
    u: Vec3,
    /// `(r.z, 0, -r.x)`: minus the angular momentum `r × ŷ` a unit vertical
    /// impulse at the contact gives the figure. A turn `ω` moves the contact
    /// vertically at `(ω × r).y = -ω · tip`.
    tip: Vec3,
    /// The angular velocity a unit vertical impulse there gives the figure:
    /// `-I⁻¹ tip`.
    tip_turn: Vec3,
    /// Vertical velocity change per unit vertical impulse.
    k_normal: f32,
    /// Inverse of the horizontal (x, z) velocity-per-impulse matrix.
    k_tangent_inv: Mat2,
    /// The vertical velocity the contact should leave with.
    target: f32,
    /// Vertical impulse so far (never negative: the ground only pushes).
    normal: f32,
    /// Horizontal impulse so far (x, z), inside the friction cone.
    tangent: Vec2,
}

/// The inertia tensor of the shape `now` about its centre of mass, and the
/// angular momentum of the change from `before` to `now` over `1 / inv_h`
/// seconds, both in the body frame.
///
/// Each limb is a uniform rod: its mass `m` (its length) at its midpoint
/// `x`, plus `m l² / 12` about every axis across its direction `d`. So the
/// tensor is `(Σ m |x|² + s) I - Σ (m x xᵀ + s d dᵀ)` with `s = m l² / 12`
/// (`|d| = 1`), accumulated as its six distinct entries.
fn mass_properties(plan: &Plan, now: &Pose, before: &Pose, inv_h: f32, mass: f32) -> (Mat3, Vec3) {
    let mut trace = INERTIA_FLOOR * mass;
    // The tensor's diagonal (xx, yy, zz) and off-diagonal (xy, xz, yz)
    // sums, in SIMD vectors.
    let (mut diagonal, mut off) = (Vec3A::ZERO, Vec3A::ZERO);
    let mut momentum = Vec3A::ZERO;
    let limbs = plan.limbs().iter();
    let now_limbs = now.mids().iter().zip(now.dirs());
    let before_limbs = before.mids().iter().zip(before.dirs());
    for (limb, ((&x, d), (&x0, d0))) in limbs.zip(now_limbs.zip(before_limbs)) {
        let m = limb.length;
        let spin = m * m * m / 12.0;
        let (mx, sd) = (x * m, d * spin);
        trace += mx.dot(x) + spin;
        diagonal += mx * x + sd * d;
        off += Vec3A::new(mx.x, mx.x, mx.y) * Vec3A::new(x.y, x.z, x.z)
            + Vec3A::new(sd.x, sd.x, sd.y) * Vec3A::new(d.y, d.z, d.z);
        // x × (x - x0) = x0 × x, and the same for d. (In floats a limb that
        // did not move leaves a rounding-sized momentum, about 1e-7 of its
        // own; the tuned gaits rest on this form, so it stays.)
        momentum += x0.cross(mx) + d0.cross(sd);
    }
    let (dg, of) = (trace - diagonal, -off);
    let inertia = Mat3::from_cols(
        Vec3::new(dg.x, of.x, of.y),
        Vec3::new(of.x, dg.y, of.z),
        Vec3::new(of.y, of.z, dg.z),
    );
    (inertia, Vec3::from(momentum * inv_h))
}

/// The contact solver stops once no pass changes a contact's velocity by
/// more than this (units per second): converged, the answer no longer
/// depends on the order contacts are visited in.
const TOLERANCE: f32 = 1e-5;

/// Softness of the vertical contacts, as a fraction of each contact's
/// response: a little give makes the share of the weight each foot carries
/// unique (a figure on four feet has many exact answers, and which one a
/// sequential solver finds depends on the order it visits the feet in).
const SOFTNESS: f32 = 0.02;

/// Responses 1 and 2: each contact's vertical impulse (never pulling) stops
/// its point going down, moving the whole figure up and turning it in the
/// vertical planes through its full inertia. Projected Jacobi with
/// accumulated impulses: every contact's correction in a pass is computed
/// from the same velocities and applied together (a share each), so the
/// answer does not depend on the order of the contacts and a mirrored
/// motion gives a mirrored result. Then the soles (see
/// [`Params::sole`]) resist the tipping that leaves, with the load of all
/// contacts together, and a last uniform lift stops any point that the
/// soles' correction left coming down.
fn solve_vertical(
    contacts: &mut [Contact],
    v: &mut Vec3,
    omega: &mut Vec3,
    inv_m: f32,
    iw_inv: Mat3,
    p: &Params,
) {
    let n = contacts.len();
    if n == 0 {
        return;
    }
    let relax = 1.0 / n as f32;
    for _ in 0..p.iterations {
        let (mut dv, mut dw, mut change) = (0.0f32, Vec3::ZERO, 0.0f32);
        for c in contacts.iter_mut() {
            let vp = v.y - omega.dot(c.tip) + c.u.y;
            let soft = SOFTNESS * c.k_normal;
            let step = (c.target - vp - soft * c.normal) / (c.k_normal + soft);
            let total = (c.normal + relax * step).max(0.0);
            let dj = total - c.normal;
            c.normal = total;
            dv += dj * inv_m;
            dw += c.tip_turn * dj;
            change = change.max((dj * c.k_normal).abs());
        }
        v.y += dv;
        // Tipping only: a turn about the vertical is friction's to give
        // (and moves no point up or down).
        omega.x += dw.x;
        omega.z += dw.z;
        if change < TOLERANCE {
            break;
        }
    }
    // The soles: an angular impulse about the horizontal axes that stops
    // the tipping, within what the load allows.
    let load: f32 = contacts.iter().map(|c| c.normal).sum();
    let k_tilt_inv = Mat2::from_cols(
        Vec2::new(iw_inv.x_axis.x, iw_inv.x_axis.z),
        Vec2::new(iw_inv.z_axis.x, iw_inv.z_axis.z),
    )
    .inverse();
    let tilt = (-(k_tilt_inv * Vec2::new(omega.x, omega.z))).clamp_length_max(p.sole * load);
    if tilt.is_finite() {
        let turn = iw_inv * Vec3::new(tilt.x, 0.0, tilt.y);
        omega.x += turn.x;
        omega.z += turn.z;
    }
    // Less tipping can leave a point coming down that the tipping had
    // lifted: lift the whole figure by what the worst of them needs.
    let lift = contacts
        .iter()
        .map(|c| c.target - (v.y - omega.dot(c.tip) + c.u.y))
        .fold(0.0f32, f32::max);
    v.y += lift;
    // That lift is the ground's push too: share it out as load (for
    // friction), in proportion to what each contact already carries.
    let extra = lift / inv_m;
    for c in contacts.iter_mut() {
        c.normal += if load > 0.0 {
            extra * c.normal / load
        } else {
            extra / n as f32
        };
    }
}

/// Responses 3 and 4: each contact's friction (inside the Coulomb cone of
/// its vertical impulse) stops its point sliding as far as it can, sliding
/// the whole figure the other way and turning it about the vertical. It
/// never tips the figure: that is the vertical impulses' work, so the two
/// solves do not interact and a planted foot sweeping back pushes the
/// figure forward instead of knocking it over. Solved like
/// [`solve_vertical`], order-free.
fn solve_horizontal(
    contacts: &mut [Contact],
    v: &mut Vec3,
    omega: &mut Vec3,
    inv_m: f32,
    yaw_inertia: f32,
    p: &Params,
) {
    let n = contacts.len();
    if n == 0 {
        return;
    }
    // The soles also resist twisting, as far as friction over their size
    // allows: one more constraint, solved with the contacts.
    let twist_limit = p.friction * p.sole * contacts.iter().map(|c| c.normal).sum::<f32>();
    let mut twist = 0.0f32;
    let relax = 1.0 / (n + 1) as f32;
    let inv_yaw = 1.0 / yaw_inertia;
    // Compared squared: no square root per contact and pass.
    let tolerance = TOLERANCE * TOLERANCE;
    for _ in 0..p.iterations {
        let (mut dv, mut dw, mut change) = (Vec2::ZERO, 0.0f32, 0.0f32);
        let total = (twist - relax * yaw_inertia * omega.y).clamp(-twist_limit, twist_limit);
        dw += (total - twist) * inv_yaw;
        twist = total;
        for c in contacts.iter_mut() {
            // Only the horizontal velocity of the point: (v + ω × r + u).xz.
            let vp = Vec2::new(
                v.x + omega.y * c.r.z - omega.z * c.r.y + c.u.x,
                v.z + omega.x * c.r.y - omega.y * c.r.x + c.u.z,
            );
            let step = -(c.k_tangent_inv * vp);
            let total = (c.tangent + relax * step).clamp_length_max(p.friction * c.normal);
            let dj = total - c.tangent;
            c.tangent = total;
            dv += dj * inv_m;
            dw += (c.r.z * dj.x - c.r.x * dj.y) * inv_yaw;
            change = change.max(dj.length_squared() * (inv_m * inv_m));
        }
        v.x += dv.x;
        v.z += dv.y;
        omega.y += dw;
        if change < tolerance {
            break;
        }
    }
}

/// A figure's rigid-body state and the scratch buffers its steps reuse.
#[derive(Debug, Clone)]
pub struct Body {
    dim: Dim,
    mass: f32,
    position: Vec3,
    velocity: Vec3,
    orientation: Quat,
    momentum: Vec3,
    omega: Vec3,
    pose: Pose,
    next: Pose,
    world: Vec<Vec3>,
    contacts: Vec<Contact>,
    touching: usize,
}

impl Body {
    /// A body at rest in `plan`'s pose at time 0, its centre of mass at the
    /// origin, unturned. Every buffer a step needs is allocated here.
    pub fn new(plan: &Plan) -> Self {
        let pose = Pose::new(plan);
        let n = plan.node_count();
        let mut body = Self {
            dim: plan.dim(),
            mass: plan.total_length().max(1e-6),
            position: Vec3::ZERO,
            velocity: Vec3::ZERO,
            orientation: Quat::IDENTITY,
            momentum: Vec3::ZERO,
            omega: Vec3::ZERO,
            next: pose.clone(),
            pose,
            world: vec![Vec3::ZERO; n],
            contacts: Vec::with_capacity(n),
            touching: 0,
        };
        body.update_world();
        body
    }

    /// Puts the centre of mass at horizontal `x`, `z` (z is 0 in 2D) and the
    /// lowest node `height` above the ground.
    pub fn place(&mut self, x: f32, z: f32, height: f32) {
        self.position = Vec3::new(x, 0.0, if self.dim == Dim::Planar { 0.0 } else { z });
        self.update_world();
        let low = self.lowest();
        self.position.y = height - low;
        self.update_world();
    }

    /// Turns the body to `orientation` (about z only in 2D), keeping its
    /// centre of mass where it is.
    pub fn set_orientation(&mut self, orientation: Quat) {
        self.orientation = orientation.normalize();
        self.constrain();
        self.update_world();
    }

    /// Sets the velocity of the centre of mass.
    pub fn set_velocity(&mut self, v: Vec3) {
        self.velocity = v;
        self.constrain();
    }

    /// Sets the angular velocity (rad/s, world axes) of the current shape.
    pub fn set_angular_velocity(&mut self, omega: Vec3, plan: &Plan) {
        let (ib, _) = mass_properties(plan, &self.pose, &self.pose, 0.0, self.mass);
        let rot = Mat3::from_quat(self.orientation);
        self.omega = omega;
        self.momentum = rot * ib * rot.transpose() * omega;
        self.constrain();
    }

    /// Advances `h` seconds to time `t` (the motor's clock).
    pub fn step(&mut self, plan: &Plan, t: f32, h: f32, p: &Params) {
        let inv_h = 1.0 / h;
        self.next.solve(plan, t);
        let (ib, internal_b) = mass_properties(plan, &self.next, &self.pose, inv_h, self.mass);
        let rot = Mat3::from_quat(self.orientation);
        let iw = rot * ib * rot.transpose();
        let iw_inv = iw.inverse();
        let internal = self.orientation * internal_b;
        // The shape change carries `internal` of the angular momentum; the
        // body's rigid turning carries the rest.
        let mut omega = iw_inv * (self.momentum - internal);
        let mut v = self.velocity;
        v.y -= p.gravity * h;
        v /= 1.0 + p.linear_damping * h;
        omega /= 1.0 + p.angular_damping * h;

        self.contacts.clear();
        // A no-op once the buffer has its size (a clone starts without it).
        self.contacts.reserve(self.world.len());
        self.touching = 0;
        let inv_m = 1.0 / self.mass;
        // The figure's moment of inertia about the vertical axis through its
        // centre of mass: what friction's turn about the vertical works on.
        let yaw_inertia = iw.y_axis.y.max(1e-6);
        // The world's vertical in the body frame: what a body-frame vector
        // contributes to world height.
        let up = rot.row(1);
        // The same rotation in SIMD form, for the per-node products.
        let rot_a = Mat3A::from(rot);
        // No node higher than this can reach the ground during the step: the
        // fastest any node can come down is the body's fall, its turn at
        // the furthest node, and the motor's cap.
        let fall = (-v.y).max(0.0) + omega.length() * self.next.radius() + p.max_push;
        let high = p.margin + fall * h;
        for (q, q0) in self.next.nodes().iter().zip(self.pose.nodes()) {
            // The node's height: the world y of `rot * q`, one dot product.
            let gap = self.position.y + up.dot(*q);
            if gap >= high {
                continue;
            }
            let r: Vec3 = (rot_a * Vec3A::from(*q)).into();
            // The motor's motion of the node, capped (rotating keeps its
            // length, so the cap applies in the body frame).
            let motion = ((*q - *q0) * inv_h).clamp_length_max(p.max_push);
            // Speculative: a node that would go below the ground during this
            // step is a contact too, allowed to come down by its gap only.
            let coming = v.y + omega.cross(r).y + up.dot(motion);
            if gap + coming.min(0.0) * h >= p.margin {
                continue;
            }
            let u: Vec3 = (rot_a * Vec3A::from(motion)).into();
            let touching = gap < p.margin;
            self.touching += usize::from(touching);
            // Vertical velocity change at the contact per unit vertical
            // impulse there (through the whole inertia: responses 1 and 2):
            // `(I / m - [r]× I⁻¹ [r]×)` at (y, y), where `tip` is the y row
            // of `[r]×` (and minus its y column).
            let tip = Vec3::new(r.z, 0.0, -r.x);
            let tip_turn = -(iw_inv * tip);
            let k_normal = inv_m - tip.dot(tip_turn);
            // Horizontal velocity change per unit horizontal impulse: the
            // whole figure slides, and turns about the vertical only
            // (responses 3 and 4). `w` is how a turn about the vertical
            // moves the contact horizontally.
            let w = Vec2::new(r.z, -r.x);
            let k_tangent = Mat2::from_diagonal(Vec2::splat(inv_m))
                + Mat2::from_cols(w * w.x, w * w.y) * (1.0 / yaw_inertia);
            // Only the body's own fall bounces: a leg pushing its foot into
            // the ground lifts the figure but does not spring it up.
            let approach = (v + omega.cross(r)).y;
            let target = if touching && approach < -p.bounce_speed {
                -p.restitution * approach
            } else {
                -gap.max(0.0) * inv_h
            };
            self.contacts.push(Contact {
                r,
                u,
                tip,
                tip_turn,
                k_normal: k_normal.max(1e-6),
                k_tangent_inv: k_tangent.inverse(),
                target,
                normal: 0.0,
                tangent: Vec2::ZERO,
            });
        }
        solve_vertical(&mut self.contacts, &mut v, &mut omega, inv_m, iw_inv, p);
        solve_horizontal(
            &mut self.contacts,
            &mut v,
            &mut omega,
            inv_m,
            yaw_inertia,
            p,
        );

        v = v.clamp_length_max(p.max_speed);
        omega = omega.clamp_length_max(p.max_speed);
        self.momentum = iw * omega + internal;
        self.omega = omega;
        self.velocity = v;
        self.position += v * h;
        self.orientation = (Quat::from_scaled_axis(omega * h) * self.orientation).normalize();
        std::mem::swap(&mut self.pose, &mut self.next);
        self.constrain();
        self.update_world();
        // Rigid against the ground: lift the whole figure out of it.
        let low = self.lowest();
        if low < 0.0 {
            self.position.y -= low;
            self.update_world();
        }
        if !self.is_finite() {
            self.reset();
        }
    }

    /// In 2D, removes anything that left the x/y plane (rounding only).
    fn constrain(&mut self) {
        if self.dim == Dim::Planar {
            self.position.z = 0.0;
            self.velocity.z = 0.0;
            self.omega.x = 0.0;
            self.omega.y = 0.0;
            self.momentum.x = 0.0;
            self.momentum.y = 0.0;
            let q = self.orientation;
            self.orientation = Quat::from_xyzw(0.0, 0.0, q.z, q.w).normalize();
        }
    }

    fn update_world(&mut self) {
        // One matrix for all nodes: cheaper than turning each by the quaternion.
        let rot = Mat3A::from_quat(self.orientation);
        let position = Vec3A::from(self.position);
        for (w, q) in self.world.iter_mut().zip(self.pose.nodes()) {
            *w = (position + rot * Vec3A::from(*q)).into();
        }
    }

    fn lowest(&self) -> f32 {
        self.world.iter().map(|w| w.y).fold(f32::INFINITY, f32::min)
    }

    fn is_finite(&self) -> bool {
        self.position.is_finite()
            && self.velocity.is_finite()
            && self.momentum.is_finite()
            && self.orientation.is_finite()
    }

    /// Back to rest where it started: only reachable through a numerical
    /// failure, which keeps every output finite whatever the genes.
    fn reset(&mut self) {
        self.position = Vec3::ZERO;
        self.velocity = Vec3::ZERO;
        self.momentum = Vec3::ZERO;
        self.omega = Vec3::ZERO;
        self.orientation = Quat::IDENTITY;
        self.update_world();
        let low = self.lowest();
        self.position.y = if low.is_finite() { -low } else { 0.0 };
        self.update_world();
    }

    /// The centre of mass, world frame.
    pub fn position(&self) -> Vec3 {
        self.position
    }

    /// The velocity of the centre of mass.
    pub fn velocity(&self) -> Vec3 {
        self.velocity
    }

    /// The body's orientation.
    pub fn orientation(&self) -> Quat {
        self.orientation
    }

    /// The rigid-body angular velocity of the last step, rad/s, world axes.
    pub fn angular_velocity(&self) -> Vec3 {
        self.omega
    }

    /// Angular momentum about the centre of mass, world axes.
    pub fn angular_momentum(&self) -> Vec3 {
        self.momentum
    }

    /// The mass (the sum of limb lengths).
    pub fn mass(&self) -> f32 {
        self.mass
    }

    /// Every node in world coordinates, as of the last step.
    pub fn nodes(&self) -> &[Vec3] {
        &self.world
    }

    /// The current shape, body frame.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// How many nodes touched the ground in the last step.
    pub fn contacts(&self) -> usize {
        self.touching
    }

    /// Kinetic plus potential energy of the rigid motion (the motor's own
    /// motion not included): what must not grow when the motor is off.
    pub fn energy(&self, plan: &Plan, p: &Params) -> f32 {
        let (ib, _) = mass_properties(plan, &self.pose, &self.pose, 0.0, self.mass);
        let rot = Mat3::from_quat(self.orientation);
        let iw = rot * ib * rot.transpose();
        0.5 * self.mass * self.velocity.length_squared()
            + 0.5 * self.omega.dot(iw * self.omega)
            + self.mass * p.gravity * self.position.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::{Ratio, Sine};
    use crate::plan::Limb;
    use std::f32::consts::{FRAC_PI_2, PI};

    const H: f32 = 1.0 / 120.0;

    /// Runs `body` with the motor clock starting at `t0` for `steps` steps.
    fn run(body: &mut Body, plan: &Plan, p: &Params, t0: f32, steps: usize) {
        for k in 1..=steps {
            body.step(plan, t0 + k as f32 * H, H, p);
        }
    }

    /// A hanging rod: its one free end is directly under the centre of mass.
    fn pole(dim: Dim) -> Plan {
        let mut p = Plan::new(dim, 1.0);
        p.add(Limb::new(None, 1.0, 0.0, -FRAC_PI_2)).unwrap();
        p
    }

    /// A star of limbs, an irregular lump that lands on several points.
    fn lump(dim: Dim) -> Plan {
        let mut p = Plan::new(dim, 1.0);
        let a = p.add(Limb::new(None, 0.6, 0.0, 0.3)).unwrap();
        p.add(Limb::new(Some(a), 0.4, 1.0, -1.2)).unwrap();
        p.add(Limb::new(None, 0.5, 2.1, -2.0)).unwrap();
        let d = p.add(Limb::new(None, 0.7, -2.0, 2.5)).unwrap();
        p.add(Limb::new(Some(d), 0.3, 0.5, 1.4)).unwrap();
        p
    }

    #[test]
    fn a_dropped_figure_lands_and_comes_to_rest_without_sinking() {
        for dim in [Dim::Planar, Dim::Spatial] {
            let plan = lump(dim);
            let mut body = Body::new(&plan);
            body.place(0.0, 0.0, 1.5);
            body.set_orientation(Quat::from_rotation_z(0.4) * Quat::from_rotation_x(0.3));
            let p = Params::default();
            let mut landed = false;
            for k in 1..=(8 * 120) {
                body.step(&plan, k as f32 * H, H, &p);
                let low = body
                    .nodes()
                    .iter()
                    .map(|n| n.y)
                    .fold(f32::INFINITY, f32::min);
                assert!(low >= -1e-5, "{dim:?}: sank to {low} at step {k}");
                landed |= body.contacts() > 0;
                if dim == Dim::Planar {
                    assert!(body.nodes().iter().all(|n| n.z == 0.0));
                }
            }
            assert!(landed);
            let low = body
                .nodes()
                .iter()
                .map(|n| n.y)
                .fold(f32::INFINITY, f32::min);
            assert!(low < 0.01, "{dim:?}: floating at {low}");
            assert!(body.velocity().length() < 0.02, "{:?}", body.velocity());
            assert!(body.angular_velocity().length() < 0.05);
            // At rest on two or more points, or on one whose sole carries
            // it: the centre of mass is within the sole of that point.
            let lowest =
                body.nodes()
                    .iter()
                    .copied()
                    .fold(Vec3::INFINITY, |a, n| if n.y < a.y { n } else { a });
            let off = Vec2::new(lowest.x - body.position().x, lowest.z - body.position().z);
            assert!(
                body.contacts() >= 2 || off.length() <= p.sole,
                "{dim:?}: resting on {} point(s), {off:?} from the centre of mass",
                body.contacts()
            );
        }
    }

    #[test]
    fn energy_does_not_grow_with_the_motor_off() {
        for dim in [Dim::Planar, Dim::Spatial] {
            let plan = lump(dim);
            let mut body = Body::new(&plan);
            body.place(0.0, 0.0, 1.0);
            body.set_velocity(Vec3::new(1.5, 2.0, -0.7));
            body.set_angular_velocity(Vec3::new(2.0, -1.0, 4.0), &plan);
            let p = Params::default();
            let start = body.energy(&plan, &p);
            let mut last = start;
            for k in 1..=(6 * 120) {
                body.step(&plan, k as f32 * H, H, &p);
                let e = body.energy(&plan, &p);
                // Allowing for the integrator's rounding between samples.
                assert!(
                    e <= start + 0.01 * start.abs(),
                    "{dim:?} step {k}: {e} > {start}"
                );
                if k % 60 == 0 {
                    assert!(
                        e <= last + 0.02 * start.abs(),
                        "{dim:?} step {k}: {e} > {last}"
                    );
                    last = e;
                }
            }
            let rest = {
                let mut b = Body::new(&plan);
                b.place(0.0, 0.0, 0.0);
                b.energy(&plan, &p)
            };
            assert!(
                last < rest + 0.1 * (start - rest),
                "{dim:?}: {last} vs {start}"
            );
        }
    }

    #[test]
    fn a_contact_under_the_centre_of_mass_bounces() {
        let plan = pole(Dim::Spatial);
        let mut body = Body::new(&plan);
        body.place(0.0, 0.0, 0.0);
        body.set_velocity(Vec3::new(0.0, -3.0, 0.0));
        let p = Params::default();
        body.step(&plan, H, H, &p);
        let v = body.velocity();
        // Downward motion of the contact became upward motion of the whole.
        assert!(v.y > 0.8 * p.restitution * 3.0, "{v:?}");
        assert!(v.x.abs() < 1e-5 && v.z.abs() < 1e-5);
        assert!(body.angular_velocity().length() < 1e-4);
    }

    #[test]
    fn an_off_centre_contact_turns_the_figure_in_the_vertical_plane() {
        let p = Params::default();
        let mut bounces = Vec::new();
        for tilt in [-1.2f32, 1.2] {
            // A rod tilted away from vertical, falling: its low end lands to
            // one side of the centre of mass.
            let mut plan = Plan::new(Dim::Spatial, 1.0);
            plan.add(Limb::new(None, 1.0, 0.0, -FRAC_PI_2 + tilt))
                .unwrap();
            let mut body = Body::new(&plan);
            body.place(0.0, 0.0, 0.0);
            body.set_velocity(Vec3::new(0.0, -3.0, 0.0));
            body.step(&plan, H, H, &p);
            let w = body.angular_velocity();
            // The contact lies on the side of x given by the tilt: an upward
            // push there turns the body about z, away from that side.
            let contact_x = if body.nodes()[1].y < body.nodes()[0].y {
                body.nodes()[1].x
            } else {
                body.nodes()[0].x
            } - body.position().x;
            assert!(contact_x.abs() > 0.3, "{contact_x}");
            assert!(w.z.abs() > 1.0, "{w:?}");
            assert_eq!(w.z.signum(), contact_x.signum(), "{w:?} {contact_x}");
            assert!(w.x.abs() < 1e-4 && w.y.abs() < 1e-4);
            bounces.push(body.velocity().y);
        }
        // Some of the downward motion became turning instead of a bounce.
        let mut plan = pole(Dim::Spatial);
        let mut body = Body::new(&plan);
        body.place(0.0, 0.0, 0.0);
        body.set_velocity(Vec3::new(0.0, -3.0, 0.0));
        body.step(&plan, H, H, &p);
        for b in bounces {
            assert!(b < body.velocity().y, "{b} vs {}", body.velocity().y);
        }
        // The limit case: a contact level with the centre of mass (a rod
        // lying flat, falling onto one end) mostly turns.
        plan = Plan::new(Dim::Spatial, 1.0);
        plan.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        plan.add(Limb::new(Some(0), 0.1, 0.0, -FRAC_PI_2)).unwrap();
        let mut flat = Body::new(&plan);
        flat.place(0.0, 0.0, 0.0);
        flat.set_velocity(Vec3::new(0.0, -3.0, 0.0));
        flat.step(&plan, H, H, &p);
        assert!(
            flat.angular_velocity().z > 3.0,
            "{:?}",
            flat.angular_velocity()
        );
    }

    /// A flat T lying on the ground: a rod out along +x and a crossbar along
    /// z, with a tiny foot down at the rod's end, so its one contact lies to
    /// the side of the centre of mass, about level with it.
    fn side_foot() -> Plan {
        let mut p = Plan::new(Dim::Spatial, 1.0);
        let arm = p.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        p.add(Limb::new(None, 0.5, FRAC_PI_2, 0.0)).unwrap();
        p.add(Limb::new(None, 0.5, -FRAC_PI_2, 0.0)).unwrap();
        p.add(Limb::new(Some(arm), 0.02, 0.0, -FRAC_PI_2)).unwrap();
        p
    }

    /// One step of `plan` touching the ground with velocity `v`.
    fn impact(plan: &Plan, v: Vec3) -> Body {
        let mut body = Body::new(plan);
        body.place(0.0, 0.0, 0.0);
        body.set_velocity(v);
        body.step(plan, H, H, &Params::default());
        body
    }

    #[test]
    fn a_sliding_contact_pushes_the_figure_the_other_way() {
        // A pole sliding along +x as it lands: friction at its foot pushes the
        // whole figure back along -x (never past stopping the foot).
        let pole = pole(Dim::Spatial);
        for dir in [1.0f32, -1.0] {
            let b = impact(&pole, Vec3::new(2.0 * dir, -1.0, 0.0));
            let vx = b.velocity().x * dir;
            assert!(vx < 1.7 && vx > 0.0, "{:?}", b.velocity());
            // The contact is under the centre of mass: no spin about y.
            assert_eq!(b.angular_velocity().y, 0.0);
            // And friction, half a unit below the centre of mass, does not
            // tip the pole over (the push at its foot only slides it).
            assert!(
                b.angular_velocity().length() < 1e-4,
                "{:?}",
                b.angular_velocity()
            );
        }
        // Sliding along the line to the centre of mass, the same: pushed back.
        let b = impact(&side_foot(), Vec3::new(2.0, -1.0, 0.0));
        assert!(b.velocity().x < 1.9, "{:?}", b.velocity());

        // A leg sweeping its foot along the ground: the figure goes the other
        // way. (Internal motion alone never moves the centre of mass, so this
        // is the friction.) A 2D body rod with a swinging leg.
        let p = Params::default();
        let mut walker = Plan::new(Dim::Planar, 1.0);
        walker.add(Limb::new(None, 0.6, 0.0, PI - 0.2)).unwrap();
        walker.add(Limb::new(None, 0.6, 0.0, -0.2)).unwrap();
        walker
            .add(Limb::new(None, 0.8, 0.0, -FRAC_PI_2).pitching(Sine::new(0.4, Ratio::One, 0.0)))
            .unwrap();
        let mut body = Body::new(&walker);
        body.place(0.0, 0.0, 0.0);
        let x0 = body.position().x;
        let foot0 = body.nodes()[3].x;
        // A quarter period: the leg's pitch grows from -90 degrees, sweeping
        // its foot towards +x relative to the body.
        run(&mut body, &walker, &p, 0.0, 30);
        let foot_moved = body.nodes()[3].x - foot0;
        let dx = body.position().x - x0;
        assert!(dx < -0.02, "body moved {dx}, foot moved {foot_moved}");
        // The foot held (mostly) where it was: the body moved instead.
        assert!(foot_moved.abs() < dx.abs(), "{foot_moved} vs {dx}");
        // In the air the same sweep moves the body nowhere.
        let mut air = Body::new(&walker);
        air.place(0.0, 0.0, 50.0);
        let still = Params { gravity: 0.0, ..p };
        run(&mut air, &walker, &still, 0.0, 30);
        assert!(air.position().x.abs() < 1e-5);
    }

    #[test]
    fn sliding_across_the_line_to_the_centre_of_mass_spins_about_the_vertical() {
        // The foot is out along +x; sliding along z is perpendicular to the
        // line to the centre of mass. Friction pushes the foot back along -z,
        // which turns the figure about the vertical (y) axis: r × J has
        // y component -r.x * J.z > 0.
        let across = impact(&side_foot(), Vec3::new(0.0, -1.0, 2.0));
        let w = across.angular_velocity();
        assert!(w.y > 0.5 && w.y.abs() > 2.0 * w.x.abs(), "{w:?}");
        // And the contact's sliding pushed the whole figure back along -z.
        assert!(across.velocity().z < 2.0, "{:?}", across.velocity());
        let back = impact(&side_foot(), Vec3::new(0.0, -1.0, -2.0));
        assert!(
            back.angular_velocity().y < -0.5,
            "{:?}",
            back.angular_velocity()
        );
        // Sliding along the line (x): no turn about the vertical.
        let along = impact(&side_foot(), Vec3::new(2.0, -1.0, 0.0));
        assert!(
            along.angular_velocity().y.abs() < 1e-4,
            "{:?}",
            along.angular_velocity()
        );
        assert!(along.velocity().x < 2.0);

        // The motor version: a long leg out along +x sweeps its foot along z
        // with its yaw; the ground holds the foot, so the figure turns about
        // the vertical much more than the same sweep turns it in the air. A
        // counterweight balances the leg, so the pole it stands on is under
        // the centre of mass and hardly resists the turn. (Without soles,
        // which would let it stand on the pole alone with the foot unloaded.)
        let mut plan = Plan::new(Dim::Spatial, 0.5);
        plan.add(Limb::new(None, 1.2, PI, 0.3)).unwrap();
        plan.add(Limb::new(None, 0.3, 0.0, -FRAC_PI_2)).unwrap();
        plan.add(Limb::new(None, 1.2, 0.0, -0.3).yawing(Sine::new(0.6, Ratio::One, 0.0)))
            .unwrap();
        let heading = |b: &Body| {
            let x = b.orientation() * Vec3::X;
            x.z.atan2(x.x)
        };
        let p = Params {
            sole: 0.0,
            ..Params::default()
        };
        let mut ground = Body::new(&plan);
        ground.place(0.0, 0.0, 0.0);
        let foot0 = ground.nodes()[3];
        run(&mut ground, &plan, &p, 0.0, 60);
        let mut air = Body::new(&plan);
        air.place(0.0, 0.0, 50.0);
        let air_foot0 = air.nodes()[3];
        run(&mut air, &plan, &Params { gravity: 0.0, ..p }, 0.0, 60);
        let (g, a) = (heading(&ground), heading(&air));
        let flat = |v: Vec3| Vec2::new(v.x, v.z).length();
        let held = flat(ground.nodes()[3] - foot0);
        let swept = flat(air.nodes()[3] - air_foot0);
        assert!(g > 0.0 && a > 0.0, "{g} {a}");
        assert!(g > 1.1 * a, "on the ground {g}, in the air {a}");
        // The ground held the foot; in the air it swept freely.
        assert!(held < 0.5 * swept, "{held} vs {swept}");
    }

    #[test]
    fn a_mirror_symmetric_gait_goes_nowhere() {
        // A torso over two legs whose hips and knees move as mirror images
        // of each other: whatever order the solver meets the feet in, the
        // figure must not travel or turn. (An order-dependent solver sent
        // this very gait 15 units in 10 s.)
        let mut plan = Plan::new(Dim::Planar, 1.3);
        plan.add(Limb::new(None, 0.55, 0.0, FRAC_PI_2)).unwrap();
        let (hip, knee) = (
            Sine::new(0.23, Ratio::One, 4.83),
            Sine::new(1.02, Ratio::One, 2.85),
        );
        for side in [1.0f32, -1.0] {
            let mirror = |s: Sine| Sine::new(side * s.amplitude, s.ratio, s.phase);
            let thigh = plan
                .add(Limb::new(None, 0.45, 0.0, -FRAC_PI_2 + side * 0.2).pitching(mirror(hip)))
                .unwrap();
            plan.add(Limb::new(Some(thigh), 0.45, 0.0, 0.0).pitching(mirror(knee)))
                .unwrap();
        }
        let mut body = Body::new(&plan);
        body.place(0.0, 0.0, 0.0);
        let (mut contacts, mut turned) = (0, 0.0f32);
        for k in 1..=1200 {
            body.step(&plan, (k as f32 * H) % plan.period(), H, &Params::default());
            contacts += body.contacts();
            turned += body.angular_velocity().length() * H;
        }
        assert!(contacts > 500, "the feet touched the ground: {contacts}");
        assert!(body.position().x.abs() < 0.02, "{:?}", body.position());
        assert!(turned < 0.01, "turned {turned} rad");
    }

    #[test]
    fn the_same_start_gives_the_same_trajectory_bit_for_bit() {
        let lumpy = lump(Dim::Spatial);
        let mut plan = Plan::new(Dim::Spatial, 1.0);
        for (i, l) in lumpy.limbs().iter().enumerate() {
            plan.add(
                l.pitching(Sine::new(0.5, Ratio::ALL[i % 3], i as f32))
                    .yawing(Sine::new(0.3, Ratio::One, 0.5)),
            )
            .unwrap();
        }
        let go = || {
            let mut b = Body::new(&plan);
            b.place(0.0, 0.0, 0.3);
            let mut trace = Vec::new();
            for k in 1..=600 {
                b.step(&plan, k as f32 * H, H, &Params::default());
                trace.push((b.position(), b.orientation(), b.nodes().to_vec()));
            }
            trace
        };
        let (a, b) = (go(), go());
        assert!(a.iter().zip(&b).all(|(x, y)| {
            x.0.to_array().map(f32::to_bits) == y.0.to_array().map(f32::to_bits)
                && x.1.to_array().map(f32::to_bits) == y.1.to_array().map(f32::to_bits)
                && x.2 == y.2
        }));
        // And it moved: this is not a trivially still figure.
        assert!((a[0].0 - a[599].0).length() > 0.01);
    }

    #[test]
    fn a_clone_lands_like_the_original() {
        let plan = lump(Dim::Spatial);
        let mut a = Body::new(&plan);
        a.place(0.0, 0.0, 0.5);
        let mut b = a.clone();
        let p = Params::default();
        run(&mut a, &plan, &p, 0.0, 240);
        run(&mut b, &plan, &p, 0.0, 240);
        assert_eq!(a.nodes(), b.nodes());
        assert!(b.contacts() > 0);
    }

    #[test]
    fn swinging_a_limb_in_the_air_turns_the_body_the_other_way() {
        let mut plan = Plan::new(Dim::Planar, 1.0);
        plan.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        plan.add(Limb::new(None, 1.0, 0.0, PI).pitching(Sine::new(0.8, Ratio::One, 0.0)))
            .unwrap();
        let mut body = Body::new(&plan);
        body.place(0.0, 0.0, 100.0);
        let p = Params {
            gravity: 0.0,
            angular_damping: 0.0,
            linear_damping: 0.0,
            ..Params::default()
        };
        run(&mut body, &plan, &p, 0.0, 15);
        // The arm's pitch grew (counter-clockwise), so the body turned
        // clockwise; the total angular momentum stays zero.
        assert!(
            body.angular_velocity().z < -0.1,
            "{:?}",
            body.angular_velocity()
        );
        assert!(body.angular_momentum().length() < 1e-4);
        assert!(body.position().x.abs() < 1e-5 && body.velocity().length() < 1e-5);
    }
}
