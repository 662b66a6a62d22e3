//! A throwaway PostgreSQL server for tests: `initdb` and `pg_ctl` in a
//! temporary folder, listening on a free loopback port, stopped and
//! removed when dropped. The binaries are found on the `PATH` or in
//! Debian's `/usr/lib/postgresql/<version>/bin`; PostgreSQL refuses to run
//! as root, so as root they run as the package's `postgres` user.
//! `scripts/install-test-deps.sh` installs them.

use std::{
    net::TcpListener,
    path::{Path, PathBuf},
    process::Command,
};

/// A running test server.
pub struct PgServer {
    folder: tempfile::TempDir,
    bin: PathBuf,
    port: u16,
    as_postgres: bool,
}

impl PgServer {
    /// Starts one, or says why it cannot.
    pub fn start() -> Result<Self, String> {
        let bin = find_bin().ok_or(
            "PostgreSQL's initdb is neither on the PATH nor in /usr/lib/postgresql/*/bin: \
             run scripts/install-test-deps.sh",
        )?;
        // SAFETY: geteuid has no preconditions.
        let as_postgres = unsafe { libc::geteuid() } == 0;
        let folder = tempfile::Builder::new()
            .prefix("cet-pg-")
            .tempdir()
            .map_err(|e| e.to_string())?;
        let data = folder.path().join("data");
        let logs = folder.path().join("logs");
        std::fs::create_dir(&data).map_err(|e| e.to_string())?;
        std::fs::create_dir(&logs).map_err(|e| e.to_string())?;
        if as_postgres {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(folder.path(), std::fs::Permissions::from_mode(0o755))
                .map_err(|e| e.to_string())?;
            let owned = Command::new("chown")
                .args(["postgres:postgres"])
                .arg(&data)
                .arg(&logs)
                .status()
                .map_err(|e| e.to_string())?;
            if !owned.success() {
                return Err("cannot give the data folder to the postgres user".into());
            }
        }
        let port = TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .map_err(|e| e.to_string())?
            .port();
        let server = Self {
            folder,
            bin,
            port,
            as_postgres,
        };
        server.run(&format!(
            "{} -D {} -A trust -U cet --no-sync -E UTF8 >{}/initdb.log 2>&1",
            server.bin.join("initdb").display(),
            data.display(),
            logs.display()
        ))?;
        server.run(&format!(
            "{} -D {} -w -t 60 -l {}/server.log -o \"-p {} -k {} -c listen_addresses=127.0.0.1 \
             -c fsync=off\" start >/dev/null",
            server.bin.join("pg_ctl").display(),
            data.display(),
            logs.display(),
            port,
            logs.display()
        ))?;
        Ok(server)
    }

    /// Its connection URL (database `postgres`, user `cet`, no password).
    pub fn url(&self) -> String {
        format!("postgres://cet@127.0.0.1:{}/postgres", self.port)
    }

    /// Creates a fresh database and returns its URL, so that tests sharing
    /// a server do not see each other's entries.
    pub fn database(&self, name: &str) -> Result<String, String> {
        let mut client =
            postgres::Client::connect(&self.url(), postgres::NoTls).map_err(|e| e.to_string())?;
        client
            .batch_execute(&format!("CREATE DATABASE {name}"))
            .map_err(|e| e.to_string())?;
        Ok(format!("postgres://cet@127.0.0.1:{}/{name}", self.port))
    }

    fn data(&self) -> PathBuf {
        self.folder.path().join("data")
    }

    fn run(&self, script: &str) -> Result<(), String> {
        let status = if self.as_postgres {
            Command::new("su")
                .args(["postgres", "-s", "/bin/sh", "-c", script])
                .status()
        } else {
            Command::new("/bin/sh").args(["-c", script]).status()
        }
        .map_err(|e| e.to_string())?;
        if status.success() {
            Ok(())
        } else {
            let logs = self.folder.path().join("logs");
            let log = |f: &str| std::fs::read_to_string(logs.join(f)).unwrap_or_default();
            Err(format!(
                "`{script}` failed ({status}):\n{}\n{}",
                log("initdb.log"),
                log("server.log")
            ))
        }
    }
}

impl Drop for PgServer {
    fn drop(&mut self) {
        let _ = self.run(&format!(
            "{} -D {} -m immediate stop >/dev/null 2>&1",
            self.bin.join("pg_ctl").display(),
            self.data().display()
        ));
    }
}

fn find_bin() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("PATH") {
        for dir in std::env::split_paths(&path) {
            if dir.join("initdb").is_file() && dir.join("pg_ctl").is_file() {
                return Some(dir);
            }
        }
    }
    let mut versions: Vec<PathBuf> = std::fs::read_dir("/usr/lib/postgresql")
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path().join("bin")))
        .filter(|b| Path::new(b).join("initdb").is_file())
        .collect();
    versions.sort();
    versions.pop()
}
