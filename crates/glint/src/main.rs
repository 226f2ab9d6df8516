//! glint: physically based image-based lighting from HDR environment maps.
//!
//! Every subcommand prints one line `error: <file>: <fault>` and exits with status 2 on
//! bad input and 1 on a runtime failure (a GPU error, a full disk, an I/O error); outputs
//! are written atomically (temp file, then rename).

mod cli;

use clap::{Parser, Subcommand};
use cli::{bake, bench, compare, convert, prt, render, sh, trace, validate};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "glint",
    version,
    about = "Physically based image-based lighting: SH lighting, \
prefiltered reflections and reference renders from HDR environment maps"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    limits: LimitArgs,
}

/// Resource limits on sizes that come from input (docs/robustness.md); each may be
/// raised up to glint_core::limits::Limits::CEILING.
#[derive(clap::Args)]
struct LimitArgs {
    /// Largest width or height of a decoded map, texels [default: 32768].
    #[arg(long, global = true, value_name = "N", help_heading = "Limits")]
    max_side: Option<u64>,
    /// Largest texel count of a decoded map or converted output [default: 134217728 = 2^27].
    #[arg(long, global = true, value_name = "N", help_heading = "Limits")]
    max_texels: Option<u64>,
    /// Largest width or height of a rendered image (--size, scene files) [default: 16384].
    #[arg(long, global = true, value_name = "N", help_heading = "Limits")]
    max_image_side: Option<u64>,
    /// Largest spp a scene file may ask for [default: 1048576 = 2^20].
    #[arg(long, global = true, value_name = "N", help_heading = "Limits")]
    max_spp: Option<u64>,
}

impl LimitArgs {
    fn apply(&self) -> glint_core::Result<()> {
        let d = glint_core::limits::Limits::DEFAULT;
        glint_core::limits::set(glint_core::limits::Limits {
            max_side: self.max_side.unwrap_or(d.max_side),
            max_texels: self.max_texels.unwrap_or(d.max_texels),
            max_image_side: self.max_image_side.unwrap_or(d.max_image_side),
            max_spp: self.max_spp.unwrap_or(d.max_spp),
        })
    }
}

#[derive(Subcommand)]
enum Command {
    /// Project an environment map onto spherical harmonics.
    Sh(sh::ShArgs),
    /// Bake an IBL bundle: SH, irradiance cube, prefiltered specular cube, DFG table.
    Bake(bake::BakeArgs),
    /// Convert an environment map between layouts.
    Convert(convert::ConvertArgs),
    /// Bake per-vertex PRT transfer vectors of a diffuse mesh.
    Prt(prt::PrtArgs),
    /// Render a scene with the real-time GPU renderer (headless) to PNG or EXR.
    Render(render::RenderArgs),
    /// Interactive viewer: orbit camera, environment and material controls.
    #[cfg(feature = "viewer")]
    View(cli::view::ViewArgs),
    /// Path-trace a scene (a scene file or one case of a cases.json) to EXR.
    Trace(trace::TraceArgs),
    /// Compare two EXR images (bias, relative errors, RMSE, PSNR, z-scores).
    Compare(compare::CompareArgs),
    /// Render every case of a cases.json and compare with its reference.
    Validate(validate::ValidateArgs),
    /// Benchmarks (wall-clock medians, figures as ratios against a baseline in the same run).
    Bench(bench::BenchArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The limits are named by their own flags (`max_spp` is --max-spp here, while the
    // paper bench's `max_spp` setting is --spp-limit: a separate namespace from flag_of's).
    glint_core::limits::set_naming(|limit| format!("--{}", limit.replace('_', "-")));
    if let Err(e) = cli.limits.apply() {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    // Ctrl-C: remove the temporary files and folders of writes in flight (outputs already
    // in place stay as they were), then exit with 130 as a shell does for SIGINT.
    let _ = ctrlc::set_handler(|| {
        let _held = glint_core::encode::temporaries::remove_all();
        eprintln!("error: interrupted; no output was written or replaced");
        std::process::exit(130);
    });
    let result = match cli.command {
        Command::Sh(a) => sh::run(a),
        Command::Bake(a) => bake::run(a),
        Command::Convert(a) => convert::run(a),
        Command::Prt(a) => prt::run(a),
        Command::Render(a) => render::run(a),
        #[cfg(feature = "viewer")]
        Command::View(a) => cli::view::run(a),
        Command::Trace(a) => trace::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Bench(a) => bench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(if is_runtime_failure(&e) { 1 } else { 2 })
        }
    }
}

/// The error and its causes on one line, each cause once (glint's errors already quote
/// their I/O cause, which the chain lists again).
fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        // A library's settings field, named by the flag that set it.
        let text = match cause.downcast_ref() {
            Some(glint_core::Error::Setting { field, message }) => {
                format!("{}: {message}", cli::args::flag_of(field))
            }
            _ => cause.to_string(),
        };
        if !line.ends_with(&text) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(&text);
        }
    }
    line
}

/// A runtime failure (exit 1) rather than bad input (exit 2): a GPU error, or a write the
/// system could not complete (disk full, quota, I/O error).
fn is_runtime_failure(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        if matches!(c.downcast_ref(), Some(glint_core::Error::Gpu(_))) {
            return true;
        }
        c.downcast_ref::<std::io::Error>().is_some_and(|io| {
            io.kind() == std::io::ErrorKind::StorageFull
                || io.kind() == std::io::ErrorKind::QuotaExceeded
                || io.raw_os_error() == Some(5) // EIO
        })
    })
}
