//! `glint bench ladders`: each engine's roughness ladder and lookup pair, measured. Every
//! peer's chain is baked by glint's prefilter (GGX, filtered importance sampling, the same
//! samples) with the roughness per level and the last face size that engine's bake
//! uses; the lookup is the engine's shader line (trilinear across levels, as a GPU
//! samples); the answer is the brute-force GGX convolution of the map at that roughness.
//! The roughness grid runs between the levels too, where the ladders differ.
//!
//! | peer | ladder (level k of L) | last face | lookup for perceptual r |
//! |---|---|---|---|
//! | Bevy 0.20, Khronos Sample Viewer | r = k/(L−1) | 16 | r·(L−1) |
//! | Filament 1.53 (cmgen) | r = 1 − √(1 − k/(L−1)) | 16 | (L−1)·r(2 − r) |
//! | three.js r187 (PMREMGenerator) | r = 1 − √(1 − k/(L−1)) (`lodToRoughness`) | 8 (`LOD_MIN` = 3) | `ENVMAP_MAX_LOD`·r(2 − r) (`roughnessToMip`) |
//! | glint texel-matched | α = 2^(k−(L−1)) | 4 | its exact inverse |
//! | glint linear (earlier bundles) | α = k/(L−1) | 1 | α·(L−1) |

use anyhow::Result;
use glint_core::brdf::Distribution;
use glint_core::envmap::{EnvMap, LatLongRows, LoadOptions};
use glint_core::ibl::prefilter::{prefilter, prefiltered_reference, PrefilterParams};
use glint_core::ibl::{CubeMips, RoughnessLadder};
use glint_core::image::luminance;
use glint_core::reference::texels;
use serde::Serialize;
use web_time::Instant;

/// A peer: its ladder, last face and lookup (perceptual r, levels) → lod.
struct Peer {
    name: &'static str,
    ladder: RoughnessLadder,
    min_face: usize,
    lookup: fn(f64, usize) -> f64,
}

const PEERS: [Peer; 5] = [
    Peer {
        name: "bevy / khronos",
        ladder: RoughnessLadder::PerceptualLinear,
        min_face: 16,
        // environment_map.wesl: perceptual_roughness * f32(smallest_specular_mip_level);
        // ibl.glsl: roughness * float(u_MipCount - 1).
        lookup: |r, levels| r * (levels - 1) as f64,
    },
    Peer {
        name: "filament",
        ladder: RoughnessLadder::FilamentQuadratic,
        min_face: 16,
        // light_indirect.fs: iblRoughnessOneLevel * r * (2.0 - r).
        lookup: |r, levels| (levels - 1) as f64 * r * (2.0 - r),
    },
    Peer {
        name: "three.js",
        ladder: RoughnessLadder::FilamentQuadratic,
        min_face: 8,
        // envmap_common_pars_fragment: ENVMAP_MAX_LOD * r * (2.0 - r).
        lookup: |r, levels| (levels - 1) as f64 * r * (2.0 - r),
    },
    Peer {
        name: "glint texel-matched",
        ladder: RoughnessLadder::TexelMatched,
        min_face: 4,
        lookup: |r, levels| RoughnessLadder::TexelMatched.level(r * r, levels),
    },
    Peer {
        name: "glint linear",
        ladder: RoughnessLadder::Linear,
        min_face: 1,
        lookup: |r, levels| RoughnessLadder::Linear.level(r * r, levels),
    },
];

/// One peer's ladder and its error (fields: docs/cli.md).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct PeerResult {
    pub peer: &'static str,
    pub ladder: &'static str,
    pub levels: usize,
    pub last_face: usize,
    /// Mean relative luminance error over every roughness and direction.
    pub mean_rel_error: f64,
    /// The largest.
    pub max_rel_error: f64,
    /// Mean relative error per perceptual roughness of `roughness`.
    pub by_roughness: Vec<f64>,
    pub bake_ms: f64,
}

/// The report (fields: docs/cli.md, `glint bench ladders --json`).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct LaddersBench {
    pub map: String,
    pub size: usize,
    pub samples: u32,
    pub directions: usize,
    /// Perceptual roughness r of the grid (GGX α = r²).
    pub roughness: Vec<f64>,
    pub peers: Vec<PeerResult>,
}

/// Runs the benchmark: GGX bakes of `map` (default: the bundled map) at face `size` with
/// `samples` per texel, one per peer's ladder.
pub fn run(size: usize, samples: u32, map: Option<std::path::PathBuf>) -> Result<LaddersBench> {
    if size < 16 || !size.is_power_of_two() || size > 1024 {
        return Err(glint_core::Error::setting(
            "size",
            format!("{size} must be a power of two in 16..=1024"),
        )
        .into());
    }
    let map = map.unwrap_or_else(|| {
        std::path::PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/venice_sunset_1k.hdr"
        ))
    });
    let env = EnvMap::load(
        &map,
        LoadOptions {
            layout: None,
            rows: LatLongRows::Centre,
        },
    )?
    .env;
    let soa = texels(&env);
    let source = CubeMips::from_env(&env, 512.max(size))?;
    let directions = glint_core::sphere::fibonacci_sphere(24);
    // Perceptual roughness 0.05 … 1, between and on the levels of every ladder.
    let roughness: Vec<f64> = (1..=20).map(|i| i as f64 * 0.05).collect();
    let truth: Vec<Vec<f64>> = roughness
        .iter()
        .map(|r| {
            directions
                .iter()
                .map(|d| {
                    luminance(prefiltered_reference(
                        &env,
                        &soa,
                        *d,
                        r * r,
                        Distribution::Ggx,
                    ))
                })
                .collect()
        })
        .collect();
    let mut peers = vec![];
    for p in &PEERS {
        let params = PrefilterParams {
            size,
            samples,
            error_target: 0.0,
            distribution: Distribution::Ggx,
            ladder: p.ladder,
            min_face: p.min_face.min(size),
        };
        let t = Instant::now();
        let (cube, _) = prefilter(&source, params)?;
        let bake_ms = t.elapsed().as_secs_f64() * 1e3;
        let levels = cube.levels.len();
        let mut all = vec![];
        let mut by_roughness = vec![];
        for (ri, r) in roughness.iter().enumerate() {
            let lod = (p.lookup)(*r, levels);
            let errs: Vec<f64> = directions
                .iter()
                .zip(&truth[ri])
                .map(|(d, want)| {
                    let got = luminance(cube.sample(*d, lod).map(|c| c as f64));
                    (got - want).abs() / want
                })
                .collect();
            by_roughness.push(errs.iter().sum::<f64>() / errs.len() as f64);
            all.extend(errs);
        }
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        let max = all.iter().cloned().fold(0.0, f64::max);
        peers.push(PeerResult {
            peer: p.name,
            ladder: p.ladder.name(),
            levels,
            last_face: (size >> (levels - 1)).max(1),
            mean_rel_error: mean,
            max_rel_error: max,
            by_roughness,
            bake_ms,
        });
    }
    Ok(LaddersBench {
        map: map.display().to_string(),
        size,
        samples,
        directions: directions.len(),
        roughness,
        peers,
    })
}
