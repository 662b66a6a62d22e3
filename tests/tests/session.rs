//! The interface's session without any window: the real plugins, a
//! generation bred from ratings, undo, and the biological clock evaluating
//! through the engine, all headless (`cet::session` needs no `gui`
//! feature).

use cet::{
    genotype::Population,
    plugin::{Catalog, PluginPath},
    session::Session,
};

#[test]
fn the_session_breeds_undoes_and_runs_its_clock_without_a_window() {
    let dir = cet_e2e::plugin_folder(&["species-tree", "fitness-symmetry"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let mut s = Session::new(Catalog::load(&path), path, 7).expect("a session");
    assert!(s.select_id("tree"));
    assert_eq!(s.live().len(), 12);
    let first = s.population().expect("a population").clone();

    // The user's favourite becomes everybody's parent.
    s.set_rating(4, 1.0);
    s.new_generation();
    let bred = s.population().expect("a population").clone();
    assert_eq!(bred.generation, first.generation + 1);
    assert!(bred
        .individuals
        .iter()
        .all(|i| i.parents.contains(&first.individuals[4].id)));
    assert!(s.undo());
    assert_eq!(s.population(), Some(&first));
    assert!(s.redo());
    assert_eq!(s.population(), Some(&bred));

    // The clock, with the plugin's symmetry weighted: when it runs out the
    // engine scores the generation and breeds the next.
    s.update_settings(|st| {
        st.duration = 0.5;
        st.weights = vec![0.0, 1.0];
    });
    cet_e2e::run_out_clock(&mut s, 0.5);
    // The worker evaluates; the windows go on moving meanwhile.
    assert_eq!(s.population().map(|p| p.generation), Some(bred.generation));
    assert_eq!(s.live().len(), 12);
    assert!(s.live().iter().all(|l| l.phenotype.is_some()));
    s.tick(1.0 / 60.0);
    s.settle();
    assert!(!s.judging());
    let history = &s.state().expect("the tree's state").history;
    let last = history.last().expect("a generation was evaluated");
    assert_eq!(last.mean_terms.len(), 2, "space filling and symmetry");
    assert!(last.mean_terms[1] > 0.0, "the plugin measured: {last:?}");
    assert!(s.population().expect("a population").generation > bred.generation);
}

/// A weight on a fitness plugin's function is part of the saved session: a
/// new session over the same folder finds it again, next to the species'
/// own weights, and the genotype file names the plugin it comes from.
#[test]
fn a_saved_session_keeps_the_weight_of_a_fitness_plugins_function() {
    let dir = cet_e2e::plugin_folder(&["species-tree", "fitness-symmetry"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let saved = tempfile::tempdir().expect("a folder");
    {
        let mut s = Session::new(Catalog::load(&path), path.clone(), 7).expect("a session");
        s.enable_autosave(saved.path().to_path_buf(), false);
        assert!(s.select_id("tree"));
        s.update_settings(|st| st.weights = vec![0.5, 2.5]);
        s.new_generation();
        // Dropping the session saves it, as quitting does.
    }
    let file = std::fs::read_to_string(saved.path().join("tree.toml")).expect("tree's file");
    assert!(
        file.contains("term = \"symmetry\"\nweight = 2.5\nplugin = \"symmetry\""),
        "{file}"
    );
    let mut s = Session::new(Catalog::load(&path), path, 7).expect("a session");
    s.enable_autosave(saved.path().to_path_buf(), true);
    assert!(s.select_id("tree"));
    let state = s.state().expect("tree's state");
    assert_eq!(state.settings.weights, vec![0.5, 2.5]);
    assert_eq!(s.population().map(|p| p.generation), Some(1));
}

/// The earlier generations are saved with the session, one file each: after
/// a restart the History panel and family trees reach as far as before, and
/// a fresh session starts without them.
#[test]
fn the_history_and_family_trees_survive_a_restart() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let saved = tempfile::tempdir().expect("a folder");
    let (past, tree) = {
        let mut s = Session::new(Catalog::load(&path), path.clone(), 3).expect("a session");
        s.enable_autosave(saved.path().to_path_buf(), false);
        assert!(s.select_id("tree"));
        for _ in 0..3 {
            s.new_generation();
        }
        s.autosave_now();
        let tree = s.family_tree(0, 3).expect("a family tree");
        assert_eq!(tree.missing(), 0);
        assert!(tree.members.len() > 3, "parents and grandparents");
        (s.past_generations().to_vec(), tree)
    };
    assert_eq!(past.len(), 3);
    let files = std::fs::read_dir(saved.path().join("tree-history"))
        .expect("the history folder")
        .count();
    assert_eq!(files, 3, "one file per earlier generation");

    let mut s = Session::new(Catalog::load(&path), path.clone(), 3).expect("a session");
    s.enable_autosave(saved.path().to_path_buf(), true);
    assert!(s.select_id("tree"));
    assert_eq!(s.past_generations(), &past[..]);
    assert_eq!(s.family_tree(0, 3), Some(tree));
    // The next generation is numbered after the restored ones.
    s.new_generation();
    s.autosave_now();
    assert_eq!(s.past_generations().len(), 4);
    drop(s);
    let s = {
        let mut s = Session::new(Catalog::load(&path), path.clone(), 3).expect("a session");
        s.enable_autosave(saved.path().to_path_buf(), true);
        assert!(s.select_id("tree"));
        s
    };
    assert_eq!(s.past_generations().len(), 4);
    assert_eq!(s.past_generations()[..3], past[..]);
    drop(s);

    let mut s = Session::new(Catalog::load(&path), path, 3).expect("a session");
    s.enable_autosave(saved.path().to_path_buf(), false);
    assert!(s.select_id("tree"));
    assert!(s.past_generations().is_empty());
    assert!(
        !saved.path().join("tree-history").exists(),
        "a fresh session starts anew"
    );
}

/// What the user does while the engine evaluates is done to the generation
/// on screen: New generation breeds once (the evaluation is dropped), and
/// stopping the engine stops it.
#[test]
fn the_users_action_during_an_evaluation_wins_over_it() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let mut s = Session::new(Catalog::load(&path), path, 5).expect("a session");
    assert!(s.select_id("tree"));
    s.update_settings(|st| st.duration = 0.25);
    let run_out = |s: &mut Session| cet_e2e::run_out_clock(s, 0.25);
    run_out(&mut s);
    let generation = s.population().map(|p| p.generation);
    s.new_generation();
    assert!(!s.judging());
    s.settle();
    assert_eq!(
        s.population().map(|p| p.generation),
        generation.map(|g| g + 1)
    );
    assert!(
        s.state().expect("state").history.is_empty(),
        "the evaluation was dropped"
    );
    assert_eq!(s.undo_action(), Some("New generation"));

    run_out(&mut s);
    let generation = s.population().map(|p| p.generation);
    s.set_running(false);
    s.settle();
    for _ in 0..10 {
        s.tick(1.0 / 60.0);
    }
    assert_eq!(s.population().map(|p| p.generation), generation);
}

/// What a preview shows is the run that was scored (issue 23): every
/// individual carries the phenotype seed it was evaluated with, and a
/// phenotype built from it for display moves frame for frame as the
/// evaluated one did and measures the same terms, wherever the
/// individual sits. The species is seeded (its swarm starts at random),
/// so the old preview seed, the individual's id, replays another run.
#[test]
fn a_seeded_species_preview_replays_its_evaluation_frame_for_frame() {
    use cet::plugin::{evaluate, DrawLimits, STEP_DT};
    let dir = cet_e2e::plugin_folder(&["species-swarm"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let mut s = Session::new(Catalog::load(&path), path, 11).expect("a session");
    assert!(s.select_id("swarm"));
    s.update_settings(|st| st.duration = 0.5);
    cet_e2e::run_out_clock(&mut s, 0.5);
    s.tick(1.0 / 60.0);
    s.settle();
    let species = s.species().expect("swarm").clone();
    let weights = s.state().expect("state").settings.weights.clone();
    let steps = (0.5 / STEP_DT).round() as usize;
    let scored = s
        .past_generations()
        .last()
        .expect("a generation was scored")
        .clone();
    let mut other_runs = 0;
    // Reversed: where an individual sits does not change what it replays.
    for ind in scored.individuals.iter().rev() {
        let fitness = ind.fitness.expect("scored");
        let seed = s.replay_seed(ind);
        assert_eq!(Some(seed), ind.seed, "#{} carries its seed", ind.id);
        let measured = evaluate(&species, &ind.genes, seed, steps, None).expect("evaluates");
        let score = cet::engine::weighted_score(species.manifest(), &weights, &measured.terms)
            .expect("a score");
        assert_eq!(score, fitness, "#{} replays the scored run", ind.id);
        // Frame for frame: the preview's phenotype against a measured one.
        let limits = DrawLimits::default();
        let mut shown = species.build(&ind.genes, seed).expect("builds");
        let mut evaluated = species
            .build_measured(&ind.genes, seed, 0.5, STEP_DT)
            .expect("builds");
        let (mut a, mut b) = (Default::default(), Default::default());
        for step in 0..steps {
            shown.step(STEP_DT).expect("steps");
            evaluated.step(STEP_DT).expect("steps");
            shown.draw(&mut a, &limits).expect("draws");
            evaluated.draw(&mut b, &limits).expect("draws");
            assert!(a == b, "#{} differs at step {step}", ind.id);
        }
        let old = evaluate(&species, &ind.genes, ind.id, steps, None).expect("evaluates");
        other_runs += usize::from(old.terms != measured.terms);
    }
    assert!(
        other_runs > 0,
        "the id as a seed replays the same runs: not a seeded species"
    );
}

/// The clock breeds more offspring than the grid shows and shows the
/// fittest (issue 22): the twelve shown are exactly the best twelve, best
/// first, of the brood of 40 bred from the generation it judged, the
/// header says so, the rest of the brood breeds beside them, and breeding
/// by hand still breeds the twelve.
#[test]
fn the_clock_shows_the_fittest_of_a_larger_brood() {
    use cet::engine::{Engine, Run};
    let dir = cet_e2e::plugin_folder(&["species-tree", "fitness-symmetry"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let mut s = Session::new(Catalog::load(&path), path, 7).expect("a session");
    assert!(s.select_id("tree"));
    s.update_settings(|st| {
        st.duration = 0.5;
        st.weights = vec![1.0, 0.0];
        st.offspring = 40;
    });
    let judged = s.population().expect("a population").clone();
    cet_e2e::run_out_clock(&mut s, 0.5);
    s.settle();
    let shown = s.population().expect("a population").clone();
    assert_eq!(shown.len(), 12);
    assert_eq!(shown.generation, judged.generation + 1);
    assert_eq!(s.live().len(), 12);
    assert_eq!(s.chosen_from(), Some(40), "the header names the brood");

    // The same brood, bred and judged here.
    let species = s.species().expect("the tree").clone();
    let settings = s.state().expect("its state").settings.clone();
    let engine = Engine::new(7, None).expect("an engine");
    let mut run = Run::new(
        engine.clone(),
        species.clone(),
        settings.clone(),
        judged,
        Default::default(),
    );
    let scored = run.evaluate();
    run.breed(&scored, &[]);
    let mut brood = run.population;
    assert_eq!(brood.len(), 40);
    let evaluated = engine.evaluate(&species, &mut brood, &settings);
    let mut ranked: Vec<(f32, u64)> = evaluated
        .scores()
        .iter()
        .zip(&brood.individuals)
        .map(|(f, i)| (f.unwrap_or(f32::NEG_INFINITY), i.id))
        .collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    assert!(ranked[0].0 > ranked[39].0, "the brood differs: {ranked:?}");
    let fittest: Vec<u64> = ranked.iter().take(12).map(|r| r.1).collect();
    let ids: Vec<u64> = shown.individuals.iter().map(|i| i.id).collect();
    assert_eq!(ids, fittest);
    assert!(shown.individuals.iter().all(|i| i.fitness.is_none()));
    // Their tags show the scores the selection found at once, without
    // scoring them again.
    assert_eq!(s.score(0), Some(ranked[0].0));
    assert_eq!(s.score(11), Some(ranked[11].0));

    // The rest of the brood breeds beside the twelve: the next generation
    // descends from both, a run of 40 of which the grid is the best part.
    let reserve: Vec<u64> = ranked.iter().skip(12).map(|r| r.1).collect();
    cet_e2e::run_out_clock(&mut s, 0.5);
    s.settle();
    let next = s.population().expect("a population").clone();
    assert_eq!(next.generation, shown.generation + 1);
    let parents: Vec<u64> = next
        .individuals
        .iter()
        .flat_map(|i| i.parents.clone())
        .collect();
    assert!(parents
        .iter()
        .all(|p| ids.contains(p) || reserve.contains(p)));
    assert!(
        parents.iter().any(|p| reserve.contains(p)),
        "no parent from the reserve: {parents:?}"
    );

    // By hand, the user's choice is the generation: twelve, not chosen.
    s.set_rating(0, 1.0);
    s.new_generation();
    assert_eq!(s.population().map(|p| p.len()), Some(12));
    assert_eq!(s.chosen_from(), None);
}

/// The rest of the brood is kept with the session: after a restart the
/// header still names the brood and the next generation breeds from all
/// of it; once the weights change, its scores no longer compare and its
/// file goes.
#[test]
fn the_rest_of_the_brood_is_saved_with_the_session() {
    let dir = cet_e2e::plugin_folder(&["species-tree", "fitness-symmetry"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let saved = tempfile::tempdir().expect("a folder");
    let file = saved.path().join("tree-reserve.toml");
    let shown = {
        let mut s = Session::new(Catalog::load(&path), path.clone(), 7).expect("a session");
        s.enable_autosave(saved.path().to_path_buf(), false);
        assert!(s.select_id("tree"));
        s.update_settings(|st| {
            st.duration = 0.5;
            st.weights = vec![1.0, 0.0];
            st.offspring = 40;
        });
        cet_e2e::run_out_clock(&mut s, 0.5);
        s.settle();
        assert_eq!(s.chosen_from(), Some(40));
        s.autosave_now();
        s.population().expect("a population").clone()
    };
    let species = Catalog::load(&path).get("tree").expect("the tree").clone();
    let rest = Population::load(&file, species.manifest()).expect("the reserve's file");
    assert_eq!(rest.len(), 28);
    assert_eq!(rest.generation, shown.generation);
    assert!(rest.individuals.iter().all(|i| i.fitness.is_some()));
    let reserve: Vec<u64> = rest.individuals.iter().map(|i| i.id).collect();

    let mut s = Session::new(Catalog::load(&path), path, 7).expect("a session");
    s.enable_autosave(saved.path().to_path_buf(), true);
    assert!(s.select_id("tree"));
    assert_eq!(s.population().map(|p| p.generation), Some(shown.generation));
    assert_eq!(
        s.chosen_from(),
        Some(40),
        "the header still names the brood"
    );
    cet_e2e::run_out_clock(&mut s, 0.5);
    s.settle();
    let parents: Vec<u64> = s
        .population()
        .expect("a population")
        .individuals
        .iter()
        .flat_map(|i| i.parents.clone())
        .collect();
    assert!(
        parents.iter().any(|p| reserve.contains(p)),
        "no parent from the saved reserve: {parents:?}"
    );
    // New weights: the reserve's scores are under the old ones.
    s.update_settings(|st| st.weights = vec![0.5, 1.0]);
    s.autosave_now();
    assert!(!file.exists(), "the reserve outlived its weights");

    // While Background runs, a save keeps its latest generation with the
    // rest of that generation's brood (as a crash would find them).
    let before = s.population().expect("a population").generation;
    s.start_background();
    let mut saved_generation = before;
    for _ in 0..400 {
        s.tick(0.05);
        std::thread::sleep(std::time::Duration::from_millis(10));
        s.autosave_now();
        let pop = Population::load(&saved.path().join("tree.toml"), species.manifest())
            .expect("tree's file");
        saved_generation = pop.generation;
        if saved_generation > before {
            break;
        }
    }
    assert!(saved_generation > before, "Background saved no generation");
    let rest = Population::load(&file, species.manifest()).expect("the reserve's file");
    assert_eq!(rest.generation, saved_generation);
    assert_eq!(rest.len(), 28);
    s.stop_background();
    s.settle();
}
