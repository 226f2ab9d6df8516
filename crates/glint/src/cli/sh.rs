//! `glint sh`: SH projection of an environment map, with optional irradiance, windowing,
//! error report against the brute-force integral, and export formats.

use crate::cli::progress;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use glint::sh::{ShProgress, ShResult, ShSettings};
use glint_core::encode::write_atomic;
use glint_core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use glint_core::sh::json::{BASIS, FRAME};
use glint_core::sh::{self, window::Window};
use std::path::PathBuf;

/// Layout names on the command line.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum LayoutArg {
    Latlong,
    Probe,
    CrossHorizontal,
    CrossVertical,
    Faces,
}

impl From<LayoutArg> for Layout {
    fn from(l: LayoutArg) -> Layout {
        match l {
            LayoutArg::Latlong => Layout::LatLong,
            LayoutArg::Probe => Layout::AngularProbe,
            LayoutArg::CrossHorizontal => Layout::CrossHorizontal,
            LayoutArg::CrossVertical => Layout::CrossVertical,
            LayoutArg::Faces => Layout::Faces,
        }
    }
}

/// Lat-long row placement.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum RowsArg {
    /// Row j at v = (j+0.5)/H.
    Centre,
    /// Row j at v = j/(H−1), Mitsuba's placement.
    Poles,
}

