//! The body plan: a tree of rigid limbs with hierarchical joint angles.
//!
//! A figure is a root point and limbs. Each limb starts at the root or at the
//! far end of an earlier limb (its parent) and points along its own frame's x
//! axis; its frame is its parent's turned by the joint's yaw (about the local
//! y axis, "veer") and then its pitch (about the local z axis). When a joint
//! turns, everything beyond it turns with it, as when an elbow bends. Because
//! a parent always comes before its children, the limbs form a tree: no loops.
//!
//! Nodes number the points: node 0 is the root, node `i + 1` the far end of
//! limb `i`. Ground contacts, the head and drawing all work on nodes.

use crate::motor::Sine;

/// Whether a figure lives in the x/y plane (y up) or in space (y up, ground
/// plane y = 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// Motion constrained to the x/y plane: joints only pitch, the body only
    /// turns about z and moves in x and y.
    Planar,
    /// Full 3D: joints yaw and pitch.
    Spatial,
}

/// One rigid limb and the joint that attaches it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limb {
    /// The limb whose far end this one starts from; `None` for the root.
    pub parent: Option<usize>,
    /// Length (also its mass: limbs are uniform rods of unit density).
    pub length: f32,
    /// Rest yaw relative to the parent's frame, radians (ignored in 2D).
    pub yaw: f32,
    /// Rest pitch relative to the parent's frame, radians; positive turns
    /// the limb's direction towards the parent frame's y axis.
    pub pitch: f32,
    /// The yaw's sine motion (ignored in 2D).
    pub yaw_motion: Sine,
    /// The pitch's sine motion.
    pub pitch_motion: Sine,
}

impl Limb {
    /// A still limb.
    pub fn new(parent: Option<usize>, length: f32, yaw: f32, pitch: f32) -> Self {
        Self {
            parent,
            length,
            yaw,
            pitch,
            yaw_motion: Sine::STILL,
            pitch_motion: Sine::STILL,
        }
    }

    /// The same limb with this pitch motion.
    pub fn pitching(mut self, motion: Sine) -> Self {
        self.pitch_motion = motion;
        self
    }

    /// The same limb with this yaw motion.
    pub fn yawing(mut self, motion: Sine) -> Self {
        self.yaw_motion = motion;
        self
    }

    /// The mirror image across the body's x/y plane (z to -z): yaws and yaw
    /// motions negated, pitches kept. A right limb is its left twin mirrored.
    pub fn mirrored(mut self) -> Self {
        self.yaw = -self.yaw;
        self.yaw_motion.amplitude = -self.yaw_motion.amplitude;
        self
    }
}

/// A whole figure's morphology and motor program.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    dim: Dim,
    frequency: f32,
    limbs: Vec<Limb>,
    head: usize,
    /// Per limb, the name of its joint in the skeleton (see
    /// [`crate::skeleton`]).
    names: Vec<String>,
    /// The skeleton's root joint's name.
    root_name: String,
    /// The nodes that are feet, when the species names them (see
    /// [`Plan::feet`]).
    feet: Option<Vec<usize>>,
    /// The nodes from the back to the front of a figure that has a front
    /// (see [`Plan::front`]).
    front: Option<(usize, usize)>,
}

/// The suffix of the joint at the free end of a limb nothing grows from
/// (see [`crate::skeleton`]); no limb's own name may end with it.
pub const END_SUFFIX: &str = "_end";

/// The most limbs a plan may have: enough for every species (the
/// Vertebrates need 28), few enough that a step stays cheap.
pub const MAX_LIMBS: usize = 64;

impl Plan {
    /// An empty plan whose joints run at base `frequency` (Hz) or at half or
    /// twice it. The head starts at the root node.
    pub fn new(dim: Dim, frequency: f32) -> Self {
        Self {
            dim,
            frequency,
            limbs: Vec::new(),
            head: 0,
            names: Vec::new(),
            root_name: "root".into(),
            feet: None,
            front: None,
        }
    }

