//! Drawing: a flat list of plain primitives that the host renders.
//!
//! The host owns one [`DrawList`] per window and clears it before each call to
//! `Phenotype::draw`, so a phenotype only appends. Nothing here allocates per
//! primitive once the list has grown to its working size: commands and points live
//! in two flat vectors, text in one string.
//!
//! Coordinates: plane primitives use the species' [`crate::View`] bounds (y up);
//! space primitives use world coordinates (y up, metres if you like), which the host
//! projects through its camera. Sizes (`width`, radius, text size) are in the same
//! units as the coordinates, so a picture scales with its window.

use abi_stable::{
    std_types::{RString, RVec},
    StableAbi,
};

/// A colour, 8 bits per channel, not premultiplied.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rgba {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
    /// Alpha: 0 transparent, 255 opaque.
    pub a: u8,
}

impl Rgba {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b, a: 255 }
    }

    /// A colour with alpha (0 transparent, 255 opaque): for fading trails
    /// and overlaps.
    pub const fn new(r: u8, g: u8, b: u8, a: u8) -> Self {
        Self { r, g, b, a }
    }

    /// An opaque colour from channels in `[0, 1]` (clamped), handy for genes.
    pub fn from_unit(r: f32, g: f32, b: f32) -> Self {
        let byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        Self::rgb(byte(r), byte(g), byte(b))
    }

    /// An opaque colour from hue, saturation and value, each in `[0, 1]`
    /// (hue wraps around: 0 and 1 are both red), handy for colour genes.
    pub fn from_hsv(hue: f32, saturation: f32, value: f32) -> Self {
        let h = hue.rem_euclid(1.0) * 6.0;
        let (s, v) = (saturation.clamp(0.0, 1.0), value.clamp(0.0, 1.0));
        let c = v * s;
        let x = c * (1.0 - (h % 2.0 - 1.0).abs());
        let (r, g, b) = match h as u32 {
            0 => (c, x, 0.0),
            1 => (x, c, 0.0),
            2 => (0.0, c, x),
            3 => (0.0, x, c),
            4 => (x, 0.0, c),
            _ => (c, 0.0, x),
        };
        let m = v - c;
        Self::from_unit(r + m, g + m, b + m)
    }

    /// Opaque black.
    pub const BLACK: Self = Self::rgb(0, 0, 0);
    /// Opaque white.
    pub const WHITE: Self = Self::rgb(255, 255, 255);
}

/// A point; plane primitives leave `z` at 0.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Point3 {
    /// x
    pub x: f32,
    /// y (up)
    pub y: f32,
    /// z
    pub z: f32,
}

impl Point3 {
    /// A point from its coordinates.
    pub const fn new(x: f32, y: f32, z: f32) -> Self {
        Self { x, y, z }
    }

    /// All three coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl From<[f32; 3]> for Point3 {
    fn from([x, y, z]: [f32; 3]) -> Self {
        Self { x, y, z }
    }
}

impl From<(f32, f32, f32)> for Point3 {
    fn from((x, y, z): (f32, f32, f32)) -> Self {
        Self { x, y, z }
    }
}

impl From<Point3> for [f32; 3] {
    fn from(p: Point3) -> Self {
        [p.x, p.y, p.z]
    }
}

/// A plane point: anything convertible into `[f32; 2]`-like pairs.
///
/// Implemented for `[f32; 2]` and `(f32, f32)`, so `out.line([0.0, 0.0], [1.0, 1.0], ..)`
/// and glam's `Vec2::to_array()` both work.
pub trait Plane {
    /// The point's `(x, y)`.
    fn xy(self) -> (f32, f32);
}

impl Plane for [f32; 2] {
    fn xy(self) -> (f32, f32) {
        (self[0], self[1])
    }
}

impl Plane for (f32, f32) {
    fn xy(self) -> (f32, f32) {
        self
    }
}

/// What a [`DrawCommand`] draws. A newtype so later versions can add shapes; the
/// host skips (and counts) shapes it does not know.
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Shape(pub u8);

