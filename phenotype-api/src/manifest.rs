//! What a species declares about itself: its [`Manifest`].
//!
//! The host reads the manifest once, when it loads the plugin, and validates it
//! before the species appears anywhere (see [`Manifest::validate`]). Everything the
//! host shows a user about a species (its name, its explanation, the labels of its
//! gene sliders, the fitness weights) comes from here.
//!
//! Ids (`Manifest::id`, `GeneInfo::id`, `FitnessInfo::id`) are stable strings, like
//! nih-plug's parameter ids: genotype files and command lines refer to them, so a
//! label can change freely but an id must not.

use abi_stable::{
    std_types::{RString, RVec},
    StableAbi,
};

/// The most genes a species may declare (the seed's genome limit).
pub const MAX_GENES: usize = 50;

/// The longest evaluation a species may ask for by default, in seconds.
pub const MAX_DEFAULT_DURATION: f32 = 600.0;

/// One gene: a value in `[0, 1]` that the phenotype scales to what it means.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct GeneInfo {
    /// Stable id (`[a-z0-9_-]+`), used in genotype files.
    pub id: RString,
    /// Short label for the gene's slider, e.g. "Branch angle 1".
    pub label: RString,
    /// One line saying what the gene does, shown as the slider's tooltip.
    pub doc: RString,
}

/// Whether a fitness term is good (a reward) or bad (a penalty) to have more of.
///
/// A `#[repr(transparent)]` newtype rather than an enum so that later versions can
/// add kinds without breaking plugins built earlier.
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FitnessSense(pub u8);

impl FitnessSense {
    /// More of this term is better: the host adds `weight * value`.
    pub const REWARD: Self = Self(0);
    /// More of this term is worse: the host subtracts `weight * value`.
    pub const PENALTY: Self = Self(1);

    /// The sign the host applies to the raw term: `+1` for rewards, `-1` for penalties.
    /// `None` for a sense this version does not know.
    pub fn sign(self) -> Option<f32> {
        match self {
            Self::REWARD => Some(1.0),
            Self::PENALTY => Some(-1.0),
            _ => None,
        }
    }
}

/// One automatic fitness function of a species.
///
/// The phenotype reports the term's raw value (see `Phenotype::fitness`); the host
/// applies the sense and the user's weight. Report values of a sensible scale
/// (roughly 0 to 1 for a typical individual) so the default weights mix well.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct FitnessInfo {
    /// Stable id (`[a-z0-9_-]+`), used by `cet evolve --weight ID=W` and in logs.
    pub id: RString,
    /// Short label for the weight slider.
    pub label: RString,
    /// Reward or penalty.
    pub sense: FitnessSense,
    /// The weight the host starts with (finite, `>= 0`).
    pub default_weight: f32,
    /// One line saying what the term measures.
    pub doc: RString,
}

impl FitnessInfo {
    /// A reward term: more is better.
    pub fn reward(id: &str, label: &str, default_weight: f32, doc: &str) -> Self {
        Self::new(id, label, FitnessSense::REWARD, default_weight, doc)
    }

    /// A penalty term: more is worse.
    pub fn penalty(id: &str, label: &str, default_weight: f32, doc: &str) -> Self {
        Self::new(id, label, FitnessSense::PENALTY, default_weight, doc)
    }

    fn new(id: &str, label: &str, sense: FitnessSense, default_weight: f32, doc: &str) -> Self {
        Self {
            id: id.into(),
            label: label.into(),
            sense,
            default_weight,
            doc: doc.into(),
        }
    }
}

/// How the host shows a phenotype. A newtype for the same reason as [`FitnessSense`].
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ViewKind(pub u8);

impl ViewKind {
    /// A flat picture: plane coordinates inside [`View::bounds`], y up.
    pub const PLANE: Self = Self(0);
    /// A 3D scene, y up; the host owns the camera and projects world points.
    pub const SPACE: Self = Self(1);
    /// Text: the host lays out the phenotype's text primitives in a readable font.
    pub const TEXT: Self = Self(2);
}

/// An axis-aligned rectangle in plane coordinates.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Left edge.
    pub min_x: f32,
    /// Bottom edge.
    pub min_y: f32,
    /// Right edge.
    pub max_x: f32,
    /// Top edge.
    pub max_y: f32,
}

impl Bounds {
    /// A rectangle from its corners.
    pub const fn new(min_x: f32, min_y: f32, max_x: f32, max_y: f32) -> Self {
        Self {
            min_x,
            min_y,
            max_x,
            max_y,
        }
    }

