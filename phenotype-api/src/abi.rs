//! The binary interface between the host and a species plugin.
//!
//! A phenotype programmer never uses this module: [`crate::export_species!`]
//! generates everything in it from the safe [`crate::Species`] and
//! [`crate::Phenotype`] traits. It is public for the host, and documented as a
//! contract in the style of CLAP's headers: for every entry point, who calls it,
//! when, on which thread, and who owns what.
//!
//! # Loading
//!
//! The host opens each plugin file with `abi_stable`, which checks the plugin's
//! ABI version and the full layout of [`SpeciesModule`] and of every type it
//! reaches before any plugin code runs. Only then does the host call the
//! plugin's root-module constructor (once per file) and read its [`Manifest`].
//! Plugins are native code: loading one runs its initialisers, so the host only
//! loads files from the folders the user configured.
//!
//! Libraries are never unloaded. To replace a plugin, the host loads a fresh
//! copy under a new file name and drops every object of the old one.
//!
//! # Threads
//!
//! - [`SpeciesModule::manifest`] and [`SpeciesModule::build`] may be called from
//!   any thread, concurrently: the automatic evolution engine builds phenotypes on
//!   every worker thread at once. They must not rely on thread-local state.
//! - A [`PhenotypeBox`] is `Send` but not `Sync`: the host calls one phenotype
//!   from one thread at a time, possibly a different thread each call.
//!
//! # Errors and panics
//!
//! Every entry point returns an `RResult` whose error is a message for the user.
//! A panic must never unwind across the boundary (it would abort the host): the
//! generated wrappers catch it and return it as an error. After a phenotype has
//! returned an error the host treats it as broken and stops calling it, except
//! to drop it.
//!
//! # Evolution of this ABI (version policy)
//!
//! The ABI version is [`ABI_VERSION`], kept apart from this crate's version
//! (which follows the SDK helpers). `abi_stable` refuses a plugin whose ABI
//! version is in another series than the host's (for 0.y.z, `y` must match)
//! and, within a series, checks the layout of every type that crosses. Within
//! one series changes are append-only, and both directions load: a newer
//! host runs an older plugin and an older host runs a newer plugin.
//!
//! - New fields go after the last prefix field of [`SpeciesModule`] (`build`).
//!   Their accessors on [`SpeciesModuleRef`] return `None` when the plugin was
//!   built before the field existed, and the host falls back to what the
//!   series did before; an older host never reads a field it does not know.
//! - New methods go at the end of [`PhenotypeObject`], after `pose`, each with
//!   a default body: a host calling an older plugin gets the default.
//! - New kinds of shape, view, gene, fitness sense or capability are new
//!   constants of the `#[repr(transparent)]` newtypes, never enum variants.
//!   A host degrades on what it does not know: an unknown fitness sense gets
//!   weight 0 and a note, an unknown view is drawn as a plane, an unknown gene
//!   kind is treated as continuous, an unknown capability flag is ignored.
//! - `Manifest` and the other structs passed by value never change; a
//!   species declares more about itself through new module fields.
//! - Field names and types never change; anything else is a new series
//!   (0.3.0), which old plugins must be rebuilt for.

// `#[sabi_trait]`'s expansion trips this lint on recent compilers; it is harmless.
#![allow(non_local_definitions)]

use abi_stable::{
    abi_stability::abi_checking::{check_layout_compatibility_with_globals, CheckingGlobals},
    declare_root_module_statics,
    library::{LibHeader, LibraryError, RootModule},
    sabi_trait,
    sabi_types::VersionStrings,
    std_types::{RBox, ROption, RResult, RSlice, RSliceMut, RString, RVec},
    StableAbi,
};

use crate::{
    draw::DrawList,
    draw::Point3,
    gesture::Gesture,
    manifest::Manifest,
    skeleton::{Joint, Rotation},
};