impl Shape {
    /// A segment between two points, `width` thick.
    pub const LINE: Self = Self(0);
    /// An open polyline through `count` points, `width` thick.
    pub const POLYLINE: Self = Self(1);
    /// A filled convex polygon through `count` points (concave ones may render
    /// imperfectly).
    pub const POLYGON: Self = Self(2);
    /// A filled axis-aligned rectangle: two points, opposite corners.
    pub const RECT: Self = Self(3);
    /// A circle outline: one point, radius `size`, `width` thick.
    pub const CIRCLE: Self = Self(4);
    /// A filled disc: one point, radius `size`.
    pub const DISC: Self = Self(5);
    /// Text: one anchor point (the text's top-left corner), height `size`.
    pub const TEXT: Self = Self(6);
}

/// Whether a command's points are plane or world coordinates.
#[repr(transparent)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Space(pub u8);

impl Space {
    /// Plane coordinates inside the view's bounds.
    pub const PLANE: Self = Self(0);
    /// World coordinates, projected by the host's camera.
    pub const WORLD: Self = Self(1);
}

/// One primitive: a shape, its style and a range of points (and of text).
///
/// Field names and order are part of the ABI; new fields may only be appended in
/// a new draw-list type, never here.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DrawCommand {
    /// What to draw.
    pub shape: Shape,
    /// Plane or world coordinates.
    pub space: Space,
    /// Colour of the stroke, fill or text.
    pub color: Rgba,
    /// Stroke width for lines, polylines and circles.
    pub width: f32,
    /// Radius for circles and discs, height for text.
    pub size: f32,
    /// Index of the first point in [`DrawList::points`].
    pub first: u32,
    /// Number of points.
    pub count: u32,
    /// Byte offset of the text in [`DrawList::text`] (text only).
    pub text_start: u32,
    /// Byte length of the text (text only).
    pub text_len: u32,
}

/// The flat list a phenotype draws into. Owned by the host, cleared before each
/// `draw`, appended to by the phenotype.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DrawList {
    commands: RVec<DrawCommand>,
    #[cfg_attr(feature = "serde", serde(with = "points_serde"))]
    points: RVec<Point3>,
    text: RString,
}

/// A draw list's points in a binary format (a host sending drawings between
/// processes) as one block of little-endian `x y z` triples: a frame can
/// hold hundreds of thousands of points, and one copy costs far less than
/// a value per float. Text formats keep the list of points.
#[cfg(feature = "serde")]
mod points_serde {
    use abi_stable::std_types::RVec;
    use serde::{de, Deserialize, Deserializer, Serialize, Serializer};

    use super::Point3;

    pub fn serialize<S: Serializer>(points: &RVec<Point3>, s: S) -> Result<S::Ok, S::Error> {
        if s.is_human_readable() {
            return points.as_slice().serialize(s);
        }
        let mut bytes = Vec::with_capacity(points.len() * 12);
        for p in points.iter() {
            bytes.extend_from_slice(&p.x.to_le_bytes());
            bytes.extend_from_slice(&p.y.to_le_bytes());
            bytes.extend_from_slice(&p.z.to_le_bytes());
        }
        s.serialize_bytes(&bytes)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<RVec<Point3>, D::Error> {
        if d.is_human_readable() {
            return Vec::<Point3>::deserialize(d).map(RVec::from);
        }
        d.deserialize_bytes(Triples)
    }

    struct Triples;

    impl de::Visitor<'_> for Triples {
        type Value = RVec<Point3>;

        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("points as little-endian f32 triples")
        }

        fn visit_bytes<E: de::Error>(self, bytes: &[u8]) -> Result<Self::Value, E> {
            if !bytes.len().is_multiple_of(12) {
                return Err(E::invalid_length(bytes.len(), &self));
            }
            let f = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
            Ok(bytes
                .chunks_exact(12)
                .map(|c| Point3 {
                    x: f(&c[0..4]),
                    y: f(&c[4..8]),
                    z: f(&c[8..12]),
                })
                .collect())
        }
    }
}

impl DrawList {
    /// An empty list. The host hands `draw` a cleared one; make your own
    /// only in tests.
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes everything, keeping the capacity (the host calls this each frame).
    pub fn clear(&mut self) {
        self.commands.clear();
        self.points.clear();
        self.text.clear();
    }

