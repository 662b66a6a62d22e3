//! A loaded species and its phenotypes, seen from the host: every call into the
//! plugin goes through here, and every value that comes back is checked.
//!
//! A species' code runs either in this process (its library loaded here) or,
//! with isolation on, in processes of its own: then this process holds only
//! its manifest, a [`Stage`] for the phenotypes on screen and a [`Sandbox`]
//! for evaluations, and a [`Phenotype`] is a handle into the stage. Either
//! way the same checks apply to what comes back.

use std::{
    fmt,
    path::{Path, PathBuf},
    sync::Arc,
};

use abi_stable::std_types::{RResult, RSlice, RSliceMut};
use phenotype_api::{
    abi::PhenotypeBox, abi::SpeciesModuleRef, validate_skeleton, Capabilities, DrawList, Gesture,
    Joint, Manifest, Point3, Rotation, ViewKind,
};

use crate::{
    evaluation::{Job, Measured},
    fault::Fault,
    fitness::{Attached, Evaluators, Exposed},
    output::{check_drawing, check_head, DrawLimits},
    parent::{Isolation, Sandbox, Stage},
    protocol::{Answer, Attachments, Call, Drawing},
};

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
///
/// With fitness plugins attached ([`Species::with_fitness`]) its manifest
/// lists their functions after the species' own, so that everything that
/// weights, logs or shows terms treats them alike.
#[derive(Clone)]
pub struct Species {
    manifest: Manifest,
    backend: Backend,
    origin: Origin,
    notes: Vec<String>,
    /// How many of `manifest.fitness` are the species' own (the rest come
    /// from `attached`, in order).
    own_terms: usize,
    attached: Vec<Attached>,
}

