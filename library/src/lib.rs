//! The team library: characters published by the people of a team, each an
//! [`Entry`] with a global id, its genes, its lineage (in its session and
//! across the library), what it takes to replay its fitness, a thumbnail
//! and the team's ratings.
//!
//! Two stores behind one [`Library`]: SQLite, one file for one person (the
//! default, `$XDG_DATA_HOME/cet/library.sqlite`), and PostgreSQL, a team's
//! server (`postgres://...`). They share one schema with versioned
//! migrations ([`schema`]) and the same SQL ([`store`]). Every write is one
//! transaction: a publisher that dies mid-way leaves nothing, and two
//! publishing at once both land (SQLite in WAL mode with a busy timeout;
//! PostgreSQL transactions).
//!
//! Why these crates: `rusqlite` with SQLite bundled (no system library to
//! install; the most used SQLite binding) and `postgres`, the synchronous
//! client of `tokio-postgres` (the tool's code is synchronous; no async
//! runtime to thread through it).

pub mod entry;
pub mod location;
pub mod schema;
pub mod store;
pub mod testing;

pub use entry::{Entry, Lineage, NewEntry, PluginRef, Record, Replay, Thumbnail};
pub use location::Location;

use store::{Store, Value};

/// Why a library operation failed.
#[derive(Debug, thiserror::Error)]
pub enum LibraryError {
    /// The server (or file) could not be opened. `location` never shows a
    /// password.
    #[error("cannot open the library {location}: {reason}")]
    Unreachable {
        /// Where, password removed.
        location: String,
        /// Why.
        reason: String,
    },
    /// No entry has this id (or id prefix).
    #[error("no library entry `{0}` (see `cet library list`)")]
    NotFound(String),
    /// More than one entry starts with this prefix.
    #[error("`{prefix}` names {count} entries ({examples}): give more of the id")]
    Ambiguous {
        /// The prefix given.
        prefix: String,
        /// How many match.
        count: usize,
        /// A few of them, short.
        examples: String,
    },
    /// What was asked does not make sense (a rating of 7, a retraction by
    /// someone else).
    #[error("{0}")]
    Invalid(String),
    /// The database said no.
    #[error("the library's database: {0}")]
    Database(String),
}

/// A result of the library.
pub type Result<T> = std::result::Result<T, LibraryError>;

/// Set to any value, a publisher aborts inside its transaction, after
/// writing the entry and before committing (for the tests of a publisher
/// killed mid-way).
pub const DIE_MID_PUBLISH_VAR: &str = "CET_LIBRARY_DIE_MID_PUBLISH";

/// An open library.
pub struct Library {
    store: Store,
    location: Location,
    /// Its schema version, read once it is migrated (tags are read from
    /// where that version keeps them).
    version: i64,
}

impl Library {
    /// Opens (creating, for SQLite) the library at `location` and brings its
    /// schema up to date.
    pub fn open(location: &Location) -> Result<Self> {
        Self::open_at_version(location, schema::LATEST)
    }

    /// Opens the library and migrates its schema up to `version` only (the
    /// tests of migrations start from the first).
    pub fn open_at_version(location: &Location, version: i64) -> Result<Self> {
        let mut store = Store::open(location)?;
        schema::migrate(&mut store, version)?;
        let version = schema::version(&mut store)?;
        Ok(Self {
            store,
            location: location.clone(),
            version,
        })
    }

    /// Where it is, password removed.
    pub fn describe(&self) -> String {
        self.location.to_string()
    }

    /// The schema version it is at.
    pub fn schema_version(&mut self) -> Result<i64> {
        schema::version(&mut self.store)
    }

