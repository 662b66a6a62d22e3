//! The grid of animated windows: layout, each window's picture, thermometer, tag and hover, and its own 3D camera.

use super::*;

/// The colour that marks the best scored window.
pub const BEST_COLOR: Color32 = Color32::from_rgb(240, 190, 60);

/// Paints a five-pointed star at `center`, `radius` to its tips: filled, or
/// as an outline (the window's fonts have no star glyph).
pub fn star(
    painter: &egui::Painter,
    center: egui::Pos2,
    radius: f32,
    filled: bool,
    color: Color32,
) {
    let point = |k: usize| {
        let r = if k.is_multiple_of(2) {
            radius
        } else {
            radius * 0.45
        };
        let a = std::f32::consts::PI * (k as f32 / 5.0 - 0.5);
        center + Vec2::new(a.cos(), a.sin()) * r
    };
    let outline: Vec<egui::Pos2> = (0..10).map(point).collect();
    if filled {
        // The inner pentagon and a triangle per tip: each convex.
        let inner: Vec<egui::Pos2> = (0..5).map(|k| point(2 * k + 1)).collect();
        painter.add(egui::Shape::convex_polygon(inner, color, Stroke::NONE));
        for k in 0..5 {
            let tip = vec![point((2 * k + 9) % 10), point(2 * k), point(2 * k + 1)];
            painter.add(egui::Shape::convex_polygon(tip, color, Stroke::NONE));
        }
    } else {
        painter.add(egui::Shape::closed_line(outline, Stroke::new(1.2, color)));
    }
}

/// How long the window "Show the best so far" found stays outlined.
const HIGHLIGHT_SECONDS: f64 = 4.0;

impl CetApp {
    /// While an individual waits to come back: what it is, and the ways to
    /// place it (a window click replaces, the button adds), or cancel.
    pub(super) fn placing_bar(&mut self, ui: &mut egui::Ui) {
        let Some(incoming) = &self.placing else {
            return;
        };
        let text = format!(
            "Bringing back #{} ({}): click the window it should replace, or",
            incoming.id, incoming.origin
        );
        let mut place = None;
        let mut cancel = false;
        egui::Frame::new()
            .fill(Color32::from_rgb(60, 52, 20))
            .inner_margin(4.0)
            .corner_radius(4.0)
            .show(ui, |ui| {
                ui.horizontal_wrapped(|ui| {
                    ui.label(RichText::new(text).color(BEST_COLOR));
                    if ui.button("Add to the grid").clicked() {
                        place = Some(crate::session::Place::Add);
                    }
                    if ui.button("Cancel").on_hover_text("Escape").clicked() {
                        cancel = true;
                    }
                });
            });
        if let Some(p) = place {
            if let Some(incoming) = self.placing.take() {
                self.session.place(&incoming, p);
            }
        } else if cancel {
            self.placing = None;
        }
    }

    pub(super) fn grid(&mut self, ui: &mut egui::Ui, dt: f32) {
        let Some(species) = self.session.species().cloned() else {
            ui.centered_and_justified(|ui| {
                ui.label("No species is loaded. See the Plugins panel for why.");
            });
            return;
        };
        if self.session.quarantined() {
            ui.centered_and_justified(|ui| {
                ui.label(RichText::new("This species is quarantined after repeated faults. Reset or load a population to try again.").color(Color32::from_rgb(255, 120, 110)));
            });
            return;
        }
        let view = species.manifest().view;
        let camera_key = species.id().to_owned();
        let n = self.session.live().len().min(MAX_INTERFACE_POPULATION);
        let mut cameras = self.cameras.remove(&camera_key).unwrap_or_default();
        if cameras.len() < n {
            cameras.resize(n, Camera::for_view(&view));
        }
        // Ids repeat across species: another species' fitted area is not
        // this one's.
        if self.cells_species.as_deref() != Some(species.id()) {
            self.cells.iter_mut().for_each(|c| c.framed = None);
            self.cells_species = Some(species.id().to_owned());
        }
        if self.cells.len() != n {
            self.cells.resize_with(n, || Cell {
                scratch: Vec::new(),
                picture: None,
                warning: None,
                framing: Framing::default(),
                framed: None,
            });
        }
        let area = ui.available_rect_before_wrap();
        let (cols, size) = grid_layout(area.size(), n, 8.0);
        let ids: Vec<u64> = self
            .session
            .population()
            .map(|p| p.individuals.iter().map(|i| i.id).collect())
            .unwrap_or_default();
        // Sorting only changes where each window is placed: each keeps its
        // individual, phenotype, camera and seed.
        let order = self.order(n);
        let best = self.session.best_shown();
        for (slot, &i) in order.iter().enumerate() {
            let (row, col) = (slot / cols, slot % cols);
            let min =
                area.min + Vec2::new(col as f32 * (size.x + 8.0), row as f32 * (size.y + 8.0));
            let rect = Rect::from_min_size(min, size);
            let id = ids.get(i).copied().unwrap_or(i as u64);
            let before = cameras[i];
            self.cell(ui, i, id, rect, &view, &mut cameras[i], dt);
            self.mark(ui, rect, id, best == Some(i));
            if self.cameras_together && cameras[i] != before {
                let moved = cameras[i];
                cameras.iter_mut().for_each(|c| *c = moved);
            }
        }
        self.cameras.insert(camera_key, cameras);
    }

