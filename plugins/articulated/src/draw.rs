//! Drawing a [`Figure`], with the cues that make its motion readable.
//!
//! 2D: the host shows fixed plane bounds, so the picture follows the figure
//! along x (see [`Figure::to_view`]) and the ground scrolls under it: a
//! ground band and line with tick marks every [`TICK`] units (a longer one
//! every metre) and a flag where the figure started. A walk reads as ticks
//! streaming backwards.
//!
//! 3D (world coordinates, y up): a ground grid on y = 0 around the figure,
//! fixed in the world (so it slides past as the figure travels), the limbs'
//! shadow flattened onto the ground (dark, translucent: it shows where the
//! feet touch), a cross where the figure started, then the limbs and head.

use glam::Vec3;
use phenotype_api::{DrawList, Rgba};

use crate::figure::{point, Figure};

/// Spacing of the 2D ground's tick marks, units.
pub const TICK: f32 = 0.25;

/// Spacing of the 3D ground grid, units.
pub const GRID: f32 = 0.5;

const GROUND: Rgba = Rgba::rgb(222, 214, 196);
const GROUND_LINE: Rgba = Rgba::rgb(120, 110, 95);
const GRID_LINE: Rgba = Rgba::new(110, 110, 120, 160);
const SHADOW: Rgba = Rgba::new(0, 0, 0, 70);
const START: Rgba = Rgba::rgb(200, 70, 60);
/// A planted footprint's colour (drawn with an alpha by age).
pub const PRINT: Rgba = Rgba::rgb(60, 50, 40);
/// A slid footprint's colour.
pub const SKID: Rgba = Rgba::rgb(205, 60, 40);

/// A stance that slid less than this (units) is drawn as a planted dot.
const PLANTED: f32 = 0.03;

/// Each footprint as (from, to, alpha), oldest first: from and to are the
/// world (x, z) where the stance began and ended.
fn footprints(figure: &Figure) -> impl Iterator<Item = ([f32; 2], [f32; 2], u8)> + '_ {
    let prints = figure.gait().prints();
    let n = figure.gait().prints().count().max(1) as f32;
    prints.enumerate().map(move |(k, p)| {
        let alpha = (40.0 + 120.0 * (k as f32 + 1.0) / n) as u8;
        ([p.from.x, p.from.y], [p.to.x, p.to.y], alpha)
    })
}

/// The colour of a footprint from `a` to `b` with this alpha, and whether
/// it slid.
fn print_colour(a: [f32; 2], b: [f32; 2], alpha: u8) -> (Rgba, bool) {
    let slid = (a[0] - b[0]).hypot(a[1] - b[1]) >= PLANTED;
    let c = if slid { SKID } else { PRINT };
    (Rgba::new(c.r, c.g, c.b, alpha), slid)
}

/// Draws a 2D figure in plane coordinates.
pub fn plane(figure: &Figure, out: &mut DrawList) {
    let style = figure.style();
    let b = style.bounds;
    let cam = figure.camera();
    out.rect([b.min_x, b.min_y], [b.max_x, 0.0], GROUND);
    out.line([b.min_x, 0.0], [b.max_x, 0.0], GROUND_LINE, 0.015);
    // Ticks at fixed world x, drawn where they fall in the moving view.
    let first = ((cam + b.min_x) / TICK).ceil() as i64;
    let last = ((cam + b.max_x) / TICK).floor() as i64;
    let depth = (0.3 * -b.min_y).max(0.02);
    for k in first..=last.min(first + 400) {
        let x = k as f32 * TICK - cam;
        let len = if k % 4 == 0 { depth } else { 0.5 * depth };
        out.line([x, 0.0], [x, -len], GROUND_LINE, 0.01);
    }
    // Footprints just under the ground line, inside the band.
    let y = -0.025;
    for (a, b, alpha) in footprints(figure) {
        let (c, slid) = print_colour(a, b, alpha);
        let (lo, hi) = (style.bounds.min_x, style.bounds.max_x);
        let (xa, xb) = (a[0] - cam, b[0] - cam);
        if xa.max(xb) < lo || xa.min(xb) > hi {
            continue;
        }
        if slid {
            out.line([xa.clamp(lo, hi), y], [xb.clamp(lo, hi), y], c, 0.012);
        }
        if (lo..=hi).contains(&xa) {
            out.disc([xa, y], 0.015, c);
        }
    }
    let flag = figure.start().x - cam;
    if flag >= b.min_x && flag <= b.max_x {
        out.line([flag, 0.0], [flag, 0.3], START, 0.012);
        out.polygon([[flag, 0.3], [flag, 0.22], [flag + 0.1, 0.26]], START);
    }
    let plan = figure.plan();
    let nodes = figure.body().nodes();
    for i in 0..plan.limbs().len() {
        let a = figure.to_view(nodes[plan.start_node(i)]);
        let c = figure.to_view(nodes[plan.end_node(i)]);
        out.line([a.x, a.y], [c.x, c.y], style.limb, style.width);
    }
    for n in nodes {
        let p = figure.to_view(*n);
        out.disc([p.x, p.y], 0.5 * style.width, style.limb);
    }
    let h = figure.head_view();
    out.disc([h.x, h.y], style.head_radius, style.head);
}

