//! The safe side of fitness plugins: the traits a fitness programmer
//! implements, and the glue that turns them into the [`crate::fitness`]
//! entry points.

use abi_stable::{
    prefix_type::PrefixTypeTrait,
    sabi_trait::TD_Opaque,
    std_types::{RResult, RSliceMut, RString},
};

use crate::{
    fitness::{
        Context, Ending, EvaluatorBox, EvaluatorObject, EvaluatorObject_TO, FitnessManifest,
        FitnessModule, FitnessModuleRef, Observation,
    },
    sdk::{guard, Guarded},
};

/// A fitness plugin: its manifest, and how to start measuring a phenotype.
///
/// Implement it on a unit struct and export it with
/// [`crate::export_fitness!`]. Both functions may be called from several
/// threads at once, so they must not use mutable global state.
pub trait FitnessPlugin: 'static {
    /// What measures one phenotype.
    type Evaluator: Evaluator;

    /// Declares the plugin. Called once, when the host loads it; the host
    /// refuses the plugin if [`FitnessManifest::validate`] fails.
    fn manifest() -> FitnessManifest;

    /// Starts measuring one phenotype of the species described by
    /// `context`. Return `Err` with a sentence for the user when the plugin
    /// cannot measure it (a setting names a file that does not exist, say):
    /// the individual is then marked as faulty with that sentence.
    fn begin(context: &Context) -> Result<Self::Evaluator, String>;
}

/// The running measurement of one phenotype.
///
/// Moved between threads but used by one at a time. A panic is caught and
/// becomes a fault of the individual being measured.
pub trait Evaluator: Send + 'static {
    /// Takes in what the phenotype exposed after a step (see
    /// [`Observation`]: only what the manifest's needs asked for is filled).
    fn observe(&mut self, observation: &Observation<'_>);

    /// Writes one raw value per declared function (one slot each, in
    /// order, zeroed; `out[handle] = value` with the [`crate::Term`] from
    /// [`crate::FitnessManifest::declare`]'s slots) for what was observed
    /// so far. Report magnitudes only:
    /// the host applies reward or penalty and the weights. May be called
    /// more than once.
    fn finish(&self, ending: &Ending<'_>, out: &mut [f32]);
}

impl<E: Evaluator> EvaluatorObject for Guarded<E> {
    fn observe(&mut self, observation: &Observation<'_>) -> RResult<(), RString> {
        guard("observe", || self.0.observe(observation))
    }

    fn finish(&self, ending: &Ending<'_>, mut out: RSliceMut<'_, f32>) -> RResult<(), RString> {
        guard("finish", || self.0.finish(ending, out.as_mut_slice()))
    }
}

extern "C" fn manifest_entry<F: FitnessPlugin>() -> RResult<FitnessManifest, RString> {
    guard("manifest", F::manifest)
}

extern "C" fn begin_entry<F: FitnessPlugin>(context: &Context) -> RResult<EvaluatorBox, RString> {
    match guard("begin", || F::begin(context)) {
        RResult::ROk(Ok(e)) => {
            RResult::ROk(EvaluatorObject_TO::from_value(Guarded::new(e), TD_Opaque))
        }
        RResult::ROk(Err(msg)) => RResult::RErr(format!("begin failed: {msg}").into()),
        RResult::RErr(e) => RResult::RErr(e),
    }
}

/// The root module of fitness plugin `F`, newly allocated (and never freed).
/// [`crate::export_fitness!`] calls it once and keeps the result.
pub fn fitness_module_of<F: FitnessPlugin>() -> FitnessModuleRef {
    FitnessModule {
        manifest: manifest_entry::<F>,
        begin: begin_entry::<F>,
    }
    .leak_into_prefix()
}
