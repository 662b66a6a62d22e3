//! A loaded species and its phenotypes, seen from the host: every call into the
//! plugin goes through here, and every value that comes back is checked.

use std::{fmt, path::PathBuf};

use abi_stable::std_types::{RResult, RSlice, RSliceMut};
use phenotype_api::{
    abi::PhenotypeBox, abi::SpeciesModuleRef, validate_skeleton, Capabilities, DrawList, Gesture,
    Joint, Manifest, Point3, Rotation, ViewKind,
};

use super::output::{cap_draw_list, check_draw_list, DrawLimits};

/// Where a species came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// Loaded from this shared library.
    File(PathBuf),
    /// Linked into the host binary (benchmarks, tests).
    Static(&'static str),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::File(p) => write!(f, "{}", p.display()),
            Origin::Static(name) => write!(f, "<linked {name}>"),
        }
    }
}

/// Something a plugin did wrong in one call: an error it returned, a panic it
/// caught, or an output the host refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Fault {
    /// The plugin returned an error (a caught panic included) from `call`.
    #[error("{}", plugin_message(call, message))]
    Plugin {
        /// The entry point: build, step, draw, fitness or head.
        call: &'static str,
        /// The plugin's message.
        message: String,
    },
    /// The plugin returned a value the host does not accept.
    #[error("{call} returned bad output: {problem}")]
    BadOutput {
        /// The entry point.
        call: &'static str,
        /// What was wrong.
        problem: String,
    },
    /// The plugin's process (see `plugin::isolation`) crashed, exited or
    /// hung and was stopped.
    #[error("{what}")]
    Process {
        /// What happened, as a sentence.
        what: String,
    },
}

/// The SDK's messages already start with the call ("step panicked: ...");
/// other plugins' may not.
fn plugin_message(call: &str, message: &str) -> String {
    if message.starts_with(call) {
        message.to_owned()
    } else {
        format!("{call}: {message}")
    }
}

fn plugin_result<T>(
    call: &'static str,
    r: RResult<T, abi_stable::std_types::RString>,
) -> Result<T, Fault> {
    match r {
        RResult::ROk(v) => Ok(v),
        RResult::RErr(e) => Err(Fault::Plugin {
            call,
            message: e.into_string(),
        }),
    }
}

/// A species whose manifest has been read and validated.
pub struct Species {
    manifest: Manifest,
    module: SpeciesModuleRef,
    origin: Origin,
    notes: Vec<String>,
}

impl fmt::Debug for Species {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Species")
            .field("id", &self.manifest.id.as_str())
            .field("origin", &self.origin)
            .finish()
    }
}

impl Species {
    /// Reads and validates the manifest of a root module. The error is a
    /// sentence for the user (the caller adds the file name).
    pub fn from_module(module: SpeciesModuleRef, origin: Origin) -> Result<Self, String> {
        let manifest = match (module.manifest())() {
            RResult::ROk(m) => m,
            RResult::RErr(e) => return Err(format!("its manifest call failed: {e}")),
        };
        manifest
            .validate()
            .map_err(|e| format!("invalid manifest: {e}"))?;
        let (manifest, notes) = degrade_unknown(manifest);
        Ok(Self {
            manifest,
            module,
            origin,
            notes,
        })
    }

    /// What this host could not honour in the manifest (constants a newer
    /// plugin uses that this host does not know) and how it degraded, one
    /// sentence each; empty for a species built for this host.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Whether the species declares `capability`.
    pub fn has(&self, capability: Capabilities) -> bool {
        self.manifest.capabilities.contains(capability)
    }

    /// The species' validated manifest.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// The species id.
    pub fn id(&self) -> &str {
        &self.manifest.id
    }

    /// Where the species was loaded from.
    pub fn origin(&self) -> &Origin {
        &self.origin
    }

    /// Number of genes per genome.
    pub fn gene_count(&self) -> usize {
        self.manifest.genes.len()
    }

    /// Number of fitness terms a phenotype reports.
    pub fn fitness_count(&self) -> usize {
        self.manifest.fitness.len()
    }