/// Where a species' code runs.
#[derive(Clone)]
enum Backend {
    /// Its library is loaded into this process.
    Module(SpeciesModuleRef),
    /// In processes of its own: the phenotypes on screen in `stage`,
    /// evaluations in `sandbox`. Its library is not loaded here.
    Apart {
        stage: Arc<Stage>,
        sandbox: Arc<Sandbox>,
        isolation: Isolation,
    },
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
            own_terms: manifest.fitness.len(),
            manifest,
            backend: Backend::Module(module),
            origin,
            notes,
            attached: Vec::new(),
        })
    }

    /// A species whose code runs only in processes of its own, from the
    /// manifest its probe reported (validated again here: a child's word is
    /// not trusted) and the notes the child made about it.
    pub fn apart(
        manifest: Manifest,
        mut notes: Vec<String>,
        file: &Path,
        isolation: &Isolation,
    ) -> Result<Self, String> {
        manifest
            .validate()
            .map_err(|e| format!("invalid manifest: {e}"))?;
        let probed = manifest.clone();
        let (manifest, more) = degrade_unknown(manifest);
        notes.extend(more);
        let sandbox = Arc::new(Sandbox::scaled(
            isolation,
            file,
            Attachments::data_of(file, &manifest),
        ));
        Ok(Self {
            own_terms: manifest.fitness.len(),
            manifest,
            backend: Backend::Apart {
                stage: Arc::new(Stage::new(isolation, file, probed)),
                sandbox,
                isolation: isolation.clone(),
            },
            origin: Origin::File(file.to_path_buf()),
            notes,
            attached: Vec::new(),
        })
    }

    /// The sandbox evaluations of this species run in, when its code runs
    /// apart.
    pub fn sandbox(&self) -> Option<&Arc<Sandbox>> {
        match &self.backend {
            Backend::Apart { sandbox, .. } => Some(sandbox),
            Backend::Module(_) => None,
        }
    }

    /// The stage its phenotypes on screen live in, when its code runs apart.
    pub fn stage(&self) -> Option<&Arc<Stage>> {
        match &self.backend {
            Backend::Apart { stage, .. } => Some(stage),
            Backend::Module(_) => None,
        }
    }

    /// Evaluates `jobs` (each built, stepped and measured, see
    /// [`crate::evaluate`]), results in job order: in this process on
    /// `pool`'s threads, or, for a species whose code runs apart, in its
    /// sandbox (`sandbox` instead, when given) with as many threads. The
    /// one place that tells the two apart, so that callers never do.
    ///
    /// A child's word is not trusted: what it measured must have the shape
    /// the manifest declares, finite, or it is the job's fault.
    pub fn evaluate_all(
        &self,
        jobs: &[Job],
        pool: &rayon::ThreadPool,
        sandbox: Option<&Sandbox>,
    ) -> Vec<Result<Measured, Fault>> {
        use rayon::prelude::*;
        let sandbox = sandbox.or(self.sandbox().map(|s| &**s));
        match sandbox {
            Some(sandbox) => {
                let descriptors = if self.has(Capabilities::DESCRIPTORS) {
                    self.manifest.descriptors.len()
                } else {
                    0
                };
                sandbox
                    .evaluate(jobs, pool.current_num_threads(), &self.active_plugins())
                    .into_iter()
                    .map(|r| r.and_then(|m| m.checked(self.fitness_count(), descriptors)))
                    .collect()
            }
            None => pool.install(|| {
                jobs.par_iter()
                    .map(|job| {
                        crate::evaluate(self, &job.genes, job.seed, job.steps, job.gesture.as_ref())
                    })
                    .collect()
            }),
        }
    }

    /// This species with `plugins` attached (replacing any attached
    /// before), each plugin's functions listed after the species' own terms
    /// in the order given. The caller checks that each applies
    /// ([`super::FitnessPlugin::applies_to`]); a plugin with a function id
    /// the species already has is left out, with a note.
    pub fn with_fitness(&self, plugins: Vec<Attached>) -> Species {
        let mut species = self.clone();
        species.manifest.fitness.truncate(self.own_terms);
        species.attached.clear();
        for a in plugins {
            let functions = &a.plugin.manifest().functions;
            if let Some(clash) = functions
                .iter()
                .find(|f| species.manifest.fitness_index(&f.id).is_some())
            {
                species.notes.push(format!(
                    "fitness plugin `{}` ({}) is not used: `{}` is already a fitness term here",
                    a.plugin.id(),
                    a.plugin.origin().display(),
                    clash.id
                ));
                continue;
            }
            species.manifest.fitness.extend(functions.iter().cloned());
            species.attached.push(a);
        }
        // The evaluating child loads the attached plugins too.
        if let (Backend::Apart { isolation, .. }, Origin::File(file)) =
            (&self.backend, &self.origin)
        {
            let sandbox = Sandbox::scaled(isolation, file, Attachments::of(&species));
            if let Backend::Apart { sandbox: s, .. } = &mut species.backend {
                *s = Arc::new(sandbox);
            }
        }
        species
    }

    /// How many of this species' phenotypes panicked while being dropped in
    /// this process (the SDK catches and counts them): `None` when its
    /// code runs apart, or its plugin predates the count.
    pub fn drop_panics(&self) -> Option<u64> {
        match &self.backend {
            Backend::Module(module) => module.drop_panics().map(|count| count()),
            Backend::Apart { .. } => None,
        }
    }

    /// The fitness plugins attached, in the order of their terms.
    pub fn fitness_plugins(&self) -> &[Attached] {
        &self.attached
    }

    /// The attached plugin that term `term` (an index into the manifest's
    /// fitness list) comes from; `None` for the species' own terms.
    pub fn term_plugin(&self, term: usize) -> Option<&Attached> {
        let mut k = term.checked_sub(self.own_terms)?;
        self.attached.iter().find(|a| {
            let n = a.plugin.manifest().functions.len();
            let here = k < n;
            k = k.saturating_sub(n);
            here
        })
    }

    /// Which attached plugins measure in evaluations, in attachment order.
    pub fn active_plugins(&self) -> Vec<bool> {
        self.attached.iter().map(|a| a.active).collect()
    }

    /// This species with only the attached plugins of `active` measuring
    /// (missing entries: off). Their terms stay in the list; an inactive
    /// plugin's read 0.
    pub fn with_active_plugins(&self, active: &[bool]) -> Species {
        let mut species = self.clone();
        for (i, a) in species.attached.iter_mut().enumerate() {
            a.active = active.get(i).copied().unwrap_or(false);
        }
        species
    }

    /// The plugins that have a term with a positive weight in `weights`
    /// (the species' term order): the ones worth running.
    pub fn weighted_plugins(&self, weights: &[f32]) -> Vec<bool> {
        let mut offset = self.own_terms;
        self.attached
            .iter()
            .map(|a| {
                let n = a.plugin.manifest().functions.len();
                let used = weights
                    .get(offset..offset + n)
                    .is_some_and(|w| w.iter().any(|w| *w > 0.0));
                offset += n;
                used
            })
            .collect()
    }

    /// Number of the species' own fitness terms (the first of
    /// [`Self::fitness_count`]).
    pub fn own_fitness_count(&self) -> usize {
        self.own_terms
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

    /// Number of fitness terms a phenotype reports: the species' own and
    /// those of attached fitness plugins.
    pub fn fitness_count(&self) -> usize {
        self.manifest.fitness.len()
    }

    /// Builds a phenotype. `genes` must have [`Self::gene_count`] values in
    /// `[0, 1]`; the host's genotype library guarantees it, and this checks it
    /// again so no caller can hand a plugin garbage.
    ///
    /// A phenotype to show: attached fitness plugins do not measure it
    /// (their terms read 0); [`Self::build_measured`] is for evaluations.
    pub fn build(&self, genes: &[f32], seed: u64) -> Result<Phenotype, Fault> {
        self.build_inner(genes, seed, None)
    }

    /// [`Self::build`] for an evaluation of `duration` seconds in steps of
    /// `dt`, measured by every active attached fitness plugin.
    pub fn build_measured(
        &self,
        genes: &[f32],
        seed: u64,
        duration: f32,
        dt: f32,
    ) -> Result<Phenotype, Fault> {
        self.build_inner(genes, seed, Some((duration, dt)))
    }

    fn build_inner(
        &self,
        genes: &[f32],
        seed: u64,
        measured: Option<(f32, f32)>,
    ) -> Result<Phenotype, Fault> {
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
        let inner = match &self.backend {
            Backend::Module(module) => Inner::Local(plugin_result(
                "build",
                (module.build())(RSlice::from_slice(genes), seed),
            )?),
            Backend::Apart { stage, .. } => {
                if measured.is_some() && self.attached.iter().any(|a| a.active) {
                    return Err(Fault::Process {
                        what: "a measured evaluation of a species in its own process runs in \
                               its sandbox"
                            .into(),
                    });
                }
                let handle = stage.build(genes, seed, None);
                Inner::Apart(Remote {
                    stage: stage.clone(),
                    handle,
                })
            }
        };
        let mut phenotype = Phenotype {
            inner,
            own_terms: self.own_terms,
            fitness_count: self.fitness_count(),
            descriptor_count: if self.has(Capabilities::DESCRIPTORS) {
                self.manifest.descriptors.len()
            } else {
                0
            },
            skeleton: self.has(Capabilities::SKELETON),
            evaluators: None,
        };
        if let Some((duration, dt)) = measured.filter(|_| self.attached.iter().any(|a| a.active)) {
            let joints = phenotype.skeleton()?.unwrap_or_default();
            let evaluators = Evaluators::begin(
                &self.attached,
                &self.manifest,
                self.own_terms,
                &joints,
                duration,
                dt,
            )?;
            phenotype.evaluators = Some(Box::new(Observing {
                evaluators,
                rotations: vec![Rotation::IDENTITY; joints.len()],
                picture: DrawList::new(),
            }));
        }
        Ok(phenotype)
    }
}

