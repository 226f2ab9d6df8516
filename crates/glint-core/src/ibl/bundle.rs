//! The IBL bundle: one environment map baked into everything a renderer needs for
//! image-based lighting — order-2 SH radiance with its error report, an irradiance cube,
//! the prefiltered specular cube with its mip chain (split sum, filtered importance
//! sampling), the DFG table — and written as one folder: specular.ktx2, irradiance.ktx2,
//! dfg.ktx2, dfg.exr, sh.json, bake.json and optional EXR previews (docs/cli.md lists
//! every file and field).
//!
//! The SH projection and the prefilter can be supplied by another implementation (the GPU
//! compute passes of glint-gpu) through [`BakeBackend`].

use crate::brdf::Distribution;
use crate::encode::ktx2::TexelFormat;
use crate::encode::write_atomic;
use crate::envmap::{EnvMap, Layout};
use crate::ibl::dfg::{dfg_table, DfgTable};
use crate::ibl::irradiance::irradiance_cube_from_sh;
use crate::ibl::prefilter::{level_sample_counts, prefilter_counted, PrefilterParams};
use crate::ibl::target::Target;
use crate::ibl::CubeMips;
use crate::reference::{self, ErrorReport};
use crate::sh::{self, ShCoeffs};
use crate::{Error, Result, RgbImage};
use serde::Serialize;
use std::path::Path;
use web_time::Instant;

/// SH order of the bundle's sh.json and irradiance cube.
pub const BUNDLE_SH_ORDER: usize = 2;

/// Hammersley samples per DFG texel.
pub const DFG_SAMPLES: u32 = 1024;

/// How the DFG texture is laid out (also in the files' metadata).
pub const DFG_LAYOUT: &str =
    "R = A (F0 scale), G = B (F0 bias), B = E_ss (single-scatter albedo, F = 1); \
texel (i, j): N.V = i/(N-1), roughness = j/(N-1), row 0 at the top";

/// `glint bake`'s error target for the specular sample counts (`--sample-error`): each
/// level takes the fewest samples whose estimated mean relative error is within it
/// (docs/benchmarks.md, "IBL bake", measures what it gives against brute force).
pub const DEFAULT_SAMPLE_ERROR: f64 = 0.001;

/// What to bake (the defaults are `glint bake`'s).
#[derive(Clone, Copy, Debug)]
pub struct BundleSettings {
    /// Face size of the specular cube's level 0 (a power of two, ≤ 4096).
    pub size: usize,
    /// Importance samples per specular texel: the most a level takes.
    pub samples: u32,
    /// The estimated mean relative error each specular level's sample count is chosen for
    /// (glint_core::ibl::prefilter::level_sample_counts); 0: `samples` at every level.
    pub sample_error: f64,
    /// DFG table size (N×N, 2..=4096).
    pub lut_size: usize,
    /// Microfacet model of the specular lobe and the DFG table.
    pub model: Distribution,
    /// Face size of the irradiance cube (1..=1024).
    pub irradiance_size: usize,
    /// The engine the bake is for: its roughness ladder, diffuse quantity, frame, files.
    pub target: Target,
}

impl Default for BundleSettings {
    fn default() -> Self {
        BundleSettings {
            size: 256,
            samples: 1024,
            sample_error: DEFAULT_SAMPLE_ERROR,
            lut_size: 128,
            model: Distribution::Beckmann,
            irradiance_size: 32,
            target: Target::Glint,
        }
    }
}

impl BundleSettings {
    /// Checks every size and count against its documented range.
    pub fn check(&self) -> Result<()> {
        let bad = |field, m: String| Err(Error::setting(field, m));
        if self.size == 0 || !self.size.is_power_of_two() || self.size > 4096 {
            return bad(
                "size",
                format!(
                    "{} must be a power of two in 1..=4096 (zero-size cubes are invalid)",
                    self.size
                ),
            );
        }
        if self.irradiance_size == 0 || self.irradiance_size > 1024 {
            return bad(
                "irradiance_size",
                format!("{} must be in 1..=1024", self.irradiance_size),
            );
        }
        if self.samples == 0 || self.samples > 1 << 20 {
            return bad(
                "samples",
                format!("{} must be in 1..=1048576", self.samples),
            );
        }
        if !(0.0..=1.0).contains(&self.sample_error) {
            return bad(
                "sample_error",
                format!(
                    "{} must be in 0..=1 (0: every level takes the full sample count)",
                    self.sample_error
                ),
            );
        }
        if self.lut_size < 2 || self.lut_size > 4096 {
            return bad("lut_size", format!("{} must be in 2..=4096", self.lut_size));
        }
        // The model must be one the target's engine reads (the format is checked when
        // writing).
        self.target.check_model(self.model)
    }
}

