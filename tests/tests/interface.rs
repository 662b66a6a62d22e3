//! The real interface (egui_kittest driving the eframe app) with the real
//! plugins: every test below clicks, holds and drags as a user would.

use cet::ui::CetApp;
use cet_e2e::{copy_shipped_plugins, SHIPPED};
use eframe::egui;
use egui_kittest::{kittest::Queryable, Harness};

/// The app over copies of the shipped plugins, tree first.
fn harness() -> (Harness<'static, CetApp>, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let h = cet_e2e::app(dir.path(), Some("tree"), 3, |_| {});
    assert_eq!(h.state().session.catalog().species().len(), SHIPPED.len());
    (h, dir)
}

fn genes(h: &Harness<'_, CetApp>) -> Vec<Vec<f32>> {
    h.state()
        .session
        .population()
        .unwrap()
        .individuals
        .iter()
        .map(|i| i.genes.clone())
        .collect()
}

#[test]
fn switching_species_and_back_keeps_the_population() {
    let (mut h, _dir) = harness();
    let before = h.state().session.population().unwrap().clone();
    h.get_by_label("Homage to the Square").click();
    h.run_steps(3);
    assert_eq!(h.state().session.species().unwrap().id(), "albers");
    h.get_by_label("Tree biomorph").click();
    h.run_steps(3);
    assert_eq!(h.state().session.species().unwrap().id(), "tree");
    assert_eq!(h.state().session.population().unwrap(), &before);
}

#[test]
fn a_genome_slider_changes_the_genes() {
    let (mut h, _dir) = harness();
    let before = genes(&h);
    h.get_all_by_label("genes").nth(2).unwrap().click();
    h.run_steps(3);
    // The tree's third gene is "Angle 1".
    h.get_by_role_and_label(egui::Role::Slider, "Angle 1")
        .set_value_accesskit(0.125);
    h.run_steps(3);
    let after = genes(&h);
    assert_eq!(after[2][2], 0.125);
    assert_eq!(after[2][3..], before[2][3..]);
    assert_eq!(after[0], before[0]);
}

#[test]
fn holding_on_a_window_raises_its_fitness_to_at_most_one() {
    let (mut h, _dir) = harness();
    let rect = h.get_by_label("individual 1").rect();
    let pos = rect.center();
    h.hover_at(pos);
    h.drag_at(pos);
    h.run_steps(60); // one second held
    let after_one = h.state().session.rating(1);
    assert!((0.4..0.6).contains(&after_one), "{after_one}");
    h.run_steps(240); // four more seconds
    assert_eq!(h.state().session.rating(1), 1.0);
    h.drop_at(pos);
    h.run_steps(2);
    assert_eq!(h.state().session.rating(0), 0.0);
    // Dragging the thermometer down lowers it.
    let thermo = egui::pos2(rect.left() + 4.0, rect.bottom() - rect.height() * 0.25);
    h.hover_at(thermo);
    h.drag_at(thermo);
    h.run_steps(2);
    h.drop_at(thermo);
    h.run_steps(1);
    let lowered = h.state().session.rating(1);
    assert!((0.15..0.35).contains(&lowered), "{lowered}");
}

#[test]
fn a_new_generation_with_one_rated_individual_descends_from_it() {
    let (mut h, _dir) = harness();
    h.state_mut().session.set_rating(4, 0.8);
    let parent = h.state().session.population().unwrap().individuals[4].id;
    h.get_by_label("New generation").click();
    h.run_steps(3);
    let pop = h.state().session.population().unwrap();
    assert_eq!(pop.generation, 1);
    assert!(
        pop.individuals.iter().all(|i| i.parents == vec![parent]),
        "{:?}",
        pop.individuals
    );
    // The asexual tool: arm it, click a window.
    let chosen = pop.individuals[7].id;
    h.get_by_label("Asexual parent").click();
    h.run_steps(2);
    let rect = h.get_by_label("individual 7").rect();
    h.hover_at(rect.center());
    h.get_by_label("individual 7").click();
    h.run_steps(3);
    let pop = h.state().session.population().unwrap();
    assert_eq!(pop.generation, 2);
    assert!(pop.individuals.iter().all(|i| i.parents == vec![chosen]));
}

#[test]
fn the_engine_makes_a_new_generation_after_one_clock_period() {
    let (mut h, _dir) = harness();
    h.state_mut().session.update_settings(|s| s.duration = 1.0);
    h.get_by_label("Start evolution").click();
    h.run_steps(2);
    assert!(h.state().session.countdown().is_some());
    assert_eq!(h.state().session.population().unwrap().generation, 0);
    h.run_steps(70);
    // The clock ran out at frame 60; the worker's evaluation lands when done.
    h.state_mut().session.settle();
    assert_eq!(h.state().session.population().unwrap().generation, 1);
    assert_eq!(h.state().session.state().unwrap().history.len(), 1);
    h.get_by_label("Stop evolution").click();
    h.run_steps(80);
    assert_eq!(h.state().session.population().unwrap().generation, 1);
    assert!(h.state().session.countdown().is_none());
}

#[test]
fn background_evolution_adds_points_to_the_graph_and_stops_on_a_click() {
    let (mut h, _dir) = harness();
    h.get_by_label("Background").click();
    h.run_steps(2);
    assert!(h.state().session.background_running());
    let mut waited = 0;
    while h.state().session.state().unwrap().history.len() < 3 && waited < 600 {
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.run_steps(1);
        waited += 1;
    }
    assert!(h.state().session.state().unwrap().history.len() >= 3);
    // The header follows the generations bred, not the population shown
    // before Background started.
    h.run_steps(1);
    let reached = h
        .state()
        .session
        .state()
        .unwrap()
        .history
        .last()
        .unwrap()
        .generation
        + 1;
    assert!(
        h.query_by_label(&format!("generation {reached}")).is_some()
            || h.query_by_label(&format!("generation {}", reached + 1))
                .is_some(),
        "the header shows generation {reached}"
    );
    h.get_by_label("Evolving in the background").click();
    h.run_steps(1);
    // The worker ends its generation; the window does not wait for it.
    let mut waited = 0;
    while h.state().session.background_running() && waited < 600 {
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.run_steps(1);
        waited += 1;
    }
    assert!(!h.state().session.background_running());
    let generation = h.state().session.population().unwrap().generation as usize;
    assert!(
        generation >= 3,
        "the evolved population is shown: generation {generation}"
    );
    assert_eq!(h.state().session.live().len(), 12);
}

