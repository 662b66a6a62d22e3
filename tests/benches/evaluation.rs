//! `cargo bench -p cet-e2e`: evaluation throughput of the tree species loaded
//! dynamically (the real plugin file through the real loader) against the same
//! crate linked statically, the cost of the GA's operators, and evaluations
//! per second of `explore` (MAP-Elites) against `evolve` (the GA) at the same
//! budget and threads, and what running a plugin in its own process costs
//! (issue 11): generations evaluated in process against in the sandbox.
//! Prints figures; asserts nothing about time.

use std::{
    hint::black_box,
    time::{Duration, Instant},
};

use cet::{
    engine::{Engine, Settings},
    explore::{explore, Budget},
    ga::{self, GaParams, Selector},
    genotype::Population,
    plugin::{evaluate, Catalog, Origin, PluginPath, Species, STEP_DT},
    seed::{self, Stream},
};

/// Background evolution as `cet evolve` runs it: generations of 100 (its
/// own 10 s clock), evaluated in the plugin's own process on every core and
/// bred, for about five seconds. Prints generations per second.
fn generations_per_second(species: &Species) {
    let mut settings = Settings::for_species(species.manifest());
    settings.population_size = 100;
    let engine = Engine::new(1, None).expect("threads start");
    let mut pop = Population::random(species.manifest(), 100, &mut seed::rng(1, Stream::Init, 0));
    let mut generation = || {
        let evaluated = engine.evaluate(species, &mut pop, &settings);
        engine.breed(species, &mut pop, &settings, &evaluated, &[]);
    };
    let (n, secs) = measure(Duration::from_secs(5), &mut generation);
    println!(
        "  {:<12} background evolution: {:.1} generations/s (population 100, {} s clock, every core, isolated)",
        species.id(),
        n as f64 / secs,
        settings.duration
    );
}

/// Runs `f` repeatedly for about `budget` and returns (iterations, seconds).
fn measure(budget: Duration, mut f: impl FnMut()) -> (u64, f64) {
    f(); // warm-up
    let start = Instant::now();
    let mut n = 0u64;
    while start.elapsed() < budget {
        f();
        n += 1;
    }
    (n, start.elapsed().as_secs_f64())
}

fn evaluations_per_second(species: &Species, population: &Population, steps: usize) -> f64 {
    let mut i = 0usize;
    let (n, secs) = measure(Duration::from_secs(3), || {
        let ind = &population.individuals[i % population.len()];
        let terms = evaluate(species, &ind.genes, i as u64, steps, None)
            .expect("tree evaluates")
            .terms;
        black_box(terms);
        i += 1;
    });
    n as f64 / secs
}

fn step_calls_per_second(species: &Species, genes: &[f32]) -> f64 {
    let mut p = species.build(genes, 0).expect("tree builds");
    let (n, secs) = measure(Duration::from_secs(1), || {
        for _ in 0..1000 {
            p.step(STEP_DT).expect("tree steps");
        }
    });
    n as f64 * 1000.0 / secs
}

