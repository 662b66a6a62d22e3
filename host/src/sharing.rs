//! Characters to and from the team library ([`crate::library`]): what an
//! entry records of an individual (its genes, lineage, replay and a
//! thumbnail), the replay check when one comes back, and an entry as an
//! individual again. `cet library` and the window's Library panel both
//! work through here, so an entry published from either reads the same.

use std::{fmt::Write as _, sync::Arc};

use crate::{
    genotype::Individual,
    library::{Entry, Lineage, NewEntry, PluginRef, Record, Replay, Thumbnail},
    plugin::{Species, STEP_DT},
};

/// Who is using the library: `given` (`--author`), else the OS user.
pub fn member(given: Option<&str>) -> String {
    given
        .map(str::to_owned)
        .or_else(|| std::env::var("USER").ok())
        .or_else(|| std::env::var("LOGNAME").ok())
        .filter(|s| !s.trim().is_empty())
        .unwrap_or_else(|| "unknown".to_owned())
}

/// One individual about to be published, as it was scored (owned, so
/// that the window can hand it to the library's thread).
pub struct Publication {
    /// Its species.
    pub species: Arc<Species>,
    /// The individual.
    pub individual: Individual,
    /// The phenotype seed it was evaluated with.
    pub seed: u64,
    /// Seconds of the clock it is scored over.
    pub duration: f32,
    /// The weights it was scored under, by term id.
    pub weights: Vec<(String, f32)>,
    /// The gesture it was scored against, as a gesture file's text.
    pub gesture: Option<String>,
    /// A thumbnail to use instead of rendering one (validated).
    pub thumbnail: Option<Thumbnail>,
}

/// What a person says of an entry they publish.
#[derive(Debug, Clone, Default)]
pub struct Words {
    /// The title (not empty).
    pub title: String,
    /// Who publishes it.
    pub author: String,
    /// Its tags.
    pub tags: Vec<String>,
    /// Free notes.
    pub notes: String,
    /// The library entry it was branched from, if any.
    pub parent: Option<String>,
}

/// The entry for `p`: the individual is evaluated here with every fitness
/// plugin measuring (as the replay check will), and its thumbnail rendered
/// by `export` unless one is given.
pub fn new_entry(p: &Publication, words: Words) -> Result<NewEntry, String> {
    let manifest = p.species.manifest();
    check_clock(p.duration)?;
    let replay = Replay {
        terms: Vec::new(),
        seed: p.seed,
        duration: p.duration,
        weights: p.weights.clone(),
        gesture: p.gesture.clone(),
        fitness_plugins: p
            .species
            .fitness_plugins()
            .iter()
            .map(|a| PluginRef {
                id: a.plugin.id().to_owned(),
                version: a.plugin.manifest().version.to_string(),
                settings: a.settings.clone(),
            })
            .collect(),
    };
    let ind = &p.individual;
    let terms = evaluate(&p.species, &ind.genes, &replay)?;
    let thumbnail = match &p.thumbnail {
        Some(t) => t.clone(),
        None => render_thumbnail(&p.species, &ind.genes, &replay)?,
    };
    Ok(NewEntry {
        title: words.title,
        author: words.author,
        tags: words.tags,
        notes: words.notes,
        species: p.species.id().to_owned(),
        species_version: manifest.version.to_string(),
        plugin_hash: plugin_hash(&p.species),
        parent: words.parent,
        record: Record {
            genes: ind.genes.clone(),
            gene_ids: manifest.genes.iter().map(|g| g.id.to_string()).collect(),
            lineage: Lineage {
                id: ind.id,
                generation: u64::from(ind.generation),
                parents: ind.parents.clone(),
            },
            replay: Replay { terms, ..replay },
        },
        thumbnail,
    })
}

/// Whether `seconds` is a clock an entry can be scored over (0 to 3600 s).
pub fn check_clock(seconds: f32) -> Result<(), String> {
    if seconds.is_finite() && seconds > 0.0 && seconds <= 3600.0 {
        Ok(())
    } else {
        Err(format!(
            "a clock of {seconds} s: expected 0 to 3600 seconds"
        ))
    }
}

/// The raw fitness terms of `genes` under `replay`'s seed, clock and
/// gesture, by term id (every fitness plugin measuring).
pub fn evaluate(
    species: &Species,
    genes: &[f32],
    replay: &Replay,
) -> Result<Vec<(String, f32)>, String> {
    let gesture = match &replay.gesture {
        Some(text) => Some(crate::gesture_file::from_toml(text)?),
        None => None,
    };
    let steps = (replay.duration / STEP_DT).round() as usize;
    let measuring = species.with_active_plugins(&vec![true; species.fitness_plugins().len()]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| e.to_string())?;
    let job = crate::plugin::Job {
        genes: genes.to_vec(),
        seed: replay.seed,
        steps,
        gesture,
    };
    let measured = measuring
        .evaluate_all(std::slice::from_ref(&job), &pool, None)
        .pop()
        .ok_or("no evaluation came back")?
        .map_err(|f| format!("the entry's individual faulted here: {f}"))?;
    Ok(species
        .manifest()
        .fitness
        .iter()
        .map(|f| f.id.to_string())
        .zip(measured.terms)
        .collect())
}