#[test]
fn loading_a_bad_genotype_file_shows_the_error_and_changes_nothing() {
    let (mut h, dir) = harness();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "format = 1\nspecies = \"tree\"\n").unwrap();
    let before = h.state().session.population().unwrap().clone();
    h.get_by_label("Load population…").click();
    h.run_steps(2);
    h.get_all_by_role(egui::Role::TextInput)
        .next()
        .unwrap()
        .set_text_value_accesskit(bad.to_str().unwrap());
    h.run_steps(2);
    h.get_by_label("Load").click();
    h.run_steps(3);
    let notices = h.state().session.notices().to_vec();
    let last = notices.last().unwrap();
    assert!(
        last.error && last.text.contains("bad.toml") && last.text.contains("missing field"),
        "{last:?}"
    );
    assert_eq!(h.state().session.population().unwrap(), &before);
    // The message is on screen.
    assert!(h.query_by_label_contains("missing field").is_some());
}

/// The app over the stick figure (a species with a tracked head, which the
/// gesture tool needs) and the shipped plugins, the figure shown.
fn figure_harness() -> (Harness<'static, CetApp>, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let lib = cet_e2e::plugin("species-figure2d");
    let name = lib.file_name().unwrap();
    std::fs::copy(&lib, dir.path().join(name)).unwrap();
    let h = cet_e2e::app(dir.path(), Some("figure2d"), 3, |_| {});
    (h, dir)
}

#[test]
fn the_gesture_tool_is_offered_only_for_species_with_a_head() {
    let (h, _dir) = harness();
    // The tree tracks no head.
    use egui_kittest::kittest::NodeT;
    assert!(h
        .get_by_label("Draw gesture")
        .accesskit_node()
        .is_disabled());
}

#[test]
fn a_gesture_saved_from_the_window_loads_back_and_cet_evolve_reads_it() {
    let (mut h, dir) = figure_harness();
    let points = (0..=20).map(|k| phenotype_api::GesturePoint {
        x: k as f32 * 0.05,
        y: 1.2 + 0.1 * (k as f32 * 0.3).sin(),
        t: k as f32 * 0.05,
    });
    let drawn =
        phenotype_api::Gesture::on_plane(points, phenotype_api::GestureAlgorithm::DIRECTION_SPEED);
    h.state_mut().session.set_gesture(Some(drawn.clone()));
    h.run_steps(2);
    let file = dir.path().join("stroke.toml");
    h.get_by_label("Save gesture…").click();
    h.run_steps(2);
    h.get_all_by_role(egui::Role::TextInput)
        .next()
        .unwrap()
        .set_text_value_accesskit(file.to_str().unwrap());
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(3);
    assert!(file.exists(), "{:?}", h.state().session.notices());
    h.get_by_label("Clear gesture").click();
    h.run_steps(2);
    h.get_by_label("Load gesture…").click();
    h.run_steps(2);
    h.get_all_by_role(egui::Role::TextInput)
        .next()
        .unwrap()
        .set_text_value_accesskit(file.to_str().unwrap());
    h.run_steps(2);
    h.get_by_label("Load").click();
    h.run_steps(3);
    let loaded = h.state().session.state().unwrap().settings.gesture.clone();
    let loaded = loaded.expect("the file became the gesture again");
    assert_eq!(loaded.points.len(), drawn.points.len());
    assert_eq!(loaded.algorithm, drawn.algorithm);
    for (a, b) in loaded.points.iter().zip(drawn.points.iter()) {
        assert!((a.x - b.x).abs() < 1e-5 && (a.y - b.y).abs() < 1e-5 && (a.t - b.t).abs() < 1e-5);
    }
    // The same file drives `cet evolve --gesture`.
    let plugins = dir.path().to_str().unwrap();
    cet_e2e::cet_ok(&[
        "--plugins-only",
        "--plugins",
        plugins,
        "evolve",
        "--species",
        "figure2d",
        "--population",
        "4",
        "--generations",
        "1",
        "--gesture",
        file.to_str().unwrap(),
    ]);
}

/// Draws a stroke into window 3 with the gesture tool, as a user drags the
/// mouse: left to right and upwards, over about 2/3 s.
fn draw_a_stroke(h: &mut Harness<'static, CetApp>) {
    h.get_by_label("Draw gesture").click();
    h.run_steps(2);
    let rect = h.get_by_label("individual 3").rect();
    let start = rect.left_center() + egui::vec2(30.0, 0.0);
    h.hover_at(start);
    h.drag_at(start);
    h.run_steps(2);
    for k in 1..=20 {
        h.hover_at(start + egui::vec2(k as f32 * 6.0, -(k as f32) * 2.0));
        h.run_steps(2);
    }
    h.drop_at(start + egui::vec2(120.0, -40.0));
    h.run_steps(2);
}

