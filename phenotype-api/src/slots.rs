//! Named slots: declare a gene, a fitness term or a behaviour descriptor
//! once, and get back a typed handle that refers to it.
//!
//! A genome, a fitness report and a descriptor report are flat arrays: the
//! host only knows "slot 3". Writing `mod gene { pub const SIZE: usize = 3; }`
//! next to the manifest's gene table means writing each position twice, and
//! nothing checks that the two lists agree. Here the declaration hands back
//! the position instead, so the position is written nowhere:
//!
//! ```
//! use phenotype_api::{Declared, Descriptor, FitnessInfo, Gene, GeneInfo, Genes, Manifest, Term};
//!
//! /// Everything the species declares, by name.
//! struct Slots {
//!     size: Gene<f32>,
//!     legs: Gene<i32>,
//!     reach: Term,
//!     height: Descriptor,
//! }
//!
//! // Declared in the order the fields are written; built once per process.
//! static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
//!     size: d.gene(GeneInfo::real("size", "Size", 0.0, 2.0).unit("m")),
//!     legs: d.gene(GeneInfo::integer("legs", "Legs", 1, 4)),
//!     reach: d.term(FitnessInfo::reward("reach", "Reach", 1.0, "How far it got")),
//!     height: d.descriptor("height", "Height", "0: flat, 1: tall"),
//! });
//!
//! let manifest = Manifest::new("walker", "Walker", "1.0.0").declare(&SLOTS);
//! assert!(manifest.validate().is_ok());
//!
//! // In `build`: each gene in its declared units, typed by its kind.
//! let genes = Genes::new(&manifest.genes, &[0.5, 1.0]);
//! assert_eq!(genes.get(SLOTS.size), 1.0);
//! assert_eq!(genes.get(SLOTS.legs), 4);
//!
//! // In `fitness` and `descriptor`: the slot of that term or descriptor.
//! let mut terms = [0.0; 1];
//! terms[SLOTS.reach] = 3.5;
//! let mut out = [0.0; 1];
//! out[SLOTS.height] = 0.25;
//! assert_eq!((terms, out), ([3.5], [0.25]));
//! ```
//!
//! The handles are plain indices on this side of the boundary: nothing here
//! crosses into the host, and a species built this way has exactly the
//! manifest it would have with `.gene(..)`, `.fitness(..)` and
//! `.descriptor(..)` in the same order. The positional style (`genes.value(3)`,
//! `terms[0]`) still works; it is the older way and nothing checks it.

use std::{
    fmt,
    marker::PhantomData,
    ops::{Deref, Index, IndexMut},
    sync::OnceLock,
};

use crate::manifest::{DescriptorInfo, FitnessInfo, GeneInfo, GeneKind};

/// What a gene handle reads: `f32` for real, angle, cyclic and logarithmic
/// genes (the value in the declared units), `i32` for integer genes, `usize`
/// for choice genes (the choice's index) and `bool` for toggles.
///
/// Sealed: these four are what [`GeneInfo::value`] can mean, so a handle's
/// type says what a species gets back from [`crate::Genes::get`].
pub trait GeneValue: sealed::Sealed + Copy + 'static {
    /// The kinds a handle of this type may be declared for. A mismatch
    /// (an `i32` handle on a real gene) is refused at declaration, not read
    /// as a wrong number later.
    fn accepts(kind: GeneKind) -> bool;

    /// Reads a stored value (`[0, 1]`) through its declaration, exactly as
    /// the positional readers do (`Genes::value`, `int`, `choice`,
    /// `toggle`), so moving a species to handles changes no number.
    fn read(info: &GeneInfo, unit: f32) -> Self;

    /// The kind of handle, for the message when a declaration refuses one.
    fn describe() -> &'static str;
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for i32 {}
    impl Sealed for usize {}
    impl Sealed for bool {}
}

impl GeneValue for f32 {
    fn accepts(kind: GeneKind) -> bool {
        matches!(
            kind,
            GeneKind::CONTINUOUS | GeneKind::ANGLE | GeneKind::CYCLIC | GeneKind::LOGARITHMIC
        )
    }
    fn read(info: &GeneInfo, unit: f32) -> Self {
        info.value(unit)
    }
    fn describe() -> &'static str {
        "Gene<f32> (a real, angle, cyclic or logarithmic gene)"
    }
}

impl GeneValue for i32 {
    fn accepts(kind: GeneKind) -> bool {
        kind == GeneKind::INTEGER
    }
    fn read(info: &GeneInfo, unit: f32) -> Self {
        info.value(unit) as i32
    }
    fn describe() -> &'static str {
        "Gene<i32> (an integer gene)"
    }
}