    /// The population's indices in the order the grid places them: as
    /// they are, or by score, best first, unscored last.
    pub fn order(&self, n: usize) -> Vec<usize> {
        let mut order: Vec<usize> = (0..n).collect();
        if self.sort_by_fitness {
            // Each score once (it hashes the genes), not once per comparison.
            let scores: Vec<f32> = (0..n)
                .map(|i| {
                    (self.session.score(i))
                        .filter(|f| f.is_finite())
                        .unwrap_or(f32::NEG_INFINITY)
                })
                .collect();
            // Stable: equal scores keep their order.
            order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
        }
        order
    }

    /// Whether the grid is sorted by score.
    pub fn sorted_by_fitness(&self) -> bool {
        self.sort_by_fitness
    }

    /// Sorts the grid by score, best first (or shows it in population
    /// order).
    pub fn set_sort_by_fitness(&mut self, sorted: bool) {
        self.sort_by_fitness = sorted;
    }

    /// Outlines the best scored window in gold, and the one "Show the best
    /// so far" found (for a few seconds) in white.
    fn mark(&mut self, ui: &mut egui::Ui, rect: Rect, id: u64, best: bool) {
        let now = ui.input(|i| i.time);
        let found = self
            .highlight
            .is_some_and(|(h, at)| h == id && now - at < HIGHLIGHT_SECONDS);
        if best {
            ui.painter().rect_stroke(
                rect,
                4.0,
                Stroke::new(2.5, BEST_COLOR),
                egui::StrokeKind::Inside,
            );
            // Bottom left: the pin has the bottom-right corner.
            let badge = egui::pos2(rect.left() + THERMOMETER + 20.0, rect.bottom() - 6.0);
            let text = ui.painter().text(
                badge,
                egui::Align2::LEFT_BOTTOM,
                "best",
                egui::FontId::proportional(11.0),
                BEST_COLOR,
            );
            star(
                ui.painter(),
                egui::pos2(text.left() - 7.0, text.center().y),
                5.5,
                true,
                BEST_COLOR,
            );
        }
        if found {
            ui.painter().rect_stroke(
                rect.expand(2.0),
                5.0,
                Stroke::new(2.0, Color32::WHITE),
                egui::StrokeKind::Outside,
            );
        }
    }

    /// The 3D camera of window `index` of species `species`, once shown.
    pub fn camera(&self, species: &str, index: usize) -> Option<Camera> {
        self.cameras.get(species)?.get(index).copied()
    }

    /// The area of its picture space window `index` shows (a plane
    /// picture that drew past its declared space is shown whole); `None`
    /// before it was drawn, or for other views.
    pub fn shown_area(&self, index: usize) -> Option<phenotype_api::Bounds> {
        let cell = self.cells.get(index)?;
        cell.framed?;
        cell.framing.fitted()
    }