    /// Publishes `new` as an entry with a fresh global id, in one
    /// transaction. Its library parent, if any, must exist.
    pub fn publish(&mut self, new: NewEntry) -> Result<Entry> {
        new.validate()?;
        let mut new = new;
        new.tags.sort();
        let id = uuid::Uuid::new_v4().simple().to_string();
        let created = now_ms();
        let record = serde_json::to_string(&new.record)
            .map_err(|e| LibraryError::Invalid(format!("cannot encode the entry: {e}")))?;
        let parent = match &new.parent {
            Some(p) => Some(self.find(p)?.id),
            None => None,
        };
        let entry = Entry {
            id: id.clone(),
            title: new.title,
            author: new.author,
            tags: new.tags,
            notes: new.notes,
            created_ms: created,
            species: new.species,
            species_version: new.species_version,
            plugin_hash: new.plugin_hash,
            parent,
            retracted: false,
            record: new.record,
            thumbnail: new.thumbnail,
            ratings: Vec::new(),
        };
        let die = std::env::var_os(DIE_MID_PUBLISH_VAR).is_some();
        self.store.transaction(|tx| {
            insert_entry(tx, &entry, &record)?;
            if die {
                std::process::abort();
            }
            Ok(())
        })?;
        Ok(entry)
    }

    /// The entry with this id, or the one whose id starts with it.
    /// Retracted entries are found too.
    pub fn find(&mut self, id: &str) -> Result<Entry> {
        let id = id.trim().to_ascii_lowercase();
        if id.is_empty() || !id.chars().all(|c| c.is_ascii_hexdigit()) {
            return Err(LibraryError::Invalid(format!(
                "`{id}` is not an entry id (ids are hexadecimal, as `cet library list` shows them)"
            )));
        }
        let rows = self.store.query(
            "SELECT id FROM entries WHERE id LIKE $1 ORDER BY id",
            &[Value::Text(format!("{id}%"))],
        )?;
        match rows.len() {
            0 => Err(LibraryError::NotFound(id)),
            1 => {
                let full = rows[0][0].text()?;
                self.load(&full)
            }
            n => Err(LibraryError::Ambiguous {
                prefix: id,
                count: n,
                examples: rows
                    .iter()
                    .take(3)
                    .filter_map(|r| r[0].text().ok())
                    .map(|t| t[..8.min(t.len())].to_owned())
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }

    /// The entries that pass `filter`, newest first; retracted ones only if
    /// it asks.
    pub fn list(&mut self, filter: &Filter) -> Result<Vec<Entry>> {
        let rows = self.store.query(
            "SELECT id FROM entries WHERE ($1 = '' OR species = $1) AND ($2 = '' OR author = $2) \
             AND (CAST($3 AS BIGINT) = 1 OR retracted = 0) ORDER BY created DESC, id",
            &[
                Value::Text(filter.species.clone().unwrap_or_default()),
                Value::Text(filter.author.clone().unwrap_or_default()),
                Value::Int(i64::from(filter.retracted)),
            ],
        )?;
        let mut out = Vec::new();
        for r in rows {
            let e = self.load(&r[0].text()?)?;
            if filter.tag.as_ref().is_none_or(|t| e.tags.contains(t)) {
                out.push(e);
            }
        }
        Ok(out)
    }

    /// The entries created after `since_ms` (for the window's notices).
    pub fn published_since(&mut self, since_ms: i64) -> Result<Vec<Entry>> {
        let rows = self.store.query(
            "SELECT id FROM entries WHERE created > $1 AND retracted = 0 ORDER BY created",
            &[Value::Int(since_ms)],
        )?;
        rows.iter().map(|r| self.load(&r[0].text()?)).collect()
    }

    /// Sets `member`'s rating of entry `id` to `stars` (1 to 5), replacing
    /// their earlier one.
    pub fn rate(&mut self, id: &str, member: &str, stars: u8) -> Result<Entry> {
        if !(1..=5).contains(&stars) {
            return Err(LibraryError::Invalid(format!(
                "a rating is 1 to 5 stars, not {stars}"
            )));
        }
        let entry = self.find(id)?;
        self.store.transaction(|tx| {
            tx.execute(
                "INSERT INTO ratings (entry, member, stars) VALUES ($1, $2, $3) \
                 ON CONFLICT (entry, member) DO UPDATE SET stars = excluded.stars",
                &[
                    Value::Text(entry.id.clone()),
                    Value::Text(member.to_owned()),
                    Value::Int(i64::from(stars)),
                ],
            )
        })?;
        self.load(&entry.id)
    }

    /// Hides entry `id` from listings; only its author may. It stays in
    /// the database, and lineages through it still show it.
    pub fn retract(&mut self, id: &str, author: &str) -> Result<Entry> {
        let entry = self.find(id)?;
        if entry.author != author {
            return Err(LibraryError::Invalid(format!(
                "entry {} is {}'s; only its author may retract it (you are {author})",
                entry.short_id(),
                entry.author
            )));
        }
        self.store.transaction(|tx| {
            tx.execute(
                "UPDATE entries SET retracted = 1 WHERE id = $1",
                &[Value::Text(entry.id.clone())],
            )
        })?;
        self.load(&entry.id)
    }

    /// Entry `id`'s lineage across the library: its ancestors through
    /// their library parents (oldest first), itself, then its descendants,
    /// each with its depth relative to it (negative for ancestors).
    pub fn lineage(&mut self, id: &str) -> Result<Vec<(i32, Entry)>> {
        let me = self.find(id)?;
        let mut ancestors = Vec::new();
        let mut at = me.parent.clone();
        let mut depth = 0;
        while let Some(p) = at {
            depth -= 1;
            let e = self.load(&p)?;
            at = e.parent.clone();
            ancestors.push((depth, e));
            if ancestors.len() > 10_000 {
                return Err(LibraryError::Database("a lineage that loops".into()));
            }
        }
        ancestors.reverse();
        let mut out = ancestors;
        out.push((0, me.clone()));
        let mut frontier = vec![(0, me.id.clone())];
        while let Some((d, parent)) = frontier.pop() {
            let rows = self.store.query(
                "SELECT id FROM entries WHERE parent = $1 ORDER BY created, id",
                &[Value::Text(parent)],
            )?;
            for r in rows.iter().rev() {
                let child = self.load(&r[0].text()?)?;
                frontier.push((d + 1, child.id.clone()));
                out.push((d + 1, child));
            }
        }
        Ok(out)
    }

    /// Copies every entry (retracted ones too) and its ratings into
    /// `target`, ids and lineage kept; entries already there are left as
    /// they are. Returns (copied, already there).
    pub fn copy_into(&mut self, target: &mut Library) -> Result<(usize, usize)> {
        let rows = self
            .store
            .query("SELECT id FROM entries ORDER BY created, id", &[])?;
        let mut entries = Vec::with_capacity(rows.len());
        for r in rows {
            entries.push(self.load(&r[0].text()?)?);
        }
        // Parents before children: two entries can share a millisecond.
        let mut ordered: Vec<Entry> = Vec::with_capacity(entries.len());
        while !entries.is_empty() {
            let before = entries.len();
            let mut k = 0;
            while k < entries.len() {
                let ready = entries[k].parent.as_ref().is_none_or(|p| {
                    ordered.iter().any(|o| &o.id == p) || !entries.iter().any(|e| &e.id == p)
                });
                if ready {
                    ordered.push(entries.remove(k));
                } else {
                    k += 1;
                }
            }
            if entries.len() == before {
                return Err(LibraryError::Database("a lineage that loops".into()));
            }
        }
        let (mut copied, mut there) = (0, 0);
        for e in ordered {
            let exists = !target
                .store
                .query(
                    "SELECT id FROM entries WHERE id = $1",
                    &[Value::Text(e.id.clone())],
                )?
                .is_empty();
            if exists {
                there += 1;
                continue;
            }
            let record = serde_json::to_string(&e.record)
                .map_err(|err| LibraryError::Invalid(format!("cannot encode the entry: {err}")))?;
            target.store.transaction(|tx| {
                insert_entry(tx, &e, &record)?;
                for (member, stars) in &e.ratings {
                    tx.execute(
                        "INSERT INTO ratings (entry, member, stars) VALUES ($1, $2, $3)",
                        &[
                            Value::Text(e.id.clone()),
                            Value::Text(member.clone()),
                            Value::Int(i64::from(*stars)),
                        ],
                    )?;
                }
                Ok(())
            })?;
            copied += 1;
        }
        Ok((copied, there))
    }

    /// How many entries it holds (retracted ones too).
    pub fn count(&mut self) -> Result<usize> {
        let rows = self.store.query("SELECT COUNT(*) FROM entries", &[])?;
        Ok(rows
            .first()
            .and_then(|r| r.first())
            .and_then(|v| v.int().ok())
            .unwrap_or(0) as usize)
    }

    fn load(&mut self, id: &str) -> Result<Entry> {
        let rows = self.store.query(
            "SELECT id, title, author, notes, created, species, species_version, plugin_hash, \
             parent, retracted, record, thumbnail, thumbnail_format, tags FROM entries \
             WHERE id = $1",
            &[Value::Text(id.to_owned())],
        )?;
        let r = rows
            .first()
            .ok_or_else(|| LibraryError::NotFound(id.to_owned()))?;
        let record: Record = serde_json::from_str(&r[10].text()?).map_err(|e| {
            LibraryError::Database(format!("entry {id}'s record cannot be read: {e}"))
        })?;
        let tags = if self.version >= 2 {
            self.store
                .query(
                    "SELECT tag FROM entry_tags WHERE entry = $1 ORDER BY tag",
                    &[Value::Text(id.to_owned())],
                )?
                .iter()
                .map(|t| t[0].text())
                .collect::<Result<Vec<_>>>()?
        } else {
            entry::split_tags(&r[13].text()?)
        };
        let ratings = self
            .store
            .query(
                "SELECT member, stars FROM ratings WHERE entry = $1 ORDER BY member",
                &[Value::Text(id.to_owned())],
            )?
            .iter()
            .map(|t| Ok((t[0].text()?, t[1].int()?.clamp(0, 5) as u8)))
            .collect::<Result<Vec<_>>>()?;
        Ok(Entry {
            id: r[0].text()?,
            title: r[1].text()?,
            author: r[2].text()?,
            notes: r[3].text()?,
            created_ms: r[4].int()?,
            species: r[5].text()?,
            species_version: r[6].text()?,
            plugin_hash: r[7].text()?,
            parent: r[8].opt_text()?,
            retracted: r[9].int()? != 0,
            record,
            thumbnail: Thumbnail {
                bytes: r[11].bytes()?,
                format: r[12].text()?,
            },
            tags,
            ratings,
        })
    }
}

/// Which entries [`Library::list`] returns.
#[derive(Debug, Clone, Default)]
pub struct Filter {
    /// Only this species.
    pub species: Option<String>,
    /// Only entries with this tag.
    pub tag: Option<String>,
    /// Only this author's.
    pub author: Option<String>,
    /// Retracted entries too.
    pub retracted: bool,
}

fn insert_entry(tx: &mut store::Tx<'_>, e: &Entry, record: &str) -> Result<()> {
    let version = schema::version_in(tx)?;
    tx.execute(
        "INSERT INTO entries (id, title, author, tags, notes, created, species, \
         species_version, plugin_hash, parent, retracted, record, thumbnail, thumbnail_format) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14)",
        &[
            Value::Text(e.id.clone()),
            Value::Text(e.title.clone()),
            Value::Text(e.author.clone()),
            Value::Text(e.tags.join(",")),
            Value::Text(e.notes.clone()),
            Value::Int(e.created_ms),
            Value::Text(e.species.clone()),
            Value::Text(e.species_version.clone()),
            Value::Text(e.plugin_hash.clone()),
            e.parent.clone().map_or(Value::Null, Value::Text),
            Value::Int(i64::from(e.retracted)),
            Value::Text(record.to_owned()),
            Value::Bytes(e.thumbnail.bytes.clone()),
            Value::Text(e.thumbnail.format.clone()),
        ],
    )?;
    if version >= 2 {
        for tag in &e.tags {
            tx.execute(
                "INSERT INTO entry_tags (entry, tag) VALUES ($1, $2)",
                &[Value::Text(e.id.clone()), Value::Text(tag.clone())],
            )?;
        }
    }
    Ok(())
}

/// Milliseconds since the Unix epoch.
pub fn now_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as i64)
}
