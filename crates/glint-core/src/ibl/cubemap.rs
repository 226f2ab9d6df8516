//! Cube maps with mip chains (faces px, nx, py, ny, pz, nz in the OpenGL/KTX orientation of
//! docs/conventions.md), solid-angle-weighted downsampling, and trilinear lookup.

use crate::envmap::{cube, EnvMap, LatLongRows, Layout};
use crate::{Result, RgbImage};
use rayon::prelude::*;

/// A cube map with levels 0 (largest) .. n−1; level k has faces of size max(1, size >> k).
#[derive(Clone, Debug)]
pub struct CubeMips {
    /// `levels[k][face]`
    pub levels: Vec<Vec<RgbImage>>,
}

impl CubeMips {
    /// Edge of level 0.
    pub fn size(&self) -> usize {
        self.levels[0][0].width
    }

    /// Number of levels of a full chain for `size` (down to 1×1).
    pub fn full_chain(size: usize) -> usize {
        (usize::BITS - size.max(1).leading_zeros()) as usize
    }

    /// `env` resampled to a cube of `size` and a full solid-angle-weighted mip chain.
    pub fn from_env(env: &EnvMap, size: usize) -> Result<CubeMips> {
        let base = if env.layout() == Layout::Faces && env.images()[0].width == size {
            env.images().to_vec()
        } else {
            env.convert(Layout::Faces, size, LatLongRows::Centre)?
                .images()
                .to_vec()
        };
        let mut levels = vec![base];
        while let Some(prev) = levels.last().filter(|l| l[0].width > 1) {
            // The texel solid angles are the same on every face: one table per level.
            let s = prev[0].width;
            let weights: Vec<f64> = (0..s * s)
                .map(|i| cube::texel_solid_angle(s, i % s, i / s))
                .collect();
            let next = prev.par_iter().map(|f| downsample(f, &weights)).collect();
            levels.push(next);
        }
        Ok(CubeMips { levels })
    }

    /// Trilinear lookup in direction `d` at fractional level `lod` (clamped to the chain).
    #[inline]
    pub fn sample(&self, d: [f64; 3], lod: f64) -> [f32; 3] {
        let max = (self.levels.len() - 1) as f64;
        let lod = lod.clamp(0.0, max);
        let l0 = lod.floor() as usize;
        let t = (lod - l0 as f64) as f32;
        let a = self.sample_level(d, l0);
        if t == 0.0 || l0 + 1 >= self.levels.len() {
            return a;
        }
        let b = self.sample_level(d, l0 + 1);
        [
            a[0] + (b[0] - a[0]) * t,
            a[1] + (b[1] - a[1]) * t,
            a[2] + (b[2] - a[2]) * t,
        ]
    }

    /// Bilinear lookup within one level (clamped at face edges).
    #[inline]
    pub fn sample_level(&self, d: [f64; 3], level: usize) -> [f32; 3] {
        let faces = &self.levels[level];
        let s = faces[0].width;
        let (f, x, y) = cube::texel_of(s, d);
        crate::envmap::bilinear(&faces[f], x - 0.5, y - 0.5, false)
    }
}

/// 2×2 → 1 with texel solid angles as weights (`weights[y·s + x]`; odd sizes keep the
/// last row/column).
fn downsample(img: &RgbImage, weights: &[f64]) -> RgbImage {
    let s = img.width;
    let n = (s / 2).max(1);
    let mut out = RgbImage::new(n, n);
    for y in 0..n {
        for x in 0..n {
            let mut acc = [0f64; 3];
            let mut wsum = 0.0;
            for dy in 0..2 {
                for dx in 0..2 {
                    let (sx, sy) = ((2 * x + dx).min(s - 1), (2 * y + dy).min(s - 1));
                    let w = weights[sy * s + sx];
                    let p = img.get(sx, sy);
                    for c in 0..3 {
                        acc[c] += w * p[c] as f64;
                    }
                    wsum += w;
                }
            }
            *out.get_mut(x, y) = [
                (acc[0] / wsum) as f32,
                (acc[1] / wsum) as f32,
                (acc[2] / wsum) as f32,
            ];
        }
    }
    out
}

/// The faces of C′, the cube C turned by `quarter_turns` × 90° about +Y (right-handed:
/// R_y(90°)·(x, y, z) = (z, y, −x)): C′(R_y(90°·q)·d) = C(d), i.e. C′ at d reads C at
/// R_y(−90°·q)·d. A texel permutation, exact at every texel centre (each rotated centre
/// lands on a centre). The Khronos glTF Sample Viewer reads its cubes at
/// R_y(90°)·direction by default (its `environmentRotation` = 90), so its cubes are
/// glint's turned once.
pub fn turn_about_y(faces: &[RgbImage], quarter_turns: i32) -> Vec<RgbImage> {
    let q = quarter_turns.rem_euclid(4);
    let back = |d: [f64; 3]| {
        // R_y(−90°)·(x, y, z) = (−z, y, x), applied q times.
        let mut v = d;
        for _ in 0..q {
            v = [-v[2], v[1], v[0]];
        }
        v
    };
    let s = faces[0].width;
    (0..6)
        .map(|f| {
            let mut out = RgbImage::new(s, s);
            for (i, p) in out.pixels.iter_mut().enumerate() {
                let d = cube::direction(f, s, (i % s) as f64 + 0.5, (i / s) as f64 + 0.5);
                let (sf, x, y) = cube::texel_of(s, back(d));
                let (xi, yi) = (x.floor() as usize, y.floor() as usize);
                *p = faces[sf].pixels[yi.min(s - 1) * s + xi.min(s - 1)];
            }
            out
        })
        .collect()
}

/// The faces of the cube C′(x, y, z) = C(x, y, −z), from the faces of C (OpenGL/KTX
/// orientation). A texel permutation, exact at every texel centre: ±X and ±Y keep their
/// face, flipped left–right (±X) or top–bottom (±Y); +Z and −Z swap, flipped left–right.
/// Engines whose shaders negate z before sampling (Bevy, the Khronos glTF Sample Viewer)
/// read C′ to see C in the world frame.
pub fn mirror_z(faces: &[RgbImage]) -> Vec<RgbImage> {
    let flip_x = |f: &RgbImage| {
        let mut out = f.clone();
        for (dst, src) in out
            .pixels
            .chunks_exact_mut(f.width)
            .zip(f.pixels.chunks_exact(f.width))
        {
            dst.iter_mut()
                .zip(src.iter().rev())
                .for_each(|(d, s)| *d = *s);
        }
        out
    };
    let flip_y = |f: &RgbImage| {
        let mut out = f.clone();
        for (dst, src) in out
            .pixels
            .chunks_exact_mut(f.width)
            .zip(f.pixels.chunks_exact(f.width).rev())
        {
            dst.copy_from_slice(src);
        }
        out
    };
    vec![
        flip_x(&faces[0]),
        flip_x(&faces[1]),
        flip_y(&faces[2]),
        flip_y(&faces[3]),
        flip_x(&faces[5]),
        flip_x(&faces[4]),
    ]
}
