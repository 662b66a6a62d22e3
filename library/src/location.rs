//! Where a library lives: a SQLite file or a PostgreSQL server.

use std::{fmt, path::PathBuf};

/// A library's location.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    /// A SQLite file (created when missing).
    Sqlite(PathBuf),
    /// A PostgreSQL connection string: a `postgres://` URL or `key=value`
    /// pairs.
    Postgres(String),
}

/// The environment variable naming the library when `--library` is not
/// given.
pub const LIBRARY_VAR: &str = "CET_LIBRARY";

impl Location {
    /// `text` as a location: a `postgres://` or `postgresql://` URL, or
    /// `key=value` pairs with a `host` or `dbname`, is PostgreSQL; anything
    /// else is a SQLite file's path.
    pub fn parse(text: &str) -> Self {
        let t = text.trim();
        if t.starts_with("postgres://")
            || t.starts_with("postgresql://")
            || (t.contains('=') && (t.contains("host=") || t.contains("dbname=")))
        {
            Self::Postgres(t.to_owned())
        } else {
            Self::Sqlite(PathBuf::from(t))
        }
    }

    /// The one the user chose: `given` (`--library`), else `CET_LIBRARY`,
    /// else `$XDG_DATA_HOME/cet/library.sqlite` (or under
    /// `~/.local/share`).
    pub fn chosen(given: Option<&str>) -> Self {
        if let Some(g) = given {
            return Self::parse(g);
        }
        if let Some(v) = std::env::var_os(LIBRARY_VAR).filter(|v| !v.is_empty()) {
            return Self::parse(&v.to_string_lossy());
        }
        let data = std::env::var_os("XDG_DATA_HOME")
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))
            .unwrap_or_else(|| PathBuf::from("."));
        Self::Sqlite(data.join("cet").join("library.sqlite"))
    }
}

/// Shown without a password.
impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sqlite(p) => write!(f, "{}", p.display()),
            Self::Postgres(s) => f.write_str(&redact(s)),
        }
    }
}

/// A connection string with its password replaced by `***`.
pub fn redact(s: &str) -> String {
    if let Some(rest) = s
        .strip_prefix("postgres://")
        .map(|r| ("postgres://", r))
        .or_else(|| {
            s.strip_prefix("postgresql://")
                .map(|r| ("postgresql://", r))
        })
    {
        let (scheme, rest) = rest;
        if let Some(at) = rest.find('@') {
            let (auth, host) = rest.split_at(at);
            if let Some(colon) = auth.find(':') {
                return format!("{scheme}{}:***{host}", &auth[..colon]);
            }
        }
        return s.to_owned();
    }
    s.split_whitespace()
        .map(|kv| {
            if kv.starts_with("password=") {
                "password=***".to_owned()
            } else {
                kv.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_password_is_never_shown() {
        assert_eq!(
            redact("postgres://ann:s3cret@db.example:5432/cet"),
            "postgres://ann:***@db.example:5432/cet"
        );
        assert_eq!(
            redact("host=db user=ann password=s3cret dbname=cet"),
            "host=db user=ann password=*** dbname=cet"
        );
        assert_eq!(redact("postgres://db/cet"), "postgres://db/cet");
        assert!(matches!(
            Location::parse("team.sqlite"),
            Location::Sqlite(_)
        ));
        assert!(matches!(
            Location::parse("postgresql://x/y"),
            Location::Postgres(_)
        ));
    }
}
