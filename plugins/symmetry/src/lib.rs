//! `symmetry`, a fitness plugin: a reward for pictures that are mirror
//! symmetric about a vertical axis, for species drawn in a plane.
//!
//! Ten times per simulated second the picture's strokes and shapes are
//! traced into a 32 x 32 occupancy grid spanning the picture, centred on its
//! mean x; the grid is compared with its mirror image. A picture scores the
//! share of occupied cells whose mirror cell (or one beside it) is occupied
//! too, times the share of cells left empty: a grid filled edge to edge is
//! its own mirror image whatever is drawn, and evolution found that at once
//! (trees grown into a tangle filling the frame), so a tangle scores
//! nothing and a clear symmetric shape close to 1. The raw value is the
//! mean over the evaluation. Where the picture sits does not matter, only its
//! shape.

use phenotype_api::{
    export_fitness, Context, Declared, DrawList, Ending, Evaluator, FitnessInfo, FitnessManifest,
    FitnessPlugin, Needs, Observation, Point3, Shape, Space, Term,
};

/// The plugin.
pub struct Symmetry;

/// Cells per side of the occupancy grid.
const GRID: usize = 32;

/// One phenotype's measurement.
#[derive(Debug, Default)]
pub struct Measure {
    sum: f64,
    seen: u32,
    /// Scratch: the traced points of one picture (kept to avoid allocating
    /// per picture).
    points: Vec<(f32, f32)>,
}

/// The plugin's one function, the symmetry reward, declared once: the handle is
/// its slot in `finish`'s `out`.
static SYMMETRY: Declared<Term> = Declared::new(|d| {
    d.term(FitnessInfo::reward(
        "symmetry",
        "Symmetry",
        0.0,
        "Mean mirror symmetry of the picture about a vertical axis, 0 to 1",
    ))
});

impl FitnessPlugin for Symmetry {
    type Evaluator = Measure;

    fn manifest() -> FitnessManifest {
        FitnessManifest::new("symmetry", "Symmetry", "1.0.0")
            .explanation(
                "A reward for pictures that look the same in a mirror held upright: the share \
                 of the picture's occupied cells (a 32 x 32 grid centred on it) whose mirror \
                 cell is occupied too, times the share left empty (a tangle filling the frame \
                 scores nothing). Plane species only.",
            )
            .needs(Needs::PICTURE.with(Needs::PLANE))
            .declare(&SYMMETRY)
    }

    fn begin(_: &Context) -> Result<Measure, String> {
        Ok(Measure::default())
    }
}

impl Measure {
    /// The picture's plane strokes as points, segments sampled finely
    /// enough for the grid.
    fn trace(&mut self, list: &DrawList) {
        self.points.clear();
        for c in list.commands() {
            if c.space != Space::PLANE {
                continue;
            }
            let Some(pts) = list.points_of(c) else {
                continue;
            };
            let xy = |p: &Point3| (p.x, p.y);
            match c.shape {
                Shape::LINE | Shape::POLYLINE => {
                    for w in pts.windows(2) {
                        segment(&mut self.points, xy(&w[0]), xy(&w[1]));
                    }
                }
                Shape::POLYGON => {
                    for (k, p) in pts.iter().enumerate() {
                        segment(&mut self.points, xy(p), xy(&pts[(k + 1) % pts.len()]));
                    }
                }
                Shape::RECT if pts.len() == 2 => {
                    let (a, b) = (xy(&pts[0]), xy(&pts[1]));
                    let corners = [a, (b.0, a.1), b, (a.0, b.1)];
                    for k in 0..4 {
                        segment(&mut self.points, corners[k], corners[(k + 1) % 4]);
                    }
                }
                Shape::CIRCLE | Shape::DISC if !pts.is_empty() => {
                    let (cx, cy) = xy(&pts[0]);
                    self.points.push((cx, cy));
                    for k in 0..16 {
                        let a = k as f32 * std::f32::consts::TAU / 16.0;
                        self.points
                            .push((cx + c.size * a.cos(), cy + c.size * a.sin()));
                    }
                }
                _ => {}
            }
        }
        self.points.retain(|(x, y)| x.is_finite() && y.is_finite());
    }
}

/// Appends points along a segment, 64 per segment at most.
fn segment(out: &mut Vec<(f32, f32)>, a: (f32, f32), b: (f32, f32)) {
    for k in 0..=64 {
        let f = k as f32 / 64.0;
        out.push((a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f));
    }
}