    /// The commands, in drawing order (later ones on top).
    pub fn commands(&self) -> &[DrawCommand] {
        &self.commands
    }

    /// Every command's points, back to back.
    pub fn points(&self) -> &[Point3] {
        &self.points
    }

    /// Every text command's characters, back to back.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The points of one command, or `None` if its range is out of bounds (which
    /// only a list built by hand, not through these methods, can have).
    pub fn points_of(&self, command: &DrawCommand) -> Option<&[Point3]> {
        let start = command.first as usize;
        let end = start.checked_add(command.count as usize)?;
        self.points.get(start..end)
    }

    /// The text of one command, or `None` if its range is out of bounds or splits
    /// a character.
    pub fn text_of(&self, command: &DrawCommand) -> Option<&str> {
        let start = command.text_start as usize;
        let end = start.checked_add(command.text_len as usize)?;
        self.text.get(start..end)
    }

    /// Keeps only the first `commands` commands (and the points and text they
    /// use). The host uses it to cap a runaway frame.
    pub fn truncate(&mut self, commands: usize) {
        if commands >= self.commands.len() {
            return;
        }
        self.commands.truncate(commands);
        let points = self
            .commands
            .iter()
            .map(|c| (c.first as usize).saturating_add(c.count as usize))
            .max()
            .unwrap_or(0);
        let text = self
            .commands
            .iter()
            .map(|c| (c.text_start as usize).saturating_add(c.text_len as usize))
            .max()
            .unwrap_or(0);
        self.points.truncate(points);
        if text < self.text.len() && self.text.is_char_boundary(text) {
            // Rare (a runaway frame): a copy is fine.
            self.text = RString::from(&self.text[..text]);
        }
    }

    /// The picture a fraction `t` (0 to 1) of the way from `self` to
    /// `next`, when both draw the same things: the same commands with the
    /// same shapes, spaces, point ranges and text. Points, widths, sizes
    /// and colours are blended linearly. `None` when they differ (a shape
    /// appeared, the text changed), since nothing lies between them then.
    ///
    /// For hosts: an export at a frame rate the fixed step does not divide
    /// draws its frames between two steps. A phenotype never needs it.
    pub fn blend(&self, next: &DrawList, t: f32) -> Option<DrawList> {
        let same = self.commands.len() == next.commands.len()
            && self.points.len() == next.points.len()
            && self.text == next.text
            && self
                .commands
                .iter()
                .zip(next.commands.iter())
                .all(|(a, b)| {
                    (a.shape, a.space, a.first, a.count, a.text_start, a.text_len)
                        == (b.shape, b.space, b.first, b.count, b.text_start, b.text_len)
                });
        if !same {
            return None;
        }
        let mix = |a: f32, b: f32| a + (b - a) * t;
        let byte = |a: u8, b: u8| mix(f32::from(a), f32::from(b)).round().clamp(0.0, 255.0) as u8;
        let commands = self
            .commands
            .iter()
            .zip(next.commands.iter())
            .map(|(a, b)| DrawCommand {
                color: Rgba::new(
                    byte(a.color.r, b.color.r),
                    byte(a.color.g, b.color.g),
                    byte(a.color.b, b.color.b),
                    byte(a.color.a, b.color.a),
                ),
                width: mix(a.width, b.width),
                size: mix(a.size, b.size),
                ..*a
            })
            .collect();
        let points = self
            .points
            .iter()
            .zip(next.points.iter())
            .map(|(a, b)| Point3::new(mix(a.x, b.x), mix(a.y, b.y), mix(a.z, b.z)))
            .collect();
        Some(DrawList {
            commands,
            points,
            text: self.text.clone(),
        })
    }

    /// True when nothing has been drawn.
    pub fn is_empty(&self) -> bool {
        self.commands.is_empty()
    }

