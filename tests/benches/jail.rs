//! `cargo bench -p cet-e2e --bench jail`: what the plugin jail costs.
//! Evaluation throughput of the Vertebrates in a sandbox child, jailed and
//! not, and a child's start-up (a load probe: start, load, report the
//! manifest, exit), jailed and not; the two kinds of run interleaved, the
//! order alternating, over `RUNS` runs each. Prints medians and the goals
//! (throughput ≥ 0.95×, start-up + ≤ 5 ms); asserts nothing about time.

use std::time::{Duration, Instant};

use cet::plugin::{
    parent::{probe::probe, Isolation, Sandbox, DEFAULT_MEMORY_LIMIT_MB},
    Attachments, Job, STEP_DT,
};

const RUNS: usize = 7;
const PROBES_PER_RUN: usize = 5;

fn isolation(jail: bool) -> Isolation {
    Isolation {
        binary: cet_e2e::artifacts().cet.clone(),
        memory_limit_mb: DEFAULT_MEMORY_LIMIT_MB,
        display_deadline: Duration::from_secs(5),
        jail,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Figure-steps per second of one batch in a fresh sandbox (its start
/// excluded: a warm-up batch starts it).
fn throughput(isolation: &Isolation, file: &std::path::Path, genes: usize) -> f64 {
    let sandbox = Sandbox::scaled(isolation, file, Attachments::default());
    let steps = (10.0 / STEP_DT).round() as usize;
    let jobs: Vec<Job> = (0..100u64)
        .map(|i| Job {
            genes: (0..genes)
                .map(|g| ((i as usize * 7 + g * 13) % 100) as f32 / 100.0)
                .collect(),
            seed: i,
            steps,
            gesture: None,
        })
        .collect();
    let warm = sandbox.evaluate(&jobs[..2], 2, &[]);
    assert!(warm.iter().all(Result::is_ok), "{warm:?}");
    let start = Instant::now();
    let results = sandbox.evaluate(&jobs, 2, &[]);
    let seconds = start.elapsed().as_secs_f64();
    assert!(results.iter().all(Result::is_ok), "the batch ran");
    (jobs.len() * steps) as f64 / seconds
}

/// Milliseconds of one load probe.
fn start_up(isolation: &Isolation, file: &std::path::Path) -> f64 {
    let start = Instant::now();
    probe(isolation, file).expect("the probe loads the plugin");
    start.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let file = cet_e2e::plugin("species-vertebrates");
    let genes = match cet::plugin::open_in_process(&file) {
        Ok(s) => s.gene_count(),
        Err(e) => panic!("vertebrates: {e}"),
    };
    let support = cet::plugin::jail::support();
    println!("{}", support.summary(None));
    let (jailed, free) = (isolation(true), isolation(false));
    let mut rates = (Vec::new(), Vec::new());
    let mut starts = (Vec::new(), Vec::new());
    for run in 0..RUNS {
        // Alternate which goes first: the first of a pair tends to be slower.
        let order = if run % 2 == 0 {
            [true, false]
        } else {
            [false, true]
        };
        for jail in order {
            let iso = if jail { &jailed } else { &free };
            let rate = throughput(iso, &file, genes);
            let ms: Vec<f64> = (0..PROBES_PER_RUN).map(|_| start_up(iso, &file)).collect();
            let ms = median(ms);
            if jail {
                rates.0.push(rate);
                starts.0.push(ms);
            } else {
                rates.1.push(rate);
                starts.1.push(ms);
            }
            println!(
                "run {run} {:<8} {:>9.0} figure-steps/s  start-up {ms:>6.1} ms",
                if jail { "jailed" } else { "unjailed" },
                rate
            );
        }
    }
    let (rj, ru) = (median(rates.0), median(rates.1));
    let (sj, su) = (median(starts.0), median(starts.1));
    println!(
        "median throughput: jailed {rj:.0}, unjailed {ru:.0} figure-steps/s: {:.3}x (goal >= 0.95x: {})",
        rj / ru,
        if rj / ru >= 0.95 { "met" } else { "NOT met" }
    );
    println!(
        "median child start-up: jailed {sj:.1} ms, unjailed {su:.1} ms: {:+.1} ms (goal <= +5 ms: {})",
        sj - su,
        if sj - su <= 5.0 { "met" } else { "NOT met" }
    );
}
