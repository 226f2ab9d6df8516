//! Specular prefilter (split sum, n = v = r; Karis 2013) with filtered importance sampling
//! (Křivánek & Colbert 2007).
//!
//! Level k of the output (faces of size max(1, size >> k)) holds, for each texel direction
//! n, the lobe-weighted mean radiance
//!   P(n, r) = ∫ L(l) D(h) (n·l)⁺ dl / ∫ D(h) (n·l)⁺ dl,   h = normalize(n + l),
//! for the roughness r_k its [`RoughnessLadder`] assigns to level k (Beckmann m or GGX α;
//! glint's default ladder: r_k = k/(levels − 1)): level 0 (r = 0) is the unfiltered mirror
//! map. It is estimated from N half vectors h_i ~ D(h)(n·h) (Hammersley,
//! the same set for every texel), l_i = 2(n·h_i)h_i − n, weights (n·l_i)⁺; each sample is
//! read from the source mip whose texel solid angle matches the sample's,
//! lod = ½ log₂(Ω_s/Ω_p) + 1 with Ω_s = 1/(N·pdf(l_i)) = 4/(N·D(h_i)) and Ω_p the source's
//! level-0 texel solid angle 4π/(6 S²). This is what keeps a 60000 cd/m² sun smooth.

use super::cubemap::CubeMips;
use super::ladder::RoughnessLadder;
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
    /// Importance samples per texel: the count at every level, or with `error_target`
    /// the most a level may take.
    pub samples: u32,
    /// The estimated mean relative error (luminance) each level's sample count is chosen
    /// for ([`level_sample_counts`]); 0: `samples` at every level.
    pub error_target: f64,
    /// Lobe model.
    pub distribution: Distribution,
    /// Roughness of each level.
    pub ladder: RoughnessLadder,
    /// Face size of the last level (1: the full chain down to 1×1; a power of two).
    pub min_face: usize,
}

impl PrefilterParams {
    /// Levels of the chain: from `size` down to `min_face` (at least one).
    pub fn levels(&self) -> usize {
        let full = CubeMips::full_chain(self.size);
        let dropped = CubeMips::full_chain(self.min_face.clamp(1, self.size.max(1))) - 1;
        full - dropped
    }
}

/// One precomputed sample of the lobe in the local frame (n = +Z).
#[derive(Clone, Copy, Debug)]
struct LobeSample {
    l: DVec3,
    weight: f64,
    lod: f64,
}

fn lobe_samples(
    r: f64,
    n: u32,
    dist: Distribution,
    source_size: usize,
    source_levels: usize,
) -> Vec<LobeSample> {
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
            let lod =
                (0.5 * (omega_s / omega_p).log2() + 1.0).clamp(0.0, (source_levels - 1) as f64);
            Some(LobeSample {
                l,
                weight: l.z,
                lod,
            })
        })
        .collect()
}

/// A lobe sample prepared for the inner loop: direction (local, f32), weight, and the
/// source level pair (level, level+1) with the blend between them.
#[derive(Clone, Copy)]
struct FastSample {
    l: [f32; 3],
    weight: f32,
    level: usize,
    frac: f32,
}

/// The inner-loop form of `samples`: f32 direction and weight, and the source level pair
/// (⌊lod⌋ clamped to the chain) with the blend towards the next level.
fn fast_samples(samples: &[LobeSample], src_levels: usize) -> Vec<FastSample> {
    samples
        .iter()
        .map(|s| {
            let l0 = s.lod.floor().min((src_levels - 1) as f64);
            FastSample {
                l: [s.l.x as f32, s.l.y as f32, s.l.z as f32],
                weight: s.weight as f32,
                level: l0 as usize,
                frac: (s.lod - l0) as f32,
            }
        })
        .collect()
}

/// The source cube in one contiguous f32 array per level (faces px..nz), for the
/// prefilter's inner loop: face selection by the major axis, clamp-to-edge bilinear taps.
struct FastCube {
    /// (face size, texels of faces px..nz as RGBA with A unused, 16-byte aligned SIMD)
    levels: Vec<(usize, Vec<glam::Vec4>)>,
}

