//! The safe side: the traits a phenotype programmer implements, and the glue that
//! turns them into the [`crate::abi`] entry points.

use std::panic::{catch_unwind, AssertUnwindSafe};

use abi_stable::{
    prefix_type::PrefixTypeTrait,
    sabi_trait::TD_Opaque,
    std_types::{ROption, RResult, RSlice, RSliceMut, RString},
};

use crate::{
    abi::{PhenotypeBox, PhenotypeObject, PhenotypeObject_TO, SpeciesModule, SpeciesModuleRef},
    draw::{DrawList, Point3},
    gesture::Gesture,
    manifest::Manifest,
};

/// A species: its manifest, and how to build a phenotype from genes.
///
/// Implement it on a unit struct and export it with [`crate::export_species!`].
/// Both functions may be called from several threads at once, so they must not
/// use mutable global state.
pub trait Species: 'static {
    /// The phenotype this species builds.
    type Phenotype: Phenotype;

    /// Declares the species. Called once, when the host loads the plugin; the
    /// host refuses the plugin if [`Manifest::validate`] fails.
    fn manifest() -> Manifest;

    /// Builds a phenotype from `genes` (exactly as many as the manifest
    /// declares, each in `[0, 1]`) and `seed`. Everything random about the
    /// phenotype must come from `seed` (see [`crate::Rng`]), so that the same
    /// genes and seed always behave the same. Return `Err` with a sentence for
    /// the user if these genes cannot make a phenotype.
    fn build(genes: &Genes<'_>, seed: u64) -> Result<Self::Phenotype, String>;
}

/// One live individual: it steps, draws and measures itself.
///
/// A phenotype is moved between threads but used by one at a time (`Send`, not
/// `Sync`). A panic in any method is caught and shown to the user as an error
/// on this individual; the host then stops using it.
pub trait Phenotype: Send + 'static {
    /// Advances `dt` seconds (the host's fixed step, e.g. 1/60 s).
    fn step(&mut self, dt: f32);

    /// Appends the current picture to `out` (already cleared by the host).
    fn draw(&self, out: &mut DrawList);

    /// Writes each declared fitness term's raw value, as measured so far, into
    /// `terms` (one slot per `Manifest::fitness` entry, in order, zeroed). Report
    /// the magnitude only: the host applies reward or penalty and the weights.
    fn fitness(&self, terms: &mut [f32]) {
        let _ = terms;
    }

    /// The tracked point (a figure's head) for the gesture tool, if any, in
    /// the same coordinates the phenotype draws in.
    fn head(&self) -> Option<Point3> {
        None
    }

    /// Receives the user's gesture (see [`crate::Gesture`]): right after
    /// build when one exists, and whenever the user draws a new one. Species
    /// with a `gesture` fitness term keep a copy and score against it while
    /// stepping; the default ignores it.
    fn set_gesture(&mut self, gesture: &Gesture) {
        let _ = gesture;
    }
}

/// A read-only view of a genome with helpers that scale genes to what they mean.
///
/// Every gene is an `f32` in `[0, 1]`; these helpers map that range linearly.
#[derive(Debug, Clone, Copy)]
pub struct Genes<'a>(&'a [f32]);

impl<'a> Genes<'a> {
    /// Wraps a gene slice (the host guarantees its length and range; in tests,
    /// values outside `[0, 1]` are clamped by the helpers).
    pub fn new(values: &'a [f32]) -> Self {
        Self(values)
    }

