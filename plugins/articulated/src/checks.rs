//! Checks each articulated species runs in its own tests on figures it
//! builds: the gesture, head-bump and flip terms respond to what they
//! measure, the skeleton's pose reproduces the figure, and the behaviour
//! descriptors stay in range and tell genomes apart. Each returns `Err` with
//! what went wrong.

use glam::{Quat, Vec3};
use phenotype_api::{
    testing, Gesture, GestureAlgorithm, GesturePoint, Phenotype, Point3, Rng, Rotation, Species,
    NO_PARENT,
};

use crate::behaviour::index;
use crate::figure::Figure;
use crate::fitness::term;
use crate::plan::Dim;
use crate::skeleton::forward_kinematics;

/// How far (units) a joint placed by forward kinematics may be from the
/// node it stands for.
pub const SKELETON_TOLERANCE: f32 = 1e-3;

/// Seconds between the points of a recorded stroke.
const STROKE_DT: f32 = 0.05;

/// Runs `figure` for `seconds` and returns its head's trajectory, where a
/// gesture set now would judge it ([`Figure::head_for_gesture`]), as a
/// stroke (a point every 0.05 s, starting before the first step).
pub fn head_stroke(figure: &mut Figure, seconds: f32, algorithm: GestureAlgorithm) -> Gesture {
    let substep = figure.substep_seconds();
    let per_point = (STROKE_DT / substep).round() as usize;
    let n = (seconds / STROKE_DT).round() as usize;
    let mut points = Vec::with_capacity(n + 1);
    for k in 0..=n {
        if k > 0 {
            figure.advance(per_point as f32 * substep);
        }
        let h = figure.head_for_gesture();
        points.push(GesturePoint {
            x: h.x,
            y: h.y,
            t: k as f32 * STROKE_DT,
        });
    }
    Gesture::on_plane(points, algorithm)
}

/// The gesture term of `figure` after `seconds` with `gesture` set.
pub fn gesture_term(mut figure: Figure, gesture: &Gesture, seconds: f32) -> f32 {
    figure.set_gesture(gesture);
    figure.advance(seconds);
    figure.terms()[term::GESTURE]
}

/// A figure's own head path, drawn as a gesture, must score high for a
/// fresh twin of it (which moves the same), and clearly higher than for
/// `other` (a figure that moves otherwise), with every algorithm. `make`
/// must build the same figure each time, with scan delay 0 and rate 1.
pub fn gesture_follows(
    make: impl Fn() -> Figure,
    other: impl Fn() -> Figure,
) -> Result<(), String> {
    for algorithm in [
        GestureAlgorithm::ABSOLUTE_DISTANCE,
        GestureAlgorithm::DIRECTION_SPEED,
        GestureAlgorithm::SHAPE,
    ] {
        let seconds = 3.0;
        let stroke = head_stroke(&mut make(), seconds, algorithm);
        let follows = gesture_term(make(), &stroke, seconds + 0.5);
        let differs = gesture_term(other(), &stroke, seconds + 0.5);
        let none = {
            let mut f = make();
            f.advance(seconds);
            f.terms()[term::GESTURE]
        };
        if none != 0.0 {
            return Err(format!("gesture term {none} with no gesture set"));
        }
        if follows < 0.9 {
            return Err(format!(
                "{algorithm:?}: a figure following its own stroke scored only {follows}"
            ));
        }
        if follows < differs + 0.1 {
            return Err(format!(
                "{algorithm:?}: following scored {follows}, not following {differs}"
            ));
        }
    }
    Ok(())
}

/// The orientation (of those tried) that puts the head furthest below every
/// other node in the figure's current shape, and by how much.
fn head_down(figure: &Figure) -> (Quat, f32) {
    let nodes = figure.body().pose().nodes();
    let head = figure.plan().head();
    let margin = |q: Quat| {
        let h = (q * nodes[head]).y;
        nodes
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != head)
            .map(|(_, n)| (q * *n).y - h)
            .fold(f32::INFINITY, f32::min)
    };
    let tau = std::f32::consts::TAU;
    let mut best = (Quat::IDENTITY, f32::NEG_INFINITY);
    let mut consider = |q: Quat| {
        let m = margin(q);
        if m > best.1 {
            best = (q, m);
        }
    };
    for a in 0..72 {
        let roll = Quat::from_rotation_z(a as f32 * tau / 72.0);
        if figure.plan().dim() == Dim::Planar {
            consider(roll);
        } else {
            for b in 0..24 {
                consider(Quat::from_rotation_x(b as f32 * tau / 24.0) * roll);
            }
        }
    }
    best
}

