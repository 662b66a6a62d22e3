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

/// The most behaviour descriptors a species may declare.
pub const MAX_DESCRIPTORS: usize = 8;

/// The longest evaluation a species may ask for by default, in seconds.
pub const MAX_DEFAULT_DURATION: f32 = 600.0;

/// What kind of quantity a gene encodes: how the host shows it and how the GA
/// mutates it.
///
/// A `#[repr(transparent)]` newtype rather than an enum so that later versions
/// can add kinds; a host that meets a kind it does not know treats the gene as
/// [`GeneKind::CONTINUOUS`].
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GeneKind(pub u8);

impl GeneKind {
    /// A real number in `[min, max]`. Mutation reflects at the ends, so the
    /// two ends are far apart, as they are in meaning.
    pub const CONTINUOUS: Self = Self(0);
    /// A whole number in `min..=max`, each equally likely for a uniform gene.
    /// Mutation reflects at the ends.
    pub const INTEGER: Self = Self(1);
    /// One of [`GeneInfo::choices`], by index. Mutation reflects at the ends.
    pub const CHOICE: Self = Self(2);
    /// An angle in degrees, `min` and `max` the same direction (for example 0
    /// and 360): mutation wraps around, as in the seed.
    pub const ANGLE: Self = Self(3);
    /// Any other cyclic quantity (a phase in turns, a hue): `min` and `max`
    /// meet, and mutation wraps around.
    pub const CYCLIC: Self = Self(4);
    /// Off (below one half) or on. Mutation flips it.
    pub const TOGGLE: Self = Self(5);
    /// A positive real number in `[min, max]` on a logarithmic scale: equal
    /// steps of the stored value multiply it by equal factors (rates,
    /// frequencies, sizes spanning orders of magnitude). Mutation reflects at
    /// the ends.
    pub const LOGARITHMIC: Self = Self(6);

    /// The kind in lowercase words, as `cet species --json` writes it
    /// (`"continuous"`, `"integer"`, `"choice"`, `"angle"`, `"cyclic"`,
    /// `"toggle"`, `"logarithmic"`); `None` for a kind this version does not
    /// know.
    pub fn name(self) -> Option<&'static str> {
        Some(match self {
            Self::CONTINUOUS => "continuous",
            Self::INTEGER => "integer",
            Self::CHOICE => "choice",
            Self::ANGLE => "angle",
            Self::CYCLIC => "cyclic",
            Self::TOGGLE => "toggle",
            Self::LOGARITHMIC => "logarithmic",
            _ => return None,
        })
    }

    /// Whether the two ends of the range are neighbours (angles, cycles).
    pub fn is_cyclic(self) -> bool {
        matches!(self, Self::ANGLE | Self::CYCLIC)
    }
}

/// One gene: what it means, and how its stored value in `[0, 1]` maps onto
/// that meaning.
///
/// The genome stores every gene as an `f32` in `[0, 1]` (so crossover and
/// genotype files treat all genes alike); `kind`, `min`, `max` and `unit` say
/// what the value is in real terms. [`GeneInfo::value`] does the mapping, and
/// both the phenotype (through [`crate::Genes`]) and the host's sliders use it,
/// so a range is written once, here.
///
/// ```
/// use phenotype_api::{GeneInfo, GeneKind};
///
/// let bend = GeneInfo::angle("bend", "Bend", 0.0, 135.0).doc("How far the branches bend");
/// assert_eq!(bend.value(0.5), 67.5);
/// assert_eq!(bend.display(0.5), "67.5°");
/// let levels = GeneInfo::integer("levels", "Levels", 1, 8);
/// assert_eq!(levels.value(0.99), 8.0);
/// let shape = GeneInfo::choice("shape", "Shape", &["disc", "square"]);
/// assert_eq!(shape.display(0.7), "square");
/// assert_eq!(shape.kind, GeneKind::CHOICE);
/// ```
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GeneInfo {
    /// Stable id (`[a-z0-9_-]+`), used in genotype files.
    pub id: RString,
    /// Short label for the gene's slider, e.g. "Branch angle 1".
    pub label: RString,
    /// One line saying what the gene does, shown as the slider's tooltip
    /// (the host adds the range and unit; no need to repeat them).
    pub doc: RString,
    /// What kind of quantity this is.
    pub kind: GeneKind,
    /// The value a stored 0 means (for choices 0, for toggles 0).
    pub min: f32,
    /// The value a stored 1 means (for integers the largest whole number; for
    /// choices the last index; for toggles 1).
    pub max: f32,
    /// The unit shown after the value (`"°"`, `"cm"`, `"Hz"`, `"s"`), or empty.
    pub unit: RString,
    /// For [`GeneKind::CHOICE`]: one label per choice, at least two; empty for
    /// other kinds.
    pub choices: RVec<RString>,
}

