//! The evaluation of one phenotype: build it, hand it the gesture, step it
//! for the biological clock's duration at the fixed step, and read its raw
//! fitness terms and behaviour descriptor.
//!
//! This is the layer both sides of the process boundary share: the engine
//! asks for evaluations as [`Job`]s, a sandbox's child runs them with
//! [`evaluate`] and answers with [`Measured`], and a species loaded in this
//! process runs them the same way. It knows nothing of populations,
//! weights or the genetic algorithm.

use phenotype_api::Gesture;
use serde::{Deserialize, Serialize};

use crate::{Fault, Species};

/// The fixed simulation time step, seconds.
pub const STEP_DT: f32 = 1.0 / 60.0;

/// One evaluation a sandbox runs: exactly what [`evaluate`] takes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Job {
    /// The genome.
    pub genes: Vec<f32>,
    /// The phenotype's seed.
    pub seed: u64,
    /// How many fixed steps.
    pub steps: usize,
    /// The gesture, if any.
    pub gesture: Option<Gesture>,
}

/// What one evaluation measured: the raw fitness terms and, for species
/// that declare behaviour descriptors, where the behaviour lies (each in
/// `[0, 1]`; empty otherwise).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measured {
    /// Raw fitness terms, in manifest order.
    pub terms: Vec<f32>,
    /// Behaviour descriptor, in manifest order.
    pub descriptor: Vec<f32>,
}

impl Measured {
    /// These measurements if they have `terms` terms and `descriptors`
    /// descriptors, all finite (descriptors clamped into `[0, 1]`), as a
    /// phenotype in this process would; otherwise a fault.
    pub fn checked(mut self, terms: usize, descriptors: usize) -> Result<Self, Fault> {
        let bad = |problem: String| Fault::BadOutput {
            call: "fitness",
            problem,
        };
        if self.terms.len() != terms || self.descriptor.len() != descriptors {
            return Err(bad(format!(
                "the plugin's process measured {} terms and {} descriptors, the species declares \
                 {terms} and {descriptors}",
                self.terms.len(),
                self.descriptor.len()
            )));
        }
        if let Some(i) = self.terms.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!("term {i} is {}", self.terms[i])));
        }
        if self.descriptor.iter().any(|v| !v.is_finite()) {
            return Err(bad("a descriptor is not finite".into()));
        }
        for v in &mut self.descriptor {
            *v = v.clamp(0.0, 1.0);
        }
        Ok(self)
    }
}

/// Builds a phenotype, hands it the gesture (if any), steps it `steps` times
/// and returns its raw terms and descriptor.
pub fn evaluate(
    species: &Species,
    genes: &[f32],
    seed: u64,
    steps: usize,
    gesture: Option<&Gesture>,
) -> Result<Measured, Fault> {
    let mut phenotype = species.build_measured(genes, seed, steps as f32 * STEP_DT, STEP_DT)?;
    if let Some(g) = gesture {
        phenotype.set_gesture(g)?;
    }
    for _ in 0..steps {
        phenotype.step(STEP_DT)?;
    }
    let mut terms = vec![0.0; species.fitness_count()];
    phenotype.fitness(&mut terms)?;
    let descriptor = phenotype.descriptor()?;
    Ok(Measured { terms, descriptor })
}