/// A phenotype behind the ABI: one live individual of a species.
///
/// Created by [`SpeciesModule::build`], owned by the host, dropped by the host
/// (the drop runs the plugin's destructor, in the plugin's code).
#[sabi_trait]
pub trait PhenotypeObject: Send {
    /// Advances the phenotype by `dt` seconds of simulated time.
    ///
    /// Called by the host's animation loop or evaluation worker, on any one thread
    /// at a time, with the host's fixed time step (`dt > 0`, finite).
    fn step(&mut self, dt: f32) -> RResult<(), RString>;

    /// Appends the phenotype's current picture to `out`.
    ///
    /// Called when the host renders a window (UI thread) or checks a plugin.
    /// `out` is owned by the host and already cleared; the phenotype only appends
    /// and must not keep a reference to it.
    fn draw(&self, out: &mut DrawList) -> RResult<(), RString>;

    /// Writes the raw value of each declared fitness term into `out`, one per
    /// entry of `Manifest::fitness`, in that order, as measured so far.
    ///
    /// Called at the end of an evaluation (and when the interface shows the
    /// terms). `out` is host-owned, exactly as long as the declared list, and
    /// zeroed before the call. Values must be finite; the host rejects others.
    fn fitness(&self, out: RSliceMut<'_, f32>) -> RResult<(), RString>;

    /// The tracked point (a figure's head) in the phenotype's own coordinates,
    /// if it has one; the gesture tool follows it.
    ///
    /// Called after each step when a gesture is active, on the stepping thread.
    fn head(&self) -> RResult<ROption<Point3>, RString>;

    /// Hands the phenotype the user's current gesture (borrowed for the call;
    /// copy what you keep).
    ///
    /// Called by the host right after `build`, before the first `step`, when
    /// a gesture exists, and again whenever the user draws a new one; on the
    /// thread that owns the phenotype.
    fn set_gesture(&mut self, gesture: &Gesture) -> RResult<(), RString>;

    /// Writes the behaviour descriptors, one per entry of
    /// `Manifest::descriptors`, in that order, each in `[0, 1]`, describing
    /// the phenotype's behaviour so far.
    ///
    /// Called at the end of an evaluation, on the evaluating thread, only for
    /// species that declare `Capabilities::DESCRIPTORS`. `out` is host-owned,
    /// exactly as long as the declared list, and zeroed before the call; the
    /// host rejects values that are not finite and clamps the rest into
    /// `[0, 1]`.
    fn descriptor(&self, out: RSliceMut<'_, f32>) -> RResult<(), RString>;

    /// The phenotype's joint hierarchy: joint 0 is the root, every other
    /// joint's parent comes before it.
    ///
    /// Called once per phenotype, after `build`, only for species that declare
    /// `Capabilities::SKELETON`; the host owns the returned list. It must not
    /// change while the phenotype lives.
    fn skeleton(&self) -> RResult<RVec<Joint>, RString>;

    /// Writes the current pose: the root joint's position into `root` and
    /// each joint's rotation relative to its parent (the root's relative to
    /// the world) into `rotations`, one per joint of `skeleton`.
    ///
    /// Called after `step`, on the stepping thread, when the host records
    /// animation. `root` and `rotations` are host-owned; `rotations` holds
    /// exactly as many entries as the skeleton, each the identity before the
    /// call.
    #[sabi(last_prefix_field)]
    fn pose(&self, root: &mut Point3, rotations: RSliceMut<'_, Rotation>) -> RResult<(), RString>;
}

/// An owned, type-erased phenotype as the host holds it.
pub type PhenotypeBox = PhenotypeObject_TO<'static, RBox<()>>;

/// The root module every species plugin exports: its table of entry points.
#[repr(C)]
#[derive(StableAbi)]
#[sabi(kind(Prefix(prefix_ref = SpeciesModuleRef)))]
pub struct SpeciesModule {
    /// Returns the species' manifest.
    ///
    /// Called by the host once, right after loading, on the thread that loads
    /// plugins. The returned value is owned by the host. Must be deterministic.
    pub manifest: extern "C" fn() -> RResult<Manifest, RString>,

    /// Builds a phenotype from a genome and a seed.
    ///
    /// Called by the host from any thread, concurrently. `genes` is borrowed for
    /// the call only; it holds exactly as many values as the manifest declares,
    /// each finite and in `[0, 1]`. `seed` is the only source of randomness the
    /// phenotype may use: the same genes and seed must give the same phenotype,
    /// step for step. The returned phenotype is owned by the host.
    #[sabi(last_prefix_field)]
    pub build: extern "C" fn(genes: RSlice<'_, f32>, seed: u64) -> RResult<PhenotypeBox, RString>,

    /// How many of this plugin's phenotypes panicked while being dropped,
    /// since it was loaded. A destructor cannot return an error, so the SDK
    /// catches such a panic, says so once on standard error and counts it
    /// here; `cet check-plugin` reads the count and fails the plugin.
    ///
    /// Called by the host from any thread, after it has dropped phenotypes.
    /// Appended after `build` within the 0.2 series: the host finds it
    /// missing in older plugins and treats their count as unknown.
    pub drop_panics: extern "C" fn() -> u64,
}

impl RootModule for SpeciesModuleRef {
    declare_root_module_statics! {SpeciesModuleRef}
    const BASE_NAME: &'static str = "cet_species";
    const NAME: &'static str = "cet species";
    const VERSION_STRINGS: VersionStrings = VersionStrings::new(ABI_VERSION);
}

/// The version of the types that cross the boundary: [`SpeciesModule`],
/// [`PhenotypeObject`] and everything they reach (`Manifest`, `DrawList`,
/// `Gesture`, `Joint`, ...).
///
/// It is kept apart from this crate's version on purpose, as CLAP keeps
/// `CLAP_VERSION` apart from its helpers: the crate's version follows its
/// safe SDK (traits, `Genes`, `testing`), which may change incompatibly
/// without touching a single boundary type; this constant changes only when
/// a boundary type does. abi_stable refuses a plugin whose ABI version is in
/// another series (for 0.y.z, another y) and checks the layout of every
/// boundary type within a series.
pub const ABI_VERSION: &str = "0.2.0";

/// Initialises the species root module of an opened plugin library, with
/// every check, in both directions of the series' append-only evolution.
///
/// Called by a host (once per file, on the thread that loads plugins).
/// abi_stable's own check accepts a plugin whose types are the host's or a
/// later release of them (more module fields, more phenotype methods): an
/// older host ignores what it does not know. abi_stable refuses the reverse,
/// a plugin built before the host's last appended field, although the
/// policy promises it: for that case this checks that the host's layout is a
/// valid later release of the plugin's (every field and method the plugin
/// has is the host's, in the same place with the same type; the host only
/// adds at the end) and then opens the module. The fields the plugin lacks
/// read as `None` through their accessors and the methods it lacks run their
/// default bodies, both decided at run time from the plugin's own metadata.
/// Any other difference is refused with abi_stable's error.
pub fn init_species_module(header: &LibHeader) -> Result<SpeciesModuleRef, LibraryError> {
    init_module::<SpeciesModuleRef>(header)
}

/// [`init_species_module`] for any root module of this crate (species or
/// fitness plugin): the same checks in both directions of the series.
pub fn init_module<M: RootModule>(header: &LibHeader) -> Result<M, LibraryError> {
    match header.init_root_module::<M>() {
        Err(LibraryError::AbiInstability(errors)) => {
            let ours = <M as StableAbi>::LAYOUT;
            // A fresh set of checking globals, so that the reversed check
            // leaves no trace in the ones abi_stable keeps for this process.
            let older = header.layout().is_some_and(|theirs| {
                check_layout_compatibility_with_globals(theirs, ours, &CheckingGlobals::new())
                    .is_ok()
            });
            if older {
                // SAFETY: the plugin's root module layout was just checked to
                // be a prefix of ours (its interface, ours a later
                // implementation of it); fields and methods past its end are
                // only reached through accessors that check the plugin's
                // metadata at run time.
                unsafe { header.init_root_module_with_unchecked_layout::<M>() }
            } else {
                Err(LibraryError::AbiInstability(errors))
            }
        }
        other => other,
    }
}

/// The ABI version this crate (and so the host or plugin built with it) speaks.
pub fn abi_version() -> &'static str {
    ABI_VERSION
}