    fn push<I: IntoIterator<Item = Point3>>(
        &mut self,
        shape: Shape,
        space: Space,
        color: Rgba,
        width: f32,
        size: f32,
        points: I,
    ) {
        let first = self.points.len();
        self.points.extend(points);
        let count = self.points.len() - first;
        self.commands.push(DrawCommand {
            shape,
            space,
            color,
            width,
            size,
            first: first as u32,
            count: count as u32,
            text_start: 0,
            text_len: 0,
        });
    }

    fn plane<P: Plane>(p: P) -> Point3 {
        let (x, y) = p.xy();
        Point3::new(x, y, 0.0)
    }

    /// A plane segment.
    pub fn line(&mut self, a: impl Plane, b: impl Plane, color: Rgba, width: f32) {
        let pts = [Self::plane(a), Self::plane(b)];
        self.push(Shape::LINE, Space::PLANE, color, width, 0.0, pts);
    }

    /// An open plane polyline.
    pub fn polyline<P: Plane>(
        &mut self,
        points: impl IntoIterator<Item = P>,
        color: Rgba,
        width: f32,
    ) {
        let pts = points.into_iter().map(Self::plane);
        self.push(Shape::POLYLINE, Space::PLANE, color, width, 0.0, pts);
    }

    /// A filled plane polygon.
    pub fn polygon<P: Plane>(&mut self, points: impl IntoIterator<Item = P>, color: Rgba) {
        let pts = points.into_iter().map(Self::plane);
        self.push(Shape::POLYGON, Space::PLANE, color, 0.0, 0.0, pts);
    }

    /// A filled axis-aligned rectangle between two opposite corners.
    pub fn rect(&mut self, a: impl Plane, b: impl Plane, color: Rgba) {
        let pts = [Self::plane(a), Self::plane(b)];
        self.push(Shape::RECT, Space::PLANE, color, 0.0, 0.0, pts);
    }

    /// A plane circle outline.
    pub fn circle(&mut self, center: impl Plane, radius: f32, color: Rgba, width: f32) {
        let pts = [Self::plane(center)];
        self.push(Shape::CIRCLE, Space::PLANE, color, width, radius, pts);
    }

    /// A filled plane disc.
    pub fn disc(&mut self, center: impl Plane, radius: f32, color: Rgba) {
        let pts = [Self::plane(center)];
        self.push(Shape::DISC, Space::PLANE, color, 0.0, radius, pts);
    }

    /// Text whose top-left corner is at `anchor`, `size` high. For
    /// [`crate::ViewKind::TEXT`] species the host wraps it to the window's width.
    pub fn text_at(&mut self, anchor: impl Plane, size: f32, color: Rgba, text: &str) {
        let text_start = self.text.len() as u32;
        self.text.push_str(text);
        self.push(
            Shape::TEXT,
            Space::PLANE,
            color,
            0.0,
            size,
            [Self::plane(anchor)],
        );
        if let Some(last) = self.commands.last_mut() {
            last.text_start = text_start;
            last.text_len = text.len() as u32;
        }
    }

    /// A world-space segment.
    pub fn line3(&mut self, a: impl Into<Point3>, b: impl Into<Point3>, color: Rgba, width: f32) {
        let pts = [a.into(), b.into()];
        self.push(Shape::LINE, Space::WORLD, color, width, 0.0, pts);
    }

    /// An open world-space polyline.
    pub fn polyline3<P: Into<Point3>>(
        &mut self,
        points: impl IntoIterator<Item = P>,
        color: Rgba,
        width: f32,
    ) {
        let pts = points.into_iter().map(Into::into);
        self.push(Shape::POLYLINE, Space::WORLD, color, width, 0.0, pts);
    }

    /// A filled world-space polygon (a shadow on the ground, a face).
    pub fn polygon3<P: Into<Point3>>(&mut self, points: impl IntoIterator<Item = P>, color: Rgba) {
        let pts = points.into_iter().map(Into::into);
        self.push(Shape::POLYGON, Space::WORLD, color, 0.0, 0.0, pts);
    }

    /// A circle outline facing the camera at a world point, `radius` in world
    /// units.
    pub fn circle3(&mut self, center: impl Into<Point3>, radius: f32, color: Rgba, width: f32) {
        self.push(
            Shape::CIRCLE,
            Space::WORLD,
            color,
            width,
            radius,
            [center.into()],
        );
    }

