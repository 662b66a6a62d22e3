//! The blinkers' tests: output stays in view, and each fitness function
//! measures what its doc says on hand-built blinkers.

use super::*;
use phenotype_api::{testing, Shape};

/// The rate gene for `hz` flashes a second (the inverse of the log scale).
fn rate_gene(hz: f32) -> f32 {
    (hz / MIN_RATE).ln() / (MAX_RATE / MIN_RATE).ln()
}

/// A hand-built genome: `rects` still rectangles blinking at `hz` with this
/// duty cycle between two colours.
fn blinker(rects: usize, hz: f32, duty: f32, on: [u8; 3], off: [u8; 3]) -> Vec<f32> {
    let mut g = vec![0.5; GENES];
    g[SLOTS.rects.index()] = (rects as f32 - 0.5) / MAX_RECTS as f32;
    for k in 0..3 {
        g[SLOTS.on[k].index()] = f32::from(on[k]) / 255.0;
        g[SLOTS.off[k].index()] = f32::from(off[k]) / 255.0;
    }
    g[SLOTS.rate.index()] = rate_gene(hz);
    g[SLOTS.duty.index()] = (duty - 0.1) / 0.8;
    g[SLOTS.stagger.index()] = 0.0;
    g[SLOTS.motion.index()] = 0.1;
    g
}

const WHITE: [u8; 3] = [255, 255, 255];
const BLACK: [u8; 3] = [0, 0, 0];

/// Builds and runs a genome for `seconds`.
fn run(genes: &[f32], seconds: f32) -> BlinkerPhenotype {
    let mut p = testing::build::<Blinkers>(genes, 1);
    testing::run(&mut p, seconds);
    p
}

/// The rectangles drawn now, without the panel: (min, max, colour).
fn rects(p: &BlinkerPhenotype) -> Vec<([f32; 2], [f32; 2], Rgba)> {
    let out = testing::draw(p);
    out.commands()
        .iter()
        .skip(1)
        .map(|c| {
            let pts = out.points_of(c).unwrap_or_default();
            ([pts[0].x, pts[0].y], [pts[1].x, pts[1].y], c.color)
        })
        .collect()
}

#[test]
fn manifest_is_valid_and_complete() {
    let m = Blinkers::manifest();
    assert_eq!(m.validate(), Ok(()));
    assert_eq!(m.id.as_str(), "blinkers");
    assert_eq!(m.genes.len(), GENES);
    assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
    assert_eq!(m.gene_index("rate"), Some(SLOTS.rate.index()));
    assert_eq!(m.gene_index("off-b"), Some(SLOTS.off[2].index()));
    assert_eq!(m.gene_index("turn"), Some(SLOTS.turn.index()));
    let f: Vec<(&str, Option<f32>)> = m
        .fitness
        .iter()
        .map(|f| (f.id.as_str(), f.sense.sign()))
        .collect();
    assert_eq!(f, [("attention", Some(1.0)), ("flash-rate", Some(-1.0))]);
}

#[test]
fn passes_the_sdk_checks_and_is_deterministic() {
    assert_eq!(testing::check_species::<Blinkers>(60, 5.0), Ok(()));
}

#[test]
fn every_genome_draws_finite_rectangles_inside_the_panel() {
    let mut rng = Rng::new(8);
    let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
    genomes.extend((0..300).map(|_| testing::random_genes(&mut rng, GENES)));
    for (k, g) in genomes.iter().enumerate() {
        let mut p = testing::build::<Blinkers>(g, k as u64);
        for _ in 0..8 {
            let out = testing::draw(&p);
            let n = p.params().rects;
            assert!((1..=MAX_RECTS).contains(&n));
            assert_eq!(out.commands().len(), 1 + n);
            assert!(out.commands().iter().all(|c| c.shape == Shape::RECT));
            for q in out.points() {
                assert!(q.is_finite() && BOUNDS.contains(q.x, q.y), "{q:?} {g:?}");
            }
            for (min, max, color) in rects(&p) {
                assert!(max[0] > min[0] && max[1] > min[1]);
                assert!(color == p.params().on || color == p.params().off);
            }
            testing::run(&mut p, 0.77);
        }
        let f = testing::fitness(&p, 2);
        assert!(f.iter().all(|v| v.is_finite() && *v >= 0.0), "{f:?}");
        assert!(f[0] <= 1.0 && f[1] <= flash_penalty(60), "{f:?}");
    }
}

