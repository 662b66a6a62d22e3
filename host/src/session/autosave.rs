//! The session on disk: every species' population, settings, ratings,
//! gesture and fitness history, and the species shown, saved continually so
//! that quitting (or a crash, or `kill -9`) loses at most the last seconds.
//!
//! The folder (by default `$XDG_DATA_HOME/cet/session`, that is
//! `~/.local/share/cet/session`) holds one genotype file per species
//! (`<id>.toml`, the format `cet evolve --init` reads), a gesture file per
//! species that has one (`<id>-gesture.toml`, the format of `cet evolve
//! --gesture`), and `session.toml` with the rest. Every file is written
//! atomically, and only when its text changed.
//!
//! A species' earlier generations (the History panel's, and what family
//! trees reach) go in `<id>-history/`, one genotype file per generation
//! numbered in the order they were kept (`00000042.toml`): each is written
//! once, when it joins the history, and a generation History thins out
//! loses its file, so saving them costs one file per generation, never the
//! whole history. Each species' favourites are `<id>-favourites.toml`.

use std::{
    collections::{BTreeMap, HashMap},
    fs,
    path::{Path, PathBuf},
};

use serde::{Deserialize, Serialize};

use phenotype_api::Manifest;

use crate::{
    engine::Stats,
    genotype::{write_atomically, Population},
};

/// The session file's format version.
pub const FORMAT: u32 = 1;

/// The default folder: `$XDG_DATA_HOME/cet/session`, else
/// `~/.local/share/cet/session`; `None` when neither variable is set.
pub fn default_folder() -> Option<PathBuf> {
    let data = std::env::var_os("XDG_DATA_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))?;
    Some(data.join("cet").join("session"))
}

/// `session.toml`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SessionFile {
    /// [`FORMAT`].
    pub format: u32,
    /// The species shown.
    pub shown: Option<String>,
    /// Per species visited, by id.
    #[serde(default)]
    pub species: BTreeMap<String, SpeciesEntry>,
    /// The folder the last export went to (where the next one starts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub export_folder: Option<PathBuf>,
    /// Where individuals brought back by hand came from, by species and id
    /// ("from Explore (...)", "back from generation 12").
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub origins: BTreeMap<String, BTreeMap<String, String>>,
    /// Which library entry individuals descend from, by species and id
    /// (what a publish names as its parent).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub library_links: BTreeMap<String, BTreeMap<String, String>>,
}

/// What a session keeps of one species besides its population and gesture.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SpeciesEntry {
    /// Individuals per generation.
    pub population_size: usize,
    /// Offspring bred per generation, of which the fittest are kept
    /// (missing from sessions saved before there was a choice: the
    /// default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offspring: Option<usize>,
    /// Per-gene mutation probability.
    pub mutation_rate: f32,
    /// The biological clock, seconds.
    pub duration: f32,
    /// Weight of interactive fitness.
    pub user_weight: f32,
    /// Fitness weights by fitness id.
    #[serde(default)]
    pub weights: BTreeMap<String, f32>,
    /// Interactive fitness per individual, in population order.
    #[serde(default)]
    pub ratings: Vec<f32>,
    /// The fitness graph.
    #[serde(default)]
    pub history: Vec<Stats>,
    /// The numbers of the saved earlier generations that hold the user's
    /// work (History never thins them out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kept_history: Vec<u64>,
}

/// Everything one save writes: file name (in the folder) to its text, or to
/// `None` for a file that must not exist (a gesture the user cleared).
pub type Snapshot = BTreeMap<String, Option<String>>;

/// The session folder and what was last written to it.
#[derive(Debug)]
pub struct Store {
    folder: PathBuf,
    written: HashMap<String, String>,
}

impl Store {
    /// A store writing into `folder` (created on the first save).
    pub fn new(folder: PathBuf) -> Self {
        Self {
            folder,
            written: HashMap::new(),
        }
    }

    /// The folder.
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    /// Where the file `name` lives.
    pub fn path(&self, name: &str) -> PathBuf {
        self.folder.join(name)
    }

