//! Fitness plugins: fitness functions compiled apart from any species.
//!
//! A species' own fitness functions are compiled into it. A *fitness plugin*
//! is a second kind of plugin that declares more of them, for every species
//! that exposes what they need: an art team swaps in "stay in frame" or
//! "look symmetric" without asking for a new build of the species.
//!
//! A phenotype programmer implements [`crate::FitnessPlugin`] and
//! [`crate::Evaluator`] and exports them with [`crate::export_fitness!`];
//! this module holds the types that cross the boundary, documented as a
//! contract in the style of CLAP's headers.
//!
//! # How an evaluation goes
//!
//! 1. The host loads the library (the same checks, version policy, isolation
//!    and drop-in as a species) and reads its [`FitnessManifest`] once.
//! 2. For every loaded species that has what [`FitnessManifest::needs`]
//!    names, the plugin's functions are listed beside the species' own, each
//!    with its weight; `cet evolve --weight ID=W` accepts their ids.
//! 3. Whenever the host builds a phenotype of such a species (to evaluate or
//!    to show it), it calls [`FitnessModule::begin`] with a [`Context`] and
//!    gets an evaluator for that phenotype alone.
//! 4. After every step of the phenotype the host calls
//!    [`EvaluatorObject::observe`] with what the phenotype exposed then
//!    (an [`Observation`]).
//! 5. When it wants the terms (the evaluation's end, or the interface
//!    showing them so far) it calls [`EvaluatorObject::finish`], which
//!    writes one raw value per declared function. The host applies the
//!    sense (reward or penalty) and the user's weight, as for a species'
//!    own terms.
//!
//! # Threads
//!
//! `manifest` and `begin` may be called from any thread, concurrently (the
//! engine evaluates on every core). An evaluator is `Send`, not `Sync`: one
//! thread at a time calls it, the thread that steps its phenotype.
//!
//! # Errors and panics
//!
//! As for species: every entry point returns an `RResult` whose error is a
//! sentence for the user, and the generated wrappers turn a panic into that
//! error. A fault of a fitness plugin is a fault of the individual being
//! evaluated, named after the plugin; the host never trusts a value (a
//! non-finite term is refused).

// `#[sabi_trait]`'s expansion trips this lint on recent compilers; it is harmless.
#![allow(non_local_definitions)]

use abi_stable::{
    declare_root_module_statics,
    library::RootModule,
    sabi_trait,
    sabi_types::VersionStrings,
    std_types::{RBox, ROption, RResult, RSlice, RSliceMut, RString, RVec},
    StableAbi,
};

use crate::{
    abi::ABI_VERSION,
    draw::{DrawList, Point3},
    manifest::{check_id, DescriptorInfo, FitnessInfo, View},
    skeleton::{Joint, Rotation},
};

/// The most functions one fitness plugin may declare.
pub const MAX_FUNCTIONS: usize = 16;

/// What a fitness plugin needs from a phenotype: a set of flags. Its
/// functions apply to a species only when the species has all of them.
///
/// A `#[repr(transparent)]` newtype so that later versions can add flags; a
/// host that meets a flag it does not know applies the plugin to no species
/// (it cannot tell which have it) and says so.
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Needs(pub u32);

impl Needs {
    /// Nothing beyond what every species has.
    pub const NONE: Self = Self(0);
    /// The tracked point (a figure's head) after every step: species with
    /// [`crate::Capabilities::HEAD`].
    pub const HEAD: Self = Self(1);
    /// The skeleton ([`Context::skeleton`]) and the pose after every step:
    /// species with [`crate::Capabilities::SKELETON`].
    pub const POSE: Self = Self(2);
    /// The behaviour descriptor at the end ([`Ending::descriptor`]): species
    /// with [`crate::Capabilities::DESCRIPTORS`].
    pub const DESCRIPTORS: Self = Self(4);
    /// The picture (the phenotype's draw list), sampled [`PICTURE_RATE`]
    /// times per simulated second: every species draws.
    pub const PICTURE: Self = Self(8);
    /// The species' own raw fitness terms at the end ([`Ending::terms`]).
    pub const TERMS: Self = Self(16);
    /// Only species shown as a flat picture (`ViewKind::PLANE`).
    pub const PLANE: Self = Self(32);

    /// Every flag this version knows.
    pub const KNOWN: Self = Self(63);