    /// Builds a phenotype. `genes` must have [`Self::gene_count`] values in
    /// `[0, 1]`; the host's genotype library guarantees it, and this checks it
    /// again so no caller can hand a plugin garbage.
    pub fn build(&self, genes: &[f32], seed: u64) -> Result<Phenotype, Fault> {
        if genes.len() != self.gene_count() {
            return Err(Fault::BadOutput {
                call: "build",
                problem: format!(
                    "the host offered {} genes, the species declares {}",
                    genes.len(),
                    self.gene_count()
                ),
            });
        }
        if let Some(i) = genes.iter().position(|g| !(0.0..=1.0).contains(g)) {
            return Err(Fault::BadOutput {
                call: "build",
                problem: format!("gene {i} is {} (outside [0, 1])", genes[i]),
            });
        }
        let inner = plugin_result(
            "build",
            (self.module.build())(RSlice::from_slice(genes), seed),
        )?;
        Ok(Phenotype {
            inner,
            fitness_count: self.fitness_count(),
            descriptor_count: if self.has(Capabilities::DESCRIPTORS) {
                self.manifest.descriptors.len()
            } else {
                0
            },
            skeleton: self.has(Capabilities::SKELETON),
        })
    }
}

/// One live phenotype of a loaded species.
pub struct Phenotype {
    inner: PhenotypeBox,
    fitness_count: usize,
    descriptor_count: usize,
    skeleton: bool,
}

impl Phenotype {
    /// Advances by `dt` seconds.
    pub fn step(&mut self, dt: f32) -> Result<(), Fault> {
        plugin_result("step", self.inner.step(dt))
    }

    /// Draws into `out` (cleared first) and checks the result: every point and
    /// size finite, every range inside the list. A frame over `limits` is
    /// capped; the warning comes back as `Ok(Some(..))`.
    pub fn draw(&self, out: &mut DrawList, limits: &DrawLimits) -> Result<Option<String>, Fault> {
        out.clear();
        plugin_result("draw", self.inner.draw(out))?;
        let warning = cap_draw_list(out, limits);
        check_draw_list(out).map_err(|problem| Fault::BadOutput {
            call: "draw",
            problem,
        })?;
        Ok(warning)
    }

    /// Writes the raw fitness terms into `out` (one per declared function) and
    /// checks that each is finite.
    pub fn fitness(&self, out: &mut [f32]) -> Result<(), Fault> {
        if out.len() != self.fitness_count {
            return Err(Fault::BadOutput {
                call: "fitness",
                problem: format!(
                    "the host asked for {} terms, the species declares {}",
                    out.len(),
                    self.fitness_count
                ),
            });
        }
        out.fill(0.0);
        plugin_result(
            "fitness",
            self.inner.fitness(RSliceMut::from_mut_slice(out)),
        )?;
        if let Some(i) = out.iter().position(|v| !v.is_finite()) {
            return Err(Fault::BadOutput {
                call: "fitness",
                problem: format!("term {i} is {}", out[i]),
            });
        }
        Ok(())
    }

    /// Hands the phenotype the user's gesture.
    pub fn set_gesture(&mut self, gesture: &Gesture) -> Result<(), Fault> {
        plugin_result("set_gesture", self.inner.set_gesture(gesture))
    }

    /// The tracked point, if the phenotype has one; a non-finite point is a fault.
    pub fn head(&self) -> Result<Option<Point3>, Fault> {
        let p = plugin_result("head", self.inner.head())?.into_option();
        match p {
            Some(p) if !p.is_finite() => Err(Fault::BadOutput {
                call: "head",
                problem: format!("the point {p:?} is not finite"),
            }),
            other => Ok(other),
        }
    }

    /// The behaviour descriptors (one per declared descriptor, none for a
    /// species without the capability), checked finite and clamped into
    /// `[0, 1]`.
    pub fn descriptor(&self) -> Result<Vec<f32>, Fault> {
        let mut out = vec![0.0; self.descriptor_count];
        if out.is_empty() {
            return Ok(out);
        }
        plugin_result(
            "descriptor",
            self.inner.descriptor(RSliceMut::from_mut_slice(&mut out)),
        )?;
        if let Some(i) = out.iter().position(|v| !v.is_finite()) {
            return Err(Fault::BadOutput {
                call: "descriptor",
                problem: format!("descriptor {i} is {}", out[i]),
            });
        }
        for v in &mut out {
            *v = v.clamp(0.0, 1.0);
        }
        Ok(out)
    }