    /// A filled disc facing the camera at a world point, `radius` in world units.
    pub fn disc3(&mut self, center: impl Into<Point3>, radius: f32, color: Rgba) {
        self.push(
            Shape::DISC,
            Space::WORLD,
            color,
            0.0,
            radius,
            [center.into()],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_point_at_their_own_points_and_text() {
        let mut list = DrawList::new();
        list.line([0.0, 0.0], (1.0, 2.0), Rgba::BLACK, 1.0);
        list.text_at([0.5, 0.5], 0.1, Rgba::WHITE, "héllo");
        list.polyline3(
            [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 0.0, 1.0]],
            Rgba::WHITE,
            2.0,
        );
        let c = list.commands();
        assert_eq!(c.len(), 3);
        assert_eq!(list.points_of(&c[0]).map(<[_]>::len), Some(2));
        assert_eq!(
            list.points_of(&c[0]).unwrap()[1],
            Point3::new(1.0, 2.0, 0.0)
        );
        assert_eq!(list.text_of(&c[1]), Some("héllo"));
        assert_eq!(c[2].space, Space::WORLD);
        assert_eq!(
            list.points_of(&c[2]).unwrap()[2],
            Point3::new(2.0, 0.0, 1.0)
        );
        list.clear();
        assert!(list.is_empty() && list.points().is_empty() && list.text().is_empty());
    }

    #[test]
    fn a_blend_lies_between_two_pictures_of_the_same_things_only() {
        let picture = |x: f32, width: f32, text: &str| {
            let mut list = DrawList::new();
            list.line([x, 0.0], [x + 1.0, 2.0], Rgba::rgb(0, 100, 200), width);
            list.text_at([0.0, x], 0.1, Rgba::BLACK, text);
            list
        };
        let (a, b) = (picture(0.0, 1.0, "hi"), picture(4.0, 3.0, "hi"));
        let mid = a.blend(&b, 0.25).expect("the same things");
        assert_eq!(mid.points()[0], Point3::new(1.0, 0.0, 0.0));
        assert_eq!(mid.points()[1], Point3::new(2.0, 2.0, 0.0));
        assert_eq!(mid.commands()[0].width, 1.5);
        assert_eq!(mid.text_of(&mid.commands()[1]), Some("hi"));
        assert_eq!(a.blend(&b, 0.0).as_ref(), Some(&a));
        assert_eq!(a.blend(&b, 1.0).as_ref(), Some(&b));
        // Changed text, or a shape more: nothing lies between.
        assert!(a.blend(&picture(4.0, 3.0, "ho"), 0.5).is_none());
        let mut more = b.clone();
        more.disc([0.0, 0.0], 1.0, Rgba::WHITE);
        assert!(a.blend(&more, 0.5).is_none());
    }

    #[test]
    fn hsv_covers_the_colour_wheel() {
        assert_eq!(Rgba::from_hsv(0.0, 1.0, 1.0), Rgba::rgb(255, 0, 0));
        assert_eq!(Rgba::from_hsv(1.0 / 3.0, 1.0, 1.0), Rgba::rgb(0, 255, 0));
        assert_eq!(Rgba::from_hsv(2.0 / 3.0, 1.0, 1.0), Rgba::rgb(0, 0, 255));
        assert_eq!(Rgba::from_hsv(1.0, 1.0, 1.0), Rgba::from_hsv(0.0, 1.0, 1.0));
        assert_eq!(Rgba::from_hsv(0.3, 0.0, 0.5), Rgba::rgb(128, 128, 128));
    }

    #[test]
    fn out_of_range_commands_are_detected() {
        let list = DrawList::new();
        let bogus = DrawCommand {
            shape: Shape::LINE,
            space: Space::PLANE,
            color: Rgba::BLACK,
            width: 1.0,
            size: 0.0,
            first: u32::MAX,
            count: 2,
            text_start: 5,
            text_len: 1,
        };
        assert!(list.points_of(&bogus).is_none());
        assert!(list.text_of(&bogus).is_none());
    }
}
