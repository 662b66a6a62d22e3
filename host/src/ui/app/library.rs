//! The Library window: the team's published characters as animated
//! thumbnails, filtered by species, tag and author; Branch brings one into
//! the population (placed as any individual coming back is, undoable);
//! ratings, retraction, an entry's lineage across people, and the Publish
//! form that the genome windows and the grid's windows open. Everything it
//! does goes through [`Session`]'s library calls, which never wait on the
//! database.

use super::{grid::BEST_COLOR, *};
use crate::{
    genealogy::{layered, Place as TreePlace},
    library::{Entry, Location, Thumbnail},
    session::{Connection, PublishForm},
};

/// Thumbnail size in the window, in points (the rendered GIFs' own).
const THUMB: Vec2 = Vec2::new(160.0, 120.0);
/// Width of one entry's card.
const CARD_WIDTH: f32 = 196.0;
/// Thumbnails decoded per frame at most, so a long list opens smoothly.
const DECODES_PER_FRAME: usize = 4;
/// Side of a lineage member's thumbnail, and the gaps of its layout.
const LINEAGE_SIDE: Vec2 = Vec2::new(120.0, 90.0);
const LINEAGE_CAPTION: f32 = 30.0;
const LINEAGE_GAP: f32 = 0.25;
const LINEAGE_ROW_GAP: f32 = 24.0;

/// What the Library window keeps between frames.
#[derive(Default)]
pub(super) struct LibraryView {
    /// Whether the window is open.
    pub(super) open: bool,
    /// Who the user is, for a library opened when the window first opens.
    pub(super) member: Option<String>,
    /// Filters: a species id (none: all), a tag and an author (empty: any).
    species: Option<String>,
    tag: String,
    author: String,
    /// Decoded thumbnails by entry id.
    thumbnails: HashMap<String, Thumb>,
    /// The individual being published (its window and id) and its form.
    publishing: Option<(usize, u64, PublishForm)>,
    /// The lineage window's layout, for the lineage it was made for.
    lineage: Option<LineageLayout>,
}

/// A lineage laid out for drawing: computed when it arrives, kept while it
/// is shown.
struct LineageLayout {
    /// The entry whose lineage it is, and how many members it had.
    id: String,
    members: usize,
    /// Its title, and the authors who took part, for the window's words.
    title: String,
    authors: String,
    /// `(parent, child)` by member index, and where each member goes.
    links: Vec<(usize, usize)>,
    places: Vec<TreePlace>,
}

impl LineageLayout {
    fn new(id: &str, line: &[(i32, Entry)]) -> Self {
        let index: HashMap<&str, usize> = line
            .iter()
            .enumerate()
            .map(|(k, (_, e))| (e.id.as_str(), k))
            .collect();
        let links: Vec<(usize, usize)> = line
            .iter()
            .enumerate()
            .filter_map(|(k, (_, e))| Some((*index.get(e.parent.as_deref()?)?, k)))
            .collect();
        let authors: std::collections::BTreeSet<&str> =
            line.iter().map(|(_, e)| e.author.as_str()).collect();
        Self {
            id: id.to_owned(),
            members: line.len(),
            title: line
                .iter()
                .find(|(_, e)| e.id == id)
                .map_or(id.to_owned(), |(_, e)| e.title.clone()),
            authors: authors.into_iter().collect::<Vec<_>>().join(", "),
            places: layered(line.len(), &links, LINEAGE_GAP),
            links,
        }
    }
}

/// An entry's thumbnail as textures: its frames and how long each shows.
enum Thumb {
    Frames(Vec<(egui::TextureHandle, f32)>),
    Unreadable(String),
}

impl Thumb {
    /// The frame to show at `time` seconds (the animation loops).
    fn at(&self, time: f64) -> Option<&egui::TextureHandle> {
        let Thumb::Frames(frames) = self else {
            return None;
        };
        let total: f32 = frames.iter().map(|(_, d)| d).sum();
        let mut t = if total > 0.0 {
            (time % f64::from(total)) as f32
        } else {
            0.0
        };
        for (texture, delay) in frames {
            if t < *delay {
                return Some(texture);
            }
            t -= delay;
        }
        frames.last().map(|(t, _)| t)
    }
}