/// Draws a 3D figure in world coordinates.
pub fn space(figure: &Figure, out: &mut DrawList) {
    let style = figure.style();
    let plan = figure.plan();
    let nodes = figure.body().nodes();
    let c = figure.body().position();
    // The grid: world-fixed lines snapped to GRID, around the figure.
    let half_x = 0.5 * (style.bounds.max_x - style.bounds.min_x).max(GRID);
    let half_z = 0.5 * (style.bounds.max_y - style.bounds.min_y).max(GRID);
    let (x0, x1) = (snap(c.x - half_x), snap(c.x + half_x));
    let (z0, z1) = (snap(c.z - half_z), snap(c.z + half_z));
    let lines = |lo: f32, hi: f32| (((hi - lo) / GRID).round() as i64).clamp(0, 200);
    for k in 0..=lines(x0, x1) {
        let x = x0 + k as f32 * GRID;
        out.line3([x, 0.0, z0], [x, 0.0, z1], GRID_LINE, 0.008);
    }
    for k in 0..=lines(z0, z1) {
        let z = z0 + k as f32 * GRID;
        out.line3([x0, 0.0, z], [x1, 0.0, z], GRID_LINE, 0.008);
    }
    let s = figure.start();
    let m = 0.12;
    out.line3([s.x - m, 0.0, s.z], [s.x + m, 0.0, s.z], START, 0.015);
    out.line3([s.x, 0.0, s.z - m], [s.x, 0.0, s.z + m], START, 0.015);
    for (a, b, alpha) in footprints(figure) {
        let (c, slid) = print_colour(a, b, alpha);
        if slid {
            out.line3([a[0], 0.003, a[1]], [b[0], 0.003, b[1]], c, 0.01);
        }
        flat_disc(out, [a[0], 0.003, a[1]], 0.025, 6, c);
    }
    // The shadow: every limb flattened onto the ground, just above it.
    let flat = |p: Vec3| [p.x, 0.002, p.z];
    for i in 0..plan.limbs().len() {
        let (a, b) = (nodes[plan.start_node(i)], nodes[plan.end_node(i)]);
        out.line3(flat(a), flat(b), SHADOW, style.width);
    }
    let h = figure.head_world();
    let r = style.head_radius;
    flat_disc(out, [h.x, 0.002, h.z], r, 8, SHADOW);
    for i in 0..plan.limbs().len() {
        let (a, b) = (nodes[plan.start_node(i)], nodes[plan.end_node(i)]);
        out.line3(point(a), point(b), style.limb, style.width);
    }
    for n in nodes {
        out.disc3(point(*n), 0.5 * style.width, style.limb);
    }
    out.disc3(point(h), r, style.head);
}

/// A disc lying on the ground (a polygon of `sides` in the horizontal
/// plane through `centre`), where `disc3` would face the camera.
fn flat_disc(out: &mut DrawList, centre: [f32; 3], radius: f32, sides: usize, color: Rgba) {
    out.polygon3(
        (0..sides).map(|k| {
            let a = k as f32 * std::f32::consts::TAU / sides as f32;
            [
                centre[0] + radius * libm::cosf(a),
                centre[1],
                centre[2] + radius * libm::sinf(a),
            ]
        }),
        color,
    );
}

/// `v` rounded to the nearest grid line.
fn snap(v: f32) -> f32 {
    (v / GRID).round() * GRID
}