#[test]
fn a_one_hertz_blinker_is_safe_and_noticed() {
    let p = run(&blinker(1, 1.0, 0.5, WHITE, BLACK), 5.0);
    assert!(
        (p.measured_rate(0) - 1.0).abs() < 0.15,
        "{}",
        p.measured_rate(0)
    );
    assert_eq!(p.worst_flashes(), 1);
    assert_eq!(p.flash_rate(), 0.0);
    let expected = rate_score(1.0);
    assert!((expected - 0.84).abs() < 0.01, "{expected}");
    assert!((p.attention() - expected).abs() < 0.05, "{}", p.attention());
    // The duty cycle changes how long a flash lasts, not how many there are.
    let short = run(&blinker(1, 1.0, 0.12, WHITE, BLACK), 5.0);
    assert_eq!(short.worst_flashes(), 1);
    assert!((short.attention() - p.attention()).abs() < 0.05);
}

#[test]
fn a_ten_hertz_blinker_gets_a_large_flash_penalty() {
    let p = run(&blinker(1, 10.0, 0.5, WHITE, BLACK), 5.0);
    assert_eq!(p.worst_flashes(), 10);
    assert!(
        (p.flash_rate() - 7.0 / 3.0).abs() < 1e-5,
        "{}",
        p.flash_rate()
    );
    // Frantic blinking grabs little attention in the model.
    assert!(p.attention() < 0.05, "{}", p.attention());
    let f = testing::fitness(&p, 2);
    assert_eq!(f, vec![p.attention(), p.flash_rate()]);
}

#[test]
fn the_penalty_starts_above_three_flashes_a_second() {
    for (hz, flashes) in [(2.0, 2), (3.0, 3), (4.0, 4), (6.0, 6), (12.0, 12)] {
        let p = run(&blinker(2, hz, 0.5, WHITE, BLACK), 4.0);
        assert_eq!(p.worst_flashes(), flashes, "{hz} Hz");
        assert!((p.flash_rate() - flash_penalty(flashes)).abs() < 1e-6);
    }
    assert_eq!(flash_penalty(3), 0.0);
    assert!((flash_penalty(4) - 1.0 / 3.0).abs() < 1e-6);
    assert_eq!(flash_penalty(6), 1.0);
}

#[test]
fn attention_peaks_near_one_and_a_half_flashes_with_strong_contrast() {
    let at = |hz: f32| run(&blinker(1, hz, 0.5, WHITE, BLACK), 6.0).attention();
    let best = at(1.5);
    assert!(best > 0.95, "{best}");
    for hz in [0.3, 0.7, 3.0, 6.0, 12.0] {
        assert!(at(hz) < best, "{hz} Hz");
    }
    assert!(at(0.75) > 0.5 && at(3.0) > 0.5);
    assert!(at(6.0) < 0.2);
    // Halving the contrast lowers the reward at the same rate.
    let grey = run(&blinker(1, 1.5, 0.5, [128, 128, 128], BLACK), 6.0).attention();
    assert!(grey < 0.75 * best && grey > 0.2, "{grey}");
    assert!((rate_score(PEAK_RATE) - 1.0).abs() < 1e-6);
    assert!((rate_score(0.75) - rate_score(3.0)).abs() < 1e-5);
    assert_eq!(rate_score(0.0), 0.0);
}

#[test]
fn faint_colour_changes_are_not_flashes() {
    let faint = blinker(3, 10.0, 0.5, [130, 130, 130], [120, 120, 120]);
    assert!(!qualifies_as_flash(
        Rgba::rgb(130, 130, 130),
        Rgba::rgb(120, 120, 120)
    ));
    let p = run(&faint, 4.0);
    assert_eq!(p.worst_flashes(), 0);
    assert_eq!(p.flash_rate(), 0.0);
    assert_eq!(p.attention(), 0.0);
    // The colours still change on screen.
    let mut q = testing::build::<Blinkers>(&faint, 1);
    let first = rects(&q)[0].2;
    let mut changed = false;
    for _ in 0..10 {
        q.step(testing::DT);
        changed |= rects(&q)[0].2 != first;
    }
    assert!(changed);
    // Both bright: no darker state below 0.8, no flash (WCAG).
    assert!(!qualifies_as_flash(Rgba::WHITE, Rgba::rgb(245, 245, 230)));
    assert!(qualifies_as_flash(Rgba::WHITE, Rgba::BLACK));
    assert!((contrast(Rgba::WHITE, Rgba::BLACK) - 1.0).abs() < 1e-4);
    assert_eq!(contrast(Rgba::WHITE, Rgba::WHITE), 0.0);
}

#[test]
fn stagger_puts_rectangles_out_of_step() {
    let mut g = blinker(2, 1.0, 0.5, WHITE, BLACK);
    let unison = testing::build::<Blinkers>(&g, 1);
    let r = rects(&unison);
    assert_eq!(r[0].2, r[1].2);
    g[SLOTS.stagger.index()] = 0.999;
    let mut staggered = testing::build::<Blinkers>(&g, 1);
    testing::run(&mut staggered, 0.1);
    let r = rects(&staggered);
    assert_ne!(r[0].2, r[1].2);
}

