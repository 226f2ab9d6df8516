//! Reconstruction of SH coefficients (radiance or irradiance) into any layout, for
//! looking at the result: each texel gets the SH value at its direction.

use super::ShCoeffs;
use crate::envmap::{EnvMap, LatLongRows, Layout};
use crate::{Result, RgbImage};
use rayon::prelude::*;

/// An environment map of `layout` and `size` (as in [`EnvMap::convert`]) whose texels hold
/// `sh` evaluated at their directions (negative values are kept; they show ringing).
pub fn reconstruct(
    sh: &ShCoeffs,
    layout: Layout,
    size: usize,
    rows: LatLongRows,
) -> Result<EnvMap> {
    let blank = EnvMap::latlong(RgbImage::new(2, 1), rows);
    let mut env = blank.convert(layout, size, rows)?;
    let geometry = env.clone();
    let k = super::basis::normalisation(sh.order);
    for (idx, img) in env.images_mut().iter_mut().enumerate() {
        let w = img.width;
        img.pixels
            .par_chunks_mut(w)
            .enumerate()
            .for_each(|(y, row)| {
                let mut scratch = vec![0.0; sh.coeffs.len()];
                for (x, px) in row.iter_mut().enumerate() {
                    if let Some(d) = geometry.direction_of(idx, x as f64, y as f64) {
                        let v = sh.eval_with(&k, d, &mut scratch);
                        *px = [v[0] as f32, v[1] as f32, v[2] as f32];
                    }
                }
            });
    }
    Ok(env)
}
