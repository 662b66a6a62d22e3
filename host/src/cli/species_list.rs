//! `cet species`: the loaded species and fitness plugins, as text or as
//! JSON (`--json`) for scripts.

use std::{fmt::Write as _, process::ExitCode};

use crate::plugin::{Catalog, Species};

pub(super) fn list_species(catalog: &Catalog, json: bool) -> Result<ExitCode, String> {
    let mut out = String::new();
    if json {
        let species: Vec<_> = catalog
            .species()
            .iter()
            .map(|s| {
                let m = s.manifest();
                serde_json::json!({
                    "id": m.id.as_str(),
                    "name": m.name.as_str(),
                    "version": m.version.as_str(),
                    "genes": m.genes.iter().map(gene_json).collect::<Vec<_>>(),
                    "fitness": m.fitness.iter().map(|f| f.id.as_str()).collect::<Vec<_>>(),
                    "capabilities": capability_names(s),
                    "descriptors": m.descriptors.iter().map(|d| serde_json::json!({
                        "id": d.id.as_str(),
                        "label": d.label.as_str(),
                        "doc": d.doc.as_str(),
                    })).collect::<Vec<_>>(),
                    "notes": s.notes(),
                    "path": s.origin().to_string(),
                    "may_read": may_read(s),
                })
            })
            .collect();
        let errors: Vec<_> = catalog
            .errors()
            .iter()
            .map(|e| {
                serde_json::json!({
                    "path": e.path.display().to_string(),
                    "kind": format!("{:?}", e.kind),
                    "reason": e.reason,
                })
            })
            .collect();
        let fitness: Vec<_> = catalog
            .fitness_plugins()
            .iter()
            .map(|p| {
                let m = p.manifest();
                serde_json::json!({
                    "id": m.id.as_str(),
                    "name": m.name.as_str(),
                    "version": m.version.as_str(),
                    "functions": m.functions.iter().map(|f| f.id.as_str()).collect::<Vec<_>>(),
                    "settings": m.settings.iter().map(|s| serde_json::json!({
                        "id": s.id.as_str(),
                        "default": s.default.as_str(),
                        "doc": s.doc.as_str(),
                    })).collect::<Vec<_>>(),
                    "applies_to": catalog.applied_to(p.id()),
                    "not_applied": catalog.unapplied().iter()
                        .filter(|(id, _, _)| id == p.id())
                        .map(|(_, s, why)| serde_json::json!({ "species": s, "reason": why }))
                        .collect::<Vec<_>>(),
                    "path": p.origin().display().to_string(),
                })
            })
            .collect();
        let doc = serde_json::json!({
            "species": species,
            "fitness_plugins": fitness,
            "errors": errors,
            "jail": crate::plugin::parent::jail_summary(),
        });
        out = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())? + "\n";
    } else {
        for s in catalog.species() {
            let m = s.manifest();
            let fitness: Vec<&str> = m.fitness.iter().map(|f| f.id.as_str()).collect();
            let _ = writeln!(
                out,
                "{:<16} {:<38} {:<8} {:>2} genes  fitness: {}",
                m.id.as_str(),
                m.name.as_str(),
                m.version.as_str(),
                m.genes.len(),
                if fitness.is_empty() {
                    "-".to_owned()
                } else {
                    fitness.join(", ")
                }
            );
        }
        if catalog.species().is_empty() {
            out.push_str("no species loaded\n");
        }
        for s in catalog.species() {
            let extra = may_read(s);
            if extra.len() > 1 {
                let _ = writeln!(out, "  {} may also read {}", s.id(), extra[1..].join(", "));
            }
        }
        for p in catalog.fitness_plugins() {
            let m = p.manifest();
            let ids: Vec<&str> = m.functions.iter().map(|f| f.id.as_str()).collect();
            let applies = catalog.applied_to(p.id());
            let _ = writeln!(
                out,
                "fitness plugin {:<16} {:<24} {:<8} functions: {}; applies to: {}",
                m.id.as_str(),
                m.name.as_str(),
                m.version.as_str(),
                ids.join(", "),
                if applies.is_empty() {
                    "no loaded species".to_owned()
                } else {
                    applies.join(", ")
                }
            );
            for s in m.settings.iter() {
                let _ = writeln!(
                    out,
                    "  setting {}.{} (default {:?}): {}",
                    m.id,
                    s.id,
                    s.default.as_str(),
                    s.doc
                );
            }
        }
        for s in catalog.species() {
            for n in s.notes() {
                let _ = writeln!(out, "note: {}: {n}", s.id());
            }
        }
        for e in catalog.errors() {
            let _ = writeln!(out, "{}: {e}", if e.is_note() { "note" } else { "error" });
        }
        let reach = if crate::plugin::parent::isolation().is_some_and(|i| i.jail_layers().files) {
            "; each plugin may read its own file, the system's libraries and what is listed \
             above, and write only a scratch folder of its own"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "jail: {}{reach}",
            crate::plugin::parent::jail_summary()
        );
    }
    print!("{out}");
    Ok(if catalog.species().is_empty() {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// What species `s`'s processes may read besides the system's libraries:
/// its file, then its data folder, if it declares one, and the files named
/// in the settings of the fitness plugins attached to it.
fn may_read(s: &Species) -> Vec<String> {
    let mut read = vec![s.origin().to_string()];
    if let crate::plugin::Origin::File(file) = s.origin() {
        if let Some(data) = crate::plugin::jail::data_folder(file, s.manifest()) {
            read.push(format!("its data folder {}", data.display()));
        }
    }
    for a in s.fitness_plugins() {
        for (id, value) in &a.settings {
            if !value.trim().is_empty() && std::path::Path::new(value.trim()).is_file() {
                read.push(format!("{value} (named by {}.{id})", a.plugin.id()));
            }
        }
    }
    read
}

/// A gene as `cet species --json` lists it.
pub(super) fn gene_json(g: &phenotype_api::GeneInfo) -> serde_json::Value {
    // The shortest decimal that reads back as the declared f32 (0.8, not the
    // f64 widening 0.800000011920929).
    let number = |v: f32| v.to_string().parse::<f64>().unwrap_or(f64::from(v));
    let mut v = serde_json::json!({
        "id": g.id.as_str(),
        "label": g.label.as_str(),
        "doc": g.doc.as_str(),
        "kind": g.known_kind().name().unwrap_or("continuous"),
        "min": number(g.min),
        "max": number(g.max),
        "unit": g.unit.as_str(),
    });
    if !g.choices.is_empty() {
        v["choices"] = g.choices.iter().map(|c| c.as_str()).collect();
    }
    v
}

/// The capabilities a species declares, as lowercase words.
pub(super) fn capability_names(s: &Species) -> Vec<&'static str> {
    use phenotype_api::Capabilities;
    [
        (Capabilities::HEAD, "head"),
        (Capabilities::SKELETON, "skeleton"),
        (Capabilities::DESCRIPTORS, "descriptors"),
        (Capabilities::DATA_FOLDER, "data-folder"),
    ]
    .into_iter()
    .filter(|(c, _)| s.has(*c))
    .map(|(_, name)| name)
    .collect()
}
