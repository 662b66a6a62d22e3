//! A loaded species and its phenotypes, seen from the host: every call into the
//! plugin goes through here, and every value that comes back is checked.

use std::{fmt, path::PathBuf};

use abi_stable::std_types::{RResult, RSlice, RSliceMut};
use phenotype_api::{
    abi::PhenotypeBox, abi::SpeciesModuleRef, DrawList, Gesture, Manifest, Point3,
};

use super::output::{cap_draw_list, check_draw_list, DrawLimits};

/// Where a species came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// Loaded from this shared library.
    File(PathBuf),
    /// Linked into the host binary (benchmarks, tests).
    Static(&'static str),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::File(p) => write!(f, "{}", p.display()),
            Origin::Static(name) => write!(f, "<linked {name}>"),
        }
    }
}

/// Something a plugin did wrong in one call: an error it returned, a panic it
/// caught, or an output the host refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Fault {
    /// The plugin returned an error (a caught panic included) from `call`.
    #[error("{}", plugin_message(call, message))]
    Plugin {
        /// The entry point: build, step, draw, fitness or head.
        call: &'static str,
        /// The plugin's message.
        message: String,
    },
    /// The plugin returned a value the host does not accept.
    #[error("{call} returned bad output: {problem}")]
    BadOutput {
        /// The entry point.
        call: &'static str,
        /// What was wrong.
        problem: String,
    },
}

/// The SDK's messages already start with the call ("step panicked: ...");
/// other plugins' may not.
fn plugin_message(call: &str, message: &str) -> String {
    if message.starts_with(call) {
        message.to_owned()
    } else {
        format!("{call}: {message}")
    }
}

fn plugin_result<T>(
    call: &'static str,
    r: RResult<T, abi_stable::std_types::RString>,
) -> Result<T, Fault> {
    match r {
        RResult::ROk(v) => Ok(v),
        RResult::RErr(e) => Err(Fault::Plugin {
            call,
            message: e.into_string(),
        }),
    }
}

/// A species whose manifest has been read and validated.
pub struct Species {
    manifest: Manifest,
    module: SpeciesModuleRef,
    origin: Origin,
}

impl fmt::Debug for Species {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Species")
            .field("id", &self.manifest.id.as_str())
            .field("origin", &self.origin)
            .finish()
    }
}

impl Species {
    /// Reads and validates the manifest of a root module. The error is a
    /// sentence for the user (the caller adds the file name).
    pub fn from_module(module: SpeciesModuleRef, origin: Origin) -> Result<Self, String> {
        let manifest = match (module.manifest())() {
            RResult::ROk(m) => m,
            RResult::RErr(e) => return Err(format!("its manifest call failed: {e}")),
        };
        manifest
            .validate()
            .map_err(|e| format!("invalid manifest: {e}"))?;
        Ok(Self {
            manifest,
            module,
            origin,
        })
    }

    /// The species' validated manifest.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// The species id.
    pub fn id(&self) -> &str {
        &self.manifest.id
    }

    /// Where the species was loaded from.
    pub fn origin(&self) -> &Origin {
        &self.origin
    }

    /// Number of genes per genome.
    pub fn gene_count(&self) -> usize {
        self.manifest.genes.len()
    }

    /// Number of fitness terms a phenotype reports.
    pub fn fitness_count(&self) -> usize {
        self.manifest.fitness.len()
    }

    /// Builds a phenotype. `genes` must have [`Self::gene_count`] values in
    /// `[0, 1]`; the host's genotype library guarantees it, and this checks it
    /// again so no caller can hand a plugin garbage.
    pub fn build(&self, genes: &[f32], seed: u64) -> Result<Phenotype, Fault> {
        if genes.len() != self.gene_count() {
            return Err(Fault::BadOutput {
                call: "build",
                problem: format!(
                    "the host offered {} genes, the species declares {}",
                    genes.len(),
                    self.gene_count()
                ),
            });
        }
        if let Some(i) = genes.iter().position(|g| !(0.0..=1.0).contains(g)) {
            return Err(Fault::BadOutput {
                call: "build",
                problem: format!("gene {i} is {} (outside [0, 1])", genes[i]),
            });
        }
        let inner = plugin_result(
            "build",
            (self.module.build())(RSlice::from_slice(genes), seed),
        )?;
        Ok(Phenotype {
            inner,
            fitness_count: self.fitness_count(),
        })
    }
}

/// One live phenotype of a loaded species.
pub struct Phenotype {
    inner: PhenotypeBox,
    fitness_count: usize,
}

impl Phenotype {
    /// Advances by `dt` seconds.
    pub fn step(&mut self, dt: f32) -> Result<(), Fault> {
        plugin_result("step", self.inner.step(dt))
    }

    /// Draws into `out` (cleared first) and checks the result: every point and
    /// size finite, every range inside the list. A frame over `limits` is
    /// capped; the warning comes back as `Ok(Some(..))`.
    pub fn draw(&self, out: &mut DrawList, limits: &DrawLimits) -> Result<Option<String>, Fault> {
        out.clear();
        plugin_result("draw", self.inner.draw(out))?;
        let warning = cap_draw_list(out, limits);
        check_draw_list(out).map_err(|problem| Fault::BadOutput {
            call: "draw",
            problem,
        })?;
        Ok(warning)
    }

    /// Writes the raw fitness terms into `out` (one per declared function) and
    /// checks that each is finite.
    pub fn fitness(&self, out: &mut [f32]) -> Result<(), Fault> {
        if out.len() != self.fitness_count {
            return Err(Fault::BadOutput {
                call: "fitness",
                problem: format!(
                    "the host asked for {} terms, the species declares {}",
                    out.len(),
                    self.fitness_count
                ),
            });
        }
        out.fill(0.0);
        plugin_result(
            "fitness",
            self.inner.fitness(RSliceMut::from_mut_slice(out)),
        )?;
        if let Some(i) = out.iter().position(|v| !v.is_finite()) {
            return Err(Fault::BadOutput {
                call: "fitness",
                problem: format!("term {i} is {}", out[i]),
            });
        }
        Ok(())
    }

    /// Hands the phenotype the user's gesture.
    pub fn set_gesture(&mut self, gesture: &Gesture) -> Result<(), Fault> {
        plugin_result("set_gesture", self.inner.set_gesture(gesture))
    }

    /// The tracked point, if the phenotype has one; a non-finite point is a fault.
    pub fn head(&self) -> Result<Option<Point3>, Fault> {
        let p = plugin_result("head", self.inner.head())?.into_option();
        match p {
            Some(p) if !p.is_finite() => Err(Fault::BadOutput {
                call: "head",
                problem: format!("the point {p:?} is not finite"),
            }),
            other => Ok(other),
        }
    }
}
