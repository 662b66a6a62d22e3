//! The library on both real databases: SQLite in a temporary folder and a
//! PostgreSQL server this test starts (`cet_library::testing::PgServer`).
//! A server that cannot start fails the test.

use std::sync::OnceLock;

use cet_library::{
    testing::PgServer, Filter, Library, LibraryError, Lineage, Location, NewEntry, Record, Replay,
    Thumbnail,
};

/// A GIF's signature and a few bytes: what the library checks.
fn thumbnail() -> Thumbnail {
    let mut bytes = b"GIF89a".to_vec();
    bytes.extend([0u8; 32]);
    Thumbnail {
        format: "gif".into(),
        bytes,
    }
}

fn new_entry(title: &str, author: &str, parent: Option<&str>) -> NewEntry {
    NewEntry {
        title: title.into(),
        author: author.into(),
        tags: vec!["walker".into(), "blue".into()],
        notes: "a test".into(),
        species: "tree".into(),
        species_version: "1.0.0".into(),
        plugin_hash: "ab".repeat(32),
        parent: parent.map(str::to_owned),
        record: Record {
            // Values that a decimal round trip could change.
            genes: vec![0.1, 1.0 / 3.0, f32::MIN_POSITIVE, 0.999_999_94, 0.0],
            gene_ids: ["a", "b", "c", "d", "e"].map(String::from).to_vec(),
            lineage: Lineage {
                id: 431,
                generation: 20,
                parents: vec![402, 417],
            },
            replay: Replay {
                terms: vec![("height".into(), 1.25)],
                seed: 0x9e37_79b9_7f4a_7c15,
                duration: 10.0,
                weights: vec![("height".into(), 1.0)],
                gesture: None,
                fitness_plugins: Vec::new(),
            },
        },
        thumbnail: thumbnail(),
    }
}

/// One server for the whole test binary, a database per test.
fn server() -> &'static PgServer {
    static SERVER: OnceLock<PgServer> = OnceLock::new();
    SERVER.get_or_init(|| match PgServer::start() {
        Ok(s) => s,
        Err(e) => panic!("cannot start PostgreSQL for the tests: {e}"),
    })
}

fn postgres(name: &str) -> Location {
    Location::Postgres(server().database(name).expect("a database"))
}

fn sqlite(dir: &tempfile::TempDir) -> Location {
    Location::Sqlite(dir.path().join("library.sqlite"))
}

fn both(name: &str, test: impl Fn(Location)) {
    let dir = tempfile::tempdir().expect("a folder");
    test(sqlite(&dir));
    test(postgres(name));
}

#[test]
fn publish_and_find_round_trip_bit_for_bit() {
    both("round_trip", |at| {
        let mut lib = Library::open(&at).expect("opens");
        assert_eq!(lib.schema_version().expect("a version"), 2);
        let new = new_entry("Blue walker", "ann", None);
        let published = lib.publish(new.clone()).expect("publishes");
        assert_eq!(published.id.len(), 32);
        let found = lib
            .find(published.short_id())
            .expect("found by its short id");
        assert_eq!(found, published);
        let bits = |g: &[f32]| g.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&found.record.genes), bits(&new.record.genes), "{at}");
        assert_eq!(found.tags, vec!["blue", "walker"]);
        // Reopened: the same.
        drop(lib);
        let mut lib = Library::open(&at).expect("reopens");
        assert_eq!(lib.find(&published.id).expect("found"), published);
    });
}

#[test]
fn lineage_ratings_retraction_and_filters() {
    both("lineage", |at| {
        let mut lib = Library::open(&at).expect("opens");
        let root = lib.publish(new_entry("Root", "ann", None)).expect("root");
        let child = lib
            .publish(new_entry("Branch", "bob", Some(root.short_id())))
            .expect("a branch");
        let grandchild = lib
            .publish(new_entry("Twig", "ann", Some(&child.id)))
            .expect("a twig");
        let line = lib.lineage(&child.id).expect("a lineage");
        let view: Vec<(i32, &str, &str)> = line
            .iter()
            .map(|(d, e)| (*d, e.title.as_str(), e.author.as_str()))
            .collect();
        assert_eq!(
            view,
            vec![
                (-1, "Root", "ann"),
                (0, "Branch", "bob"),
                (1, "Twig", "ann")
            ]
        );
        // One rating per member, changeable; the mean.
        lib.rate(&root.id, "bob", 4).expect("rated");
        lib.rate(&root.id, "cy", 2).expect("rated");
        let rated = lib.rate(&root.id, "bob", 5).expect("re-rated");
        assert_eq!(rated.ratings, vec![("bob".into(), 5), ("cy".into(), 2)]);
        assert_eq!(rated.mean_rating(), Some(3.5));
        assert!(matches!(
            lib.rate(&root.id, "bob", 6),
            Err(LibraryError::Invalid(_))
        ));
        // Only the author retracts; a retracted entry is hidden but its
        // lineage still shows it.
        assert!(matches!(
            lib.retract(&child.id, "ann"),
            Err(LibraryError::Invalid(_))
        ));
        lib.retract(&child.id, "bob").expect("retracted");
        let listed: Vec<String> = lib
            .list(&Filter::default())
            .expect("a list")
            .into_iter()
            .map(|e| e.title)
            .collect();
        assert_eq!(listed, vec!["Twig", "Root"]);
        let line = lib.lineage(&grandchild.id).expect("a lineage");
        assert!(line.iter().any(|(_, e)| e.title == "Branch" && e.retracted));
        let by_author = lib
            .list(&Filter {
                author: Some("ann".into()),
                tag: Some("walker".into()),
                ..Filter::default()
            })
            .expect("a list");
        assert_eq!(by_author.len(), 2);
        assert!(lib
            .list(&Filter {
                tag: Some("red".into()),
                ..Filter::default()
            })
            .expect("a list")
            .is_empty());
    });
}