    /// Appends a limb and returns its index. Refused if its parent is not an
    /// earlier limb (which is what keeps the body a tree), if its length is
    /// not a positive finite number, or if an angle is not finite. Its joint
    /// is named `limb_{index}`.
    pub fn add(&mut self, limb: Limb) -> Result<usize, String> {
        let name = format!("limb_{}", self.limbs.len());
        self.add_named(&name, limb)
    }

    /// [`Plan::add`], naming the limb's joint in the skeleton (`[A-Za-z0-9_]`,
    /// unique, not ending in [`END_SUFFIX`]), e.g. `"leg_l0_1"`.
    pub fn add_named(&mut self, name: &str, limb: Limb) -> Result<usize, String> {
        self.check_name(name)?;
        let i = self.limbs.len();
        if i >= MAX_LIMBS {
            return Err(format!("a figure has at most {MAX_LIMBS} limbs"));
        }
        if let Some(p) = limb.parent {
            if p >= i {
                return Err(format!(
                    "limb {i} names limb {p} as its parent; a parent must come first"
                ));
            }
        }
        if !(limb.length.is_finite() && limb.length > 0.0) {
            return Err(format!("limb {i} has length {}", limb.length));
        }
        let angles = [
            limb.yaw,
            limb.pitch,
            limb.yaw_motion.amplitude,
            limb.yaw_motion.phase,
            limb.pitch_motion.amplitude,
            limb.pitch_motion.phase,
        ];
        if angles.iter().any(|a| !a.is_finite()) {
            return Err(format!("limb {i} has an angle that is not finite"));
        }
        self.limbs.push(limb);
        self.names.push(name.to_owned());
        Ok(i)
    }

    /// Names the skeleton's root joint (the root node); `"root"` unless set.
    pub fn set_root_name(&mut self, name: &str) -> Result<(), String> {
        self.check_name(name)?;
        self.root_name = name.to_owned();
        Ok(())
    }

    /// Refuses a joint name that is empty, has other characters than ASCII
    /// letters, digits and `_`, ends in [`END_SUFFIX`], or is taken.
    fn check_name(&self, name: &str) -> Result<(), String> {
        let well_formed = !name.is_empty()
            && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
            && !name.ends_with(END_SUFFIX);
        if !well_formed {
            return Err(format!(
                "joint name `{name}` must be letters, digits and `_`, not ending in `{END_SUFFIX}`"
            ));
        }
        if self.root_name == name || self.names.iter().any(|n| n == name) {
            return Err(format!("joint name `{name}` is used twice"));
        }
        Ok(())
    }

    /// Limb `i`'s joint name.
    pub fn name(&self, i: usize) -> &str {
        self.names.get(i).map_or("", String::as_str)
    }

    /// The root joint's name.
    pub fn root_name(&self) -> &str {
        &self.root_name
    }

    /// Whether no limb grows from the far end of limb `i`.
    pub fn is_leaf(&self, i: usize) -> bool {
        !self.limbs.iter().any(|l| l.parent == Some(i))
    }

    /// Makes `node` the head (the point the head-up, head-bump and gesture
    /// fitness functions follow).
    pub fn set_head(&mut self, node: usize) -> Result<(), String> {
        if node >= self.node_count() {
            return Err(format!(
                "node {node} is not one of the figure's {} nodes",
                self.node_count()
            ));
        }
        self.head = node;
        Ok(())
    }

    /// Names the feet: the nodes the figure is meant to stand and step on
    /// (the gait measures and the feet descriptors follow them; every other
    /// node on the ground drags). Refused if one is not a node or is the
    /// head. Unless set, the feet are the extremities (nodes with one limb)
    /// other than the head.
    pub fn set_feet(&mut self, feet: &[usize]) -> Result<(), String> {
        if let Some(&bad) = feet
            .iter()
            .find(|&&n| n >= self.node_count() || n == self.head)
        {
            return Err(format!("node {bad} cannot be a foot"));
        }
        let mut feet = feet.to_vec();
        feet.sort_unstable();
        feet.dedup();
        self.feet = Some(feet);
        Ok(())
    }

