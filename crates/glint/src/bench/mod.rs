//! The benchmarks of `glint bench` (docs/benchmarks.md, docs/cli.md): each runs its cases,
//! timing every figure against a baseline or a peer measured in the same run (the machines
//! are shared and noisy), and returns a report; the CLI prints it as text or JSON. Harness
//! code (it runs peers, Python and files), so its errors are `anyhow`'s.

pub mod bake;
pub mod frame;
pub mod ladders;
pub mod prt;
pub mod sh;
pub mod trace;

pub use crate::paper::median;
use glint_core::RgbImage;

/// A deterministic synthetic HDR map: smooth sky gradient plus a bright "sun" and noise.
pub fn synthetic_map(w: usize, h: usize) -> RgbImage {
    let mut img = RgbImage::new(w, h);
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    for y in 0..h {
        for x in 0..w {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let n = (s >> 40) as f32 / (1u64 << 24) as f32;
            let sky = 1.0 - y as f32 / h as f32;
            let sun =
                if (x as i64 - (w / 3) as i64).abs() < 6 && (y as i64 - (h / 4) as i64).abs() < 6 {
                    5e4
                } else {
                    0.0
                };
            *img.get_mut(x, y) = [
                sky * 0.6 + 0.1 * n + sun,
                sky * 0.8 + 0.1 * n + sun,
                sky + 0.1 * n + sun,
            ];
        }
    }
    img
}
