//! The panels around the grid: the status bar, the species list with the plugins, and the controls (Darwin, Creator, Files) with the fitness graph.

use super::*;
use crate::session::Activity;

impl CetApp {
    pub(super) fn status_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.heading("Character Evolution Tool");
            if ui
                .small_button("?")
                .on_hover_text("Help: what the mouse and the keys do (F1)")
                .clicked()
            {
                self.help = !self.help;
            }
            // The team's characters, one click from anywhere.
            let n = self.session.library_entries().len();
            let text = if n > 0 {
                format!("Library… ({n})")
            } else {
                "Library…".to_owned()
            };
            let library = ui.selectable_label(self.library.open, text).on_hover_text(
                "The team's published characters: browse, branch from one, rate, follow lineages",
            );
            library.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, "Library…"));
            if library.clicked() {
                self.toggle_library();
            }
            ui.separator();
            match (self.session.species(), self.session.population()) {
                (Some(s), Some(p)) => {
                    ui.label(RichText::new(s.manifest().name.as_str()).strong());
                    // During Background the shown population is the one it
                    // started from: report the generation it has reached.
                    let generation = if self.session.background_running() {
                        self.session
                            .state()
                            .and_then(|st| st.history.last())
                            .map_or(p.generation, |h| h.generation + 1)
                    } else {
                        p.generation
                    };
                    ui.label(format!("generation {generation}"));
                    match self.session.chosen_from() {
                        Some(brood) => {
                            ui.label(format!("the fittest {} of {brood} offspring", p.len()))
                                .on_hover_text(
                                    "The clock bred this many offspring and shows the fittest \
                                     under the fitness weights (Darwin, Offspring); rating, \
                                     breeding and gestures work on the ones shown",
                                );
                        }
                        None => {
                            ui.label(format!("{} individuals", p.len()));
                        }
                    }
                }
                _ => {
                    ui.label("no species loaded");
                }
            }
            // One running state at a time, named here.
            let running = match (self.session.activity(), self.session.countdown()) {
                (Activity::Clock, Some(left)) => {
                    Some(format!("evolving: next generation in {left:.1} s"))
                }
                (Activity::Background, _) => Some("evolving in the background".to_owned()),
                (Activity::Explore, _) => Some("exploring".to_owned()),
                _ => None,
            };
            if let Some(text) = running {
                ui.separator();
                ui.label(RichText::new(text).color(Color32::LIGHT_GREEN));
            }
            if self.asexual_tool {
                ui.separator();
                ui.label(RichText::new("asexual parent: click a window").color(Color32::GOLD));
            }
            if self.gesture_tool {
                ui.separator();
                ui.label(
                    RichText::new("gesture: drag a stroke in any window").color(Color32::GOLD),
                );
            }
            if self
                .session
                .species()
                .is_some_and(|s| s.manifest().view.kind == ViewKind::SPACE)
            {
                ui.separator();
                ui.weak("right-drag a window to orbit, scroll to zoom");
                ui.checkbox(&mut self.cameras_together, "all windows")
                    .on_hover_text("Orbit and zoom every window's camera together");
            }
        });
        // The message row is always there and one line high, so a message
        // never moves the windows under the mouse; the whole text is in its
        // tooltip.
        ui.horizontal(|ui| {
            ui.set_min_height(ui.spacing().interact_size.y);
            match self.session.notices().last().cloned() {
                Some(last) => {
                    let color = if last.error {
                        Color32::from_rgb(255, 120, 110)
                    } else {
                        Color32::LIGHT_BLUE
                    };
                    if ui.small_button("dismiss").clicked() {
                        self.session.clear_notices();
                    }
                    ui.add(egui::Label::new(RichText::new(&last.text).color(color)).truncate())
                        .on_hover_text(&last.text);
                }
                None => {
                    ui.weak(
                        "Hold the mouse in a window to rate it · Ctrl+Z undoes, Ctrl+Shift+Z redoes",
                    );
                }
            }
        });
    }

    pub(super) fn species_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Species");
        let current = self.session.current_index();
        let names: Vec<String> = self
            .session
            .catalog()
            .species()
            .iter()
            .map(|s| s.manifest().name.to_string())
            .collect();
        let mut chosen = None;
        for (i, name) in names.iter().enumerate() {
            if ui.selectable_label(current == Some(i), name).clicked() {
                chosen = Some(i);
            }
        }
        if let Some(i) = chosen {
            if Some(i) != current {
                self.genomes.clear();
                self.asexual_tool = false;
                self.session.select(i);
            }
        }
        ui.separator();
        if let Some(s) = self.session.species() {
            let m = s.manifest();
            // One scroll position per species: a new explanation starts at
            // its top.
            egui::ScrollArea::vertical()
                .id_salt(("explanation", m.id.as_str()))
                .max_height(ui.available_height() * 0.6)
                .show(ui, |ui| {
                    ui.label(RichText::new(m.name.as_str()).strong());
                    ui.label(m.explanation.as_str());
                    ui.add_space(4.0);
                    ui.weak(format!("{} genes · version {}", m.genes.len(), m.version));
                });
        }
        ui.separator();
        let mut rescan = false;
        let catalog = self.session.catalog();
        let problems = catalog.errors().iter().filter(|e| !e.is_note()).count();
        let header = format!(
            "Plugins ({} loaded, {} problems)",
            catalog.species().len() + catalog.fitness_plugins().len(),
            problems
        );
        egui::CollapsingHeader::new(header)
            .id_salt("plugins")
            .default_open(problems > 0)
            .show(ui, |ui| {
                if ui
                    .button("Rescan plugins")
                    .on_hover_text("The plugin folders are also watched every two seconds")
                    .clicked()
                {
                    rescan = true;
                }
                // How plugins are jailed here, and what each may touch.
                let jail = crate::plugin::parent::jail_summary();
                let jailed = crate::plugin::parent::isolation().is_some_and(|i| i.jail_layers().files);
                let color = if jail.starts_with("plugins are jailed") {
                    Color32::GRAY
                } else {
                    Color32::from_rgb(255, 190, 90)
                };
                ui.label(RichText::new(jail).color(color).small());
                let reach = |own: String| {
                    if jailed {
                        format!("{own}\nmay read: this file and the system's libraries; may write: a scratch folder of its own")
                    } else {
                        format!("{own}\nnot jailed: runs with your user's rights")
                    }
                };
                for s in catalog.species() {
                    let mut touch = reach(s.origin().to_string());
                    if let crate::plugin::Origin::File(file) = s.origin() {
                        if let Some(data) = crate::plugin::jail::data_folder(file, s.manifest()) {
                            touch.push_str(&format!("\nmay also read its data folder {}", data.display()));
                        }
                    }
                    ui.label(s.id().to_owned()).on_hover_text(touch);
                    // What this host could not honour in a newer plugin.
                    for n in s.notes() {
                        ui.label(RichText::new(n).color(Color32::GRAY).small());
                    }
                }
                for p in catalog.fitness_plugins() {
                    let m = p.manifest();
                    let applies = catalog.applied_to(p.id());
                    ui.label(format!("{} (fitness)", p.id()))
                        .on_hover_text(format!(
                            "{}\n{}\napplies to: {}\n{}",
                            m.name,
                            m.explanation,
                            if applies.is_empty() {
                                "no loaded species".to_owned()
                            } else {
                                applies.join(", ")
                            },
                            reach(format!(
                                "{} (and any file named in its settings, read-only)",
                                p.origin().display()
                            ))
                        ));
                }
                for e in catalog.errors() {
                    let color = if e.is_note() {
                        Color32::GRAY
                    } else {
                        Color32::from_rgb(255, 120, 110)
                    };
                    ui.label(
                        RichText::new(format!("{}: {}", e.path.display(), e.reason))
                            .color(color)
                            .small(),
                    );
                }
            });
        if rescan {
            self.rescan();
        }
    }

    pub(super) fn controls_panel(&mut self, ui: &mut egui::Ui) {
        let Some(species) = self.session.species().cloned() else {
            ui.label("Load a species plugin to begin.");
            return;
        };
        // Settings and flags only: the history can be long, and this runs
        // every frame.
        let Some(state) = self.session.state().map(|st| Controls {
            settings: st.settings.clone(),
        }) else {
            return;
        };
        let m = species.manifest();

        ui.heading("Darwin");
        let mut s = state.settings.clone();
        // One row: the grid's size and the brood it is chosen from.
        ui.horizontal(|ui| {
            ui.add(
                egui::Slider::new(&mut s.population_size, 1..=MAX_INTERFACE_POPULATION)
                    .text("Population"),
            )
            .on_hover_text("Individuals per generation: the windows of the grid");
            ui.add(
                egui::DragValue::new(&mut s.offspring)
                    .range(1..=crate::engine::MAX_OFFSPRING)
                    .suffix(" offspring"),
            )
            .on_hover_text(
                "Offspring the clock breeds per generation: the fittest of them, as many \
                 as the population, become the next generation (breeding by hand breeds \
                 exactly the population). At most the population breeds exactly the next \
                 generation",
            );
        });
        ui.add(egui::Slider::new(&mut s.mutation_rate, 0.0..=1.0).text("Mutation rate"));
        ui.add(egui::Slider::new(&mut s.duration, 0.5..=60.0).text("Clock (s)"))
            .on_hover_text("The biological clock: seconds each generation lives before the engine evaluates it");
        if !m.fitness.is_empty() {
            ui.label(RichText::new("Fitness weights").strong());
            let own = species.own_fitness_count();
            for (i, f) in m.fitness.iter().enumerate() {
                if i == own {
                    ui.label(RichText::new("From fitness plugins").small().weak())
                        .on_hover_text(
                            "Fitness functions from fitness plugins that apply to this species; \
                             0 leaves them out",
                        );
                }
                // Where a term after the species' own comes from.
                let doc = match species.term_plugin(i) {
                    Some(a) => format!(
                        "{}\n(fitness plugin `{}`, {})",
                        f.doc,
                        a.plugin.id(),
                        a.plugin.origin().display()
                    ),
                    None => f.doc.to_string(),
                };
                let (tag, color) = if f.sense == FitnessSense::PENALTY {
                    ("penalty", Color32::from_rgb(255, 130, 110))
                } else {
                    ("reward", Color32::from_rgb(130, 220, 130))
                };
                ui.horizontal(|ui| {
                    ui.label(RichText::new(tag).color(color).small());
                    if let Some(w) = s.weights.get_mut(i) {
                        ui.add(egui::Slider::new(w, 0.0..=5.0).text(f.label.as_str()))
                            .on_hover_text(doc);
                    }
                });
            }
        }
        // Novelty, for species that say what their behaviour is.
        if !m.descriptors.is_empty() && m.fitness_index(crate::explore::novelty::ID).is_none() {
            if species.own_fitness_count() < m.fitness.len() {
                ui.label(RichText::new("From the tool").small().weak());
            }
            ui.horizontal(|ui| {
                ui.label(
                    RichText::new("reward")
                        .color(Color32::from_rgb(130, 220, 130))
                        .small(),
                );
                ui.add(egui::Slider::new(&mut s.novelty_weight, 0.0..=5.0).text("Novelty"))
                    .on_hover_text(
                        "Behaving unlike the generations before: the mean distance of an \
                         individual's behaviour to the 15 nearest seen so far",
                    );
            });
        }
        ui.add(egui::Slider::new(&mut s.user_weight, 0.0..=1.0).text("Your fitness weight"))
            .on_hover_text(
                "How much the fitness you give counts against the automatic fitness functions",
            );
        if s != state.settings {
            self.session.update_settings(|t| *t = s);
        }
        // Each button starts its way of evolving and stops the others; the
        // one running reads "Stop".
        let activity = self.session.activity();
        ui.horizontal(|ui| {
            let clock = activity == Activity::Clock;
            let label = if clock {
                "Stop evolution"
            } else {
                "Start evolution"
            };
            if ui.button(label).clicked() {
                self.session.set_running(!clock);
            }
            let background = activity == Activity::Background;
            let label = if background {
                "Stop background"
            } else {
                "Background"
            };
            if ui
                .button(label)
                .on_hover_text(
                    "Evolve without drawing, as fast as possible; click anywhere to stop",
                )
                .clicked()
            {
                if background {
                    self.session.stop_background();
                } else {
                    self.session.start_background();
                }
            }
            let exploring = activity == Activity::Explore;
            // Not "Stop exploring": that is the map view's own button.
            let label = if exploring { "Stop explore" } else { "Explore" };
            if !m.descriptors.is_empty()
                && ui
                    .button(label)
                    .on_hover_text(
                        "Quality-diversity search (MAP-Elites): keep the best individual of \
                         every kind of behaviour, shown as a map",
                    )
                    .clicked()
            {
                self.genomes.clear();
                if exploring {
                    self.session.stop_explore();
                } else {
                    self.session.start_explore();
                }
            }
        });
        ui.horizontal(|ui| {
            let mut sorted = self.sort_by_fitness;
            if ui
                .checkbox(&mut sorted, "Sort by fitness")
                .on_hover_text("Place the best scored first (each window keeps its individual)")
                .changed()
            {
                self.sort_by_fitness = sorted;
            }
            let looking = self.session.looking_for_best();
            if ui
                .add_enabled(!looking, egui::Button::new("Show the best so far"))
                .on_hover_text(
                    "Find the best individual of this run (on screen or in History) under \
                     the current weights; one from History comes back in place of the last \
                     window",
                )
                .clicked()
            {
                self.session.show_best();
            }
            if looking || self.session.scoring() {
                ui.spinner();
            }
        });
        // Always there, so starting evolution moves nothing below it.
        match self
            .session
            .countdown()
            .filter(|_| activity == Activity::Clock)
        {
            Some(_) if self.session.judging() => {
                ui.add(egui::ProgressBar::new(1.0).text("evaluating this generation…"));
            }
            Some(left) => {
                let frac = 1.0 - left / state.settings.duration.max(1e-3);
                ui.add(
                    egui::ProgressBar::new(frac).text(format!("next generation in {left:.1} s")),
                );
            }
            None => {
                let text = match activity {
                    Activity::Background => "evolving in the background",
                    Activity::Explore => "exploring",
                    _ => "evolution stopped",
                };
                ui.add(egui::ProgressBar::new(0.0).text(text));
            }
        }
        if ui
            .button("Reset population")
            .on_hover_text("New random genes for every individual")
            .clicked()
        {
            self.genomes.clear();
            self.session.reset_population();
        }
        // The graph is there from the start (empty until the first evaluated
        // generation), so that generation pushes nothing down.
        let empty = Vec::new();
        let history = self.session.state().map_or(&empty, |st| &st.history);
        fitness_plot(ui, history, GRAPH_HEIGHT);

        // Near the top: what the animator keeps is always in sight.
        self.favourites_panel(ui, &species);

        ui.separator();
        // Sections fold away, so the panel fits a 1280x800 screen.
        egui::CollapsingHeader::new(RichText::new("Creator").heading())
            .default_open(true)
            .show(ui, |ui| {
        ui.label(
            RichText::new(
                "Hold the mouse in a window to raise its fitness; drag its thermometer to set it.",
            )
            .small(),
        );
        ui.horizontal(|ui| {
            if ui
                .button("New generation")
                .on_hover_text("Breed from the fitness you gave: none, equal chances; one, asexual")
                .clicked()
            {
                self.genomes.clear();
                self.session.new_generation();
            }
            if ui
                .selectable_label(self.asexual_tool, "Asexual parent")
                .on_hover_text("Then click a window: its variations become the next generation")
                .clicked()
            {
                self.asexual_tool = !self.asexual_tool;
            }
        });
        ui.horizontal(|ui| {
            let undo = self.session.undo_action();
            let redo = self.session.redo_action();
            let idle = !self.session.background_running();
            if ui
                .add_enabled(undo.is_some() && idle, egui::Button::new("Undo"))
                .on_hover_text(undo.map_or("Nothing to undo".to_owned(), |a| {
                    format!("Undo {a} (Ctrl+Z)")
                }))
                .clicked()
                && self.session.undo()
            {
                self.genomes.clear();
            }
            if ui
                .add_enabled(redo.is_some() && idle, egui::Button::new("Redo"))
                .on_hover_text(redo.map_or("Nothing to redo".to_owned(), |a| {
                    format!("Redo {a} (Ctrl+Shift+Z)")
                }))
                .clicked()
                && self.session.redo()
            {
                self.genomes.clear();
            }
        });

        // The gesture tool needs a tracked head; the species says whether it
        // has one.
        let tracks_head = species.has(Capabilities::HEAD);
        let has_gesture_term = m.fitness.iter().any(|f| f.id.as_str() == "gesture");
        if !tracks_head {
            self.gesture_tool = false;
        }
        ui.add_enabled_ui(tracks_head, |ui| ui.horizontal(|ui| {
            let draw = ui
                .selectable_label(self.gesture_tool, "Draw gesture")
                .on_hover_text("Then drag in any window: the characters learn to move like your stroke (its timing counts)");
            if draw.clicked() {
                self.gesture_tool = !self.gesture_tool;
                self.asexual_tool = false;
            }
            if state.settings.gesture.is_some() && ui.button("Clear gesture").clicked() {
                self.session.set_gesture(None);
            }
        }))
        .response
        .on_disabled_hover_text("This species tracks no head: there is nothing to follow a gesture");
        ui.add_enabled_ui(tracks_head, |ui| {
            ui.horizontal(|ui| {
                let folder = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
                let name = format!("{}-gesture.toml", species.id());
                if ui
                    .add_enabled(
                        state.settings.gesture.is_some(),
                        egui::Button::new("Save gesture…"),
                    )
                    .on_hover_text(
                        "Write the stroke to a file that `cet evolve --gesture` reads too",
                    )
                    .clicked()
                {
                    self.dialog = Some(FileDialog::new(
                        Purpose::SaveGesture,
                        folder.clone(),
                        name.clone(),
                    ));
                }
                if ui
                    .button("Load gesture…")
                    .on_hover_text("Read a stroke saved from here or written by hand")
                    .clicked()
                {
                    self.dialog = Some(FileDialog::new(Purpose::LoadGesture, folder, name));
                }
            })
        })
        .response
        .on_disabled_hover_text(
            "This species tracks no head: there is nothing to follow a gesture",
        );
        ui.horizontal(|ui| {
            ui.label("Compare by");
            // A loaded file or a restored session brings its own algorithm.
            if let Some(g) = &state.settings.gesture {
                self.gesture_algorithm = g.algorithm;
            }
            let before = self.gesture_algorithm;
            ui.selectable_value(
                &mut self.gesture_algorithm,
                GestureAlgorithm::SHAPE,
                "shape",
            )
            .on_hover_text(
                "The head moves as the stroke does, in time with it, anywhere in the view",
            );
            ui.selectable_value(
                &mut self.gesture_algorithm,
                GestureAlgorithm::DIRECTION_SPEED,
                "direction & speed",
            );
            ui.selectable_value(
                &mut self.gesture_algorithm,
                GestureAlgorithm::ABSOLUTE_DISTANCE,
                "distance",
            );
            if before != self.gesture_algorithm {
                if let Some(mut g) = state.settings.gesture.clone() {
                    g.algorithm = self.gesture_algorithm;
                    self.session.set_gesture(Some(g));
                }
            }
        });
        if state.settings.gesture.is_some() && !has_gesture_term {
            ui.label(
                RichText::new("This species has no gesture fitness: the stroke is only shown.")
                    .small()
                    .weak(),
            );
        }

            });

        ui.separator();
        egui::CollapsingHeader::new(RichText::new("Files").heading())
            .default_open(true)
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    let name = format!("{}.toml", species.id());
                    let folder = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
                    if ui.button("Save population…").clicked() {
                        self.dialog =
                            Some(FileDialog::new(Purpose::Save, folder.clone(), name.clone()));
                    }
                    if ui.button("Load population…").clicked() {
                        self.dialog = Some(FileDialog::new(Purpose::Load, folder, name));
                    }
                });
                self.history_panel(ui, &species);
            });
    }

    /// The favourites shelf of the shown species: each pinned individual
    /// with its score; hover to watch it, click to bring it back, × to
    /// unpin.
    fn favourites_panel(&mut self, ui: &mut egui::Ui, species: &crate::plugin::Species) {
        let favourites = self.session.favourites().to_vec();
        ui.separator();
        ui.heading("Favourites");
        if favourites.is_empty() {
            ui.weak(
                RichText::new("Pin a window (the star at its top) to keep it here: nothing overwrites a favourite.")
                    .small(),
            );
            return;
        }
        ui.weak(RichText::new("hover to watch, click to bring back, × to unpin").small());
        let mut clicked = None;
        let mut unpin = None;
        let (slot, limits) = (&mut self.favourite_preview, &self.session.limits());
        let session = &self.session;
        ui.horizontal_wrapped(|ui| {
            for ind in &favourites {
                let text = match ind.fitness {
                    Some(f) => format!("#{} {f:.2}", ind.id),
                    None => format!("#{}", ind.id),
                };
                let r = ui.small_button(text).on_hover_ui(|ui| {
                    let label = format!("favourite #{}", ind.id);
                    individual_tooltip(ui, session, slot, limits, species, ind, label);
                });
                if r.clicked() {
                    clicked = Some(ind.id);
                }
                if ui
                    .small_button("×")
                    .on_hover_text(format!("Unpin #{}", ind.id))
                    .clicked()
                {
                    unpin = Some(ind.id);
                }
            }
        });
        if let Some(id) = clicked {
            self.placing = self.session.incoming_favourite(id);
        }
        if let Some(id) = unpin {
            self.session.unpin(id);
        }
    }

    /// Earlier generations of the shown species: pick one, hover an
    /// individual to see it live, click it to bring it back.
    fn history_panel(&mut self, ui: &mut egui::Ui, species: &crate::plugin::Species) {
        let past = self.session.past_generations();
        if past.is_empty() {
            return;
        }
        ui.separator();
        ui.heading("History");
        let last = past.len() - 1;
        let mut pick = self.history_pick.unwrap_or(last).min(last);
        if last > 0 {
            let generation = past[pick].generation;
            ui.add(
                egui::Slider::new(&mut pick, 0..=last)
                    .show_value(false)
                    .text(format!("generation {generation}")),
            )
            .on_hover_text("The earlier generations kept (the last 200, saved with the session), oldest on the left");
        }
        self.history_pick = (pick != last).then_some(pick);
        let generation = &past[pick];
        ui.weak(
            RichText::new(format!(
                "generation {} · hover to watch, click to bring back",
                generation.generation
            ))
            .small(),
        );
        let mut clicked = None;
        // The hovered individual runs live in its tooltip.
        let (slot, limits) = (&mut self.history_preview, &self.session.limits());
        let session = &self.session;
        ui.horizontal_wrapped(|ui| {
            for (k, ind) in generation.individuals.iter().enumerate() {
                let text = match ind.fitness {
                    Some(f) => format!("#{} {f:.2}", ind.id),
                    None => format!("#{}", ind.id),
                };
                let r = ui.small_button(text).on_hover_ui(|ui| {
                    let label = format!("#{} of generation {}", ind.id, ind.generation);
                    individual_tooltip(ui, session, slot, limits, species, ind, label);
                });
                if r.clicked() {
                    clicked = Some(k);
                }
            }
        });
        if let Some(k) = clicked {
            self.placing = self.session.incoming_from_history(pick, k);
        }
    }

    pub(super) fn background_view(&mut self, ui: &mut egui::Ui) {
        ui.vertical_centered(|ui| {
            ui.heading("Evolving in the background");
            if self.session.background_stopping() {
                ui.label("Stopping after the generation in progress…");
            } else {
                ui.label("Drawing is off and every core evaluates. Click anywhere to stop and see the population.");
            }
        });
        if let Some(state) = self.session.state() {
            if let Some(last) = state.history.last() {
                ui.label(format!(
                    "generation {}: mean {:.4}, best {:.4}",
                    last.generation, last.mean, last.best
                ));
            }
            let height = ui.available_height() - 10.0;
            fitness_plot(ui, &state.history, height);
        }
    }
}

