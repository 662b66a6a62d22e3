//! The safe side: the traits a phenotype programmer implements, and the glue that
//! turns them into the [`crate::abi`] entry points.

use std::{
    any::TypeId,
    cell::Cell,
    mem::ManuallyDrop,
    panic::{catch_unwind, AssertUnwindSafe},
    sync::{
        atomic::{AtomicU64, Ordering},
        RwLock,
    },
};

use abi_stable::{
    prefix_type::PrefixTypeTrait,
    sabi_trait::TD_Opaque,
    std_types::{ROption, RResult, RSlice, RSliceMut, RString, RVec},
};

use crate::{
    abi::{PhenotypeBox, PhenotypeObject, PhenotypeObject_TO, SpeciesModule, SpeciesModuleRef},
    draw::{DrawList, Point3},
    gesture::Gesture,
    manifest::{GeneInfo, GeneKind, Manifest},
    skeleton::{Joint, Rotation},
    slots::{Gene, GeneValue},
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
    /// `terms` (one slot per `Manifest::fitness` entry, in order, zeroed):
    /// `terms[handle] = value` with the [`crate::Term`] its declaration
    /// returned. Report the magnitude only: the host applies reward or
    /// penalty and the weights.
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

    /// Writes the behaviour descriptors declared with
    /// [`crate::Declarations::descriptor`] or [`Manifest::descriptor`] (one
    /// slot each, in order, zeroed; `out[handle] = value` with the
    /// [`crate::Descriptor`] handle), each in `[0, 1]`, for what the
    /// phenotype did so far. Called at the end of an
    /// evaluation; the default leaves them at 0.
    fn descriptor(&self, out: &mut [f32]) {
        let _ = out;
    }

    /// The joint hierarchy, for species that declare
    /// [`crate::Capabilities::SKELETON`]: joint 0 the root, each parent
    /// before its children (see [`crate::Joint`]). Called once per
    /// phenotype; the default has no joints.
    fn skeleton(&self) -> Vec<Joint> {
        Vec::new()
    }

    /// The current pose: the root joint's position, and each joint's rotation
    /// relative to its parent (`rotations` has one identity slot per joint of
    /// [`Phenotype::skeleton`]). The default leaves the rest pose.
    fn pose(&self, root: &mut Point3, rotations: &mut [Rotation]) {
        let _ = (root, rotations);
    }
}

/// A read-only view of a genome, with each gene read as what it means.
///
/// The genome stores every gene as an `f32` in `[0, 1]`; the manifest's
/// [`GeneInfo`] for each gene says what that stands for, and these readers
/// apply it, so ranges are declared once, in the manifest. Read a gene
/// through the handle its declaration returned ([`Genes::get`], see
/// [`crate::Declared`]); the readers by index (`value`, `int`, `choice`,
/// `toggle`, `radians`, `unit`) are the older, positional style, kept for
/// code that computes positions (a block of genes per limb):
///
/// ```
/// use phenotype_api::{GeneInfo, Genes};
///
/// let table = [
///     GeneInfo::real("size", "Size", 0.0, 2.0).unit("m"),
///     GeneInfo::integer("legs", "Legs", 1, 4),
///     GeneInfo::angle("bend", "Bend", 0.0, 90.0),
/// ];
/// let genes = Genes::new(&table, &[0.5, 1.0, 0.5]);
/// assert_eq!(genes.value(0), 1.0);
/// assert_eq!(genes.int(1), 4);
/// assert!((genes.radians(2) - std::f32::consts::FRAC_PI_4).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Genes<'a> {
    table: &'a [GeneInfo],
    values: &'a [f32],
}

impl<'a> Genes<'a> {
    /// Wraps a genome and the declarations it follows (the host guarantees
    /// as many values as declarations, each in `[0, 1]`; in tests, values
    /// outside `[0, 1]` are clamped by the readers).
    pub fn new(table: &'a [GeneInfo], values: &'a [f32]) -> Self {
        Self { table, values }
    }