    /// Reads `session.toml`; `Ok(None)` when there is none yet.
    pub fn read(&self) -> Result<Option<SessionFile>, String> {
        let path = self.path("session.toml");
        let text = match fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(format!("{}: cannot read it: {e}", path.display())),
        };
        let file: SessionFile =
            toml::from_str(&text).map_err(|e| format!("{}: {}", path.display(), e.message()))?;
        if file.format != FORMAT {
            return Err(format!(
                "{}: session format {} is not the {FORMAT} this cet reads",
                path.display(),
                file.format
            ));
        }
        Ok(Some(file))
    }

    /// Writes every file of `snapshot` whose text changed since the last
    /// write, atomically, and removes the files it says must not exist.
    /// Returns how many files were written or removed.
    pub fn write(&mut self, snapshot: &Snapshot) -> Result<usize, String> {
        let mut count = 0;
        let changed: Vec<(&String, &String)> = snapshot
            .iter()
            .filter_map(|(name, text)| text.as_ref().map(|t| (name, t)))
            .filter(|(name, text)| self.written.get(*name) != Some(*text))
            .collect();
        if !changed.is_empty() {
            fs::create_dir_all(&self.folder)
                .map_err(|e| format!("{}: cannot create it: {e}", self.folder.display()))?;
        }
        // Populations first, the session file last: a crash in between
        // leaves a session file that names only files already written.
        let (session, files): (Vec<_>, Vec<_>) = changed
            .into_iter()
            .partition(|(n, _)| n.as_str() == "session.toml");
        for (name, text) in files.into_iter().chain(session) {
            let path = self.path(name);
            write_atomically(&path, text.as_bytes())
                .map_err(|e| format!("{}: cannot write it: {e}", path.display()))?;
            self.written.insert(name.clone(), text.clone());
            count += 1;
        }
        for (name, _) in snapshot.iter().filter(|(_, t)| t.is_none()) {
            let path = self.path(name);
            if path.exists() && fs::remove_file(&path).is_ok() {
                count += 1;
            }
            self.written.remove(name);
        }
        Ok(count)
    }
}

impl Store {
    /// The folder of `species`' earlier generations.
    pub fn past_folder(&self, species: &str) -> PathBuf {
        self.folder.join(format!("{species}-history"))
    }

    /// Writes `population` as `species`' earlier generation number `number`.
    pub fn write_past(
        &self,
        species: &str,
        number: u64,
        population: &Population,
    ) -> Result<(), String> {
        let folder = self.past_folder(species);
        fs::create_dir_all(&folder)
            .map_err(|e| format!("{}: cannot create it: {e}", folder.display()))?;
        let path = folder.join(format!("{number:08}.toml"));
        write_atomically(&path, population.to_toml().as_bytes())
            .map_err(|e| format!("{}: cannot write it: {e}", path.display()))
    }

    /// Removes `species`' earlier generation number `number`, if saved.
    pub fn remove_past(&self, species: &str, number: u64) {
        let path = self.past_folder(species).join(format!("{number:08}.toml"));
        let _ = fs::remove_file(path);
    }

    /// `species`' saved earlier generations, oldest first, with their
    /// numbers, and one message per file that does not read as a population
    /// of `manifest` (it is left out).
    pub fn read_past(
        &self,
        species: &str,
        manifest: &Manifest,
    ) -> (Vec<(u64, Population)>, Vec<String>) {
        let mut kept = Vec::new();
        let mut problems = Vec::new();
        let mut files = numbered(&self.past_folder(species));
        files.sort();
        for (number, path) in files {
            match Population::load(&path, manifest) {
                Ok(p) => kept.push((number, p)),
                Err(e) => problems.push(e.to_string()),
            }
        }
        (kept, problems)
    }

