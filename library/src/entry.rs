//! What a library entry holds.

use serde::{Deserialize, Serialize};

use crate::{LibraryError, Result};

/// A published character.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Its global id: a random UUID, 32 hex digits (shown by its first 8).
    pub id: String,
    /// Its title.
    pub title: String,
    /// Who published it (the OS user, or `--author`).
    pub author: String,
    /// Its tags.
    pub tags: Vec<String>,
    /// Free notes.
    pub notes: String,
    /// When it was published, in milliseconds since the Unix epoch.
    pub created_ms: i64,
    /// The species id.
    pub species: String,
    /// The species' version.
    pub species_version: String,
    /// The SHA-256 of the plugin file it was published with, in hex.
    pub plugin_hash: String,
    /// The entry it was branched from, if any.
    pub parent: Option<String>,
    /// Whether its author retracted it (hidden from listings; kept).
    pub retracted: bool,
    /// Its genes, lineage and what replays its fitness.
    pub record: Record,
    /// A short animation of it.
    pub thumbnail: Thumbnail,
    /// The team's ratings: (member, 1 to 5 stars), one per member.
    pub ratings: Vec<(String, u8)>,
}

impl Entry {
    /// The id as shown: its first 8 hex digits.
    pub fn short_id(&self) -> &str {
        &self.id[..8.min(self.id.len())]
    }

    /// The mean rating, if anyone rated it.
    pub fn mean_rating(&self) -> Option<f32> {
        (!self.ratings.is_empty()).then(|| {
            self.ratings.iter().map(|(_, s)| f32::from(*s)).sum::<f32>() / self.ratings.len() as f32
        })
    }
}

/// What is published: an [`Entry`] before it has an id and a time.
#[derive(Debug, Clone, PartialEq)]
pub struct NewEntry {
    /// Its title (not empty).
    pub title: String,
    /// Who publishes it.
    pub author: String,
    /// Its tags (each without commas).
    pub tags: Vec<String>,
    /// Free notes.
    pub notes: String,
    /// The species id.
    pub species: String,
    /// The species' version.
    pub species_version: String,
    /// The plugin file's SHA-256, hex.
    pub plugin_hash: String,
    /// The entry it was branched from (an id or prefix), if any.
    pub parent: Option<String>,
    /// Genes, lineage, replay.
    pub record: Record,
    /// A short animation.
    pub thumbnail: Thumbnail,
}

impl NewEntry {
    pub(crate) fn validate(&self) -> Result<()> {
        let bad = |what: String| Err(LibraryError::Invalid(what));
        if self.title.trim().is_empty() {
            return bad("an entry needs a title".into());
        }
        if self.author.trim().is_empty() {
            return bad("an entry needs an author".into());
        }
        if let Some(t) = self
            .tags
            .iter()
            .find(|t| t.trim().is_empty() || t.contains(','))
        {
            return bad(format!(
                "tag `{t}`: a tag is a word or phrase without commas"
            ));
        }
        let mut tags = self.tags.clone();
        tags.sort();
        tags.dedup();
        if tags.len() != self.tags.len() {
            return bad("a tag is given twice".into());
        }
        if self.record.genes.len() != self.record.gene_ids.len() {
            return bad(format!(
                "{} genes but {} gene ids",
                self.record.genes.len(),
                self.record.gene_ids.len()
            ));
        }
        if self.record.genes.iter().any(|g| !g.is_finite()) {
            return bad("a gene is not a finite number".into());
        }
        self.thumbnail.validate()
    }
}

/// An entry's genes, its lineage in the session it came from, and what
/// replays its fitness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The genes, stored bit for bit.
    #[serde(with = "bits")]
    pub genes: Vec<f32>,
    /// Each gene's id, in the same order.
    pub gene_ids: Vec<String>,
    /// Its lineage in its session.
    pub lineage: Lineage,
    /// What replays its fitness.
    pub replay: Replay,
}

/// An individual's lineage in the session it was evolved in: per-session
/// numbers, kept as detail (they collide between people).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lineage {
    /// Its id in its session.
    pub id: u64,
    /// Its generation.
    pub generation: u64,
    /// Its parents' ids in that session.
    pub parents: Vec<u64>,
}

/// Everything that replays an entry's fitness: the evaluation it was
/// scored with and what it scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// Each raw fitness term: (id, value).
    pub terms: Vec<(String, f32)>,
    /// The phenotype seed.
    pub seed: u64,
    /// The biological clock's duration, seconds.
    pub duration: f32,
    /// The fitness weights: (term id, weight).
    pub weights: Vec<(String, f32)>,
    /// The gesture, as a gesture file's text, if one was set.
    pub gesture: Option<String>,
    /// The fitness plugins attached.
    pub fitness_plugins: Vec<PluginRef>,
}

/// A fitness plugin as an entry was scored with it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PluginRef {
    /// Its id.
    pub id: String,
    /// Its version.
    pub version: String,
    /// Its settings: (id, value).
    pub settings: Vec<(String, String)>,
}

/// A short animation of an entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Thumbnail {
    /// `gif`, `apng` or `png`.
    pub format: String,
    /// The file's bytes.
    pub bytes: Vec<u8>,
}

impl Thumbnail {
    /// Checks the bytes are what the format says, by their signature.
    pub fn validate(&self) -> Result<()> {
        let ok = match self.format.as_str() {
            "gif" => self.bytes.starts_with(b"GIF87a") || self.bytes.starts_with(b"GIF89a"),
            "png" | "apng" => self.bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            other => {
                return Err(LibraryError::Invalid(format!(
                    "thumbnail format `{other}`: expected gif, apng or png"
                )))
            }
        };
        if ok && self.bytes.len() > 16 {
            Ok(())
        } else {
            Err(LibraryError::Invalid(format!(
                "the thumbnail is not a {} file (its first bytes are {:02x?})",
                self.format,
                &self.bytes[..self.bytes.len().min(8)]
            )))
        }
    }
}

/// Tags as stored by the first schema: comma-joined.
pub(crate) fn split_tags(text: &str) -> Vec<String> {
    let mut tags: Vec<String> = text
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(str::to_owned)
        .collect();
    tags.sort();
    tags
}

/// Genes as their bits, so that they come back exactly.
mod bits {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(genes: &[f32], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(genes.iter().map(|g| g.to_bits()))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f32>, D::Error> {
        Ok(Vec::<u32>::deserialize(d)?
            .into_iter()
            .map(f32::from_bits)
            .collect())
    }
}
