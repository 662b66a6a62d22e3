//! The Explore view: the archive as a map over two descriptor axes, the hovered elite running live, and the coverage and QD-score graph.

use super::*;

impl CetApp {
    /// The exploration's archive as a map over two chosen descriptors, each
    /// cell coloured by the best score of the elites that fall in it; click
    /// a cell to put its best elite into the population.
    pub(super) fn explore_view(&mut self, ui: &mut egui::Ui) {
        let Some(species) = self.session.species().cloned() else {
            return;
        };
        let descriptors = &species.manifest().descriptors;
        let labels: Vec<&str> = descriptors.iter().map(|d| d.label.as_str()).collect();
        ui.horizontal(|ui| {
            ui.heading("Exploring");
            if ui.button("Stop exploring").clicked() {
                self.session.stop_explore();
            }
            let (x, y) = &mut self.explore_axes;
            for (name, axis) in [("across", x), ("up", y)] {
                *axis = (*axis).min(labels.len().saturating_sub(1));
                egui::ComboBox::from_label(name)
                    .selected_text(labels.get(*axis).copied().unwrap_or("-"))
                    .show_ui(ui, |ui| {
                        for (i, l) in labels.iter().enumerate() {
                            ui.selectable_value(axis, i, *l);
                        }
                    });
            }
        });
        let Some((archive, progress)) = self.session.exploration() else {
            return;
        };
        let Some(last) = progress.last() else {
            ui.label("evaluating the first batch…");
            return;
        };
        ui.label(format!(
            "{} evaluations · {} cells filled ({:.1}%) · QD-score {:.2} · best {:.4}",
            last.evaluations,
            last.filled,
            100.0 * last.coverage,
            last.qd_score,
            last.best
        ));
        let Some(archive) = archive else {
            return;
        };
        let grid = archive.grid();
        let n = grid.per_axis;
        let (ax, ay) = self.explore_axes;
        // The best elite per map cell, over the other descriptors.
        let mut best: Vec<Option<(f32, u64)>> = vec![None; n * n];
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for (cell, e) in archive.elites() {
            let c = grid.coordinates(cell);
            let (Some(&cx), Some(&cy)) = (c.get(ax), c.get(ay)) else {
                continue;
            };
            let slot = &mut best[cy * n + cx];
            if slot.is_none_or(|(s, _)| e.score > s) {
                *slot = Some((e.score, e.individual.id));
            }
            lo = lo.min(e.score);
            hi = hi.max(e.score);
        }
        // The scale starts at the 5th percentile: a few very poor elites
        // would otherwise paint every other cell the same red.
        let mut scores: Vec<f32> = best.iter().flatten().map(|(s, _)| *s).collect();
        scores.sort_by(f32::total_cmp);
        if let Some(&p5) = scores.get(scores.len() / 20) {
            lo = p5.min(hi);
        }
        // The map on the left, the hovered elite and the graphs on the right.
        let panel = (ui.available_width() * 0.36).clamp(180.0, 360.0);
        let side = (ui.available_width() - panel - 12.0)
            .min(ui.available_height() - 30.0)
            .max(60.0);
        let progress: Vec<Progress> = progress.to_vec();
        let mut hovered = None;
        let mut picked = None;
        ui.horizontal_top(|ui| {
            let (rect, response) = ui.allocate_exact_size(Vec2::splat(side), Sense::click());
            let painter = ui.painter_at(rect);
            painter.rect_filled(rect, 0.0, Color32::from_gray(20));
            let cell = side / n as f32;
            for cy in 0..n {
                for cx in 0..n {
                    let r = Rect::from_min_size(
                        egui::pos2(
                            rect.left() + cx as f32 * cell,
                            rect.bottom() - (cy + 1) as f32 * cell,
                        ),
                        Vec2::splat(cell),
                    )
                    .shrink(1.0);
                    if let Some((score, id)) = best[cy * n + cx] {
                        let t = if hi > lo {
                            (score - lo) / (hi - lo)
                        } else {
                            1.0
                        };
                        painter.rect_filled(r, 1.0, score_color(t));
                        if t >= BEST_SHARE {
                            painter.rect_stroke(
                                r,
                                1.0,
                                Stroke::new(1.5, super::grid::BEST_COLOR),
                                egui::StrokeKind::Inside,
                            );
                        }
                        if response.hovered() && response.hover_pos().is_some_and(|p| r.contains(p))
                        {
                            painter.rect_stroke(
                                r,
                                1.0,
                                Stroke::new(2.0, Color32::WHITE),
                                egui::StrokeKind::Inside,
                            );
                            response.clone().on_hover_text(format!(
                                "elite {id}: score {score:.4}\nclick to bring it into the population (you pick its window)"
                            ));
                            hovered = Some(id);
                            if response.clicked() {
                                picked = Some(id);
                            }
                        }
                    } else {
                        painter.rect_filled(r, 1.0, Color32::from_gray(34));
                    }
                }
            }
            ui.vertical(|ui| {
                let elite = archive_elite(&self.session, hovered);
                let label = elite.as_ref().map(|e| format!("elite {}", e.id));
                super::preview::live_preview(
                    ui,
                    &mut self.preview,
                    &self.session.limits(),
                    &species,
                    elite,
                    panel,
                    label,
                );
                explore_plot(ui, &progress, panel);
            });
        });
        score_legend(ui, lo, hi, side.min(320.0));
        ui.weak(format!(
            "{} across, {} up; colour: the cell's best score; gold outline: within {:.0}% of \
             the best; hover a cell to see its best elite run",
            labels.get(ax).copied().unwrap_or("-"),
            labels.get(ay).copied().unwrap_or("-"),
            100.0 * (1.0 - BEST_SHARE)
        ));
        if let Some(id) = picked {
            // Nothing is replaced unasked: the elite waits to be placed
            // (added here, or in a window picked once exploring stops).
            self.placing = self.session.incoming_elite(id);
        }
    }
}

