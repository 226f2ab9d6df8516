//! `glint bench`: wall-clock benchmarks whose figures are ratios against a baseline
//! measured in the same run (the machines are shared and noisy).

use anyhow::Result;
use clap::{Args, Subcommand};
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::sh::project::{project, streaming_sum};
use glint_core::RgbImage;
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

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
}

#[derive(Serialize)]
struct ShCase {
    width: usize,
    height: usize,
    order: usize,
    project_ms: f64,
    stream_ms: f64,
    ratio: f64,
}

#[derive(Serialize)]
struct ShBench {
    cases: Vec<ShCase>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// A deterministic synthetic HDR map: smooth sky gradient plus a bright "sun" and noise.
fn synthetic_map(w: usize, h: usize) -> RgbImage {
    let mut img = RgbImage::new(w, h);
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    for y in 0..h {
        for x in 0..w {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let n = (s >> 40) as f32 / (1u64 << 24) as f32;
            let sky = 1.0 - y as f32 / h as f32;
            let sun = if (x as i64 - (w / 3) as i64).abs() < 6 && (y as i64 - (h / 4) as i64).abs() < 6 { 5e4 } else { 0.0 };
            *img.get_mut(x, y) = [sky * 0.6 + 0.1 * n + sun, sky * 0.8 + 0.1 * n + sun, sky + 0.1 * n + sun];
        }
    }
    img
}

pub fn run(args: BenchArgs) -> Result<()> {
    match args.what {
        BenchWhat::Sh { json, reps } => bench_sh(json, reps.max(3)),
    }
}

fn bench_sh(json: bool, reps: usize) -> Result<()> {
    let mut cases = vec![];
    for (w, h) in [(2048usize, 1024usize), (4096, 2048)] {
        let env = EnvMap::latlong(synthetic_map(w, h), LatLongRows::Centre);
        for order in [2usize, 8] {
            // Warm-up, then interleave the two measurements so that machine noise hits both.
            black_box(project(&env, order));
            black_box(streaming_sum(&env.images()[0]));
            let (mut tp, mut ts) = (vec![], vec![]);
            for _ in 0..reps {
                let t = Instant::now();
                black_box(streaming_sum(black_box(&env.images()[0])));
                ts.push(t.elapsed().as_secs_f64() * 1e3);
                let t = Instant::now();
                black_box(project(black_box(&env), order));
                tp.push(t.elapsed().as_secs_f64() * 1e3);
            }
            let (p, s) = (median(tp), median(ts));
            cases.push(ShCase { width: w, height: h, order, project_ms: p, stream_ms: s, ratio: p / s });
        }
    }
    let threads = rayon::current_num_threads();
    if json {
        println!("{}", serde_json::to_string_pretty(&ShBench { cases })?);
    } else {
        println!("SH projection vs streaming sum ({threads} threads, median of {reps})");
        println!("{:>10} {:>6} {:>12} {:>12} {:>7}", "size", "order", "project ms", "stream ms", "ratio");
        for c in &cases {
            println!(
                "{:>10} {:>6} {:>12.3} {:>12.3} {:>7.2}",
                format!("{}x{}", c.width, c.height),
                c.order,
                c.project_ms,
                c.stream_ms,
                c.ratio
            );
        }
    }
    Ok(())
}