/// Issue 22: a stroke drawn in the window scores the population exactly as
/// `cet evolve --gesture` scores it with the same stroke saved as a file.
#[test]
fn a_drawn_gesture_scores_as_cet_evolve_scores_its_file() {
    let (mut h, dir) = figure_harness();
    draw_a_stroke(&mut h);
    let (stroke, population) = (dir.path().join("drawn.toml"), dir.path().join("pop.toml"));
    {
        let s = &mut h.state_mut().session;
        assert!(
            s.state().unwrap().settings.gesture.is_some(),
            "a stroke was drawn"
        );
        assert!(s.save_gesture(&stroke), "{:?}", s.notices());
        assert!(s.save(&population), "{:?}", s.notices());
        // The window's clock, shortened, evaluates the population.
        s.update_settings(|st| st.duration = 2.0);
        cet_e2e::run_out_clock(s, 2.0);
        s.settle();
    }
    let manifest = h.state().session.species().unwrap().manifest().clone();
    let gesture_term = manifest
        .fitness
        .iter()
        .position(|f| f.id.as_str() == "gesture")
        .unwrap();
    let history = &h.state().session.state().unwrap().history;
    let window = history.last().expect("the clock evaluated").mean_terms[gesture_term];
    assert!(window > 0.0, "the drawn stroke was scored: {window}");
    let log = dir.path().join("log.csv");
    let size = h.state().session.population().unwrap().len();
    let (header, rows) = cet_e2e::evolve(
        dir.path(),
        "figure2d",
        size,
        0,
        &[
            "--init",
            cet_e2e::arg(&population),
            "--duration",
            "2",
            "--gesture",
            cet_e2e::arg(&stroke),
        ],
        &log,
    );
    let col = header.iter().position(|c| c == "mean_gesture").unwrap();
    assert_eq!(rows[0][col] as f32, window, "cet evolve against the window");
}

#[test]
fn a_gesture_drawn_into_a_window_is_kept_with_its_timing() {
    let (mut h, _dir) = figure_harness();
    draw_a_stroke(&mut h);
    let gesture = h.state().session.state().unwrap().settings.gesture.clone();
    let gesture = gesture.expect("the stroke became the gesture");
    assert!(
        gesture.points.len() >= 10,
        "{} points",
        gesture.points.len()
    );
    // Drawn left to right and upwards (plane y is up), over about 2/3 s.
    let (first, last) = (gesture.points[0], gesture.points[gesture.points.len() - 1]);
    assert!(
        last.x > first.x && last.y > first.y,
        "{first:?} -> {last:?}"
    );
    assert!(gesture.points.windows(2).all(|w| w[1].t >= w[0].t));
    assert!(
        (0.4..1.2).contains(&gesture.duration()),
        "{}",
        gesture.duration()
    );
    // A stroke drawn now is compared by its shape (the comparison that
    // learns: issue 22).
    assert_eq!(gesture.algorithm, phenotype_api::GestureAlgorithm::SHAPE);
    // No fitness was given while drawing.
    assert_eq!(h.state().session.rating(3), 0.0);
    h.get_by_label("Clear gesture").click();
    h.run_steps(2);
    assert!(h
        .state()
        .session
        .state()
        .unwrap()
        .settings
        .gesture
        .is_none());
}

#[test]
fn a_faulty_plugin_shows_its_fault_and_the_rest_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let faulty =
        cet_e2e::build_faulty_plugin("ui-panic-step", "panic-step", cet_e2e::ApiChange::None);
    std::fs::copy(&faulty, dir.path().join(faulty.file_name().unwrap())).unwrap();
    let mut h = cet_e2e::app(dir.path(), Some("faulty"), 0, |_| {});
    // The dots panic in step after half a second.
    h.run_steps(45);
    let live = h.state().session.live();
    assert!(live.iter().all(|l| l.phenotype.is_none()));
    let fault = live[0].fault.clone().unwrap();
    assert!(
        fault.contains("step panicked: deliberate panic in step"),
        "{fault}"
    );
    assert!(
        h.query_all_by_label_contains("deliberate panic in step")
            .count()
            > 0
    );
    // The other species still work.
    h.get_by_label("Tree biomorph").click();
    h.run_steps(5);
    assert!(h
        .state()
        .session
        .live()
        .iter()
        .all(|l| l.phenotype.is_some()));
}

#[test]
fn faulty_plugins_are_listed_or_quarantined_and_the_tool_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    for (name, fault, api) in [
        ("ui-nan-draw", "nan-draw", cet_e2e::ApiChange::None),
        ("ui-abi-next", "none", cet_e2e::ApiChange::NextSeries),
    ] {
        let lib = cet_e2e::build_faulty_plugin(name, fault, api);
        std::fs::copy(&lib, dir.path().join(lib.file_name().unwrap())).unwrap();
    }
    cet_e2e::build_not_a_species(dir.path());
    let mut h = cet_e2e::app(dir.path(), Some("faulty"), 0, |_| {});
    h.run_steps(3);
    // NaN coordinates never reach the renderer: each window shows the fault.
    assert!(
        h.query_all_by_label_contains("draw returned bad output: point 0 is Point3 { x: NaN")
            .count()
            >= 1
    );
    assert!(h
        .state()
        .session
        .live()
        .iter()
        .all(|l| l.phenotype.is_none()));
    // The refused and skipped files are listed with their reasons (the
    // Plugins panel opens by itself when a plugin failed).
    assert!(h
        .query_by_label_contains("built against phenotype ABI 0.3.0")
        .is_some());
    assert!(h
        .query_by_label_contains("without a cet species root module")
        .is_some());
    h.get_by_label("Tree biomorph").click();
    h.run_steps(5);
    assert!(h
        .state()
        .session
        .live()
        .iter()
        .all(|l| l.phenotype.is_some()));
}

#[test]
fn a_runaway_drawing_is_capped_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let lib = cet_e2e::build_faulty_plugin("ui-flood", "flood-draw", cet_e2e::ApiChange::None);
    std::fs::copy(&lib, dir.path().join(lib.file_name().unwrap())).unwrap();
    let mut h = cet_e2e::app(dir.path(), None, 0, |s| {
        s.update_settings(|s| s.population_size = 2)
    });
    h.run_steps(3);
    assert!(h.query_all_by_label_contains("drawing capped").count() >= 1);
    // Capped, not broken: the phenotypes go on.
    assert!(h
        .state()
        .session
        .live()
        .iter()
        .all(|l| l.phenotype.is_some()));
}

