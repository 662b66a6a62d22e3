//! # phenotype-api: write a species for the Character Evolution Tool
//!
//! The Character Evolution Tool (`cet`) evolves populations of animated
//! "behavior objects" with a genetic algorithm. The host owns the population,
//! the GA and the interface; each *species* is a plugin: a shared library built
//! against this crate, loaded at run time from a plugins folder.
//!
//! A species is two small traits and one macro:
//!
//! ```
//! use phenotype_api::{
//!     export_species, Bounds, Declared, DrawList, FitnessInfo, Gene, GeneInfo, Genes, Manifest,
//!     Phenotype, Rgba, Species, Term, View,
//! };
//!
//! pub struct Pulse;
//!
//! /// The genes and fitness terms, each declared once: the declaration
//! /// returns the handle `build` and `fitness` use.
//! pub struct Slots {
//!     radius: Gene<f32>,
//!     rate: Gene<f32>,
//!     growth: Term,
//! }
//!
//! pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
//!     radius: d.gene(GeneInfo::real("radius", "Radius", 0.1, 0.9).doc("Size of the disc")),
//!     rate: d.gene(GeneInfo::real("rate", "Rate", 0.2, 2.0).unit("Hz").doc("Breaths per second")),
//!     growth: d.term(FitnessInfo::reward("growth", "Growth", 1.0, "Mean radius over time")),
//! });
//!
//! pub struct PulsePhenotype {
//!     radius: f32,
//!     rate: f32,
//!     time: f32,
//!     grown: f32,
//! }
//!
//! impl Species for Pulse {
//!     type Phenotype = PulsePhenotype;
//!
//!     fn manifest() -> Manifest {
//!         Manifest::new("pulse", "Pulse", "1.0.0")
//!             .explanation("A disc that breathes. Genes set its size and its rate.")
//!             .declare(&SLOTS)
//!             .duration(3.0)
//!             .view(View::plane(Bounds::new(-1.0, -1.0, 1.0, 1.0)))
//!     }
//!
//!     fn build(genes: &Genes<'_>, _seed: u64) -> Result<PulsePhenotype, String> {
//!         Ok(PulsePhenotype {
//!             radius: genes.get(SLOTS.radius),
//!             rate: genes.get(SLOTS.rate),
//!             time: 0.0,
//!             grown: 0.0,
//!         })
//!     }
//! }
//!
//! impl Phenotype for PulsePhenotype {
//!     fn step(&mut self, dt: f32) {
//!         self.time += dt;
//!         self.grown += self.current() * dt;
//!     }
//!     fn draw(&self, out: &mut DrawList) {
//!         out.disc([0.0, 0.0], self.current(), Rgba::rgb(200, 80, 40));
//!     }
//!     fn fitness(&self, terms: &mut [f32]) {
//!         terms[SLOTS.growth] = self.grown / self.time.max(1e-6);
//!     }
//! }
//!
//! impl PulsePhenotype {
//!     fn current(&self) -> f32 {
//!         let phase = (self.time * self.rate * std::f32::consts::TAU).sin();
//!         self.radius * (0.75 + 0.25 * phase)
//!     }
//! }
//!
//! export_species!(Pulse);
//! ```
//!
//! with a `Cargo.toml` whose `[lib]` has `crate-type = ["cdylib", "rlib"]`.
//! The fastest start is the cargo-generate template (`cargo generate --path
//! templates/species --name my-species`), and the tutorial is `PHENOTYPES.md`
//! at the root of the cet repository.
//! Build it, put the library on the plugin path (`cet --plugins DIR`, or the
//! `CET_PLUGIN_PATH` variable) and check it with `cet check-plugin PATH`.
//!
//! ## Genes
//!
//! A genome is 1 to [`MAX_GENES`] genes, each stored as an `f32` in `[0, 1]`
//! and declared in the manifest with a [`GeneInfo`]: a stable id, a label, a
//! kind ([`GeneKind`]: continuous, logarithmic, integer, choice, angle, other
//! cyclic quantity, toggle), a range in real units, a unit and a one-line doc. That
//! declaration is the gene table: the phenotype reads each gene in its real
//! units through [`Genes`], and the host's sliders show the same values, so
//! no range is written twice. The GA mutates by kind: angles and cyclic
//! genes wrap around, bounded genes reflect at their ends, toggles flip.
//!
//! Declare genes, fitness terms and descriptors through a [`Declared`]
//! static (see [`Declarations`]): each declaration returns a handle
//! ([`Gene`], [`Term`], [`Descriptor`]), [`Manifest::declare`] lists them in
//! that order, `genes.get(handle)` reads a gene in its units and
//! `terms[handle]` / `out[handle]` fill a slot, so no position is written by
//! hand. The older positional style (`.gene(..)` in the manifest, then
//! `genes.value(i)`, `terms[0]`) still compiles and loads the same.
//!
//! ## Drawing
//!
//! [`Phenotype::draw`] appends plain primitives to a host-owned [`DrawList`]:
//! plane lines, polylines, polygons, rectangles, circles and text in the view's
//! coordinates, and world-space (`*3`) lines, polylines, polygons and discs that
//! the host projects with its camera for [`ViewKind::SPACE`] species.
//! [`ViewKind::TEXT`] species draw text and the host lays it out.
//!
//! ## Fitness
//!
//! Declare each automatic fitness function with [`FitnessInfo::reward`] or
//! [`FitnessInfo::penalty`] (through [`Declarations::term`], which gives
//! its slot's [`Term`]) and report its *raw magnitude* in
//! [`Phenotype::fitness`]; the host applies the sign and the user's weights.
//!
//! ## Gestures
//!
//! Species with a tracked point report it from [`Phenotype::head`]; the host's
//! gesture tool draws it and hands each phenotype the user's stroke through
//! [`Phenotype::set_gesture`] (a [`Gesture`]: timed points on a view plane).
//!
//! ## Capabilities: heads, skeletons, descriptors
//!
//! A species declares what its phenotypes can do beyond stepping, drawing and
//! scoring with [`Manifest::capability`] ([`Capabilities`]): a tracked
//! [`Capabilities::HEAD`] (the gesture tool), a [`Capabilities::SKELETON`]
//! ([`Phenotype::skeleton`] and [`Phenotype::pose`], for animation export) and
//! behaviour descriptors ([`Manifest::descriptor`] and
//! [`Phenotype::descriptor`], for quality-diversity search).
//!
//! ## Fitness plugins
//!
//! Fitness functions can also live in a plugin of their own, apart from any
//! species, for every species that exposes what they need: implement
//! [`FitnessPlugin`] (its [`FitnessManifest`] declares the functions and
//! what they [`Needs`]) and [`Evaluator`] (one per phenotype: it observes
//! each step and reports one raw value per function), and export it with
//! [`export_fitness!`]. The contract is in [`fitness`].
//!
//! ```
//! use phenotype_api::{Context, Ending, Evaluator, FitnessInfo, FitnessManifest, FitnessPlugin, Needs, Observation};
//!
//! /// Rewards a head that stays high.
//! pub struct HighHead;
//!
//! pub struct Measure { sum: f32, steps: u32 }
//!
//! impl FitnessPlugin for HighHead {
//!     type Evaluator = Measure;
//!     fn manifest() -> FitnessManifest {
//!         FitnessManifest::new("high-head", "High head", "1.0.0")
//!             .needs(Needs::HEAD)
//!             .function(FitnessInfo::reward("head-height", "Head height", 0.0, "Mean height of the head"))
//!     }
//!     fn begin(_: &Context) -> Result<Measure, String> {
//!         Ok(Measure { sum: 0.0, steps: 0 })
//!     }
//! }
//!
//! impl Evaluator for Measure {
//!     fn observe(&mut self, o: &Observation<'_>) {
//!         if let Some(head) = o.head() {
//!             self.sum += head.y;
//!             self.steps += 1;
//!         }
//!     }
//!     fn finish(&self, _: &Ending<'_>, out: &mut [f32]) {
//!         out[0] = self.sum / self.steps.max(1) as f32;
//!     }
//! }
//!
//! phenotype_api::export_fitness!(HighHead);
//! ```
//!
//! ## Determinism
//!
//! The same genes and seed must give the same phenotype, step for step, on any
//! thread and any machine: use [`Rng`] seeded from `build`'s seed, no global
//! state, no clocks. `cet check-plugin` runs every genome it checks twice and
//! reports the first frame that differs. For results that match across
//! machines, compute transcendental functions with a portable implementation
//! such as the `libm` crate rather than the platform's `sin`/`cos`.
//!
//! ## Trust
//!
//! A plugin is native code that runs inside the host: loading one runs its
//! initialisers. The host loads only from the folders the user configured.
//! Panics are caught by the generated wrappers and shown as errors; the host
//! also checks every value that comes back (finite fitness, in-range draw
//! data). Build plugins with `panic = "unwind"` (the default): with
//! `panic = "abort"` a panic cannot be caught and ends the whole tool.
//!
//! ## Stability
//!
//! The ABI is described, entry point by entry point, in [`abi`]: which calls
//! the host makes, when, on which thread, and who owns what, and how the ABI
//! may evolve. The ABI has its own version, [`abi::ABI_VERSION`] (0.2.0),
//! apart from this crate's: a plugin built for any `0.2.x` ABI loads in any
//! host of the `0.2` series, in both directions; a host refuses a `0.1`
//! plugin with a message naming both versions.

