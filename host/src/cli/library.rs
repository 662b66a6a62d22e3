//! `cet library`: publish a character to the team library, browse the
//! team's, pull one into a genotype file, follow lineages across people,
//! rate, retract, copy a solo library onto the team server, and export an
//! entry.

use std::{
    fmt::Write as _,
    path::{Path, PathBuf},
    process::ExitCode,
    sync::Arc,
};

use clap::{Args, Subcommand};

use super::find_species;
use crate::{
    genotype::Population,
    library::{Entry, Filter, Library, Location, NewEntry, Thumbnail},
    plugin::{Catalog, Species},
    sharing::{self, Publication, Words},
};

/// Options of `cet library`.
#[derive(Debug, Args)]
pub struct LibraryArgs {
    /// The library: a SQLite file, or a PostgreSQL server
    /// (`postgres://user:password@host/db`) [default: CET_LIBRARY, else
    /// $XDG_DATA_HOME/cet/library.sqlite].
    #[arg(long, global = true, value_name = "PATH|URL")]
    pub library: Option<String>,
    /// Who you are in the library [default: your OS user name].
    #[arg(long, global = true)]
    pub author: Option<String>,
    /// What to do.
    #[command(subcommand)]
    pub command: LibraryCommand,
}

/// The library's subcommands.
#[derive(Debug, Subcommand)]
pub enum LibraryCommand {
    /// Publish one individual of a genotype file as an entry.
    Publish {
        /// The species id.
        #[arg(long)]
        species: String,
        /// The genotype file the individual is in.
        #[arg(long, value_name = "FILE")]
        init: PathBuf,
        /// Which individual: its place counting from 0, or `best`.
        #[arg(long, default_value = "best", value_name = "N|best")]
        individual: String,
        /// The entry's title.
        #[arg(long)]
        title: String,
        /// A tag (repeatable).
        #[arg(long = "tag")]
        tags: Vec<String>,
        /// Notes.
        #[arg(long, default_value = "")]
        notes: String,
        /// The entry it was branched from.
        #[arg(long, value_name = "ENTRY")]
        parent: Option<String>,
        /// The run seed the file's individuals were evaluated with (for an
        /// individual without a seed of its own).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Seconds of the clock it is scored over [default: the species'].
        #[arg(long)]
        duration: Option<f32>,
        /// The gesture it was scored against.
        #[arg(long, value_name = "FILE")]
        gesture: Option<PathBuf>,
        /// A thumbnail to use (GIF, APNG or PNG) instead of rendering one.
        #[arg(long, value_name = "FILE")]
        thumbnail: Option<PathBuf>,
    },
    /// List the entries, newest first.
    List {
        /// Only this species.
        #[arg(long)]
        species: Option<String>,
        /// Only entries with this tag.
        #[arg(long)]
        tag: Option<String>,
        /// Only this author's (as given to `--author` when publishing).
        #[arg(long = "by", value_name = "AUTHOR")]
        by: Option<String>,
        /// Retracted entries too.
        #[arg(long)]
        all: bool,
        /// As JSON.
        #[arg(long)]
        json: bool,
    },
    /// Show one entry.
    Show {
        /// Its id (or the start of it).
        entry: String,
    },
    /// Write an entry as a genotype file that `evolve --init` and the window
    /// load (added to the file if it holds the same species), after checking
    /// that it scores here as it did when published.
    Pull {
        /// Its id (or the start of it).
        entry: String,
        /// The genotype file.
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
        /// Refuse unless the entry is of this species.
        #[arg(long)]
        species: Option<String>,
    },
    /// Show an entry's lineage across the library: what it was branched
    /// from and what was branched from it, with authors.
    Lineage {
        /// Its id (or the start of it).
        entry: String,
    },
    /// Rate an entry, 1 to 5 stars (one rating per member; rating again
    /// changes yours).
    Rate {
        /// Its id (or the start of it).
        entry: String,
        /// 1 to 5.
        stars: u8,
    },
    /// Hide your entry from listings (it stays, and lineages through it
    /// still show it).
    Retract {
        /// Its id (or the start of it).
        entry: String,
    },
    /// Copy every entry of one library into another (a solo SQLite library
    /// onto the team server), ids, lineage and ratings kept.
    Copy {
        /// The library to copy from.
        #[arg(long, value_name = "PATH|URL")]
        from: String,
        /// The library to copy into.
        #[arg(long, value_name = "PATH|URL")]
        to: String,
    },
    /// Export an entry as `cet export` does.
    Export {
        /// Its id (or the start of it).
        entry: String,
        /// The export's options (as `cet export`'s, without --species,
        /// --init, --individual, --seed and --gesture).
        #[command(flatten)]
        options: super::export::OutputOptions,
    },
}