#[test]
fn the_session_is_saved_and_a_new_window_restores_it() {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let folder = dir.path().join("session");
    let saved = {
        let f = folder.clone();
        let mut h = cet_e2e::app(dir.path(), Some("tree"), 3, move |s| {
            s.enable_autosave(f, true)
        });
        let s = &mut h.state_mut().session;
        s.set_rating(2, 0.75);
        s.update_settings(|st| {
            st.weights[0] = 2.5;
            st.mutation_rate = 0.2;
            st.duration = 4.0;
        });
        s.new_generation();
        s.set_rating(1, 0.5);
        s.set_gene(0, 0, 0.123);
        let tree = s.population().unwrap().clone();
        let tree_state = s.state().unwrap().settings.clone();
        assert!(s.select_id("albers"));
        h.run_steps(2);
        (tree, tree_state)
        // Dropping the app quits: the session is saved.
    };
    assert!(folder.join("session.toml").exists() && folder.join("tree.toml").exists());
    // Another run seed: only a restore can give the same genes back.
    let f = folder.clone();
    let mut h = cet_e2e::app(dir.path(), None, 99, move |s| s.enable_autosave(f, true));
    let s = &mut h.state_mut().session;
    assert_eq!(
        s.species().unwrap().id(),
        "albers",
        "the species shown comes back"
    );
    assert!(s.select_id("tree"));
    // The file also records the weights the population was scored with.
    let mut restored = s.population().unwrap().clone();
    assert_eq!(restored.weights[0].term, "space-filling");
    assert_eq!(restored.weights[0].weight, 2.5);
    restored.weights.clear();
    assert_eq!(restored, saved.0);
    let state = s.state().unwrap();
    assert_eq!(state.settings.weights, saved.1.weights);
    assert_eq!(state.settings.mutation_rate, 0.2);
    assert_eq!(state.settings.duration, 4.0);
    assert_eq!(s.rating(1), 0.5);
}

#[test]
fn export_from_a_genome_window_writes_the_individual_as_a_gif() {
    let (mut h, dir) = harness();
    h.get_all_by_label("genes").nth(1).unwrap().click();
    h.run_steps(3);
    h.get_by_label("Export…").click();
    h.run_steps(2);
    let file = dir.path().join("tree-1.gif");
    h.get_all_by_role(egui::Role::TextInput)
        .next()
        .unwrap()
        .set_text_value_accesskit(file.to_str().unwrap());
    h.run_steps(2);
    h.get_by_role_and_label(egui::Role::Button, "Export")
        .click();
    // The export runs on its own thread while the window goes on.
    for _ in 0..600 {
        h.run_steps(1);
        if !h.state().session.exporting() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let notices = h.state().session.notices();
    assert!(
        notices.iter().any(|n| n.text.contains("exported #1")),
        "{notices:?}"
    );
    let decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(&file).unwrap())
        .unwrap();
    assert_eq!((decoder.width(), decoder.height()), (480, 360));
    let delays: Vec<u16> = decoder.into_iter().map(|f| f.unwrap().delay).collect();
    assert_eq!(delays.len(), 125, "5 s at 25 fps");
    assert!(delays.iter().all(|d| *d == 4), "evenly timed: {delays:?}");
    // The next export starts in the folder this one went to.
    h.get_by_label("Export…").click();
    h.run_steps(2);
    let folder = dir.path().display().to_string();
    assert!(
        h.query_by_label(&folder).is_some(),
        "the dialog starts in {folder}"
    );
}

#[test]
fn a_genome_window_opens_beside_its_individual_not_over_it() {
    let (mut h, _dir) = harness();
    for i in [0usize, 2, 11] {
        let id = h.state().session.population().unwrap().individuals[i].id;
        h.get_all_by_label("genes").nth(i).unwrap().click();
        h.run_steps(3);
        let cell = h.get_by_label(&format!("individual {i}")).rect();
        let window = h.get_by_label(&format!("Genome of #{id}")).rect();
        let apart = window.left() >= cell.right() || window.right() <= cell.left();
        assert!(apart, "window {i} at {cell:?}, its genome at {window:?}");
        h.get_all_by_label("genes").nth(i).unwrap().click();
        h.run_steps(2);
    }
}

#[test]
fn undo_and_redo_take_back_generations_resets_and_gene_drags() {
    let (mut h, _dir) = harness();
    let first = h.state().session.population().unwrap().clone();
    h.get_by_label("New generation").click();
    h.run_steps(2);
    let second = h.state().session.population().unwrap().clone();
    assert_ne!(second, first);
    h.get_by_label("Reset population").click();
    h.run_steps(2);
    assert_ne!(h.state().session.population().unwrap(), &second);
    // Ctrl+Z takes back the reset, the Undo button the generation.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().session.population().unwrap(), &second);
    h.get_by_label("Undo").click();
    h.run_steps(2);
    assert_eq!(h.state().session.population().unwrap(), &first);
    // Redo brings the generation back.
    h.get_by_label("Redo").click();
    h.run_steps(2);
    assert_eq!(h.state().session.population().unwrap(), &second);

    // A slider drag is many edits of one gene, and one undo.
    for v in [0.1, 0.2, 0.3] {
        h.state_mut().session.set_gene(2, 2, v);
    }
    assert_eq!(
        h.state().session.population().unwrap().individuals[2].genes[2],
        0.3
    );
    assert_eq!(h.state().session.undo_action(), Some("Gene change"));
    h.state_mut().session.undo();
    h.run_steps(2);
    assert_eq!(h.state().session.population().unwrap(), &second);
    assert!(h
        .state()
        .session
        .notices()
        .iter()
        .any(|n| n.text == "undid Gene change"));
}

#[test]
fn enter_in_the_file_dialog_saves_and_ratings_are_saved_as_fitness() {
    let (mut h, dir) = harness();
    h.state_mut().session.set_rating(0, 0.7);
    h.get_by_label("Save population…").click();
    h.run_steps(2);
    let file = dir.path().join("rated.toml");
    let field = h.get_all_by_role(egui::Role::TextInput).next().unwrap();
    field.click();
    h.run_steps(1);
    h.get_all_by_role(egui::Role::TextInput)
        .next()
        .unwrap()
        .set_text_value_accesskit(file.to_str().unwrap());
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert!(file.exists(), "{:?}", h.state().session.notices());
    let doc: toml::Value = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let first = &doc["individual"].as_array().unwrap()[0];
    assert!((first["fitness"].as_float().unwrap() - 0.7).abs() < 1e-6);

    // Load suggests no file that is not there.
    h.get_by_label("Load population…").click();
    h.run_steps(2);
    let name = h
        .get_all_by_role(egui::Role::TextInput)
        .next()
        .unwrap()
        .value()
        .unwrap_or_default();
    assert!(
        name.is_empty() || std::path::Path::new(&name).exists(),
        "suggests `{name}`"
    );
}

