//! The gait report: how well the articulated species' default weights breed
//! walkers that step, over many seeds.
//!
//! ```sh
//! cargo run --release -p cet-e2e --bin gait-report -- [--species ID]... [--seeds 1-10]
//!     [--population 100] [--generations 30] [--threads T]
//! ```
//!
//! For each species and seed it runs the real `cet evolve` (the release
//! binary and plugin files, built first) with the species' default weights
//! and reads its log's last generation:
//!
//! - the population's mean travel, flip and head-up;
//! - the best individual's slip (its `foot-slip` term, the median over its
//!   feet that touched the ground, over its travel), the share of those
//!   feet that step, its drag and (Vertebrates) heading. These are its
//!   terms as logged: a species that judges the gait from a travel
//!   (`Figure::gait_judged_from`: the Vertebrates and both variable
//!   morphologies, from 3 units) scales all four by its travel over that
//!   below it, so for a best that travelled less they all read low: its
//!   slip and drag look better than they were, its stepping and heading
//!   worse. A pass needs a mean travel of 3, so a passing run's best is
//!   never scaled;
//! - whether that seed meets issue 22's targets, and each species' pass
//!   rate with how many seeds miss each target.
//!
//! Then, for stick figure 2D and the Vertebrates, how well a drawn gesture
//! is learnt: for each of the three committed strokes
//! (`tests/fixtures/gestures/`: a bobbing head, a sweep across the view, a
//! loop) and each seed, `cet evolve --gesture FILE --weight gesture=1
//! --weight travel=0`, population 60, 20 generations, with the default
//! algorithm (the files name `shape`, the comparison the window draws new
//! strokes with; `--gesture-algorithm` tries another), and prints:
//!
//! - the population's mean gesture term in generation 0 and 20, and the
//!   rise;
//! - the *yardstick*, the same for every algorithm: per individual (its
//!   plugin loaded in process, through the host's loader), the mean
//!   distance between its head's path on the ground (its skeleton joint's
//!   place in the world, from the species' poses: a 2D view follows a
//!   walker, so in the view a steady walker's head stands still) and the
//!   stroke, after the best start
//!   and pace within the scanning genes' range (a delay of 0 to 4 s, half
//!   to twice the pace), each path taken about its own mean point (the
//!   shape of the motion, not where it happens: direction and speed match at
//!   a distance). Its population mean in generation 0 and 20, and the fall;
//!   and whether the final mean beats a head held still (whose yardstick is
//!   the stroke's own spread). A population that learnt only to stand still
//!   can meet the rise and the fall against a wildly moving generation 0,
//!   so this column says whether it follows the stroke at all. The *in
//!   view* column is the fall with the head as the view shows it;
//! - the same run with the motion scanning genes frozen at their neutral
//!   values (no delay, the pace it was drawn at): its final mean gesture
//!   term, which the free genes should reach.
//!
//! Then the window (`--only window`): for each walker and seed, a headless
//! session (`cet::session::Session`, the real plugins in their own
//! processes, as the window runs them) at the window's defaults, seeded
//! with the seed: pick the species, press Start evolution, and let the
//! biological clock run 30 generations (simulated time, not real time).
//! It prints the generation shown's mean travel and flip after 30
//! generations, the first generation at which the shown population walks
//! (mean travel ≥ 3, flip ≤ 1), and the pass rate: issue 22 asks for
//! walkers within 30 generations on 8 seeds of 10. It also says whether
//! the shown population still walks at generation 30, rather than having
//! found a faster way to tumble. `--offspring N` breeds
//! N offspring per generation there instead of the window's default (12,
//! as many as the grid shows, is how the window bred before it chose).
//!
//! Arguments after `--` go to every `cet evolve` (to try other weights:
//! `-- --weight foot-slip=2`). `--only gait`, `--only gesture` or `--only
//! window` runs one part.

use std::{
    path::{Path, PathBuf},
    process::Command,
};

use cet::{
    forward_kinematics,
    genotype::Population,
    plugin::STEP_DT,
    plugin::{loader::open_in_process, Species},
};
use cet_e2e::read_log;
use phenotype_api::{Gesture, Point3};

/// A species the report knows.
struct Walker {
    id: &'static str,
    package: &'static str,
    /// Held to head-up ≥ 0.6 (the upright biped).
    head_up: bool,
    /// Has a front: held to heading ≥ 0.7.
    front: bool,
    /// Has strokes in `tests/fixtures/gestures/` (the gesture part).
    strokes: bool,
}

