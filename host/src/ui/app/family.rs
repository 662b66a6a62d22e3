//! The family tree window: an individual's parents, grandparents and
//! further ancestors as far as the kept generations reach, each running
//! live, laid out as the layered graph [`crate::genealogy`] computes.

use super::*;
use crate::genealogy::{FamilyTree, Place, MAX_DEPTH};

/// Side of a member's live picture, in points.
const SIDE: f32 = 96.0;
/// Room under a picture for its caption.
const CAPTION: f32 = 28.0;
/// Horizontal gap between neighbours, in member widths.
const GAP: f32 = 0.25;
/// Vertical gap between rows, in points.
const ROW_GAP: f32 = 26.0;
/// Generations back when a family window opens.
const DEFAULT_DEPTH: usize = 3;

/// An open family tree: computed when opened (the members are copies, so
/// the tree stays whole while the population moves on) and again when its
/// depth changes.
pub(super) struct FamilyView {
    /// The species it belongs to: the window closes when another is shown.
    species: String,
    /// The individual's window when the tree was opened.
    index: usize,
    /// Its id.
    id: u64,
    depth: usize,
    tree: FamilyTree,
    places: Vec<Place>,
    /// One live picture per kept member; `None` for a member known only by id.
    previews: Vec<Option<Preview>>,
}

impl CetApp {
    /// Opens (or brings up to date) the family tree of window `index`'s
    /// individual.
    pub fn open_family(&mut self, index: usize) {
        let depth = self.family.as_ref().map_or(DEFAULT_DEPTH, |f| f.depth);
        self.family = self.family_view(index, depth);
    }

    /// The open family tree's member ids, the individual first (none when
    /// no family window is open).
    pub fn family_members(&self) -> Vec<u64> {
        self.family
            .as_ref()
            .map(|f| f.tree.members.iter().map(|m| m.id).collect())
            .unwrap_or_default()
    }

    fn family_view(&self, index: usize, depth: usize) -> Option<FamilyView> {
        let species = self.session.species()?;
        let tree = self.session.family_tree(index, depth)?;
        let places = tree.layout(GAP);
        let previews = tree
            .members
            .iter()
            .map(|m| {
                m.individual.as_ref().map(|i| {
                    let seed = self.session.replay_seed(i);
                    Preview::new(species, i.id, &i.genes, seed, format!("#{}", i.id))
                })
            })
            .collect();
        Some(FamilyView {
            species: species.id().to_owned(),
            index,
            id: tree.members[0].id,
            depth,
            tree,
            places,
            previews,
        })
    }

    pub(super) fn family_window(&mut self, ctx: &egui::Context) {
        let Some(species) = self.session.species().cloned() else {
            self.family = None;
            return;
        };
        let Some(mut view) = self.family.take() else {
            return;
        };
        if view.species != species.id() {
            return;
        }
        let mut keep = true;
        let mut bring_back = None;
        let mut depth = view.depth;
        // Big enough for the whole tree, within the screen.
        let screen = ctx.content_rect().size() * 0.85;
        let content = content_size(&view.places) + Vec2::new(24.0, 80.0);
        egui::Window::new(format!("Family of #{}", view.id))
            .id(egui::Id::unique(("family tree", view.id)))
            .open(&mut keep)
            .default_size(content.min(screen).max(Vec2::new(320.0, 240.0)))
            .resizable(true)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    ui.add(egui::Slider::new(&mut depth, 1..=MAX_DEPTH).text("generations back"));
                    let missing = view.tree.missing();
                    let text = if missing == 0 {
                        format!("{} ancestors", view.tree.members.len() - 1)
                    } else {
                        format!(
                            "{} ancestors, {missing} no longer kept",
                            view.tree.members.len() - 1
                        )
                    };
                    ui.weak(text).on_hover_text(format!(
                        "The tool keeps the last {} generations of each species, saved with the session",
                        crate::session::HISTORY_DEPTH
                    ));
                });
                ui.weak("Older generations above. Right-click an ancestor to bring it back.");
                egui::ScrollArea::both().show(ui, |ui| {
                    bring_back = draw_tree(ui, &mut view, &species, &self.session.limits());
                });
            });
        if depth != view.depth {
            // Deeper or shallower: the same individual, if it is still there.
            let same = self
                .session
                .population()
                .and_then(|p| p.individuals.get(view.index))
                .is_some_and(|i| i.id == view.id);
            if same {
                if let Some(v) = self.family_view(view.index, depth) {
                    view = v;
                }
            }
        }
        if let Some(ancestor) = bring_back {
            self.placing = self.session.incoming_ancestor(&ancestor);
            // Out of the way of the windows, one of which the user picks.
            keep = false;
        }
        if keep {
            self.family = Some(view);
        }
    }
}