    /// The feet (see [`Plan::set_feet`]), in node order.
    pub fn feet(&self) -> Vec<usize> {
        if let Some(feet) = &self.feet {
            return feet.clone();
        }
        let mut degree = vec![0u32; self.node_count()];
        for i in 0..self.limbs.len() {
            degree[self.start_node(i)] += 1;
            degree[self.end_node(i)] += 1;
        }
        (0..self.node_count())
            .filter(|&n| degree[n] == 1 && n != self.head)
            .collect()
    }

    /// Gives the figure a front: it faces the way from node `back` to node
    /// `front` (horizontally), as a Vertebrate faces along its backbone
    /// towards its head. The heading measure follows it.
    pub fn set_front(&mut self, back: usize, front: usize) -> Result<(), String> {
        let n = self.node_count();
        if back >= n || front >= n || back == front {
            return Err(format!("nodes {back} and {front} cannot give a front"));
        }
        self.front = Some((back, front));
        Ok(())
    }

    /// The (back, front) nodes of a figure with a front (see
    /// [`Plan::set_front`]).
    pub fn front(&self) -> Option<(usize, usize)> {
        self.front
    }

    /// 2D or 3D.
    pub fn dim(&self) -> Dim {
        self.dim
    }

    /// The base frequency, Hz.
    pub fn frequency(&self) -> f32 {
        self.frequency
    }

    /// The limbs, parents before children.
    pub fn limbs(&self) -> &[Limb] {
        &self.limbs
    }

    /// The head node.
    pub fn head(&self) -> usize {
        self.head
    }

    /// Number of nodes: the root and one per limb.
    pub fn node_count(&self) -> usize {
        self.limbs.len() + 1
    }

    /// The node limb `i` starts at.
    pub fn start_node(&self, i: usize) -> usize {
        self.limbs
            .get(i)
            .and_then(|l| l.parent)
            .map_or(0, |p| p + 1)
    }

    /// The node limb `i` ends at.
    pub fn end_node(&self, i: usize) -> usize {
        i + 1
    }

    /// Sum of the limb lengths: the figure's mass.
    pub fn total_length(&self) -> f32 {
        self.limbs.iter().map(|l| l.length).sum()
    }

    /// Seconds after which the whole motion repeats: `2 / F` covers joints
    /// at `F / 2`, `F` and `2 F`.
    pub fn period(&self) -> f32 {
        2.0 / self.frequency
    }

    /// The same morphology with every motion switched off (the motor off).
    pub fn still(&self) -> Plan {
        let mut plan = self.clone();
        for l in &mut plan.limbs {
            l.yaw_motion = Sine::STILL;
            l.pitch_motion = Sine::STILL;
        }
        plan
    }

    /// The longest path through the tree from `node` to any node, the sum of
    /// the limb lengths along it: no pose can put that node further than
    /// this from any other.
    pub fn reach(&self, node: usize) -> f32 {
        let n = self.node_count();
        let mut dist = vec![f32::INFINITY; n];
        if node >= n {
            return 0.0;
        }
        dist[node] = 0.0;
        // A tree has one path between two nodes; relaxing every edge
        // `n` times finds all of them without building adjacency lists.
        for _ in 0..n {
            for i in 0..self.limbs.len() {
                let (a, b) = (self.start_node(i), self.end_node(i));
                let l = self.limbs[i].length;
                if dist[a] + l < dist[b] {
                    dist[b] = dist[a] + l;
                }
                if dist[b] + l < dist[a] {
                    dist[a] = dist[b] + l;
                }
            }
        }
        dist.into_iter()
            .filter(|d| d.is_finite())
            .fold(0.0, f32::max)
    }