#![deny(missing_docs)]

pub mod abi;
mod data;
mod draw;
pub mod fitness;
mod gesture;
mod manifest;
mod rng;
mod sdk;
mod sdk_fitness;
mod skeleton;
mod slots;
pub mod testing;

pub use data::{data_folder, DATA_FOLDER_VAR};
pub use draw::{DrawCommand, DrawList, Plane, Point3, Rgba, Shape, Space};
pub use fitness::{
    Context, Ending, FitnessManifest, Needs, Observation, Setting, SettingInfo, PICTURE_RATE,
};
pub use gesture::{Gesture, GestureAlgorithm, GesturePoint};
pub use manifest::{
    Bounds, Capabilities, DescriptorInfo, FitnessInfo, FitnessSense, GeneInfo, GeneKind, Manifest,
    View, ViewKind, MAX_DEFAULT_DURATION, MAX_DESCRIPTORS, MAX_GENES,
};
pub use rng::Rng;
pub use sdk::{module_of, Genes, Phenotype, Species};
pub use sdk_fitness::{fitness_module_of, Evaluator, FitnessPlugin};
pub use skeleton::{validate_skeleton, Joint, Rotation, NO_PARENT};
pub use slots::{Declarations, Declared, Descriptor, Gene, GeneValue, Term};

