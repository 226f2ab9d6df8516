//! Image comparison (`glint compare`, `glint validate`): luminance statistics of image A
//! against reference B over a mask.
//!
//! - bias = Σ(Y_A − Y_B) / Σ Y_B (relative bias of the mean; robust to dark pixels),
//! - mean and 95th-percentile of |Y_A − Y_B| / Y_B over pixels with Y_B > 0,
//! - RMSE of Y and PSNR = 20 log₁₀(max Y_B / RMSE),
//! - with SE channels in both: z = (Y_A − Y_B) / √(σ_A² + σ_B²) per pixel, σ = Σ w_c SE_c
//!   (the channels' noise is correlated, so their SEs add linearly), and the mean and
//!   standard deviation of z. z std ≈ 1 means the difference is noise,
//! - with SE channels in either: the standard error of the bias, √Σ(σ_A² + σ_B²) / Σ Y_B
//!   (the pixels' noise independent; an image without SE channels taken as exact), what
//!   the bias estimate itself varies by,
//! - with SE channels in the reference: its noise floor, √(2/π) · mean σ_B / Y_B over
//!   pixels with Y_B > 0, the mean relative error that the reference's own noise gives an
//!   exact image (a Gaussian's mean absolute deviation is √(2/π) σ; to first order in
//!   σ_B / Y_B),
//! - block L1 = Σ_b |Ȳ_A,b − Ȳ_B,b| / Σ_b Ȳ_B,b over the 4×4-pixel blocks b holding masked
//!   pixels, Ȳ the mean luminance of the block's masked pixels: the normalized L1 of block
//!   means that docs/validation.md reports for specular accuracy (robust to per-pixel
//!   noise and to sub-pixel shifts of sharp highlights, sensitive to their energy and
//!   spread).
//!
//! - the Khronos Render Fidelity metric in dB (crate::fidelity) over the same pixels.
//!
//! Y is Rec. 709 luminance (`glint_core::image::luminance`).

use crate::exrio::Channels;
use crate::{Error, Result};
use glint_core::image::luminance;
use serde::Serialize;

/// The statistics of a comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Stats {
    /// Pixels compared.
    pub pixels: usize,
    /// Relative bias of the mean luminance (test − reference) / reference.
    pub bias: f64,
    /// Mean per-pixel relative error of luminance.
    pub mean_rel_err: f64,
    /// 95th percentile of the per-pixel relative error.
    pub p95_rel_err: f64,
    /// Root-mean-square error of luminance.
    pub rmse: f64,
    /// Peak signal-to-noise ratio, dB.
    pub psnr: f64,
    /// Mean of (test − reference) / standard error, where the standard error is known.
    pub z_mean: Option<f64>,
    /// Standard deviation of that z-score.
    pub z_std: Option<f64>,
    /// Standard error of `bias` from the images' standard errors, where either has them
    /// (module doc): √Σ(σ_A² + σ_B²) / Σ Y_B over the compared pixels.
    pub bias_se: Option<f64>,
    /// The mean relative error that the reference's own noise alone gives an exact image,
    /// where the reference has standard errors (module doc): √(2/π) · mean σ_B / Y_B.
    pub ref_noise_rel: Option<f64>,
    /// Normalized L1 of 4×4 block means of luminance (module doc).
    pub block_l1: f64,
    /// The Khronos Render Fidelity metric of the tone-mapped 8-bit images over the
    /// compared pixels, dB (crate::fidelity; more negative is closer).
    pub fidelity_db: f64,
}

/// Edge of the blocks of [`Stats::block_l1`], pixels.
pub const BLOCK: usize = 4;