/// Mirror symmetry of a traced picture about the vertical through its mean
/// x: the share of its occupied grid cells whose mirror cell (or one beside
/// it) is occupied too, times the share of cells left empty.
fn symmetry(points: &[(f32, f32)]) -> Option<f32> {
    if points.is_empty() {
        return None;
    }
    let n = points.len() as f32;
    let cx = points.iter().map(|p| p.0).sum::<f32>() / n;
    let half = points.iter().map(|p| (p.0 - cx).abs()).fold(0.0, f32::max);
    let (lo, hi) = points
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    let (w, h) = ((2.0 * half).max(1e-6), (hi - lo).max(1e-6));
    let mut grid = [[false; GRID]; GRID];
    for &(x, y) in points {
        let i = (((x - (cx - half)) / w) * GRID as f32).clamp(0.0, GRID as f32 - 1.0) as usize;
        let j = (((y - lo) / h) * GRID as f32).clamp(0.0, GRID as f32 - 1.0) as usize;
        grid[j][i] = true;
    }
    // A cell beside the mirror cell counts too: a thin slanted stroke and
    // its mirror image fall into neighbouring cells.
    let (mut matched, mut occupied) = (0u32, 0u32);
    for row in &grid {
        for (i, &cell) in row.iter().enumerate() {
            if cell {
                occupied += 1;
                let m = GRID - 1 - i;
                let near = m.saturating_sub(1)..=(m + 1).min(GRID - 1);
                matched += u32::from(near.into_iter().any(|k| row[k]));
            }
        }
    }
    if occupied == 0 {
        return None;
    }
    // A grid filled edge to edge is its own mirror image whatever the
    // strokes: scale by the share left empty, so that a tangle filling the
    // picture scores nothing and a shape does.
    let fill = occupied as f32 / (GRID * GRID) as f32;
    Some(matched as f32 / occupied as f32 * (1.0 - fill))
}

impl Evaluator for Measure {
    fn observe(&mut self, o: &Observation<'_>) {
        let Some(picture) = o.picture() else {
            return;
        };
        self.trace(picture);
        if let Some(s) = symmetry(&self.points) {
            self.sum += f64::from(s);
            self.seen += 1;
        }
    }

    fn finish(&self, _: &Ending<'_>, out: &mut [f32]) {
        out[*SYMMETRY] = if self.seen == 0 {
            0.0
        } else {
            (self.sum / f64::from(self.seen)) as f32
        };
    }
}

export_fitness!(Symmetry);

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::Rgba;

    fn score(draw: impl Fn(&mut DrawList)) -> f32 {
        let mut list = DrawList::new();
        draw(&mut list);
        let mut m = Measure::default();
        m.observe(&Observation::at(0.0).with_picture(&list));
        let mut out = [0.0];
        m.finish(&Ending::empty(), &mut out);
        out[*SYMMETRY]
    }

    #[test]
    fn a_symmetric_shape_scores_more_than_a_lopsided_one() {
        let white = Rgba::WHITE;
        // A "V", symmetric about its middle, placed off centre.
        let v = score(|l| l.polyline([(0.2, 1.0), (0.5, 0.0), (0.8, 1.0)], white, 0.01));
        // An "L": not symmetric about any vertical.
        let el = score(|l| l.polyline([(0.2, 1.0), (0.2, 0.0), (0.8, 0.0)], white, 0.01));
        assert!(v > 0.9, "{v}");
        assert!(el < 0.6 * v, "{el} vs {v}");
    }

    #[test]
    fn a_picture_filling_the_frame_scores_nothing() {
        let white = Rgba::WHITE;
        // Random-looking crossing strokes, dense enough to fill every cell.
        let tangle = score(|l| {
            for k in 0..200 {
                let a = (k as f32 * 0.618).fract();
                let b = (k as f32 * 0.377).fract();
                l.line((a, 0.0), (b, 1.0), white, 0.01);
                l.line((0.0, a), (1.0, b), white, 0.01);
            }
        });
        assert!(tangle < 0.05, "{tangle}");
    }

    #[test]
    fn no_picture_scores_zero() {
        assert_eq!(score(|_| {}), 0.0);
    }

    #[test]
    fn the_manifest_is_valid() {
        assert!(Symmetry::manifest().validate().is_ok());
    }
}
