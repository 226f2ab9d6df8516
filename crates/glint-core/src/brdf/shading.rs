//! The paper's physical shading model for point lights (Xu & Fu 2015, eq. 2–7, corrected;
//! docs/paper-corrections.md):
//!
//!   L_o = k_d·I_a                                        (ambient)
//!       + (k_d/π)·max(N·L, 0)·I/r²                       (Lambert diffuse)
//!       + k_s·F·D·G / (4 (N·L)(N·V)) · max(N·L, 0)·I/r²  (Cook–Torrance specular)
//!
//! I is the light's radiant intensity (W/sr) at distance r, so I·max(N·L,0)/r² is the
//! irradiance it delivers (inverse-square falloff); I_a is the ambient radiance. The
//! paper writes the Lambert term as k_d·max(N·L,0)·I/r², i.e. with its k_d standing for
//! albedo/π; glint keeps k_d the albedo and divides by π, so the same k_d means the same
//! thing under point lights, environment light and the references.

use super::material::Material;
use super::Frame;
use glam::DVec3;

/// A point light: position (world units) and radiant intensity per channel (W/sr).
#[derive(Clone, Copy, Debug)]
pub struct PointLight {
    /// Position, world units.
    pub position: DVec3,
    /// Radiant intensity I, W/sr per channel (radiance scale of the map); irradiance I cosθ / r².
    pub intensity: [f64; 3],
}

/// Outgoing radiance at `p` with unit normal `n`, viewed from unit direction `v`
/// (towards the viewer), lit by `lights` and ambient radiance `ambient`.
pub fn shade_point_lights(
    material: &Material,
    p: DVec3,
    n: DVec3,
    v: DVec3,
    lights: &[PointLight],
    ambient: [f64; 3],
) -> [f64; 3] {
    let frame = Frame::from_normal(n);
    let wo = frame.to_local(v);
    let kd = match *material {
        Material::Diffuse { albedo } => albedo,
        Material::Paper { kd, .. } => kd,
        Material::Gltf {
            base_color,
            metallic,
            ..
        } => super::gltf::diffuse_color(base_color, metallic),
        _ => [0.0; 3],
    };
    let mut out = [kd[0] * ambient[0], kd[1] * ambient[1], kd[2] * ambient[2]];
    for light in lights {
        let d = light.position - p;
        let r2 = d.length_squared();
        if r2 <= 0.0 {
            continue;
        }
        let wi = frame.to_local(d / r2.sqrt());
        let f = material.eval(wo, wi);
        let cos = wi.z.max(0.0);
        for c in 0..3 {
            out[c] += f[c] * cos * light.intensity[c] / r2;
        }
    }
    out
}
