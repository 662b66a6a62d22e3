//! The genome windows: one slider per gene in its real units, and the Export row.

use super::*;

/// How wide a genome window opens.
const GENOME_WIDTH: f32 = 280.0;

impl CetApp {
    pub(super) fn genome_windows(&mut self, ctx: &egui::Context) {
        let Some(species) = self.session.species().cloned() else {
            return;
        };
        let m = species.manifest();
        let open: Vec<usize> = self.genomes.iter().copied().collect();
        for i in open {
            let Some(ind) = self
                .session
                .population()
                .and_then(|p| p.individuals.get(i))
                .cloned()
            else {
                self.genomes.remove(&i);
                continue;
            };
            let mut keep = true;
            let mut family = None;
            let mut publish = None;
            // It opens beside its individual (to the right, or to the left
            // when there is no room), never over it.
            let screen = ctx.content_rect();
            let beside =
                self.cells
                    .get(i)
                    .and_then(|c| c.picture)
                    .map_or(egui::pos2(240.0, 40.0), |r| {
                        let right = r.right() + 8.0;
                        let x = if right + GENOME_WIDTH <= screen.right() {
                            right
                        } else {
                            (r.left() - GENOME_WIDTH - 8.0).max(screen.left())
                        };
                        egui::pos2(x, r.top())
                    });
            egui::Window::new(format!("Genome of #{}", ind.id))
                .id(egui::Id::unique(("genome", i)))
                .default_pos(beside)
                .open(&mut keep)
                .resizable(false)
                .default_width(GENOME_WIDTH)
                .show(ctx, |ui| {
                    let parents = provenance(&self.session, &ind);
                    ui.horizontal(|ui| {
                        ui.weak(format!("generation {} · {parents}", ind.generation));
                        if ui
                            .small_button("Family tree…")
                            .on_hover_text("Its parents and ancestors, running live")
                            .clicked()
                        {
                            family = Some(i);
                        }
                        if ui
                            .small_button("Publish…")
                            .on_hover_text("Publish it to the team library")
                            .clicked()
                        {
                            publish = Some(i);
                        }
                    });
                    self.export_row(ui, i, &species);
                    egui::ScrollArea::vertical()
                        .max_height(420.0)
                        .show(ui, |ui| {
                            for (g, info) in m.genes.iter().enumerate() {
                                let mut v = ind.genes.get(g).copied().unwrap_or(0.0);
                                let clamped = std::cell::RefCell::new(None);
                                let changed = ui
                                    .add(gene_slider(&mut v, info, &clamped))
                                    .on_hover_text(gene_tooltip(info))
                                    .changed();
                                if changed {
                                    self.session.set_gene(i, g, v);
                                }
                                if let Some(notice) = clamped.into_inner() {
                                    self.session.notify(false, notice);
                                }
                            }
                        });
                });
            if !keep {
                self.genomes.remove(&i);
            }
            if let Some(i) = family {
                self.open_family(i);
            }
            if let Some(i) = publish {
                self.open_publish(i);
            }
        }
    }

    /// The Export row of individual `i`'s genome window: format, seconds,
    /// size and the button that asks where to write.
    pub(super) fn export_row(
        &mut self,
        ui: &mut egui::Ui,
        i: usize,
        species: &crate::plugin::Species,
    ) {
        let skeletal = species.has(phenotype_api::Capabilities::SKELETON);
        if self.export.format.is_skeletal() && !skeletal {
            self.export.format = Format::Gif;
        }
        ui.horizontal(|ui| {
            egui::ComboBox::from_id_salt(("export format", i))
                .selected_text(self.export.format.name())
                .width(60.0)
                .show_ui(ui, |ui| {
                    for f in Format::ALL {
                        if f.is_skeletal() && !skeletal {
                            continue;
                        }
                        ui.selectable_value(&mut self.export.format, f, f.name());
                    }
                });
            ui.add(
                egui::DragValue::new(&mut self.export.seconds)
                    .range(0.2..=crate::export::MAX_SECONDS)
                    .speed(0.1)
                    .suffix(" s"),
            )
            .on_hover_text("Seconds of animation (a still shows this moment)");
            if !self.export.format.is_skeletal() {
                ui.add(
                    egui::DragValue::new(&mut self.export.width)
                        .range(16..=crate::export::MAX_SIDE),
                );
                ui.label("×");
                ui.add(
                    egui::DragValue::new(&mut self.export.height)
                        .range(16..=crate::export::MAX_SIDE),
                );
            }
            if ui
                .add_enabled(!self.session.exporting(), egui::Button::new("Export…"))
                .on_hover_text("Write this individual as a picture, an animation or a skeleton")
                .clicked()
            {
                let folder = self.session.export_folder();
                let name = self.session.export_name(i, self.export.format.extension());
                self.export_index = Some(i);
                self.dialog = Some(FileDialog::new(Purpose::Export, folder, name));
            }
        });
    }
}