/// Another implementation of the two heavy stages (the GPU's compute passes).
pub trait BakeBackend {
    /// SH radiance coefficients of `env` to `order`.
    fn project_sh(&self, env: &EnvMap, order: usize) -> Result<ShCoeffs>;
    /// The prefiltered specular cube of `source` (roughness per level by
    /// `params.ladder`), level k with `counts[k]` samples
    /// ([`crate::ibl::prefilter::level_sample_counts`]).
    fn prefilter(
        &self,
        source: &CubeMips,
        params: PrefilterParams,
        counts: &[u32],
    ) -> Result<CubeMips>;
}

/// Wall-clock milliseconds of each stage (bake.json's `timings`).
#[derive(Serialize, Default, Clone, Debug)]
pub struct Timings {
    /// Reading and decoding the map (set by the caller).
    pub decode_ms: f64,
    /// SH projection.
    pub sh_ms: f64,
    /// The SH error report (brute-force irradiance at 2000 normals) for bake.json.
    pub report_ms: f64,
    /// The irradiance cube.
    pub irradiance_ms: f64,
    /// Of `specular_ms`: resampling the map to the source cube and its mips.
    pub source_ms: f64,
    /// The specular prefilter, source included.
    pub specular_ms: f64,
    /// The DFG table.
    pub dfg_ms: f64,
    /// Encoding and writing the files.
    pub write_ms: f64,
    /// Everything, from the caller's start.
    pub total_ms: f64,
}

/// Everything a bake computes, in memory.
pub struct Bundle {
    /// The settings it was baked with.
    pub settings: BundleSettings,
    /// Order-2 SH radiance.
    pub sh: ShCoeffs,
    /// SH irradiance against the brute-force integral.
    pub sh_report: ErrorReport,
    /// The irradiance cube's six faces (E(n) from the SH, negatives clamped to 0).
    pub irradiance: Vec<RgbImage>,
    /// The prefiltered specular cube, level 0 the mirror map.
    pub specular: CubeMips,
    /// Roughness of each specular level.
    pub roughness: Vec<f64>,
    /// Importance samples each specular level took (0 for the mirror level).
    pub samples_per_level: Vec<u32>,
    /// The DFG table.
    pub dfg: DfgTable,
    /// Stage timings.
    pub timings: Timings,
}