fn open(location: &Location) -> Result<Library, String> {
    Library::open(location).map_err(|e| e.to_string())
}

/// Runs `cet library`; plugins are loaded only by the subcommands that need
/// them (`load`).
pub(super) fn library(
    args: &LibraryArgs,
    load: impl FnOnce() -> Result<Catalog, String>,
) -> Result<ExitCode, String> {
    let location = Location::chosen(args.library.as_deref());
    let me = sharing::member(args.author.as_deref());
    match &args.command {
        LibraryCommand::Publish {
            species,
            init,
            individual,
            title,
            tags,
            notes,
            parent,
            seed,
            duration,
            gesture,
            thumbnail,
        } => {
            let catalog = load()?;
            let species = find_species(&catalog, species)?;
            let mut lib = open(&location)?;
            let new = prepare(
                &species,
                &Publishing {
                    init,
                    individual,
                    seed: *seed,
                    duration: *duration,
                    gesture: gesture.as_deref(),
                    thumbnail: thumbnail.as_deref(),
                },
                Words {
                    title: title.clone(),
                    author: me,
                    tags: tags.clone(),
                    notes: notes.clone(),
                    parent: parent.clone(),
                },
            )?;
            let entry = lib.publish(new).map_err(|e| e.to_string())?;
            println!(
                "published {} \"{}\" ({} by {}) to {}",
                entry.short_id(),
                entry.title,
                entry.species,
                entry.author,
                lib.describe()
            );
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::List {
            species,
            tag,
            by,
            all,
            json,
        } => {
            let mut lib = open(&location)?;
            let entries = lib
                .list(&Filter {
                    species: species.clone(),
                    tag: tag.clone(),
                    author: by.clone(),
                    retracted: *all,
                })
                .map_err(|e| e.to_string())?;
            // Which species this cet has: an entry of one it lacks is
            // listed as unavailable, never dropped.
            let here: Vec<String> = load()
                .map(|c| c.species().iter().map(|s| s.id().to_owned()).collect())
                .unwrap_or_default();
            if *json {
                let list: Vec<serde_json::Value> = entries
                    .iter()
                    .map(|e| {
                        let mut v = entry_json(e);
                        v["available"] = serde_json::json!(here.contains(&e.species));
                        v
                    })
                    .collect();
                println!(
                    "{}",
                    serde_json::to_string_pretty(&list).map_err(|e| e.to_string())?
                );
            } else {
                for e in &entries {
                    println!(
                        "{}  {:<24} {:<14} {:<10} {}  {}{}{}",
                        e.short_id(),
                        e.title,
                        e.species,
                        e.author,
                        sharing::stars(e),
                        e.tags.join(", "),
                        if e.retracted { "  (retracted)" } else { "" },
                        if here.contains(&e.species) {
                            ""
                        } else {
                            "  (unavailable: no such species loaded here)"
                        }
                    );
                }
                if entries.is_empty() {
                    println!("no entries in {}", lib.describe());
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::Show { entry } => {
            let mut lib = open(&location)?;
            let e = lib.find(entry).map_err(|e| e.to_string())?;
            print!("{}", describe(&e));
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::Pull {
            entry,
            out,
            species,
        } => {
            let mut lib = open(&location)?;
            let e = lib.find(entry).map_err(|e| e.to_string())?;
            if let Some(wanted) = species.as_deref().filter(|w| *w != e.species) {
                return Err(format!(
                    "entry {} is a `{}`, not a `{wanted}`: nothing written",
                    e.short_id(),
                    e.species
                ));
            }
            let catalog = load()?;
            let species = find_species(&catalog, &e.species)
                .map_err(|err| format!("entry {} cannot be pulled here: {err}", e.short_id()))?;
            let replay = sharing::check_replay(&species, &e)?.message;
            let added = write_pulled(&species, &e, out)?;
            eprintln!("{replay}");
            println!(
                "pulled {} \"{}\" into {} (individual {added})",
                e.short_id(),
                e.title,
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::Lineage { entry } => {
            let mut lib = open(&location)?;
            let line = lib.lineage(entry).map_err(|e| e.to_string())?;
            let base = line.first().map_or(0, |(d, _)| *d);
            for (depth, e) in &line {
                println!(
                    "{}{} \"{}\" by {}{}{}",
                    "  ".repeat((depth - base) as usize),
                    e.short_id(),
                    e.title,
                    e.author,
                    if *depth == 0 { "  <- this entry" } else { "" },
                    if e.retracted { "  (retracted)" } else { "" }
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::Rate { entry, stars: n } => {
            let mut lib = open(&location)?;
            let e = lib.rate(entry, &me, *n).map_err(|e| e.to_string())?;
            println!(
                "rated {} {n} stars as {me}: now {}",
                e.short_id(),
                sharing::stars(&e)
            );
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::Retract { entry } => {
            let mut lib = open(&location)?;
            let e = lib.retract(entry, &me).map_err(|e| e.to_string())?;
            println!("retracted {} \"{}\"", e.short_id(), e.title);
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::Copy { from, to } => {
            let mut source = open(&Location::parse(from))?;
            let mut target = open(&Location::parse(to))?;
            let (copied, there) = source.copy_into(&mut target).map_err(|e| e.to_string())?;
            println!(
                "copied {copied} entries from {} to {} ({there} were there already)",
                source.describe(),
                target.describe()
            );
            Ok(ExitCode::SUCCESS)
        }
        LibraryCommand::Export { entry, options } => {
            let mut lib = open(&location)?;
            let e = lib.find(entry).map_err(|e| e.to_string())?;
            let catalog = load()?;
            let species = find_species(&catalog, &e.species)?;
            let folder = tempfile::tempdir().map_err(|e| e.to_string())?;
            let init = folder.path().join("entry.toml");
            write_pulled(&species, &e, &init)?;
            let gesture = match &e.record.replay.gesture {
                Some(text) => {
                    let file = folder.path().join("gesture.toml");
                    std::fs::write(&file, text).map_err(|e| e.to_string())?;
                    Some(file)
                }
                None => None,
            };
            super::export::export(
                &catalog,
                &super::ExportArgs {
                    species: e.species.clone(),
                    init: Some(init),
                    seed: 0,
                    individual: "0".into(),
                    gesture,
                    output: options.clone(),
                },
            )
        }
    }
}

/// What `publish` takes from the command line besides the entry's words.
struct Publishing<'a> {
    init: &'a Path,
    individual: &'a str,
    seed: u64,
    duration: Option<f32>,
    gesture: Option<&'a Path>,
    thumbnail: Option<&'a Path>,
}

/// The entry for individual `p.individual` of `p.init`: evaluated here,
/// as the replay check will.
fn prepare(species: &Arc<Species>, p: &Publishing<'_>, words: Words) -> Result<NewEntry, String> {
    let manifest = species.manifest();
    let (population, index) =
        super::export::select_individual(manifest, Some(p.init), p.individual, p.seed)?;
    let ind = &population.individuals[index];
    let seed = ind
        .seed
        .unwrap_or_else(|| crate::engine::phenotype_seed(p.seed, population.generation, index));
    let gesture = match p.gesture {
        Some(file) => Some(
            std::fs::read_to_string(file)
                .map_err(|e| format!("{}: cannot read the gesture: {e}", file.display()))?,
        ),
        None => None,
    };
    let thumbnail = match p.thumbnail {
        Some(file) => {
            let bytes = std::fs::read(file)
                .map_err(|e| format!("{}: cannot read the thumbnail: {e}", file.display()))?;
            let format = file
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("")
                .to_ascii_lowercase();
            let thumb = Thumbnail { format, bytes };
            thumb
                .validate()
                .map_err(|e| format!("{}: {e}", file.display()))?;
            Some(thumb)
        }
        None => None,
    };
    let duration = p.duration.unwrap_or(manifest.default_duration);
    sharing::check_clock(duration).map_err(|e| format!("--duration: {e}"))?;
    sharing::new_entry(
        &Publication {
            species: Arc::clone(species),
            individual: ind.clone(),
            seed,
            duration,
            weights: weights(species, &population),
            gesture,
            thumbnail,
        },
        words,
    )
}

/// The weights the population file records, else the species' defaults.
fn weights(species: &Species, population: &Population) -> Vec<(String, f32)> {
    let m = species.manifest();
    m.fitness
        .iter()
        .map(|f| {
            let w = population
                .weights
                .iter()
                .find(|t| t.term == f.id.as_str())
                .map_or(f.default_weight, |t| t.weight);
            (f.id.to_string(), w)
        })
        .collect()
}

/// Writes `e` as an individual into the genotype file `out`: a new file,
/// or added to one of the same species. Returns its place.
fn write_pulled(species: &Species, e: &Entry, out: &Path) -> Result<usize, String> {
    let manifest = species.manifest();
    let individual =
        sharing::individual_of(species, e).map_err(|err| format!("{err}: nothing written"))?;
    let mut population = if out.exists() {
        let p = Population::load(out, manifest).map_err(|err| {
            format!(
                "{err}: nothing written (pull into a new file, or one of `{}`)",
                e.species
            )
        })?;
        if p.species != e.species {
            return Err(format!(
                "{} holds `{}`, not `{}`: nothing written",
                out.display(),
                p.species,
                e.species
            ));
        }
        p
    } else {
        Population {
            species: e.species.clone(),
            species_version: manifest.version.to_string(),
            gene_ids: e.record.gene_ids.clone(),
            generation: individual.generation,
            individuals: Vec::new(),
            next_id: 0,
            weights: Vec::new(),
        }
    };
    let mut individual = individual;
    if population.individuals.iter().any(|i| i.id == individual.id) {
        individual.id = population.fresh_id();
    }
    population.next_id = population.next_id.max(individual.id + 1);
    population.individuals.push(individual);
    population.save(out).map_err(|e| e.to_string())?;
    Ok(population.individuals.len() - 1)
}

fn entry_json(e: &Entry) -> serde_json::Value {
    serde_json::json!({
        "id": e.id,
        "title": e.title,
        "author": e.author,
        "species": e.species,
        "species_version": e.species_version,
        "plugin_hash": e.plugin_hash,
        "tags": e.tags,
        "notes": e.notes,
        "created_ms": e.created_ms,
        "parent": e.parent,
        "retracted": e.retracted,
        "rating": e.mean_rating(),
        "ratings": e.ratings.len(),
        "lineage": { "id": e.record.lineage.id, "generation": e.record.lineage.generation,
                     "parents": e.record.lineage.parents },
        "terms": e.record.replay.terms,
    })
}

fn describe(e: &Entry) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{} \"{}\"", e.id, e.title);
    let _ = writeln!(s, "  by {}, {} ms since 1970", e.author, e.created_ms);
    let _ = writeln!(
        s,
        "  species {} {} (plugin sha256 {})",
        e.species, e.species_version, e.plugin_hash
    );
    if let Some(p) = &e.parent {
        let _ = writeln!(s, "  branched from {}", &p[..8.min(p.len())]);
    }
    let _ = writeln!(
        s,
        "  tags: {}",
        if e.tags.is_empty() {
            "-".into()
        } else {
            e.tags.join(", ")
        }
    );
    if !e.notes.is_empty() {
        let _ = writeln!(s, "  notes: {}", e.notes);
    }
    let _ = writeln!(s, "  rating: {}", sharing::stars(e));
    let l = &e.record.lineage;
    let _ = writeln!(
        s,
        "  in its session: individual {} of generation {}, parents {:?}",
        l.id, l.generation, l.parents
    );
    let r = &e.record.replay;
    let _ = writeln!(
        s,
        "  scored over {} s, seed {:#x}{}: {}",
        r.duration,
        r.seed,
        if r.gesture.is_some() {
            ", with a gesture"
        } else {
            ""
        },
        r.terms
            .iter()
            .map(|(id, v)| format!("{id} {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "  thumbnail: {} bytes of {}{}",
        e.thumbnail.bytes.len(),
        e.thumbnail.format,
        if e.retracted {
            "\n  retracted by its author"
        } else {
            ""
        }
    );
    s
}
