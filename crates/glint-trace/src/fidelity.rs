//! The Khronos glTF Render Fidelity metric, so glint's figures can be set beside the
//! field's: both images tone-mapped by Khronos PBR Neutral at exposure 1 and encoded to
//! 8-bit sRGB, pixelmatch's YIQ colour difference per pixel (Kotsarenko & Ramos 2010:
//! δ = 0.5053 ΔY² + 0.299 ΔI² + 0.1957 ΔQ², at most 35215 for 8-bit channels), and
//! 10·log₁₀ of the RMS of δ over the object pixels divided by that maximum — the
//! `rmsDistanceRatio` in decibels of model-viewer's and the Render Fidelity project's
//! image comparator (more negative is closer; the project's pass line is −22 dB).

/// Largest YIQ difference of 8-bit colours (pixelmatch's MAX_YIQ_DIFFERENCE).
pub const MAX_YIQ_DIFFERENCE: f64 = 35215.0;

pub use glint_core::image::pbr_neutral;

/// The 8-bit sRGB code of a display value in [0, 1] (clamped; rounded to nearest).
fn srgb8(v: f32) -> f64 {
    (glint_core::image::linear_to_srgb(v) as f64 * 255.0).round()
}

/// pixelmatch's `colorDelta` of two opaque 8-bit colours: the weighted squared YIQ
/// distance.
pub fn yiq_delta(a: [f64; 3], b: [f64; 3]) -> f64 {
    let y = |c: [f64; 3]| c[0] * 0.29889531 + c[1] * 0.58662247 + c[2] * 0.11448223;
    let i = |c: [f64; 3]| c[0] * 0.59597799 - c[1] * 0.27417610 - c[2] * 0.32180189;
    let q = |c: [f64; 3]| c[0] * 0.21147017 - c[1] * 0.52261711 + c[2] * 0.31114694;
    let (dy, di, dq) = (y(a) - y(b), i(a) - i(b), q(a) - q(b));
    0.5053 * dy * dy + 0.299 * di * di + 0.1957 * dq * dq
}

/// The metric of linear images `a` and `b` over the pixels `mask` keeps (all without
/// one), in dB; −∞ where the tone-mapped images agree exactly, NaN without pixels.
pub fn render_fidelity_db(a: &[[f32; 3]], b: &[[f32; 3]], mask: Option<&[bool]>) -> f64 {
    let code = |c: [f32; 3]| pbr_neutral(c).map(srgb8);
    let (mut sum, mut n) = (0.0, 0usize);
    for i in 0..a.len().min(b.len()) {
        if mask.is_some_and(|m| !m[i]) {
            continue;
        }
        let d = yiq_delta(code(a[i]), code(b[i]));
        sum += d * d;
        n += 1;
    }
    if n == 0 {
        return f64::NAN;
    }
    10.0 * ((sum / n as f64).sqrt() / MAX_YIQ_DIFFERENCE).log10()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_difference_is_pixelmatchs_maximum() {
        // pixelmatch's bound: the largest δ over 8-bit colours, found by search over the
        // cube's corners (δ is a convex quadratic, so its maximum is at corners).
        let corners: Vec<[f64; 3]> = (0..8)
            .map(|k| [(k & 1) as f64, (k >> 1 & 1) as f64, (k >> 2 & 1) as f64].map(|v| 255.0 * v))
            .collect();
        let max = corners
            .iter()
            .flat_map(|a| corners.iter().map(move |b| yiq_delta(*a, *b)))
            .fold(0.0, f64::max);
        assert!((max - MAX_YIQ_DIFFERENCE).abs() < 1.0, "{max}");
    }

    #[test]
    fn decibels_of_known_images() {
        let a = vec![[0.5f32, 0.2, 0.1]; 16];
        assert_eq!(render_fidelity_db(&a, &a, None), f64::NEG_INFINITY);
        // Black against white on half the pixels: δ = 0.5053 · 255² on those, RMS over
        // the masked pixels only.
        let black = vec![[0.0f32; 3]; 4];
        let white = vec![[100.0f32; 3]; 4];
        let mask = [true, true, false, false];
        let want = 10.0 * (0.5053 * 255.0f64 * 255.0 / MAX_YIQ_DIFFERENCE).log10();
        let got = render_fidelity_db(&black, &white, Some(&mask));
        assert!((got - want).abs() < 1e-3, "{got} vs {want}");
    }
}
