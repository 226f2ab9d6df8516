//! `glint bench sh`: SH projection against a streaming sum over the same buffer.

use super::{median, synthetic_map};
use anyhow::Result;
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::sh::project::{project, streaming_sum};
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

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

pub fn bench_sh(json: bool, reps: usize) -> Result<()> {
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
            cases.push(ShCase {
                width: w,
                height: h,
                order,
                project_ms: p,
                stream_ms: s,
                ratio: p / s,
            });
        }
    }
    let threads = rayon::current_num_threads();
    if json {
        println!("{}", serde_json::to_string_pretty(&ShBench { cases })?);
    } else {
        println!("SH projection vs streaming sum ({threads} threads, median of {reps})");
        println!(
            "{:>10} {:>6} {:>12} {:>12} {:>7}",
            "size", "order", "project ms", "stream ms", "ratio"
        );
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