/// A History or Favourites button's tooltip: the individual's generation
/// and lineage, and the individual running live under it (`slot` keeps
/// it between frames), labelled `label`.
fn individual_tooltip(
    ui: &mut egui::Ui,
    session: &Session,
    slot: &mut Option<super::preview::Preview>,
    limits: &DrawLimits,
    species: &crate::plugin::Species,
    ind: &crate::genotype::Individual,
    label: String,
) {
    ui.label(format!(
        "#{} · generation {} · {}",
        ind.id,
        ind.generation,
        lineage(&ind.parents)
    ));
    let hovered = Some(super::preview::Hovered::of(session, ind));
    super::preview::live_preview(ui, slot, limits, species, hovered, 160.0, Some(label));
}

pub(super) fn fitness_plot(ui: &mut egui::Ui, history: &[crate::engine::Stats], height: f32) {
    use egui_plot::{Line, Plot, PlotPoints};
    let mean: PlotPoints = history
        .iter()
        .filter(|s| s.mean.is_finite())
        .map(|s| [s.generation as f64, s.mean as f64])
        .collect();
    let best: PlotPoints = history
        .iter()
        .filter(|s| s.best.is_finite())
        .map(|s| [s.generation as f64, s.best as f64])
        .collect();
    // A legend would cover the small graph's lines: the colours are named
    // above it instead.
    ui.horizontal(|ui| {
        ui.label(
            RichText::new("mean")
                .small()
                .color(Color32::from_rgb(100, 180, 255)),
        );
        ui.label(
            RichText::new("best")
                .small()
                .color(Color32::from_rgb(255, 180, 80)),
        );
        ui.weak(RichText::new("fitness by generation").small());
    });
    Plot::new("fitness")
        .height((height - 20.0).max(60.0))
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(Line::new("mean fitness", mean).color(Color32::from_rgb(100, 180, 255)));
            plot.line(Line::new("best fitness", best).color(Color32::from_rgb(255, 180, 80)));
        });
}