impl GeneValue for usize {
    fn accepts(kind: GeneKind) -> bool {
        kind == GeneKind::CHOICE
    }
    fn read(info: &GeneInfo, unit: f32) -> Self {
        info.value(unit).max(0.0) as usize
    }
    fn describe() -> &'static str {
        "Gene<usize> (a choice gene)"
    }
}

impl GeneValue for bool {
    fn accepts(kind: GeneKind) -> bool {
        kind == GeneKind::TOGGLE
    }
    fn read(info: &GeneInfo, unit: f32) -> Self {
        info.value(unit) > 0.5
    }
    fn describe() -> &'static str {
        "Gene<bool> (a toggle gene)"
    }
}

/// A gene, by the position its declaration gave it: read it with
/// [`crate::Genes::get`] (`T` is what you get back, see [`GeneValue`]).
///
/// Only [`Declarations::gene`] makes one, so a handle always points at the
/// gene it was declared with, and its type matches that gene's kind.
pub struct Gene<T> {
    index: usize,
    value: PhantomData<fn() -> T>,
}

impl<T> Gene<T> {
    /// The gene's position in the genome, for code written in the
    /// positional style (`Genes::unit`, helpers that take a first index).
    pub fn index(self) -> usize {
        self.index
    }
}

// Written out rather than derived: a derive would ask `T` for the same
// traits, and a handle is a plain index whatever it reads.
impl<T> Clone for Gene<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Gene<T> {}
impl<T> PartialEq for Gene<T> {
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
    }
}
impl<T> Eq for Gene<T> {}
impl<T> fmt::Debug for Gene<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Gene({})", self.index)
    }
}

/// A fitness term (one of the manifest's fitness functions), by the slot
/// its declaration gave it: `terms[handle] = value` in
/// `Phenotype::fitness` (or `Evaluator::finish`) fills that slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Term {
    index: usize,
}

impl Term {
    /// The term's slot, for code written in the positional style.
    pub fn index(self) -> usize {
        self.index
    }
}

/// A behaviour descriptor, by the slot its declaration gave it:
/// `out[handle] = value` in `Phenotype::descriptor` fills that slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Descriptor {
    index: usize,
}

impl Descriptor {
    /// The descriptor's slot, for code written in the positional style.
    pub fn index(self) -> usize {
        self.index
    }
}

// `terms[term]` and `out[descriptor]` on the slices the host hands over.
// (A `Vec` does not look through to these: index `&v[..]` or use `index()`.)
impl Index<Term> for [f32] {
    type Output = f32;
    fn index(&self, term: Term) -> &f32 {
        &self[term.index]
    }
}
impl IndexMut<Term> for [f32] {
    fn index_mut(&mut self, term: Term) -> &mut f32 {
        &mut self[term.index]
    }
}
impl Index<Descriptor> for [f32] {
    type Output = f32;
    fn index(&self, descriptor: Descriptor) -> &f32 {
        &self[descriptor.index]
    }
}
impl IndexMut<Descriptor> for [f32] {
    fn index_mut(&mut self, descriptor: Descriptor) -> &mut f32 {
        &mut self[descriptor.index]
    }
}

/// The list a species' slots are declared into: genes, fitness terms and
/// descriptors, each in the order declared, each call returning the handle
/// of what it just appended.
///
/// [`crate::Manifest::declare`] copies the three lists into a manifest (and
/// [`crate::FitnessManifest::declare`] the terms into a fitness plugin's);
/// that is why a handle's position and its declaration cannot disagree.
/// Usually filled once, by the function given to [`Declared::new`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Declarations {
    genes: Vec<GeneInfo>,
    terms: Vec<FitnessInfo>,
    descriptors: Vec<DescriptorInfo>,
}

impl Declarations {
    /// Nothing declared yet. [`Declared`] makes one for its function; make
    /// your own only to test a declaration helper.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a gene and returns its handle. The handle's type comes from
    /// where it is stored (a `Gene<i32>` field asks for an integer gene).
    ///
    /// Panics if `info`'s kind is not one that `T` reads (say, `Gene<bool>`
    /// for a real gene): that is a mistake in the species' source, and the
    /// panic, caught by the generated entry point, names the gene when the
    /// manifest is first built (in `testing::check_species` already).
    pub fn gene<T: GeneValue>(&mut self, info: GeneInfo) -> Gene<T> {
        if !T::accepts(info.kind) {
            panic!(
                "gene `{}` is declared as a {} gene but its handle is a {}",
                info.id,
                info.kind.name().unwrap_or("unknown-kind"),
                T::describe()
            );
        }
        let index = self.genes.len();
        self.genes.push(info);
        Gene {
            index,
            value: PhantomData,
        }
    }

    /// Appends a fitness term ([`FitnessInfo::reward`] or
    /// [`FitnessInfo::penalty`]) and returns the handle of its slot.
    pub fn term(&mut self, info: FitnessInfo) -> Term {
        let index = self.terms.len();
        self.terms.push(info);
        Term { index }
    }