/// Items the export macro's expansion needs; not part of the public API.
#[doc(hidden)]
pub mod __private {
    pub use abi_stable::library::{
        __call_root_module_loader, CheckTypeLayout, IntoRootModuleResult, LibHeader,
        RootModuleResult,
    };
}

/// Exports a [`Species`] as this library's root module.
///
/// Write it once, at the crate root, naming the type that implements
/// [`Species`]. It generates:
///
/// - `pub fn species_module()`, the species' root module, to link it
///   statically (benchmarks, tests of a whole evolution run);
/// - the exported symbol through which the host loads the library, with the
///   layout information `abi_stable` checks before any of your code runs.
///
/// Every entry point is wrapped so that a panic in your code becomes an error
/// message for the user instead of aborting the tool.
#[macro_export]
macro_rules! export_species {
    ($species:ty) => {
        $crate::__export_root_module!(
            /// The root module of this crate's species, for static linking.
            species_module,
            $crate::abi::SpeciesModuleRef,
            $crate::module_of::<$species>
        );
    };
}

/// Exports a fitness plugin: generates the root module from a type
/// implementing [`FitnessPlugin`], under the symbol the host looks for.
/// Use it once, in the plugin crate's `lib.rs` (a `cdylib`):
///
/// ```ignore
/// phenotype_api::export_fitness!(MyFitness);
/// ```
///
/// It also defines `pub fn fitness_module()`, the root module for linking
/// the plugin statically (tests, benchmarks).
#[macro_export]
macro_rules! export_fitness {
    ($plugin:ty) => {
        $crate::__export_root_module!(
            /// The root module of this crate's fitness plugin, for static linking.
            fitness_module,
            $crate::fitness::FitnessModuleRef,
            $crate::fitness_module_of::<$plugin>
        );
    };
}

/// What both export macros generate: `pub fn $getter()`, the root module of
/// type `$module` built once by `$make`, and the exported symbol through
/// which the host loads it.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_root_module {
    ($(#[$doc:meta])* $getter:ident, $module:ty, $make:expr) => {
        $(#[$doc])*
        pub fn $getter() -> $module {
            // Built once: the module table lives for the whole process.
            static MODULE: ::std::sync::OnceLock<$module> = ::std::sync::OnceLock::new();
            *MODULE.get_or_init($make)
        }

        // The symbol name is the one `abi_stable` looks up
        // (`abi_stable::library::ROOT_MODULE_LOADER_NAME`); a test in
        // phenotype-api keeps the two equal.
        #[doc(hidden)]
        #[allow(non_upper_case_globals)]
        #[unsafe(no_mangle)]
        pub static _1as_0lib_1header_0root_bmodule_bloader: $crate::__private::LibHeader = {
            extern "C" fn load_root_module() -> $crate::__private::RootModuleResult {
                $crate::__private::__call_root_module_loader($getter)
            }
            // SAFETY: the constructor returns the root module of type
            // `$module`, the type given here.
            unsafe {
                $crate::__private::LibHeader::from_constructor::<$module>(
                    load_root_module,
                    $crate::__private::CheckTypeLayout::Yes,
                )
            }
        };
    };
}

#[cfg(test)]
mod tests {
    #[test]
    fn export_symbol_matches_abi_stable() {
        assert_eq!(
            abi_stable::library::ROOT_MODULE_LOADER_NAME,
            "_1as_0lib_1header_0root_bmodule_bloader"
        );
    }
}
