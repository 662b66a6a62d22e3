//! The library's schema and its migrations, one per version, applied in
//! order inside a transaction (two processes opening a new library at once
//! migrate it once: SQLite's write lock, PostgreSQL's advisory lock).

use crate::{
    store::{Store, Tx, Value},
    LibraryError, Result,
};

/// The newest schema version.
pub const LATEST: i64 = 2;

/// Brings the schema of `store` up to `target` (at most [`LATEST`]).
pub fn migrate(store: &mut Store, target: i64) -> Result<()> {
    let bytes = store.bytes_type();
    store.transaction(|tx| {
        if tx.is_postgres() {
            tx.execute("SELECT pg_advisory_xact_lock(7262217)", &[])?;
        }
        tx.batch("CREATE TABLE IF NOT EXISTS schema_version (version BIGINT NOT NULL)")?;
        let mut at = version_in(tx)?;
        if at > LATEST {
            return Err(LibraryError::Invalid(format!(
                "this library's schema is version {at}, newer than this cet knows ({LATEST}): \
                 update cet"
            )));
        }
        while at < target.min(LATEST) {
            at += 1;
            match at {
                1 => first(tx, bytes)?,
                2 => second(tx)?,
                _ => unreachable!("versions up to LATEST"),
            }
            tx.execute("DELETE FROM schema_version", &[])?;
            tx.execute(
                "INSERT INTO schema_version (version) VALUES ($1)",
                &[Value::Int(at)],
            )?;
        }
        Ok(())
    })
}

/// The schema version `store` is at (0: empty).
pub fn version(store: &mut Store) -> Result<i64> {
    Ok(store
        .query("SELECT version FROM schema_version", &[])?
        .first()
        .and_then(|r| r.first())
        .and_then(|v| v.int().ok())
        .unwrap_or(0))
}

/// [`version`], inside a transaction.
pub(crate) fn version_in(tx: &mut Tx<'_>) -> Result<i64> {
    Ok(tx
        .query("SELECT version FROM schema_version", &[])?
        .first()
        .and_then(|r| r.first())
        .and_then(|v| v.int().ok())
        .unwrap_or(0))
}

/// Version 1: entries (tags comma-joined) and ratings.
fn first(tx: &mut Tx<'_>, bytes: &str) -> Result<()> {
    tx.batch(&format!(
        "CREATE TABLE entries (
            id TEXT PRIMARY KEY,
            title TEXT NOT NULL,
            author TEXT NOT NULL,
            tags TEXT NOT NULL,
            notes TEXT NOT NULL,
            created BIGINT NOT NULL,
            species TEXT NOT NULL,
            species_version TEXT NOT NULL,
            plugin_hash TEXT NOT NULL,
            parent TEXT REFERENCES entries (id),
            retracted BIGINT NOT NULL DEFAULT 0,
            record TEXT NOT NULL,
            thumbnail {bytes} NOT NULL,
            thumbnail_format TEXT NOT NULL
        );
        CREATE TABLE ratings (
            entry TEXT NOT NULL REFERENCES entries (id),
            member TEXT NOT NULL,
            stars BIGINT NOT NULL CHECK (stars BETWEEN 1 AND 5),
            PRIMARY KEY (entry, member)
        );"
    ))
}

/// Version 2: tags in a table of their own (filtered by the database, not
/// by splitting text), moved over from version 1's column; indexes for the
/// listings and lineages.
fn second(tx: &mut Tx<'_>) -> Result<()> {
    tx.batch(
        "CREATE TABLE entry_tags (
            entry TEXT NOT NULL REFERENCES entries (id),
            tag TEXT NOT NULL,
            PRIMARY KEY (entry, tag)
        );
        CREATE INDEX entries_species ON entries (species, created);
        CREATE INDEX entries_parent ON entries (parent);",
    )?;
    let rows = tx.query("SELECT id, tags FROM entries", &[])?;
    for r in rows {
        let id = r[0].text()?;
        for tag in crate::entry::split_tags(&r[1].text()?) {
            tx.execute(
                "INSERT INTO entry_tags (entry, tag) VALUES ($1, $2)",
                &[Value::Text(id.clone()), Value::Text(tag)],
            )?;
        }
    }
    Ok(())
}
