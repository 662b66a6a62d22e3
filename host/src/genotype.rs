//! The genotype library: populations of genomes, and genotype files.
//!
//! A genotype file is TOML:
//!
//! ```toml
//! format = 1
//! species = "tree"
//! species_version = "1.0.0"
//! generation = 20
//! genes = ["x", "y", "angle1", "angle2", "size", "levels", "length-ratio", "thickness"]
//!
//! [[individual]]
//! id = 431
//! parents = [402, 417]
//! generation = 20
//! fitness = 1.25
//! seed = "0x9e3779b97f4a7c15"
//! genes = [0.5, 0.25, 0.1, 0.9, 0.3, 0.6, 0.75, 0.2]
//!
//! # The fitness weights the population was scored with, when known: the
//! # species' own terms, and those of fitness plugins with the plugin named.
//! [[weight]]
//! term = "stay-in-frame"
//! weight = 2.0
//! plugin = "stay-in-frame"
//! plugin_version = "1.0.0"
//! ```
//!
//! Genes are listed by id, so a species may reorder its genes without breaking
//! saved files. `seed` (optional) is the phenotype seed the individual was
//! evaluated with, as 16 hexadecimal digits (a TOML integer cannot hold every
//! `u64`); a file without it still loads, its individuals taking the seed of
//! their place in the generation as before. Loading checks everything before anything changes; saving
//! writes a temporary file beside the target and renames it over, so a crash
//! never leaves half a file.

use std::{
    collections::{hash_map::Entry, HashMap},
    fmt, fs,
    io::{self, Write},
    path::{Path, PathBuf},
};

use phenotype_api::Manifest;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// The genotype file format this host writes and reads.
pub const FORMAT_VERSION: u32 = 1;

/// The largest population the host keeps for one species.
pub const MAX_POPULATION: usize = 10_000;

/// Individual ids stay below this (2^53, the largest range of whole numbers
/// every reader of a file represents exactly): a file may not use ids above
/// it, so that a population always has room for fresh ids and ids never
/// wrap around or repeat.
pub const MAX_ID: u64 = 1 << 53;

/// One genome and its history.
#[derive(Debug, Clone, PartialEq)]
pub struct Individual {
    /// Unique within its population's lineage.
    pub id: u64,
    /// Gene values in the species' order, each in `[0, 1]`.
    pub genes: Vec<f32>,
    /// Ids of the parents: none for a random individual, one for an asexual
    /// offspring, two for a crossover.
    pub parents: Vec<u64>,
    /// The generation it was born in.
    pub generation: u32,
    /// Its last fitness, if it has been evaluated or rated.
    pub fitness: Option<f32>,
    /// The phenotype seed it is built with, on screen, in evaluation and in
    /// exports alike: stamped by the engine when it takes its place in a
    /// generation ([`crate::engine::Engine::stamp_seeds`]) and kept from then
    /// on, so that sorting or moving it never changes what it replays.
    /// `None` until then (and in files from before seeds were saved): it
    /// then takes the seed of its place, `phenotype_seed(run, generation,
    /// index)`.
    pub seed: Option<u64>,
}

/// The population of one species.
#[derive(Debug, Clone, PartialEq)]
pub struct Population {
    /// The species id.
    pub species: String,
    /// The species version that last wrote it.
    pub species_version: String,
    /// Gene ids, in genome order.
    pub gene_ids: Vec<String>,
    /// The current generation number.
    pub generation: u32,
    /// The individuals.
    pub individuals: Vec<Individual>,
    /// The next fresh individual id.
    pub next_id: u64,
    /// The fitness weights it was last scored with (empty when unknown).
    pub weights: Vec<TermWeight>,
}

/// One fitness term's weight, as a genotype file records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermWeight {
    /// The term's id.
    pub term: String,
    /// Its weight.
    pub weight: f32,
    /// The fitness plugin it comes from (none for the species' own terms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plugin: Option<String>,
    /// That plugin's version.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plugin_version: Option<String>,
}