impl FastCube {
    fn new(c: &CubeMips) -> Self {
        FastCube {
            levels: c
                .levels
                .iter()
                .map(|l| {
                    (
                        l[0].width,
                        l.iter()
                            .flat_map(|f| {
                                f.pixels
                                    .iter()
                                    .map(|p| glam::Vec4::new(p[0], p[1], p[2], 0.0))
                            })
                            .collect(),
                    )
                })
                .collect(),
        }
    }

    #[cfg(test)]
    #[inline(always)]
    fn bilinear(&self, level: usize, face: usize, s: f32, t: f32) -> glam::Vec4 {
        let (n, data) = (self.levels[level].0, &self.levels[level].1);
        let maxc = (n - 1) as f32;
        let x = (s * n as f32 - 0.5).clamp(0.0, maxc);
        let y = (t * n as f32 - 0.5).clamp(0.0, maxc);
        let (x0, y0) = (x as usize, y as usize); // x, y ≥ 0: truncation is floor
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let (x1, y1) = ((x0 + 1).min(n - 1), (y0 + 1).min(n - 1));
        let base = face * n * n;
        let row0 = &data[base + y0 * n..base + y0 * n + n];
        let row1 = &data[base + y1 * n..base + y1 * n + n];
        let top = row0[x0].lerp(row0[x1], fx);
        let bot = row1[x0].lerp(row1[x1], fx);
        top.lerp(bot, fy)
    }

    #[cfg(test)]
    #[inline(always)]
    fn trilinear(&self, d: glam::Vec3, level: usize, frac: f32) -> glam::Vec4 {
        let (face, s, t) = cube::face_st_f32([d.x, d.y, d.z]);
        let a = self.bilinear(level, face, s, t);
        if frac == 0.0 || level + 1 >= self.levels.len() {
            return a;
        }
        a.lerp(self.bilinear(level + 1, face, s, t), frac)
    }
}

/// Four lobe samples in structure-of-arrays form, all reading the same pair of source
/// levels (`level`, `level` + 1); padding lanes have weight 0.
struct SampleQuad {
    lx: glam::Vec4,
    ly: glam::Vec4,
    lz: glam::Vec4,
    w: glam::Vec4,
    frac: [f32; 4],
    level: usize,
}

/// Groups samples by source level, four at a time.
fn quads(fast: &[FastSample]) -> Vec<SampleQuad> {
    let mut sorted: Vec<FastSample> = fast.to_vec();
    sorted.sort_by_key(|s| s.level);
    let mut out = vec![];
    for group in sorted.chunk_by(|a, b| a.level == b.level) {
        for c in group.chunks(4) {
            let mut q = SampleQuad {
                lx: glam::Vec4::ZERO,
                ly: glam::Vec4::ZERO,
                lz: glam::Vec4::ONE,
                w: glam::Vec4::ZERO,
                frac: [0.0; 4],
                level: c[0].level,
            };
            for (j, smp) in c.iter().enumerate() {
                q.lx[j] = smp.l[0];
                q.ly[j] = smp.l[1];
                q.lz[j] = smp.l[2];
                q.w[j] = smp.weight;
                q.frac[j] = smp.frac;
            }
            out.push(q);
        }
    }
    out
}