pub(super) fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Bakes every stage of the bundle from `env` (no files written). `backend` replaces the
/// CPU's SH projection and prefilter; `stage` is told the name of each stage as it starts.
pub fn bake_bundle(
    env: &EnvMap,
    settings: BundleSettings,
    backend: Option<&dyn BakeBackend>,
    stage: &dyn Fn(&str),
) -> Result<Bundle> {
    settings.check()?;
    stage("SH projection and error report");
    let t = Instant::now();
    let sh = match backend {
        Some(b) => b.project_sh(env, BUNDLE_SH_ORDER)?,
        None => sh::project(env, BUNDLE_SH_ORDER),
    };
    let sh_ms = ms(t);
    let t = Instant::now();
    let sh_irradiance = sh.to_irradiance();
    let sh_report = reference::error_report(env, &sh_irradiance);
    let report_ms = ms(t);
    stage("irradiance cube");
    let t = Instant::now();
    let irradiance = irradiance_cube_from_sh(&sh_irradiance, settings.irradiance_size);
    let irradiance_ms = ms(t);
    stage("specular prefilter");
    let t = Instant::now();
    // The source: a cube at least as fine as the map (power of two nearest its density).
    let density = ((env.texel_count() as f64 / 6.0).sqrt())
        .log2()
        .round()
        .exp2() as usize;
    let source = CubeMips::from_env(env, density.max(settings.size).min(2048))?;
    let source_ms = ms(t);
    let params = PrefilterParams {
        size: settings.size,
        samples: settings.samples,
        error_target: settings.sample_error,
        distribution: settings.model,
        ladder: settings.target.ladder(),
        min_face: settings.target.min_face(settings.size),
    };
    let (specular, roughness, samples_per_level) = match backend {
        _ if !settings.target.needs_specular() => (CubeMips { levels: vec![] }, vec![], vec![]),
        Some(b) => {
            let counts = level_sample_counts(&source, params);
            let cube = b.prefilter(&source, params, &counts)?;
            let levels = cube.levels.len();
            let r = (0..levels)
                .map(|k| params.ladder.roughness(k, levels))
                .collect();
            (cube, r, counts)
        }
        None => prefilter_counted(&source, params)?,
    };
    let specular_ms = ms(t);
    stage("DFG table");
    let t = Instant::now();
    let dfg = dfg_table(settings.lut_size, settings.model, DFG_SAMPLES);
    let dfg_ms = ms(t);
    Ok(Bundle {
        settings,
        sh,
        sh_report,
        irradiance,
        specular,
        roughness,
        samples_per_level,
        dfg,
        timings: Timings {
            sh_ms,
            report_ms,
            irradiance_ms,
            source_ms,
            specular_ms,
            dfg_ms,
            ..Default::default()
        },
    })
}

/// Where the bundle's map came from (for sh.json and bake.json).
#[derive(Clone, Debug)]
pub struct SourceInfo {
    /// The input path as given.
    pub input: String,
    /// Its layout.
    pub layout: Layout,
    /// Width of the file (of one face for face sets).
    pub width: usize,
    /// Height of the file.
    pub height: usize,
    /// Texels that were NaN, infinite or negative (set to 0).
    pub invalid_texels: usize,
}

/// How to write a bundle.
#[derive(Clone, Copy, Debug)]
pub struct WriteSettings {
    /// Texel format of the cube maps (the DFG table is always rgba32f).
    pub format: TexelFormat,
    /// Also write EXR previews (every specular level as a horizontal cross, irradiance).
    pub previews: bool,
}

/// bake.json (docs/cli.md lists the fields).
#[derive(Serialize)]
pub(super) struct BakeJson<'a> {
    pub target: &'static str,
    pub engine: &'static str,
    pub input: &'a str,
    pub parameters: Parameters<'a>,
    pub specular_levels: usize,
    pub roughness_per_mip: &'a [f64],
    pub roughness_ladder: &'static str,
    pub roughness_mapping: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diffuse: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dfg_layout: Option<&'static str>,
    pub timings: Timings,
    pub sh_report: &'a ErrorReport,
    pub invalid_texels: usize,
    pub files: Vec<&'static str>,
}

/// bake.json's `parameters`.
#[derive(Serialize)]
pub(super) struct Parameters<'a> {
    pub size: usize,
    pub samples: u32,
    pub sample_error: f64,
    pub samples_per_level: &'a [u32],
    pub lut_size: usize,
    pub format: &'static str,
    pub model: &'static str,
    pub irradiance_size: usize,
    pub layout: &'static str,
}

impl<'a> BakeJson<'a> {
    /// bake.json of `bundle` for its target; `files` are the names written before it.
    pub fn new(
        bundle: &'a Bundle,
        source: &'a SourceInfo,
        format: &'static str,
        diffuse: Option<&'static str>,
        dfg_layout: Option<&'static str>,
        files: Vec<&'static str>,
    ) -> BakeJson<'a> {
        let target = bundle.settings.target;
        let ladder = target.ladder();
        BakeJson {
            target: target.name(),
            engine: target.engine(),
            input: &source.input,
            parameters: Parameters {
                size: bundle.settings.size,
                samples: bundle.settings.samples,
                sample_error: bundle.settings.sample_error,
                samples_per_level: &bundle.samples_per_level,
                lut_size: bundle.settings.lut_size,
                format,
                model: bundle.settings.model.name(),
                irradiance_size: bundle.settings.irradiance_size,
                layout: source.layout.name(),
            },
            specular_levels: bundle.specular.levels.len(),
            roughness_per_mip: &bundle.roughness,
            roughness_ladder: ladder.name(),
            roughness_mapping: ladder.description(),
            diffuse,
            dfg_layout,
            timings: bundle.timings.clone(),
            sh_report: &bundle.sh_report,
            invalid_texels: source.invalid_texels,
            files,
        }
    }
}