    /// The joint hierarchy of a species with a skeleton (`None` without the
    /// capability), checked with [`validate_skeleton`].
    pub fn skeleton(&self) -> Result<Option<Vec<Joint>>, Fault> {
        if !self.skeleton {
            return Ok(None);
        }
        let joints = plugin_result("skeleton", self.inner.skeleton())?.into_vec();
        validate_skeleton(&joints).map_err(|problem| Fault::BadOutput {
            call: "skeleton",
            problem,
        })?;
        Ok(Some(joints))
    }

    /// The current pose for a skeleton of `joints` joints: the root's position
    /// and each joint's rotation relative to its parent, checked finite and
    /// normalised.
    pub fn pose(&self, joints: usize) -> Result<(Point3, Vec<Rotation>), Fault> {
        let mut root = Point3::default();
        let mut rotations = vec![Rotation::IDENTITY; joints];
        plugin_result(
            "pose",
            self.inner
                .pose(&mut root, RSliceMut::from_mut_slice(&mut rotations)),
        )?;
        if !root.is_finite() {
            return Err(Fault::BadOutput {
                call: "pose",
                problem: format!("the root position {root:?} is not finite"),
            });
        }
        if let Some(i) = rotations.iter().position(|r| !r.is_finite()) {
            return Err(Fault::BadOutput {
                call: "pose",
                problem: format!("joint {i}'s rotation {:?} is not finite", rotations[i]),
            });
        }
        for r in &mut rotations {
            *r = Rotation::new(r.x, r.y, r.z, r.w);
        }
        Ok((root, rotations))
    }
}

/// Replaces what this host does not know in a valid manifest by what it
/// does, the way the ABI's version policy promises (unknown fitness sense:
/// weight 0; unknown view: a plane; unknown gene kind: continuous; unknown
/// capability flags: ignored), and says so, one sentence each.
fn degrade_unknown(mut manifest: Manifest) -> (Manifest, Vec<String>) {
    let mut notes = Vec::new();
    for f in manifest.fitness.iter_mut() {
        if f.sense.sign().is_none() {
            notes.push(format!(
                "fitness `{}` has a sense this host does not know ({}): it counts with weight 0",
                f.id, f.sense.0
            ));
            f.default_weight = 0.0;
        }
    }
    if !manifest.view.kind.is_known() {
        notes.push(format!(
            "the view kind {} is unknown to this host: drawn as a plane",
            manifest.view.kind.0
        ));
        manifest.view.kind = ViewKind::PLANE;
    }
    for g in manifest.genes.iter() {
        if g.kind.name().is_none() {
            notes.push(format!(
                "gene `{}` has a kind this host does not know ({}): treated as continuous",
                g.id, g.kind.0
            ));
        }
    }
    let known = Capabilities::HEAD
        .with(Capabilities::SKELETON)
        .with(Capabilities::DESCRIPTORS);
    let unknown = manifest.capabilities.0 & !known.0;
    if unknown != 0 {
        notes.push(format!(
            "capability flags {unknown:#x} are unknown to this host: ignored"
        ));
        manifest.capabilities = Capabilities(manifest.capabilities.0 & known.0);
    }
    (manifest, notes)
}

#[cfg(test)]
mod tests {
    use phenotype_api::{FitnessInfo, FitnessSense, GeneInfo, GeneKind};

    use super::*;

    #[test]
    fn unknown_constants_degrade_with_a_note() {
        let mut m = Manifest::new("s", "S", "1")
            .gene(GeneInfo::real("a", "A", 0.0, 1.0))
            .fitness(FitnessInfo::reward("good", "Good", 1.0, ""))
            .fitness(FitnessInfo::reward("odd", "Odd", 2.0, ""));
        m.fitness[1].sense = FitnessSense(7);
        m.view.kind = ViewKind(9);
        m.genes[0].kind = GeneKind(200);
        m.capabilities = Capabilities(Capabilities::HEAD.0 | 1 << 30);
        let (m, notes) = degrade_unknown(m);
        assert_eq!(m.fitness[0].default_weight, 1.0);
        assert_eq!(m.fitness[1].default_weight, 0.0);
        assert_eq!(m.view.kind, ViewKind::PLANE);
        assert_eq!(m.capabilities, Capabilities::HEAD);
        assert_eq!(notes.len(), 4, "{notes:?}");
        assert!(notes[0].contains("`odd`") && notes[0].contains("weight 0"));
        assert!(notes[1].contains("plane"));
        assert!(notes[2].contains("continuous"));
    }
}
