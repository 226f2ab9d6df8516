//! `glint bench paper`: the paper's cost claims, measured (glint::paper), as JSON or a
//! table, and with `--doc` docs/paper-reproduction.md with the images beside it.

use anyhow::Result;
use glint::paper::{markdown, reproduce, PaperSettings};
use std::path::PathBuf;

/// Options of `glint bench paper` (clap arguments in mod.rs).
pub struct PaperArgs {
    pub json: bool,
    pub cases: Option<PathBuf>,
    pub only: String,
    pub probe_size: usize,
    pub pixels: usize,
    pub max_spp: u32,
    pub repeats: usize,
    pub doc: Option<PathBuf>,
    pub quiet: bool,
}

pub fn bench_paper(a: PaperArgs) -> Result<()> {
    let cases = a.cases.unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/references/cases.json"
        ))
    });
    // The document's images live in images/paper/ beside it.
    let images = a.doc.as_ref().map(|d| {
        d.parent()
            .unwrap_or(std::path::Path::new("."))
            .join("images/paper")
    });
    let settings = PaperSettings {
        cases,
        only: a.only.split(',').map(|s| s.trim().to_string()).collect(),
        map: PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/venice_sunset_1k.hdr"
        )),
        probe_size: a.probe_size,
        pixels: a.pixels,
        max_spp: a.max_spp,
        repeats: a.repeats.max(1),
        images,
    };
    let quiet = a.quiet || a.json;
    let report = reproduce(&settings, &|s| {
        if !quiet {
            eprintln!("{s}…");
        }
    })?;
    if let Some(doc) = &a.doc {
        let command = format!(
            "glint bench paper --doc {} --only {} --probe-size {} --pixels {} --spp-limit {} --repeats {}",
            doc.display(),
            a.only,
            a.probe_size,
            a.pixels,
            a.max_spp,
            a.repeats
        );
        let text = markdown(&report, Some("images/paper"), &command);
        glint_core::encode::write_atomic(doc, text.as_bytes())?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", markdown(&report, None, "glint bench paper"));
    }
    Ok(())
}