    /// Whether the point lies inside (edges included).
    pub fn contains(&self, x: f32, y: f32) -> bool {
        x >= self.min_x && x <= self.max_x && y >= self.min_y && y <= self.max_y
    }

    /// Width and height are finite and positive.
    pub fn is_valid(&self) -> bool {
        let w = self.max_x - self.min_x;
        let h = self.max_y - self.min_y;
        w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0
    }
}

/// How a species is viewed.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Plane, space or text.
    pub kind: ViewKind,
    /// For [`ViewKind::PLANE`] and [`ViewKind::TEXT`]: the picture space each window
    /// shows. For [`ViewKind::SPACE`]: the ground's x/z extent the camera frames at
    /// the start (min_y/max_y hold z).
    pub bounds: Bounds,
}

impl View {
    /// A flat picture showing `bounds`.
    pub const fn plane(bounds: Bounds) -> Self {
        Self {
            kind: ViewKind::PLANE,
            bounds,
        }
    }

    /// A 3D scene whose camera starts framing the ground region `bounds` (x by z).
    pub const fn space(bounds: Bounds) -> Self {
        Self {
            kind: ViewKind::SPACE,
            bounds,
        }
    }

    /// Text laid out by the host in a picture space of `bounds`.
    pub const fn text(bounds: Bounds) -> Self {
        Self {
            kind: ViewKind::TEXT,
            bounds,
        }
    }
}

/// Everything a species declares: identity, genes, fitness functions, view.
///
/// Build one with [`Manifest::new`] and the chained setters:
///
/// ```
/// use phenotype_api::{Bounds, FitnessInfo, Manifest, View};
///
/// let manifest = Manifest::new("dots", "Dots", "1.0.0")
///     .explanation("A row of dots whose sizes evolve.")
///     .gene("size", "Size", "Radius of every dot")
///     .gene("count", "Count", "How many dots, 1 to 10")
///     .fitness(FitnessInfo::reward("big", "Bigness", 1.0, "Total area of the dots"))
///     .duration(2.0)
///     .view(View::plane(Bounds::new(-1.0, -1.0, 1.0, 1.0)));
/// assert!(manifest.validate().is_ok());
/// ```
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct Manifest {
    /// Stable species id (`[a-z0-9_-]+`), e.g. `"tree"`. Unique among loaded species.
    pub id: RString,
    /// Display name, e.g. "Tree biomorph".
    pub name: RString,
    /// The species' own version (semver text), recorded in genotype files.
    pub version: RString,
    /// A paragraph or two for users channel-surfing the species: what it is, what
    /// the genes do, what its fitness functions reward.
    pub explanation: RString,
    /// The genes, 1 to [`MAX_GENES`], in genome order.
    pub genes: RVec<GeneInfo>,
    /// The automatic fitness functions, possibly none.
    pub fitness: RVec<FitnessInfo>,
    /// Seconds of simulated time one automatic evaluation lasts by default.
    pub default_duration: f32,
    /// How the phenotype is shown.
    pub view: View,
}

impl Manifest {
    /// A manifest with no genes yet, a 5-second duration and a `[-1, 1]²` plane view.
    pub fn new(id: &str, name: &str, version: &str) -> Self {
        Self {
            id: id.into(),
            name: name.into(),
            version: version.into(),
            explanation: RString::new(),
            genes: RVec::new(),
            fitness: RVec::new(),
            default_duration: 5.0,
            view: View::plane(Bounds::new(-1.0, -1.0, 1.0, 1.0)),
        }
    }

    /// Sets the explanation text.
    pub fn explanation(mut self, text: &str) -> Self {
        self.explanation = text.into();
        self
    }

    /// Appends a gene.
    pub fn gene(mut self, id: &str, label: &str, doc: &str) -> Self {
        self.genes.push(GeneInfo {
            id: id.into(),
            label: label.into(),
            doc: doc.into(),
        });
        self
    }

    /// Appends a fitness function.
    pub fn fitness(mut self, info: FitnessInfo) -> Self {
        self.fitness.push(info);
        self
    }

    /// Sets the default evaluation duration in seconds.
    pub fn duration(mut self, seconds: f32) -> Self {
        self.default_duration = seconds;
        self
    }

    /// Sets the view.
    pub fn view(mut self, view: View) -> Self {
        self.view = view;
        self
    }

