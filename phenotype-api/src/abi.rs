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
//! The ABI version is this crate's version; `abi_stable` refuses a plugin whose
//! version is incompatible with the host's, by cargo's semver rules
//! (for 0.y.z, `y` must match). Within one compatible series, changes are
//! append-only:
//!
//! - new fields go after the last prefix field of [`SpeciesModule`]; the host
//!   reads them through accessors that return `None` for older plugins;
//! - new methods go at the end of [`PhenotypeObject`] with default bodies, which
//!   the host gets when calling an older plugin;
//! - new kinds of shape, view or fitness sense are new constants of the
//!   `#[repr(transparent)]` newtypes, never enum variants; the host skips what it
//!   does not know;
//! - field names and types never change; anything else is a new series
//!   (0.2.0), which old plugins must be rebuilt for.

// `#[sabi_trait]`'s expansion trips this lint on recent compilers; it is harmless.
#![allow(non_local_definitions)]

use abi_stable::{
    declare_root_module_statics,
    library::RootModule,
    package_version_strings, sabi_trait,
    sabi_types::VersionStrings,
    std_types::{RBox, ROption, RResult, RSlice, RSliceMut, RString},
    StableAbi,
};

use crate::{draw::DrawList, draw::Point3, gesture::Gesture, manifest::Manifest};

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
    #[sabi(last_prefix_field)]
    fn set_gesture(&mut self, gesture: &Gesture) -> RResult<(), RString>;
}

/// An owned, type-erased phenotype as the host holds it.
pub type PhenotypeBox = PhenotypeObject_TO<'static, RBox<()>>;

/// The root module every species plugin exports: its table of entry points.
#[repr(C)]
#[derive(StableAbi)]
#[sabi(kind(Prefix(prefix_ref = SpeciesModuleRef)))]
#[sabi(missing_field(panic))]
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
}

impl RootModule for SpeciesModuleRef {
    declare_root_module_statics! {SpeciesModuleRef}
    const BASE_NAME: &'static str = "cet_species";
    const NAME: &'static str = "cet species";
    const VERSION_STRINGS: VersionStrings = package_version_strings!();
}

/// The ABI version this crate (and so the host or plugin built with it) speaks.
pub fn abi_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}