/// [`prefilter_texel`] four samples at a time: rotation into the texel's frame, face
/// selection by the major axis and face coordinates in SIMD, then the bilinear taps per
/// lane. Same arithmetic per sample as the scalar path.
#[inline(never)]
fn prefilter_texel4(src: &FastCube, quads: &[SampleQuad], n: [f64; 3]) -> [f32; 3] {
    use glam::Vec4;
    let frame = Frame::from_normal(DVec3::from_array(n));
    let (t, b, nn) = (frame.t.as_vec3(), frame.b.as_vec3(), frame.n.as_vec3());
    let zero = Vec4::ZERO;
    let mut acc = Vec4::ZERO;
    for q in quads {
        let dx = q.lx * t.x + q.ly * b.x + q.lz * nn.x;
        let dy = q.lx * t.y + q.ly * b.y + q.lz * nn.y;
        let dz = q.lx * t.z + q.ly * b.z + q.lz * nn.z;
        let (ax, ay, az) = (dx.abs(), dy.abs(), dz.abs());
        let xm = ax.cmpge(ay) & ax.cmpge(az);
        let ym = !xm & ay.cmpge(az);
        let (px, py, pz) = (dx.cmpgt(zero), dy.cmpgt(zero), dz.cmpgt(zero));
        let ma = Vec4::select(xm, ax, Vec4::select(ym, ay, az));
        let sc = Vec4::select(
            xm,
            Vec4::select(px, -dz, dz),
            Vec4::select(ym, dx, Vec4::select(pz, dx, -dx)),
        );
        let tc = Vec4::select(xm, -dy, Vec4::select(ym, Vec4::select(py, dz, -dz), -dy));
        let face = Vec4::select(
            xm,
            Vec4::select(px, Vec4::splat(0.0), Vec4::splat(1.0)),
            Vec4::select(
                ym,
                Vec4::select(py, Vec4::splat(2.0), Vec4::splat(3.0)),
                Vec4::select(pz, Vec4::splat(4.0), Vec4::splat(5.0)),
            ),
        );
        let inv = Vec4::splat(0.5) / ma;
        let s = sc * inv + Vec4::splat(0.5);
        let tt = tc * inv + Vec4::splat(0.5);
        let levels = if q.level + 1 < src.levels.len() { 2 } else { 1 };
        let mut vals = [[Vec4::ZERO; 4]; 2];
        for (li, val) in vals.iter_mut().enumerate().take(levels) {
            let (size, data) = (src.levels[q.level + li].0, &src.levels[q.level + li].1);
            let nf = size as f32;
            let maxc = Vec4::splat(nf - 1.0);
            let x = (s * nf - Vec4::splat(0.5)).clamp(zero, maxc).to_array();
            let y = (tt * nf - Vec4::splat(0.5)).clamp(zero, maxc).to_array();
            let fa = face.to_array();
            for j in 0..4 {
                let (x0, y0) = (x[j] as usize, y[j] as usize);
                let (fx, fy) = (x[j] - x0 as f32, y[j] - y0 as f32);
                let (x1, y1) = ((x0 + 1).min(size - 1), (y0 + 1).min(size - 1));
                let base = fa[j] as usize * size * size;
                let (r0, r1) = (base + y0 * size, base + y1 * size);
                val[j] = data[r0 + x0]
                    .lerp(data[r0 + x1], fx)
                    .lerp(data[r1 + x0].lerp(data[r1 + x1], fx), fy);
            }
        }
        let w = q.w.to_array();
        for j in 0..4 {
            let v = if levels == 2 && q.frac[j] != 0.0 {
                vals[0][j].lerp(vals[1][j], q.frac[j])
            } else {
                vals[0][j]
            };
            acc += w[j] * v;
        }
    }
    [acc.x, acc.y, acc.z]
}

/// Σ_i w_i L(frame(n)·l_i, lod_i) for one output texel of direction `n`.
#[cfg(test)]
#[inline(never)]
fn prefilter_texel(src: &FastCube, samples: &[FastSample], n: [f64; 3]) -> [f32; 3] {
    let frame = Frame::from_normal(DVec3::from_array(n));
    let (t, b, nn) = (frame.t.as_vec3(), frame.b.as_vec3(), frame.n.as_vec3());
    let mut acc = glam::Vec4::ZERO;
    for smp in samples {
        let l = t * smp.l[0] + b * smp.l[1] + nn * smp.l[2];
        acc += smp.weight * src.trilinear(l, smp.level, smp.frac);
    }
    [acc.x, acc.y, acc.z]
}

/// Level 0 of the prefiltered chain (r = 0, the mirror level): `source` resampled to faces
/// of size `s` by trilinear lookups at the matching source lod.
pub fn mirror_level(source: &CubeMips, s: usize) -> Vec<RgbImage> {
    let lod = (source.size() as f64 / s as f64).log2();
    (0..6)
        .into_par_iter()
        .map(|f| {
            let mut img = RgbImage::new(s, s);
            for (i, px) in img.pixels.iter_mut().enumerate() {
                let n = cube::direction(f, s, (i % s) as f64 + 0.5, (i / s) as f64 + 0.5);
                *px = source.sample(n, lod);
            }
            img
        })
        .collect()
}