    /// Checks the plan can be simulated: at least one limb, a finite positive
    /// base frequency.
    pub fn validate(&self) -> Result<(), String> {
        if self.limbs.is_empty() {
            return Err("a figure needs at least one limb".into());
        }
        if !(self.frequency.is_finite() && self.frequency > 0.0) {
            return Err(format!("base frequency {} Hz", self.frequency));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limbs_form_a_tree_and_nodes_are_numbered() {
        let mut p = Plan::new(Dim::Spatial, 1.0);
        let a = p.add(Limb::new(None, 1.0, 0.0, 0.0)).unwrap();
        let b = p.add(Limb::new(Some(a), 0.5, 0.0, 0.0)).unwrap();
        let c = p.add(Limb::new(None, 2.0, 0.0, 0.0)).unwrap();
        assert!(p.add(Limb::new(Some(3), 1.0, 0.0, 0.0)).is_err());
        assert!(p.add(Limb::new(None, 0.0, 0.0, 0.0)).is_err());
        assert!(p.add(Limb::new(None, 1.0, f32::NAN, 0.0)).is_err());
        assert_eq!((p.start_node(a), p.end_node(a)), (0, 1));
        assert_eq!((p.start_node(b), p.end_node(b)), (1, 2));
        assert_eq!((p.start_node(c), p.end_node(c)), (0, 3));
        assert_eq!(p.node_count(), 4);
        assert_eq!(p.total_length(), 3.5);
        // From the tip of b: back through a to the root, then out along c.
        assert_eq!(p.reach(2), 3.5);
        assert_eq!(p.reach(0), 2.0);
        assert!(p.set_head(4).is_err());
        p.set_head(2).unwrap();
        assert_eq!(p.head(), 2);
        assert!(p.validate().is_ok());
        // Feet: the extremities but the head, unless named; never the head
        // or a node that is not there. A front needs two nodes.
        assert_eq!(p.feet(), [3]);
        assert!(p.set_feet(&[2]).is_err() && p.set_feet(&[4]).is_err());
        p.set_feet(&[3, 1, 3]).unwrap();
        assert_eq!(p.feet(), [1, 3]);
        assert_eq!(p.front(), None);
        assert!(p.set_front(1, 1).is_err() && p.set_front(0, 4).is_err());
        p.set_front(0, 2).unwrap();
        assert_eq!(p.front(), Some((0, 2)));
        assert!(Plan::new(Dim::Planar, 1.0).validate().is_err());
        assert!(Plan::new(Dim::Planar, 0.0).validate().is_err());
        // Joint names: defaults, chosen ones, and the ones refused.
        assert_eq!((p.root_name(), p.name(1)), ("root", "limb_1"));
        assert!(p.is_leaf(1) && !p.is_leaf(0) && p.is_leaf(2));
        let mut q = Plan::new(Dim::Planar, 1.0);
        q.set_root_name("pelvis").unwrap();
        q.add_named("torso", Limb::new(None, 1.0, 0.0, 0.0))
            .unwrap();
        assert_eq!(q.name(0), "torso");
        for bad in ["torso", "pelvis", "", "a-b", "tip_end"] {
            assert!(
                q.add_named(bad, Limb::new(None, 1.0, 0.0, 0.0)).is_err(),
                "{bad}"
            );
        }
        assert_eq!(q.limbs().len(), 1);
    }

    #[test]
    fn mirroring_negates_yaw_only() {
        let l = Limb::new(None, 1.0, 0.4, -0.3)
            .yawing(Sine::new(0.2, crate::Ratio::One, 0.1))
            .pitching(Sine::new(0.5, crate::Ratio::Half, 0.0));
        let m = l.mirrored();
        assert_eq!((m.yaw, m.pitch), (-0.4, -0.3));
        assert_eq!(m.yaw_motion.amplitude, -0.2);
        assert_eq!(m.pitch_motion, l.pitch_motion);
        assert_eq!(m.mirrored(), l);
    }
}
