//! The sine biomorph's tests: output stays in view and closes, the fitness
//! functions measure what they say on hand-built curves, random curves vary.

use super::*;
use phenotype_api::{testing, Capabilities, Rng, Shape};

/// Genes for one axis' three sines, as (frequency, amplitude, phase in turns).
type AxisGenes = [(i32, f32, f32); TERMS];

/// A genome from scaled values (the inverse of `from_genes`).
fn genes_for(combine: usize, frame: usize, axes: [AxisGenes; 2], drift: f32) -> Vec<f32> {
    let mut g = vec![0.5; GENES];
    g[SLOTS.combine.index()] = (combine as f32 + 0.5) / 3.0;
    g[SLOTS.frame.index()] = (frame as f32 + 0.5) / 2.0;
    for (a, axis) in axes.iter().enumerate() {
        for (k, &(f, amp, phase)) in axis.iter().enumerate() {
            g[SLOTS.sines[a][k].frequency.index()] = (f as f32 - 0.5) / MAX_FREQUENCY as f32;
            g[SLOTS.sines[a][k].amplitude.index()] = amp;
            g[SLOTS.sines[a][k].phase.index()] = phase;
        }
    }
    g[SLOTS.drift.index()] = drift / 0.5;
    g
}

fn build(genes: &[f32]) -> SinePhenotype {
    testing::build::<Sine>(genes, 3)
}