/// The weights of every term of `species` (its own, then its fitness
/// plugins'), for [`Population::weights`]; `weights` in the species' term
/// order.
pub fn term_weights(species: &crate::plugin::Species, weights: &[f32]) -> Vec<TermWeight> {
    species
        .manifest()
        .fitness
        .iter()
        .zip(weights)
        .enumerate()
        .map(|(i, (f, w))| {
            let plugin = species.term_plugin(i).map(|a| a.plugin.manifest());
            TermWeight {
                term: f.id.to_string(),
                weight: *w,
                plugin: plugin.map(|m| m.id.to_string()),
                plugin_version: plugin.map(|m| m.version.to_string()),
            }
        })
        .collect()
}

impl Population {
    /// `size` individuals with uniformly random genes.
    pub fn random(manifest: &Manifest, size: usize, rng: &mut impl Rng) -> Self {
        let n = manifest.genes.len();
        let individuals = (0..size as u64)
            .map(|id| Individual {
                id,
                genes: (0..n).map(|_| rng.random::<f32>()).collect(),
                parents: Vec::new(),
                generation: 0,
                fitness: None,
                seed: None,
            })
            .collect();
        Self {
            species: manifest.id.to_string(),
            species_version: manifest.version.to_string(),
            gene_ids: manifest.genes.iter().map(|g| g.id.to_string()).collect(),
            generation: 0,
            individuals,
            next_id: size as u64,
            weights: Vec::new(),
        }
    }

    /// Number of individuals.
    pub fn len(&self) -> usize {
        self.individuals.len()
    }

    /// True when the population has no individual.
    pub fn is_empty(&self) -> bool {
        self.individuals.is_empty()
    }

    /// Hands out a fresh individual id.
    pub fn fresh_id(&mut self) -> u64 {
        let id = self.next_id;
        // Files keep ids below MAX_ID, and no run makes 2^53 individuals.
        self.next_id = self.next_id.saturating_add(1);
        id
    }

    /// Orders the individuals fittest first by their last fitness, the
    /// unscored last, equals in their present order (a stable sort).
    pub fn sort_fittest_first(&mut self) {
        self.individuals
            .sort_by(|a, b| match (a.fitness, b.fitness) {
                (Some(x), Some(y)) => y.total_cmp(&x),
                (Some(_), None) => std::cmp::Ordering::Less,
                (None, Some(_)) => std::cmp::Ordering::Greater,
                (None, None) => std::cmp::Ordering::Equal,
            });
    }

    /// Replaces the individuals with a new generation.
    pub fn replace_generation(&mut self, offspring: Vec<Individual>) {
        self.generation += 1;
        self.individuals = offspring;
    }

    /// Fits the population to a new build of its species: genes are matched by
    /// id (values kept), genes the new build added get random values, genes
    /// it dropped are forgotten. Returns whether anything changed.
    pub fn adapt_to(&mut self, manifest: &Manifest, rng: &mut impl Rng) -> bool {
        let ids: Vec<String> = manifest.genes.iter().map(|g| g.id.to_string()).collect();
        self.species_version = manifest.version.to_string();
        if ids == self.gene_ids {
            return false;
        }
        let old: HashMap<&str, usize> = self
            .gene_ids
            .iter()
            .enumerate()
            .map(|(i, id)| (id.as_str(), i))
            .collect();
        for ind in &mut self.individuals {
            ind.genes = ids
                .iter()
                .map(|id| match old.get(id.as_str()) {
                    Some(&i) => ind.genes.get(i).copied().unwrap_or(0.5),
                    None => rng.random::<f32>(),
                })
                .collect();
            ind.fitness = None;
        }
        self.gene_ids = ids;
        true
    }

    /// Saves to `path` atomically (a temporary file beside it, then a rename).
    pub fn save(&self, path: &Path) -> Result<(), GenotypeError> {
        let text = self.to_toml();
        write_atomically(path, text.as_bytes()).map_err(|e| GenotypeError {
            path: path.to_path_buf(),
            problem: format!("cannot write the file: {e}"),
        })
    }

