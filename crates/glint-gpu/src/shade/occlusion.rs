//! render/occlusion.wgsl in Rust — specular occlusion from the shadowed transfer (glint_core::brdf::occlusion; docs/realtime.md).

use super::*;

/// The visible share of the specular lobe around `r` from a shadowed transfer `t`
/// (glint_core::brdf::occlusion in f32; the first half of the render shaders'
/// `transfer_specular`).
pub fn transfer_specular_visibility(t: &[f32], order: u32, n: Vec3, r: Vec3, m: f32) -> f32 {
    transfer_specular(t, None, order, n, r, m).0
}

/// render/occlusion.wgsl's `transfer_specular`: the visible share of the specular lobe around `r`
/// from a shadowed transfer `t`, and with the vertex's self radiance `s` (3 floats per
/// coefficient) the radiance its occluded share receives from the object itself (zero
/// without; [`SELF_LOBE_MIN`], [`SELF_MEAN_BOUND`]).
pub fn transfer_specular(
    t: &[f32],
    s: Option<&[f32]>,
    order: u32,
    n: Vec3,
    r: Vec3,
    m: f32,
) -> (f32, Vec3) {
    // K_lm and A_l of the PRT orders, as wgsl_constants writes them for the shader.
    static K: std::sync::LazyLock<Vec<f64>> =
        std::sync::LazyLock::new(|| glint_core::sh::basis::normalisation(5));
    let y = sh_unnormalised(r, order);
    let k = &*K;
    let x = n.dot(r);
    let (mut occluded, mut open, mut self_lit) = (0.0f32, 0.0f32, Vec3::ZERO);
    let (mut p_prev, mut p) = (1.0f32, x);
    for l in 0..=order {
        let lf = l as f32;
        let g_l = (-lf * (lf + 1.0) * m * m).exp();
        let mut band = 0.0f32;
        let mut band_self = Vec3::ZERO;
        for i in (l * l)..((l + 1) * (l + 1)) {
            let i = i as usize;
            let yk = k[i] as f32 * y[i];
            band += t[i] * yk;
            if let Some(s) = s {
                band_self += Vec3::new(s[3 * i], s[3 * i + 1], s[3 * i + 2]) * yk;
            }
        }
        occluded += g_l * band;
        self_lit += g_l * band_self;
        let p_l = match l {
            0 => 1.0,
            1 => x,
            _ => {
                let next = ((2.0 * lf - 1.0) * x * p - (lf - 1.0) * p_prev) / lf;
                p_prev = p;
                p = next;
                p
            }
        };
        let a_l = glint_core::sh::irradiance::cosine_lobe(l as usize) as f32;
        open += g_l * a_l * (2.0 * lf + 1.0) / (4.0 * PI) * p_l;
    }
    if open <= 1e-4 {
        return (1.0, Vec3::ZERO);
    }
    let vis = (occluded / open).clamp(0.0, 1.0);
    let mut mean_self = Vec3::ZERO;
    if let Some(s) = s {
        let a0 = glint_core::sh::irradiance::cosine_lobe(0) as f32;
        let occ0 = a0 * k[0] as f32 - t[0];
        if occ0 > 1e-3 {
            mean_self = (Vec3::new(s[0], s[1], s[2]) / occ0).max(Vec3::ZERO);
        }
        let occ_lobe = open - occluded;
        if occ_lobe > SELF_LOBE_MIN * open {
            mean_self = (self_lit / occ_lobe)
                .max(Vec3::ZERO)
                .min(SELF_MEAN_BOUND * mean_self);
        }
    }
    (vis, (1.0 - vis) * mean_self)
}