/// The fitness plugins measuring one phenotype, and the scratch space
/// their observations are gathered in (no allocation per step).
struct Observing {
    evaluators: Evaluators,
    rotations: Vec<Rotation>,
    picture: DrawList,
}

/// Where a phenotype lives.
enum Inner {
    /// In this process.
    Local(PhenotypeBox),
    /// In its species' stage.
    Apart(Remote),
}

/// A phenotype in a stage: its handle there. Dropping it drops the
/// phenotype in the child.
struct Remote {
    stage: Arc<Stage>,
    handle: u64,
}

impl Remote {
    fn call(&self, call: Call) -> Result<Answer, Fault> {
        self.stage.call(self.handle, call)
    }
}

impl Drop for Remote {
    fn drop(&mut self) {
        self.stage.forget(self.handle);
    }
}

fn unexpected(call: &'static str, answer: &Answer) -> Fault {
    Fault::BadOutput {
        call,
        problem: format!(
            "the plugin's process answered {}",
            crate::protocol::brief(answer)
        ),
    }
}

/// One live phenotype of a loaded species.
pub struct Phenotype {
    inner: Inner,
    own_terms: usize,
    fitness_count: usize,
    descriptor_count: usize,
    skeleton: bool,
    evaluators: Option<Box<Observing>>,
}

