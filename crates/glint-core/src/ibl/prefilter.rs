//! Specular prefilter (split sum, n = v = r; Karis 2013) with filtered importance sampling
//! (Křivánek & Colbert 2007).
//!
//! Level k of the output (faces of size max(1, size >> k)) holds, for each texel direction
//! n, the lobe-weighted mean radiance
//!   P(n, r) = ∫ L(l) D(h) (n·l)⁺ dl / ∫ D(h) (n·l)⁺ dl,   h = normalize(n + l),
//! for roughness r_k = k/(levels − 1) (Beckmann m or GGX α = r_k): level 0 (r = 0) is the
//! unfiltered mirror map. It is estimated from N half vectors h_i ~ D(h)(n·h) (Hammersley,
//! the same set for every texel), l_i = 2(n·h_i)h_i − n, weights (n·l_i)⁺; each sample is
//! read from the source mip whose texel solid angle matches the sample's,
//! lod = ½ log₂(Ω_s/Ω_p) + 1 with Ω_s = 1/(N·pdf(l_i)) = 4/(N·D(h_i)) and Ω_p the source's
//! level-0 texel solid angle 4π/(6 S²). This is what keeps a 60000 cd/m² sun smooth.

use super::cubemap::CubeMips;
use crate::brdf::microfacet::{d, Distribution};
use crate::brdf::sampling::half_vector;
use crate::brdf::sequence::hammersley;
use crate::brdf::Frame;
use crate::envmap::{cube, EnvMap};
use crate::reference::TexelSoa;
use crate::{Error, Result, RgbImage};
use glam::DVec3;
use rayon::prelude::*;

/// Prefilter parameters.
#[derive(Clone, Copy, Debug)]
pub struct PrefilterParams {
    /// Edge of level 0 (a power of two ≥ 1).
    pub size: usize,
    /// Importance samples per texel.
    pub samples: u32,
    /// Lobe model.
    pub distribution: Distribution,
}

/// Roughness of level `k` of a chain of `levels` levels: k/(levels − 1).
pub fn roughness_for_level(k: usize, levels: usize) -> f64 {
    if levels <= 1 {
        0.0
    } else {
        k as f64 / (levels - 1) as f64
    }
}

/// One precomputed sample of the lobe in the local frame (n = +Z).
#[derive(Clone, Copy, Debug)]
struct LobeSample {
    l: DVec3,
    weight: f64,
    lod: f64,
}

fn lobe_samples(r: f64, n: u32, dist: Distribution, source_size: usize, source_levels: usize) -> Vec<LobeSample> {
    let omega_p = 4.0 * std::f64::consts::PI / (6.0 * (source_size * source_size) as f64);
    (0..n)
        .filter_map(|i| {
            let h = half_vector(dist, hammersley(i, n), r).dir;
            let l = 2.0 * h.z * h - DVec3::Z;
            if l.z <= 0.0 {
                return None;
            }
            let dh = d(dist, h.z, r);
            let omega_s = 4.0 / (n as f64 * dh.max(1e-300));
            let lod = (0.5 * (omega_s / omega_p).log2() + 1.0).clamp(0.0, (source_levels - 1) as f64);
            Some(LobeSample { l, weight: l.z, lod })
        })
        .collect()
}

/// The prefiltered specular cube of `source` (a cube with mips of the environment) and the
/// roughness of each level.
pub fn prefilter(source: &CubeMips, params: PrefilterParams) -> Result<(CubeMips, Vec<f64>)> {
    if params.size == 0 || !params.size.is_power_of_two() {
        return Err(Error::Invalid(format!("cube size {} must be a power of two ≥ 1", params.size)));
    }
    if params.samples == 0 {
        return Err(Error::Invalid("samples must be at least 1".into()));
    }
    let levels = CubeMips::full_chain(params.size);
    let src_size = source.size();
    let src_levels = source.levels.len();
    let mut out = Vec::with_capacity(levels);
    let mut roughness = Vec::with_capacity(levels);
    for k in 0..levels {
        let s = (params.size >> k).max(1);
        let r = roughness_for_level(k, levels);
        roughness.push(r);
        let samples = if k == 0 { vec![] } else { lobe_samples(r, params.samples, params.distribution, src_size, src_levels) };
        let wsum: f64 = samples.iter().map(|s| s.weight).sum();
        let faces: Vec<RgbImage> = (0..6)
            .into_par_iter()
            .map(|f| {
                let mut img = RgbImage::new(s, s);
                img.pixels.par_chunks_mut(s).enumerate().for_each(|(y, row)| {
                    for (x, px) in row.iter_mut().enumerate() {
                        let n = cube::direction(f, s, x as f64 + 0.5, y as f64 + 0.5);
                        if k == 0 {
                            // Mirror level: the source at this size (a plain resample).
                            *px = source.sample(n, (src_size as f64 / s as f64).log2());
                            continue;
                        }
                        let frame = Frame::from_normal(DVec3::from_array(n));
                        let mut acc = [0f64; 3];
                        for smp in &samples {
                            let l = frame.to_world(smp.l);
                            let v = source.sample(l.to_array(), smp.lod);
                            acc[0] += smp.weight * v[0] as f64;
                            acc[1] += smp.weight * v[1] as f64;
                            acc[2] += smp.weight * v[2] as f64;
                        }
                        *px = [(acc[0] / wsum) as f32, (acc[1] / wsum) as f32, (acc[2] / wsum) as f32];
                    }
                });
                img
            })
            .collect();
        out.push(faces);
    }
    Ok((CubeMips { levels: out }, roughness))
}

/// Brute-force P(n, r) in f64 over every texel of the source map (the definition in the
/// module doc, with the texels' exact solid angles). r = 0 returns the nearest texel.
pub fn prefiltered_reference(env: &EnvMap, texels: &TexelSoa, n: [f64; 3], r: f64, dist: Distribution) -> [f64; 3] {
    if r == 0.0 {
        let (k, x, y) = env.nearest_texel(n);
        return env.images()[k].get(x, y).map(|v| v as f64);
    }
    let nv = DVec3::from_array(n);
    let chunk = 4096;
    let parts: Vec<[f64; 4]> = (0..texels.x.len().div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let mut a = [0f64; 4];
            for i in c * chunk..((c + 1) * chunk).min(texels.x.len()) {
                let l = DVec3::new(texels.x[i], texels.y[i], texels.z[i]);
                let nl = nv.dot(l);
                if nl <= 0.0 {
                    continue;
                }
                let h = (nv + l).normalize();
                // texels.r/g/b hold L_i·ΔΩ_i; the denominator takes ΔΩ_i itself.
                let w = d(dist, nv.dot(h), r) * nl;
                let om = texels.omega[i];
                a[0] += w * texels.r[i];
                a[1] += w * texels.g[i];
                a[2] += w * texels.b[i];
                a[3] += w * om;
            }
            a
        })
        .collect();
    let mut t = [0f64; 4];
    for p in parts {
        for k in 0..4 {
            t[k] += p[k];
        }
    }
    [t[0] / t[3], t[1] / t[3], t[2] / t[3]]
}