/// A figure dropped head first from 0.6 units must count a head bump, and
/// one more when lifted and dropped again; its motorless twin standing
/// head up must count none. `make` builds the figure.
pub fn head_bumps_count(make: impl Fn() -> Figure) -> Result<(), String> {
    let mut f = make();
    let (down, margin) = head_down(&f);
    if margin < 0.05 {
        return Err(format!(
            "no orientation puts the head clearly lowest (best by {margin}): pick another figure"
        ));
    }
    f.drop_from(0.6, down);
    f.advance(1.5);
    let once = f.tracker().head_bumps();
    if once < 1 {
        return Err(format!("a head-first drop counted {once} head bumps"));
    }
    if f.terms()[term::HEAD_BUMP] != once as f32 {
        return Err("the head-bump term is not the count".into());
    }
    let (down, _) = head_down(&f);
    f.lift(0.6, down);
    f.advance(1.5);
    let twice = f.tracker().head_bumps();
    if twice <= once {
        return Err(format!(
            "a second head-first drop went from {once} to {twice} bumps"
        ));
    }
    let mut still = Figure::new(
        f.plan().still(),
        crate::gesture::Scan::default(),
        *f.style(),
    )?;
    // Standing as built, lowest point on the ground: unless the head is that
    // low point, it never touches.
    if still.head_world().y > 0.2 {
        still.advance(2.0);
        let n = still.tracker().head_bumps();
        if n != 0 {
            return Err(format!("a still, upright figure counted {n} head bumps"));
        }
    }
    Ok(())
}

/// A figure sent tumbling (motor off, dropped from a height, spinning)
/// must accumulate clearly more flip than the same figure standing still,
/// and flip must never fall as it accumulates.
pub fn flip_grows_when_tumbling(make: impl Fn() -> Figure) -> Result<(), String> {
    let f = make();
    let still = || {
        Figure::new(
            f.plan().still(),
            crate::gesture::Scan::default(),
            *f.style(),
        )
    };
    let spin = match f.plan().dim() {
        Dim::Planar => Vec3::new(0.0, 0.0, 9.0),
        Dim::Spatial => Vec3::new(6.0, 0.0, 6.0),
    };
    let mut tumbling = still()?;
    tumbling.drop_from(1.0, Quat::IDENTITY);
    tumbling.spin(spin);
    let mut calm = still()?;
    let mut moving = make();
    let mut last = 0.0;
    let mut last_moving = 0.0;
    for _ in 0..20 {
        tumbling.advance(0.1);
        calm.advance(0.1);
        moving.advance(0.1);
        let now = tumbling.terms()[term::FLIP];
        let now_moving = moving.terms()[term::FLIP];
        if now < last || now_moving < last_moving {
            return Err(format!("flip fell from {last} to {now}"));
        }
        (last, last_moving) = (now, now_moving);
    }
    let calm_flip = calm.terms()[term::FLIP];
    // A second in the air at 9 rad/s is over a turn; standing is nearly none.
    if last < calm_flip + 0.5 {
        return Err(format!("tumbling flip {last} vs still {calm_flip}"));
    }
    Ok(())
}