/// A thumbnail's frames as images, each with its delay in seconds: a GIF's
/// frames composed as a viewer shows them, a PNG's (or APNG's) first.
fn decode(thumbnail: &Thumbnail) -> Result<Vec<(egui::ColorImage, f32)>, String> {
    if thumbnail.format == "gif" {
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options
            .read_info(thumbnail.bytes.as_slice())
            .map_err(|e| format!("an unreadable GIF: {e}"))?;
        let (w, h) = (usize::from(decoder.width()), usize::from(decoder.height()));
        let mut canvas = vec![0u8; w * h * 4];
        let mut frames = Vec::new();
        while let Some(frame) = decoder
            .read_next_frame()
            .map_err(|e| format!("an unreadable GIF frame: {e}"))?
        {
            let (left, top) = (usize::from(frame.left), usize::from(frame.top));
            let fw = usize::from(frame.width);
            for (k, px) in frame.buffer.chunks_exact(4).enumerate() {
                let (x, y) = (left + k % fw, top + k / fw);
                if px[3] > 0 && x < w && y < h {
                    let at = (y * w + x) * 4;
                    canvas[at..at + 4].copy_from_slice(px);
                }
            }
            let delay = (f32::from(frame.delay) / 100.0).max(0.02);
            frames.push((
                egui::ColorImage::from_rgba_unmultiplied([w, h], &canvas),
                delay,
            ));
            if frame.dispose == gif::DisposalMethod::Background {
                for y in top..(top + usize::from(frame.height)).min(h) {
                    for x in left..(left + fw).min(w) {
                        let at = (y * w + x) * 4;
                        canvas[at..at + 4].fill(0);
                    }
                }
            }
            if frames.len() >= 200 {
                break;
            }
        }
        if frames.is_empty() {
            return Err("a GIF without frames".into());
        }
        return Ok(frames);
    }
    let image = image::load_from_memory_with_format(&thumbnail.bytes, image::ImageFormat::Png)
        .map_err(|e| format!("an unreadable PNG: {e}"))?
        .to_rgba8();
    let size = [image.width() as usize, image.height() as usize];
    Ok(vec![(
        egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw()),
        1.0,
    )])
}

impl LibraryView {
    /// Draws a lineage's links and members (see [`CetApp::lineage_window`]).
    fn draw_lineage(
        &mut self,
        ui: &mut egui::Ui,
        catalog: &crate::plugin::Catalog,
        line: &[(i32, Entry)],
        layout: &LineageLayout,
    ) -> Option<Action> {
        let (id, links, places) = (&layout.id, &layout.links, &layout.places);
        let row = LINEAGE_SIDE.y + LINEAGE_CAPTION + LINEAGE_ROW_GAP;
        let (area, _) = ui.allocate_exact_size(lineage_size(places), Sense::hover());
        let rect_of = |p: &TreePlace| {
            Rect::from_min_size(
                area.min + Vec2::new(p.x * LINEAGE_SIDE.x, p.row as f32 * row),
                LINEAGE_SIDE,
            )
        };
        let stroke = Stroke::new(1.5, ui.visuals().weak_text_color());
        for &(p, c) in links.iter() {
            if let (Some(p), Some(c)) = (places.get(p), places.get(c)) {
                let from = rect_of(p).center_bottom() + Vec2::new(0.0, LINEAGE_CAPTION - 2.0);
                ui.painter()
                    .line_segment([from, rect_of(c).center_top()], stroke);
            }
        }
        let mut action = None;
        let mut budget = DECODES_PER_FRAME;
        for (k, (_, e)) in line.iter().enumerate() {
            let Some(place) = places.get(k) else {
                continue;
            };
            let rect = rect_of(place);
            let thumb = self.thumb(ui.ctx(), e, &mut budget);
            let response = paint_thumb(ui, rect, thumb, || {
                format!("lineage {} by {}", e.title, e.author)
            })
            .on_hover_ui(|ui| {
                ui.label(about(e));
            });
            let border = if e.id == *id {
                Stroke::new(2.0, Color32::from_rgb(230, 90, 50))
            } else {
                Stroke::new(1.0, Color32::from_gray(90))
            };
            ui.painter()
                .rect_stroke(rect, 4.0, border, egui::StrokeKind::Inside);
            ui.painter().text(
                rect.center_bottom() + Vec2::new(0.0, 3.0),
                egui::Align2::CENTER_TOP,
                format!(
                    "{}\nby {}{}",
                    e.title,
                    e.author,
                    if e.retracted { " (retracted)" } else { "" }
                ),
                egui::FontId::proportional(10.0),
                ui.visuals().text_color(),
            );
            let available = catalog.get(&e.species).is_some();
            response.context_menu(|ui| {
                if ui
                    .add_enabled(available, egui::Button::new("Branch into the population"))
                    .clicked()
                {
                    action = Some(Action::Branch(e.id.clone()));
                    ui.close();
                }
                if ui.button("Its lineage").clicked() {
                    action = Some(Action::Lineage(e.id.clone()));
                    ui.close();
                }
            });
        }
        action
    }

