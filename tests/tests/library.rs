//! `cet library` end to end, on SQLite in a temporary folder and on a
//! PostgreSQL server the test starts itself: publish and pull (the genes
//! bit for bit, the replay checked), a lineage across two authors, two
//! publishing processes at once, a publisher killed mid-transaction, a copy
//! from a solo library onto the team server, and bad input.

use std::{
    path::{Path, PathBuf},
    process::{Command, Output},
    sync::OnceLock,
};

use cet::library::testing::PgServer;
use cet_e2e::{arg, artifacts};

fn server() -> &'static PgServer {
    static SERVER: OnceLock<PgServer> = OnceLock::new();
    SERVER.get_or_init(|| match PgServer::start() {
        Ok(s) => s,
        Err(e) => panic!("cannot start PostgreSQL for the tests: {e}"),
    })
}

/// A folder with the sine and tree plugins only, a sine population and a
/// thumbnail, for quick publishes.
struct Setup {
    dir: tempfile::TempDir,
}

impl Setup {
    fn new() -> Self {
        let dir = tempfile::tempdir().expect("a folder");
        let plugins = dir.path().join("plugins");
        std::fs::create_dir(&plugins).expect("a plugin folder");
        // Sine is built on demand; tree is one of the shipped artifacts.
        for from in [
            cet_e2e::plugin("species-sine"),
            artifacts().plugin("species_tree"),
        ] {
            let name = from.file_name().expect("a name").to_owned();
            std::fs::copy(&from, plugins.join(name)).expect("a plugin");
        }
        let s = Self { dir };
        let out = s.cet(&[
            "evolve",
            "--species",
            "sine",
            "--population",
            "8",
            "--generations",
            "2",
            "--seed",
            "3",
            "--out",
            arg(&s.path("sine.toml")),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        s
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn command(&self, args: &[&str]) -> Command {
        let mut c = Command::new(&artifacts().cet);
        c.arg("--plugins-only")
            .arg("--plugins")
            .arg(self.path("plugins"))
            .args(args)
            .env("XDG_DATA_HOME", self.path("data"))
            .env_remove("CET_LIBRARY");
        c
    }

    fn cet(&self, args: &[&str]) -> Output {
        self.command(args).output().expect("cet runs")
    }

    /// `cet library --library AT --author WHO ARGS`, asserting success;
    /// its standard output.
    fn library(&self, at: &str, who: &str, args: &[&str]) -> String {
        let out = self.cet(&[&["library", "--library", at, "--author", who], args].concat());
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    fn failing(&self, at: &str, args: &[&str]) -> String {
        let out = self.cet(&[&["library", "--library", at, "--author", "ann"], args].concat());
        assert!(!out.status.success(), "{args:?} succeeded");
        String::from_utf8_lossy(&out.stderr).into_owned()
    }

    fn publish(&self, at: &str, who: &str, title: &str, extra: &[&str]) -> String {
        let init = self.path("sine.toml");
        let out = self.library(
            at,
            who,
            &[
                &[
                    "publish",
                    "--species",
                    "sine",
                    "--init",
                    arg(&init),
                    "--title",
                    title,
                ],
                extra,
            ]
            .concat(),
        );
        // "published <id> ..."
        out.split_whitespace().nth(1).expect("an id").to_owned()
    }

    fn ids(&self, at: &str) -> Vec<String> {
        let json = self.library(at, "ann", &["list", "--all", "--json"]);
        let list: serde_json::Value = serde_json::from_str(&json).expect("JSON");
        list.as_array()
            .expect("a list")
            .iter()
            .map(|e| e["id"].as_str().expect("an id").to_owned())
            .collect()
    }
}

fn genes_bits(file: &Path) -> Vec<Vec<u32>> {
    let text = std::fs::read_to_string(file).expect("a genotype file");
    let doc: toml::Value = toml::from_str(&text).expect("TOML");
    doc["individual"]
        .as_array()
        .expect("individuals")
        .iter()
        .map(|i| {
            i["genes"]
                .as_array()
                .expect("genes")
                .iter()
                .map(|g| (g.as_float().expect("a number") as f32).to_bits())
                .collect()
        })
        .collect()
}

fn both(test: impl Fn(&Setup, &str)) {
    let s = Setup::new();
    let sqlite = s.path("library.sqlite");
    test(&s, arg(&sqlite));
    let db = format!("cli_{}", rand::random::<u32>());
    let url = server().database(&db).expect("a database");
    test(&s, &url);
}

#[test]
fn publish_pull_lineage_and_ratings_across_two_authors() {
    both(|s, at| {
        let ann = s.publish(
            at,
            "ann",
            "Ann's wave",
            &["--tag", "calm", "--individual", "2"],
        );
        // Pulled: the genes bit for bit, and the replay agrees.
        let pulled = s.path(&format!("pulled-{}.toml", &ann[..4]));
        let _ = std::fs::remove_file(&pulled);
        let out = s.cet(&[
            "library",
            "--library",
            at,
            "pull",
            &ann,
            "--out",
            arg(&pulled),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        assert!(err.contains("scores here as when published"), "{err}");
        assert_eq!(genes_bits(&pulled)[0], genes_bits(&s.path("sine.toml"))[2]);
        // Bob evolves from it and publishes a branch.
        let bob_pop = s.path(&format!("bob-{}.toml", &ann[..4]));
        let out = s.cet(&[
            "evolve",
            "--species",
            "sine",
            "--init",
            arg(&pulled),
            "--population",
            "6",
            "--generations",
            "1",
            "--out",
            arg(&bob_pop),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let init = bob_pop.clone();
        let bob = s.library(
            at,
            "bob",
            &[
                "publish",
                "--species",
                "sine",
                "--init",
                arg(&init),
                "--title",
                "Bob's swell",
                "--parent",
                &ann,
                "--tag",
                "calm",
            ],
        );
        let bob = bob.split_whitespace().nth(1).expect("an id").to_owned();
        let line = s.library(at, "cy", &["lineage", &ann]);
        assert!(
            line.contains(&format!("{ann} \"Ann's wave\" by ann"))
                && line.contains(&format!("  {bob} \"Bob's swell\" by bob")),
            "{line}"
        );
        // Ratings: one per member, changeable, the mean shown.
        s.library(at, "ann", &["rate", &bob, "2"]);
        s.library(at, "cy", &["rate", &bob, "5"]);
        let rated = s.library(at, "ann", &["rate", &bob, "3"]);
        assert!(rated.contains("4.0/5 (2)"), "{rated}");
        // Retracted by its author: hidden, but the lineage keeps it.
        assert!(s
            .failing(at, &["retract", &bob])
            .contains("only its author may retract it"));
        s.library(at, "bob", &["retract", &bob]);
        let listed = s.library(at, "ann", &["list", "--tag", "calm"]);
        assert!(
            listed.contains("Ann's wave") && !listed.contains("Bob's swell"),
            "{listed}"
        );
        assert!(s
            .library(at, "ann", &["lineage", &ann])
            .contains("(retracted)"));
    });
}

#[test]
fn two_publishing_processes_lose_nothing_and_a_killed_one_leaves_nothing() {
    both(|s, at| {
        // Created first, so that both processes meet a schema at its latest.
        s.library(at, "ann", &["list"]);
        let init = s.path("sine.toml");
        let thumb = s.path("thumb.gif");
        std::fs::write(&thumb, [b"GIF89a".as_slice(), &[0u8; 40]].concat()).expect("a thumbnail");
        let script = format!(
            "for i in $(seq 1 50); do \"$0\" --plugins-only --plugins {} library --library '{at}' \
             --author \"$1\" publish --species sine --init {} --title \"$1 $i\" --thumbnail {} \
             >/dev/null || exit 1; done",
            s.path("plugins").display(),
            init.display(),
            thumb.display()
        );
        let started = std::time::Instant::now();
        let publishers: Vec<_> = ["ann", "bob"]
            .iter()
            .map(|who| {
                Command::new("/bin/sh")
                    .args(["-c", &script])
                    .arg(&artifacts().cet)
                    .arg(who)
                    .env("XDG_DATA_HOME", s.path("data"))
                    .spawn()
                    .expect("a publisher")
            })
            .collect();
        for mut p in publishers {
            assert!(p.wait().expect("a publisher").success(), "{at}");
        }
        eprintln!(
            "{at}: 2 processes x 50 publishes in {:.2} s",
            started.elapsed().as_secs_f32()
        );
        assert_eq!(s.ids(at).len(), 100, "{at}");
        // A publisher killed inside its transaction leaves no half entry.
        let out = s
            .command(&[
                "library",
                "--library",
                at,
                "--author",
                "ann",
                "publish",
                "--species",
                "sine",
                "--init",
                arg(&init),
                "--title",
                "never",
                "--thumbnail",
                arg(&thumb),
            ])
            .env(cet::library::DIE_MID_PUBLISH_VAR, "1")
            .output()
            .expect("cet runs");
        assert!(!out.status.success(), "the publisher aborted");
        assert_eq!(s.ids(at).len(), 100, "{at}");
        assert!(!s
            .library(at, "ann", &["list", "--by", "ann"])
            .contains("never"));
        s.publish(at, "ann", "after", &["--thumbnail", arg(&thumb)]);
        assert_eq!(s.ids(at).len(), 101, "the library still takes entries");
    });
}

#[test]
fn a_solo_library_moves_onto_the_team_server_with_its_ids_and_lineage() {
    let s = Setup::new();
    let solo = s.path("solo.sqlite");
    let solo = arg(&solo);
    let a = s.publish(solo, "ann", "A", &[]);
    let b = s.publish(solo, "ann", "B", &["--parent", &a]);
    let team = server().database("cli_copy").expect("a database");
    let out = s.library(solo, "ann", &["copy", "--from", solo, "--to", &team]);
    assert!(out.contains("copied 2 entries"), "{out}");
    assert_eq!(s.ids(&team), s.ids(solo));
    let line = s.library(&team, "ann", &["lineage", &b]);
    assert!(
        line.contains(&format!("{a} \"A\"")) && line.contains(&format!("{b} \"B\"")),
        "{line}"
    );
}

#[test]
fn bad_input_is_named_and_changes_nothing() {
    both(|s, at| {
        let id = s.publish(at, "ann", "Kept", &[]);
        let before = s.ids(at);
        assert!(s
            .failing(at, &["show", "not-an-id"])
            .contains("is not an entry id"));
        assert!(s
            .failing(at, &["show", "abcdef0123"])
            .contains("no library entry `abcdef0123`"));
        // A species-mismatched pull writes nothing.
        let out_file = s.path("mismatch.toml");
        let err = s.failing(
            at,
            &["pull", &id, "--out", arg(&out_file), "--species", "tree"],
        );
        assert!(
            err.contains("is a `sine`, not a `tree`: nothing written"),
            "{err}"
        );
        assert!(!out_file.exists());
        // Pulled into a file of another species: refused, the file intact.
        let tree = s.path("tree.toml");
        let out = s.cet(&[
            "evolve",
            "--species",
            "tree",
            "--population",
            "4",
            "--generations",
            "1",
            "--out",
            arg(&tree),
        ]);
        assert!(out.status.success());
        let tree_before = std::fs::read(&tree).expect("tree");
        let err = s.failing(at, &["pull", &id, "--out", arg(&tree)]);
        assert!(err.contains("nothing written"), "{err}");
        assert_eq!(std::fs::read(&tree).expect("tree"), tree_before);
        // A corrupt thumbnail.
        let bad = s.path("bad.gif");
        std::fs::write(&bad, "this is not a picture").expect("a file");
        let init = s.path("sine.toml");
        let err = s.failing(
            at,
            &[
                "publish",
                "--species",
                "sine",
                "--init",
                arg(&init),
                "--title",
                "x",
                "--thumbnail",
                arg(&bad),
            ],
        );
        assert!(
            err.contains("bad.gif") && err.contains("the thumbnail is not a gif file"),
            "{err}"
        );
        assert_eq!(s.ids(at), before, "nothing was added");
    });
    // An unreachable server, named without its password.
    let s = Setup::new();
    let err = s.failing("postgres://ann:s3cret@127.0.0.1:1/cet", &["list"]);
    assert!(
        err.contains("postgres://ann:***@127.0.0.1:1/cet") && !err.contains("s3cret"),
        "{err}"
    );
}

#[test]
fn an_entry_of_a_species_not_here_is_listed_as_unavailable() {
    let s = Setup::new();
    let lib = s.path("library.sqlite");
    let at = arg(&lib);
    let id = s.publish(at, "ann", "Wave", &[]);
    // Without the sine plugin.
    std::fs::remove_file(
        s.path("plugins")
            .join(cet_e2e::library_file_name("species_sine")),
    )
    .expect("removed");
    let listed = s.library(at, "ann", &["list"]);
    assert!(
        listed.contains("Wave") && listed.contains("unavailable"),
        "{listed}"
    );
    let err = s.failing(at, &["pull", &id, "--out", arg(&s.path("p.toml"))]);
    assert!(
        err.contains("cannot be pulled here") && err.contains("no species `sine`"),
        "{err}"
    );
}