    /// Makes orbiting one window move every window's camera (or not).
    pub fn set_cameras_together(&mut self, together: bool) {
        self.cameras_together = together;
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn cell(
        &mut self,
        ui: &mut egui::Ui,
        i: usize,
        id: u64,
        rect: Rect,
        view: &phenotype_api::View,
        camera: &mut Camera,
        dt: f32,
    ) {
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        response.widget_info(|| {
            egui::WidgetInfo::labeled(egui::Role::Canvas, true, format!("individual {i}"))
        });
        let painter = ui.painter_at(rect);
        let dark = ui.visuals().dark_mode;
        let backdrop = Backdrop::for_theme(dark);
        let [r, g, b] = backdrop.background;
        painter.rect_filled(rect, 4.0, Color32::from_rgb(r, g, b));
        let thermo = Rect::from_min_max(rect.min, egui::pos2(rect.min.x + THERMOMETER, rect.max.y));
        let picture = Rect::from_min_max(egui::pos2(thermo.max.x + 2.0, rect.min.y), rect.max);

        let framing = match self.cells.get_mut(i) {
            Some(cell) => {
                cell.picture = Some(picture);
                *cell.framing_for(id)
            }
            None => Framing::default(),
        };
        let shown = framing.shown(view);
        let projection =
            Projection::new(&shown, render::viewport(picture), camera, framing.target());
        let target = framing.target();

        // Interaction: the gesture tool records a stroke; otherwise a
        // thermometer drag sets the rating, holding elsewhere raises it, the
        // asexual tool picks the parent; right-drag orbits a 3D camera.
        if self.gesture_tool {
            self.record_stroke(ui, &response, i, &projection, camera, target);
        } else if response.is_pointer_button_down_on() && ui.input(|inp| inp.pointer.primary_down())
        {
            if let Some(pos) = response.interact_pointer_pos() {
                if thermo.expand2(Vec2::new(3.0, 0.0)).contains(pos) {
                    let v = 1.0 - (pos.y - thermo.top()) / thermo.height();
                    self.session.set_rating(i, v);
                } else if !self.asexual_tool && self.placing.is_none() {
                    self.session.hold(i, dt);
                }
            }
        }
        if response.clicked() {
            if let Some(incoming) = self.placing.take() {
                self.session
                    .place(&incoming, crate::session::Place::Replace(i));
                return;
            }
        }
        if self.asexual_tool && response.clicked() {
            self.asexual_tool = false;
            self.genomes.clear();
            self.session.asexual(i);
            return;
        }
        if view.kind == ViewKind::SPACE {
            if response.dragged_by(PointerButton::Secondary) {
                let d = response.drag_delta();
                camera.orbit(d.x, d.y);
            }
            if response.hovered() {
                let scroll = ui.input(|inp| inp.smooth_scroll_delta.y);
                if scroll != 0.0 {
                    camera.zoom(scroll);
                }
            }
        }

        // The picture: what the session's last frame drew (it steps and
        // draws every window at once, in the species' own process when
        // isolated).
        let fault = self.session.live().get(i).and_then(|l| l.fault.clone());
        let picture_of = Picture {
            kind: view.kind,
            paper: view.bounds,
            backdrop,
        };
        if let Some(cell) = self.cells.get_mut(i) {
            // A faulted window shows its backdrop with the fault over it.
            let empty = DrawList::new();
            let list = match self.session.live().get(i) {
                Some(live) if live.phenotype.is_some() => {
                    let drawing = &live.drawing;
                    cell.warning = drawing.warning.clone();
                    cell.framing_for(id)
                        .update(view, &drawing.list, drawing.head, dt);
                    &drawing.list
                }
                _ => &empty,
            };
            render::paint(
                &painter.with_clip_rect(picture),
                &picture_of,
                &projection,
                list,
                &mut cell.scratch,
            );
        }

        self.paint_gesture(&painter.with_clip_rect(picture), &projection, i);

        // Thermometer.
        let rating = self.session.rating(i);
        painter.rect_filled(
            thermo,
            2.0,
            if dark {
                Color32::from_gray(50)
            } else {
                Color32::from_gray(215)
            },
        );
        if rating > 0.0 {
            let top = thermo.bottom() - rating * thermo.height();
            painter.rect_filled(
                Rect::from_min_max(egui::pos2(thermo.left(), top), thermo.max),
                2.0,
                Color32::from_rgb(230, 90, 50),
            );
        }
        let border = if response.hovered() {
            Color32::from_gray(140)
        } else {
            Color32::from_gray(70)
        };
        painter.rect_stroke(
            rect,
            4.0,
            Stroke::new(1.0, border),
            egui::StrokeKind::Inside,
        );
        // The id, its last fitness and the rating (once known) on a dark
        // tag, legible over any picture; generation and parents in the
        // tooltip.
        let fitness = self.session.score(i);
        let tag_text = match (fitness, rating > 0.0) {
            (Some(f), true) => format!("#{id} · {f:.2} · rated {rating:.2}"),
            (Some(f), false) => format!("#{id} · {f:.2}"),
            (None, true) => format!("#{id} · rated {rating:.2}"),
            (None, false) => format!("#{id}"),
        };
        // Only the hovered window builds its tooltip's text (not every
        // window every frame).
        let about = response
            .hovered()
            .then(|| self.session.population().and_then(|p| p.individuals.get(i)))
            .flatten();
        if let Some(ind) = about {
            let parents = provenance(&self.session, ind);
            let fitness = fitness.map_or("not evaluated yet".to_owned(), |f| {
                format!("fitness {f:.4}")
            });
            response.clone().on_hover_text(format!(
                "#{id} · generation {} · {parents}\n{fitness} · your rating {rating:.2}",
                ind.generation
            ));
        }
        let galley = painter.layout_no_wrap(
            tag_text,
            egui::FontId::proportional(10.0),
            Color32::from_gray(210),
        );
        let at = picture.left_top() + Vec2::new(4.0, 3.0);
        let tag = Rect::from_min_size(at, galley.size()).expand2(Vec2::new(3.0, 1.0));
        painter.rect_filled(tag, 3.0, Color32::from_black_alpha(150));
        painter.galley(at, galley, Color32::from_gray(210));
        let fault = fault.or_else(|| self.cells.get(i).and_then(|c| c.warning.clone()));
        if let Some(f) = fault {
            // A label, not paint: screen readers (and tests) see it.
            let area = picture.shrink2(Vec2::new(4.0, 16.0));
            ui.put(
                area,
                egui::Label::new(
                    RichText::new(format!("fault: {f}"))
                        .small()
                        .color(Color32::from_rgb(255, 120, 110)),
                )
                .wrap(),
            );
        }
        let button = Rect::from_min_size(
            egui::pos2(rect.right() - 44.0, rect.top() + 2.0),
            Vec2::new(42.0, 16.0),
        );
        let toggled = ui
            .put(button, egui::Button::new(RichText::new("genes").small()))
            .on_hover_text("Open this genome")
            .clicked();
        let pinned = self.session.is_pinned(id);
        // The pin sits in the bottom-right corner, clear of the tag and the
        // buttons however narrow the window.
        let pin_rect = Rect::from_min_size(
            egui::pos2(rect.right() - 24.0, rect.bottom() - 20.0),
            Vec2::new(20.0, 16.0),
        );
        let pin = ui.allocate_rect(pin_rect, Sense::click());
        pin.widget_info(|| {
            egui::WidgetInfo::labeled(
                egui::Role::Button,
                true,
                if pinned { "unpin" } else { "pin" },
            )
        });
        let fill = if pin.hovered() {
            Color32::from_gray(90)
        } else {
            Color32::from_gray(60)
        };
        ui.painter().rect_filled(pin_rect, 3.0, fill);
        let color = if pinned {
            BEST_COLOR
        } else {
            Color32::from_gray(200)
        };
        star(ui.painter(), pin_rect.center(), 6.0, pinned, color);
        let pin = pin.on_hover_text(if pinned {
            "Pinned: kept in Favourites whatever happens to the population; click to unpin"
        } else {
            "Pin: keep this individual in Favourites"
        });
        if pin.clicked() {
            if pinned {
                self.session.unpin(id);
            } else {
                self.session.pin(i);
            }
        }
        if toggled && !self.genomes.remove(&i) {
            self.genomes.insert(i);
        }
        // Room permitting (not in a grid of a hundred), the family tree too.
        if rect.width() >= 120.0 {
            let family = button.translate(Vec2::new(-46.0, 0.0));
            if ui
                .put(family, egui::Button::new(RichText::new("family").small()))
                .on_hover_text("Show this individual's parents and ancestors, running live")
                .clicked()
            {
                self.open_family(i);
            }
        }
        // And publishing, for windows wide enough for three buttons.
        if rect.width() >= 170.0 {
            let publish = Rect::from_min_size(
                button.left_top() + Vec2::new(-100.0, 0.0),
                Vec2::new(52.0, 16.0),
            );
            if ui
                .put(publish, egui::Button::new(RichText::new("publish").small()))
                .on_hover_text("Publish this individual to the team library")
                .clicked()
            {
                self.open_publish(i);
            }
        }
    }
}