impl From<RowsArg> for LatLongRows {
    fn from(r: RowsArg) -> LatLongRows {
        match r {
            RowsArg::Centre => LatLongRows::Centre,
            RowsArg::Poles => LatLongRows::Poles,
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum WindowArg {
    None,
    Hann,
    Lanczos,
    Auto,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq)]
pub enum FormatArg {
    /// glint's JSON (schema in docs/cli.md).
    Json,
    /// Human-readable table.
    Text,
    /// 27 numbers for three.js SphericalHarmonics3.fromArray (radiance, order 2).
    Three,
    /// Filament pre-scaled irradiance, cmgen sh.txt style (order 2).
    Filament,
}

/// Arguments of `glint sh`.
#[derive(Args)]
pub struct ShArgs {
    /// Environment map: .hdr, .exr, .pfm, .png, .jpg; a directory or a path with {face} for six faces.
    pub input: PathBuf,
    /// Layout (default: detected from the aspect ratio).
    #[arg(long, value_enum)]
    pub layout: Option<LayoutArg>,
    /// Lat-long row placement.
    #[arg(long, value_enum, default_value = "centre")]
    pub latlong_rows: RowsArg,
    /// Highest SH band N: (N+1)² coefficients, 0..=8.
    #[arg(long, default_value_t = 2)]
    pub order: usize,
    /// Window against ringing.
    #[arg(long, value_enum, default_value = "none")]
    pub window: WindowArg,
    /// Output irradiance coefficients E_lm = A_l L_lm instead of radiance L_lm.
    #[arg(long)]
    pub irradiance: bool,
    /// Compare the SH irradiance with the brute-force sum over every texel at 2000 normals.
    #[arg(long)]
    pub report: bool,
    /// Rotate the lighting about +Y by this many degrees (right-handed) before output.
    #[arg(long, default_value_t = 0.0)]
    pub rotate_y: f64,
    /// Extract concentrated lights (sun, lamps) as analytic discs first: `auto` or a count
    /// 1..=8; the coefficients are then the residual map's, and the lights are printed
    /// (docs/realtime.md, "Extracted lights").
    #[arg(long, value_name = "auto|K")]
    pub extract_lights: Option<String>,
    /// Light detection threshold, × the map's mean luminance.
    #[arg(long, default_value_t = glint_core::lights::AUTO_THRESHOLD)]
    pub light_threshold: f64,
    /// Pick the smallest order, and whether to extract lights, whose mean relative
    /// irradiance error is at most this (a fraction, or a percentage with %: 0.02 = 2%).
    #[arg(long, value_name = "X")]
    pub target_error: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: FormatArg,
    /// Output file (default: stdout).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// No progress display.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Loads the input map of a command and warns (on stderr) about invalid texels.
pub fn load_input(
    input: &std::path::Path,
    layout: Option<LayoutArg>,
    rows: RowsArg,
    pb: &indicatif::ProgressBar,
) -> Result<glint_core::envmap::Loaded> {
    let loaded = EnvMap::load(
        input,
        LoadOptions {
            layout: layout.map(Layout::from),
            rows: rows.into(),
        },
    )?;
    if loaded.invalid_texels > 0 {
        pb.suspend(|| {
            eprintln!(
                "warning: {}: {} texels were NaN, infinite or negative and were set to 0",
                input.display(),
                loaded.invalid_texels
            )
        });
    }
    Ok(loaded)
}

/// Parses `--target-error`: a fraction, or a percentage with a % suffix.
fn parse_target(s: &str) -> Result<f64> {
    let (num, scale) = match s.strip_suffix('%') {
        Some(p) => (p, 0.01),
        None => (s, 1.0),
    };
    match num.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v.is_finite() => Ok(v * scale),
        _ => bail!(
            "--target-error: expected a positive fraction or percentage (0.02 or 2%), got {s:?}"
        ),
    }
}

/// Loads the input, parses the flags into glint::sh's settings and computes, with a
/// spinner and the brute-force reference's progress bar on stderr.
fn compute(args: &ShArgs) -> Result<ShResult> {
    let pb = progress::spinner(args.quiet);
    pb.set_message(format!("decoding {}", args.input.display()));
    let loaded = load_input(&args.input, args.layout, args.latlong_rows, &pb)?;
    let settings = ShSettings {
        order: args.order,
        report: args.report,
        target_error: args.target_error.as_deref().map(parse_target).transpose()?,
        extract: args
            .extract_lights
            .as_deref()
            .map(crate::cli::args::parse_light_count)
            .transpose()?,
        light_threshold: args.light_threshold,
        rotate_y: args.rotate_y,
        window: match args.window {
            WindowArg::None => Window::None,
            WindowArg::Hann => Window::Hann,
            WindowArg::Lanczos => Window::Lanczos,
            WindowArg::Auto => Window::Auto,
        },
        irradiance: args.irradiance,
    };
    let bar = std::cell::RefCell::new(None::<indicatif::ProgressBar>);
    let res = glint::sh::compute(&args.input, &loaded, &settings, &|p| match p {
        ShProgress::Stage(stage) => pb.set_message(stage),
        ShProgress::BruteForce { done, total } => {
            let mut bar = bar.borrow_mut();
            let bar = bar.get_or_insert_with(|| {
                pb.finish_and_clear();
                progress::bar(total as u64, "brute-force irradiance", args.quiet)
            });
            bar.set_position(done as u64);
        }
    });
    if let Some(b) = bar.borrow().as_ref() {
        b.finish_and_clear();
    }
    pb.finish_and_clear();
    Ok(res?)
}

/// The `--format text` document: the coefficients, the extracted lights, the report.
fn text_report(res: &ShResult) -> String {
    let j = &res.json;
    let mut s = format!(
        "{}: {} {}x{}, order {} ({} coefficients), {} coefficients, window {}\n",
        j.input,
        j.layout,
        j.width,
        j.height,
        j.order,
        j.coefficients.len(),
        j.kind,
        j.window
    );
    s += &format!("basis: {BASIS}; frame: {FRAME}\n");
    if j.invalid_texels > 0 {
        s += &format!("invalid texels set to 0: {}\n", j.invalid_texels);
    }
    for (i, c) in j.coefficients.iter().enumerate() {
        s += &format!(
            "{:>6}  {:>14.6} {:>14.6} {:>14.6}\n",
            coefficient_label(i),
            c[0],
            c[1],
            c[2]
        );
    }
    if !res.lights.is_empty() {
        s += &format!(
            "extracted lights (world frame; the coefficients above are the residual map's):\n {:>3}  {:>28}  {:>9}  {:>10}  {:<34}  {}\n",
            "#", "direction", "radius°", "Ω (sr)", "irradiance = radiance × Ω (RGB)", "specular (real-time renderer)"
        );
        for (i, l) in res.lights.iter().enumerate() {
            let d = l.direction;
            let e = l.irradiance();
            s += &format!(
                " {i:>3}  ({:>7.4}, {:>7.4}, {:>7.4})  {:>9.3}  {:>10.3e}  {:<34}  {}\n",
                d[0],
                d[1],
                d[2],
                l.angular_radius.to_degrees(),
                l.solid_angle(),
                format!("{:.4} {:.4} {:.4}", e[0], e[1], e[2]),
                l.specular_reason()
            );
        }
    }
    if let Some(r) = &j.report {
        let with = res.per_order.iter().any(|(_, _, w)| w.is_some());
        s += &format!(
            "SH irradiance vs brute force over {} Fibonacci normals (luminance):\n order  mean rel err  max rel err{}\n",
            r.normals,
            if with { "   with lights: mean        max" } else { "" }
        );
        for (o, e, w) in &res.per_order {
            s += &format!(
                " {o:>5}  {:>11.4}%  {:>10.4}%",
                100.0 * e.mean_rel_error,
                100.0 * e.max_rel_error
            );
            if let Some(w) = w {
                s += &format!(
                    "  {:>18.4}%  {:>9.4}%",
                    100.0 * w.mean_rel_error,
                    100.0 * w.max_rel_error
                );
            }
            s += "\n";
        }
        if let Some(c) = &j.chosen {
            s += &format!(
                " target {:.4}%: order {}{} ({:.4}%){}\n",
                100.0 * c.target_error,
                c.order,
                if c.extract_lights {
                    " with extracted lights"
                } else {
                    ""
                },
                100.0 * c.mean_rel_error,
                if c.met {
                    ""
                } else {
                    " — not met; the best candidate"
                }
            );
        }
        s += &format!(
            " chosen (order {}, window {}): mean {:.4}%, max {:.4}%\n",
            j.order,
            j.window,
            100.0 * r.mean_rel_error,
            100.0 * r.max_rel_error
        );
    }
    s
}

fn coefficient_label(i: usize) -> String {
    let l = (i as f64).sqrt() as usize;
    let m = i as i64 - (l * l + l) as i64;
    format!("L{l},{m}")
}

pub fn run(args: ShArgs) -> Result<()> {
    if matches!(args.format, FormatArg::Three | FormatArg::Filament) && args.order != 2 {
        bail!(
            "--format {:?} holds bands 0..2 only: use --order 2",
            args.format
        );
    }
    if args.format == FormatArg::Three && args.irradiance {
        bail!("--format three takes radiance coefficients (three.js applies the cosine lobe itself): drop --irradiance");
    }
    let res = compute(&args)?;
    let text = match args.format {
        FormatArg::Json => serde_json::to_string_pretty(&res.json)? + "\n",
        FormatArg::Three => sh::export::three_js_text(&res.radiance),
        FormatArg::Filament => sh::export::filament_text(&res.radiance),
        FormatArg::Text => text_report(&res),
    };
    match &args.output {
        Some(p) => write_atomic(p, text.as_bytes()).with_context(|| "writing output")?,
        None => print!("{text}"),
    }
    Ok(())
}
