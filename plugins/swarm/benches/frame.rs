//! `cargo bench -p species-swarm`: what one interface frame of 100 swarm
//! windows costs the species' process (the window's stage steps every
//! phenotype one 1/60 s step and draws it, each frame): the step, the
//! drawing and the encoding of the drawings as the stage ships them
//! (postcard, as `cet`'s wire does) apart, per frame of all 100, and their
//! size. Prints figures; asserts nothing about time.

use std::{
    hint::black_box,
    time::{Duration, Instant},
};

use phenotype_api::{testing, DrawList, Phenotype, Rng};
use species_swarm::{Swarm, GENES};

fn main() {
    let mut rng = Rng::new(5);
    let mut swarms: Vec<_> = (0..100)
        .map(|i| testing::build::<Swarm>(&testing::random_genes(&mut rng, GENES), i))
        .collect();
    // Warm-up: a second of motion, as a window shows after it opens.
    for s in &mut swarms {
        for _ in 0..60 {
            s.step(1.0 / 60.0);
        }
    }
    let (mut step, mut draw, mut encode, mut frames) =
        (Duration::ZERO, Duration::ZERO, Duration::ZERO, 0u32);
    let mut bytes = 0;
    let (mut commands, mut points) = (0, 0);
    // One list per window, cleared and refilled each frame, as the stage
    // keeps them.
    let mut lists: Vec<DrawList> = swarms.iter().map(|_| DrawList::new()).collect();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(3) {
        let t = Instant::now();
        for s in &mut swarms {
            s.step(1.0 / 60.0);
        }
        let t2 = Instant::now();
        (commands, points, bytes) = (0, 0, 0);
        for (s, list) in swarms.iter().zip(&mut lists) {
            list.clear();
            s.draw(list);
            commands += list.commands().len();
            points += list.points().len();
        }
        let t3 = Instant::now();
        for l in &lists {
            bytes += black_box(postcard::to_stdvec(l)).map_or(0, |b| b.len());
        }
        step += t2 - t;
        draw += t3 - t2;
        encode += t3.elapsed();
        frames += 1;
    }
    let ms = |d: Duration| d.as_secs_f64() * 1000.0 / f64::from(frames);
    println!("swarm, 100 windows, one core, per interface frame:");
    println!("  step  {:>6.2} ms", ms(step));
    println!(
        "  draw  {:>6.2} ms  ({commands} draw commands, {points} points)",
        ms(draw)
    );
    println!(
        "  encode {:>5.2} ms  ({:.0} kB)",
        ms(encode),
        bytes as f64 / 1000.0
    );
    println!(
        "  all   {:>6.2} ms  (a frame at 60 Hz is 16.7 ms)",
        ms(step + draw + encode)
    );
}