impl GeneInfo {
    fn of(id: &str, label: &str, kind: GeneKind, min: f32, max: f32, unit: &str) -> Self {
        Self {
            id: id.into(),
            label: label.into(),
            doc: RString::new(),
            kind,
            min,
            max,
            unit: unit.into(),
            choices: RVec::new(),
        }
    }

    /// A real number from `min` to `max` (no unit; add one with
    /// [`GeneInfo::unit`]).
    pub fn real(id: &str, label: &str, min: f32, max: f32) -> Self {
        Self::of(id, label, GeneKind::CONTINUOUS, min, max, "")
    }

    /// A whole number from `min` to `max` inclusive.
    pub fn integer(id: &str, label: &str, min: i32, max: i32) -> Self {
        Self::of(id, label, GeneKind::INTEGER, min as f32, max as f32, "")
    }

    /// One of `choices` (at least two labels).
    pub fn choice(id: &str, label: &str, choices: &[&str]) -> Self {
        let last = choices.len().saturating_sub(1) as f32;
        let mut g = Self::of(id, label, GeneKind::CHOICE, 0.0, last, "");
        g.choices = choices.iter().map(|c| RString::from(*c)).collect();
        g
    }

    /// An angle from `min_degrees` to `max_degrees`. Mutation wraps around, so
    /// declare a full turn (or a range whose ends look alike) when you can.
    pub fn angle(id: &str, label: &str, min_degrees: f32, max_degrees: f32) -> Self {
        Self::of(id, label, GeneKind::ANGLE, min_degrees, max_degrees, "°")
    }

    /// A cyclic quantity from `min` to `max`, the two ends being the same
    /// (a phase, a hue). Mutation wraps around.
    pub fn cyclic(id: &str, label: &str, min: f32, max: f32) -> Self {
        Self::of(id, label, GeneKind::CYCLIC, min, max, "")
    }

    /// A positive real number from `min` to `max` on a logarithmic scale
    /// (both ends `> 0`): the middle of the range is their geometric mean.
    pub fn logarithmic(id: &str, label: &str, min: f32, max: f32) -> Self {
        Self::of(id, label, GeneKind::LOGARITHMIC, min, max, "")
    }

    /// Off or on.
    pub fn toggle(id: &str, label: &str) -> Self {
        Self::of(id, label, GeneKind::TOGGLE, 0.0, 1.0, "")
    }

    /// Sets the one-line doc shown as the slider's tooltip.
    pub fn doc(mut self, doc: &str) -> Self {
        self.doc = doc.into();
        self
    }

    /// Sets the unit shown after the value.
    pub fn unit(mut self, unit: &str) -> Self {
        self.unit = unit.into();
        self
    }

    /// The kind the host acts on: the declared one, or
    /// [`GeneKind::CONTINUOUS`] for a kind this version does not know.
    pub fn known_kind(&self) -> GeneKind {
        if self.kind.name().is_some() {
            self.kind
        } else {
            GeneKind::CONTINUOUS
        }
    }