    /// Whether every flag of `other` is set.
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// These flags and `other`'s.
    pub fn with(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}

/// How many times per simulated second an evaluator that needs
/// [`Needs::PICTURE`] sees the picture (drawing every step would cost more
/// than the step itself).
pub const PICTURE_RATE: f32 = 10.0;

/// A setting a fitness plugin reads, such as the file a reference motion
/// comes from. The user sets it (`cet evolve --fitness-setting
/// PLUGIN.ID=VALUE`); the plugin gets it in [`Context::settings`].
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SettingInfo {
    /// Stable id (`[a-z0-9_-]+`), unique within the plugin.
    pub id: RString,
    /// Short label.
    pub label: RString,
    /// The value when the user sets none (may be empty).
    pub default: RString,
    /// One line saying what the value means.
    pub doc: RString,
}

/// Everything a fitness plugin declares.
///
/// ```
/// use phenotype_api::{FitnessInfo, FitnessManifest, Needs};
///
/// let manifest = FitnessManifest::new("stay-low", "Stay low", "1.0.0")
///     .explanation("Rewards figures that keep their head near the ground.")
///     .needs(Needs::HEAD)
///     .function(FitnessInfo::reward("low-head", "Low head", 0.0, "Mean closeness of the head to the ground"));
/// assert!(manifest.validate().is_ok());
/// ```
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitnessManifest {
    /// Stable plugin id (`[a-z0-9_-]+`), unique among loaded fitness plugins.
    pub id: RString,
    /// Display name.
    pub name: RString,
    /// The plugin's own version (semver text).
    pub version: RString,
    /// A paragraph for the user: what the functions measure and when to use them.
    pub explanation: RString,
    /// What the functions need from a phenotype.
    pub needs: Needs,
    /// The functions, 1 to [`MAX_FUNCTIONS`]: each one raw value per
    /// evaluation. Their ids must be unique across every loaded plugin; a
    /// species that has a term of the same id keeps its own.
    pub functions: RVec<FitnessInfo>,
    /// The settings the plugin reads.
    pub settings: RVec<SettingInfo>,
}

impl FitnessManifest {
    /// A manifest with no functions yet and no needs.
    pub fn new(id: &str, name: &str, version: &str) -> Self {
        Self {
            id: id.into(),
            name: name.into(),
            version: version.into(),
            explanation: RString::new(),
            needs: Needs::NONE,
            functions: RVec::new(),
            settings: RVec::new(),
        }
    }

    /// Sets the explanation: the paragraph users read before weighting
    /// the functions.
    pub fn explanation(mut self, text: &str) -> Self {
        self.explanation = text.into();
        self
    }

    /// Adds needs: the functions apply only to species that have all of
    /// them.
    pub fn needs(mut self, needs: Needs) -> Self {
        self.needs = self.needs.with(needs);
        self
    }

    /// Declares one more function.
    pub fn function(mut self, info: FitnessInfo) -> Self {
        self.functions.push(info);
        self
    }

    /// Declares every term `slots` declared as this plugin's functions, in
    /// order, so that `out[handle]` in [`crate::Evaluator::finish`] fills the
    /// slot of the function the handle was declared with (see
    /// [`crate::Declared`]).
    ///
    /// Panics if the plugin already declares functions (the handles count
    /// from the first slot), or if `slots` declared genes or descriptors,
    /// which a fitness plugin has none of.
    pub fn declare<T>(mut self, slots: &crate::Declared<T>) -> Self {
        let d = slots.declarations();
        if !d.genes().is_empty() || !d.descriptors().is_empty() {
            panic!(
                "FitnessManifest::declare: the slots declare genes or descriptors, which only a \
                 species has"
            );
        }
        if !self.functions.is_empty() {
            panic!(
                "FitnessManifest::declare: the plugin already declares {} functions; declare \
                 them all through the slots, so that their handles count from the first slot",
                self.functions.len()
            );
        }
        self.functions.extend(d.terms().iter().cloned());
        self
    }

    /// Declares a setting with its default value.
    pub fn setting(mut self, id: &str, label: &str, default: &str, doc: &str) -> Self {
        self.settings.push(SettingInfo {
            id: id.into(),
            label: label.into(),
            default: default.into(),
            doc: doc.into(),
        });
        self
    }