    /// The stored values, each in `[0, 1]`.
    pub fn values(&self) -> &'a [f32] {
        self.values
    }

    /// The declarations, one per gene.
    pub fn table(&self) -> &'a [GeneInfo] {
        self.table
    }

    /// Number of genes (as many as the manifest declares).
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// True when there are no genes (never, for a loaded species).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Gene `i`'s stored value in `[0, 1]`; 0.5 if `i` is out of range.
    pub fn unit(&self, i: usize) -> f32 {
        self.values.get(i).copied().unwrap_or(0.5).clamp(0.0, 1.0)
    }

    fn info(&self, i: usize) -> &'a GeneInfo {
        match self.table.get(i) {
            Some(info) => info,
            None => panic!(
                "gene {i} is not declared (the manifest declares {} genes)",
                self.table.len()
            ),
        }
    }

    /// Gene `i` in its declared units ([`GeneInfo::value`]): a real number in
    /// `[min, max]`, or a whole number for integer, choice and toggle genes.
    /// Panics (an error for this build, shown to the user) if gene `i` is not
    /// declared.
    pub fn value(&self, i: usize) -> f32 {
        self.info(i).value(self.unit(i))
    }

    /// A gene declared in degrees (an angle, or a real number with unit
    /// `°`) in radians. The stored value is mapped straight onto the declared
    /// range converted to radians, rounding once: converting the value in
    /// degrees would round twice, and an ulp is enough to change the gait of
    /// a physically simulated figure.
    pub fn radians(&self, i: usize) -> f32 {
        let info = self.info(i);
        match info.known_kind() {
            GeneKind::CONTINUOUS | GeneKind::ANGLE | GeneKind::CYCLIC => {
                let (lo, hi) = (info.min.to_radians(), info.max.to_radians());
                lo + (hi - lo) * self.unit(i)
            }
            _ => self.value(i).to_radians(),
        }
    }

    /// An integer gene as an `i32`.
    pub fn int(&self, i: usize) -> i32 {
        self.value(i) as i32
    }

    /// A choice gene's index, `0..choices.len()`.
    pub fn choice(&self, i: usize) -> usize {
        self.value(i).max(0.0) as usize
    }

    /// A toggle gene: on or off.
    pub fn toggle(&self, i: usize) -> bool {
        self.value(i) > 0.5
    }

    /// The gene `gene` was declared for, in its declared units: `f32` for
    /// real, angle, cyclic and logarithmic genes, `i32` for integers, the
    /// index for choices, on or off for toggles (see [`crate::Gene`]). The
    /// same number the positional readers (`value`, `int`, `choice`,
    /// `toggle`) give for the gene's index.
    ///
    /// Panics (an error for this build, shown to the user) if the gene at
    /// the handle's slot is of a kind the handle does not read: the handle
    /// then comes from other declarations than this manifest's.
    pub fn get<T: GeneValue>(&self, gene: Gene<T>) -> T {
        let i = gene.index();
        let info = self.info(i);
        if !T::accepts(info.kind) {
            panic!(
                "gene {i} (`{}`) is a {} gene, but it was read through a {}: the handle was \
                 declared for another manifest (declare this one with Manifest::declare)",
                info.id,
                info.kind.name().unwrap_or("unknown-kind"),
                T::describe()
            );
        }
        T::read(info, self.unit(i))
    }

    /// A gene declared in degrees, in radians, rounding once (see
    /// [`Genes::radians`]).
    pub fn get_radians(&self, gene: Gene<f32>) -> f32 {
        self.radians(gene.index())
    }

    /// The gene's stored value in `[0, 1]` (see [`Genes::unit`]): for
    /// species that scale a gene themselves.
    pub fn get_unit<T>(&self, gene: Gene<T>) -> f32 {
        self.unit(gene.index())
    }
}

/// The manifest's gene declarations of species `S`, read once per process
/// and kept, so that building a phenotype does not rebuild the manifest.
pub(crate) fn gene_table<S: Species>() -> &'static [GeneInfo] {
    // One entry per species type linked into this binary (one, in a plugin).
    static TABLES: RwLock<Vec<(TypeId, &'static [GeneInfo])>> = RwLock::new(Vec::new());
    let key = TypeId::of::<S>();
    let found = |tables: &[(TypeId, &'static [GeneInfo])]| {
        tables.iter().find(|(k, _)| *k == key).map(|(_, t)| *t)
    };
    if let Some(t) = found(&TABLES.read().unwrap_or_else(|e| e.into_inner())) {
        return t;
    }
    let mut tables = TABLES.write().unwrap_or_else(|e| e.into_inner());
    if let Some(t) = found(&tables) {
        return t;
    }
    let table: &'static [GeneInfo] = Vec::leak(S::manifest().genes.into_vec());
    tables.push((key, table));
    table
}

/// Runs `f`, turning a panic into an error message. Every generated entry point
/// goes through here, so nothing unwinds into the host.
pub(crate) fn guard<T>(what: &str, f: impl FnOnce() -> T) -> RResult<T, RString> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => RResult::ROk(v),
        Err(payload) => {
            RResult::RErr(format!("{what} panicked: {}", panic_message(payload.as_ref())).into())
        }
    }
}

