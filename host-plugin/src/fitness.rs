//! Fitness plugins seen from the host: a loaded plugin, which species it
//! applies to, and the running evaluators that measure one phenotype.
//!
//! A species with fitness plugins attached lists their functions after its
//! own (see [`super::Species::with_fitness`]), so that weights, logs, the
//! window's sliders and genotype files treat every term alike.

use std::{fmt, path::PathBuf, sync::Arc};

use abi_stable::std_types::{RResult, RSlice, RSliceMut, RVec};
use phenotype_api::{
    fitness::{EvaluatorBox, FitnessModuleRef},
    Capabilities, Context, Ending, FitnessManifest, Manifest, Needs, Observation, Setting,
    ViewKind,
};

use super::Fault;

/// A fitness plugin whose manifest has been read and validated.
pub struct FitnessPlugin {
    manifest: FitnessManifest,
    /// `None` with isolation on: its code then runs only in the sandboxes
    /// of the species it measures, never in this process.
    module: Option<FitnessModuleRef>,
    origin: PathBuf,
}

impl fmt::Debug for FitnessPlugin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FitnessPlugin")
            .field("id", &self.manifest.id.as_str())
            .field("origin", &self.origin)
            .finish()
    }
}

impl FitnessPlugin {
    /// Reads and validates the manifest of a root module. The error is a
    /// sentence for the user (the caller adds the file name).
    pub fn from_module(module: FitnessModuleRef, origin: PathBuf) -> Result<Self, String> {
        let manifest = match (module.manifest())() {
            RResult::ROk(m) => m,
            RResult::RErr(e) => return Err(format!("its manifest call failed: {e}")),
        };
        manifest
            .validate()
            .map_err(|e| format!("invalid fitness manifest: {e}"))?;
        Ok(Self {
            manifest,
            module: Some(module),
            origin,
        })
    }

    /// A fitness plugin whose code runs only in processes of its own, from
    /// the manifest its probe reported (validated again here).
    pub fn apart(manifest: FitnessManifest, origin: PathBuf) -> Result<Self, String> {
        manifest
            .validate()
            .map_err(|e| format!("invalid fitness manifest: {e}"))?;
        Ok(Self {
            manifest,
            module: None,
            origin,
        })
    }

    /// The validated manifest.
    pub fn manifest(&self) -> &FitnessManifest {
        &self.manifest
    }

    /// The plugin id.
    pub fn id(&self) -> &str {
        &self.manifest.id
    }

    /// The file it was loaded from.
    pub fn origin(&self) -> &PathBuf {
        &self.origin
    }

    /// Whether its functions apply to a species with this manifest, and if
    /// not, why (a sentence naming what the species lacks).
    pub fn applies_to(&self, species: &Manifest) -> Result<(), String> {
        let needs = self.manifest.needs;
        let unknown = needs.0 & !Needs::KNOWN.0;
        if unknown != 0 {
            return Err(format!(
                "it needs {unknown:#x}, which this cet does not know how to provide"
            ));
        }
        let has = |c| species.capabilities.contains(c);
        let lacks = [
            (Needs::HEAD, has(Capabilities::HEAD), "has no tracked head"),
            (Needs::POSE, has(Capabilities::SKELETON), "has no skeleton"),
            (
                Needs::DESCRIPTORS,
                has(Capabilities::DESCRIPTORS),
                "declares no behaviour descriptors",
            ),
            (
                Needs::PLANE,
                species.view.kind == ViewKind::PLANE,
                "is not a flat (plane) picture",
            ),
        ];
        let missing: Vec<&str> = lacks
            .iter()
            .filter(|(need, present, _)| needs.contains(*need) && !present)
            .map(|(_, _, what)| *what)
            .collect();
        if missing.is_empty() {
            Ok(())
        } else {
            Err(format!("`{}` {}", species.id, missing.join(" and ")))
        }
    }

    fn fault(&self, call: &'static str, message: impl fmt::Display) -> Fault {
        Fault::Plugin {
            call,
            message: format!(
                "{call}: fitness plugin `{}` ({}): {message}",
                self.id(),
                self.origin.display()
            ),
        }
    }
}

/// A fitness plugin attached to one species, with the settings it runs with.
#[derive(Debug, Clone)]
pub struct Attached {
    /// The plugin.
    pub plugin: Arc<FitnessPlugin>,
    /// Every declared setting with its value (the user's or the default).
    pub settings: Vec<(String, String)>,
    /// Whether it measures in evaluations: a plugin none of whose terms is
    /// weighted is not run (its terms read 0), so that an unused plugin
    /// costs nothing and a broken one breaks nothing until it is used.
    pub active: bool,
}

impl Attached {
    /// `plugin` with the user's `values` over its declared defaults; `values`
    /// are `(plugin id, setting id, value)`, and only this plugin's count.
    pub fn new(plugin: Arc<FitnessPlugin>, values: &[(String, String, String)]) -> Self {
        let settings = plugin
            .manifest()
            .settings
            .iter()
            .map(|s| {
                let value = values
                    .iter()
                    .find(|(p, id, _)| p == plugin.id() && id == s.id.as_str())
                    .map(|(_, _, v)| v.clone())
                    .unwrap_or_else(|| s.default.to_string());
                (s.id.to_string(), value)
            })
            .collect();
        Self {
            plugin,
            settings,
            active: true,
        }
    }
}

