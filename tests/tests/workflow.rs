//! The animator's workflow in the session, headless, with real plugins:
//! scores on what is shown and the best found, one running state at a
//! time, favourites that nothing overwrites, bringing back where the user
//! asks, a calm Undo, and Undo that survives a restart.

use std::time::{Duration, Instant};

use cet::{
    plugin::{Catalog, PluginPath},
    session::{Activity, Best, Place, Session},
};

fn session(dir: &std::path::Path, seed: u64) -> Session {
    let path = PluginPath::only(&[dir.to_path_buf()]);
    let mut s = Session::new(Catalog::load(&path), path, seed).expect("a session");
    assert!(s.select_id("tree"));
    s
}

/// Every shown individual's score, once known.
fn scores(s: &Session) -> Vec<Option<f32>> {
    (0..s.population().map_or(0, |p| p.len()))
        .map(|i| s.score(i))
        .collect()
}

/// Ticks until every shown individual has a score.
fn scored(s: &mut Session) {
    let start = Instant::now();
    loop {
        s.tick(1.0 / 60.0);
        let done = scores(s).iter().all(Option::is_some);
        if done && !s.scoring() {
            return;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "never scored");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Ticks until the search for the best so far reports.
fn best(s: &mut Session) -> Best {
    let start = Instant::now();
    loop {
        s.tick(1.0 / 60.0);
        if let Some(b) = s.best_found() {
            return b;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no best found");
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn the_shown_generation_is_scored_and_the_best_is_marked_and_found() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let mut s = session(dir.path(), 3);
    let unscored = s.population().expect("a population").clone();
    scored(&mut s);
    assert_eq!(
        s.population(),
        Some(&unscored),
        "scoring leaves the population as it is"
    );
    let best_index = s.best_shown().expect("a best");
    let top = s.score(best_index).expect("scored");
    assert!(scores(&s).iter().all(|f| f.unwrap_or(0.0) <= top));

    // Offspring bred by hand are scored too.
    s.new_generation();
    assert!(scores(&s).iter().all(Option::is_none));
    scored(&mut s);

    // The best so far is the earlier generation's (kept in History) when
    // it beats every offspring; either way it scores what it says.
    assert!(s.show_best());
    let shown_best = scores(&s).into_iter().flatten().reduce(f32::max).unwrap();
    match best(&mut s) {
        Best::Shown { fitness, index, .. } => {
            assert!(fitness >= top - 1e-6 || (fitness - shown_best).abs() < 1e-6);
            assert_eq!(Some(index), s.best_shown());
        }
        Best::InHistory(incoming) => {
            assert!(incoming.fitness.unwrap() >= shown_best);
            let fresh = s.place(&incoming, Place::Add).expect("placed");
            let added = s.population().unwrap().individuals.last().unwrap().clone();
            assert_eq!(added.id, fresh);
            assert_eq!(added.genes, incoming.genes);
            assert_eq!(added.seed, incoming.seed, "it replays its scored run");
        }
    }

    // New weights: the shown generation is scored again under them (the
    // tree's terms are weighted sums: twice the weights, twice the score).
    scored(&mut s);
    let top_now = scores(&s).into_iter().flatten().reduce(f32::max).unwrap();
    s.update_settings(|st| st.weights.iter_mut().for_each(|w| *w *= 2.0));
    assert!(scores(&s).iter().all(Option::is_none));
    scored(&mut s);
    let again = s.score(s.best_shown().unwrap()).unwrap();
    assert!(
        (again - 2.0 * top_now).abs() <= 1e-3 * again.abs().max(1.0),
        "{again} vs twice {top_now}"
    );
}

#[test]
fn one_way_of_evolving_runs_at_a_time() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let mut s = session(dir.path(), 4);
    assert_eq!(s.activity(), Activity::Idle);
    s.set_running(true);
    assert_eq!(s.activity(), Activity::Clock);
    assert!(s.countdown().is_some());
    s.start_background();
    assert_eq!(s.activity(), Activity::Background);
    assert!(s.countdown().is_none(), "the clock stopped: no countdown");
    assert!(!s.state().unwrap().running);
    s.tick(0.1);
    s.start_explore();
    assert_eq!(
        s.activity(),
        Activity::Explore,
        "exploring stopped Background"
    );
    assert!(!s.background_running());
    s.set_running(true);
    assert_eq!(s.activity(), Activity::Clock, "the clock stopped exploring");
    assert!(!s.exploring());
    s.set_running(false);
    assert_eq!(s.activity(), Activity::Idle);
}

#[test]
fn favourites_survive_background_reset_undo_and_a_restart() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let saved = tempfile::tempdir().expect("a folder");
    let pinned = {
        let mut s = session(dir.path(), 5);
        s.enable_autosave(saved.path().to_path_buf(), false);
        let ind = s.population().unwrap().individuals[2].clone();
        assert!(s.pin(2));
        assert!(!s.pin(2), "pinned once");
        assert!(s.is_pinned(ind.id));
        s.start_background();
        for _ in 0..20 {
            s.tick(0.05);
            std::thread::sleep(Duration::from_millis(5));
        }
        s.stop_background();
        s.settle();
        s.reset_population();
        assert!(s.undo());
        s.reset_population();
        assert_eq!(s.favourites().len(), 1);
        assert_eq!(s.favourites()[0].genes, ind.genes);
        s.favourites()[0].clone()
        // Dropped: saved as quitting saves.
    };
    assert!(saved.path().join("tree-favourites.toml").exists());
    let mut s = Session::new(
        Catalog::load(&PluginPath::only(&[dir.path().to_path_buf()])),
        PluginPath::only(&[dir.path().to_path_buf()]),
        5,
    )
    .unwrap();
    s.enable_autosave(saved.path().to_path_buf(), true);
    assert!(s.select_id("tree"));
    assert_eq!(s.favourites(), std::slice::from_ref(&pinned));
    assert!(
        pinned.seed.is_some(),
        "a favourite keeps its phenotype seed"
    );
    // Brought back into a window the user picks, undoably.
    let before = s.population().unwrap().clone();
    let incoming = s.incoming_favourite(pinned.id).expect("a favourite");
    let fresh = s.place(&incoming, Place::Replace(4)).expect("placed");
    let now = s.population().unwrap();
    assert_eq!(now.individuals[4].id, fresh);
    assert_eq!(now.individuals[4].genes, pinned.genes);
    assert_eq!(now.individuals[4].seed, pinned.seed);
    assert_eq!(now.individuals[3], before.individuals[3]);
    assert!(s.origin(fresh).is_some_and(|o| o.contains("favourite")));
    assert!(s.undo());
    assert_eq!(
        s.population().unwrap().individuals[4].id,
        before.individuals[4].id
    );
    assert!(s.unpin(pinned.id));
    assert!(s.favourites().is_empty());
}

#[test]
fn undo_keeps_unchanged_windows_running_and_survives_a_restart() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let saved = tempfile::tempdir().expect("a folder");
    let (first, bred) = {
        let mut s = session(dir.path(), 6);
        s.enable_autosave(saved.path().to_path_buf(), false);
        let first = s.population().unwrap().individuals.clone();
        s.set_rating(1, 1.0);
        s.new_generation();
        let bred = s.population().unwrap().individuals.clone();
        // Frames drawn: every window has a picture.
        for _ in 0..30 {
            s.tick(1.0 / 60.0);
            std::thread::sleep(Duration::from_millis(2));
        }
        let drawn = |s: &Session| -> Vec<bool> {
            s.live()
                .iter()
                .map(|l| !l.drawing.list.is_empty())
                .collect()
        };
        assert!(drawn(&s).iter().all(|d| *d), "{:?}", drawn(&s));
        s.set_gene(5, 0, 0.123);
        assert!(s.undo());
        // Only window 5 was rebuilt: the others still show their picture.
        let after = drawn(&s);
        assert!(!after[5], "the edited window restarts");
        assert!(
            after.iter().enumerate().all(|(i, d)| i == 5 || *d),
            "{after:?}"
        );
        (first, bred)
    };
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let mut s = Session::new(Catalog::load(&path), path, 6).unwrap();
    s.enable_autosave(saved.path().to_path_buf(), true);
    assert!(s.select_id("tree"));
    let genes = |v: &[cet::genotype::Individual]| -> Vec<Vec<f32>> {
        v.iter().map(|i| i.genes.clone()).collect()
    };
    assert_eq!(genes(&s.population().unwrap().individuals), genes(&bred));
    assert_eq!(s.redo_action(), Some("Gene change"), "Redo came back too");
    assert_eq!(s.undo_action(), Some("New generation"));
    assert!(s.undo(), "Undo works after a restart");
    assert_eq!(genes(&s.population().unwrap().individuals), genes(&first));
}

#[test]
fn a_branched_individual_keeps_its_origin_and_library_link_across_a_restart() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let saved = tempfile::tempdir().expect("a folder");
    let fresh = {
        let mut s = session(dir.path(), 8);
        s.enable_autosave(saved.path().to_path_buf(), false);
        let genes = s.population().unwrap().individuals[1].genes.clone();
        let incoming = cet::session::Incoming {
            species: "tree".into(),
            genes,
            seed: Some(3),
            id: 40,
            parents: Vec::new(),
            generation: 7,
            fitness: None,
            origin: "branched from \"Willow\" by ann (d3d95694)".into(),
            action: "Branch from the library",
            library: Some("d3d95694aaaabbbbccccddddeeeeffff".into()),
        };
        let fresh = s.place(&incoming, Place::Add).expect("placed");
        assert_eq!(
            s.library_link(fresh),
            Some("d3d95694aaaabbbbccccddddeeeeffff")
        );
        fresh
        // Dropping the session saves it.
    };
    let mut s = session(dir.path(), 8);
    s.enable_autosave(saved.path().to_path_buf(), true);
    assert!(s.select_id("tree"));
    assert!(s
        .population()
        .unwrap()
        .individuals
        .iter()
        .any(|i| i.id == fresh));
    assert_eq!(
        s.library_link(fresh),
        Some("d3d95694aaaabbbbccccddddeeeeffff")
    );
    assert!(s.origin(fresh).is_some_and(|o| o.contains("Willow")));
}
