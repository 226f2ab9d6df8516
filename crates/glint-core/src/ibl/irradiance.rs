//! Irradiance as a cube map, for engines that want a texture: from SH coefficients (the
//! fast path) and, for checking, by direct convolution of every texel (brute force).

use crate::envmap::{cube, EnvMap};
use crate::reference::{irradiance_brute_force_texels, texels};
use crate::sh::{basis, Kind, ShCoeffs};
use crate::RgbImage;
use rayon::prelude::*;

/// Faces px..nz of `size` with E(n) = Σ E_lm Y_lm(n) at each texel direction.
pub fn irradiance_cube_from_sh(irradiance: &ShCoeffs, size: usize) -> Vec<RgbImage> {
    assert_eq!(irradiance.kind, Kind::Irradiance);
    let k = basis::normalisation(irradiance.order);
    (0..6)
        .into_par_iter()
        .map(|f| {
            let mut img = RgbImage::new(size, size);
            let mut scratch = vec![0.0; irradiance.coeffs.len()];
            for y in 0..size {
                for x in 0..size {
                    let d = cube::direction(f, size, x as f64 + 0.5, y as f64 + 0.5);
                    let e = irradiance.eval_with(&k, d, &mut scratch);
                    *img.get_mut(x, y) = [
                        e[0].max(0.0) as f32,
                        e[1].max(0.0) as f32,
                        e[2].max(0.0) as f32,
                    ];
                }
            }
            img
        })
        .collect()
}

/// Faces px..nz of `size` with E(n) = Σ_i L_i max(0, n·ω_i) ΔΩ_i (f64, every texel).
pub fn irradiance_cube_direct(env: &EnvMap, size: usize) -> Vec<RgbImage> {
    let t = texels(env);
    (0..6)
        .map(|f| {
            let normals: Vec<[f64; 3]> = (0..size * size)
                .map(|i| cube::direction(f, size, (i % size) as f64 + 0.5, (i / size) as f64 + 0.5))
                .collect();
            let e = irradiance_brute_force_texels(&t, &normals);
            RgbImage {
                width: size,
                height: size,
                pixels: e.iter().map(|v| v.map(|c| c as f32)).collect(),
            }
        })
        .collect()
}
