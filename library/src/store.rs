//! The two databases behind one small interface: statements with `$1`,
//! `$2`, ... parameters (SQLite reads them as `?1`, `?2`), values of four
//! kinds, and transactions.

use std::time::Duration;

use crate::{location::Location, LibraryError, Result};

/// A parameter or a column's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Text.
    Text(String),
    /// A 64-bit integer.
    Int(i64),
    /// Bytes.
    Bytes(Vec<u8>),
    /// No value.
    Null,
}

impl Value {
    /// As text, or an error.
    pub fn text(&self) -> Result<String> {
        match self {
            Value::Text(t) => Ok(t.clone()),
            other => Err(column("text", other)),
        }
    }

    /// As text or nothing.
    pub fn opt_text(&self) -> Result<Option<String>> {
        match self {
            Value::Null => Ok(None),
            v => v.text().map(Some),
        }
    }

    /// As an integer, or an error.
    pub fn int(&self) -> Result<i64> {
        match self {
            Value::Int(i) => Ok(*i),
            other => Err(column("an integer", other)),
        }
    }

    /// As bytes, or an error.
    pub fn bytes(&self) -> Result<Vec<u8>> {
        match self {
            Value::Bytes(b) => Ok(b.clone()),
            other => Err(column("bytes", other)),
        }
    }
}

fn column(expected: &str, got: &Value) -> LibraryError {
    LibraryError::Database(format!("expected {expected} in a column, found {got:?}"))
}

fn db(e: impl std::fmt::Display) -> LibraryError {
    LibraryError::Database(e.to_string())
}

/// A row of values.
pub type Row = Vec<Value>;

/// An open database.
pub enum Store {
    /// SQLite, in WAL mode with a busy timeout.
    Sqlite(rusqlite::Connection),
    /// PostgreSQL.
    Postgres(Box<postgres::Client>),
}

/// How long a SQLite writer waits for another to finish.
const BUSY_TIMEOUT: Duration = Duration::from_secs(30);

impl Store {
    /// Opens the database at `location`.
    pub fn open(location: &Location) -> Result<Self> {
        let unreachable = |reason: String| LibraryError::Unreachable {
            location: location.to_string(),
            reason,
        };
        match location {
            Location::Sqlite(path) => {
                if let Some(folder) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
                    std::fs::create_dir_all(folder).map_err(|e| unreachable(e.to_string()))?;
                }
                let conn =
                    rusqlite::Connection::open(path).map_err(|e| unreachable(e.to_string()))?;
                conn.busy_timeout(BUSY_TIMEOUT)
                    .map_err(|e| unreachable(e.to_string()))?;
                conn.pragma_update(None, "journal_mode", "WAL")
                    .map_err(|e| unreachable(e.to_string()))?;
                conn.pragma_update(None, "foreign_keys", "ON")
                    .map_err(|e| unreachable(e.to_string()))?;
                Ok(Self::Sqlite(conn))
            }
            Location::Postgres(url) => {
                let mut config: postgres::Config = url
                    .parse()
                    .map_err(|e: postgres::Error| unreachable(format!("a bad address: {e}")))?;
                config.connect_timeout(Duration::from_secs(10));
                let client = config.connect(postgres::NoTls).map_err(|e| {
                    // The client's message is terse; its cause says why.
                    let cause = std::error::Error::source(&e)
                        .map(|c| format!(" ({c})"))
                        .unwrap_or_default();
                    unreachable(format!("{e}{cause}"))
                })?;
                Ok(Self::Postgres(Box::new(client)))
            }
        }
    }

    /// Which SQL dialect: the type of byte columns.
    pub fn bytes_type(&self) -> &'static str {
        match self {
            Store::Sqlite(_) => "BLOB",
            Store::Postgres(_) => "BYTEA",
        }
    }

    /// Runs `sql` and returns its rows.
    pub fn query(&mut self, sql: &str, params: &[Value]) -> Result<Vec<Row>> {
        match self {
            Store::Sqlite(c) => sqlite_query(c, sql, params),
            Store::Postgres(c) => {
                let rows = c.query(sql, &pg_params(params)).map_err(db)?;
                rows.iter().map(pg_row).collect()
            }
        }
    }

    /// Runs `f` in one transaction: committed if it returns `Ok`, rolled
    /// back otherwise (and by the database, if the process dies).
    pub fn transaction<T>(&mut self, f: impl FnOnce(&mut Tx<'_>) -> Result<T>) -> Result<T> {
        match self {
            Store::Sqlite(c) => {
                // IMMEDIATE: take the write lock now, so two writers queue
                // (within the busy timeout) instead of failing on upgrade.
                let tx = c
                    .transaction_with_behavior(rusqlite::TransactionBehavior::Immediate)
                    .map_err(db)?;
                let mut wrapped = Tx::Sqlite(tx);
                let out = f(&mut wrapped)?;
                match wrapped {
                    Tx::Sqlite(tx) => tx.commit().map_err(db)?,
                    Tx::Postgres(_) => unreachable!("a SQLite transaction"),
                }
                Ok(out)
            }
            Store::Postgres(c) => {
                let tx = c.transaction().map_err(db)?;
                let mut wrapped = Tx::Postgres(tx);
                let out = f(&mut wrapped)?;
                match wrapped {
                    Tx::Postgres(tx) => tx.commit().map_err(db)?,
                    Tx::Sqlite(_) => unreachable!("a PostgreSQL transaction"),
                }
                Ok(out)
            }
        }
    }
}

