//! `glint sh`: SH projection of an environment map, with optional irradiance, windowing,
//! error report against the brute-force integral, and export formats.

use crate::cli::progress;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use glint_core::encode::write_atomic;
use glint_core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use glint_core::reference::{self, ErrorReport};
use glint_core::sh::json::{ShJson, BASIS, FRAME};
use glint_core::sh::{self, window::Window, ShCoeffs};
use glint_core::sphere::fibonacci_sphere;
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

/// Everything `glint sh` computes, reusable by other commands (bake).
pub struct ShResult {
    pub json: ShJson,
    pub radiance: ShCoeffs,
    pub per_order: Vec<(usize, ErrorReport)>,
}

pub fn compute(args: &ShArgs) -> Result<ShResult> {
    if args.order > 8 {
        bail!("--order {} is out of range 0..=8", args.order);
    }
    let pb = progress::spinner(args.quiet);
    pb.set_message(format!("decoding {}", args.input.display()));
    let loaded = load_input(&args.input, args.layout, args.latlong_rows, &pb)?;
    pb.set_message("projecting onto SH");
    let window = match args.window {
        WindowArg::None => Window::None,
        WindowArg::Hann => Window::Hann,
        WindowArg::Lanczos => Window::Lanczos,
        WindowArg::Auto => Window::Auto,
    };
    // Project to order 8 when a report is asked for (it lists every order); truncate after.
    let proj_order = if args.report {
        8.max(args.order)
    } else {
        args.order
    };
    let mut full = sh::project(&loaded.env, proj_order);
    if args.rotate_y != 0.0 {
        full = sh::rotate::rotate(&full, sh::rotate::rotation_y(args.rotate_y));
    }
    let radiance = sh::window::apply(&full.truncated(args.order), window).coeffs;
    let out = if args.irradiance {
        radiance.to_irradiance()
    } else {
        radiance.clone()
    };

    let mut per_order = vec![];
    let report = if args.report {
        pb.set_message("brute-force reference");
        pb.finish_and_clear();
        let normals = fibonacci_sphere(reference::REPORT_NORMALS);
        let mut t = reference::texels(&loaded.env);
        if args.rotate_y != 0.0 {
            let r = sh::rotate::rotation_y(args.rotate_y);
            for i in 0..t.x.len() {
                let (x, y, z) = (t.x[i], t.y[i], t.z[i]);
                t.x[i] = r[0][0] * x + r[0][1] * y + r[0][2] * z;
                t.y[i] = r[1][0] * x + r[1][1] * y + r[1][2] * z;
                t.z[i] = r[2][0] * x + r[2][1] * y + r[2][2] * z;
            }
        }
        let bar = progress::bar(normals.len() as u64, "brute-force irradiance", args.quiet);
        let mut brute = Vec::with_capacity(normals.len());
        for chunk in normals.chunks(100) {
            brute.extend(reference::irradiance_luminance_brute_force(&t, chunk));
            bar.inc(chunk.len() as u64);
        }
        bar.finish_and_clear();
        for order in [0usize, 1, 2, 4, 6, 8] {
            let e = full.truncated(order).to_irradiance();
            per_order.push((
                order,
                reference::summarise(
                    &reference::relative_errors_luminance(&e, &normals, &brute),
                    normals.len(),
                ),
            ));
        }
        let chosen = radiance.to_irradiance();
        Some(reference::summarise(
            &reference::relative_errors_luminance(&chosen, &normals, &brute),
            normals.len(),
        ))
    } else {
        pb.finish_and_clear();
        None
    };
    let img = &loaded;
    let json = ShJson {
        input: args.input.display().to_string(),
        layout: img.env.layout().name(),
        width: img.width,
        height: img.height,
        order: args.order,
        basis: BASIS,
        frame: FRAME,
        kind: out.kind.name(),
        window: window.name(),
        coefficients: out.coeffs.clone(),
        invalid_texels: img.invalid_texels,
        report,
    };
    Ok(ShResult {
        json,
        radiance,
        per_order,
    })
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
        FormatArg::Three => {
            let v = sh::export::three_js(&res.radiance);
            serde_json::to_string(&v.to_vec())? + "\n"
        }
        FormatArg::Filament => sh::export::filament_text(&res.radiance),
        FormatArg::Text => {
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
            if let Some(r) = &j.report {
                s += &format!(
                    "SH irradiance vs brute force over {} Fibonacci normals (luminance):\n order  mean rel err  max rel err\n",
                    r.normals
                );
                for (o, e) in &res.per_order {
                    s += &format!(
                        " {o:>5}  {:>11.4}%  {:>10.4}%\n",
                        100.0 * e.mean_rel_error,
                        100.0 * e.max_rel_error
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
    };
    match &args.output {
        Some(p) => write_atomic(p, text.as_bytes()).with_context(|| "writing output")?,
        None => print!("{text}"),
    }
    Ok(())
}