/// The lobe samples of level `k` of a `levels`-level chain in the inner-loop form the CPU
/// prefilter uses (for GPU ports): local direction (n = +Z), weight (n·l), source level
/// ⌊lod⌋ and the blend towards the next level, `count` of them (the level's entry of
/// [`level_sample_counts`]). Empty for level 0 (the mirror level).
pub fn level_samples(
    k: usize,
    levels: usize,
    params: PrefilterParams,
    source: &CubeMips,
    count: u32,
) -> Vec<([f32; 3], f32, usize, f32)> {
    if k == 0 {
        return vec![];
    }
    let r = params.ladder.roughness(k, levels);
    let src_levels = source.levels.len();
    let samples = lobe_samples(
        r,
        count.max(1),
        params.distribution,
        source.size(),
        src_levels,
    );
    fast_samples(&samples, src_levels)
        .into_iter()
        .map(|s| (s.l, s.weight, s.level, s.frac))
        .collect()
}

/// The smallest sample count a level takes under an error target.
pub const MIN_LEVEL_SAMPLES: u32 = 32;

/// Probe directions of [`level_sample_counts`]: the centres of a 4×4 grid on each face.
fn probe_directions() -> Vec<[f64; 3]> {
    (0..6)
        .flat_map(|f| {
            (0..16).map(move |i| cube::direction(f, 4, (i % 4) as f64 + 0.5, (i / 4) as f64 + 0.5))
        })
        .collect()
}

/// Importance samples for each level of the chain (0 for the mirror level 0). With
/// `params.error_target` > 0, each level takes the fewest of 32, 64, 128, … (at most
/// `params.samples`) whose estimated error is within the target: the error of N samples is
/// estimated on 96 probe directions (a 4×4 grid per face) as the mean relative luminance
/// difference between the estimates from N and from 2N samples (two independent
/// Hammersley sets; the 2N estimate is the more accurate). Narrow lobes, which each
/// sample's filtered lookup already averages over the source texels they cover, need far
/// fewer samples than wide ones. Deterministic.
pub fn level_sample_counts(source: &CubeMips, params: PrefilterParams) -> Vec<u32> {
    let levels = params.levels();
    let cap = params.samples.max(1);
    if params.error_target <= 0.0 || cap <= MIN_LEVEL_SAMPLES {
        return (0..levels).map(|k| if k == 0 { 0 } else { cap }).collect();
    }
    let fast_src = FastCube::new(source);
    let probes = probe_directions();
    let (src_size, src_levels) = (source.size(), source.levels.len());
    let luminance = |c: [f32; 3]| crate::image::luminance(c.map(f64::from));
    let estimate = |r: f64, n: u32| -> Vec<f64> {
        let fast = fast_samples(
            &lobe_samples(r, n, params.distribution, src_size, src_levels),
            src_levels,
        );
        let wsum: f32 = fast.iter().map(|s| s.weight).sum();
        let q = quads(&fast);
        probes
            .par_iter()
            .map(|&d| luminance(prefilter_texel4(&fast_src, &q, d)) / wsum.max(1e-30) as f64)
            .collect()
    };
    (0..levels)
        .map(|k| {
            if k == 0 {
                return 0;
            }
            let r = params.ladder.roughness(k, levels);
            let mut n = MIN_LEVEL_SAMPLES;
            let mut cur = estimate(r, n);
            while n < cap {
                let next = estimate(r, (2 * n).min(cap));
                let err: f64 = cur
                    .iter()
                    .zip(&next)
                    .map(|(a, b)| if *b > 0.0 { (a - b).abs() / b } else { 0.0 })
                    .sum::<f64>()
                    / probes.len() as f64;
                if err <= params.error_target {
                    return n;
                }
                n = (2 * n).min(cap);
                cur = next;
            }
            cap
        })
        .collect()
}

/// The prefiltered specular cube of `source` (a cube with mips of the environment) and the
/// roughness of each level.
pub fn prefilter(source: &CubeMips, params: PrefilterParams) -> Result<(CubeMips, Vec<f64>)> {
    prefilter_counted(source, params).map(|(c, r, _)| (c, r))
}

