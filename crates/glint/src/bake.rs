//! Baking maps into bundles for a target engine, one map or many: the library side of
//! `glint bake`. Each map's bundle is written into a temporary sibling folder and renamed
//! into place, so an interrupted or failed bake never leaves a partial bundle and leaves a
//! previous bundle of the same name intact. A batch bakes the maps one after the other
//! (each stage uses every core), reports each map's failure without stopping the rest.

use crate::core::encode::temporaries::Temporary;
use crate::core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use crate::core::ibl::bundle::{
    bake_bundle, write_bundle, BakeBackend, BundleSettings, FileSink, FolderFiles, SourceInfo,
    WriteSettings,
};
use crate::core::lights::{extract_lights, ExtractSettings, LightsJson};
use crate::{Error, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};
use web_time::Instant;

/// What to bake and how to write it (every map of a batch alike).
#[derive(Clone, Copy, Debug)]
pub struct BakeSettings {
    /// The bake: sizes, samples, model, target.
    pub bundle: BundleSettings,
    /// File format and previews.
    pub write: WriteSettings,
    /// Layout of the inputs (None: detected per file).
    pub layout: Option<Layout>,
    /// Lat-long row placement of the inputs.
    pub rows: LatLongRows,
    /// Extract concentrated lights first: the bundle holds the residual map and
    /// lights.json the lights (docs/realtime.md, "Extracted lights").
    pub extract: Option<ExtractSettings>,
}

/// The outcome of one map.
#[derive(Clone, Debug, Serialize)]
pub struct MapReport {
    /// The input map.
    pub input: PathBuf,
    /// The bundle's folder.
    pub output: PathBuf,
    /// The error, one line, if the map failed.
    pub error: Option<String>,
    /// Texels that were NaN, infinite or negative (set to 0).
    pub invalid_texels: usize,
    /// Wall-clock milliseconds for the map, decode included.
    pub total_ms: f64,
    /// Files written.
    pub files: Vec<&'static str>,
}

/// The maps named by `inputs`: files as given, folders replaced by their .hdr, .exr and
/// .pfm files (sorted by name, not recursive).
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut maps = vec![];
    for p in inputs {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| Error::io(p, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && crate::scene::builtin::is_environment_file(f))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(Error::Invalid(format!(
                    "{}: no .hdr, .exr or .pfm maps in this folder",
                    p.display()
                )));
            }
            maps.extend(found);
        } else {
            maps.push(p.clone());
        }
    }
    Ok(maps)
}

/// The bundle folder of `map` in a batch written to `out`: `out/<file stem>`.
pub fn batch_folder(out: &Path, map: &Path) -> PathBuf {
    out.join(map.file_stem().unwrap_or(map.as_os_str()))
}

/// Bakes `input` into the bundle folder `output` (replaced atomically when it exists).
/// `stage` is told each stage's name; `backend` replaces the CPU's SH projection and
/// prefilter.
pub fn bake_map(
    input: &Path,
    output: &Path,
    settings: &BakeSettings,
    backend: Option<&dyn BakeBackend>,
    stage: &dyn Fn(&str),
) -> Result<MapReport> {
    let started = Instant::now();
    settings.bundle.check()?;
    let (files, invalid_texels) = write_folder_atomically(output, |dir| {
        bake_into(input, &mut FolderFiles(dir), settings, backend, stage)
    })?;
    Ok(MapReport {
        input: input.to_path_buf(),
        output: output.to_path_buf(),
        error: None,
        invalid_texels,
        total_ms: started.elapsed().as_secs_f64() * 1e3,
        files,
    })
}