    /// Removes the saved earlier generations of every species but those
    /// in `keep` (a fresh session replaces the old one).
    pub fn clear_past_except(&self, keep: &[String]) {
        let Ok(entries) = fs::read_dir(&self.folder) else {
            return;
        };
        for e in entries.flatten() {
            let name = e.file_name();
            let name = name.to_string_lossy();
            let Some(species) = name.strip_suffix("-history") else {
                continue;
            };
            if !keep.iter().any(|k| k == species) && e.path().is_dir() {
                let _ = fs::remove_dir_all(e.path());
            }
        }
    }
}

/// The numbered generation files in `folder` (none if it does not exist).
fn numbered(folder: &Path) -> Vec<(u64, PathBuf)> {
    let Ok(entries) = fs::read_dir(folder) else {
        return Vec::new();
    };
    entries
        .flatten()
        .filter_map(|e| {
            let path = e.path();
            let stem = path.file_stem()?.to_str()?;
            let number = stem.parse::<u64>().ok()?;
            (path.extension()? == "toml").then_some((number, path))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_changed_files_are_written_and_cleared_ones_removed() {
        let dir = tempfile::tempdir().expect("a scratch folder");
        let mut store = Store::new(dir.path().join("session"));
        let mut snap = Snapshot::new();
        snap.insert("a.toml".into(), Some("one".into()));
        snap.insert("a-gesture.toml".into(), Some("stroke".into()));
        snap.insert("session.toml".into(), Some("format = 1\n".into()));
        assert_eq!(store.write(&snap), Ok(3));
        assert_eq!(store.write(&snap), Ok(0), "nothing changed");
        snap.insert("a.toml".into(), Some("two".into()));
        snap.insert("a-gesture.toml".into(), None);
        assert_eq!(store.write(&snap), Ok(2));
        assert_eq!(
            fs::read_to_string(store.path("a.toml")).ok().as_deref(),
            Some("two")
        );
        assert!(!store.path("a-gesture.toml").exists());
        assert_eq!(
            store.read(),
            Ok(Some(SessionFile {
                format: 1,
                ..Default::default()
            }))
        );
    }

    #[test]
    fn a_session_file_of_another_format_is_refused_by_name() {
        let dir = tempfile::tempdir().expect("a scratch folder");
        let store = Store::new(dir.path().to_path_buf());
        fs::write(store.path("session.toml"), "format = 7\n").expect("written");
        let e = store.read().unwrap_err();
        assert!(e.contains("session.toml") && e.contains("format 7"), "{e}");
    }

    #[test]
    fn earlier_generations_are_one_file_each_and_thinned_ones_go() {
        let dir = tempfile::tempdir().expect("a scratch folder");
        let store = Store::new(dir.path().join("session"));
        let manifest =
            Manifest::new("s", "S", "1").gene(phenotype_api::GeneInfo::real("x", "X", 0.0, 1.0));
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(5);
        let generations: Vec<Population> = (0..5)
            .map(|g| {
                let mut p = Population::random(&manifest, 3, &mut rng);
                p.generation = g;
                p
            })
            .collect();
        for (n, p) in generations.iter().enumerate() {
            assert_eq!(store.write_past("s", n as u64, p), Ok(()));
        }
        store.remove_past("s", 0);
        store.remove_past("s", 1);
        store.remove_past("s", 1);
        let (kept, problems) = store.read_past("s", &manifest);
        assert!(problems.is_empty(), "{problems:?}");
        let numbers: Vec<u64> = kept.iter().map(|(n, _)| *n).collect();
        assert_eq!(numbers, vec![2, 3, 4]);
        assert_eq!(kept[0].1, generations[2]);
        // A damaged file is left out, and named.
        let bad = store.past_folder("s").join("00000003.toml");
        fs::write(&bad, "not a population").expect("written");
        let (kept, problems) = store.read_past("s", &manifest);
        assert_eq!(kept.len(), 2);
        assert_eq!(problems.len(), 1);
        assert!(problems[0].contains("00000003.toml"), "{problems:?}");
        store.clear_past_except(&["s".to_owned()]);
        assert!(store.past_folder("s").exists());
        store.clear_past_except(&[]);
        assert!(!store.past_folder("s").exists());
    }
}
