//! A genome running live in a small square of its own, outside the grid:
//! the hovered elite of the Explore map, the hovered individual of the
//! History panel, the members of a family tree.

use super::*;

/// One individual built as a phenotype with the seed it was evaluated with
/// ([`Session::replay_seed`]), so that it replays the scored run, and
/// stepped in real time wherever it is shown.
pub(super) struct Preview {
    pub(super) id: u64,
    /// What the corner says it is ("elite 42", "#7 of generation 3").
    pub(super) label: String,
    phenotype: Option<crate::plugin::Phenotype>,
    fault: Option<String>,
    /// The last frame's drawing (`None` before the first).
    drawing: Option<crate::plugin::Drawing>,
    scratch: Vec<glam::Vec2>,
    stepping: crate::session::clock::FixedStep,
    framing: Framing,
}

/// What a live preview shows: an individual's id, genes and the phenotype
/// seed it replays with.
pub(super) struct Hovered {
    pub(super) id: u64,
    pub(super) genes: Vec<f32>,
    pub(super) seed: u64,
}

impl Hovered {
    /// `individual` as the session replays it.
    pub(super) fn of(session: &Session, individual: &crate::genotype::Individual) -> Self {
        Self {
            id: individual.id,
            genes: individual.genes.clone(),
            seed: session.replay_seed(individual),
        }
    }
}

impl Preview {
    /// Builds `genes` of individual `id` of `species` with phenotype seed
    /// `seed` (display only: no fitness plugins run), labelled `label`.
    pub(super) fn new(
        species: &crate::plugin::Species,
        id: u64,
        genes: &[f32],
        seed: u64,
        label: String,
    ) -> Self {
        let (phenotype, fault) = match species.build(genes, seed) {
            Ok(p) => (Some(p), None),
            Err(f) => (None, Some(f.to_string())),
        };
        Self {
            id,
            label,
            phenotype,
            fault,
            drawing: None,
            scratch: Vec::new(),
            stepping: Default::default(),
            framing: Framing::default(),
        }
    }

    /// Steps the phenotype by `dt` seconds of real time and paints it into
    /// `rect` (a dark square, the label in its corner, a fault in red).
    pub(super) fn show(
        &mut self,
        painter: &egui::Painter,
        rect: Rect,
        view: &phenotype_api::View,
        limits: &DrawLimits,
        dt: f32,
    ) {
        let painter = painter.with_clip_rect(rect.intersect(painter.clip_rect()));
        let backdrop = Backdrop::for_theme(true);
        let [r, g, b] = backdrop.background;
        painter.rect_filled(rect, 4.0, Color32::from_rgb(r, g, b));
        if let Some(p) = &mut self.phenotype {
            let steps = self.stepping.advance(dt);
            // One message per frame that moved, for a species in its own
            // process.
            if steps > 0 || self.drawing.is_none() {
                let drawing = self.drawing.get_or_insert_with(Default::default);
                let step = crate::plugin::STEP_DT;
                if let Err(f) = p.advance(steps, step, limits, drawing) {
                    self.fault = Some(f.to_string());
                    self.phenotype = None;
                    self.drawing = None;
                }
            }
        }
        if let (Some(_), Some(drawing)) = (&self.phenotype, &self.drawing) {
            self.framing.update(view, &drawing.list, drawing.head, dt);
            let camera = Camera::for_view(view);
            let projection = Projection::new(
                &self.framing.shown(view),
                render::viewport(rect),
                &camera,
                self.framing.target(),
            );
            let picture = Picture {
                kind: view.kind,
                paper: view.bounds,
                backdrop,
            };
            render::paint(
                &painter,
                &picture,
                &projection,
                &drawing.list,
                &mut self.scratch,
            );
        }
        if let Some(f) = &self.fault {
            painter.text(
                rect.left_top() + Vec2::new(6.0, 6.0),
                egui::Align2::LEFT_TOP,
                f,
                egui::FontId::proportional(11.0),
                Color32::from_rgb(255, 120, 110),
            );
        }
        painter.text(
            rect.left_top() + Vec2::new(6.0, 4.0),
            egui::Align2::LEFT_TOP,
            &self.label,
            egui::FontId::proportional(11.0),
            Color32::from_gray(200),
        );
    }
}

/// A square `side` points wide in which the individual last hovered (its
/// id, genes and phenotype seed) runs live; `slot` keeps it from frame to
/// frame, `label` names it in the corner.
pub(super) fn live_preview(
    ui: &mut egui::Ui,
    slot: &mut Option<Preview>,
    limits: &DrawLimits,
    species: &crate::plugin::Species,
    hovered: Option<Hovered>,
    side: f32,
    label: Option<String>,
) {
    if let Some(Hovered { id, genes, seed }) = hovered {
        if slot.as_ref().is_none_or(|p| p.id != id) {
            let label = label.unwrap_or_else(|| format!("#{id}"));
            *slot = Some(Preview::new(species, id, &genes, seed, label));
        }
    }
    // As wide as what is above it (a tooltip's label), so the picture
    // fills its tooltip or frame rather than half of it.
    let side = side.max(ui.min_rect().width());
    let (rect, _) = ui.allocate_exact_size(Vec2::splat(side), Sense::hover());
    let painter = ui.painter_at(rect);
    let Some(preview) = slot else {
        painter.rect_filled(rect, 4.0, Color32::from_gray(24));
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "hover a cell",
            egui::FontId::proportional(12.0),
            ui.visuals().weak_text_color(),
        );
        return;
    };
    let dt = ui
        .input(|i| i.stable_dt)
        .clamp(0.0, crate::session::clock::MAX_FRAME_SECONDS);
    preview.show(&painter, rect, &species.manifest().view, limits, dt);
}