/// Bakes `input` (read through `glint_core::files`, so a provided in-memory file works)
/// into `out_files`: the bundle's files by name, lights.json after them when lights are
/// extracted. Returns the names written and the map's invalid (NaN, infinite, negative)
/// texels. [`bake_map`] is this into a folder; the web page bakes into memory.
pub fn bake_into(
    input: &Path,
    out_files: &mut dyn FileSink,
    settings: &BakeSettings,
    backend: Option<&dyn BakeBackend>,
    stage: &dyn Fn(&str),
) -> Result<(Vec<&'static str>, usize)> {
    let started = Instant::now();
    settings.bundle.check()?;
    let t = Instant::now();
    stage("decoding");
    let loaded = EnvMap::load(
        input,
        LoadOptions {
            layout: settings.layout,
            rows: settings.rows,
        },
    )?;
    let decode_ms = t.elapsed().as_secs_f64() * 1e3;
    let extraction = match &settings.extract {
        Some(x) => {
            stage("extracting lights");
            let ll = if loaded.env.layout() == Layout::LatLong {
                loaded.env.clone()
            } else {
                loaded.env.convert(
                    Layout::LatLong,
                    crate::scene::scene::LATLONG_RESAMPLE_WIDTH,
                    LatLongRows::Centre,
                )?
            };
            let e = extract_lights(&ll, x)?;
            Some(LightsJson::new(&e, x, 0.0)).zip(Some(e.residual))
        }
        None => None,
    };
    let map = extraction.as_ref().map_or(&loaded.env, |(_, r)| r);
    let mut bundle = bake_bundle(map, settings.bundle, backend, stage)?;
    bundle.timings.decode_ms = decode_ms;
    let source = SourceInfo {
        input: input.display().to_string(),
        layout: loaded.env.layout(),
        width: loaded.width,
        height: loaded.height,
        invalid_texels: loaded.invalid_texels,
    };
    stage("writing");
    let mut files = write_bundle(out_files, &mut bundle, &source, settings.write, started)?;
    if let Some((lights, _)) = &extraction {
        let mut text = serde_json::to_string_pretty(lights)
            .map_err(|e| Error::Invalid(format!("lights.json: {e}")))?;
        text.push('\n');
        out_files.put("lights.json", text.as_bytes())?;
        files.push("lights.json");
    }
    Ok((files, loaded.invalid_texels))
}

/// Bakes every map into `out/<stem>/`, one after the other; `progress(i, n, map)` is called
/// before each. A failed map is reported and the batch goes on.
pub fn bake_batch(
    maps: &[PathBuf],
    out: &Path,
    settings: &BakeSettings,
    backend: Option<&dyn BakeBackend>,
    progress: &dyn Fn(usize, usize, &Path),
) -> Vec<MapReport> {
    maps.iter()
        .enumerate()
        .map(|(i, map)| {
            progress(i, maps.len(), map);
            let folder = batch_folder(out, map);
            let t = Instant::now();
            bake_map(map, &folder, settings, backend, &|_| {}).unwrap_or_else(|e| MapReport {
                input: map.clone(),
                output: folder,
                error: Some(e.to_string()),
                invalid_texels: 0,
                total_ms: t.elapsed().as_secs_f64() * 1e3,
                files: vec![],
            })
        })
        .collect()
}

/// Runs `write` on a fresh temporary folder beside `dir` (`.NAME.tmp-PID`; those left by
/// killed bakes of the same folder are removed first), then puts it in `dir`'s place (an
/// existing `dir` is moved aside first and removed after). On any error the temporary
/// folder is removed and `dir` is left as it was; an interrupt (Ctrl-C) removes it too
/// (`glint_core::encode::temporaries`).
pub fn write_folder_atomically<T>(dir: &Path, write: impl FnOnce(&Path) -> Result<T>) -> Result<T> {
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let cannot = |e: std::io::Error| {
        Error::Invalid(format!(
            "{}: cannot create the output directory ({e})",
            dir.display()
        ))
    };
    std::fs::create_dir_all(&parent).map_err(cannot)?;
    let name = dir
        .file_name()
        .ok_or_else(|| Error::Invalid(format!("{}: not a folder name", dir.display())))?
        .to_string_lossy()
        .into_owned();
    // Temporary folders of earlier bakes of this folder that were killed before renaming.
    if let Ok(entries) = std::fs::read_dir(&parent) {
        let stale = format!(".{name}.tmp-");
        for e in entries.flatten() {
            if e.file_name().to_string_lossy().starts_with(&stale) {
                let _ = std::fs::remove_dir_all(e.path());
            }
        }
    }
    let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
    let guard = Temporary::new(&tmp);
    std::fs::create_dir(&tmp).map_err(cannot)?;
    let result = write(&tmp).and_then(|v| {
        // Under the registry's lock: an interrupt waits until `dir` is whole again.
        guard.commit(|tmp| {
            let old = parent.join(format!(".{name}.old-{}", std::process::id()));
            let had = dir.exists();
            if had {
                std::fs::rename(dir, &old).map_err(|e| Error::io(dir, e))?;
            }
            if let Err(e) = std::fs::rename(tmp, dir) {
                if had {
                    let _ = std::fs::rename(&old, dir);
                }
                return Err(Error::io(dir, e));
            }
            if had {
                let _ = std::fs::remove_dir_all(&old);
            }
            Ok(v)
        })
    });
    result.map_err(|e| {
        let _ = std::fs::remove_dir_all(&tmp);
        // Name the file as the user knows it, not its temporary folder.
        match e {
            Error::Io { path, source } => match path.strip_prefix(&tmp) {
                Ok(rel) => Error::io(&dir.join(rel), source),
                Err(_) => Error::Io { path, source },
            },
            e => e,
        }
    })
}