/// A circle of full extent: cos t, sin t.
fn circle() -> Vec<f32> {
    let x = [(1, 1.0, 0.25), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    let y = [(1, 1.0, 0.0), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    genes_for(0, 0, [x, y], 0.0)
}

/// A lopsided curve: a sum of sines of mixed parities on both axes.
fn lopsided() -> Vec<f32> {
    let x = [(2, 1.0, 0.0), (3, 1.0, 0.2), (1, 0.0, 0.0)];
    let y = [(1, 1.0, 0.1), (2, 1.0, 0.4), (1, 0.0, 0.0)];
    genes_for(0, 0, [x, y], 0.0)
}

/// A dense knot: high frequencies, phase-modulated.
fn knot() -> Vec<f32> {
    let x = [(7, 1.0, 0.0), (5, 1.0, 0.2), (3, 0.8, 0.4)];
    let y = [(6, 1.0, 0.1), (7, 1.0, 0.5), (2, 0.8, 0.7)];
    genes_for(2, 0, [x, y], 0.0)
}

fn random_genomes(n: usize, seed: u64) -> Vec<Vec<f32>> {
    let mut rng = Rng::new(seed);
    let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
    genomes.extend((0..n).map(|_| testing::random_genes(&mut rng, GENES)));
    genomes
}

/// The curve's points at the phenotype's current time, as drawn.
fn drawn_points(p: &SinePhenotype) -> Vec<[f32; 2]> {
    let out = testing::draw(p);
    out.points().iter().map(|q| [q.x, q.y]).collect()
}

#[test]
fn manifest_is_valid_and_complete() {
    let m = Sine::manifest();
    assert_eq!(m.validate(), Ok(()));
    assert_eq!(m.id.as_str(), "sine");
    assert_eq!(m.genes.len(), GENES);
    assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
    assert_eq!(
        m.gene_index("x1-frequency"),
        Some(SLOTS.sines[0][0].frequency.index())
    );
    assert_eq!(
        m.gene_index("y3-phase"),
        Some(SLOTS.sines[1][2].phase.index())
    );
    assert_eq!(m.gene_index("drift"), Some(SLOTS.drift.index()));
    assert_eq!(m.gene_index("width"), Some(SLOTS.width.index()));
    let ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
    assert_eq!(ids, ["intricacy", "symmetry"]);
    assert!(m.fitness.iter().all(|f| f.sense.sign() == Some(1.0)));
}

#[test]
fn passes_the_sdk_checks_and_is_deterministic() {
    assert_eq!(testing::check_species::<Sine>(50, 3.0), Ok(()));
}

#[test]
fn every_genome_draws_finite_closed_curves_inside_the_picture() {
    for g in random_genomes(120, 11) {
        let mut p = build(&g);
        for _ in 0..3 {
            let out = testing::draw(&p);
            assert_eq!(out.commands().len(), SEGMENTS);
            for c in out.commands() {
                assert_eq!(c.shape, Shape::POLYLINE);
                assert!(c.width > 0.0 && c.width.is_finite());
                assert_eq!(c.count as usize, SAMPLES / SEGMENTS + 1);
            }
            for q in out.points() {
                assert!(q.is_finite() && BOUNDS.contains(q.x, q.y), "{q:?} {g:?}");
            }
            // Consecutive stretches join, and the curve closes.
            let pts = out.points();
            let (first, last) = (pts[0], pts[pts.len() - 1]);
            assert!((first.x - last.x).abs() < 1e-3 && (first.y - last.y).abs() < 1e-3);
            testing::run(&mut p, 2.5);
        }
        let [i, s] = [p.intricacy(), p.symmetry()];
        assert!(i.is_finite() && i > 0.0 && i <= INTRICACY_GAIN, "{i} {g:?}");
        assert!(s.is_finite() && (0.0..=1.0).contains(&s), "{s} {g:?}");
        assert_eq!(testing::fitness(&p, 2), vec![i, s]);
    }
}

#[test]
fn a_circle_is_symmetric_and_simple() {
    let p = build(&circle());
    // The circle's radius is the full margin.
    for q in drawn_points(&p) {
        let r = q[0].hypot(q[1]);
        assert!((r - MARGIN).abs() < 1e-3, "{r}");
    }
    assert!(p.symmetry() > 0.99, "{}", p.symmetry());
    // A circle of radius 0.94 crosses about 2 pi 0.94 32 * 4 / pi = 240 cells.
    let cells = p.intricacy() / INTRICACY_GAIN * (GRID * GRID) as f32;
    assert!((200.0..280.0).contains(&cells), "{cells}");
    assert!((p.intricacy() - 0.3).abs() < 0.05, "{}", p.intricacy());
}

#[test]
fn symmetry_tells_a_lopsided_curve_from_symmetric_ones() {
    let lop = build(&lopsided());
    assert!(lop.symmetry() < 0.2, "{}", lop.symmetry());
    // A Lissajous figure with an odd and an even frequency is its own
    // mirror image across the y axis.
    let x = [(3, 1.0, 0.1), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    let y = [(2, 1.0, 0.0), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    let lissajous = build(&genes_for(0, 0, [x, y], 0.0));
    assert!(lissajous.symmetry() > 0.95, "{}", lissajous.symmetry());
    // A five-petal rose, turned at random, still has five mirror axes.
    let r = [(5, 1.0, 0.13), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    let a = [(1, 0.0, 0.0), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    let rose = build(&genes_for(0, 1, [r, a], 0.0));
    assert!(rose.symmetry() > 0.9, "{}", rose.symmetry());
}

#[test]
fn intricacy_rewards_curves_that_cover_the_picture() {
    let circle = build(&circle());
    let knot = build(&knot());
    assert!(
        knot.intricacy() > 2.5 * circle.intricacy(),
        "{} vs {}",
        knot.intricacy(),
        circle.intricacy()
    );
    // Retracing the same path does not count: a line drawn back and forth.
    let x = [(1, 1.0, 0.0), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    let line = build(&genes_for(0, 0, [x, x], 0.0));
    let fast = [(5, 1.0, 0.0), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    let fast_line = build(&genes_for(0, 0, [fast, fast], 0.0));
    assert!((line.intricacy() - fast_line.intricacy()).abs() < 1e-6);
    assert!(line.intricacy() < circle.intricacy());
}

#[test]
fn the_phases_drift_slowly_and_fitness_is_measured_over_time() {
    let still = circle();
    let mut p = build(&still);
    let before = drawn_points(&p);
    testing::run(&mut p, 2.1);
    assert_eq!(drawn_points(&p), before);
    assert_eq!(p.measurements(), 1 + (2.1 / MEASURE_EVERY) as u32);

    // A long step measures once, not once per quarter second it spans.
    let mut long = build(&still);
    long.step(10.0);
    assert_eq!(long.measurements(), 2);
    long.step(0.1);
    assert_eq!(long.measurements(), 2);
    long.step(0.2);
    assert_eq!(long.measurements(), 3);

    let mut moving = build(&genes_for(
        0,
        0,
        [
            [(3, 1.0, 0.1), (2, 0.5, 0.0), (1, 0.0, 0.0)],
            [(2, 1.0, 0.0), (1, 0.5, 0.0), (1, 0.0, 0.0)],
        ],
        0.4,
    ));
    let start = drawn_points(&moving);
    moving.step(testing::DT);
    let next = drawn_points(&moving);
    // Slow: one step moves no point by more than a hundredth of the picture.
    let most = start
        .iter()
        .zip(&next)
        .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
        .fold(0.0, f32::max);
    assert!(most > 0.0 && most < 0.02, "{most}");
    let s0 = moving.symmetry();
    testing::run(&mut moving, 5.0);
    assert_ne!(drawn_points(&moving), start);
    // The drift breaks the initial Lissajous symmetry: the mean falls.
    assert!(moving.symmetry() < s0, "{} -> {}", s0, moving.symmetry());
}

#[test]
fn grid_and_measures_on_hand_built_points() {
    let across: Vec<[f32; 2]> = vec![[-0.99, 0.01], [0.99, 0.01]];
    let g = Grid::rasterise(&across);
    assert_eq!(g.count(), GRID as u32);
    assert!((intricacy(&g) - INTRICACY_GAIN / GRID as f32).abs() < 1e-6);
    // A vertical line through the centre: its own mirror across the y axis.
    let up: Vec<[f32; 2]> = (0..50).map(|i| [0.01, -0.9 + 0.036 * i as f32]).collect();
    assert_eq!(symmetry(&up, &field_of(&up)), 1.0);
    // A hook off to one side: no line through the centre mirrors it.
    let mut hook: Vec<[f32; 2]> = (0..30).map(|i| [0.2 + 0.025 * i as f32, 0.7]).collect();
    hook.extend((0..20).map(|i| [0.2, 0.7 - 0.03 * i as f32]));
    hook.extend((0..8).map(|i| [0.2 + 0.02 * i as f32, 0.1]));
    let s = symmetry(&hook, &field_of(&hook));
    assert!(s < 0.3, "{s}");
    // The distance field: exact along rows and columns, chamfer diagonally,
    // one cell of tolerance.
    let cell = 2.0 / GRID as f32;
    let dot = field_of(&[[0.01, 0.01]]);
    assert_eq!(dot.distance([0.01, 0.01]), 0.0);
    assert_eq!(dot.distance([0.01 + cell, 0.01]), 0.0);
    assert!((dot.distance([0.01 + 5.0 * cell, 0.01]) - 4.0 * cell).abs() < 1e-5);
    let diagonal = dot.distance([0.01 + 5.0 * cell, 0.01 + 5.0 * cell]);
    assert!(
        (diagonal - (20.0 / 3.0 - 1.0) * cell).abs() < 1e-5,
        "{diagonal}"
    );
    assert!(dot.distance([3.0, 0.01]) > 2.0);
}

fn field_of(points: &[[f32; 2]]) -> DistanceField {
    let mut f = DistanceField::new();
    f.compute(&Grid::rasterise(points));
    f
}

#[test]
fn four_random_individuals_look_clearly_different() {
    // Pairs of random curves rarely share much of their ink.
    let genomes = random_genomes(200, 5);
    let grids: Vec<Grid> = genomes
        .iter()
        .map(|g| Grid::rasterise(&drawn_points(&build(g))))
        .collect();
    let iou = |a: &Grid, b: &Grid| {
        let both: u32 =
            a.0.iter()
                .zip(&b.0)
                .map(|(x, y)| (x & y).count_ones())
                .sum();
        let any: u32 =
            a.0.iter()
                .zip(&b.0)
                .map(|(x, y)| (x | y).count_ones())
                .sum();
        both as f32 / any.max(1) as f32
    };
    let mut similar = 0;
    let mut pairs = 0;
    for quad in grids.chunks(4) {
        for i in 0..quad.len() {
            for j in i + 1..quad.len() {
                pairs += 1;
                if iou(&quad[i], &quad[j]) > 0.5 {
                    similar += 1;
                }
            }
        }
    }
    assert!(
        similar * 50 < pairs,
        "{similar} of {pairs} pairs look alike"
    );
    // Every combination and frame turns up, with many different widths.
    let table = SLOTS.declarations().genes();
    let params: Vec<SineParams> = genomes
        .iter()
        .map(|g| SineParams::from_genes(&Genes::new(table, g)))
        .collect();
    for c in [Combine::Sum, Combine::Product, Combine::Nested] {
        for f in [Frame::Cartesian, Frame::Polar] {
            assert!(params.iter().any(|p| p.combine == c && p.frame == f));
        }
    }
}

#[test]
fn descriptors_are_in_range_differ_and_mean_what_they_say() {
    let m = Sine::manifest();
    let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
    assert_eq!(ids, ["elongation", "curl", "morph"]);
    assert!(m.capabilities.contains(Capabilities::DESCRIPTORS));
    // No tracked point: the gesture tool has nothing to follow.
    assert!(!m.capabilities.contains(Capabilities::HEAD));
    let describe = |g: &[f32]| {
        let mut p = build(g);
        testing::run(&mut p, 3.0);
        let mut out = [0.0; 3];
        p.descriptor(&mut out);
        out
    };
    let found: Vec<[f32; 3]> = random_genomes(4, 13).iter().map(|g| describe(g)).collect();
    // Every descriptor tells random curves apart.
    let spread = testing::descriptor_spread(&found).unwrap_or_else(|e| panic!("{e}"));
    for (i, s) in spread.iter().enumerate() {
        assert!(*s > 0.1, "descriptor {i}: {found:?}");
    }
    // A still circle: round, one smooth loop, unchanging.
    let circle = describe(&circle());
    let [round, loop_curl, still] = [SLOTS.elongation, SLOTS.curl, SLOTS.morph].map(|d| circle[d]);
    assert!(
        round < 0.01 && loop_curl < 0.01 && still == 0.0,
        "{round} {loop_curl} {still}"
    );
    // A line drawn back and forth is as long and thin as it gets.
    let x = [(1, 1.0, 0.0), (1, 0.0, 0.0), (1, 0.0, 0.0)];
    assert!(describe(&genes_for(0, 0, [x, x], 0.0))[SLOTS.elongation] > 0.99);
    // A knot curls far more than a circle; a drifting curve morphs.
    assert!(describe(&knot())[SLOTS.curl] > 0.5);
    let drifting = genes_for(
        0,
        0,
        [
            [(3, 1.0, 0.1), (2, 0.5, 0.0), (1, 0.0, 0.0)],
            [(2, 1.0, 0.0), (1, 0.5, 0.0), (1, 0.0, 0.0)],
        ],
        0.4,
    );
    assert!(describe(&drifting)[SLOTS.morph] > 0.1);
    // The helpers on hand-built points.
    let square = [
        [0.5, 0.5],
        [-0.5, 0.5],
        [-0.5, -0.5],
        [0.5, -0.5],
        [0.5, 0.5],
    ];
    assert!((turns(&square) - 0.75).abs() < 1e-5, "{}", turns(&square));
    assert!(elongation(&square[..4]) < 1e-5);
    assert_eq!(curl(1.0), 0.0);
    assert_eq!(curl(2f32.powf(CURL_OCTAVES)), 1.0);
    let g = Grid::rasterise(&square);
    assert_eq!(overlap(&g, &g), 1.0);
    assert_eq!(overlap(&g, &Grid::EMPTY), 0.0);
}

#[test]
fn fast_sine_matches_the_library_sine() {
    let mut worst = 0.0f32;
    for i in -200_000..=200_000 {
        let x = i as f32 * 0.0005;
        worst = worst.max((super::sin(x) - x.sin()).abs());
    }
    // Reducing by an f32 `TAU` costs precision far from 0; within one turn
    // the polynomial alone is what differs.
    assert!(worst < 1e-5, "largest difference {worst}");
    let near = (-6283..=6283)
        .map(|i| i as f32 * 0.001)
        .map(|x| (super::sin(x) - x.sin()).abs())
        .fold(0.0f32, f32::max);
    assert!(near < 5e-7, "largest difference within a turn {near}");
}

#[test]
fn samples_in_a_row_are_the_samples_one_by_one() {
    let table = SLOTS.declarations().genes();
    for genes in random_genomes(60, 11) {
        let params = SineParams::from_genes(&Genes::new(table, &genes));
        let mut row = vec![[0.0; 2]; 100];
        params.samples(300, 2.5, &mut row);
        for (j, p) in row.iter().enumerate() {
            assert_eq!(*p, params.sample(300 + j, 2.5));
        }
    }
}

#[test]
fn when_a_curve_takes_its_measurements_changes_nothing() {
    for g in random_genomes(12, 21) {
        let params = SineParams::from_genes(&Genes::new(&Sine::manifest().genes, &g));
        let run = |stagger: u32, dt: f32, steps: usize| {
            let mut p = SinePhenotype::new(params, stagger);
            for _ in 0..steps {
                p.step(dt);
            }
            let mut terms = [0.0f32; 2];
            p.fitness(&mut terms);
            let mut d = [0.0f32; 3];
            p.descriptor(&mut d);
            (
                terms.map(f32::to_bits),
                d.map(f32::to_bits),
                p.measurements(),
            )
        };
        let first = run(0, 1.0 / 60.0, 601);
        assert_eq!(first.2, 41, "one measurement at build, then 4 a second");
        for stagger in 1..SPREAD {
            assert_eq!(run(stagger, 1.0 / 60.0, 601), first, "stagger {stagger}");
        }
        // Long steps take their measurements at once, with the same times.
        let long = run(3, 0.3, 20);
        assert_eq!(long, run(11, 0.3, 20));
    }
}

#[test]
fn a_grid_of_curves_spreads_its_measurements_over_the_steps() {
    let mut curves: Vec<SinePhenotype> = random_genomes(100, 5).iter().map(|g| build(g)).collect();
    let mut busiest = 0;
    for _ in 0..120 {
        let before: Vec<u32> = curves.iter().map(|c| c.measures.measurements).collect();
        for c in &mut curves {
            c.step(1.0 / 60.0);
        }
        let taken = curves
            .iter()
            .zip(&before)
            .filter(|(c, &b)| c.measures.measurements != b)
            .count();
        busiest = busiest.max(taken);
    }
    // All hundred fall due in the same steps; spread over 15 steps, the
    // busiest takes a small share of them.
    assert!(
        busiest <= 25,
        "{busiest} of 100 curves measured in one step"
    );
}