    /// Appends a behaviour descriptor (stable id, short label, one line on
    /// what 0 and 1 mean) and returns the handle of its slot.
    pub fn descriptor(&mut self, id: &str, label: &str, doc: &str) -> Descriptor {
        let index = self.descriptors.len();
        self.descriptors.push(DescriptorInfo {
            id: id.into(),
            label: label.into(),
            doc: doc.into(),
        });
        Descriptor { index }
    }

    /// The genes declared so far, in genome order.
    pub fn genes(&self) -> &[GeneInfo] {
        &self.genes
    }

    /// The fitness terms declared so far, in slot order.
    pub fn terms(&self) -> &[FitnessInfo] {
        &self.terms
    }

    /// The descriptors declared so far, in slot order.
    pub fn descriptors(&self) -> &[DescriptorInfo] {
        &self.descriptors
    }
}

/// A species' (or fitness plugin's) declarations and the handles they gave,
/// made once, on first use, and kept: meant for a `static`, so that
/// `manifest`, `build`, `fitness` and `descriptor` all reach the same
/// handles without passing them around.
///
/// It dereferences to the handles (`SLOTS.size`), and
/// [`crate::Manifest::declare`] takes the declarations. The function given
/// to [`Declared::new`] must always declare the same list (no randomness,
/// no global state): it runs once per process, and the tool loads a plugin
/// in several processes (one reads the manifest, others evaluate and draw),
/// each of which runs it and must get the same slots.
pub struct Declared<T> {
    declare: fn(&mut Declarations) -> T,
    made: OnceLock<(T, Declarations)>,
}

impl<T> Declared<T> {
    /// Declarations to be made by `declare` on first use. A `const fn`, so
    /// it can initialise a `static`.
    pub const fn new(declare: fn(&mut Declarations) -> T) -> Self {
        Self {
            declare,
            made: OnceLock::new(),
        }
    }

    fn made(&self) -> &(T, Declarations) {
        self.made.get_or_init(|| {
            let mut declarations = Declarations::new();
            let handles = (self.declare)(&mut declarations);
            (handles, declarations)
        })
    }

    /// The handles, as `declare` returned them.
    pub fn handles(&self) -> &T {
        &self.made().0
    }

    /// What was declared, in order.
    pub fn declarations(&self) -> &Declarations {
        &self.made().1
    }
}

impl<T> Deref for Declared<T> {
    type Target = T;
    fn deref(&self) -> &T {
        self.handles()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Capabilities, FitnessManifest, Genes, Manifest};

    struct Slots {
        size: Gene<f32>,
        bend: Gene<f32>,
        legs: Gene<i32>,
        shape: Gene<usize>,
        blink: Gene<bool>,
        rate: Gene<f32>,
        hue: Gene<f32>,
        far: Term,
        still: Term,
        height: Descriptor,
        width: Descriptor,
    }