#[test]
fn rectangles_move_as_their_motion_gene_says() {
    let centre =
        |r: &([f32; 2], [f32; 2], Rgba)| [(r.0[0] + r.1[0]) / 2.0, (r.0[1] + r.1[1]) / 2.0];
    let mut g = blinker(1, 1.0, 0.5, WHITE, BLACK);
    g[SLOTS.size.index()] = 0.0;
    g[SLOTS.spread.index()] = 0.0;
    g[SLOTS.extent.index()] = 1.0;
    for (motion, moves) in [(0, false), (1, true), (2, true), (3, true)] {
        g[SLOTS.motion.index()] = (motion as f32 + 0.5) / 4.0;
        let mut p = testing::build::<Blinkers>(&g, 4);
        let mut positions = Vec::new();
        for _ in 0..20 {
            testing::run(&mut p, 0.25);
            positions.push(centre(&rects(&p)[0]));
        }
        let moved = positions.windows(2).any(|w| w[0] != w[1]);
        assert_eq!(moved, moves, "motion {motion}");
        // Within the extent of home (the centre, spread 0).
        for c in &positions {
            assert!(
                c[0].abs() <= 0.4 + 1e-4 && c[1].abs() <= 0.4 + 1e-4,
                "{c:?}"
            );
        }
        if motion == 3 {
            // An orbit keeps its radius.
            for c in &positions {
                assert!((c[0].hypot(c[1]) - 0.4).abs() < 1e-3, "{c:?}");
            }
        }
    }
    // Jitter comes from the seed.
    g[SLOTS.motion.index()] = 2.5 / 4.0;
    let mut a = testing::build::<Blinkers>(&g, 1);
    let mut b = testing::build::<Blinkers>(&g, 2);
    testing::run(&mut a, 0.5);
    testing::run(&mut b, 0.5);
    assert_ne!(rects(&a), rects(&b));
}

#[test]
fn the_one_second_window_forgets_old_changes() {
    let mut w = Window::EMPTY;
    for i in 0..10 {
        w.push(i as f32 * 0.25);
    }
    w.expire(2.25);
    // Changes in (1.25, 2.25]: 1.5, 1.75, 2.0, 2.25.
    assert_eq!(w.len, 4);
    for i in 0..200 {
        w.push(3.0 + i as f32 * 1e-3);
    }
    assert_eq!(w.len, RING);
    w.expire(10.0);
    assert_eq!(w.len, 0);
}

#[test]
fn the_gene_table_reads_genes_as_before() {
    // The ranges moved from `from_genes` into the table; a stored genome
    // must still make the same blinkers (the turn up to rounding, as it is
    // now declared in degrees; colour channels as whole numbers 0 to 255 in
    // equal shares of the gene, where the old rounding put at most one level
    // of 255 elsewhere for some values).
    let m = Blinkers::manifest();
    assert_eq!(
        m.genes[SLOTS.turn.index()].kind,
        phenotype_api::GeneKind::ANGLE
    );
    assert_eq!(
        m.genes[SLOTS.motion.index()].kind,
        phenotype_api::GeneKind::CHOICE
    );
    let mut rng = Rng::new(31);
    for _ in 0..300 {
        let u = testing::random_genes(&mut rng, GENES);
        let p = BlinkerParams::from_genes(&Genes::new(&m.genes, &u));
        let range = |i: usize, lo: f32, hi: f32| lo + (hi - lo) * u[i];
        let share = |i: usize, n: usize| ((u[i] * n as f32).floor() as usize).min(n - 1);
        assert_eq!(p.rects, 1 + share(SLOTS.rects.index(), MAX_RECTS));
        let size = range(SLOTS.size.index(), 0.06, 0.42);
        let aspect = 3f32.powf(range(SLOTS.aspect.index(), -1.0, 1.0));
        assert_eq!(p.half, [size * aspect.sqrt(), size / aspect.sqrt()]);
        let rgb = |[r, g, b]: [Gene<i32>; 3]| {
            let byte = |v: f32| {
                let new = (v * 256.0).floor().min(255.0);
                assert!((new - (v * 255.0).round()).abs() <= 1.0);
                new as u8
            };
            Rgba::rgb(byte(u[r.index()]), byte(u[g.index()]), byte(u[b.index()]))
        };
        assert_eq!((p.on, p.off), (rgb(SLOTS.on), rgb(SLOTS.off)));
        // The log scale is computed with libm now: equal up to rounding.
        let rate = MIN_RATE * (MAX_RATE / MIN_RATE).powf(u[SLOTS.rate.index()]);
        assert!((p.rate - rate).abs() <= 1e-6 * rate, "{} vs {rate}", p.rate);
        assert_eq!(p.duty, range(SLOTS.duty.index(), 0.1, 0.9));
        assert_eq!(p.stagger, u[SLOTS.stagger.index()]);
        let motions = [Motion::Still, Motion::Drift, Motion::Jitter, Motion::Orbit];
        assert_eq!(p.motion, motions[share(SLOTS.motion.index(), 4)]);
        assert_eq!(p.speed, u[SLOTS.speed.index()]);
        assert_eq!(p.extent, range(SLOTS.extent.index(), 0.0, 0.4));
        assert_eq!(p.spread, range(SLOTS.spread.index(), 0.0, 0.6));
        assert!((p.turn - range(SLOTS.turn.index(), 0.0, std::f32::consts::TAU)).abs() < 1e-5);
    }
}

