//! A draw list as marks on screen: every primitive projected to pixels with
//! the sizes the window gives it (thin lines stay visible, text stays
//! legible). The window paints marks with egui, an export rasterises or
//! writes them as SVG, so both show the same picture.

use glam::Vec2;
use phenotype_api::{DrawList, Rgba, Shape, ViewKind};

use super::Projection;

/// The thinnest stroke drawn, in pixels.
pub const MIN_STROKE: f32 = 0.75;
/// The smallest disc or circle radius drawn, in pixels.
pub const MIN_RADIUS: f32 = 0.5;
/// Text size range on plane and space views, in pixels.
pub const TEXT_SIZE: (f32, f32) = (6.0, 64.0);
/// Text size range of paragraphs on text views, in pixels.
pub const PARAGRAPH_SIZE: (f32, f32) = (11.0, 22.0);
/// Margin of a text view's paragraphs, in pixels.
pub const PARAGRAPH_MARGIN: f32 = 8.0;
/// Room left above a text view's first paragraph (for the window's id and
/// buttons), in pixels.
pub const PARAGRAPH_TOP: f32 = 14.0;
/// Space between paragraphs, as a share of their text size.
pub const PARAGRAPH_GAP: f32 = 0.4;

/// One thing to paint, in pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark<'a> {
    /// An open polyline of at least two points.
    Stroke {
        /// The points.
        points: &'a [Vec2],
        /// Width in pixels.
        width: f32,
        /// Colour.
        color: Rgba,
    },
    /// A filled polygon of at least three points.
    Fill {
        /// The corners.
        points: &'a [Vec2],
        /// Colour.
        color: Rgba,
    },
    /// A filled axis-aligned rectangle.
    Rect {
        /// One corner.
        a: Vec2,
        /// The opposite corner.
        b: Vec2,
        /// Colour.
        color: Rgba,
    },
    /// A circle outline.
    Circle {
        /// Centre.
        center: Vec2,
        /// Radius in pixels.
        radius: f32,
        /// Stroke width in pixels.
        width: f32,
        /// Colour.
        color: Rgba,
    },
    /// A filled disc.
    Disc {
        /// Centre.
        center: Vec2,
        /// Radius in pixels.
        radius: f32,
        /// Colour.
        color: Rgba,
    },
    /// A line of text with its top-left corner at `anchor`.
    Text {
        /// Top-left corner.
        anchor: Vec2,
        /// Height in pixels.
        size: f32,
        /// Colour.
        color: Rgba,
        /// The text.
        text: &'a str,
    },
    /// A paragraph of a text view, to be wrapped to the viewport's width
    /// below the previous one (see the `PARAGRAPH_*` constants).
    Paragraph {
        /// Text size in pixels.
        size: f32,
        /// Colour.
        color: Rgba,
        /// The text.
        text: &'a str,
    },
}

/// Calls `paint` with every mark of `list` through `projection`, in order.
/// `scratch` holds projected points between calls (so painting allocates
/// nothing once it has grown); shapes of a newer ABI are skipped, as are
/// points behind a 3D camera.
pub fn for_each_mark(
    projection: &Projection,
    list: &DrawList,
    scratch: &mut Vec<Vec2>,
    mut paint: impl FnMut(Mark<'_>),
) {
    if projection.kind() == ViewKind::TEXT {
        for c in list.commands() {
            if c.shape != Shape::TEXT {
                continue;
            }
            if let Some(text) = list.text_of(c) {
                let size = (c.size * projection.scale()).clamp(PARAGRAPH_SIZE.0, PARAGRAPH_SIZE.1);
                paint(Mark::Paragraph {
                    size,
                    color: c.color,
                    text,
                });
            }
        }
        return;
    }
    for c in list.commands() {
        let Some(points) = list.points_of(c) else {
            continue;
        };
        let color = c.color;
        match c.shape {
            Shape::LINE | Shape::POLYLINE => {
                // A run of visible points is one stroke; a point behind the
                // camera breaks the line there.
                scratch.clear();
                let mut width = MIN_STROKE;
                for p in points {
                    match projection.point(c.space, *p) {
                        Some((q, per_unit)) => {
                            if scratch.is_empty() {
                                width = (c.width * per_unit).max(MIN_STROKE);
                            }
                            scratch.push(q);
                        }
                        None => {
                            if scratch.len() >= 2 {
                                paint(Mark::Stroke {
                                    points: scratch,
                                    width,
                                    color,
                                });
                            }
                            scratch.clear();
                        }
                    }
                }
                if scratch.len() >= 2 {
                    paint(Mark::Stroke {
                        points: scratch,
                        width,
                        color,
                    });
                }
            }
            Shape::POLYGON => {
                scratch.clear();
                scratch.extend(
                    points
                        .iter()
                        .filter_map(|p| projection.point(c.space, *p).map(|(q, _)| q)),
                );
                if scratch.len() >= 3 {
                    paint(Mark::Fill {
                        points: scratch,
                        color,
                    });
                }
            }
            Shape::RECT => {
                if let [a, b] = points {
                    if let (Some((a, _)), Some((b, _))) =
                        (projection.point(c.space, *a), projection.point(c.space, *b))
                    {
                        paint(Mark::Rect { a, b, color });
                    }
                }
            }
            Shape::CIRCLE | Shape::DISC => {
                if let Some((center, per_unit)) =
                    points.first().and_then(|p| projection.point(c.space, *p))
                {
                    let radius = (c.size * per_unit).max(MIN_RADIUS);
                    paint(if c.shape == Shape::DISC {
                        Mark::Disc {
                            center,
                            radius,
                            color,
                        }
                    } else {
                        Mark::Circle {
                            center,
                            radius,
                            width: (c.width * per_unit).max(MIN_STROKE),
                            color,
                        }
                    });
                }
            }
            Shape::TEXT => {
                if let (Some((anchor, per_unit)), Some(text)) = (
                    points.first().and_then(|p| projection.point(c.space, *p)),
                    list.text_of(c),
                ) {
                    paint(Mark::Text {
                        anchor,
                        size: (c.size * per_unit).clamp(TEXT_SIZE.0, TEXT_SIZE.1),
                        color,
                        text,
                    });
                }
            }
            _ => {} // a shape from a newer ABI: skipped
        }
    }
}