/// Normalized L1 of the 4×4 block means of luminance `ya` against `yb` over `mask`.
fn block_l1(w: usize, h: usize, ya: &[f64], yb: &[f64], mask: Option<&[bool]>) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for by in (0..h).step_by(BLOCK) {
        for bx in (0..w).step_by(BLOCK) {
            let (mut sa, mut sb, mut n) = (0.0, 0.0, 0usize);
            for y in by..(by + BLOCK).min(h) {
                for x in bx..(bx + BLOCK).min(w) {
                    let i = y * w + x;
                    if mask.is_none_or(|m| m[i]) {
                        sa += ya[i];
                        sb += yb[i];
                        n += 1;
                    }
                }
            }
            if n > 0 {
                num += ((sa - sb) / n as f64).abs();
                den += sb / n as f64;
            }
        }
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

fn lum(c: [f32; 3]) -> f64 {
    luminance(c.map(f64::from))
}

/// The object mask of an image with N channels: |N| > 0.5.
pub fn mask_from_normals(img: &Channels) -> Option<Vec<bool>> {
    let n = img.triplets(["N.X", "N.Y", "N.Z"])?;
    Some(
        n.iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() > 0.5)
            .collect(),
    )
}

/// Compares `a` against reference `b` on the pixels where `mask` is true (all if None).
pub fn compare(a: &Channels, b: &Channels, mask: Option<&[bool]>) -> Result<Stats> {
    if a.width != b.width || a.height != b.height {
        return Err(Error::Invalid(format!(
            "image sizes differ: {}x{} vs {}x{}",
            a.width, a.height, b.width, b.height
        )));
    }
    let rgb = |c: &Channels| {
        c.triplets(["R", "G", "B"])
            .ok_or_else(|| Error::Invalid("image lacks R, G, B channels".into()))
    };
    let (ca, cb) = (rgb(a)?, rgb(b)?);
    let se = |c: &Channels| c.triplets(["SE.R", "SE.G", "SE.B"]);
    let (sa, sb) = (se(a), se(b));
    let ya: Vec<f64> = ca.iter().map(|c| lum(*c)).collect();
    let yb: Vec<f64> = cb.iter().map(|c| lum(*c)).collect();
    let mut rel = vec![];
    let (mut sum_d, mut sum_b, mut sq, mut maxb) = (0.0, 0.0, 0.0, 0.0f64);
    let mut zs = vec![];
    let (mut var_d, mut noise_rel) = (0.0, 0.0);
    let mut count = 0;
    for i in 0..ca.len() {
        if let Some(m) = mask {
            if !m[i] {
                continue;
            }
        }
        count += 1;
        let (ya, yb) = (ya[i], yb[i]);
        sum_d += ya - yb;
        sum_b += yb;
        sq += (ya - yb).powi(2);
        maxb = maxb.max(yb);
        if yb > 0.0 {
            rel.push((ya - yb).abs() / yb);
            if let Some(sb) = &sb {
                noise_rel += lum(sb[i]) / yb;
            }
        }
        let var = |se: &Option<Vec<[f32; 3]>>| se.as_ref().map_or(0.0, |s| lum(s[i]).powi(2));
        var_d += var(&sa) + var(&sb);
        if sa.is_some() && sb.is_some() {
            let s = var(&sa) + var(&sb);
            if s > 0.0 {
                zs.push((ya - yb) / s.sqrt());
            }
        }
    }
    if count == 0 {
        return Err(Error::Invalid("no pixels to compare (empty mask)".into()));
    }
    let block_l1 = block_l1(a.width, a.height, &ya, &yb, mask);
    rel.sort_by(|x, y| x.total_cmp(y));
    let mean_rel = rel.iter().sum::<f64>() / rel.len().max(1) as f64;
    let p95 = if rel.is_empty() {
        0.0
    } else {
        rel[((rel.len() - 1) as f64 * 0.95).round() as usize]
    };
    let rmse = (sq / count as f64).sqrt();
    let (z_mean, z_std) = if zs.is_empty() {
        (None, None)
    } else {
        let m = zs.iter().sum::<f64>() / zs.len() as f64;
        let v = zs.iter().map(|z| (z - m).powi(2)).sum::<f64>() / zs.len() as f64;
        (Some(m), Some(v.sqrt()))
    };
    Ok(Stats {
        pixels: count,
        bias: if sum_b > 0.0 { sum_d / sum_b } else { 0.0 },
        mean_rel_err: mean_rel,
        p95_rel_err: p95,
        rmse,
        psnr: if rmse > 0.0 {
            20.0 * (maxb / rmse).log10()
        } else {
            f64::INFINITY
        },
        z_mean,
        z_std,
        bias_se: ((sa.is_some() || sb.is_some()) && sum_b > 0.0).then(|| var_d.sqrt() / sum_b),
        ref_noise_rel: sb
            .as_ref()
            .map(|_| (2.0 / std::f64::consts::PI).sqrt() * noise_rel / rel.len().max(1) as f64),
        block_l1,
        fidelity_db: crate::fidelity::render_fidelity_db(&ca, &cb, mask),
    })
}

