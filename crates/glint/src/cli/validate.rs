//! `glint validate`: every case of a cases.json rendered and compared with its reference
//! (the library's `glint::validate`), printed as a table or JSON.

use crate::cli::args::{parse_extract_lights, FrameArgs, Preset, ScatteringArg};
use crate::cli::progress;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use glint::validate::{run as validate, CaseResult, Observer, RendererKind, ValidateSettings};
use indicatif::ProgressBar;
use std::path::PathBuf;
use std::sync::Mutex;

/// Renderers on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq)]
pub enum RendererArg {
    /// The path tracer.
    Trace,
    /// The PRT renderer (diffuse scenes).
    Prt,
    /// The real-time GPU renderer.
    Realtime,
    /// All three; the real-time one only where an adapter exists.
    All,
}

/// Arguments of `glint validate`.
#[derive(Args)]
pub struct ValidateArgs {
    /// A cases.json with reference EXRs.
    #[arg(long)]
    pub cases: PathBuf,
    /// Which renderer(s).
    #[arg(long, value_enum, default_value = "trace")]
    pub renderer: RendererArg,
    /// Samples per pixel (default 256, far below the references: the z-scores account for
    /// both images' noise; below ~256 spp the heavy-tailed noise of small bright lamps on
    /// glossy metal makes the estimated SE unreliable, see docs/validation.md).
    #[arg(long, default_value_t = 256)]
    pub spp: u32,
    /// Only the cases whose name contains this.
    #[arg(long)]
    pub only: Option<String>,
    /// Seed of the path tracer and the PRT renderer.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Keep the renders in this directory.
    #[arg(long)]
    pub keep: Option<PathBuf>,
    /// SH order of the PRT renderer's lighting and transfer (2..=5).
    #[arg(long, default_value_t = 5)]
    pub prt_order: usize,
    /// Rays per vertex of the PRT renderer's bakes.
    #[arg(long, default_value_t = 512)]
    pub prt_rays: u32,
    /// Rays per vertex of the real-time renderer's coloured bounce transfer (0: none).
    #[arg(long, default_value_t = glint::realtime::DEFAULT_BOUNCE_RAYS)]
    pub bounce_rays: u32,
    /// Real-time renderer: the maps' concentrated lights as analytic disc lights with
    /// shadow maps: `auto`, a count, or `off`.
    #[arg(long, value_name = "auto|K|off", default_value = "auto")]
    pub extract_lights: String,
    /// What the real-time renderer's frames draw (default preset: validate).
    #[command(flatten)]
    pub frame: FrameArgs,
    /// Scattering of the microfacet materials in every renderer (default: each case's,
    /// `single` for cases with a Mitsuba reference).
    #[arg(long, value_enum)]
    pub scattering: Option<ScatteringArg>,
    /// No progress display.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Progress bars per case and a row on stderr as each case finishes.
struct Bars {
    quiet: bool,
    table: bool,
    bar: Mutex<ProgressBar>,
}

impl Observer for Bars {
    fn started(&self, case: &str, renderer: &str, rows: u64) {
        let bar = progress::bar(rows, &format!("validate {case} ({renderer})"), self.quiet);
        *self.bar.lock().expect("bar lock") = bar;
    }

    fn row_done(&self) {
        self.bar.lock().expect("bar lock").inc(1);
    }

    fn finished(&self, row: &CaseResult) {
        self.bar.lock().expect("bar lock").finish_and_clear();
        if self.table && !self.quiet {
            eprintln!("{}", format_row(row));
        }
    }
}

/// Runs `glint validate`.
pub fn run(a: ValidateArgs) -> Result<()> {
    let mut s = ValidateSettings::new(a.cases.clone());
    s.renderers = match a.renderer {
        RendererArg::Trace => vec![RendererKind::Trace],
        RendererArg::Prt => vec![RendererKind::Prt],
        RendererArg::Realtime => vec![RendererKind::Realtime],
        RendererArg::All => vec![
            RendererKind::Trace,
            RendererKind::Prt,
            RendererKind::Realtime,
        ],
    };
    // `all` runs the real-time renderer where there is an adapter and says so where there
    // is none; `--renderer realtime` without one is an error.
    s.realtime_optional = a.renderer == RendererArg::All;
    s.spp = a.spp;
    s.only = a.only.clone();
    s.seed = a.seed;
    s.keep = a.keep.clone();
    s.prt_order = a.prt_order;
    s.prt_rays = a.prt_rays;
    s.bounce_rays = a.bounce_rays;
    s.frame = a.frame.settings(Preset::Validate);
    s.scattering = a.scattering.map(Into::into);
    s.frame.check()?;
    s.extract_lights =
        parse_extract_lights(&a.extract_lights)?.map(|count| glint_core::lights::ExtractSettings {
            count,
            ..Default::default()
        });
    let bars = Bars {
        quiet: a.quiet,
        table: !a.json,
        bar: Mutex::new(ProgressBar::hidden()),
    };
    let report = validate(&s, &bars)?;
    crate::cli::print_warnings(&report.warnings);
    if !report.skipped.is_empty() && !a.quiet {
        eprintln!("skipped: {}", report.skipped.join(", "));
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "cases": report.rows }))?
        );
    } else {
        println!(
            "{:<52} {:<8} {:>9} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7} {:>8}  result",
            "case",
            "renderer",
            "bias",
            "bias SE",
            "mean rel",
            "ref noise",
            "p95 rel",
            "block L1",
            "fidelity",
            "z std",
            "seconds"
        );
        for r in &report.rows {
            println!("{}", format_row(r));
        }
    }
    let failed = report.failed();
    if failed > 0 {
        bail!(
            "{failed} of {} cases exceed their tolerance",
            report.rows.len()
        );
    }
    Ok(())
}

/// A percentage, or "-" where unknown.
pub(crate) fn percent(v: Option<f64>) -> String {
    v.map(|v| format!("{:.3}%", 100.0 * v))
        .unwrap_or("-".into())
}

/// One table row of `glint validate`.
fn format_row(r: &CaseResult) -> String {
    format!(
        "{:<52} {:<8} {:>+8.3}% {:>8} {:>8.3}% {:>9} {:>8.3}% {:>8.3}% {:>6.2} dB {:>7} {:>8.1}  {}",
        r.name,
        r.renderer,
        100.0 * r.bias,
        percent(r.bias_se),
        100.0 * r.mean_rel_err,
        percent(r.ref_noise_rel),
        100.0 * r.p95_rel_err,
        100.0 * r.block_l1,
        r.fidelity_db,
        r.z_std.map(|v| format!("{v:.3}")).unwrap_or("-".into()),
        r.seconds,
        if r.pass { "pass" } else { "FAIL" }
    )
}