    /// Checks every rule the host enforces at load time, returning the first
    /// broken one as a sentence. Call it from your tests: the host refuses a
    /// species whose manifest fails here.
    pub fn validate(&self) -> Result<(), String> {
        check_id("species id", &self.id)?;
        if self.name.trim().is_empty() {
            return Err("the species name is empty".into());
        }
        if self.version.trim().is_empty() {
            return Err("the species version is empty".into());
        }
        let n = self.genes.len();
        if n == 0 || n > MAX_GENES {
            return Err(format!(
                "a species needs 1 to {MAX_GENES} genes, this one declares {n}"
            ));
        }
        for (i, g) in self.genes.iter().enumerate() {
            check_id(&format!("gene {i} id"), &g.id)?;
            if g.label.trim().is_empty() {
                return Err(format!("gene `{}` has an empty label", g.id));
            }
            if self.genes[..i].iter().any(|o| o.id == g.id) {
                return Err(format!("gene id `{}` is declared twice", g.id));
            }
        }
        for (i, f) in self.fitness.iter().enumerate() {
            check_id(&format!("fitness {i} id"), &f.id)?;
            if f.label.trim().is_empty() {
                return Err(format!("fitness `{}` has an empty label", f.id));
            }
            if self.fitness[..i].iter().any(|o| o.id == f.id) {
                return Err(format!("fitness id `{}` is declared twice", f.id));
            }
            if f.sense.sign().is_none() {
                return Err(format!(
                    "fitness `{}` has unknown sense {} (expected reward 0 or penalty 1)",
                    f.id, f.sense.0
                ));
            }
            if !f.default_weight.is_finite() || f.default_weight < 0.0 {
                return Err(format!(
                    "fitness `{}` has default weight {}, expected a finite value >= 0",
                    f.id, f.default_weight
                ));
            }
        }
        let d = self.default_duration;
        if !d.is_finite() || d <= 0.0 || d > MAX_DEFAULT_DURATION {
            return Err(format!(
                "default duration {d} s is outside (0, {MAX_DEFAULT_DURATION}]"
            ));
        }
        if !matches!(
            self.view.kind,
            ViewKind::PLANE | ViewKind::SPACE | ViewKind::TEXT
        ) {
            return Err(format!("unknown view kind {}", self.view.kind.0));
        }
        if !self.view.bounds.is_valid() {
            return Err(format!(
                "view bounds {:?} are not a finite rectangle of positive size",
                self.view.bounds
            ));
        }
        Ok(())
    }

    /// The index of the gene with this id.
    pub fn gene_index(&self, id: &str) -> Option<usize> {
        self.genes.iter().position(|g| g.id == id)
    }

    /// The index of the fitness function with this id.
    pub fn fitness_index(&self, id: &str) -> Option<usize> {
        self.fitness.iter().position(|f| f.id == id)
    }
}

fn check_id(what: &str, id: &str) -> Result<(), String> {
    let ok = !id.is_empty()
        && id.len() <= 64
        && id
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_');
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{what} `{id}` is not a valid id (1 to 64 of a-z, 0-9, `-`, `_`)"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> Manifest {
        Manifest::new("s", "S", "1.0.0").gene("a", "A", "doc")
    }

    #[test]
    fn a_minimal_manifest_is_valid() {
        assert_eq!(base().validate(), Ok(()));
    }

    #[test]
    fn broken_rules_are_named() {
        let no_genes = Manifest::new("s", "S", "1");
        assert!(no_genes.validate().unwrap_err().contains("1 to 50 genes"));
        let mut many = base();
        for i in 0..50 {
            many = many.gene(&format!("g{i}"), "G", "");
        }
        assert!(many.validate().unwrap_err().contains("declares 51"));
        let dup = base().gene("a", "Again", "");
        assert!(dup.validate().unwrap_err().contains("declared twice"));
        let bad_id = Manifest::new("Tree!", "T", "1").gene("a", "A", "");
        assert!(bad_id.validate().unwrap_err().contains("not a valid id"));
        let nan_weight = base().fitness(FitnessInfo::reward("f", "F", f32::NAN, ""));
        assert!(nan_weight
            .validate()
            .unwrap_err()
            .contains("default weight"));
        let zero_duration = base().duration(0.0);
        assert!(zero_duration.validate().unwrap_err().contains("duration"));
        let flat = base().view(View::plane(Bounds::new(0.0, 0.0, 0.0, 1.0)));
        assert!(flat.validate().unwrap_err().contains("bounds"));
    }
}