    /// What a stored value (`[0, 1]`, clamped) means: a real number in
    /// `[min, max]`; for integers, choices and toggles a whole number (for
    /// choices the index, for toggles 0 or 1).
    pub fn value(&self, unit: f32) -> f32 {
        let u = if unit.is_nan() {
            0.5
        } else {
            unit.clamp(0.0, 1.0)
        };
        match self.known_kind() {
            GeneKind::INTEGER | GeneKind::CHOICE => {
                // Equal shares of [0, 1] per whole number, the top one closed.
                let span = (self.max - self.min).round().max(0.0);
                self.min + (u * (span + 1.0)).floor().min(span)
            }
            GeneKind::TOGGLE => {
                if u >= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
            // libm: the same value on every machine (see the crate docs on
            // determinism).
            GeneKind::LOGARITHMIC => self.min * libm::powf(self.max / self.min, u),
            _ => self.min + (self.max - self.min) * u,
        }
    }

    /// The stored value in `[0, 1]` that means `value` (the middle of its
    /// share for whole-number kinds): the inverse of [`GeneInfo::value`].
    pub fn unit_of(&self, value: f32) -> f32 {
        let u = match self.known_kind() {
            GeneKind::INTEGER | GeneKind::CHOICE => {
                let span = (self.max - self.min).round().max(0.0);
                ((value - self.min).round() + 0.5) / (span + 1.0)
            }
            GeneKind::TOGGLE => {
                if value >= 0.5 {
                    0.75
                } else {
                    0.25
                }
            }
            GeneKind::LOGARITHMIC => libm::logf(value / self.min) / libm::logf(self.max / self.min),
            _ if self.max != self.min => (value - self.min) / (self.max - self.min),
            _ => 0.5,
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.5
        }
    }

    /// The stored value as a user reads it: `"67.5°"`, `"3"`, `"square"`,
    /// `"on"`.
    pub fn display(&self, unit: f32) -> String {
        let v = self.value(unit);
        let text = match self.known_kind() {
            GeneKind::CHOICE => {
                return self
                    .choices
                    .get(v as usize)
                    .map(|c| c.to_string())
                    .unwrap_or_else(|| format!("{v}"))
            }
            GeneKind::TOGGLE => return if v > 0.5 { "on" } else { "off" }.into(),
            GeneKind::INTEGER => format!("{v}"),
            _ => {
                // About three significant digits of the range, at least one
                // decimal: enough for a slider.
                // On a logarithmic scale the value itself sets the digits.
                let scale = if self.known_kind() == GeneKind::LOGARITHMIC {
                    v.abs()
                } else {
                    (self.max - self.min).abs()
                };
                let digits = (2 - scale.max(1e-6).log10().floor() as i32).clamp(1, 6) as usize;
                format!("{v:.digits$}")
            }
        };
        if self.unit.is_empty() {
            text
        } else if self.unit.as_str() == "°" || self.unit.as_str() == "%" {
            format!("{text}{}", self.unit)
        } else {
            format!("{text} {}", self.unit)
        }
    }

    /// Reads a value as a user writes it (`"67.5"`, `"67.5°"`, `"3"`,
    /// `"square"`, `"on"`) and returns the stored value in `[0, 1]` that
    /// means it, or a sentence saying what is wrong (a value outside the
    /// declared range is refused, not clamped).
    pub fn parse(&self, text: &str) -> Result<f32, String> {
        let text = text.trim();
        let kind = self.known_kind();
        if kind == GeneKind::CHOICE {
            if let Some(k) = self.choices.iter().position(|c| c.as_str() == text) {
                return Ok(self.unit_of(k as f32));
            }
        }
        if kind == GeneKind::TOGGLE {
            match text {
                "on" | "true" | "1" => return Ok(self.unit_of(1.0)),
                "off" | "false" | "0" => return Ok(self.unit_of(0.0)),
                _ => {}
            }
        }
        let number = text
            .strip_suffix(self.unit.as_str())
            .filter(|_| !self.unit.is_empty())
            .unwrap_or(text)
            .trim();
        let expected = || match kind {
            GeneKind::CHOICE => format!("one of {} (or its index)", self.range_text()),
            GeneKind::TOGGLE => "on or off".to_owned(),
            _ => format!("a number from {}", self.range_text()),
        };
        let v: f32 = number
            .parse()
            .map_err(|_| format!("`{text}` is not {}", expected()))?;
        let (lo, hi) = (self.min.min(self.max), self.min.max(self.max));
        let whole = matches!(kind, GeneKind::INTEGER | GeneKind::CHOICE);
        if !v.is_finite() || v < lo || v > hi || (whole && v.fract() != 0.0) {
            return Err(format!("`{text}` is not {}", expected()));
        }
        Ok(self.unit_of(v))
    }

    /// The declared range as a user reads it: `"0 to 135°"`, `"1 to 8"`,
    /// `"disc, square"`, `"off or on"`.
    pub fn range_text(&self) -> String {
        match self.known_kind() {
            GeneKind::CHOICE => self
                .choices
                .iter()
                .map(RString::as_str)
                .collect::<Vec<_>>()
                .join(", "),
            GeneKind::TOGGLE => "off or on".into(),
            _ => {
                let lo = self.display(0.0);
                let hi = self.display(1.0);
                let unitless = |t: &str| -> String {
                    t.trim_end_matches(self.unit.as_str()).trim_end().to_owned()
                };
                let cyclic = if self.known_kind().is_cyclic() {
                    ", cyclic"
                } else {
                    ""
                };
                format!("{} to {hi}{cyclic}", unitless(&lo))
            }
        }
    }

    /// The rule this declaration breaks, if any (see [`Manifest::validate`]).
    fn check(&self) -> Result<(), String> {
        let id = &self.id;
        if !(self.min.is_finite() && self.max.is_finite()) {
            return Err(format!("gene `{id}` has a range that is not finite"));
        }
        match self.known_kind() {
            GeneKind::CHOICE => {
                if self.choices.len() < 2 {
                    return Err(format!("choice gene `{id}` needs at least two choices"));
                }
                if self.min != 0.0 || self.max != (self.choices.len() - 1) as f32 {
                    return Err(format!(
                        "choice gene `{id}` must range over its choice indices 0 to {}",
                        self.choices.len() - 1
                    ));
                }
                if self.choices.iter().any(|c| c.trim().is_empty()) {
                    return Err(format!("choice gene `{id}` has an empty choice label"));
                }
            }
            GeneKind::INTEGER => {
                if self.min.fract() != 0.0 || self.max.fract() != 0.0 || self.min > self.max {
                    return Err(format!(
                        "integer gene `{id}` needs whole-number bounds min <= max, has {} to {}",
                        self.min, self.max
                    ));
                }
            }
            GeneKind::TOGGLE => {
                if self.min != 0.0 || self.max != 1.0 {
                    return Err(format!("toggle gene `{id}` must range from 0 to 1"));
                }
            }
            GeneKind::LOGARITHMIC => {
                if !(self.min > 0.0 && self.max > 0.0 && self.min != self.max) {
                    return Err(format!(
                        "logarithmic gene `{id}` needs two different positive bounds, has {} to {}",
                        self.min, self.max
                    ));
                }
            }
            _ => {
                if self.min == self.max {
                    return Err(format!(
                        "gene `{id}` has an empty range ({} to {})",
                        self.min, self.max
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Whether a fitness term is good (a reward) or bad (a penalty) to have more of.
///
/// A `#[repr(transparent)]` newtype rather than an enum so that later versions can
/// add kinds without breaking plugins built earlier.
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitnessSense(pub u8);

impl FitnessSense {
    /// More of this term is better: the host adds `weight * value`.
    pub const REWARD: Self = Self(0);
    /// More of this term is worse: the host subtracts `weight * value`.
    pub const PENALTY: Self = Self(1);

    /// The sign the host applies to the raw term: `+1` for rewards, `-1` for penalties.
    /// `None` for a sense this version does not know: the host then gives the
    /// term weight 0 and says so, rather than refusing the species.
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ViewKind(pub u8);

impl ViewKind {
    /// A flat picture: plane coordinates inside [`View::bounds`], y up.
    pub const PLANE: Self = Self(0);
    /// A 3D scene, y up; the host owns the camera and projects world points.
    pub const SPACE: Self = Self(1);
    /// Text: the host lays out the phenotype's text primitives in a readable font.
    pub const TEXT: Self = Self(2);

    /// Whether this version knows the kind. A host shows a kind it does not
    /// know as [`ViewKind::PLANE`].
    pub fn is_known(self) -> bool {
        matches!(self, Self::PLANE | Self::SPACE | Self::TEXT)
    }
}

/// An axis-aligned rectangle in plane coordinates.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

/// What a species' phenotypes can do beyond stepping, drawing and scoring: a
/// set of flags.
///
/// A `#[repr(transparent)]` newtype so that later versions can add flags; a
/// host ignores flags it does not know.
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Capabilities(pub u32);

impl Capabilities {
    /// No capabilities.
    pub const NONE: Self = Self(0);
    /// The phenotype tracks a point (a figure's head) and reports it from
    /// `Phenotype::head`: the host offers the gesture tool for it.
    pub const HEAD: Self = Self(1);
    /// The phenotype is a skeleton: `Phenotype::skeleton` and
    /// `Phenotype::pose` describe its joints, so the host can export it as
    /// skeletal animation (BVH, glTF).
    pub const SKELETON: Self = Self(2);
    /// The phenotype reports behaviour descriptors (`Phenotype::descriptor`,
    /// declared with [`Manifest::descriptor`]) for quality-diversity search.
    pub const DESCRIPTORS: Self = Self(4);
    /// The species reads files shipped beside its plugin file, in a folder
    /// named after it: `libmy_species.data/` beside `libmy_species.so`.
    /// Plugins run jailed, able to read little more than their own file;
    /// with this flag the host also lets the species read (never write)
    /// that folder, and [`crate::data_folder`] says where it is. An older
    /// host ignores the flag.
    pub const DATA_FOLDER: Self = Self(8);

    /// Whether every flag of `other` is set.
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Both sets of flags (what [`Manifest::capability`] adds).
    pub fn with(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}

/// One behaviour descriptor: a number in `[0, 1]` saying something about what
/// a phenotype did over its evaluation (how much of the time its feet were on
/// the ground, how high it carried its head), reported by
/// `Phenotype::descriptor`.
///
/// Quality-diversity search keeps the best individual of every kind of
/// behaviour these numbers tell apart; choose a few that vary a lot between
/// individuals and that a user would call different behaviours.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DescriptorInfo {
    /// Stable id (`[a-z0-9_-]+`).
    pub id: RString,
    /// Short label for a map axis, e.g. "Head height".
    pub label: RString,
    /// One line saying what 0 and 1 mean.
    pub doc: RString,
}

/// Everything a species declares: identity, genes, fitness functions, view.
///
/// Build one with [`Manifest::new`] and the chained setters:
///
/// ```
/// use phenotype_api::{Bounds, FitnessInfo, GeneInfo, Manifest, View};
///
/// let manifest = Manifest::new("dots", "Dots", "1.0.0")
///     .explanation("A row of dots whose sizes evolve.")
///     .gene(GeneInfo::real("size", "Size", 0.01, 0.1).doc("Radius of every dot"))
///     .gene(GeneInfo::integer("count", "Count", 1, 10).doc("How many dots"))
///     .fitness(FitnessInfo::reward("big", "Bigness", 1.0, "Total area of the dots"))
///     .duration(2.0)
///     .view(View::plane(Bounds::new(-1.0, -1.0, 1.0, 1.0)));
/// assert!(manifest.validate().is_ok());
/// ```
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// What the phenotypes can do beyond stepping, drawing and scoring.
    pub capabilities: Capabilities,
    /// The behaviour descriptors `Phenotype::descriptor` reports, in order
    /// (empty unless [`Capabilities::DESCRIPTORS`] is set).
    pub descriptors: RVec<DescriptorInfo>,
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
            capabilities: Capabilities::NONE,
            descriptors: RVec::new(),
        }
    }

    /// Sets the explanation text.
    pub fn explanation(mut self, text: &str) -> Self {
        self.explanation = text.into();
        self
    }

    /// Appends a gene (see [`GeneInfo`]'s constructors).
    pub fn gene(mut self, gene: GeneInfo) -> Self {
        self.genes.push(gene);
        self
    }

    /// Appends several genes, in order.
    pub fn genes(mut self, genes: impl IntoIterator<Item = GeneInfo>) -> Self {
        self.genes.extend(genes);
        self
    }

    /// Declares capabilities (added to those already declared).
    pub fn capability(mut self, capability: Capabilities) -> Self {
        self.capabilities = self.capabilities.with(capability);
        self
    }

    /// Appends a behaviour descriptor and declares
    /// [`Capabilities::DESCRIPTORS`].
    pub fn descriptor(mut self, id: &str, label: &str, doc: &str) -> Self {
        self.descriptors.push(DescriptorInfo {
            id: id.into(),
            label: label.into(),
            doc: doc.into(),
        });
        self.capability(Capabilities::DESCRIPTORS)
    }

    /// Appends everything `slots` declared: its genes, fitness terms and
    /// descriptors, in declaration order (and [`Capabilities::DESCRIPTORS`]
    /// if it declared any), so that each handle is the position of its own
    /// declaration. The way to declare a species' slots by name (see
    /// [`crate::Declared`]).
    ///
    /// Panics if the manifest already has genes, fitness functions or
    /// descriptors: the handles count from the first slot, so anything
    /// declared before them would shift every one. Declare them all in the
    /// slots, or none (the older `.gene(..)` style).
    pub fn declare<T>(mut self, slots: &crate::Declared<T>) -> Self {
        let d = slots.declarations();
        let already = [
            (self.genes.len(), "gene"),
            (self.fitness.len(), "fitness function"),
            (self.descriptors.len(), "descriptor"),
        ];
        for (n, what) in already {
            if n > 0 {
                let s = if n == 1 { "" } else { "s" };
                panic!(
                    "Manifest::declare: the manifest already declares {n} {what}{s}; declare every \
                     gene, fitness term and descriptor through the slots, so that their handles \
                     count from the first slot"
                );
            }
        }
        self.genes.extend(d.genes().iter().cloned());
        self.fitness.extend(d.terms().iter().cloned());
        self.descriptors.extend(d.descriptors().iter().cloned());
        if !self.descriptors.is_empty() {
            self = self.capability(Capabilities::DESCRIPTORS);
        }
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

    /// Sets the view: how the host shows the phenotype (a plane, a 3D
    /// space or text) and its picture space.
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
            g.check()?;
        }
        for (i, f) in self.fitness.iter().enumerate() {
            check_id(&format!("fitness {i} id"), &f.id)?;
            if f.label.trim().is_empty() {
                return Err(format!("fitness `{}` has an empty label", f.id));
            }
            if self.fitness[..i].iter().any(|o| o.id == f.id) {
                return Err(format!("fitness id `{}` is declared twice", f.id));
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
        if !self.view.bounds.is_valid() {
            return Err(format!(
                "view bounds {:?} are not a finite rectangle of positive size",
                self.view.bounds
            ));
        }
        for (i, d) in self.descriptors.iter().enumerate() {
            check_id(&format!("descriptor {i} id"), &d.id)?;
            if d.label.trim().is_empty() {
                return Err(format!("descriptor `{}` has an empty label", d.id));
            }
            if self.descriptors[..i].iter().any(|o| o.id == d.id) {
                return Err(format!("descriptor id `{}` is declared twice", d.id));
            }
        }
        let declared = self.capabilities.contains(Capabilities::DESCRIPTORS);
        let listed = !self.descriptors.is_empty();
        if declared != listed {
            return Err(
                "the DESCRIPTORS capability and the descriptor list disagree (declare \
                 descriptors with Manifest::descriptor, which sets the capability)"
                    .into(),
            );
        }
        if self.descriptors.len() > MAX_DESCRIPTORS {
            return Err(format!(
                "a species may declare at most {MAX_DESCRIPTORS} descriptors, this one declares {}",
                self.descriptors.len()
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

pub(crate) fn check_id(what: &str, id: &str) -> Result<(), String> {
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
        Manifest::new("s", "S", "1.0.0").gene(GeneInfo::real("a", "A", 0.0, 1.0).doc("doc"))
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
            many = many.gene(GeneInfo::real(&format!("g{i}"), "G", 0.0, 1.0));
        }
        assert!(many.validate().unwrap_err().contains("declares 51"));
        let dup = base().gene(GeneInfo::toggle("a", "Again"));
        assert!(dup.validate().unwrap_err().contains("declared twice"));
        let bad_id = Manifest::new("Tree!", "T", "1").gene(GeneInfo::toggle("a", "A"));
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
        let empty = base().gene(GeneInfo::real("e", "E", 1.0, 1.0));
        assert!(empty.validate().unwrap_err().contains("empty range"));
        let one_choice = base().gene(GeneInfo::choice("c", "C", &["only"]));
        assert!(one_choice
            .validate()
            .unwrap_err()
            .contains("at least two choices"));
        let mut bad_flags = base();
        bad_flags.capabilities = Capabilities::DESCRIPTORS;
        assert!(bad_flags.validate().unwrap_err().contains("disagree"));
    }

    #[test]
    fn unknown_constants_are_not_errors() {
        // A newer plugin may use kinds this host does not know: the host
        // degrades (weight 0, plane view, continuous gene), it does not refuse.
        let mut m = base().fitness(FitnessInfo::reward("f", "F", 1.0, ""));
        m.fitness[0].sense = FitnessSense(9);
        m.view.kind = ViewKind(7);
        m.genes[0].kind = GeneKind(42);
        m.capabilities = Capabilities(1 << 20);
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(m.fitness[0].sense.sign(), None);
        assert!(!m.view.kind.is_known());
        assert_eq!(m.genes[0].known_kind(), GeneKind::CONTINUOUS);
        assert_eq!(m.genes[0].value(0.25), 0.25);
    }

    #[test]
    fn gene_values_map_both_ways_and_read_well() {
        let levels = GeneInfo::integer("l", "L", 1, 8);
        for k in 1..=8 {
            assert_eq!(levels.value(levels.unit_of(k as f32)), k as f32);
        }
        assert_eq!(levels.range_text(), "1 to 8");
        let bend = GeneInfo::angle("b", "B", 0.0, 135.0);
        assert_eq!(bend.range_text(), "0.0 to 135.0°, cyclic");
        let size = GeneInfo::real("s", "S", 6.0, 20.0).unit("cm");
        assert_eq!(size.display(0.5), "13.0 cm");
        assert!((size.value(size.unit_of(9.5)) - 9.5).abs() < 1e-5);
        let rate = GeneInfo::logarithmic("r", "R", 0.25, 16.0).unit("Hz");
        assert!((rate.value(0.5) - 2.0).abs() < 1e-5);
        assert!((rate.unit_of(rate.value(0.3)) - 0.3).abs() < 1e-5);
        assert_eq!(size.parse("13 cm"), Ok(0.5));
        assert!(size
            .parse("30")
            .unwrap_err()
            .contains("from 6.0 to 20.0 cm"));
        assert_eq!(levels.parse("8"), Ok(levels.unit_of(8.0)));
        assert!(levels.parse("2.5").is_err());
        let shape = GeneInfo::choice("c", "C", &["disc", "square"]);
        assert_eq!(shape.value(shape.parse("square").unwrap()), 1.0);
        assert_eq!(shape.value(shape.parse("0").unwrap()), 0.0);
        let on = GeneInfo::toggle("t", "T");
        assert_eq!(on.value(on.parse("on").unwrap()), 1.0);
        assert_eq!(
            (on.display(0.2).as_str(), on.display(0.9).as_str()),
            ("off", "on")
        );
    }
}