fn main() {
    let artifacts = cet_e2e::artifacts();
    let catalog = Catalog::load(&PluginPath::only(&[artifacts.plugin("species_tree")]));
    let dynamic = catalog.get("tree").expect("the tree plugin loads");
    let linked = Species::from_module(
        species_tree::species_module(),
        Origin::Static("species-tree"),
    )
    .expect("the linked tree is valid");

    let manifest = dynamic.manifest();
    let steps = Settings::for_species(manifest).steps();
    let population = Population::random(manifest, 64, &mut seed::rng(1, Stream::Init, 0));

    println!(
        "tree species, {} genes, {steps} steps of {STEP_DT:.4} s per evaluation",
        manifest.genes.len()
    );
    let d = evaluations_per_second(dynamic, &population, steps);
    let s = evaluations_per_second(&linked, &population, steps);
    println!("  evaluations/s  dynamically loaded: {d:>10.0}");
    println!(
        "  evaluations/s  statically linked:  {s:>10.0}   (dynamic/static = {:.3})",
        d / s
    );
    let genes = &population.individuals[0].genes;
    let ds = step_calls_per_second(dynamic, genes);
    let ss = step_calls_per_second(&linked, genes);
    println!(
        "  step calls     dynamically loaded: {:>8.2} ns/call",
        1e9 / ds
    );
    println!(
        "  step calls     statically linked:  {:>8.2} ns/call",
        1e9 / ss
    );

    println!("explore vs evolve, tree, 2000 evaluations on every core (in process)");
    let mut settings = Settings::for_species(manifest);
    settings.population_size = 100;
    let engine = Engine::new(1, None).expect("threads start");
    let start = Instant::now();
    let budget = Budget {
        evaluations: 2000,
        cells: 1296,
        batch: 100,
        operator: Default::default(),
        exploit: Default::default(),
    };
    explore(&engine, dynamic, &settings, budget, None, |_, _| true).expect("tree explores");
    let explore_rate = 2000.0 / start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut pop = Population::random(manifest, 100, &mut seed::rng(1, Stream::Init, 0));
    for _ in 0..20 {
        let evaluated = engine.evaluate(dynamic, &mut pop, &settings);
        engine.breed(dynamic, &mut pop, &settings, &evaluated, &[]);
    }
    let evolve_rate = 2000.0 / start.elapsed().as_secs_f64();
    println!("  evaluations/s  explore: {explore_rate:>10.0}");
    println!(
        "  evaluations/s  evolve:  {evolve_rate:>10.0}   (explore/evolve = {:.3})",
        explore_rate / evolve_rate
    );

    println!("isolation: a generation of 100 evaluated in this process vs in the plugin's own");
    let packages = ["species-tree", "species-vertebrates"];
    // Loaded before isolation is on: these species run in this process.
    let here: Vec<Catalog> = packages
        .iter()
        .map(|p| Catalog::load(&PluginPath::only(&[cet_e2e::plugin(p)])))
        .collect();
    cet::plugin::parent::enable(
        artifacts.cet.clone(),
        cet::plugin::parent::DEFAULT_MEMORY_LIMIT_MB,
    );
    for (package, here) in packages.iter().zip(&here) {
        // Loaded with isolation on: this one runs in its own process.
        let apart = Catalog::load(&PluginPath::only(&[cet_e2e::plugin(package)]));
        let rate = |species: &Species| {
            let mut settings = Settings::for_species(species.manifest());
            settings.population_size = 100;
            let population =
                Population::random(species.manifest(), 100, &mut seed::rng(1, Stream::Init, 0));
            let engine = Engine::new(1, None).expect("threads start");
            let mut pop = population.clone();
            engine.evaluate(species, &mut pop, &settings); // warm-up (starts the child)
            let (n, secs) = measure(Duration::from_secs(3), || {
                let mut pop = population.clone();
                black_box(engine.evaluate(species, &mut pop, &settings));
            });
            n as f64 * 100.0 / secs
        };
        let species = &here.species()[0];
        assert!(species.sandbox().is_none(), "loaded in this process");
        let isolated = &apart.species()[0];
        assert!(isolated.sandbox().is_some(), "loaded apart");
        let inside = rate(species);
        let outside = rate(isolated);
        println!(
            "  {:<12} evaluations/s  in process: {inside:>9.0}  isolated: {outside:>9.0}  (isolated/in process = {:.3})",
            species.id(),
            outside / inside
        );
        if species.id() == "vertebrates" {
            generations_per_second(isolated);
        }
    }

    println!("GA operators (population 100, 50 genes)");
    let mut m = phenotype_api::Manifest::new("bench", "Bench", "1");
    for g in 0..50 {
        m = m.gene(phenotype_api::GeneInfo::real(
            &format!("g{g}"),
            "G",
            0.0,
            1.0,
        ));
    }
    let mut pop = Population::random(&m, 100, &mut seed::rng(2, Stream::Init, 0));
    let params = GaParams::for_kinds(vec![phenotype_api::GeneKind::CONTINUOUS; 50], 0.1);
    let mut rng = seed::rng(3, Stream::Breed, 0);
    let (a, b) = (
        pop.individuals[0].genes.clone(),
        pop.individuals[1].genes.clone(),
    );
    let report = |name: &str, (n, secs): (u64, f64), per: f64| {
        println!("  {name:<28} {:>10.1} ns", secs * 1e9 / (n as f64 * per));
    };
    report(
        "crossover (50 genes)",
        measure(Duration::from_millis(500), || {
            black_box(ga::crossover(&a, &b, params.crossover_rate, &mut rng));
        }),
        1.0,
    );
    let mut genes = a.clone();
    report(
        "mutate (50 genes, rate 0.1)",
        measure(Duration::from_millis(500), || {
            ga::mutate(&mut genes, &params.kinds, params.mutation_rate, &mut rng);
        }),
        1.0,
    );
    let weights: Vec<f32> = (0..100).map(|i| i as f32).collect();
    let selector = Selector::new(&weights);
    report(
        "select one of 100",
        measure(Duration::from_millis(500), || {
            black_box(selector.pick(&mut rng));
        }),
        1.0,
    );
    report(
        "rank 100 scores",
        measure(Duration::from_millis(500), || {
            let scores: Vec<Option<f32>> = weights.iter().map(|w| Some(w * 0.37 % 1.0)).collect();
            black_box(ga::rank_weights(&scores));
        }),
        1.0,
    );
    report(
        "breed a generation of 100",
        measure(Duration::from_millis(500), || {
            black_box(ga::breed(&mut pop, &weights, 100, &params, &mut rng));
        }),
        1.0,
    );
}