impl Phenotype {
    /// Advances by `dt` seconds (and shows attached fitness plugins what
    /// the phenotype exposes after the step).
    pub fn step(&mut self, dt: f32) -> Result<(), Fault> {
        match &mut self.inner {
            Inner::Local(p) => plugin_result("step", p.step(dt))?,
            Inner::Apart(r) => match r.call(Call::Step(dt))? {
                Answer::Done => {}
                other => return Err(unexpected("step", &other)),
            },
        }
        if let Some(mut observing) = self.evaluators.take() {
            let result = self.observe(&mut observing, dt);
            self.evaluators = Some(observing);
            result?;
        }
        Ok(())
    }

    fn observe(&self, o: &mut Observing, dt: f32) -> Result<(), Fault> {
        use phenotype_api::Needs;
        let needs = o.evaluators.needs;
        let head = if needs.contains(Needs::HEAD) {
            self.head()?
        } else {
            None
        };
        let mut root = Point3::default();
        if needs.contains(Needs::POSE) && !o.rotations.is_empty() {
            self.pose_into(&mut root, &mut o.rotations)?;
        }
        let picture = o.evaluators.wants_picture(dt);
        if picture {
            self.draw(&mut o.picture, &DrawLimits::default())?;
        }
        let exposed = Exposed {
            head,
            root,
            rotations: &o.rotations,
            picture: picture.then_some(&o.picture),
        };
        o.evaluators.observe(dt, &exposed)
    }

    /// Draws into `out` (cleared first) and checks the result: every point and
    /// size finite, every range inside the list. A frame over `limits` is
    /// capped; the warning comes back as `Ok(Some(..))`.
    pub fn draw(&self, out: &mut DrawList, limits: &DrawLimits) -> Result<Option<String>, Fault> {
        out.clear();
        let mut warning = None;
        match &self.inner {
            Inner::Local(p) => plugin_result("draw", p.draw(out))?,
            Inner::Apart(r) => match r.call(Call::Draw(*limits))? {
                Answer::Drawing(d) => {
                    *out = d.list;
                    warning = d.warning;
                }
                other => return Err(unexpected("draw", &other)),
            },
        }
        Ok(check_drawing(out, limits)?.or(warning))
    }

    /// Steps `steps` times by `dt` and draws into `out` (reusing its
    /// space): [`Self::step`], [`Self::draw`] and [`Self::head`] with their
    /// checks, in one message when the phenotype lives in a stage.
    pub fn advance(
        &mut self,
        steps: u32,
        dt: f32,
        limits: &DrawLimits,
        out: &mut Drawing,
    ) -> Result<(), Fault> {
        if let Inner::Apart(r) = &self.inner {
            let mut drawn = r.stage.frame(&[r.handle], steps, dt, limits);
            *out = drawn.pop().unwrap_or_else(|| {
                Err(Fault::Process {
                    what: "the plugin's process drew nothing".into(),
                })
            })?;
            return Ok(());
        }
        for _ in 0..steps {
            self.step(dt)?;
        }
        out.warning = self.draw(&mut out.list, limits)?;
        out.head = self.head()?;
        Ok(())
    }

    /// The stage this phenotype lives in and its handle there, when its
    /// species runs apart.
    pub fn stage_handle(&self) -> Option<(&Arc<Stage>, u64)> {
        match &self.inner {
            Inner::Apart(r) => Some((&r.stage, r.handle)),
            Inner::Local(_) => None,
        }
    }