/// Draws the tree's links and live members; returns the ancestor the user
/// asked to bring back, if any.
fn draw_tree(
    ui: &mut egui::Ui,
    view: &mut FamilyView,
    species: &crate::plugin::Species,
    limits: &DrawLimits,
) -> Option<crate::genotype::Individual> {
    let row_height = SIDE + CAPTION + ROW_GAP;
    let (area, _) = ui.allocate_exact_size(content_size(&view.places), Sense::hover());
    let rect_of = |p: &Place| {
        Rect::from_min_size(
            area.min + Vec2::new(p.x * SIDE, p.row as f32 * row_height),
            Vec2::splat(SIDE),
        )
    };
    let painter = ui.painter_at(area);
    let line = Stroke::new(1.5, ui.visuals().weak_text_color());
    for &(parent, child) in &view.tree.links {
        if let (Some(p), Some(c)) = (view.places.get(parent), view.places.get(child)) {
            let from = rect_of(p).center_bottom() + Vec2::new(0.0, CAPTION - 2.0);
            let to = rect_of(c).center_top();
            painter.line_segment([from, to], line);
        }
    }
    let view_of_species = species.manifest().view;
    let dt = ui
        .input(|i| i.stable_dt)
        .clamp(0.0, crate::session::clock::MAX_FRAME_SECONDS);
    let mut bring_back = None;
    for (i, member) in view.tree.members.iter().enumerate() {
        let Some(place) = view.places.get(i) else {
            continue;
        };
        let rect = rect_of(place);
        let response = ui
            .interact(
                rect,
                ui.scope_id().with(("member", member.id)),
                Sense::click(),
            )
            .on_hover_text(about(member));
        response.widget_info(|| {
            egui::WidgetInfo::labeled(egui::Role::Canvas, true, format!("ancestor #{}", member.id))
        });
        // Only members on screen are stepped and drawn.
        if ui.is_rect_visible(rect) {
            match view.previews.get_mut(i).and_then(Option::as_mut) {
                Some(preview) => preview.show(&painter, rect, &view_of_species, limits, dt),
                None => {
                    painter.rect_filled(rect, 4.0, Color32::from_gray(40));
                    painter.text(
                        rect.center(),
                        egui::Align2::CENTER_CENTER,
                        "not kept",
                        egui::FontId::proportional(12.0),
                        Color32::from_gray(150),
                    );
                }
            }
            let border = if i == 0 {
                Stroke::new(2.0, Color32::from_rgb(230, 90, 50))
            } else {
                Stroke::new(1.0, Color32::from_gray(90))
            };
            painter.rect_stroke(rect, 4.0, border, egui::StrokeKind::Inside);
            painter.text(
                rect.center_bottom() + Vec2::new(0.0, 3.0),
                egui::Align2::CENTER_TOP,
                caption(member),
                egui::FontId::proportional(10.0),
                ui.visuals().text_color(),
            );
        }
        if i > 0 {
            if let Some(ind) = &member.individual {
                response.context_menu(|ui| {
                    if ui.button("Bring back into the population").clicked() {
                        bring_back = Some(ind.clone());
                        ui.close();
                    }
                });
            }
        }
    }
    bring_back
}

/// The drawn tree's size, in points.
fn content_size(places: &[Place]) -> Vec2 {
    let width = places.iter().map(|p| p.x).fold(0.0, f32::max) + 1.0;
    let rows = places.iter().map(|p| p.row).max().unwrap_or(0) + 1;
    let size = Vec2::new(
        width * SIDE,
        rows as f32 * (SIDE + CAPTION + ROW_GAP) - ROW_GAP,
    );
    size.max(Vec2::splat(SIDE))
}

/// Under a member's picture: its generation and fitness.
fn caption(member: &crate::genealogy::Member) -> String {
    match &member.individual {
        Some(i) => match i.fitness {
            Some(f) => format!("gen {} · {f:.3}", i.generation),
            None => format!("gen {}", i.generation),
        },
        None => format!("#{}", member.id),
    }
}

/// A member's tooltip: who it is, its parents, its fitness.
fn about(member: &crate::genealogy::Member) -> String {
    match &member.individual {
        Some(i) => {
            let fitness = i
                .fitness
                .map_or("not evaluated".to_owned(), |f| format!("fitness {f:.4}"));
            format!(
                "#{} · generation {} · {}\n{fitness}",
                i.id,
                i.generation,
                lineage(&i.parents)
            )
        }
        None => format!(
            "#{}: its generation is no longer kept (the tool keeps the last {})",
            member.id,
            crate::session::HISTORY_DEPTH
        ),
    }
}
