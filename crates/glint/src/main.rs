//! glint: physically based image-based lighting from HDR environment maps.
//!
//! Every subcommand prints one line `error: <file>: <fault>` and exits with status 2 on
//! bad input and 1 on a runtime failure (a GPU error); outputs are written atomically
//! (temp file, then rename).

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
            eprintln!("error: {e:#}");
            let runtime = e
                .chain()
                .any(|c| matches!(c.downcast_ref(), Some(glint_core::Error::Gpu(_))));
            ExitCode::from(if runtime { 1 } else { 2 })
        }
    }
}