    /// The file's text.
    pub fn to_toml(&self) -> String {
        self.to_toml_with(None, &[])
    }

    /// The file's text as a quality-diversity archive: `info` in its
    /// `[archive]` table and `descriptors[i]` beside individual `i`. Any
    /// reader of genotype files reads it as a population of the elites.
    pub fn to_archive_toml(&self, info: ArchiveInfo, descriptors: &[Vec<f32>]) -> String {
        self.to_toml_with(Some(info), descriptors)
    }

    fn to_toml_with(&self, archive: Option<ArchiveInfo>, descriptors: &[Vec<f32>]) -> String {
        let file = FileRepr {
            archive,
            format: FORMAT_VERSION,
            species: self.species.clone(),
            species_version: self.species_version.clone(),
            generation: self.generation,
            next_id: Some(self.next_id),
            genes: self.gene_ids.clone(),
            weight: self.weights.clone(),
            individual: self
                .individuals
                .iter()
                .enumerate()
                .map(|(k, i)| IndividualRepr {
                    id: i.id,
                    parents: i.parents.clone(),
                    generation: i.generation,
                    fitness: i.fitness.map(short_f64),
                    seed: i.seed.map(|s| format!("{s:#018x}")),
                    genes: i.genes.iter().copied().map(short_f64).collect(),
                    descriptor: descriptors
                        .get(k)
                        .map(|d| d.iter().copied().map(short_f64).collect()),
                })
                .collect(),
        };
        // Serialising plain data to TOML cannot fail: every field is a string,
        // number or array of those.
        toml::to_string(&file).unwrap_or_default()
    }

    /// Loads a genotype file for the species of `manifest`, checking everything:
    /// the format, the species, the gene ids, every value. On any problem,
    /// nothing is returned and the error says what and where.
    pub fn load(path: &Path, manifest: &Manifest) -> Result<Self, GenotypeError> {
        let err = |problem: String| GenotypeError {
            path: path.to_path_buf(),
            problem,
        };
        let text = fs::read_to_string(path).map_err(|e| err(format!("cannot read it: {e}")))?;
        Self::from_toml(&text, manifest).map_err(err)
    }

