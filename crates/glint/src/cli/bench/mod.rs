//! `glint bench`: wall-clock benchmarks whose figures are ratios against a baseline
//! measured in the same run (the machines are shared and noisy).

mod bake;
mod frame;
mod ladders;
mod paper;
mod prt;
mod sh;
mod trace;

use crate::cli::args::ScatteringArg;
use anyhow::Result;
use clap::{Args, Subcommand};

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchWhat,
}

#[derive(Subcommand)]
pub enum BenchWhat {
    /// SH projection of synthetic 2048×1024 and 4096×2048 lat-long maps against a plain
    /// streaming sum over the same buffer.
    Sh {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Timed repetitions per case (median reported).
        #[arg(long, default_value_t = 15)]
        reps: usize,
    },
    /// Bake a 1024×512 lat-long map to a 256² cube with 1024 samples per texel and a 128²
    /// DFG table: wall time per stage, accuracy against the brute-force convolution, and
    /// (with --peer) the Rust peer forge-ibl-bake measured side by side.
    Bake {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Repetitions (median reported).
        #[arg(long, default_value_t = 3)]
        reps: usize,
        /// Map to bake (default: the bundled venice_sunset_1k.hdr).
        #[arg(long)]
        input: Option<std::path::PathBuf>,
        /// Also run `forge-ibl-bake` (if installed) with the same parameters.
        #[arg(long)]
        peer: bool,
        /// The error target of glint's specular sample counts (as `glint bake
        /// --sample-error`; 0: 1024 samples at every level).
        #[arg(long, default_value_t = glint_core::ibl::bundle::DEFAULT_SAMPLE_ERROR)]
        sample_error: f64,
    },
    /// BVH build time, shadow rays per second and the shadowed PRT bake (order 2, 1024
    /// rays per vertex) on the paper teapot.
    Prt {
        #[arg(long)]
        json: bool,
    },
    /// Path-traced samples per second on case 6 (the teapot) of a cases.json.
    Trace {
        #[arg(long)]
        json: bool,
        /// cases.json (default ../shared/references/cases.json).
        #[arg(long)]
        cases: Option<std::path::PathBuf>,
        /// Samples per pixel (with --peer: 1024 unless given).
        #[arg(long)]
        spp: Option<u32>,
        /// Also render a rough metal sphere and the teapot with Mitsuba 3 at the same spp
        /// and report the efficiency ratio (relative variance × render time).
        #[arg(long)]
        peer: bool,
        /// Python with Mitsuba 3 for --peer (default: $GLINT_MITSUBA_PYTHON, else
        /// target/mitsuba-venv, made when missing).
        #[arg(long)]
        python: Option<std::path::PathBuf>,
        /// Scattering of the microfacet materials (default: the case's; not with --peer,
        /// whose Mitsuba renders scatter once).
        #[arg(long, value_enum, conflicts_with = "peer")]
        scattering: Option<ScatteringArg>,
    },
    /// Real-time frames of a scene (default `paper`) at 1280×720 and 1920×1080, SH and PRT
    /// diffuse, 1× and 4× MSAA, on the adapter found: median of submitted-and-completed
    /// frames.
    Frame {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Timed frames per case (median reported).
        #[arg(long, default_value_t = 30)]
        frames: usize,
        /// Built-in scene or scene file.
        #[arg(long, default_value = "paper")]
        scene: String,
        /// Frame sizes, comma-separated WxH.
        #[arg(long, default_value = "1280x720,1920x1080")]
        sizes: String,
        /// MSAA sample counts, comma-separated (1 or 4 each).
        #[arg(long, default_value = "1,4")]
        msaa: String,
        /// Modes to time, comma-separated (default: all of sh, prt, prt-nocull, prt+fis16,
        /// prt+fis64, prt+fis64-norays, prt+lights, prt+lights+shadows; named only:
        /// prt+fis64+per-sample, prt+fis64+quality).
        #[arg(long)]
        modes: Option<String>,
        /// Scattering of the microfacet materials (default: the scene's).
        #[arg(long, value_enum)]
        scattering: Option<ScatteringArg>,
    },
    /// Each engine's roughness ladder and lookup (Bevy/Khronos, Filament, three.js, glint),
    /// baked by glint's prefilter and read by the engine's lookup, against the brute-force
    /// GGX convolution at perceptual roughness 0.05 … 1.
    Ladders {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Face size of level 0.
        #[arg(long, default_value_t = 256)]
        size: usize,
        /// Importance samples per texel.
        #[arg(long, default_value_t = 1024)]
        samples: u32,
        /// Map (default: the bundled venice_sunset_1k.hdr).
        #[arg(long)]
        map: Option<std::path::PathBuf>,
    },
    /// The paper's cost claims measured: the SH projection of a 2048×2048 map, eq. 8 per
    /// pixel against the SH dot product, and the path tracer's time to the real-time
    /// renderer's error on reference cases (docs/paper-reproduction.md is its --doc).
    Paper {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// cases.json with references (default ../shared/references/cases.json).
        #[arg(long)]
        cases: Option<std::path::PathBuf>,
        /// Cases to time against the path tracer (names containing these, comma-separated).
        #[arg(long, default_value = "s3,s5,s6")]
        only: String,
        /// Side of the square (angular probe) map of parts 1 and 2.
        #[arg(long, default_value_t = 2048)]
        probe_size: usize,
        /// Pixels (normals) of the eq. 8 comparison.
        #[arg(long, default_value_t = 256)]
        pixels: usize,
        /// Highest spp the path tracer tries.
        #[arg(long, default_value_t = 4096)]
        spp_limit: u32,
        /// Timed repetitions (medians reported).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Write this Markdown report (docs/paper-reproduction.md) and its images in
        /// images/paper/ beside it.
        #[arg(long)]
        doc: Option<std::path::PathBuf>,
        /// No progress on stderr.
        #[arg(short, long)]
        quiet: bool,
    },
}