#[test]
fn a_message_or_a_rating_does_not_move_the_windows() {
    let (mut h, _dir) = harness();
    let before = h.get_by_label("individual 0").rect();
    let long = "x".repeat(400);
    h.state_mut().session.save(std::path::Path::new(&format!(
        "/no/such/folder/{long}.toml"
    )));
    h.run_steps(3);
    assert!(h.state().session.notices().last().unwrap().error);
    assert_eq!(h.get_by_label("individual 0").rect(), before);
    h.state_mut().session.set_rating(0, 0.4);
    h.run_steps(2);
    assert_eq!(h.get_by_label("individual 0").rect(), before);
}

#[test]
fn f1_and_the_question_mark_open_the_help() {
    let (mut h, _dir) = harness();
    assert!(h.query_by_label("Help").is_none());
    h.key_press(egui::Key::F1);
    h.run_steps(2);
    assert!(
        h.query_by_label("Ctrl+Z").is_some(),
        "the help lists the shortcuts"
    );
    h.key_press(egui::Key::F1);
    h.run_steps(2);
    assert!(h.query_by_label("Ctrl+Z").is_none());
    h.get_by_label("?").click();
    h.run_steps(2);
    assert!(h.query_by_label("Ctrl+Z").is_some());
}

#[test]
fn starting_evolution_and_its_first_generation_move_nothing_below() {
    let (mut h, _dir) = harness();
    let files = h.get_by_label("Save population…").rect();
    h.get_by_label("Start evolution").click();
    // The tree's clock is one second: a generation is bred and graphed.
    h.run_steps(90);
    h.state_mut().session.settle();
    h.run_steps(2);
    assert!(!h.state().session.state().unwrap().history.is_empty());
    assert_eq!(h.get_by_label("Save population…").rect(), files);
}