/// An open transaction.
pub enum Tx<'a> {
    /// SQLite's.
    Sqlite(rusqlite::Transaction<'a>),
    /// PostgreSQL's.
    Postgres(postgres::Transaction<'a>),
}

impl Tx<'_> {
    /// Runs `sql` for its effect.
    pub fn execute(&mut self, sql: &str, params: &[Value]) -> Result<()> {
        match self {
            Tx::Sqlite(t) => {
                let sql = sqlite_sql(sql);
                t.execute(
                    &sql,
                    rusqlite::params_from_iter(params.iter().map(sqlite_value)),
                )
                .map(|_| ())
                .map_err(db)
            }
            Tx::Postgres(t) => t.execute(sql, &pg_params(params)).map(|_| ()).map_err(db),
        }
    }

    /// Runs `sql` and returns its rows.
    pub fn query(&mut self, sql: &str, params: &[Value]) -> Result<Vec<Row>> {
        match self {
            Tx::Sqlite(t) => sqlite_query(t, sql, params),
            Tx::Postgres(t) => {
                let rows = t.query(sql, &pg_params(params)).map_err(db)?;
                rows.iter().map(pg_row).collect()
            }
        }
    }

    /// Runs several `;`-separated statements without parameters.
    pub fn batch(&mut self, sql: &str) -> Result<()> {
        match self {
            Tx::Sqlite(t) => t.execute_batch(sql).map_err(db),
            Tx::Postgres(t) => t.batch_execute(sql).map_err(db),
        }
    }

    /// Which dialect (see [`Store::bytes_type`]).
    pub fn is_postgres(&self) -> bool {
        matches!(self, Tx::Postgres(_))
    }
}

fn sqlite_sql(sql: &str) -> String {
    sql.replace('$', "?")
}

fn sqlite_value(v: &Value) -> rusqlite::types::Value {
    use rusqlite::types::Value as V;
    match v {
        Value::Text(t) => V::Text(t.clone()),
        Value::Int(i) => V::Integer(*i),
        Value::Bytes(b) => V::Blob(b.clone()),
        Value::Null => V::Null,
    }
}

fn sqlite_query(c: &rusqlite::Connection, sql: &str, params: &[Value]) -> Result<Vec<Row>> {
    let mut stmt = c.prepare(&sqlite_sql(sql)).map_err(db)?;
    let n = stmt.column_count();
    let rows = stmt
        .query_map(
            rusqlite::params_from_iter(params.iter().map(sqlite_value)),
            |row| {
                (0..n)
                    .map(|i| {
                        use rusqlite::types::ValueRef as R;
                        Ok(match row.get_ref(i)? {
                            R::Null => Value::Null,
                            R::Integer(i) => Value::Int(i),
                            R::Real(f) => Value::Int(f as i64),
                            R::Text(t) => Value::Text(String::from_utf8_lossy(t).into_owned()),
                            R::Blob(b) => Value::Bytes(b.to_vec()),
                        })
                    })
                    .collect::<rusqlite::Result<Row>>()
            },
        )
        .map_err(db)?;
    rows.collect::<rusqlite::Result<Vec<Row>>>().map_err(db)
}

fn pg_params(params: &[Value]) -> Vec<&(dyn postgres::types::ToSql + Sync)> {
    const NO_TEXT: Option<String> = None;
    params
        .iter()
        .map(|p| -> &(dyn postgres::types::ToSql + Sync) {
            match p {
                Value::Text(t) => t,
                Value::Int(i) => i,
                Value::Bytes(b) => b,
                Value::Null => &NO_TEXT,
            }
        })
        .collect()
}

fn pg_row(row: &postgres::Row) -> Result<Row> {
    use postgres::types::Type;
    (0..row.len())
        .map(|i| {
            let ty = row.columns()[i].type_().clone();
            Ok(if ty == Type::INT8 {
                row.try_get::<_, Option<i64>>(i)
                    .map_err(db)?
                    .map_or(Value::Null, Value::Int)
            } else if ty == Type::INT4 {
                row.try_get::<_, Option<i32>>(i)
                    .map_err(db)?
                    .map_or(Value::Null, |v| Value::Int(i64::from(v)))
            } else if ty == Type::BYTEA {
                row.try_get::<_, Option<Vec<u8>>>(i)
                    .map_err(db)?
                    .map_or(Value::Null, Value::Bytes)
            } else {
                row.try_get::<_, Option<String>>(i)
                    .map_err(db)?
                    .map_or(Value::Null, Value::Text)
            })
        })
        .collect()
}