/// A panic's message, when it has one.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic with a non-text payload".to_owned())
}

/// Adapts a safe [`Phenotype`] to the ABI trait object.
///
/// The phenotype is held in a `ManuallyDrop` so that its destructor runs
/// inside a panic guard too: the host drops the trait object through the
/// plugin's drop glue, and a panic unwinding out of it would abort the
/// whole tool.
pub(crate) struct Guarded<P>(pub(crate) ManuallyDrop<P>);

impl<P> Guarded<P> {
    pub(crate) fn new(p: P) -> Self {
        Self(ManuallyDrop::new(p))
    }
}

/// How many phenotypes' destructors panicked ([`SpeciesModule::drop_panics`]).
static DROP_PANICS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// Whether this thread is running a phenotype's destructor.
    static IN_DROP: Cell<bool> = const { Cell::new(false) };
}

extern "C" fn drop_panics_entry() -> u64 {
    DROP_PANICS.load(Ordering::Relaxed)
}

/// Wraps the panic hook, once, so that the panics of destructors after the
/// first are counted but not printed: a species whose every phenotype
/// panics as it drops would otherwise print one backtrace per phenotype.
fn quiet_repeated_drop_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let repeated = IN_DROP.with(Cell::get) && DROP_PANICS.load(Ordering::Relaxed) > 0;
            if !repeated {
                previous(info);
            }
        }));
    });
}

impl<P> Drop for Guarded<P> {
    fn drop(&mut self) {
        quiet_repeated_drop_panics();
        let inner = &mut self.0;
        IN_DROP.with(|d| d.set(true));
        // SAFETY: `inner` is dropped exactly once, here, and never used
        // again: this is the wrapper's own destructor.
        let dropped = catch_unwind(AssertUnwindSafe(|| unsafe { ManuallyDrop::drop(inner) }));
        IN_DROP.with(|d| d.set(false));
        if let Err(payload) = dropped {
            // Nothing can return an error from a destructor: say it once on
            // stderr, where the tool's log goes, count it for the checker
            // and carry on.
            if DROP_PANICS.fetch_add(1, Ordering::Relaxed) == 0 {
                eprintln!(
                    "a phenotype's drop panicked (its resources may leak; later ones are \
                     counted, not printed): {}",
                    panic_message(payload.as_ref())
                );
            }
        }
    }
}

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

    fn descriptor(&self, mut out: RSliceMut<'_, f32>) -> RResult<(), RString> {
        guard("descriptor", || self.0.descriptor(out.as_mut_slice()))
    }

    fn skeleton(&self) -> RResult<RVec<Joint>, RString> {
        guard("skeleton", || self.0.skeleton().into())
    }

    fn pose(
        &self,
        root: &mut Point3,
        mut rotations: RSliceMut<'_, Rotation>,
    ) -> RResult<(), RString> {
        guard("pose", || self.0.pose(root, rotations.as_mut_slice()))
    }
}

extern "C" fn manifest_entry<S: Species>() -> RResult<Manifest, RString> {
    guard("manifest", S::manifest)
}