/// The skeleton is well formed (joint 0 the only root, parents first,
/// names unique; 2D figures in the x/y plane), and at several times over
/// `seconds` forward kinematics of its pose puts every joint within
/// [`SKELETON_TOLERANCE`] of the figure node it stands for, every node of
/// the figure being one of them.
pub fn skeleton_follows(figure: &mut Figure, seconds: f32) -> Result<(), String> {
    let joints = figure.skeleton();
    let nodes_of = figure.rig().nodes_of_joints(figure.plan());
    if joints.len() != nodes_of.len() {
        return Err(format!(
            "{} joints for {} joint nodes",
            joints.len(),
            nodes_of.len()
        ));
    }
    for (j, joint) in joints.iter().enumerate() {
        let root = joint.parent == NO_PARENT;
        if root != (j == 0) || (!root && joint.parent as usize >= j) {
            return Err(format!(
                "joint {j} `{}` has parent {}",
                joint.name, joint.parent
            ));
        }
        if joints[..j].iter().any(|o| o.name == joint.name) {
            return Err(format!("joint name `{}` is used twice", joint.name));
        }
        if !joint.offset.is_finite() {
            return Err(format!(
                "joint `{}` has offset {:?}",
                joint.name, joint.offset
            ));
        }
    }
    if (0..figure.plan().node_count()).any(|n| !nodes_of.contains(&n)) {
        return Err("a node of the figure is no joint of the skeleton".into());
    }
    let planar = figure.plan().dim() == Dim::Planar;
    if planar && joints.iter().any(|j| j.offset.z != 0.0) {
        return Err("a 2D skeleton has an offset off the x/y plane".into());
    }
    let samples = 8;
    for k in 0..=samples {
        if k > 0 {
            figure.advance(seconds / samples as f32);
        }
        let mut root = Point3::new(f32::NAN, f32::NAN, f32::NAN);
        let mut rotations = vec![Rotation::IDENTITY; joints.len()];
        figure.pose(&mut root, &mut rotations);
        for (j, r) in rotations.iter().enumerate() {
            let norm = (r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w).sqrt();
            if !r.is_finite() || (norm - 1.0).abs() > 1e-4 {
                return Err(format!("joint `{}` has rotation {r:?}", joints[j].name));
            }
            if planar && (r.x.abs() > 1e-6 || r.y.abs() > 1e-6) {
                return Err(format!(
                    "joint `{}` of a 2D figure turns off the plane: {r:?}",
                    joints[j].name
                ));
            }
        }
        let placed = forward_kinematics(&joints, root, &rotations);
        let nodes = figure.body().nodes();
        for (j, p) in placed.iter().enumerate() {
            let want = nodes[nodes_of[j]];
            if (*p - want).length() > SKELETON_TOLERANCE || !p.is_finite() {
                return Err(format!(
                    "at {:.2} s joint `{}` is at {p:?}, its node {} at {want:?}",
                    figure.time(),
                    joints[j].name,
                    nodes_of[j]
                ));
            }
        }
    }
    Ok(())
}

/// [`skeleton_follows`] for species `S` over `seconds`, for genes all 0,
/// all 1 and `random` random genomes.
pub fn skeletons_follow<S: Species<Phenotype = Figure>>(
    random: usize,
    seconds: f32,
) -> Result<(), String> {
    let n = S::manifest().genes.len();
    let mut rng = Rng::new(0x5e1e);
    let mut genomes = vec![vec![0.0; n], vec![1.0; n]];
    genomes.extend((0..random).map(|_| testing::random_genes(&mut rng, n)));
    for (k, genes) in genomes.iter().enumerate() {
        let mut f = testing::build::<S>(genes, k as u64);
        skeleton_follows(&mut f, seconds).map_err(|e| format!("genes {genes:?}: {e}"))?;
    }
    Ok(())
}

/// For `count` random genomes of species `S` (at least two) run `seconds`:
/// the declared descriptors are the four of [`crate::behaviour`], each in
/// `[0, 1]`; no two genomes give the same four; and the front feet and the
/// head height each take more than one value.
pub fn descriptors_vary<S: Species<Phenotype = Figure>>(
    count: usize,
    seconds: f32,
) -> Result<(), String> {
    let manifest = S::manifest();
    let ids: Vec<&str> = manifest.descriptors.iter().map(|d| d.id.as_str()).collect();
    if ids != crate::behaviour::IDS {
        return Err(format!("descriptors {ids:?}"));
    }
    let mut rng = Rng::new(0xd1ff);
    let mut seen: Vec<Vec<f32>> = Vec::with_capacity(count);
    for k in 0..count.max(2) {
        let genes = testing::random_genes(&mut rng, manifest.genes.len());
        let mut f = testing::build::<S>(&genes, k as u64);
        testing::run(&mut f, seconds);
        let d = testing::descriptor(&f, ids.len());
        if let Some(v) = d.iter().find(|v| !(0.0..=1.0).contains(*v)) {
            return Err(format!("genes {genes:?}: descriptor {v} in {d:?}"));
        }
        if seen.contains(&d) {
            return Err(format!("two genomes gave the same descriptors {d:?}"));
        }
        seen.push(d);
    }
    for i in [index::FRONT_FEET, index::HEAD_HEIGHT] {
        if seen.iter().all(|d| d[i] == seen[0][i]) {
            return Err(format!(
                "descriptor `{}` is {} for every genome",
                ids[i], seen[0][i]
            ));
        }
    }
    Ok(())
}