    /// Parses and checks a genotype file's text (see [`Population::load`]).
    pub fn from_toml(text: &str, manifest: &Manifest) -> Result<Self, String> {
        let file: FileRepr =
            toml::from_str(text).map_err(|e| format!("not a valid genotype file: {e}"))?;
        if file.format != FORMAT_VERSION {
            return Err(format!(
                "format version {} is not supported (this cet reads version {FORMAT_VERSION})",
                file.format
            ));
        }
        if file.species != manifest.id.as_str() {
            return Err(format!(
                "it holds species `{}`, not `{}`",
                file.species, manifest.id
            ));
        }
        // Map each of the file's gene columns to the species' gene index.
        let n = manifest.genes.len();
        if file.genes.len() != n {
            return Err(format!(
                "it lists {} genes, species `{}` has {n}",
                file.genes.len(),
                manifest.id
            ));
        }
        let mut column_of = vec![usize::MAX; n];
        for (col, id) in file.genes.iter().enumerate() {
            let Some(i) = manifest.gene_index(id) else {
                return Err(format!(
                    "gene `{id}` (column {}) is not a gene of species `{}`",
                    col + 1,
                    manifest.id
                ));
            };
            if column_of[i] != usize::MAX {
                return Err(format!("gene `{id}` is listed twice"));
            }
            column_of[i] = col;
        }
        if file.individual.is_empty() {
            return Err("it holds no individual".into());
        }
        if file.individual.len() > MAX_POPULATION {
            return Err(format!(
                "it holds {} individuals, more than the {MAX_POPULATION} a population may have",
                file.individual.len()
            ));
        }
        let mut individuals = Vec::with_capacity(file.individual.len());
        let mut ids = HashMap::new();
        for (k, ind) in file.individual.iter().enumerate() {
            let at = format!("individual {} (id {})", k + 1, ind.id);
            if ind.id >= MAX_ID {
                return Err(format!(
                    "{at}: ids must be below {MAX_ID}, so that fresh ones never run out"
                ));
            }
            if let Some(first) = ids.insert(ind.id, k) {
                return Err(format!(
                    "{at}: id {} is also used by individual {}",
                    ind.id,
                    first + 1
                ));
            }
            if ind.genes.len() != n {
                return Err(format!(
                    "{at}: {} gene values, expected {n}",
                    ind.genes.len()
                ));
            }
            let mut genes = vec![0.0f32; n];
            for (i, slot) in genes.iter_mut().enumerate() {
                let col = column_of[i];
                let v = ind.genes[col];
                if !v.is_finite() || !(0.0..=1.0).contains(&v) {
                    return Err(format!(
                        "{at}: gene `{}` is {v}, expected a number in [0, 1]",
                        file.genes[col]
                    ));
                }
                *slot = v as f32;
            }
            if ind.parents.len() > 2 {
                return Err(format!("{at}: {} parents, at most 2", ind.parents.len()));
            }
            let fitness = match ind.fitness {
                Some(f) if !f.is_finite() => {
                    return Err(format!("{at}: fitness is {f}, expected a finite number"))
                }
                f => f.map(|f| f as f32),
            };
            let seed = match &ind.seed {
                None => None,
                Some(text) => Some(parse_seed(text).ok_or_else(|| {
                    format!("{at}: seed is \"{text}\", expected 0x and up to 16 hexadecimal digits")
                })?),
            };
            individuals.push(Individual {
                id: ind.id,
                genes,
                parents: ind.parents.clone(),
                generation: ind.generation,
                fitness,
                seed,
            });
        }
        let max_id = individuals.iter().map(|i| i.id).max().unwrap_or(0);
        let next_id = file.next_id.unwrap_or(0).max(max_id + 1);
        if next_id >= MAX_ID {
            return Err(format!("next_id {next_id} must be below {MAX_ID}"));
        }
        Ok(Self {
            species: file.species,
            species_version: manifest.version.to_string(),
            gene_ids: manifest.genes.iter().map(|g| g.id.to_string()).collect(),
            generation: file.generation,
            individuals,
            next_id,
            weights: file.weight,
        })
    }
}

/// A genotype file that could not be read or written: which file, and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GenotypeError {
    /// The file.
    pub path: PathBuf,
    /// What was wrong, and where in the file.
    pub problem: String,
}

impl fmt::Display for GenotypeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.problem)
    }
}

impl std::error::Error for GenotypeError {}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRepr {
    format: u32,
    species: String,
    species_version: String,
    #[serde(default)]
    generation: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    next_id: Option<u64>,
    genes: Vec<String>,
    /// Present in a quality-diversity archive (`cet explore --out`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    archive: Option<ArchiveInfo>,
    #[serde(default)]
    individual: Vec<IndividualRepr>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    weight: Vec<TermWeight>,
}

/// What a quality-diversity archive adds to a genotype file: its grid. Its
/// individuals are the elites, best first, each with its `descriptor`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArchiveInfo {
    /// The behaviour descriptors the grid spans, by id.
    pub descriptors: Vec<String>,
    /// Cells along each descriptor's axis.
    pub cells_per_axis: u32,
    /// Evaluations the run made.
    pub evaluations: u64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct IndividualRepr {
    id: u64,
    #[serde(default)]
    parents: Vec<u64>,
    #[serde(default)]
    generation: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    fitness: Option<f64>,
    /// The phenotype seed, `0x` and hexadecimal digits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    seed: Option<String>,
    genes: Vec<f64>,
    /// An archive elite's behaviour descriptor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    descriptor: Option<Vec<f64>>,
}