/// What one phenotype's fitness plugins need, and their running evaluators.
pub(crate) struct Evaluators {
    running: Vec<Running>,
    /// The union of the plugins' needs.
    pub needs: Needs,
    /// Simulated seconds observed.
    pub time: f32,
    /// Picture samples taken so far.
    pictures: u64,
}

struct Running {
    evaluator: EvaluatorBox,
    plugin: Arc<FitnessPlugin>,
    /// Where its terms go in the species' extended list.
    offset: usize,
    count: usize,
}

/// Everything a phenotype exposed after one step, gathered by the host.
pub(crate) struct Exposed<'a> {
    pub head: Option<phenotype_api::Point3>,
    pub root: phenotype_api::Point3,
    pub rotations: &'a [phenotype_api::Rotation],
    pub picture: Option<&'a phenotype_api::DrawList>,
}

impl Evaluators {
    /// Begins one evaluator per attached plugin for a phenotype of the
    /// species `manifest` (its own terms come first: `own_terms`).
    pub fn begin(
        attached: &[Attached],
        manifest: &Manifest,
        own_terms: usize,
        skeleton: &[phenotype_api::Joint],
        duration: f32,
        dt: f32,
    ) -> Result<Self, Fault> {
        let mut running = Vec::with_capacity(attached.len());
        let mut needs = Needs::NONE;
        let mut offset = own_terms;
        for a in attached {
            let m = a.plugin.manifest();
            if !a.active {
                offset += m.functions.len();
                continue;
            }
            let context = Context {
                species: manifest.id.clone(),
                view: manifest.view,
                duration,
                dt,
                skeleton: if m.needs.contains(Needs::POSE) {
                    RVec::from(skeleton.to_vec())
                } else {
                    RVec::new()
                },
                terms: manifest.fitness[..own_terms].iter().cloned().collect(),
                descriptors: manifest.descriptors.clone(),
                settings: a
                    .settings
                    .iter()
                    .map(|(id, value)| Setting {
                        id: id.as_str().into(),
                        value: value.as_str().into(),
                    })
                    .collect(),
            };
            let Some(module) = a.plugin.module.as_ref() else {
                return Err(a.plugin.fault(
                    "begin",
                    "its code runs only in the species' own process (isolation is on)",
                ));
            };
            let evaluator = match (module.begin())(&context) {
                RResult::ROk(e) => e,
                RResult::RErr(e) => return Err(a.plugin.fault("begin", e)),
            };
            needs = needs.with(m.needs);
            running.push(Running {
                evaluator,
                plugin: Arc::clone(&a.plugin),
                offset,
                count: m.functions.len(),
            });
            offset += m.functions.len();
        }
        Ok(Self {
            running,
            needs,
            time: 0.0,
            pictures: 0,
        })
    }

    /// Whether the step that ends at `time + dt` is one the picture is
    /// sampled on ([`phenotype_api::PICTURE_RATE`] per second, the first
    /// step included).
    pub fn wants_picture(&self, dt: f32) -> bool {
        self.needs.contains(Needs::PICTURE)
            && (self.pictures == 0
                || (self.time + dt) * phenotype_api::PICTURE_RATE >= self.pictures as f32)
    }

    /// Hands every evaluator what the phenotype exposed after a step of `dt`.
    pub fn observe(&mut self, dt: f32, exposed: &Exposed<'_>) -> Result<(), Fault> {
        self.time += dt;
        if exposed.picture.is_some() {
            self.pictures += 1;
        }
        let observation = Observation {
            time: self.time,
            head: exposed.head.into(),
            root: exposed.root,
            rotations: RSlice::from_slice(exposed.rotations),
            picture: exposed.picture.into(),
        };
        for r in &mut self.running {
            if let RResult::RErr(e) = r.evaluator.observe(&observation) {
                return Err(r.plugin.fault("observe", e));
            }
        }
        Ok(())
    }

    /// Writes every plugin's terms into `out` (the species' extended list,
    /// its own terms already in place) and checks each is finite.
    pub fn finish(
        &self,
        out: &mut [f32],
        own_terms: usize,
        descriptor: &[f32],
    ) -> Result<(), Fault> {
        let (own, rest) = out.split_at_mut(own_terms);
        let ending = Ending {
            time: self.time,
            terms: if self.needs.contains(Needs::TERMS) {
                RSlice::from_slice(own)
            } else {
                RSlice::from_slice(&[])
            },
            descriptor: RSlice::from_slice(descriptor),
        };
        for r in &self.running {
            let slot = &mut rest[r.offset - own_terms..r.offset - own_terms + r.count];
            slot.fill(0.0);
            if let RResult::RErr(e) = r.evaluator.finish(&ending, RSliceMut::from_mut_slice(slot)) {
                return Err(r.plugin.fault("finish", e));
            }
            if let Some(i) = slot.iter().position(|v| !v.is_finite()) {
                return Err(Fault::BadOutput {
                    call: "finish",
                    problem: format!(
                        "fitness plugin `{}` ({}) returned {} for `{}`",
                        r.plugin.id(),
                        r.plugin.origin().display(),
                        slot[i],
                        r.plugin.manifest().functions[i].id
                    ),
                });
            }
        }
        Ok(())
    }
}