    /// Checks the rules a host enforces when loading the plugin.
    pub fn validate(&self) -> Result<(), String> {
        check_id("fitness plugin id", &self.id)?;
        if self.name.trim().is_empty() {
            return Err("the fitness plugin's name is empty".into());
        }
        if self.version.trim().is_empty() {
            return Err("the fitness plugin's version is empty".into());
        }
        let n = self.functions.len();
        if n == 0 || n > MAX_FUNCTIONS {
            return Err(format!(
                "a fitness plugin declares 1 to {MAX_FUNCTIONS} functions, this one declares {n}"
            ));
        }
        for (i, f) in self.functions.iter().enumerate() {
            check_id(&format!("function {i} id"), &f.id)?;
            if f.label.trim().is_empty() {
                return Err(format!("function `{}` has an empty label", f.id));
            }
            if self.functions[..i].iter().any(|o| o.id == f.id) {
                return Err(format!("function id `{}` is declared twice", f.id));
            }
            if !f.default_weight.is_finite() || f.default_weight < 0.0 {
                return Err(format!(
                    "function `{}` has default weight {}, expected a finite value >= 0",
                    f.id, f.default_weight
                ));
            }
        }
        for (i, s) in self.settings.iter().enumerate() {
            check_id(&format!("setting {i} id"), &s.id)?;
            if self.settings[..i].iter().any(|o| o.id == s.id) {
                return Err(format!("setting id `{}` is declared twice", s.id));
            }
        }
        Ok(())
    }
}

/// One setting's value, as the host hands it to [`FitnessModule::begin`].
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Setting {
    /// The setting's id, as declared.
    pub id: RString,
    /// Its value: the user's, or the declared default.
    pub value: RString,
}

/// What an evaluator is told when it begins: the species and the evaluation.
///
/// Host-owned, borrowed for the [`FitnessModule::begin`] call: copy what you
/// keep.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Context {
    /// The species id.
    pub species: RString,
    /// How the species is shown: the picture space of a plane, or the
    /// ground region a 3D camera starts framing.
    pub view: View,
    /// The evaluation's length in seconds (the biological clock), or 0 when
    /// the phenotype runs open-ended (shown in a window).
    pub duration: f32,
    /// The fixed step between two observations, seconds.
    pub dt: f32,
    /// The species' joint hierarchy (empty unless [`Needs::POSE`]).
    pub skeleton: RVec<Joint>,
    /// The species' own fitness functions, in the order of [`Ending::terms`].
    pub terms: RVec<FitnessInfo>,
    /// The species' behaviour descriptors, in the order of
    /// [`Ending::descriptor`].
    pub descriptors: RVec<DescriptorInfo>,
    /// Every declared setting with its value, in declaration order.
    pub settings: RVec<Setting>,
}

impl Context {
    /// A context for a species shown with `view`, evaluated for 10 s in
    /// steps of 1/60 s, with no skeleton, terms, descriptors or settings:
    /// what a plugin's own tests begin with.
    pub fn for_view(view: View) -> Self {
        Self {
            species: "test".into(),
            view,
            duration: 10.0,
            dt: 1.0 / 60.0,
            skeleton: RVec::new(),
            terms: RVec::new(),
            descriptors: RVec::new(),
            settings: RVec::new(),
        }
    }

    /// This context with setting `id` set to `value`.
    pub fn with_setting(mut self, id: &str, value: &str) -> Self {
        self.settings.retain(|s| s.id.as_str() != id);
        self.settings.push(Setting {
            id: id.into(),
            value: value.into(),
        });
        self
    }

    /// The value of setting `id` (declared settings always have one).
    pub fn setting(&self, id: &str) -> Option<&str> {
        self.settings
            .iter()
            .find(|s| s.id.as_str() == id)
            .map(|s| s.value.as_str())
    }
}

/// What a phenotype exposed after one step. Borrowed for the call.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// Simulated seconds since the phenotype was built.
    pub time: f32,
    /// The tracked point, for [`Needs::HEAD`] (and when the species tracks one).
    pub head: ROption<Point3>,
    /// The root joint's position, for [`Needs::POSE`] (else the origin).
    pub root: Point3,
    /// Each joint's rotation relative to its parent, for [`Needs::POSE`]
    /// (else empty); see `PhenotypeObject::pose`.
    pub rotations: RSlice<'a, Rotation>,
    /// The picture, for [`Needs::PICTURE`], on the steps it is sampled
    /// ([`PICTURE_RATE`] per second, the first step included); else none.
    pub picture: ROption<&'a DrawList>,
}

impl<'a> Observation<'a> {
    /// An observation at `time` exposing nothing yet (for a plugin's own
    /// tests; the host fills what the manifest needs).
    pub fn at(time: f32) -> Self {
        Self {
            time,
            head: ROption::RNone,
            root: Point3::default(),
            rotations: RSlice::from_slice(&[]),
            picture: ROption::RNone,
        }
    }