    /// One entry's card: thumbnail, words, and what can be done with it.
    fn card(
        &mut self,
        ui: &mut egui::Ui,
        e: &Entry,
        available: bool,
        me: &str,
        budget: &mut usize,
    ) -> Option<Action> {
        let mut action = None;
        let (rect, _) = ui.allocate_exact_size(THUMB, Sense::hover());
        let thumb = self.thumb(ui.ctx(), e, budget);
        paint_thumb(ui, rect, thumb, || format!("thumbnail of {}", e.title)).on_hover_ui(|ui| {
            ui.label(about(e));
        });
        ui.add(egui::Label::new(RichText::new(&e.title).strong()).truncate());
        ui.weak(format!("{} · by {}", e.species, e.author));
        ui.weak(format!("{} · {}", crate::sharing::stars(e), e.short_id()));
        if !e.tags.is_empty() {
            ui.weak(RichText::new(e.tags.join(", ")).small());
        }
        if !available {
            ui.colored_label(
                Color32::from_rgb(230, 170, 90),
                RichText::new("unavailable: no such species loaded here").small(),
            );
        }
        ui.horizontal(|ui| {
            ui.spacing_mut().item_spacing.x = 4.0;
            if ui
                .add_enabled(available, egui::Button::new("Branch").small())
                .on_hover_text("Bring it into the population (checked to replay here first)")
                .clicked()
            {
                action = Some(Action::Branch(e.id.clone()));
            }
            if ui
                .small_button("Lineage")
                .on_hover_text("What it was branched from and what was branched from it")
                .clicked()
            {
                action = Some(Action::Lineage(e.id.clone()));
            }
            if e.author == me
                && ui
                    .small_button("Retract")
                    .on_hover_text("Hide it from the listing (lineages through it still show it)")
                    .clicked()
            {
                action = Some(Action::Retract(e.id.clone()));
            }
        });
        let mine = e.ratings.iter().find(|(m, _)| m == me).map(|(_, s)| *s);
        ui.horizontal(|ui| {
            ui.spacing_mut().item_spacing.x = 4.0;
            ui.weak(RichText::new("rate").small());
            for stars in 1..=5u8 {
                let text = RichText::new(stars.to_string()).small();
                let text = if mine.is_some_and(|m| stars <= m) {
                    text.color(BEST_COLOR)
                } else {
                    text
                };
                let button = ui.add(egui::Button::new(text).small());
                // Named for what it does, not its digit (screen readers, tests).
                let name = || format!("rate \"{}\" {stars} of 5", e.title);
                button.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, name()));
                if button
                    .on_hover_ui(|ui| {
                        ui.label(name());
                    })
                    .clicked()
                {
                    action = Some(Action::Rate(e.id.clone(), stars));
                }
            }
        });
        action
    }

    /// Entry `e`'s thumbnail, decoding it if `budget` allows this frame.
    fn thumb(&mut self, ctx: &egui::Context, e: &Entry, budget: &mut usize) -> Option<&Thumb> {
        if !self.thumbnails.contains_key(&e.id) {
            if *budget == 0 {
                return None;
            }
            *budget -= 1;
            let thumb = match decode(&e.thumbnail) {
                Ok(frames) => Thumb::Frames(
                    frames
                        .into_iter()
                        .enumerate()
                        .map(|(k, (image, delay))| {
                            let name = format!("library {} frame {k}", e.short_id());
                            (
                                ctx.load_texture(name, image, egui::TextureOptions::LINEAR),
                                delay,
                            )
                        })
                        .collect(),
                ),
                Err(why) => Thumb::Unreadable(why),
            };
            self.thumbnails.insert(e.id.clone(), thumb);
        }
        self.thumbnails.get(&e.id)
    }
}

