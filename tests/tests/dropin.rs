//! Plugins dropped into a watched folder while the tool runs, and new builds
//! of a loaded species, appear without a restart and without losing work.

use std::fs;

use cet::{
    plugin::{Catalog, PluginPath},
    ui::GuiOptions,
};
use cet_e2e::{artifacts, build_faulty_plugin, library_file_name, ApiChange};
use egui_kittest::kittest::Queryable;

#[test]
fn a_rescan_loads_new_plugins_and_fresh_copies_of_rebuilt_ones() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let mut catalog = Catalog::load(&path);
    assert_eq!(catalog.species().len(), 1);
    assert!(catalog.rescan(&path).is_empty(), "nothing changed yet");

    fs::copy(
        artifacts().plugin("species_albers"),
        dir.path().join(library_file_name("species_albers")),
    )
    .unwrap();
    let report = catalog.rescan(&path);
    assert_eq!(report.added, ["albers"]);
    assert!(catalog.get("albers").is_some() && catalog.get("tree").is_some());

    // A first build of a species, then a new build of it under the same name.
    let target = dir.path().join(library_file_name("faulty"));
    fs::copy(
        build_faulty_plugin("reload-a", "none", ApiChange::None),
        &target,
    )
    .unwrap();
    assert_eq!(catalog.rescan(&path).added, ["faulty"]);
    let old = catalog.get("faulty").unwrap().clone();
    assert!(old.build(&[0.5], 1).is_ok());
    fs::copy(
        build_faulty_plugin("reload-b", "error-build", ApiChange::None),
        &target,
    )
    .unwrap();
    let report = catalog.rescan(&path);
    assert_eq!(
        report.replaced,
        ["faulty"],
        "{report:?} {:?}",
        catalog.errors()
    );
    let new = catalog.get("faulty").unwrap();
    // The new code runs; the old library is still loaded for what uses it.
    let err = new
        .build(&[0.5], 1)
        .err()
        .expect("the new build refuses")
        .to_string();
    assert!(err.contains("these genes make no dot"), "{err}");
    assert!(old.build(&[0.5], 1).is_ok());
    assert_eq!(new.origin().to_string(), target.display().to_string());
    assert_eq!(catalog.species().len(), 3);
    assert!(catalog.errors().is_empty(), "{:?}", catalog.errors());
}

#[test]
fn a_plugin_copied_into_the_watched_folder_appears_in_the_running_tool() {
    let dir = tempfile::tempdir().unwrap();
    fs::copy(
        artifacts().plugin("species_tree"),
        dir.path().join(library_file_name("species_tree")),
    )
    .unwrap();
    let mut h = cet_e2e::app(dir.path(), Some("tree"), 0, |_| {});
    h.run_steps(3);
    h.state_mut().session.set_rating(2, 0.5);
    let before = h.state().session.population().unwrap().clone();
    assert!(h.query_by_label("Homage to the Square").is_none());

    fs::copy(
        artifacts().plugin("species_albers"),
        dir.path().join(library_file_name("species_albers")),
    )
    .unwrap();
    h.run_steps(150); // the folder is looked at every two seconds
    assert!(
        h.query_by_label("Homage to the Square").is_some(),
        "albers appeared in the species list"
    );
    assert_eq!(h.state().session.population().unwrap(), &before);
    assert_eq!(h.state().session.rating(2), 0.5);
    h.get_by_label("Homage to the Square").click();
    h.run_steps(3);
    assert_eq!(h.state().session.species().unwrap().id(), "albers");
    assert_eq!(h.state().session.live().len(), 12);
}

#[test]
fn a_rebuilt_species_keeps_its_population_in_the_running_tool() {
    let dir = tempfile::tempdir().unwrap();
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let target = dir.path().join(library_file_name("faulty"));
    fs::copy(
        build_faulty_plugin("keep-a", "none", ApiChange::None),
        &target,
    )
    .unwrap();
    let catalog = Catalog::load(&path);
    let mut session = cet::ui::session(catalog, path, &GuiOptions::default()).unwrap();
    session.new_generation();
    let before = session.population().unwrap().clone();
    assert!(session.live().iter().all(|l| l.phenotype.is_some()));

    fs::copy(
        build_faulty_plugin("keep-b", "error-build", ApiChange::None),
        &target,
    )
    .unwrap();
    let report = session.rescan_plugins();
    assert_eq!(report.replaced, ["faulty"]);
    assert_eq!(session.population().unwrap(), &before);
    // The windows now run the new build's code.
    let fault = session.live()[0].fault.clone().unwrap_or_default();
    assert!(fault.contains("these genes make no dot"), "{fault}");
    assert!(session
        .notices()
        .iter()
        .any(|n| n.text.contains("reloaded")));
}

#[test]
fn a_fitness_plugin_dropped_in_attaches_to_the_species_it_applies_to() {
    let dir = cet_e2e::plugin_folder(&["species-tree"]);
    let path = PluginPath::only(&[dir.path().to_path_buf()]);
    let mut catalog = Catalog::load(&path);
    assert_eq!(catalog.get("tree").unwrap().fitness_count(), 1);

    let symmetry = cet_e2e::plugin("fitness-symmetry");
    let target = dir.path().join(symmetry.file_name().unwrap());
    fs::copy(&symmetry, &target).unwrap();
    let report = catalog.rescan(&path);
    assert!(report.fitness_changed, "{report:?}");
    assert_eq!(report.replaced, ["tree"], "its terms changed");
    let tree = catalog.get("tree").unwrap();
    let ids: Vec<&str> = tree
        .manifest()
        .fitness
        .iter()
        .map(|f| f.id.as_str())
        .collect();
    assert_eq!(ids, ["space-filling", "symmetry"]);
    assert_eq!(catalog.fitness_plugins().len(), 1);

    // An evaluation measures the picture's symmetry once it is weighted.
    let mut population = cet::genotype::Population::random(
        tree.manifest(),
        4,
        &mut cet::seed::rng(1, cet::seed::Stream::Init, 0),
    );
    let mut settings = cet::engine::Settings::for_species(tree.manifest());
    settings.weights[1] = 1.0;
    let engine = cet::engine::Engine::new(1, Some(1)).unwrap();
    let evaluated = engine.evaluate(tree, &mut population, &settings);
    for o in &evaluated.outcomes {
        let (terms, _) = o.as_ref().expect("evaluated");
        assert!(terms[1] > 0.0 && terms[1] <= 1.0, "{terms:?}");
    }
    // Unweighted, it does not run: its term reads 0.
    settings.weights[1] = 0.0;
    let evaluated = engine.evaluate(tree, &mut population, &settings);
    assert!(evaluated
        .outcomes
        .iter()
        .all(|o| o.as_ref().is_ok_and(|(t, _)| t[1] == 0.0)));
}