/// Whether an entry scores here as it did when published.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayCheck {
    /// Every stored term matched (relative tolerance 1e-5).
    pub same: bool,
    /// What to tell the user: that it replays, or plainly how it differs,
    /// with the plugin versions and hashes then and here.
    pub message: String,
}

/// Re-evaluates `e` here and compares its terms with those stored.
pub fn check_replay(species: &Species, e: &Entry) -> Result<ReplayCheck, String> {
    let here = evaluate(species, &e.record.genes, &e.record.replay)?;
    let mut differences = Vec::new();
    for (id, stored) in &e.record.replay.terms {
        match here.iter().find(|(h, _)| h == id) {
            Some((_, now)) if (now - stored).abs() <= 1e-5 * stored.abs().max(1.0) => {}
            Some((_, now)) => differences.push(format!("{id} {stored} when published, {now} here")),
            None => differences.push(format!("{id} {stored} when published, not measured here")),
        }
    }
    if differences.is_empty() {
        return Ok(ReplayCheck {
            same: true,
            message: format!(
                "replay: entry {} scores here as when published ({} terms)",
                e.short_id(),
                e.record.replay.terms.len()
            ),
        });
    }
    let hash = plugin_hash(species);
    Ok(ReplayCheck {
        same: false,
        message: format!(
            "warning: this character behaves differently here: {}. Published with {} {} \
             (plugin {}), here {} {} (plugin {}){}",
            differences.join("; "),
            e.species,
            e.species_version,
            &e.plugin_hash[..12.min(e.plugin_hash.len())],
            species.id(),
            species.manifest().version,
            &hash[..12.min(hash.len())],
            plugins_compared(species, &e.record.replay.fitness_plugins)
        ),
    })
}

fn plugins_compared(species: &Species, then: &[PluginRef]) -> String {
    let now: Vec<String> = species
        .fitness_plugins()
        .iter()
        .map(|a| format!("{} {}", a.plugin.id(), a.plugin.manifest().version))
        .collect();
    let then: Vec<String> = then
        .iter()
        .map(|p| format!("{} {}", p.id, p.version))
        .collect();
    let list = |l: &[String]| {
        if l.is_empty() {
            "none".to_owned()
        } else {
            l.join(", ")
        }
    };
    if now == then {
        String::new()
    } else {
        format!(
            "; fitness plugins then: {}, here: {}",
            list(&then),
            list(&now)
        )
    }
}

/// Entry `e` as an individual of `species` here: its session id,
/// lineage and phenotype seed kept. An error when its genes are not this
/// species' (by id, in order).
pub fn individual_of(species: &Species, e: &Entry) -> Result<Individual, String> {
    let manifest = species.manifest();
    if e.record.gene_ids.len() != manifest.genes.len()
        || e.record
            .gene_ids
            .iter()
            .zip(manifest.genes.iter())
            .any(|(a, b)| a != b.id.as_str())
    {
        return Err(format!(
            "entry {}'s genes ({}) are not those of {} {} here",
            e.short_id(),
            e.record.gene_ids.join(", "),
            species.id(),
            manifest.version
        ));
    }
    Ok(Individual {
        id: e.record.lineage.id,
        genes: e.record.genes.clone(),
        parents: e.record.lineage.parents.clone(),
        generation: u32::try_from(e.record.lineage.generation).unwrap_or(u32::MAX),
        fitness: None,
        seed: Some(e.record.replay.seed),
    })
}

/// A short GIF of the individual (160×120, 2 s at 12.5 fps), as `cet
/// export` makes it.
pub fn render_thumbnail(
    species: &Species,
    genes: &[f32],
    replay: &Replay,
) -> Result<Thumbnail, String> {
    use crate::export::{Format, Options, Timing};
    let folder = tempfile::tempdir().map_err(|e| e.to_string())?;
    let file = folder.path().join("thumbnail.gif");
    let gesture = match &replay.gesture {
        Some(text) => Some(crate::gesture_file::from_toml(text)?),
        None => None,
    };
    let options = Options {
        format: Format::Gif,
        timing: Timing {
            seconds: 2.0,
            fps: 12.5,
        },
        size: (160, 120),
        camera: None,
        dark: true,
    };
    crate::export::export(
        species,
        genes,
        replay.seed,
        gesture.as_ref(),
        &options,
        &file,
        |_, _, _| {},
    )?;
    let bytes = std::fs::read(&file).map_err(|e| e.to_string())?;
    Ok(Thumbnail {
        format: "gif".into(),
        bytes,
    })
}

/// The SHA-256 of the species' plugin file, in hex ("built-in" for one
/// linked into cet).
pub fn plugin_hash(species: &Species) -> String {
    use sha2::Digest;
    match species.origin() {
        crate::plugin::Origin::File(file) => match std::fs::read(file) {
            Ok(bytes) => sha2::Sha256::digest(&bytes)
                .iter()
                .fold(String::new(), |mut s, b| {
                    let _ = write!(s, "{b:02x}");
                    s
                }),
            Err(_) => "unreadable".into(),
        },
        _ => "built-in".into(),
    }
}

/// An entry's mean rating as shown: "4.5/5 (2)", or "unrated".
pub fn stars(e: &Entry) -> String {
    match e.mean_rating() {
        Some(m) => format!("{m:.1}/5 ({})", e.ratings.len()),
        None => "unrated".into(),
    }
}