    /// This observation with the tracked point.
    pub fn with_head(mut self, head: Point3) -> Self {
        self.head = ROption::RSome(head);
        self
    }

    /// This observation with a pose.
    pub fn with_pose(mut self, root: Point3, rotations: &'a [Rotation]) -> Self {
        self.root = root;
        self.rotations = RSlice::from_slice(rotations);
        self
    }

    /// This observation with a picture.
    pub fn with_picture(mut self, picture: &'a DrawList) -> Self {
        self.picture = ROption::RSome(picture);
        self
    }

    /// The tracked point, if exposed.
    pub fn head(&self) -> Option<Point3> {
        self.head.into_option()
    }

    /// The picture, on the steps it is sampled.
    pub fn picture(&self) -> Option<&'a DrawList> {
        self.picture.into_option()
    }
}

/// What the host knows at the end of an evaluation. Borrowed for the call.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy)]
pub struct Ending<'a> {
    /// Simulated seconds evaluated.
    pub time: f32,
    /// The species' own raw fitness terms, for [`Needs::TERMS`] (else empty).
    pub terms: RSlice<'a, f32>,
    /// The behaviour descriptor, for [`Needs::DESCRIPTORS`] (else empty).
    pub descriptor: RSlice<'a, f32>,
}

impl<'a> Ending<'a> {
    /// An ending after `time` seconds with these terms and descriptor.
    pub fn new(time: f32, terms: &'a [f32], descriptor: &'a [f32]) -> Self {
        Self {
            time,
            terms: RSlice::from_slice(terms),
            descriptor: RSlice::from_slice(descriptor),
        }
    }

    /// An ending with nothing (for a plugin's own tests).
    pub fn empty() -> Self {
        Self::new(0.0, &[], &[])
    }
}

/// One evaluator behind the ABI: the running measurement of one phenotype.
///
/// Created by [`FitnessModule::begin`], owned and dropped by the host.
#[sabi_trait]
pub trait EvaluatorObject: Send {
    /// Takes in what the phenotype exposed after a step.
    ///
    /// Called by the host after every step of the phenotype, in order, on
    /// the thread that steps it.
    fn observe(&mut self, observation: &Observation<'_>) -> RResult<(), RString>;

    /// Writes one raw value per declared function into `out`, for what was
    /// observed so far.
    ///
    /// Called at the end of an evaluation, and whenever the interface shows
    /// the terms; may be called more than once. `out` is host-owned, as long
    /// as the declared list, zeroed. Values must be finite.
    #[sabi(last_prefix_field)]
    fn finish(&self, ending: &Ending<'_>, out: RSliceMut<'_, f32>) -> RResult<(), RString>;
}

/// An owned, type-erased evaluator as the host holds it.
pub type EvaluatorBox = EvaluatorObject_TO<'static, RBox<()>>;

/// The root module every fitness plugin exports.
#[repr(C)]
#[derive(StableAbi)]
#[sabi(kind(Prefix(prefix_ref = FitnessModuleRef)))]
pub struct FitnessModule {
    /// Returns the plugin's manifest.
    ///
    /// Called by the host once, right after loading. The returned value is
    /// owned by the host. Must be deterministic.
    pub manifest: extern "C" fn() -> RResult<FitnessManifest, RString>,

    /// Starts measuring one phenotype.
    ///
    /// Called from any thread, concurrently, each time the host builds a
    /// phenotype of a species the plugin applies to. `context` is borrowed
    /// for the call. The evaluator is owned by the host.
    #[sabi(last_prefix_field)]
    pub begin: extern "C" fn(context: &Context) -> RResult<EvaluatorBox, RString>,
}

impl RootModule for FitnessModuleRef {
    declare_root_module_statics! {FitnessModuleRef}
    const BASE_NAME: &'static str = "cet_fitness";
    const NAME: &'static str = "cet fitness";
    const VERSION_STRINGS: VersionStrings = VersionStrings::new(ABI_VERSION);
}

/// Initialises the root module of an opened fitness plugin library, with
/// every check, in both directions of the series (see
/// [`crate::abi::init_species_module`]).
///
/// Called by a host, once per file, on the thread that loads plugins.
pub fn init_fitness_module(
    header: &abi_stable::library::LibHeader,
) -> Result<FitnessModuleRef, abi_stable::library::LibraryError> {
    crate::abi::init_module::<FitnessModuleRef>(header)
}