/// Cells scoring at least this share of the way from the lowest to the
/// best are outlined as among the best.
const BEST_SHARE: f32 = 0.95;

/// The map's colour for a score `t` of the way from the lowest (0, blue)
/// to the best (1, red).
fn score_color(t: f32) -> Color32 {
    let t = t.clamp(0.0, 1.0);
    Color32::from_rgb(
        (40.0 + 215.0 * t) as u8,
        (60.0 + 120.0 * (1.0 - (2.0 * t - 1.0).abs())) as u8,
        (200.0 * (1.0 - t)) as u8,
    )
}

/// The colour scale under the map: the gradient from the lowest score to
/// the best, with both written at its ends and the best band outlined.
fn score_legend(ui: &mut egui::Ui, lo: f32, hi: f32, width: f32) {
    if !(lo.is_finite() && hi.is_finite()) {
        return;
    }
    ui.horizontal(|ui| {
        ui.label(egui::RichText::new(format!("{lo:.3} or less")).small());
        let (rect, _) = ui.allocate_exact_size(Vec2::new(width, 12.0), Sense::hover());
        let painter = ui.painter_at(rect);
        let steps = 48;
        for k in 0..steps {
            let t = k as f32 / (steps - 1) as f32;
            let x0 = rect.left() + rect.width() * k as f32 / steps as f32;
            let x1 = rect.left() + rect.width() * (k + 1) as f32 / steps as f32;
            let band =
                Rect::from_min_max(egui::pos2(x0, rect.top()), egui::pos2(x1, rect.bottom()));
            painter.rect_filled(band, 0.0, score_color(t));
        }
        let best = Rect::from_min_max(
            egui::pos2(rect.left() + rect.width() * BEST_SHARE, rect.top()),
            rect.max,
        );
        painter.rect_stroke(
            best,
            0.0,
            Stroke::new(1.5, super::grid::BEST_COLOR),
            egui::StrokeKind::Inside,
        );
        ui.label(egui::RichText::new(format!("{hi:.3} best")).small());
    });
}

/// The genes of elite `id` of the running exploration, if any.
pub(super) fn archive_elite(session: &Session, id: Option<u64>) -> Option<super::preview::Hovered> {
    let id = id?;
    let (archive, _) = session.exploration()?;
    archive?
        .elites()
        .find(|(_, e)| e.individual.id == id)
        .map(|(_, e)| super::preview::Hovered::of(session, &e.individual))
}

/// Coverage (%) and QD-score of an exploration over its evaluations.
pub(super) fn explore_plot(ui: &mut egui::Ui, progress: &[Progress], width: f32) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    let coverage: PlotPoints = progress
        .iter()
        .map(|p| [p.evaluations as f64, 100.0 * p.coverage])
        .collect();
    let top = progress.last().map_or(1.0, |p| p.qd_score.max(1e-9));
    let qd: PlotPoints = progress
        .iter()
        .map(|p| [p.evaluations as f64, 100.0 * p.qd_score / top])
        .collect();
    Plot::new("explore")
        .width(width)
        .height(width * 0.6)
        .legend(Legend::default())
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(Line::new("coverage %", coverage).color(Color32::from_rgb(100, 180, 255)));
            plot.line(Line::new("QD-score (% of now)", qd).color(Color32::from_rgb(255, 180, 80)));
        });
}