    /// The raw values.
    pub fn values(&self) -> &'a [f32] {
        self.0
    }

    /// Number of genes.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True when there are no genes (never, for a loaded species).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Gene `i` in `[0, 1]`; 0.5 if `i` is out of range.
    pub fn unit(&self, i: usize) -> f32 {
        self.0.get(i).copied().unwrap_or(0.5).clamp(0.0, 1.0)
    }

    /// Gene `i` mapped linearly onto `[lo, hi]`.
    pub fn range(&self, i: usize, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit(i)
    }

    /// Gene `i` mapped onto the integers `lo..=hi`, each equally likely for a
    /// uniform gene.
    pub fn int(&self, i: usize, lo: i32, hi: i32) -> i32 {
        let span = (hi - lo + 1).max(1) as f32;
        let k = (self.unit(i) * span).floor() as i32;
        lo + k.min(hi - lo)
    }

    /// Gene `i` as one of `n` choices, `0..n`.
    pub fn choice(&self, i: usize, n: usize) -> usize {
        self.int(i, 0, n.saturating_sub(1) as i32) as usize
    }

    /// Gene `i` as a colour byte, 0 to 255.
    pub fn byte(&self, i: usize) -> u8 {
        (self.unit(i) * 255.0).round() as u8
    }
}

/// Runs `f`, turning a panic into an error message. Every generated entry point
/// goes through here, so nothing unwinds into the host.
fn guard<T>(what: &str, f: impl FnOnce() -> T) -> RResult<T, RString> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => RResult::ROk(v),
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic with a non-text payload".to_owned());
            RResult::RErr(format!("{what} panicked: {msg}").into())
        }
    }
}

/// Adapts a safe [`Phenotype`] to the ABI trait object.
struct Guarded<P>(P);

impl<P: Phenotype> PhenotypeObject for Guarded<P> {
    fn step(&mut self, dt: f32) -> RResult<(), RString> {
        guard("step", || self.0.step(dt))
    }

    fn draw(&self, out: &mut DrawList) -> RResult<(), RString> {
        guard("draw", || self.0.draw(out))
    }

    fn fitness(&self, mut out: RSliceMut<'_, f32>) -> RResult<(), RString> {
        guard("fitness", || self.0.fitness(out.as_mut_slice()))
    }

    fn head(&self) -> RResult<ROption<Point3>, RString> {
        guard("head", || self.0.head().into())
    }

    fn set_gesture(&mut self, gesture: &Gesture) -> RResult<(), RString> {
        guard("set_gesture", || self.0.set_gesture(gesture))
    }
}

extern "C" fn manifest_entry<S: Species>() -> RResult<Manifest, RString> {
    guard("manifest", S::manifest)
}

extern "C" fn build_entry<S: Species>(
    genes: RSlice<'_, f32>,
    seed: u64,
) -> RResult<PhenotypeBox, RString> {
    let built = guard("build", || S::build(&Genes::new(genes.as_slice()), seed));
    match built {
        RResult::ROk(Ok(p)) => RResult::ROk(PhenotypeObject_TO::from_value(Guarded(p), TD_Opaque)),
        RResult::ROk(Err(msg)) => RResult::RErr(format!("build failed: {msg}").into()),
        RResult::RErr(e) => RResult::RErr(e),
    }
}

/// The root module of species `S`, newly allocated (and never freed: a module
/// table lives as long as the process). [`crate::export_species!`] calls it
/// once and keeps the result.
pub fn module_of<S: Species>() -> SpeciesModuleRef {
    SpeciesModule {
        manifest: manifest_entry::<S>,
        build: build_entry::<S>,
    }
    .leak_into_prefix()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gene_helpers_scale_and_clamp() {
        let g = Genes::new(&[0.0, 0.5, 1.0, 1.7]);
        assert_eq!(g.range(1, 10.0, 20.0), 15.0);
        assert_eq!(g.int(0, 1, 4), 1);
        assert_eq!(g.int(2, 1, 4), 4);
        assert_eq!(g.int(1, 1, 4), 3);
        assert_eq!(g.choice(2, 3), 2);
        assert_eq!(g.byte(2), 255);
        assert_eq!(g.unit(3), 1.0);
        assert_eq!(g.unit(99), 0.5);
    }

    #[test]
    fn a_panic_becomes_an_error_message() {
        let r: RResult<(), RString> = guard("step", || panic!("boom {}", 42));
        assert_eq!(r.unwrap_err().as_str(), "step panicked: boom 42");
    }
}