    /// Writes the raw fitness terms into `out` (one per declared function,
    /// the species' own then those of attached fitness plugins) and checks
    /// that each is finite.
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
        let own = &mut out[..self.own_terms];
        match &self.inner {
            Inner::Local(p) => plugin_result("fitness", p.fitness(RSliceMut::from_mut_slice(own)))?,
            Inner::Apart(r) => match r.call(Call::Fitness(own.len()))? {
                Answer::Values(v) if v.len() == own.len() => own.copy_from_slice(&v),
                other => return Err(unexpected("fitness", &other)),
            },
        }
        if let Some(i) = own.iter().position(|v| !v.is_finite()) {
            return Err(Fault::BadOutput {
                call: "fitness",
                problem: format!("term {i} is {}", out[i]),
            });
        }
        if let Some(o) = &self.evaluators {
            let descriptor = if o
                .evaluators
                .needs
                .contains(phenotype_api::Needs::DESCRIPTORS)
            {
                self.descriptor()?
            } else {
                Vec::new()
            };
            o.evaluators.finish(out, self.own_terms, &descriptor)?;
        }
        Ok(())
    }

    /// Hands the phenotype the user's gesture.
    pub fn set_gesture(&mut self, gesture: &Gesture) -> Result<(), Fault> {
        match &mut self.inner {
            Inner::Local(p) => plugin_result("set_gesture", p.set_gesture(gesture)),
            Inner::Apart(r) => match r.call(Call::SetGesture(gesture.clone()))? {
                Answer::Done => Ok(()),
                other => Err(unexpected("set_gesture", &other)),
            },
        }
    }

    /// The tracked point, if the phenotype has one; a non-finite point is a fault.
    pub fn head(&self) -> Result<Option<Point3>, Fault> {
        let p = match &self.inner {
            Inner::Local(p) => plugin_result("head", p.head())?.into_option(),
            Inner::Apart(r) => match r.call(Call::Head)? {
                Answer::Head(h) => h,
                other => return Err(unexpected("head", &other)),
            },
        };
        check_head(p)
    }

    /// The behaviour descriptors (one per declared descriptor, none for a
    /// species without the capability), checked finite and clamped into
    /// `[0, 1]`.
    pub fn descriptor(&self) -> Result<Vec<f32>, Fault> {
        let mut out = vec![0.0; self.descriptor_count];
        if out.is_empty() {
            return Ok(out);
        }
        match &self.inner {
            Inner::Local(p) => plugin_result(
                "descriptor",
                p.descriptor(RSliceMut::from_mut_slice(&mut out)),
            )?,
            Inner::Apart(r) => match r.call(Call::Descriptor)? {
                Answer::Values(v) if v.len() == out.len() => out.copy_from_slice(&v),
                other => return Err(unexpected("descriptor", &other)),
            },
        }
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
        let joints = match &self.inner {
            Inner::Local(p) => plugin_result("skeleton", p.skeleton())?.into_vec(),
            Inner::Apart(r) => match r.call(Call::Skeleton)? {
                Answer::Skeleton(j) => j.unwrap_or_default(),
                other => return Err(unexpected("skeleton", &other)),
            },
        };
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
        self.pose_into(&mut root, &mut rotations)?;
        Ok((root, rotations))
    }

    /// [`Self::pose`] into the caller's space (`rotations` as long as the
    /// skeleton; reset to the identity first).
    fn pose_into(&self, root: &mut Point3, rotations: &mut [Rotation]) -> Result<(), Fault> {
        *root = Point3::default();
        rotations.fill(Rotation::IDENTITY);
        match &self.inner {
            Inner::Local(p) => {
                plugin_result("pose", p.pose(root, RSliceMut::from_mut_slice(rotations)))?
            }
            Inner::Apart(r) => match r.call(Call::Pose(rotations.len()))? {
                Answer::Pose(r, rs) if rs.len() == rotations.len() => {
                    *root = r;
                    rotations.copy_from_slice(&rs);
                }
                other => return Err(unexpected("pose", &other)),
            },
        }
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
        for r in rotations.iter_mut() {
            *r = Rotation::new(r.x, r.y, r.z, r.w);
        }
        Ok(())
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
        .with(Capabilities::DESCRIPTORS)
        .with(Capabilities::DATA_FOLDER);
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