#[test]
fn descriptors_are_in_range_and_tell_random_blinkers_apart() {
    let m = Blinkers::manifest();
    let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
    assert_eq!(ids, ["blink", "motion", "coverage"]);
    let mut rng = Rng::new(12);
    let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
    genomes.extend((0..200).map(|_| testing::random_genes(&mut rng, GENES)));
    let all: Vec<[f32; DESCRIPTORS]> = genomes
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let mut p = testing::build::<Blinkers>(g, k as u64);
            let mut d = [0.0; DESCRIPTORS];
            // Before any step, and after the default evaluation.
            p.descriptor(&mut d);
            assert!(d.iter().all(|v| (0.0..=1.0).contains(v)), "{d:?} {g:?}");
            testing::run(&mut p, 5.0);
            p.descriptor(&mut d);
            d
        })
        .collect();
    for (d, g) in all.iter().zip(&genomes) {
        assert!(d.iter().all(|v| (0.0..=1.0).contains(v)), "{d:?} {g:?}");
    }
    // Ten random blinkers already spread over a good part of each axis.
    let spread = testing::descriptor_spread(&all[2..12]).unwrap_or_else(|e| panic!("{e}"));
    for (k, s) in spread.iter().enumerate() {
        assert!(*s > 0.1, "descriptor {k}: spread {s}");
    }
}

#[test]
fn descriptors_measure_blinking_motion_and_size_as_shown() {
    let d = |g: &[f32]| run(g, 5.0).descriptors();
    // Blink rate on the gene's log scale, as measured.
    let slow = d(&blinker(1, 0.5, 0.5, WHITE, BLACK))[SLOTS.blink];
    let fast = d(&blinker(1, 8.0, 0.5, WHITE, BLACK))[SLOTS.blink];
    for (got, hz) in [(slow, 0.5f32), (fast, 8.0)] {
        let want = (hz / MIN_RATE).ln() / (MAX_RATE / MIN_RATE).ln();
        assert!((got - want).abs() < 0.06, "{hz} Hz: {got} vs {want}");
    }
    // A faint blink still shows; two equal colours never do.
    let faint = d(&blinker(1, 8.0, 0.5, [130; 3], [120; 3]))[SLOTS.blink];
    assert!((faint - fast).abs() < 1e-6);
    assert_eq!(d(&blinker(2, 8.0, 0.5, WHITE, WHITE))[SLOTS.blink], 0.0);
    // Still rectangles do not move; an orbit of radius 0.4 turning at
    // 0.3 + 2.7 × speed radians a second moves at 0.4 times that.
    let mut g = blinker(1, 1.0, 0.5, WHITE, BLACK);
    g[SLOTS.size.index()] = 0.0;
    g[SLOTS.spread.index()] = 0.0;
    g[SLOTS.extent.index()] = 1.0;
    assert_eq!(d(&g)[SLOTS.moving], 0.0);
    g[SLOTS.motion.index()] = 3.5 / 4.0;
    g[SLOTS.speed.index()] = 0.5;
    let speed = 0.4 * (0.3 + 2.7 * 0.5);
    let orbit = d(&g)[SLOTS.moving];
    assert!(
        (orbit - speed / (speed + HALF_MOTION)).abs() < 0.01,
        "{orbit}"
    );
    // Jitter at full speed is the most motion.
    g[SLOTS.motion.index()] = 2.5 / 4.0;
    g[SLOTS.speed.index()] = 1.0;
    assert!(d(&g)[SLOTS.moving] > orbit);
    // More and bigger rectangles cover more of the panel.
    let mut small = blinker(1, 1.0, 0.5, WHITE, BLACK);
    small[SLOTS.size.index()] = 0.0;
    small[SLOTS.aspect.index()] = 0.5;
    let mut big = blinker(4, 1.0, 0.5, WHITE, BLACK);
    big[SLOTS.size.index()] = 1.0;
    let (small, big) = (d(&small)[SLOTS.coverage], d(&big)[SLOTS.coverage]);
    assert!(
        (small - 0.06).abs() < 1e-4 && (big - 0.84).abs() < 1e-4,
        "{small} {big}"
    );
}