#[test]
fn bad_input_is_a_clear_error_and_changes_nothing() {
    both("bad_input", |at| {
        let mut lib = Library::open(&at).expect("opens");
        let kept = lib.publish(new_entry("Kept", "ann", None)).expect("kept");
        assert!(matches!(
            lib.find("zz-not-hex"),
            Err(LibraryError::Invalid(_))
        ));
        assert!(matches!(
            lib.find("0123456789"),
            Err(LibraryError::NotFound(_))
        ));
        let mut corrupt = new_entry("Corrupt", "ann", None);
        corrupt.thumbnail.bytes = b"not a gif at all, just text".to_vec();
        let e = lib.publish(corrupt).expect_err("a corrupt thumbnail");
        assert!(
            e.to_string().contains("the thumbnail is not a gif file"),
            "{e}"
        );
        let orphan = new_entry("Orphan", "ann", Some("abcdef12"));
        assert!(matches!(
            lib.publish(orphan),
            Err(LibraryError::NotFound(_))
        ));
        let mut untitled = new_entry(" ", "ann", None);
        untitled.title = " ".into();
        assert!(matches!(
            lib.publish(untitled),
            Err(LibraryError::Invalid(_))
        ));
        assert_eq!(lib.count().expect("a count"), 1);
        assert_eq!(lib.find(&kept.id).expect("still there"), kept);
    });
}

#[test]
fn two_publishers_at_once_lose_nothing() {
    both("concurrent", |at| {
        Library::open(&at).expect("created");
        let publishers: Vec<_> = ["ann", "bob"]
            .into_iter()
            .map(|who| {
                let at = at.clone();
                std::thread::spawn(move || {
                    // Its own connection, as another process would have.
                    let mut lib = Library::open(&at).expect("opens");
                    for i in 0..50 {
                        lib.publish(new_entry(&format!("{who} {i}"), who, None))
                            .expect("publishes");
                    }
                })
            })
            .collect();
        for p in publishers {
            p.join().expect("a publisher");
        }
        let mut lib = Library::open(&at).expect("opens");
        assert_eq!(lib.count().expect("a count"), 100, "{at}");
    });
}

#[test]
fn the_first_schema_migrates_to_the_second_keeping_the_tags() {
    both("migration", |at| {
        let mut old = Library::open_at_version(&at, 1).expect("a version 1 library");
        assert_eq!(old.schema_version().expect("a version"), 1);
        let e = old
            .publish(new_entry("Old", "ann", None))
            .expect("published");
        assert_eq!(old.find(&e.id).expect("found").tags, vec!["blue", "walker"]);
        drop(old);
        let mut lib = Library::open(&at).expect("migrated");
        assert_eq!(lib.schema_version().expect("a version"), 2);
        assert_eq!(lib.find(&e.id).expect("found").tags, vec!["blue", "walker"]);
        let tagged = lib
            .list(&Filter {
                tag: Some("walker".into()),
                ..Filter::default()
            })
            .expect("a list");
        assert_eq!(tagged.len(), 1);
    });
}

#[test]
fn a_solo_library_copies_onto_the_team_server_with_ids_and_lineage() {
    let dir = tempfile::tempdir().expect("a folder");
    let mut solo = Library::open(&sqlite(&dir)).expect("solo");
    let a = solo.publish(new_entry("A", "ann", None)).expect("a");
    let b = solo.publish(new_entry("B", "ann", Some(&a.id))).expect("b");
    solo.rate(&a.id, "ann", 3).expect("rated");
    let mut team = Library::open(&postgres("copy")).expect("team");
    assert_eq!(solo.copy_into(&mut team).expect("copied"), (2, 0));
    assert_eq!(solo.copy_into(&mut team).expect("again"), (0, 2));
    assert_eq!(
        team.find(&b.id).expect("b").parent.as_deref(),
        Some(a.id.as_str())
    );
    assert_eq!(team.find(&a.id).expect("a"), solo.find(&a.id).expect("a"));
}

#[test]
fn an_unreachable_server_is_named_without_its_password() {
    let at = Location::parse("postgres://ann:s3cret@127.0.0.1:1/cet");
    let e = match Library::open(&at) {
        Ok(_) => panic!("port 1 answered"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("postgres://ann:***@127.0.0.1:1/cet"), "{e}");
    assert!(!e.contains("s3cret"), "{e}");
}