const WALKERS: [Walker; 4] = [
    Walker {
        id: "figure2d",
        package: "species-figure2d",
        head_up: true,
        front: false,
        strokes: true,
    },
    Walker {
        id: "figure2d-morph",
        package: "species-figure2d-morph",
        head_up: false,
        front: false,
        strokes: false,
    },
    Walker {
        id: "figure3d-morph",
        package: "species-figure3d-morph",
        head_up: false,
        front: false,
        strokes: false,
    },
    Walker {
        id: "vertebrates",
        package: "species-vertebrates",
        head_up: false,
        front: true,
        strokes: true,
    },
];

struct Options {
    species: Vec<String>,
    seeds: Vec<u64>,
    population: usize,
    generations: usize,
    threads: Option<String>,
    extra: Vec<String>,
    only: Option<String>,
    algorithm: Option<String>,
    /// The window part's offspring per generation, instead of its default.
    offspring: Option<usize>,
}

impl Options {
    /// The walkers asked for (all without `--species`).
    fn walkers(&self) -> impl Iterator<Item = &'static Walker> + '_ {
        WALKERS
            .iter()
            .filter(|w| self.species.is_empty() || self.species.iter().any(|s| s == w.id))
    }
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        species: Vec::new(),
        seeds: (1..=10).collect(),
        population: 100,
        generations: 30,
        threads: None,
        extra: Vec::new(),
        only: None,
        algorithm: None,
        offspring: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--species" => o.species.push(value()?),
            "--seeds" => o.seeds = cet_e2e::parse_seeds(&value()?)?,
            "--population" => {
                o.population = value()?.parse().map_err(|e| format!("--population: {e}"))?
            }
            "--generations" => {
                o.generations = value()?
                    .parse()
                    .map_err(|e| format!("--generations: {e}"))?
            }
            "--threads" => o.threads = Some(value()?),
            "--only" => o.only = Some(value()?),
            "--gesture-algorithm" => o.algorithm = Some(value()?),
            "--offspring" => {
                o.offspring = Some(value()?.parse().map_err(|e| format!("--offspring: {e}"))?)
            }
            // Anything after `--` goes to every `cet evolve` (weights, say).
            "--" => o.extra.extend(args.by_ref()),
            other => return Err(format!("unknown option `{other}`")),
        }
    }
    Ok(o)
}

/// Builds the release `cet` and the four species' plugins; returns the
/// folder they are in.
fn build() -> Result<PathBuf, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let dir = exe
        .parent()
        .ok_or("the report binary has no folder")?
        .to_path_buf();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(cet_e2e::workspace_root())
        .args(["build", "--release", "-p", "cet"]);
    for w in &WALKERS {
        cmd.args(["-p", w.package]);
    }
    let status = cmd.status().map_err(|e| format!("cargo: {e}"))?;
    if !status.success() {
        return Err("building cet and the plugins failed".into());
    }
    Ok(dir)
}