/// A seed as files write it: `0x` and 1 to 16 hexadecimal digits.
fn parse_seed(text: &str) -> Option<u64> {
    let digits = text.strip_prefix("0x")?;
    if digits.is_empty() || digits.len() > 16 {
        return None;
    }
    u64::from_str_radix(digits, 16).ok()
}

/// The `f64` whose shortest text is the `f32`'s shortest text ("0.1", not
/// "0.10000000149011612"); it converts back to the same `f32`.
fn short_f64(v: f32) -> f64 {
    format!("{v}").parse().unwrap_or(v as f64)
}

/// Writes `bytes` to a temporary file in `path`'s folder, syncs it, and
/// renames it over `path`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".tmp{}", std::process::id()));
    let tmp = dir.join(tmp_name);
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// The random population a species gets after `resets` resets in the run
/// seeded `run_seed`: independent of the order species are used in.
fn fresh_population(run_seed: u64, manifest: &Manifest, size: usize, resets: u64) -> Population {
    let stream = crate::seed::hash_text(&manifest.id) ^ resets.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut rng = crate::seed::rng(run_seed, crate::seed::Stream::Init, stream);
    Population::random(manifest, size, &mut rng)
}

/// Every species' population, kept for the whole run: switching species and
/// back finds the population as it was.
#[derive(Debug, Default, Clone)]
pub struct Library {
    run_seed: u64,
    populations: HashMap<String, Population>,
    resets: HashMap<String, u64>,
}

impl Library {
    /// An empty library whose random populations derive from `run_seed`.
    pub fn new(run_seed: u64) -> Self {
        Self {
            run_seed,
            populations: HashMap::new(),
            resets: HashMap::new(),
        }
    }

    /// Replaces a species' population with new random genes (`size`
    /// individuals); each reset gives different genes, reproducibly.
    pub fn reset(&mut self, manifest: &Manifest, size: usize) -> &mut Population {
        let count = self.resets.entry(manifest.id.to_string()).or_insert(0);
        *count += 1;
        let fresh = fresh_population(self.run_seed, manifest, size, *count);
        match self.populations.entry(manifest.id.to_string()) {
            Entry::Occupied(mut e) => {
                e.insert(fresh);
                e.into_mut()
            }
            Entry::Vacant(v) => v.insert(fresh),
        }
    }

    /// The population of a species, mutably, if it has one yet.
    pub fn get_mut(&mut self, species: &str) -> Option<&mut Population> {
        self.populations.get_mut(species)
    }

    /// The population of `manifest`'s species, made random (`size`
    /// individuals) the first time it is asked for. Its genes depend only on
    /// the run seed and the species id, not on which species came first.
    pub fn population(&mut self, manifest: &Manifest, size: usize) -> &mut Population {
        let seed = self.run_seed;
        self.populations
            .entry(manifest.id.to_string())
            .or_insert_with(|| fresh_population(seed, manifest, size, 0))
    }

    /// The population of a species, if it has one yet.
    pub fn get(&self, species: &str) -> Option<&Population> {
        self.populations.get(species)
    }

    /// Fits a species' population (if it has one) to a new build.
    pub fn adapt(&mut self, manifest: &Manifest) -> bool {
        let seed = self.run_seed;
        match self.populations.get_mut(manifest.id.as_str()) {
            Some(pop) => {
                let stream = crate::seed::hash_text(&manifest.version) ^ pop.generation as u64;
                let mut rng = crate::seed::rng(seed, crate::seed::Stream::Init, stream);
                pop.adapt_to(manifest, &mut rng)
            }
            None => false,
        }
    }

    /// Replaces a species' population.
    pub fn set(&mut self, population: Population) {
        self.populations
            .insert(population.species.clone(), population);
    }

