//! `glint bench sh`: SH projection against a streaming sum over the same buffer (the
//! memory-bandwidth floor), interleaved so that machine noise hits both.

use super::{median, synthetic_map};
use anyhow::Result;
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::sh::project::{project, streaming_sum};
use serde::Serialize;
use std::hint::black_box;
use web_time::Instant;

/// One map size and order (fields: docs/cli.md, `glint bench sh --json`).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct ShCase {
    pub width: usize,
    pub height: usize,
    pub order: usize,
    pub project_ms: f64,
    pub stream_ms: f64,
    pub ratio: f64,
}

/// The report.
#[derive(Serialize)]
pub struct ShBench {
    /// Every size and order.
    pub cases: Vec<ShCase>,
    /// Worker threads.
    #[serde(skip)]
    pub threads: usize,
    /// Timed repetitions per case (the median is reported).
    #[serde(skip)]
    pub reps: usize,
}

/// Runs the benchmark with `reps` timed repetitions per case (at least 3).
pub fn run(reps: usize) -> Result<ShBench> {
    let reps = reps.max(3);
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
    Ok(ShBench {
        cases,
        threads: rayon::current_num_threads(),
        reps,
    })
}