pub fn run(args: BenchArgs) -> Result<()> {
    match args.what {
        BenchWhat::Sh { json, reps } => sh::print(&glint::bench::sh::run(reps)?, json),
        BenchWhat::Bake {
            json,
            reps,
            input,
            peer,
            sample_error,
        } => bake::print(
            &glint::bench::bake::run(reps.max(1), input, peer, sample_error)?,
            json,
        ),
        BenchWhat::Prt { json } => prt::print(&glint::bench::prt::run()?, json),
        BenchWhat::Trace {
            json,
            spp,
            peer: true,
            python,
            ..
        } => trace::print_peer(
            &glint::bench::trace::run_peer(spp.unwrap_or(1024), python)?,
            json,
        ),
        BenchWhat::Trace {
            json,
            cases,
            spp,
            scattering,
            ..
        } => trace::print(
            &glint::bench::trace::run(cases, spp.unwrap_or(64), scattering.map(Into::into))?,
            json,
        ),
        BenchWhat::Frame {
            json,
            frames,
            scene,
            sizes,
            msaa,
            modes,
            scattering,
        } => frame::run(
            json,
            frames.max(3),
            scene,
            &sizes,
            &msaa,
            modes.as_deref(),
            scattering.map(Into::into),
        ),
        BenchWhat::Ladders {
            json,
            size,
            samples,
            map,
        } => ladders::print(&glint::bench::ladders::run(size, samples, map)?, json),
        BenchWhat::Paper {
            json,
            cases,
            only,
            probe_size,
            pixels,
            spp_limit,
            repeats,
            doc,
            quiet,
        } => paper::bench_paper(paper::PaperArgs {
            json,
            cases,
            only,
            probe_size,
            pixels,
            max_spp: spp_limit,
            repeats,
            doc,
            quiet,
        }),
    }
}