/// [`prefilter`], also returning the samples each level took ([`level_sample_counts`]).
pub fn prefilter_counted(
    source: &CubeMips,
    params: PrefilterParams,
) -> Result<(CubeMips, Vec<f64>, Vec<u32>)> {
    if params.size == 0 || !params.size.is_power_of_two() {
        return Err(Error::Invalid(format!(
            "cube size {} must be a power of two ≥ 1",
            params.size
        )));
    }
    if params.samples == 0 {
        return Err(Error::Invalid("samples must be at least 1".into()));
    }
    if !params.error_target.is_finite() || params.error_target < 0.0 {
        return Err(Error::Invalid(format!(
            "sample error target {} must be a finite number ≥ 0",
            params.error_target
        )));
    }
    let levels = params.levels();
    let src_size = source.size();
    let src_levels = source.levels.len();
    let counts = level_sample_counts(source, params);
    let fast_src = FastCube::new(source);
    let mut out = Vec::with_capacity(levels);
    let mut roughness = Vec::with_capacity(levels);
    for k in 0..levels {
        let s = (params.size >> k).max(1);
        let r = params.ladder.roughness(k, levels);
        roughness.push(r);
        if k == 0 {
            out.push(mirror_level(source, s));
            continue;
        }
        let samples = lobe_samples(r, counts[k], params.distribution, src_size, src_levels);
        let fast = fast_samples(&samples, src_levels);
        let wsum: f32 = fast.iter().map(|s| s.weight).sum();
        let quads = quads(&fast);
        let faces: Vec<RgbImage> = (0..6)
            .into_par_iter()
            .map(|f| {
                let mut img = RgbImage::new(s, s);
                img.pixels
                    .par_chunks_mut(s)
                    .enumerate()
                    .for_each(|(y, row)| {
                        for (x, px) in row.iter_mut().enumerate() {
                            let n = cube::direction(f, s, x as f64 + 0.5, y as f64 + 0.5);
                            let acc = prefilter_texel4(&fast_src, &quads, n);
                            *px = [acc[0] / wsum, acc[1] / wsum, acc[2] / wsum];
                        }
                    });
                img
            })
            .collect();
        out.push(faces);
    }
    Ok((CubeMips { levels: out }, roughness, counts))
}

/// Brute-force P(n, r) in f64 over every texel of the source map (the definition in the
/// module doc, with the texels' exact solid angles). r = 0 returns the nearest texel.
pub fn prefiltered_reference(
    env: &EnvMap,
    texels: &TexelSoa,
    n: [f64; 3],
    r: f64,
    dist: Distribution,
) -> [f64; 3] {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simd_and_scalar_texel_paths_agree() {
        // A small random source cube and a real lobe.
        let mut levels = vec![];
        let mut size = 16;
        let mut seed = 1u32;
        while size >= 1 {
            let faces = (0..6)
                .map(|_| {
                    let mut img = RgbImage::new(size, size);
                    for p in &mut img.pixels {
                        seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
                        let v = (seed >> 8) as f32 / (1 << 24) as f32;
                        *p = [v, 0.5 * v, v * v];
                    }
                    img
                })
                .collect();
            levels.push(faces);
            size /= 2;
        }
        let cube = CubeMips { levels };
        let src = FastCube::new(&cube);
        let samples = lobe_samples(0.3, 256, Distribution::Beckmann, 16, cube.levels.len());
        let fast = fast_samples(&samples, cube.levels.len());
        let q = quads(&fast);
        for n in [
            [0.0, 0.0, 1.0],
            [0.6, 0.0, 0.8],
            [-0.48, 0.6, -0.64],
            [0.0, -1.0, 0.0],
        ] {
            let a = prefilter_texel(&src, &fast, n);
            let b = prefilter_texel4(&src, &q, n);
            for c in 0..3 {
                assert!(
                    (a[c] - b[c]).abs() <= 1e-5 * a[c].abs().max(1.0),
                    "{n:?}: {a:?} vs {b:?}"
                );
            }
        }
    }
}