/// Runs a `cet evolve` command (with `--threads` when asked for) to its
/// end; its error output is the error.
fn evolve(mut cmd: Command, o: &Options) -> Result<(), String> {
    if let Some(t) = &o.threads {
        cmd.args(["--threads", t]);
    }
    let output = cmd.output().map_err(|e| format!("cet: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "cet evolve failed: {}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    Ok(())
}

/// What one seed's run gave.
struct Run {
    travel: f64,
    flip: f64,
    head_up: f64,
    best_travel: f64,
    /// The best's median slip over its travel.
    slip: f64,
    /// The share of the best's grounded feet that step.
    stepping: f64,
    drag: f64,
    heading: Option<f64>,
}

/// Issue 22's targets, in the order the report names the misses.
const TARGETS: [&str; 7] = [
    "mean travel < 3",
    "mean flip > 1",
    "mean head-up < 0.6",
    "best's slip > 0.25",
    "best's stepping < 0.5",
    "best's drag > 0.1",
    "best's heading < 0.7",
];

impl Run {
    /// Per target of [`TARGETS`], whether this run misses it (a target the
    /// species is not held to is never missed). Written as what meets each,
    /// negated, so that a figure the log gives as NaN misses.
    fn misses(&self, w: &Walker) -> [bool; TARGETS.len()] {
        [
            self.travel >= 3.0,
            self.flip <= 1.0,
            !w.head_up || self.head_up >= 0.6,
            self.slip <= 0.25,
            self.stepping >= 0.5,
            self.drag <= 0.1,
            !w.front || self.heading.is_some_and(|h| h >= 0.7),
        ]
        .map(|meets| !meets)
    }

    fn passes(&self, w: &Walker) -> bool {
        !self.misses(w).contains(&true)
    }
}

fn run(cet: &Path, plugins: &Path, w: &Walker, seed: u64, o: &Options) -> Result<Run, String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let log = tmp.path().join("log.csv");
    let mut cmd = Command::new(cet);
    cmd.arg("--plugins-only")
        .arg("--plugins")
        .arg(plugins)
        .args(["evolve", "--species", w.id])
        .args(["--population", &o.population.to_string()])
        .args(["--generations", &o.generations.to_string()])
        .args(["--seed", &seed.to_string()])
        .arg("--log")
        .arg(&log)
        .args(&o.extra);
    evolve(cmd, o)?;
    let (header, rows) = read_log(&log);
    let last = rows.last().ok_or("an empty log")?;
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .map(|i| last[i])
            .ok_or(format!("no column {name}"))
    };
    let best_travel = col("best_travel")?;
    Ok(Run {
        travel: col("mean_travel")?,
        flip: col("mean_flip")?,
        head_up: col("mean_head-up")?,
        best_travel,
        slip: col("best_foot-slip")? / best_travel.max(1e-3),
        stepping: col("best_stepping")?,
        drag: col("best_drag")?,
        heading: if w.front {
            Some(col("best_heading")?)
        } else {
            None
        },
    })
}