/// Paints `thumb` (or a placeholder) into `rect`, with an accessible name.
fn paint_thumb(
    ui: &mut egui::Ui,
    rect: Rect,
    thumb: Option<&Thumb>,
    name: impl Fn() -> String,
) -> egui::Response {
    let response = ui.allocate_rect(rect, Sense::click());
    // Named, and its tooltips made, only when asked for: this runs every
    // frame for every card.
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, name()));
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, Color32::from_gray(30));
    let time = ui.input(|i| i.time);
    match thumb {
        Some(t @ Thumb::Frames(_)) => {
            if let Some(texture) = t.at(time) {
                let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                painter.image(texture.id(), rect, uv, Color32::WHITE);
            }
        }
        Some(Thumb::Unreadable(why)) => {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                format!("no thumbnail:\n{why}"),
                egui::FontId::proportional(10.0),
                Color32::from_gray(150),
            );
        }
        None => {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "...",
                egui::FontId::proportional(12.0),
                Color32::from_gray(150),
            );
        }
    }
    response
}

/// What the user asked of the library this frame.
enum Action {
    Branch(String),
    Lineage(String),
    Rate(String, u8),
    Retract(String),
}

impl CetApp {
    /// Opens (or closes) the Library window; the first time, it opens the
    /// library at its default place if none was opened at the start.
    pub fn toggle_library(&mut self) {
        self.library.open = !self.library.open;
        if self.library.open {
            self.open_default_library();
        }
    }

    /// Opens the library at its default place (`CET_LIBRARY`, else the
    /// user's SQLite file) unless one is open.
    fn open_default_library(&mut self) {
        if self.session.library_connection().is_none() {
            let member = crate::sharing::member(self.library.member.as_deref());
            self.session.connect_library(Location::chosen(None), member);
        }
    }

    /// Opens the Publish form for window `index`'s individual.
    pub fn open_publish(&mut self, index: usize) {
        let Some(id) = self
            .session
            .population()
            .and_then(|p| p.individuals.get(index))
            .map(|i| i.id)
        else {
            return;
        };
        self.open_default_library();
        self.library.publishing = Some((index, id, PublishForm::default()));
    }

    /// The Library window, the lineage window and the Publish form, each
    /// when open; and an entry branched, handed over to be placed.
    pub(super) fn library_windows(&mut self, ctx: &egui::Context) {
        if let Some(incoming) = self.session.branched() {
            self.placing = Some(incoming);
            // Out of the way of the windows, one of which the user picks.
            self.library.open = false;
            self.session.close_lineage();
        }
        self.publish_window(ctx);
        let mut action = None;
        if self.library.open {
            let mut open = true;
            egui::Window::new("Library")
                .open(&mut open)
                .default_size(Vec2::new(760.0, 560.0))
                .resizable(true)
                .show(ctx, |ui| action = self.library_contents(ui));
            self.library.open = open;
        }
        if let Some(a) = self.lineage_window(ctx) {
            action = Some(a);
        }
        match action {
            Some(Action::Branch(id)) => {
                if let Err(e) = self.session.branch(&id) {
                    self.session.notify(true, e);
                }
            }
            Some(Action::Lineage(id)) => self.session.show_lineage(&id),
            Some(Action::Rate(id, stars)) => self.session.rate_entry(&id, stars),
            Some(Action::Retract(id)) => self.session.retract_entry(&id),
            None => {}
        }
    }