#[test]
fn explore_in_the_window_maps_behaviours_and_an_elite_joins_the_population() {
    let (mut h, _dir) = harness();
    let before = h.state().session.population().unwrap().clone();
    h.get_by_label("Explore").click();
    h.run_steps(2);
    assert!(h.state().session.exploring());
    let mut elite = None;
    for _ in 0..500 {
        h.run_steps(1);
        let archive = h
            .state()
            .session
            .exploration()
            .and_then(|(a, _)| a.cloned());
        if let Some(a) = archive.filter(|a| a.filled() >= 5) {
            elite = a.best().cloned();
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let elite = elite.expect("the archive fills");
    let (_, progress) = h.state().session.exploration().unwrap();
    assert!(progress.windows(2).all(|w| w[1].filled >= w[0].filled));
    assert!(
        h.query_by_label("Stop exploring").is_some(),
        "the map view is shown"
    );
    assert!(h.state_mut().session.adopt_elite(elite.individual.id));
    h.get_by_label("Stop exploring").click();
    h.run_steps(2);
    assert!(!h.state().session.exploring());
    let pop = h.state().session.population().unwrap().clone();
    assert_eq!(
        pop.individuals.last().unwrap().genes,
        elite.individual.genes
    );
    assert_eq!(
        pop.individuals[..pop.len() - 1],
        before.individuals[..before.len() - 1]
    );
    h.get_by_label("Undo").click();
    h.run_steps(2);
    assert_eq!(h.state().session.population().unwrap(), &before);
}

#[test]
fn a_fitness_plugin_s_function_is_weighted_beside_the_species_own() {
    let dir = tempfile::tempdir().unwrap();
    copy_shipped_plugins(dir.path());
    let symmetry = cet_e2e::plugin("fitness-symmetry");
    std::fs::copy(&symmetry, dir.path().join(symmetry.file_name().unwrap())).unwrap();
    let mut h = cet_e2e::app(dir.path(), Some("tree"), 3, |_| {});
    // The tree's own term, then the plugin's, under its own heading.
    h.get_by_label("From fitness plugins");
    let slider = h.get_by_role_and_label(egui::Role::Slider, "Symmetry");
    slider.set_value_accesskit(2.5);
    h.run_steps(3);
    let session = &h.state().session;
    let species = session.species().unwrap();
    assert_eq!(species.own_fitness_count(), 1);
    assert_eq!(species.manifest().fitness[1].id.as_str(), "symmetry");
    assert_eq!(session.state().unwrap().settings.weights, vec![1.0, 2.5]);
}

/// Right-drags across window `index` by `dx` points, as a user orbits.
fn orbit(h: &mut Harness<'static, CetApp>, index: usize, dx: f32) {
    let rect = h.get_by_label(&format!("individual {index}")).rect();
    let start = rect.center();
    let press = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Secondary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    h.event(egui::Event::PointerMoved(start));
    h.event(press(start, true));
    h.run_steps(2);
    for k in 1..=10 {
        h.event(egui::Event::PointerMoved(
            start + egui::vec2(dx * k as f32 / 10.0, 0.0),
        ));
        h.run_steps(1);
    }
    h.event(press(start + egui::vec2(dx, 0.0), false));
    h.run_steps(2);
}

#[test]
fn each_3d_window_orbits_its_own_camera_unless_all_are_asked_to() {
    let dir = tempfile::tempdir().unwrap();
    let lib = cet_e2e::plugin("species-figure3d-morph");
    std::fs::copy(&lib, dir.path().join(lib.file_name().unwrap())).unwrap();
    let mut h = cet_e2e::app(dir.path(), Some("figure3d-morph"), 3, |_| {});
    h.run_steps(2);
    let species = h.state().session.species().unwrap().id().to_owned();
    let yaw = |h: &Harness<'static, CetApp>, i| h.state().camera(&species, i).unwrap().yaw;
    let (a, b) = (yaw(&h, 1), yaw(&h, 2));
    orbit(&mut h, 1, 80.0);
    assert_ne!(yaw(&h, 1), a, "the orbited window turned");
    assert_eq!(yaw(&h, 2), b, "the others did not");
    h.state_mut().set_cameras_together(true);
    orbit(&mut h, 1, -60.0);
    let turned = yaw(&h, 1);
    assert_ne!(turned, b);
    for i in [0, 2, 5] {
        assert_eq!(yaw(&h, i), turned, "window {i} turned with it");
    }
}

#[test]
fn space_n_and_ctrl_s_work_from_the_keyboard() {
    let (mut h, _dir) = harness();
    let generation = h.state().session.population().unwrap().generation;
    h.key_press(egui::Key::N);
    h.run_steps(2);
    assert_eq!(
        h.state().session.population().unwrap().generation,
        generation + 1,
        "N bred a generation"
    );
    h.key_press(egui::Key::Space);
    h.run_steps(2);
    assert!(h.state().session.state().unwrap().running, "Space started");
    h.key_press(egui::Key::Space);
    h.run_steps(2);
    assert!(!h.state().session.state().unwrap().running, "Space stopped");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    h.get_by_label("Save genotype file");
}

/// Clicks New generation twice; returns the population before.
fn two_new_generations(h: &mut Harness<'_, CetApp>) -> cet::genotype::Population {
    let first = h.state().session.population().unwrap().clone();
    for _ in 0..2 {
        h.get_by_label("New generation").click();
        h.run_steps(2);
    }
    first
}

#[test]
fn an_individual_of_an_earlier_generation_comes_back_from_history() {
    let (mut h, _dir) = harness();
    let first = two_new_generations(&mut h);
    assert_eq!(h.state().session.past_generations().len(), 2);
    assert_eq!(
        h.state().session.past_generations()[0].individuals,
        first.individuals
    );
    // The oldest generation, on the slider's left end.
    h.get_by_role_and_label(egui::Role::Slider, "generation 1")
        .set_value_accesskit(0.0);
    h.run_steps(3);
    let old = &first.individuals[3];
    h.get_by_label(&format!("#{}", old.id)).click();
    h.run_steps(3);
    // It waits to be placed: nothing is replaced unasked.
    assert_eq!(h.state().session.population().unwrap().len(), first.len());
    h.get_by_label("Add to the grid").click();
    h.run_steps(3);
    let now = h.state().session.population().unwrap().clone();
    assert_eq!(now.len(), first.len() + 1, "added to the grid");
    let back = now.individuals.last().unwrap();
    assert_eq!(back.genes, old.genes);
    assert_eq!(back.parents, vec![old.id]);
    assert_eq!(now.generation, first.generation + 2);
    assert!(h.query_by_label("Add to the grid").is_none(), "placed once");
    // Undo takes it away again.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_ne!(
        h.state()
            .session
            .population()
            .unwrap()
            .individuals
            .last()
            .unwrap()
            .genes,
        old.genes
    );
}

#[test]
fn an_individuals_family_tree_shows_its_ancestors_and_one_comes_back() {
    let (mut h, _dir) = harness();
    let first = two_new_generations(&mut h);
    let now = h.state().session.population().unwrap().clone();
    let child = now.individuals[0].clone();
    assert!(!child.parents.is_empty());
    // From the individual's genome window.
    h.get_all_by_label("genes").next().unwrap().click();
    h.run_steps(2);
    h.get_by_label("Family tree…").click();
    h.run_steps(3);
    let members = h.state().family_members();
    assert_eq!(members[0], child.id);
    // Its parents, then theirs (from the random generation 0), each once.
    for p in &child.parents {
        assert!(members.contains(p), "parent {p} in {members:?}");
    }
    let mut unique = members.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), members.len());
    assert!(
        members.len() > 1 + child.parents.len(),
        "grandparents too: {members:?}"
    );
    for id in &members {
        h.get_by_label(&format!("ancestor #{id}"));
    }
    // A grandparent (a random individual of generation 0) comes back.
    let grandparent = *members.last().unwrap();
    let old = first
        .individuals
        .iter()
        .find(|i| i.id == grandparent)
        .expect("a generation-0 member")
        .clone();
    h.get_by_label(&format!("ancestor #{grandparent}"))
        .click_secondary();
    h.run_steps(2);
    h.get_by_label("Bring back into the population").click();
    h.run_steps(2);
    // The family window closes; the user picks the window: the first.
    assert!(
        h.state().family_members().is_empty(),
        "the family window closed"
    );
    h.get_all_by_label("individual 0").next().unwrap().click();
    h.run_steps(2);
    let back = h
        .state()
        .session
        .population()
        .unwrap()
        .individuals
        .first()
        .unwrap()
        .clone();
    assert_eq!(back.genes, old.genes);
    assert_eq!(back.parents, vec![grandparent]);
}

#[test]
fn a_tree_that_grows_past_its_picture_space_is_shown_whole() {
    let (mut h, _dir) = harness();
    h.state_mut()
        .session
        .update_settings(|s| s.population_size = 30);
    h.run_steps(3);
    let declared = h.state().session.species().unwrap().manifest().view.bounds;
    let limits = cet::plugin::DrawLimits::default();
    let mut list = phenotype_api::DrawList::new();
    let (mut past, mut inside) = (0, 0);
    for i in 0..h.state().session.live().len() {
        let p = h.state().session.live()[i].phenotype.as_ref().unwrap();
        p.draw(&mut list, &limits).unwrap();
        let shown = h.state().shown_area(i).expect("a plane picture's area");
        let outside = list.points().iter().any(|q| {
            q.x < declared.min_x
                || q.x > declared.max_x
                || q.y < declared.min_y
                || q.y > declared.max_y
        });
        if outside {
            past += 1;
            assert_ne!(shown, declared);
        } else {
            inside += 1;
            assert_eq!(
                shown, declared,
                "a tree inside its space is shown as declared"
            );
        }
        for q in list.points() {
            let e = 1e-4;
            assert!(
                q.x >= shown.min_x - e
                    && q.x <= shown.max_x + e
                    && q.y >= shown.min_y - e
                    && q.y <= shown.max_y + e,
                "window {i}: {q:?} outside {shown:?}"
            );
        }
    }
    assert!(
        past > 0 && inside > 0,
        "{past} trees reach past their space, {inside} do not"
    );
}