extern "C" fn build_entry<S: Species>(
    genes: RSlice<'_, f32>,
    seed: u64,
) -> RResult<PhenotypeBox, RString> {
    let built = guard("build", || {
        S::build(&Genes::new(gene_table::<S>(), genes.as_slice()), seed)
    });
    match built {
        RResult::ROk(Ok(p)) => {
            RResult::ROk(PhenotypeObject_TO::from_value(Guarded::new(p), TD_Opaque))
        }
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
        drop_panics: drop_panics_entry,
    }
    .leak_into_prefix()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::{FRAC_PI_2, PI, TAU};

    #[test]
    fn genes_read_their_declared_meaning() {
        let table = [
            GeneInfo::real("r", "R", 10.0, 20.0),
            GeneInfo::integer("n", "N", 1, 4),
            GeneInfo::integer("m", "M", 1, 4),
            GeneInfo::choice("c", "C", &["a", "b", "c"]),
            GeneInfo::toggle("t", "T"),
            GeneInfo::real("x", "X", 0.0, 1.0),
        ];
        let g = Genes::new(&table, &[0.5, 0.0, 1.0, 1.0, 0.6, 1.7]);
        assert_eq!(g.value(0), 15.0);
        assert_eq!(g.int(1), 1);
        assert_eq!(g.int(2), 4);
        assert_eq!(g.choice(3), 2);
        assert!(g.toggle(4));
        assert_eq!(g.unit(5), 1.0);
        assert_eq!(g.unit(99), 0.5);
        // Equal shares: 0.3 of 1..=4 is the second number.
        assert_eq!(Genes::new(&table, &[0.0, 0.3]).int(1), 2);
    }

    #[test]
    fn degrees_read_in_radians_rounding_once() {
        let table = [
            GeneInfo::real("a", "A", 0.0, 60.0).unit("°"),
            GeneInfo::angle("p", "P", 0.0, 360.0),
            GeneInfo::angle("d", "D", -180.0, 180.0),
            GeneInfo::real("e", "E", -90.0, 90.0).unit("°"),
            GeneInfo::real("b", "B", -45.0, 45.0).unit("°"),
        ];
        let deg = PI / 180.0;
        let old: [(f32, f32); 5] = [
            (0.0, PI / 3.0),
            (0.0, TAU),
            (-PI, PI),
            (-FRAC_PI_2, FRAC_PI_2),
            (-45.0 * deg, 45.0 * deg),
        ];
        for k in 0..=20_000 {
            let u = k as f32 / 20_000.0;
            let values = [u; 5];
            let genes = Genes::new(&table, &values);
            for (i, (lo, hi)) in old.iter().enumerate() {
                assert_eq!(genes.radians(i).to_bits(), (lo + (hi - lo) * u).to_bits());
            }
        }
    }

    /// A species declared through slots, read the way the host reads it:
    /// the cached gene table of the exported entry point, and the handles.
    mod declared {
        use crate::{Declared, DrawList, FitnessInfo, Gene, GeneInfo, Genes, Manifest, Term};

        pub struct Slots {
            pub first: Gene<f32>,
            pub second: Gene<i32>,
            pub third: Gene<f32>,
            pub score: Term,
        }

        pub static SLOTS: Declared<Slots> = Declared::new(|d| Slots {
            first: d.gene(GeneInfo::real("first", "First", 0.0, 1.0)),
            second: d.gene(GeneInfo::integer("second", "Second", 10, 20)),
            third: d.gene(GeneInfo::real("third", "Third", 100.0, 200.0)),
            score: d.term(FitnessInfo::reward("score", "Score", 1.0, "")),
        });

        pub struct Kind;
        pub struct Built(pub [f32; 3]);

        impl crate::Species for Kind {
            type Phenotype = Built;
            fn manifest() -> Manifest {
                Manifest::new("declared", "Declared", "1.0.0").declare(&SLOTS)
            }
            fn build(genes: &Genes<'_>, _seed: u64) -> Result<Built, String> {
                Ok(Built([
                    genes.get(SLOTS.first),
                    genes.get(SLOTS.second) as f32,
                    genes.get(SLOTS.third),
                ]))
            }
        }

        impl crate::Phenotype for Built {
            fn step(&mut self, _dt: f32) {}
            fn draw(&self, _out: &mut DrawList) {}
            fn fitness(&self, terms: &mut [f32]) {
                terms[SLOTS.score] = self.0[2];
            }
        }
    }

    #[test]
    fn a_declared_species_reads_each_gene_through_the_hosts_table() {
        use declared::*;
        let table = gene_table::<Kind>();
        let Ok(built) = Kind::build(&Genes::new(table, &[0.25, 1.0, 0.5]), 0) else {
            panic!("builds");
        };
        assert_eq!(built.0, [0.25, 20.0, 150.0]);
        assert_eq!(crate::testing::fitness(&built, 1), [150.0]);
    }

    #[test]
    #[should_panic(expected = "gene 1 (`b`) is a toggle gene, but it was read through a Gene<i32>")]
    fn a_handle_from_other_declarations_is_refused_by_kind() {
        use crate::Declarations;
        let mut other = Declarations::new();
        let _ = other.gene::<f32>(GeneInfo::real("a", "A", 0.0, 1.0));
        let count = other.gene::<i32>(GeneInfo::integer("n", "N", 1, 4));
        let table = [
            GeneInfo::real("a", "A", 0.0, 1.0),
            GeneInfo::toggle("b", "B"),
        ];
        let _ = Genes::new(&table, &[0.5, 0.5]).get(count);
    }

    #[test]
    fn a_panic_becomes_an_error_message() {
        let r: RResult<(), RString> = guard("step", || panic!("boom {}", 42));
        assert_eq!(r.unwrap_err().as_str(), "step panicked: boom 42");
    }
}