    fn library_contents(&mut self, ui: &mut egui::Ui) -> Option<Action> {
        let state = self.session.library_connection().cloned();
        let me = self.session.library_member().unwrap_or("").to_owned();
        ui.horizontal_wrapped(|ui| {
            match &state {
                Some(Connection::Open(describe)) => {
                    ui.label(format!("{describe} · you are {me}"));
                }
                Some(Connection::Opening) | None => {
                    ui.spinner();
                    ui.label("opening the library...");
                }
                Some(Connection::Failed(why)) => {
                    ui.colored_label(Color32::from_rgb(255, 120, 110), why);
                    if ui.small_button("Retry").clicked() {
                        self.session.reconnect_library();
                    }
                }
            }
            if self.session.library_busy() {
                ui.spinner();
            }
            if ui
                .small_button("Refresh")
                .on_hover_text(format!(
                    "List the entries again (new ones also arrive by themselves every {} s)",
                    crate::session::POLL_SECONDS
                ))
                .clicked()
            {
                self.session.refresh_library();
            }
        });
        // Borrowed, not copied: the entries carry their thumbnails' bytes.
        let entries = self.session.library_entries();
        let mut species_ids: Vec<String> = entries.iter().map(|e| e.species.clone()).collect();
        species_ids.sort();
        species_ids.dedup();
        ui.horizontal(|ui| {
            ui.label("Species");
            egui::ComboBox::from_id_salt("library species")
                .selected_text(self.library.species.clone().unwrap_or_else(|| "all".into()))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.library.species, None, "all");
                    for id in &species_ids {
                        ui.selectable_value(&mut self.library.species, Some(id.clone()), id);
                    }
                });
            let label = ui.label("Tag");
            ui.add(egui::TextEdit::singleline(&mut self.library.tag).desired_width(90.0))
                .labelled_by(label.id);
            let label = ui.label("Author");
            ui.add(egui::TextEdit::singleline(&mut self.library.author).desired_width(90.0))
                .labelled_by(label.id);
        });
        let (tag, author) = (
            self.library.tag.trim().to_owned(),
            self.library.author.trim().to_owned(),
        );
        let shown: Vec<&Entry> = entries
            .iter()
            .filter(|e| {
                self.library
                    .species
                    .as_ref()
                    .is_none_or(|s| *s == e.species)
            })
            .filter(|e| tag.is_empty() || e.tags.iter().any(|t| t == &tag))
            .filter(|e| author.is_empty() || e.author == author)
            .collect();
        ui.weak(format!(
            "{} of {} entries · Branch brings one into the population",
            shown.len(),
            entries.len()
        ));
        if entries.is_empty() && matches!(state, Some(Connection::Open(_))) {
            ui.weak("Nothing published yet: a window's publish button or a genome's Publish… puts a character here.");
        }
        let mut action = None;
        let mut budget = DECODES_PER_FRAME;
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                for e in shown {
                    let available = self.session.catalog().get(&e.species).is_some();
                    let layout = egui::Layout::top_down(egui::Align::Min);
                    ui.allocate_ui_with_layout(Vec2::new(CARD_WIDTH, 280.0), layout, |ui| {
                        egui::Frame::group(ui.style()).show(ui, |ui| {
                            ui.set_width(CARD_WIDTH - 14.0);
                            if let Some(a) = self.library.card(ui, e, available, &me, &mut budget) {
                                action = Some(a);
                            }
                        });
                    });
                }
            });
        });
        action
    }

    /// The lineage window of the entry asked for: its ancestors above,
    /// itself outlined, what was branched from it below, each with its
    /// author; right-click one to branch from it.
    fn lineage_window(&mut self, ctx: &egui::Context) -> Option<Action> {
        let Some((id, line)) = self.session.library_lineage() else {
            self.library.lineage = None;
            return None;
        };
        // Laid out once per lineage, not every frame.
        let layout = match self.library.lineage.take() {
            Some(l) if l.id == *id && l.members == line.len() => l,
            _ => LineageLayout::new(id, line),
        };
        let mut open = true;
        let mut action = None;
        egui::Window::new(format!("Lineage of \"{}\"", layout.title))
            .id(egui::Id::unique("library lineage"))
            .open(&mut open)
            .resizable(true)
            .default_pos(egui::pos2(260.0, 120.0))
            .min_width(380.0)
            .default_size(
                (lineage_size(&layout.places) + Vec2::new(24.0, 70.0))
                    .clamp(Vec2::new(380.0, 320.0), ctx.content_rect().size() * 0.85),
            )
            .show(ctx, |ui| {
                ui.weak(format!(
                    "{} entries by {} · branched-from above, branched-to below · right-click one to branch from it",
                    line.len(),
                    layout.authors
                ));
                egui::ScrollArea::both().show(ui, |ui| {
                    action =
                        self.library
                            .draw_lineage(ui, self.session.catalog(), line, &layout);
                });
            });
        self.library.lineage = Some(layout);
        if !open {
            self.session.close_lineage();
        }
        action
    }

    /// The Publish form for the individual it was opened for.
    fn publish_window(&mut self, ctx: &egui::Context) {
        let Some((index, id, mut form)) = self.library.publishing.take() else {
            return;
        };
        // Another generation took the window: the form is for that one.
        let here = self
            .session
            .population()
            .and_then(|p| p.individuals.get(index))
            .is_some_and(|i| i.id == id);
        if !here {
            return;
        }
        let parent = self.session.library_parent(index);
        let state = self.session.library_connection().cloned();
        let mut open = true;
        let mut cancel = false;
        let mut send = false;
        egui::Window::new(format!("Publish #{id}"))
            .id(egui::Id::unique("library publish"))
            .open(&mut open)
            .resizable(false)
            .show(ctx, |ui| {
                egui::Grid::new("publish form")
                    .num_columns(2)
                    .show(ui, |ui| {
                        let label = ui.label("Title");
                        ui.add(
                            egui::TextEdit::singleline(&mut form.title)
                                .hint_text("a name the team will know it by"),
                        )
                        .labelled_by(label.id);
                        ui.end_row();
                        let label = ui.label("Tags");
                        ui.add(
                            egui::TextEdit::singleline(&mut form.tags).hint_text("comma-separated"),
                        )
                        .labelled_by(label.id);
                        ui.end_row();
                        let label = ui.label("Notes");
                        ui.add(egui::TextEdit::multiline(&mut form.notes).desired_rows(3))
                            .labelled_by(label.id);
                        ui.end_row();
                    });
                ui.weak(match &parent {
                    Some(p) => format!("branched from library entry {}", &p[..8.min(p.len())]),
                    None => "a new line in the library (not branched from an entry)".into(),
                });
                match &state {
                    Some(Connection::Open(describe)) => {
                        ui.weak(format!(
                            "as {} to {describe}, with its clock, weights{} and a thumbnail",
                            self.session.library_member().unwrap_or(""),
                            if self
                                .session
                                .state()
                                .is_some_and(|s| s.settings.gesture.is_some())
                            {
                                ", gesture"
                            } else {
                                ""
                            }
                        ));
                    }
                    Some(Connection::Failed(why)) => {
                        ui.colored_label(Color32::from_rgb(255, 120, 110), why);
                    }
                    _ => {
                        ui.weak("opening the library...");
                    }
                }
                let ready =
                    !form.title.trim().is_empty() && matches!(state, Some(Connection::Open(_)));
                ui.horizontal(|ui| {
                    send = ui
                        .add_enabled(ready, egui::Button::new("Publish"))
                        .clicked();
                    cancel = ui.button("Cancel").clicked();
                });
            });
        if send {
            match self.session.publish(index, &form) {
                Ok(()) => return,
                Err(e) => self.session.notify(true, e),
            }
        }
        if open && !cancel {
            self.library.publishing = Some((index, id, form));
        }
    }
}