/// Per-pixel relative luminance error |Y_A − Y_B| / Y_B (0 outside the mask).
pub fn relative_error_map(a: &Channels, b: &Channels, mask: Option<&[bool]>) -> Vec<f32> {
    let (ca, cb) = (
        a.triplets(["R", "G", "B"]).unwrap_or_default(),
        b.triplets(["R", "G", "B"]).unwrap_or_default(),
    );
    (0..ca.len().min(cb.len()))
        .map(|i| {
            if mask.map(|m| !m[i]).unwrap_or(false) {
                return 0.0;
            }
            let (ya, yb) = (lum(ca[i]), lum(cb[i]));
            if yb > 0.0 {
                ((ya - yb).abs() / yb) as f32
            } else {
                0.0
            }
        })
        .collect()
}

/// Relative errors as 8-bit RGB heat-map pixels: 0 black → red → yellow → white at
/// `full_scale` and above (`glint compare --heatmap`, the paper's side-by-side panels).
pub fn heat_map_rgb8(errors: &[f32], full_scale: f32) -> Vec<u8> {
    let c = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    errors
        .iter()
        .flat_map(|e| {
            let t = (e / full_scale).clamp(0.0, 1.0) * 3.0;
            [c(t), c(t - 1.0), c(t - 2.0)]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// A gray image (equal R, G, B, so luminance is the value) with gray SE channels.
    fn gray(width: usize, height: usize, value: &[f32], se: &[f32]) -> Channels {
        let mut data = HashMap::new();
        for c in ["R", "G", "B"] {
            data.insert(c.to_string(), value.to_vec());
            data.insert(format!("SE.{c}"), se.to_vec());
        }
        Channels {
            width,
            height,
            data,
        }
    }

    /// Standard normal deviates (splitmix64 and Box–Muller), reproducible.
    struct Normal(u64);
    impl Normal {
        fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn next(&mut self) -> f64 {
            let (u1, u2) = (self.uniform().max(1e-300), self.uniform());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        }
    }

    #[test]
    fn bias_se_is_the_root_sum_of_both_variances_over_the_reference_sum() {
        let n = 100 * 50;
        let (sa, sb) = (0.03f32, 0.04f32);
        let a = gray(100, 50, &vec![2.1; n], &vec![sa; n]);
        let b = gray(100, 50, &vec![2.0; n], &vec![sb; n]);
        let st = compare(&a, &b, None).unwrap();
        let expect =
            (n as f64 * (f64::from(sa).powi(2) + f64::from(sb).powi(2))).sqrt() / (n as f64 * 2.0);
        let got = st.bias_se.unwrap();
        assert!((got - expect).abs() <= 1e-6 * expect, "{got} vs {expect}");
        // An image without SE channels counts as exact; with none in either, no SE.
        let plain = |v: f32| {
            let mut c = gray(100, 50, &vec![v; n], &vec![0.0; n]);
            c.data.retain(|k, _| !k.starts_with("SE."));
            c
        };
        let one = compare(&a, &plain(2.0), None).unwrap().bias_se.unwrap();
        let expect_one = (n as f64).sqrt() * f64::from(sa) / (n as f64 * 2.0);
        assert!(
            (one - expect_one).abs() <= 1e-6 * expect_one,
            "{one} vs {expect_one}"
        );
        assert!(compare(&plain(2.1), &plain(2.0), None)
            .unwrap()
            .bias_se
            .is_none());
        // The reference's noise floor: √(2/π) σ_B / Y_B.
        let floor = st.ref_noise_rel.unwrap();
        let expect_floor = (2.0 / std::f64::consts::PI).sqrt() * f64::from(sb) / 2.0;
        assert!((floor - expect_floor).abs() <= 1e-6 * expect_floor);
        assert!(compare(&a, &plain(2.0), None)
            .unwrap()
            .ref_noise_rel
            .is_none());
    }

    #[test]
    fn the_reference_noise_floor_is_the_error_an_exact_image_shows() {
        // An exact image against references of known per-pixel noise (σ from 1% to 10%
        // of the value): the mean relative error measured equals the floor predicted
        // from the reference's SE channels, to the sampling error of a mean of 20000
        // absolute deviations (0.5%) and the floor's second-order term (the noisy value
        // divides: about (σ/Y)², under 1% here); the bound is 2%.
        let (w, h) = (200, 100);
        let n = w * h;
        let truth: Vec<f32> = (0..n).map(|i| 0.5 + (i % 7) as f32).collect();
        let sigma: Vec<f32> = (0..n)
            .map(|i| truth[i] * (0.01 + 0.09 * ((i * 37) % 101) as f32 / 100.0))
            .collect();
        let mut rng = Normal(11);
        let noisy: Vec<f32> = (0..n)
            .map(|i| truth[i] + sigma[i] * rng.next() as f32)
            .collect();
        let exact = gray(w, h, &truth, &vec![0.0; n]);
        let reference = gray(w, h, &noisy, &sigma);
        let st = compare(&exact, &reference, None).unwrap();
        let (measured, floor) = (st.mean_rel_err, st.ref_noise_rel.unwrap());
        assert!(
            (measured / floor - 1.0).abs() < 0.02,
            "measured {measured} against the floor {floor}"
        );
    }

    #[test]
    fn bias_se_predicts_how_much_the_bias_of_noisy_images_moves() {
        // A reference of 1 everywhere and test images with independent Gaussian noise of
        // a known σ per pixel, most pixels quiet and every 20th one 30× noisier (the
        // heavy pixels of a lamp on a mirror): over many draws, the standard deviation
        // of the bias estimate matches bias_se. The spread of a standard deviation
        // estimated from K draws is 1/√(2K) ≈ 1.6% at K = 2000; the bound is 4 of those.
        let (w, h) = (64, 32);
        let n = w * h;
        let sigma: Vec<f32> = (0..n)
            .map(|i| if i % 20 == 0 { 0.6 } else { 0.02 })
            .collect();
        let b = gray(w, h, &vec![1.0; n], &vec![0.0; n]);
        let mut rng = Normal(7);
        let k = 2000;
        let mut biases = Vec::with_capacity(k);
        let mut se = 0.0;
        for _ in 0..k {
            let v: Vec<f32> = sigma.iter().map(|&s| 1.0 + s * rng.next() as f32).collect();
            let st = compare(&gray(w, h, &v, &sigma), &b, None).unwrap();
            biases.push(st.bias);
            se = st.bias_se.unwrap();
        }
        let mean = biases.iter().sum::<f64>() / k as f64;
        let sd = (biases.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1) as f64).sqrt();
        assert!(
            (sd / se - 1.0).abs() < 4.0 / (2.0 * k as f64).sqrt(),
            "bias sd {sd} against bias_se {se}"
        );
    }
}