/// Runs frames until every window shows a score.
fn scored(h: &mut Harness<'static, CetApp>) {
    for _ in 0..1500 {
        h.run_steps(1);
        let s = &h.state().session;
        let n = s.population().map_or(0, |p| p.len());
        if n > 0 && (0..n).all(|i| s.score(i).is_some()) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("the shown generation was never scored");
}

#[test]
fn the_grid_shows_scores_sorts_by_them_and_finds_the_best() {
    let (mut h, _dir) = harness();
    scored(&mut h);
    let n = h.state().session.population().unwrap().len();
    let scores: Vec<f32> = (0..n)
        .map(|i| h.state().session.score(i).unwrap())
        .collect();
    assert_eq!(h.state().order(n), (0..n).collect::<Vec<_>>());
    h.get_by_label("Sort by fitness").click();
    h.run_steps(2);
    let order = h.state().order(n);
    assert!(
        order.windows(2).all(|w| scores[w[0]] >= scores[w[1]]),
        "{order:?} by {scores:?}"
    );
    let best = h.state().session.best_shown().unwrap();
    assert_eq!(order[0], best);
    // Sorting moves windows, never individuals.
    let before = genes(&h);
    h.run_steps(2);
    assert_eq!(genes(&h), before);
    h.get_by_label("Show the best so far").click();
    for _ in 0..500 {
        h.run_steps(1);
        if !h.state().session.looking_for_best() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let notices = h.state().session.notices();
    assert!(
        notices
            .iter()
            .any(|n| n.text.starts_with("the best so far is #")),
        "{notices:?}"
    );
}

#[test]
fn a_pinned_window_stays_in_favourites_and_comes_back_where_asked() {
    let (mut h, _dir) = harness();
    let pinned = h.state().session.population().unwrap().individuals[3].clone();
    h.get_all_by_label("pin").nth(3).unwrap().click();
    h.run_steps(2);
    assert!(h.state().session.is_pinned(pinned.id));
    h.get_by_label("unpin");
    h.get_by_label("Reset population").click();
    h.run_steps(2);
    assert!(h.state().session.is_pinned(pinned.id), "a reset keeps it");
    // From the shelf, back into a window the user picks.
    let score = h.state().session.favourites()[0].fitness;
    let label = match score {
        Some(f) => format!("#{} {f:.2}", pinned.id),
        None => format!("#{}", pinned.id),
    };
    h.get_by_label(&label).click();
    h.run_steps(2);
    h.get_all_by_label("individual 5").next().unwrap().click();
    h.run_steps(2);
    let now = h.state().session.population().unwrap().clone();
    assert_eq!(now.individuals[5].genes, pinned.genes);
    assert_eq!(now.individuals[5].seed, pinned.seed);
    assert!(h.query_by_label("Add to the grid").is_none());
    // Unpinned from the shelf.
    h.get_all_by_label("×").last().unwrap().click();
    h.run_steps(2);
    assert!(!h.state().session.is_pinned(pinned.id));
}

#[test]
fn escape_closes_the_help_and_the_file_dialogs() {
    let (mut h, _dir) = harness();
    h.key_press(egui::Key::F1);
    h.run_steps(2);
    assert!(h.query_by_label("Ctrl+Z").is_some());
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(h.query_by_label("Ctrl+Z").is_none(), "Escape closed Help");
    h.get_all_by_label("genes").nth(1).unwrap().click();
    h.run_steps(2);
    h.get_by_label("Export…").click();
    h.run_steps(2);
    // The offered name carries the species, the id and the generation.
    let ind = h.state().session.population().unwrap().individuals[1].clone();
    let name = format!("tree-{}-g{}.gif", ind.id, ind.generation);
    let input = h.get_all_by_role(egui::Role::TextInput).next().unwrap();
    assert_eq!(input.value().as_deref(), Some(name.as_str()));
    assert!(h
        .query_by_role_and_label(egui::Role::Button, "Export")
        .is_some());
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(
        h.query_by_role_and_label(egui::Role::Button, "Export")
            .is_none(),
        "Escape closed the dialog"
    );
}

#[test]
fn the_header_and_buttons_say_which_way_of_evolving_runs() {
    let (mut h, _dir) = harness();
    h.get_by_label("Start evolution").click();
    h.run_steps(2);
    assert!(h.query_by_label("Stop evolution").is_some());
    h.get_by_label("Background").click();
    h.run_steps(3);
    assert!(h.state().session.background_running());
    assert!(
        !h.state().session.state().unwrap().running,
        "the clock stopped"
    );
    assert!(h.query_by_label("Stop background").is_some());
    assert!(h.query_by_label("Start evolution").is_some());
    assert_eq!(
        h.get_all_by_label("evolving in the background").count(),
        2,
        "the status bar and the progress bar say so"
    );
    h.get_by_label("Start evolution").click();
    h.run_steps(3);
    h.state_mut().session.settle();
    h.run_steps(2);
    assert!(
        !h.state().session.background_running(),
        "the clock stopped Background"
    );
    assert!(h.query_by_label("Stop evolution").is_some());
}

/// Runs frames (with a little real time for the library's thread) until
/// `done`, at most about 60 s of wall time.
fn run_until(h: &mut Harness<'static, CetApp>, what: &str, done: impl Fn(&CetApp) -> bool) {
    for _ in 0..3000 {
        if done(h.state()) {
            return;
        }
        h.run_steps(1);
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    panic!("{what}: {:?}", h.state().session.notices());
}

/// A harness over the tree species as `member` of the SQLite library
/// `library`.
fn team_harness(
    plugins: &std::path::Path,
    library: &std::path::Path,
    member: &str,
) -> Harness<'static, CetApp> {
    let at = library.to_str().unwrap().to_owned();
    let member = member.to_owned();
    let mut h = cet_e2e::app(plugins, Some("tree"), 3, move |s| {
        s.connect_library(cet::library::Location::parse(&at), member);
    });
    run_until(&mut h, "the library opens", |a| {
        matches!(
            a.session.library_connection(),
            Some(cet::session::Connection::Open(_))
        ) && !a.session.library_busy()
    });
    h
}

/// Publishes window `index` from its grid button with `title`.
fn publish_from_grid(h: &mut Harness<'static, CetApp>, index: usize, title: &str) {
    let before = h.state().session.library_entries().len();
    h.get_all_by_label("publish").nth(index).unwrap().click();
    h.run_steps(2);
    h.get_by_role_and_label(egui::Role::TextInput, "Title")
        .set_text_value_accesskit(title);
    h.run_steps(1);
    h.get_by_role_and_label(egui::Role::Button, "Publish")
        .click();
    h.run_steps(1);
    run_until(h, "the entry is published", |a| {
        a.session.library_entries().len() > before
    });
}

#[test]
fn the_library_window_branches_from_a_colleagues_entry_and_publishes_back_with_its_lineage() {
    let plugins = tempfile::tempdir().unwrap();
    copy_shipped_plugins(plugins.path());
    let folder = tempfile::tempdir().unwrap();
    let library = folder.path().join("team.sqlite");

    // Ann publishes window 2 from its grid button.
    let mut ann = team_harness(plugins.path(), &library, "ann");
    let anns_genes = ann.state().session.population().unwrap().individuals[2]
        .genes
        .clone();
    publish_from_grid(&mut ann, 2, "Ann's tree");
    let anns = ann.state().session.library_entries()[0].clone();
    assert_eq!(
        (anns.title.as_str(), anns.author.as_str()),
        ("Ann's tree", "ann")
    );
    assert_eq!(anns.record.genes, anns_genes);
    assert!(anns.parent.is_none());
    assert_eq!(&anns.thumbnail.bytes[..3], b"GIF");

    // Bob opens the Library window: Ann's entry is there, thumbnail and all.
    let mut bob = team_harness(plugins.path(), &library, "bob");
    bob.get_by_label("Library…").click();
    bob.run_steps(3);
    assert!(bob.query_by_label("Ann's tree").is_some());
    assert!(bob.query_by_label("thumbnail of Ann's tree").is_some());
    // Filtering by another author hides it.
    bob.get_by_role_and_label(egui::Role::TextInput, "Author")
        .set_text_value_accesskit("cy");
    bob.run_steps(2);
    assert!(bob.query_by_label("Ann's tree").is_none());
    bob.get_by_role_and_label(egui::Role::TextInput, "Author")
        .set_text_value_accesskit("ann");
    bob.run_steps(2);
    assert!(bob.query_by_label("Ann's tree").is_some());

    // Branch: checked to replay, then placed as any individual coming back.
    let before = bob.state().session.population().unwrap().clone();
    bob.get_by_label("Branch").click();
    run_until(&mut bob, "the branched entry is offered", |a| {
        a.session
            .notices()
            .iter()
            .any(|n| n.text.contains("scores here as when published"))
    });
    bob.run_steps(2);
    // The Library window steps out of the way of the windows.
    assert!(bob.query_by_label("thumbnail of Ann's tree").is_none());
    bob.get_by_label("Add to the grid").click();
    bob.run_steps(2);
    let pop = bob.state().session.population().unwrap().clone();
    assert_eq!(pop.len(), before.len() + 1);
    let branched = pop.individuals.last().unwrap().clone();
    assert_eq!(branched.genes, anns.record.genes);
    assert_eq!(
        bob.state().session.library_link(branched.id),
        Some(anns.id.as_str())
    );
    assert!(bob
        .state()
        .session
        .origin(branched.id)
        .is_some_and(|o| o.contains("Ann's tree") && o.contains("ann")));

    // Evolved from it (a generation bred from it alone), then published:
    // the child links back to Ann's entry.
    let last = pop.len() - 1;
    bob.state_mut().session.set_rating(last, 0.9);
    bob.get_by_label("New generation").click();
    bob.run_steps(3);
    let child = bob.state().session.population().unwrap().individuals[0].clone();
    assert_eq!(child.parents, vec![branched.id]);
    publish_from_grid(&mut bob, 0, "Bob's tree");
    let bobs = bob.state().session.library_entries()[0].clone();
    assert_eq!(bobs.author, "bob");
    assert_eq!(bobs.parent.as_deref(), Some(anns.id.as_str()));
    assert_eq!(bobs.record.genes, child.genes);

    // The lineage view names both authors.
    bob.get_by_label("Library…").click();
    bob.run_steps(3);
    bob.get_all_by_label("Lineage").next().unwrap().click();
    run_until(&mut bob, "the lineage arrives", |a| {
        a.session
            .library_lineage()
            .is_some_and(|(_, l)| l.len() == 2)
    });
    bob.run_steps(2);
    assert!(bob.query_by_label("lineage Ann's tree by ann").is_some());
    assert!(bob.query_by_label("lineage Bob's tree by bob").is_some());

    // Undo takes the branch back like any other placing.
    bob.get_by_label("Undo").click();
    bob.run_steps(2);
    bob.get_by_label("Undo").click();
    bob.run_steps(2);
    assert_eq!(bob.state().session.population().unwrap(), &before);

    // Ann's window hears of Bob's entry by polling, without a restart.
    ann.run_steps(2);
    run_until(&mut ann, "ann hears of bob's entry", |a| {
        a.session
            .notices()
            .iter()
            .any(|n| n.text.contains("bob published \"Bob's tree\""))
    });
    assert!(ann
        .state()
        .session
        .library_entries()
        .iter()
        .any(|e| e.id == bobs.id));

    // Rating from the window: Bob gives Ann's entry 4 of 5.
    bob.get_by_label("rate \"Ann's tree\" 4 of 5").click();
    run_until(&mut bob, "the rating lands", |a| {
        a.session
            .library_entries()
            .iter()
            .any(|e| e.id == anns.id && e.ratings == vec![("bob".to_owned(), 4)])
    });
}