fn main() -> std::process::ExitCode {
    match report() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gait-report: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn report() -> Result<(), String> {
    let o = options()?;
    let dir = build()?;
    let cet = dir.join(format!("cet{}", std::env::consts::EXE_SUFFIX));
    let only = |part: &str| o.only.as_deref().is_none_or(|p| p == part);
    if only("gait") {
        gait_report(&cet, &dir, &o)?;
    }
    if only("gesture") {
        gesture_report(&cet, &dir, &o)?;
    }
    if only("window") {
        window_report(&dir, &o)?;
    }
    Ok(())
}

/// Generations of the clock the window part runs.
const WINDOW_GENERATIONS: usize = 30;

/// The window part: a session at the window's defaults per walker and
/// seed, its clock run for [`WINDOW_GENERATIONS`] generations.
fn window_report(dir: &Path, o: &Options) -> Result<(), String> {
    use cet::{
        plugin::{Catalog, PluginPath},
        session::Session,
    };
    println!(
        "the window at its defaults, {WINDOW_GENERATIONS} generations of the clock, seeds {:?}",
        o.seeds
    );
    println!(
        "species         seed | shown  offspring | mean travel  flip | walkers from generation  still at {WINDOW_GENERATIONS} | pass"
    );
    let mut summary = Vec::new();
    for w in o.walkers() {
        let (mut passed, mut still) = (0, 0);
        for &seed in &o.seeds {
            let path = PluginPath::only(&[dir.to_path_buf()]);
            let mut s = Session::new(Catalog::load(&path), path, seed)?;
            if !s.select_id(w.id) {
                return Err(format!("no species `{}` in {}", w.id, dir.display()));
            }
            let manifest = s.species().ok_or("no species shown")?.manifest().clone();
            let term = |id: &str| {
                manifest
                    .fitness_index(id)
                    .ok_or(format!("`{}` has no `{id}` term", w.id))
            };
            let (travel, flip) = (term("travel")?, term("flip")?);
            if let Some(n) = o.offspring {
                s.update_settings(|st| st.offspring = n);
            }
            let settings = s.state().ok_or("no state")?.settings.clone();
            s.set_running(true);
            // Generous: a generation is its clock's ticks plus its
            // evaluation, which the ticks poll.
            let most = WINDOW_GENERATIONS * (settings.steps() + 6000);
            let mut ticks = 0;
            while s.state().map_or(0, |st| st.history.len()) < WINDOW_GENERATIONS {
                s.tick(STEP_DT);
                ticks += 1;
                if ticks > most {
                    return Err(format!("{} seed {seed}: the clock stalled", w.id));
                }
            }
            let history = &s.state().ok_or("no state")?.history;
            let walks =
                |h: &cet::engine::Stats| h.mean_terms[travel] >= 3.0 && h.mean_terms[flip] <= 1.0;
            let first = history.iter().find(|h| walks(h)).map(|h| h.generation);
            let last = history.last().ok_or("no generation")?;
            let pass = first.is_some();
            passed += usize::from(pass);
            still += usize::from(walks(last));
            println!(
                "{:<15} {:>4} | {:>5} {:>10} | {:>11.2} {:>5.2} | {:>23} {:>12} | {}",
                w.id,
                seed,
                settings.population_size,
                settings.brood(),
                last.mean_terms[travel],
                last.mean_terms[flip],
                first.map_or("-".into(), |g| g.to_string()),
                if walks(last) { "yes" } else { "no" },
                if pass { "yes" } else { "no" },
            );
        }
        summary.push((w.id, passed, still));
    }
    println!();
    for (id, passed, still) in summary {
        println!(
            "{id}: walkers in the window on {passed} of {} seeds, still walking at generation \
             {WINDOW_GENERATIONS} on {still}",
            o.seeds.len()
        );
    }
    Ok(())
}

fn gait_report(cet: &Path, dir: &Path, o: &Options) -> Result<(), String> {
    println!(
        "population {}, {} generations, seeds {:?}, default weights{}",
        o.population,
        o.generations,
        o.seeds,
        if o.extra.is_empty() {
            String::new()
        } else {
            format!(" and {}", o.extra.join(" "))
        }
    );
    println!(
        "species         seed | mean travel  flip head-up | best travel slip/travel stepping drag heading | pass"
    );
    let mut summary = Vec::new();
    for w in o.walkers() {
        let mut passed = 0;
        let mut missed = [0usize; TARGETS.len()];
        for &seed in &o.seeds {
            let r = run(cet, dir, w, seed, o)?;
            let pass = r.passes(w);
            passed += usize::from(pass);
            for (m, miss) in missed.iter_mut().zip(r.misses(w)) {
                *m += usize::from(miss);
            }
            println!(
                "{:<15} {:>4} | {:>11.2} {:>5.2} {:>7.2} | {:>11.2} {:>11.2} {:>8.2} {:>4.2} {:>7} | {}",
                w.id,
                seed,
                r.travel,
                r.flip,
                r.head_up,
                r.best_travel,
                r.slip,
                r.stepping,
                r.drag,
                r.heading.map_or("-".into(), |h| format!("{h:.2}")),
                if pass { "yes" } else { "no" },
            );
        }
        summary.push((w.id, passed, missed));
    }
    println!();
    for (id, passed, missed) in summary {
        // Which targets the other seeds miss, so that the next change aims
        // at the right one (a seed can miss several).
        let misses: Vec<String> = TARGETS
            .iter()
            .zip(missed)
            .filter(|(_, n)| *n > 0)
            .map(|(t, n)| format!("{t} on {n}"))
            .collect();
        println!(
            "{id}: {passed} of {} seeds pass{}",
            o.seeds.len(),
            if misses.is_empty() {
                String::new()
            } else {
                format!(" (missed: {})", misses.join(", "))
            }
        );
    }
    Ok(())
}

/// The strokes of the gesture part, by file stem.
const STROKES: [&str; 3] = ["bob", "sweep", "loop"];

/// `cet evolve` of a gesture run: returns the log's mean gesture term in
/// the first and the last generation.
#[allow(clippy::too_many_arguments)]
fn gesture_run(
    cet: &Path,
    plugins: &Path,
    id: &str,
    seed: u64,
    stroke: &Path,
    o: &Options,
    generations: usize,
    frozen: bool,
    out: &Path,
) -> Result<(f64, f64), String> {
    let log = out.with_extension("csv");
    let mut cmd = Command::new(cet);
    cmd.arg("--plugins-only")
        .arg("--plugins")
        .arg(plugins)
        .args(["evolve", "--species", id, "--population", "60"])
        .args(["--generations", &generations.to_string()])
        .args(["--seed", &seed.to_string()])
        .args(["--weight", "gesture=1", "--weight", "travel=0"])
        .arg("--gesture")
        .arg(stroke)
        .arg("--log")
        .arg(&log)
        .arg("--out")
        .arg(out)
        .args(&o.extra);
    if let Some(a) = &o.algorithm {
        cmd.args(["--gesture-algorithm", a]);
    }
    if frozen {
        cmd.args([
            "--freeze-gene",
            "scan-delay=0",
            "--freeze-gene",
            "scan-rate=1",
        ]);
    }
    evolve(cmd, o)?;
    let (header, rows) = read_log(&log);
    let col = header
        .iter()
        .position(|h| h == "mean_gesture")
        .ok_or("no mean_gesture column")?;
    match (rows.first(), rows.last()) {
        (Some(a), Some(b)) => Ok((a[col], b[col])),
        _ => Err("an empty log".into()),
    }
}

/// The yardstick (see the module doc) for one recorded head path, sampled
/// every `STEP_DT` from the first step on, against `stroke`.
fn yardstick(head: &[(f32, f32)], stroke: &Gesture) -> f32 {
    const DELAYS: usize = 40;
    const RATES: [f32; 5] = [
        0.5,
        std::f32::consts::FRAC_1_SQRT_2,
        1.0,
        std::f32::consts::SQRT_2,
        2.0,
    ];
    let duration = stroke.duration();
    let end = head.len() as f32 * STEP_DT;
    // The stroke every 0.05 s of its own time, about its mean point.
    let taus: Vec<f32> = (0..=(duration / 0.05).round() as usize)
        .map(|k| (k as f32 * 0.05).min(duration))
        .collect();
    let points: Vec<(f32, f32)> = taus.iter().filter_map(|&t| stroke.at(t)).collect();
    if points.len() != taus.len() || points.is_empty() {
        return f32::NAN;
    }
    let centre = |p: &[(f32, f32)]| {
        let n = p.len() as f32;
        let (x, y) = p.iter().fold((0.0, 0.0), |(x, y), q| (x + q.0, y + q.1));
        (x / n, y / n)
    };
    let sc = centre(&points);
    let mut best = f32::INFINITY;
    for d in 0..=DELAYS {
        let delay = d as f32 * 0.1;
        for rate in RATES {
            if delay + duration / rate > end {
                continue;
            }
            let at: Vec<(f32, f32)> = taus
                .iter()
                .map(|&tau| {
                    let t = delay + tau / rate;
                    let k = ((t / STEP_DT).round() as usize).clamp(1, head.len()) - 1;
                    head[k]
                })
                .collect();
            let hc = centre(&at);
            let mean = at
                .iter()
                .zip(&points)
                .map(|(h, s)| ((h.0 - hc.0) - (s.0 - sc.0)).hypot((h.1 - hc.1) - (s.1 - sc.1)))
                .sum::<f32>()
                / at.len() as f32;
            best = best.min(mean);
        }
    }
    best
}

/// The population means of the yardstick over the individuals of `file`,
/// each simulated for the species' duration with the stroke set: with the
/// head on the ground (its skeleton joint's place in the world, from the
/// species' poses), and as [`Phenotype::head`](cet::plugin::Phenotype)
/// reports it in the view. The two differ for a 2D figure that walks: its
/// view follows it, so there a steady walker's head stands still.
fn mean_yardsticks(species: &Species, file: &Path, stroke: &Gesture) -> Result<(f64, f64), String> {
    let population = Population::load(file, species.manifest()).map_err(|e| e.to_string())?;
    let steps = (species.manifest().default_duration / STEP_DT).round() as usize;
    let (mut ground_sum, mut view_sum) = (0.0, 0.0);
    let mut n = 0usize;
    for ind in &population.individuals {
        // Phenotype seed 0: the articulated species ignore it (their figures
        // are not random), so this is the run `cet evolve` scored.
        let Ok(mut p) = species.build(&ind.genes, 0) else {
            continue;
        };
        let Ok(Some(joints)) = p.skeleton() else {
            continue;
        };
        if p.set_gesture(stroke).is_err() {
            continue;
        }
        let (mut view, mut ground) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
        // The joint at the head: the one at its height (the view moves
        // along x only) over the first steps.
        let mut head_joint = None;
        let mut misses = vec![0.0f32; joints.len()];
        let mut world = Vec::with_capacity(steps);
        for step in 0..steps {
            if p.step(STEP_DT).is_err() {
                break;
            }
            let (Ok(Some(h)), Ok((root, rotations))) = (p.head(), p.pose(joints.len())) else {
                break;
            };
            let placed = forward_kinematics(&joints, root, &rotations);
            if step < 10 {
                for (miss, (q, _)) in misses.iter_mut().zip(&placed) {
                    *miss += (q.y - h.y).abs() + (q.z - h.z).abs();
                }
            }
            view.push(stroke.project(h));
            world.push(placed);
            if step == 9 {
                head_joint = misses
                    .iter()
                    .enumerate()
                    .min_by(|a, b| a.1.total_cmp(b.1))
                    .map(|(j, _)| j);
            }
        }
        if let Some(j) = head_joint {
            for placed in &world {
                let q = placed[j].0;
                ground.push(stroke.project(Point3::new(q.x, q.y, q.z)));
            }
        }
        if view.len() == steps && ground.len() == steps {
            let (g, v) = (yardstick(&ground, stroke), yardstick(&view, stroke));
            if g.is_finite() && v.is_finite() {
                ground_sum += f64::from(g);
                view_sum += f64::from(v);
                n += 1;
            }
        }
    }
    if n == 0 {
        return Err(format!(
            "{}: no individual could be measured",
            file.display()
        ));
    }
    Ok((ground_sum / n as f64, view_sum / n as f64))
}

fn gesture_report(cet: &Path, dir: &Path, o: &Options) -> Result<(), String> {
    let strokes = cet_e2e::workspace_root().join("tests/fixtures/gestures");
    println!();
    println!(
        "gestures: population 60, 20 generations, --weight gesture=1 --weight travel=0, algorithm {}",
        o.algorithm.as_deref().unwrap_or("the files' (shape)")
    );
    println!(
        "species      stroke seed | gesture gen 0 -> 20  rise | yardstick gen 0 -> 20  fall | in view | frozen scan | pass | beats still"
    );
    let mut summary = Vec::new();
    for w in o.walkers().filter(|w| w.strokes) {
        let id = w.id;
        let file = dir.join(cet_e2e::library_file_name(&w.package.replace('-', "_")));
        let species = open_in_process(&file).map_err(|e| e.to_string())?;
        for stroke_name in STROKES {
            let stroke_file = strokes.join(format!("{stroke_name}-{id}.toml"));
            let mut stroke = cet::gesture_file::load(&stroke_file)?;
            if let Some(a) = &o.algorithm {
                stroke.algorithm = cet::gesture_file::parse_algorithm(a)?;
            }
            // A head held still scores the stroke's own spread: a
            // population that only learnt to stand still gets there
            // without following anything.
            let steps = (species.manifest().default_duration / STEP_DT).round() as usize;
            let still = f64::from(yardstick(&vec![(0.0, 0.0); steps], &stroke));
            let (mut passed, mut beat) = (0, 0);
            let (mut free_sum, mut frozen_sum) = (0.0, 0.0);
            for &seed in &o.seeds {
                let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
                let (first_file, last_file, frozen_file) = (
                    tmp.path().join("first.toml"),
                    tmp.path().join("last.toml"),
                    tmp.path().join("frozen.toml"),
                );
                gesture_run(cet, dir, id, seed, &stroke_file, o, 0, false, &first_file)?;
                let (first, last) =
                    gesture_run(cet, dir, id, seed, &stroke_file, o, 20, false, &last_file)?;
                let (_, frozen) =
                    gesture_run(cet, dir, id, seed, &stroke_file, o, 20, true, &frozen_file)?;
                let (y0, v0) = mean_yardsticks(&species, &first_file, &stroke)?;
                let (y1, v1) = mean_yardsticks(&species, &last_file, &stroke)?;
                let rise = last / first.max(1e-6);
                let fall = 1.0 - y1 / y0.max(1e-9);
                let view_fall = 1.0 - v1 / v0.max(1e-9);
                let pass = rise >= 1.5 && fall >= 0.3;
                passed += usize::from(pass);
                beat += usize::from(y1 < still);
                free_sum += last;
                frozen_sum += frozen;
                println!(
                    "{id:<12} {stroke_name:>6} {seed:>4} | {first:>7.3} -> {last:>6.3} {rise:>5.2} | {y0:>9.3} -> {y1:>6.3} {:>4.0}% | {:>6.0}% | {frozen:>11.3} | {:>4} | {}",
                    100.0 * fall,
                    100.0 * view_fall,
                    if pass { "yes" } else { "no" },
                    if y1 < still { "yes" } else { "no" }
                );
            }
            summary.push((id, stroke_name, passed, beat, still, free_sum, frozen_sum));
        }
    }
    println!();
    let n = o.seeds.len() as f64;
    for (id, stroke, passed, beat, still, free, frozen) in summary {
        println!(
            "{id} {stroke}: {passed} of {} seeds pass; final mean gesture {:.3} with free scanning genes, {:.3} frozen; \
             {beat} end nearer the stroke than a head held still (yardstick {still:.3})",
            o.seeds.len(),
            free / n,
            frozen / n
        );
    }
    Ok(())
}