/// A gene's slider: it edits the stored value in `[0, 1]` but shows and
/// accepts the gene's meaning (`67.5°`, `3`, `square`, `on`), from the
/// species' declaration. A typed number outside the gene's range is
/// clamped into it, and `clamped` gets the notice that says so.
pub(super) fn gene_slider<'a>(
    value: &'a mut f32,
    info: &'a phenotype_api::GeneInfo,
    clamped: &'a std::cell::RefCell<Option<String>>,
) -> egui::Slider<'a> {
    egui::Slider::new(value, 0.0..=1.0)
        .text(info.label.as_str())
        .custom_formatter(move |v, _| info.display(v as f32))
        .custom_parser(move |text| {
            let (v, notice) = parse_clamped(info, text)?;
            if notice.is_some() {
                *clamped.borrow_mut() = notice;
            }
            Some(f64::from(v))
        })
}

/// `text` as a gene's stored value: what the gene's own parser reads, or a
/// number outside its range clamped to the nearer end, with the notice
/// that says so. `None` for text that is no value at all.
pub(super) fn parse_clamped(
    info: &phenotype_api::GeneInfo,
    text: &str,
) -> Option<(f32, Option<String>)> {
    if let Ok(v) = info.parse(text) {
        return Some((v, None));
    }
    let trimmed = text.trim();
    let number = trimmed
        .strip_suffix(info.unit.as_str())
        .filter(|_| !info.unit.is_empty())
        .unwrap_or(trimmed)
        .trim();
    let v: f32 = number.parse().ok().filter(|v: &f32| v.is_finite())?;
    let kind = info.known_kind();
    if matches!(
        kind,
        phenotype_api::GeneKind::CHOICE | phenotype_api::GeneKind::TOGGLE
    ) {
        return None;
    }
    let (lo, hi) = (info.min.min(info.max), info.min.max(info.max));
    let mut inside = v.clamp(lo, hi);
    if kind == phenotype_api::GeneKind::INTEGER {
        inside = inside.round().clamp(lo, hi);
    }
    let stored = info.unit_of(inside);
    let notice = format!(
        "{}: {trimmed} is outside its range ({}), so it was set to {}",
        info.label,
        info.range_text(),
        info.display(stored)
    );
    Some((stored, Some(notice)))
}

/// A gene's tooltip: its doc, then its range and unit.
pub(super) fn gene_tooltip(info: &phenotype_api::GeneInfo) -> String {
    let range = info.range_text();
    if info.doc.is_empty() {
        range
    } else {
        format!("{}\n{range}", info.doc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_typed_value_outside_the_range_is_clamped_with_a_notice() {
        let rate = phenotype_api::GeneInfo::real("rate", "Rate", 0.8, 2.5).unit("Hz");
        let (v, notice) = parse_clamped(&rate, "9").expect("a number");
        assert_eq!(rate.display(v), rate.display(rate.unit_of(2.5)));
        let notice = notice.expect("a notice");
        assert!(
            notice.contains("Rate") && notice.contains("0.8"),
            "{notice}"
        );
        let (v, notice) = parse_clamped(&rate, "1.2 Hz").expect("in range");
        assert!((rate.value(v) - 1.2).abs() < 1e-4 && notice.is_none());
        let (low, _) = parse_clamped(&rate, "-3").expect("a number");
        assert_eq!(low, rate.unit_of(0.8));
        assert!(parse_clamped(&rate, "fast").is_none(), "not a value at all");
        let levels = phenotype_api::GeneInfo::integer("levels", "Levels", 1, 8);
        let (v, notice) = parse_clamped(&levels, "12").expect("a number");
        assert_eq!(levels.display(v), "8");
        assert!(notice.is_some());
    }
}
