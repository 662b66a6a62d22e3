//! `cet check-plugin`: the verdict on a species or fitness plugin file,
//! checked in a watched child process unless `--in-process`.

use std::{path::Path, process::ExitCode, sync::Arc};

use super::species_list::capability_names;
use crate::{check, plugin::Catalog};

/// `cet check-plugin` with isolation: the checks run in a child `cet
/// check-plugin --in-process`, watched. It reports each genome as it starts;
/// a child that crashes, exits or hangs on one is stopped and the fault is
/// reported with the genome it was checking.
pub(super) fn check_plugin_isolated(
    isolation: &crate::plugin::parent::Isolation,
    path: &Path,
    seed: u64,
    deadline: Option<f32>,
    plugins: &crate::plugin::PluginPath,
) -> Result<ExitCode, String> {
    use crate::plugin::parent::probe::Probed;
    use std::io::BufRead;
    // Loading is checked first, in a probe with its own deadline.
    let probed = crate::plugin::parent::probe::probe(isolation, path).map_err(|e| e.to_string())?;
    let deadline = match deadline {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(d) => {
            return Err(format!(
                "--deadline {d} must be a positive number of seconds"
            ))
        }
        None => match probed {
            Probed::Species(manifest, _) => 5.0 + 2.0 * manifest.default_duration,
            // Each genome runs on a species' default duration, 10 s at most
            // among the shipped ones.
            Probed::Fitness(_) => 60.0,
        },
    };
    // The checker loads the plugin (and, for a fitness plugin, the species)
    // in its own process: jailed like every plugin host, to reading the
    // plugin folders and writing a scratch folder. The folders are passed
    // explicitly, since its environment is cleared.
    let layers = isolation.jail_layers();
    if layers != crate::plugin::jail::Layers::ALL {
        eprintln!("cet: warning: {}", isolation.jail_summary());
    }
    let scratch = tempfile::Builder::new()
        .prefix("cet-scratch-")
        .tempdir()
        .map_err(|e| format!("cannot make the checker's scratch folder: {e}"))?;
    let mut read = vec![path.to_path_buf()];
    let mut forward: Vec<std::ffi::OsString> = vec!["--plugins-only".into()];
    for (entry, _) in plugins.entries() {
        read.push(entry.to_path_buf());
        forward.push("--plugins".into());
        forward.push(entry.into());
    }
    let plan = crate::plugin::jail::Plan {
        layers,
        read,
        scratch: Some(scratch.path().to_path_buf()),
    };
    let mut command = std::process::Command::new(&isolation.binary);
    command
        .args(&forward)
        .args(["--in-process", "check-plugin"])
        .arg(path)
        .args(["--seed", &seed.to_string()])
        .args(plan.args());
    if !layers.is_none() {
        command
            .env_clear()
            .envs(crate::plugin::jail::child_environment(
                plan.scratch.as_deref(),
            ));
    }
    let mut child = command
        .env(check::PROGRESS_VAR, "1")
        .stdout(std::process::Stdio::inherit())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the checker: {e}"))?;
    let Some(stderr) = child.stderr.take() else {
        let _ = child.kill();
        return Err("no pipe to the checker".into());
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let mut checking = "loading".to_owned();
    let mut last_error = None;
    let mut stopped_on = None;
    let limit = std::time::Duration::from_secs_f32(deadline);
    loop {
        match rx.recv_timeout(limit) {
            Ok(line) => match line.strip_prefix(check::PROGRESS_PREFIX) {
                Some(genome) => checking = genome.to_owned(),
                None if line.starts_with(crate::plugin::jail::ECHO_PREFIX) => {
                    match crate::plugin::jail::parse_echo(&line) {
                        Some((call, true)) => eprintln!(
                            "cet: warning: {}",
                            crate::plugin::jail::notices::Refusal {
                                file: path.to_path_buf(),
                                call
                            }
                            .sentence()
                        ),
                        Some((call, false)) => stopped_on = Some(call),
                        None => {}
                    }
                }
                None => {
                    // The checker's own verdict: keep it for the end.
                    match line.strip_prefix("cet: error: ") {
                        Some(error) => last_error = Some(error.to_owned()),
                        None => eprintln!("{line}"),
                    }
                }
            },
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "{}: did not finish checking {checking} within {deadline} s (an endless \
                     loop?): stopped",
                    path.display()
                ));
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let status = child.wait().map_err(|e| format!("the checker: {e}"))?;
    if status.success() {
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(call) = stopped_on {
        return Err(format!(
            "{}: the plugin {}; its process was stopped while checking {checking}",
            path.display(),
            crate::plugin::jail::tried(call)
        ));
    }
    if let Some(error) = last_error {
        return Err(error);
    }
    Err(format!(
        "{}: the plugin {} while checking {checking}",
        path.display(),
        crate::plugin::parent::describe_exit(status)
    ))
}

pub(super) fn check_plugin(path: &Path, seed: u64, catalog: &Catalog) -> Result<ExitCode, String> {
    if let crate::plugin::Plugin::Fitness(plugin) =
        crate::plugin::open_plugin(path).map_err(|e| e.to_string())?
    {
        return check_fitness_plugin(path, Arc::new(plugin), seed, catalog);
    }
    let report = check::check_plugin(path, seed)?;
    let m = report.species.manifest();
    println!(
        "{}: species `{}` ({} {}), {} genes, {} fitness functions, {} s evaluations",
        path.display(),
        m.id,
        m.name,
        m.version,
        m.genes.len(),
        m.fitness.len(),
        m.default_duration
    );
    let caps = capability_names(&report.species);
    if !caps.is_empty() {
        println!("capabilities: {}", caps.join(", "));
    }
    for n in report.species.notes() {
        println!("note: {n}");
    }
    let mut ids: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
    let terms = ids.len();
    ids.extend(m.descriptors.iter().map(|d| d.id.as_str()));
    println!("{:<18} {}", "genome", ids.join("  "));
    for t in &report.trials {
        match &t.result {
            Ok(values) => {
                let cells: Vec<String> = values
                    .iter()
                    .chain(&t.descriptors)
                    .zip(&ids)
                    .map(|(v, id)| format!("{v:>width$.4}", width = id.len().max(8)))
                    .collect();
                println!("{:<18} {}", t.label, cells.join("  "));
            }
            Err(f) => println!("{:<18} FAULT: {f}", t.label),
        }
    }
    if !m.descriptors.is_empty() {
        println!("(the first {terms} columns are fitness terms, the rest behaviour descriptors)");
    }
    let faults = report.faults().count();
    // Dropping was checked too: every phenotype above was dropped.
    if let Some(dropped) = report.species.drop_panics().filter(|&n| n > 0) {
        return Err(format!(
            "{}: species `{}`: {dropped} of its phenotypes panicked while being dropped (in \
             Drop); the tool survives it, but what they held leaks and the panic is hidden \
             from the user: make Drop infallible",
            path.display(),
            m.id
        ));
    }
    if let Some((label, frame)) = report
        .trials
        .iter()
        .find_map(|t| t.nondeterministic_frame.map(|f| (&t.label, f)))
    {
        return Err(format!(
            "{}: species `{}` is not deterministic: frame {frame} differs between two runs \
             with the same genes and seed ({label}); every random choice must come from \
             build's seed, with no global state or clocks",
            path.display(),
            m.id
        ));
    }
    if faults == 0 {
        println!(
            "ok: {} phenotypes built, run and checked",
            report.trials.len()
        );
        Ok(ExitCode::SUCCESS)
    } else {
        let (label, first) = report
            .faults()
            .next()
            .map(|(l, f)| (l.to_owned(), f.to_string()))
            .unwrap_or_default();
        Err(format!(
            "{}: {faults} of {} phenotypes faulted; first, on {label}: {first}",
            path.display(),
            report.trials.len()
        ))
    }
}

/// `cet check-plugin` of a fitness plugin: its terms on every loaded
/// species it applies to, every genome run twice and compared.
pub(super) fn check_fitness_plugin(
    path: &Path,
    plugin: Arc<crate::plugin::FitnessPlugin>,
    seed: u64,
    catalog: &Catalog,
) -> Result<ExitCode, String> {
    let m = plugin.manifest();
    let ids: Vec<&str> = m.functions.iter().map(|f| f.id.as_str()).collect();
    println!(
        "{}: fitness plugin `{}` ({} {}), functions: {}",
        path.display(),
        m.id,
        m.name,
        m.version,
        ids.join(", ")
    );
    let report = check::check_fitness(Arc::clone(&plugin), catalog.species(), seed);
    for (species, why) in &report.unapplied {
        println!("{species:<16} does not apply: {why}");
    }
    if report.checked.is_empty() {
        return Err(format!(
            "{}: fitness plugin `{}` applies to none of the {} loaded species{}",
            path.display(),
            m.id,
            catalog.species().len(),
            report
                .unapplied
                .first()
                .map(|(s, why)| format!(" ({s}: {why})"))
                .unwrap_or_default()
        ));
    }
    let mut faults = 0;
    for (species, trials) in &report.checked {
        let own = species.own_fitness_count();
        let mut lo = vec![f32::INFINITY; ids.len()];
        let mut hi = vec![f32::NEG_INFINITY; ids.len()];
        for t in trials {
            match &t.result {
                Ok(values) => {
                    for (k, v) in values[own..].iter().enumerate() {
                        lo[k] = lo[k].min(*v);
                        hi[k] = hi[k].max(*v);
                    }
                }
                Err(f) => {
                    faults += 1;
                    println!("{:<16} FAULT on {}: {f}", species.id(), t.label);
                }
            }
            if let Some(frame) = t.nondeterministic_frame {
                return Err(format!(
                    "{}: fitness plugin `{}` is not deterministic on `{}`: frame {frame}                      differs between two runs of {} with the same genes and seed",
                    path.display(),
                    m.id,
                    species.id(),
                    t.label
                ));
            }
        }
        let ranges: Vec<String> = ids
            .iter()
            .enumerate()
            .filter(|(k, _)| lo[*k] <= hi[*k])
            .map(|(k, id)| format!("{id} {:.4}..{:.4}", lo[k], hi[k]))
            .collect();
        println!(
            "{:<16} {} genomes: {}",
            species.id(),
            trials.len(),
            ranges.join(", ")
        );
    }
    if faults == 0 {
        println!("ok: checked on {} species", report.checked.len());
        Ok(ExitCode::SUCCESS)
    } else {
        Err(format!(
            "{}: fitness plugin `{}` faulted on {faults} phenotypes (see above)",
            path.display(),
            m.id
        ))
    }
}