    static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
        size: d.gene(GeneInfo::real("size", "Size", 6.0, 20.0).unit("cm")),
        bend: d.gene(GeneInfo::real("bend", "Bend", 0.0, 135.0).unit("°")),
        legs: d.gene(GeneInfo::integer("legs", "Legs", 1, 8)),
        shape: d.gene(GeneInfo::choice(
            "shape",
            "Shape",
            &["disc", "square", "star"],
        )),
        blink: d.gene(GeneInfo::toggle("blink", "Blink")),
        rate: d.gene(GeneInfo::logarithmic("rate", "Rate", 0.25, 16.0)),
        hue: d.gene(GeneInfo::cyclic("hue", "Hue", 0.0, 360.0)),
        far: d.term(FitnessInfo::reward("far", "Far", 1.0, "")),
        still: d.term(FitnessInfo::penalty("still", "Still", 0.5, "")),
        height: d.descriptor("height", "Height", "0 low, 1 high"),
        width: d.descriptor("width", "Width", "0 thin, 1 wide"),
    });

    fn manifest() -> Manifest {
        Manifest::new("s", "S", "1.0.0").declare(&SLOTS)
    }

    #[test]
    fn handles_count_in_declaration_order() {
        let s = &*SLOTS;
        let genes = [s.size, s.bend, s.rate, s.hue].map(Gene::index);
        assert_eq!(genes, [0, 1, 5, 6]);
        assert_eq!(
            (s.legs.index(), s.shape.index(), s.blink.index()),
            (2, 3, 4)
        );
        assert_eq!((s.far.index(), s.still.index()), (0, 1));
        assert_eq!((s.height.index(), s.width.index()), (0, 1));
    }

    #[test]
    fn the_manifest_holds_each_declaration_at_its_handle() {
        let m = manifest();
        assert_eq!(m.validate(), Ok(()));
        let s = &*SLOTS;
        let gene_id = |i: usize| m.genes[i].id.as_str();
        assert_eq!(gene_id(s.size.index()), "size");
        assert_eq!(gene_id(s.legs.index()), "legs");
        assert_eq!(gene_id(s.blink.index()), "blink");
        assert_eq!(gene_id(s.hue.index()), "hue");
        assert_eq!(m.fitness_index("still"), Some(s.still.index()));
        assert_eq!(m.descriptors[s.width.index()].id.as_str(), "width");
        assert!(m.capabilities.contains(Capabilities::DESCRIPTORS));
        // The same manifest the positional builder makes.
        let d = SLOTS.declarations();
        let mut old = Manifest::new("s", "S", "1.0.0")
            .genes(d.genes().iter().cloned())
            .fitness(d.terms()[0].clone())
            .fitness(d.terms()[1].clone());
        for x in d.descriptors() {
            old = old.descriptor(&x.id, &x.label, &x.doc);
        }
        assert_eq!(m, old);
    }

    #[test]
    fn each_handle_reads_its_own_gene_in_its_units() {
        let m = manifest();
        // Every gene a different stored value, so a handle reading a
        // neighbour's slot reads a different number.
        let values = [0.5, 1.0 / 3.0, 0.99, 0.4, 0.7, 0.5, 0.25];
        let genes = Genes::new(&m.genes, &values);
        let s = &*SLOTS;
        assert_eq!(genes.get(s.size), 13.0);
        assert_eq!(genes.get(s.bend), 45.0);
        assert_eq!(genes.get(s.legs), 8);
        assert_eq!(genes.get(s.shape), 1);
        assert!(genes.get(s.blink));
        assert!((genes.get(s.rate) - 2.0).abs() < 1e-5);
        assert_eq!(genes.get(s.hue), 90.0);
        assert_eq!(
            genes.get_radians(s.bend).to_bits(),
            genes.radians(s.bend.index()).to_bits()
        );
    }

    #[test]
    fn handles_read_the_same_bits_as_the_positional_readers() {
        let m = manifest();
        let s = &*SLOTS;
        for k in 0..=1000 {
            let u = k as f32 / 1000.0;
            let values = [u; 7];
            let g = Genes::new(&m.genes, &values);
            for h in [s.size, s.bend, s.rate, s.hue] {
                assert_eq!(g.get(h).to_bits(), g.value(h.index()).to_bits());
                assert_eq!(g.get_radians(h).to_bits(), g.radians(h.index()).to_bits());
            }
            assert_eq!(g.get(s.legs), g.int(s.legs.index()));
            assert_eq!(g.get(s.shape), g.choice(s.shape.index()));
            assert_eq!(g.get(s.blink), g.toggle(s.blink.index()));
        }
    }

    #[test]
    fn writing_through_a_handle_fills_its_slot_only() {
        let s = &*SLOTS;
        let mut terms = [0.0; 2];
        terms[s.still] = 2.0;
        assert_eq!(terms, [0.0, 2.0]);
        terms[s.far] = 1.0;
        assert_eq!((terms[s.far], terms[s.still]), (1.0, 2.0));
        let mut out = [0.0; 2];
        out[s.width] = 0.75;
        assert_eq!(out, [0.0, 0.75]);
    }

    #[test]
    #[should_panic(
        expected = "gene `n` is declared as a continuous gene but its handle is a Gene<i32>"
    )]
    fn a_handle_of_the_wrong_kind_is_refused() {
        let mut d = Declarations::new();
        let _: Gene<i32> = d.gene(GeneInfo::real("n", "N", 1.0, 4.0));
    }

    #[test]
    #[should_panic(expected = "already declares 1 gene")]
    fn declarations_after_positional_genes_are_refused() {
        // The handles count from 0: appended after a gene declared the old
        // way, every one would be off by one.
        let _ = Manifest::new("s", "S", "1.0.0")
            .gene(GeneInfo::toggle("a", "A"))
            .declare(&SLOTS);
    }

    #[test]
    fn a_fitness_plugin_declares_its_functions_as_terms() {
        static PLUGIN: Declared<[Term; 2]> = Declared::new(|d| {
            [
                d.term(FitnessInfo::reward("up", "Up", 0.0, "")),
                d.term(FitnessInfo::penalty("down", "Down", 0.0, "")),
            ]
        });
        let m = FitnessManifest::new("p", "P", "1.0.0").declare(&PLUGIN);
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.functions[PLUGIN[1].index()].id.as_str(), "down");
    }

    #[test]
    #[should_panic(expected = "the slots declare genes or descriptors")]
    fn a_fitness_plugin_cannot_declare_genes() {
        let _ = FitnessManifest::new("p", "P", "1.0.0").declare(&SLOTS);
    }
}