    /// Loads a genotype file as the population of `manifest`'s species. On any
    /// error the library is left exactly as it was.
    pub fn load_file(&mut self, path: &Path, manifest: &Manifest) -> Result<(), GenotypeError> {
        let population = Population::load(path, manifest)?;
        self.set(population);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn manifest() -> Manifest {
        Manifest::new("s", "S", "1.0.0")
            .gene(phenotype_api::GeneInfo::real("a", "A", 0.0, 1.0))
            .gene(phenotype_api::GeneInfo::real("b", "B", 0.0, 1.0))
            .gene(phenotype_api::GeneInfo::real("c", "C", 0.0, 1.0))
    }

    fn population() -> Population {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut p = Population::random(&manifest(), 5, &mut rng);
        p.individuals[1].parents = vec![0];
        p.individuals[2].parents = vec![0, 1];
        p.individuals[2].fitness = Some(0.75);
        p
    }

    #[test]
    fn toml_round_trips_exactly() {
        let p = population();
        let back = Population::from_toml(&p.to_toml(), &manifest()).unwrap();
        assert_eq!(back, p);
    }

    #[test]
    fn seeds_round_trip_and_files_without_them_still_load() {
        let mut p = population();
        p.individuals[0].seed = Some(u64::MAX);
        p.individuals[3].seed = Some(0x2a);
        let text = p.to_toml();
        assert!(text.contains("seed = \"0xffffffffffffffff\""), "{text}");
        assert_eq!(Population::from_toml(&text, &manifest()).unwrap(), p);
        // An older file: no seeds at all.
        let old: String = text
            .lines()
            .filter(|l| !l.starts_with("seed"))
            .collect::<Vec<_>>()
            .join("\n");
        let back = Population::from_toml(&old, &manifest()).unwrap();
        assert!(back.individuals.iter().all(|i| i.seed.is_none()));
        // A seed that is not one names the individual and the field.
        let bad = text.replace("\"0x000000000000002a\"", "\"42\"");
        let err = Population::from_toml(&bad, &manifest()).unwrap_err();
        assert!(err.to_string().contains("seed is \"42\""), "{err}");
    }

    #[test]
    fn short_floats_round_trip_for_many_values() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..200_000 {
            let v: f32 = rng.random();
            assert_eq!(short_f64(v) as f32, v, "{v}");
        }
    }

    #[test]
    fn reordered_gene_columns_are_mapped_by_id() {
        let p = population();
        let text = p.to_toml().replace(
            "genes = [\"a\", \"b\", \"c\"]",
            "genes = [\"c\", \"a\", \"b\"]",
        );
        let back = Population::from_toml(&text, &manifest()).unwrap();
        let g = &p.individuals[0].genes;
        assert_eq!(back.individuals[0].genes, vec![g[1], g[2], g[0]]);
    }

    #[test]
    fn the_library_keeps_each_species_population_independent_of_order() {
        let a = manifest();
        let b =
            Manifest::new("t", "T", "1").gene(phenotype_api::GeneInfo::real("x", "X", 0.0, 1.0));
        let mut one = Library::new(4);
        let pa = one.population(&a, 5).clone();
        one.population(&b, 3);
        // Asking again returns the same population, not a new random one.
        assert_eq!(one.population(&a, 9), &pa);
        let mut two = Library::new(4);
        two.population(&b, 3);
        assert_eq!(two.population(&a, 5), &pa);
        assert_ne!(Library::new(5).population(&a, 5), &pa);
    }

    #[test]
    fn each_kind_of_bad_file_is_named() {
        let good = population().to_toml();
        let cases = [
            ("not toml at all [[[", "not a valid genotype file"),
            (
                &good.replace("format = 1", "format = 9"),
                "format version 9",
            ),
            (
                &good.replace("species = \"s\"", "species = \"t\""),
                "species `t`",
            ),
            (&good.replace("\"c\"]", "\"d\"]"), "gene `d`"),
            (&good.replace("\"b\", \"c\"]", "\"b\"]"), "lists 2 genes"),
            (
                &good.replacen("id = 0", "id = 9223372036854775807", 1),
                "ids must be below 9007199254740992",
            ),
        ];
        for (text, expected) in cases {
            let e = Population::from_toml(text, &manifest()).unwrap_err();
            assert!(e.contains(expected), "{e:?} should mention {expected:?}");
        }
    }
}