/// The drawn lineage's size, in points.
fn lineage_size(places: &[TreePlace]) -> Vec2 {
    let width = places.iter().map(|p| p.x).fold(0.0, f32::max) + 1.0;
    let rows = places.iter().map(|p| p.row).max().unwrap_or(0) + 1;
    Vec2::new(
        width * LINEAGE_SIDE.x,
        rows as f32 * (LINEAGE_SIDE.y + LINEAGE_CAPTION + LINEAGE_ROW_GAP) - LINEAGE_ROW_GAP,
    )
}

/// An entry's tooltip: everything the card has no room for.
fn about(e: &Entry) -> String {
    let r = &e.record.replay;
    format!(
        "{} \"{}\" by {}\n{} {} · plugin {}\nscored over {} s{}: {}\n{}{}",
        e.short_id(),
        e.title,
        e.author,
        e.species,
        e.species_version,
        &e.plugin_hash[..12.min(e.plugin_hash.len())],
        r.duration,
        if r.gesture.is_some() {
            " with a gesture"
        } else {
            ""
        },
        r.terms
            .iter()
            .map(|(id, v)| format!("{id} {v:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
        e.parent.as_ref().map_or(String::new(), |p| format!(
            "branched from {}\n",
            &p[..8.min(p.len())]
        )),
        e.notes
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gifs_frames_are_composed_as_a_viewer_shows_them_and_a_png_is_one_frame() {
        // A 4x2 GIF: a red frame, then a 1x1 blue patch at (2, 1) shown
        // over it for 0.3 s.
        let mut bytes = Vec::new();
        {
            let mut encoder = gif::Encoder::new(&mut bytes, 4, 2, &[]).unwrap();
            let mut red = [255u8, 0, 0, 255].repeat(8);
            let mut first = gif::Frame::from_rgba(4, 2, &mut red);
            first.delay = 10;
            encoder.write_frame(&first).unwrap();
            let mut blue = [0u8, 0, 255, 255];
            let mut patch = gif::Frame::from_rgba(1, 1, &mut blue);
            (patch.left, patch.top, patch.delay) = (2, 1, 30);
            encoder.write_frame(&patch).unwrap();
        }
        let gif = Thumbnail {
            format: "gif".into(),
            bytes,
        };
        let frames = decode(&gif).unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!((frames[0].1, frames[1].1), (0.1, 0.3));
        let (first, second) = (&frames[0].0, &frames[1].0);
        assert_eq!(second.size, [4, 2]);
        assert_eq!(first.pixels[6], Color32::from_rgb(255, 0, 0));
        assert_eq!(
            second.pixels[6],
            Color32::from_rgb(0, 0, 255),
            "the patch at (2, 1)"
        );
        assert_eq!(
            second.pixels[0],
            Color32::from_rgb(255, 0, 0),
            "the rest kept"
        );

        let mut png = Vec::new();
        image::RgbaImage::from_pixel(3, 2, image::Rgba([0, 255, 0, 255]))
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        let frames = decode(&Thumbnail {
            format: "png".into(),
            bytes: png,
        })
        .unwrap();
        assert_eq!(frames.len(), 1);
        assert_eq!(frames[0].0.size, [3, 2]);
        assert_eq!(frames[0].0.pixels[5], Color32::from_rgb(0, 255, 0));

        let broken = Thumbnail {
            format: "gif".into(),
            bytes: b"GIF89a".to_vec(),
        };
        assert!(decode(&broken).is_err());
    }
}