pub(super) fn dfg_image(dfg: &DfgTable) -> RgbImage {
    let n = dfg.size;
    RgbImage {
        width: n,
        height: n,
        pixels: dfg.data.iter().map(|v| v.map(|c| c as f32)).collect(),
    }
}

/// The key/value pairs of a bundle's KTX file: the writer, then `extra` (the container's
/// writer adds its orientation).
pub(super) fn metadata(extra: Vec<(String, String)>) -> Vec<(String, String)> {
    let mut m = vec![(
        "KTXwriter".to_string(),
        format!("glint {}", env!("CARGO_PKG_VERSION")),
    )];
    m.extend(extra);
    m
}

pub(super) fn json_bytes<T: Serialize>(v: &T) -> Result<Vec<u8>> {
    let s = serde_json::to_string_pretty(v)
        .map_err(|e| Error::Invalid(format!("JSON encoding failed: {e}")))?;
    Ok((s + "\n").into_bytes())
}

/// Where a bundle's files go, by name: a folder ([`FolderFiles`], each file written
/// atomically) or memory (a `Vec` of (name, bytes), in the order written: the web page's
/// .zip).
pub trait FileSink {
    /// Stores the file `name` (a plain file name, no folders).
    fn put(&mut self, name: &str, bytes: &[u8]) -> Result<()>;
}

/// A folder (which must exist) receiving each file atomically (temporary file, then rename).
pub struct FolderFiles<'a>(pub &'a Path);

impl FileSink for FolderFiles<'_> {
    fn put(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        write_atomic(&self.0.join(name), bytes)
    }
}

impl FileSink for Vec<(String, Vec<u8>)> {
    fn put(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        self.push((name.to_string(), bytes.to_vec()));
        Ok(())
    }
}

/// Writes the bundle's files for its target ([`BundleSettings::target`]) into
/// `out_files`, bake.json last; `started` is when the caller began
/// (for `timings.total_ms`). Returns the names written.
pub fn write_bundle(
    out_files: &mut dyn FileSink,
    bundle: &mut Bundle,
    source: &SourceInfo,
    out: WriteSettings,
    started: Instant,
) -> Result<Vec<&'static str>> {
    super::target::write(
        bundle.settings.target,
        out_files,
        bundle,
        source,
        out,
        started,
    )
}

/// What bake.json says about a target's files beyond the common fields.
pub(super) struct BakeJsonExtras {
    /// Texel format name of the cubes ("json" where none is written).
    pub format: &'static str,
    /// What the diffuse file holds.
    pub diffuse: Option<&'static str>,
    /// The layout of the BRDF table written.
    pub dfg_layout: Option<&'static str>,
}

/// The end of every target's writer: the write and total timings (writing began at
/// `write_started`, the bake at `started`), then bake.json listing `names` and itself.
pub(super) fn finish_bundle(
    out_files: &mut dyn FileSink,
    bundle: &mut Bundle,
    source: &SourceInfo,
    extras: BakeJsonExtras,
    mut names: Vec<&'static str>,
    (write_started, started): (Instant, Instant),
) -> Result<Vec<&'static str>> {
    bundle.timings.write_ms = ms(write_started);
    bundle.timings.total_ms = ms(started);
    names.push("bake.json");
    let json = BakeJson::new(
        bundle,
        source,
        extras.format,
        extras.diffuse,
        extras.dfg_layout,
        names.clone(),
    );
    out_files.put("bake.json", &json_bytes(&json)?)?;
    Ok(names)
}

/// Puts each (name, bytes) into `out_files`; returns the names.
pub(super) fn write_files(
    out_files: &mut dyn FileSink,
    files: &[(&'static str, Vec<u8>)],
) -> Result<Vec<&'static str>> {
    for (name, bytes) in files {
        out_files.put(name, bytes)?;
    }
    Ok(files.iter().map(|f| f.0).collect())
}
