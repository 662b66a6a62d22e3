//! `cet evolve --log`: one CSV row per generation, `generation,mean,best`,
//! the mean of each raw term (`mean_<fitness id>`), the mean novelty when
//! novelty is weighted, then the best individual's own terms
//! (`best_<fitness id>`). A statistic of no individual (every evaluation
//! faulted) is an empty cell, never NaN.

use std::{
    fmt::Write as _,
    fs,
    io::{self, Write},
    path::{Path, PathBuf},
};

use phenotype_api::Manifest;

use crate::{engine::Stats, explore::novelty};

/// An open log file.
pub(super) struct CsvLog {
    path: PathBuf,
    out: io::BufWriter<fs::File>,
    novelty: bool,
}

impl CsvLog {
    /// Creates `path` and writes the header for `manifest`'s terms, with a
    /// novelty column when `novelty` is weighted.
    pub(super) fn create(path: &Path, manifest: &Manifest, novelty: bool) -> Result<Self, String> {
        let file = fs::File::create(path)
            .map_err(|e| format!("{}: cannot create the log: {e}", path.display()))?;
        let mut log = Self {
            path: path.to_path_buf(),
            out: io::BufWriter::new(file),
            novelty,
        };
        let mut header = "generation,mean,best".to_owned();
        for f in manifest.fitness.iter() {
            let _ = write!(header, ",mean_{}", f.id);
        }
        if novelty {
            let _ = write!(header, ",mean_{}", novelty::ID);
        }
        for f in manifest.fitness.iter() {
            let _ = write!(header, ",best_{}", f.id);
        }
        log.line(&header)?;
        Ok(log)
    }

    /// The row of one generation.
    pub(super) fn row(&mut self, stats: &Stats, mean_novelty: Option<f32>) -> Result<(), String> {
        let cell = |v: f32| {
            if v.is_finite() {
                v.to_string()
            } else {
                String::new()
            }
        };
        let mut row = format!(
            "{},{},{}",
            stats.generation,
            cell(stats.mean),
            cell(stats.best)
        );
        for t in &stats.mean_terms {
            let _ = write!(row, ",{}", cell(*t));
        }
        if self.novelty {
            let _ = write!(row, ",{}", mean_novelty.map_or(String::new(), cell));
        }
        for t in &stats.best_terms {
            let _ = write!(row, ",{}", cell(*t));
        }
        self.line(&row)
    }

    /// Writes what is buffered.
    pub(super) fn finish(mut self) -> Result<(), String> {
        self.out
            .flush()
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }

    fn line(&mut self, text: &str) -> Result<(), String> {
        writeln!(self.out, "{text}").map_err(|e| format!("{}: {e}", self.path.display()))
    }
}
