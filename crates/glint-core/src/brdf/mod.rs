//! Reflectance models: microfacet terms, the materials of cases.json (the glTF
//! metallic-roughness BRDF among them), the paper's
//! point-light shading model, importance sampling and low-discrepancy sequences.
//!
//! Vectors are world-space `DVec3`; "local" vectors are in a shading frame with the normal
//! along +Z. BRDF values are in 1/sr; radiance in the units of the environment map.
//! docs/paper-corrections.md lists where the formulas differ from the paper's text.

pub mod gltf;
pub mod ltc;
pub mod material;
pub mod microfacet;
pub mod occlusion;
pub mod sampling;
pub mod scattering;
pub mod sequence;
pub mod shading;

pub use material::Material;
pub use microfacet::Distribution;
pub use scattering::{EnergyCompensation, Scattering};

/// A BRDF value split into its Lambertian and microfacet parts (1/sr, per channel): the
/// multiple-scattering compensation scales only the specular one (brdf/scattering.rs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lobes {
    /// The diffuse part.
    pub diffuse: [f64; 3],
    /// The specular (microfacet) part.
    pub specular: [f64; 3],
}

impl Lobes {
    /// diffuse + specular.
    #[inline]
    pub fn sum(&self) -> [f64; 3] {
        [0, 1, 2].map(|c| self.diffuse[c] + self.specular[c])
    }
    /// diffuse + scale · specular, per channel.
    #[inline]
    pub fn with_specular_scale(&self, scale: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|c| self.diffuse[c] + scale[c] * self.specular[c])
    }
}

use glam::DVec3;

/// An orthonormal frame (t, b, n) around unit normal `n` (Duff et al. 2017, branchless).
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Tangent (unit).
    pub t: DVec3,
    /// Bitangent (unit).
    pub b: DVec3,
    /// Normal (unit); (t, b, n) is right-handed.
    pub n: DVec3,
}

impl Frame {
    /// The frame whose +Z is `n` (unit length).
    pub fn from_normal(n: DVec3) -> Self {
        let sign = 1f64.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        Frame {
            t: DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
            b: DVec3::new(b, sign + n.y * n.y * a, -n.y),
            n,
        }
    }
    /// Local (x along t, y along b, z along n) to world.
    #[inline]
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        self.t * v.x + self.b * v.y + self.n * v.z
    }
    /// World to local.
    #[inline]
    pub fn to_local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.t), v.dot(self.b), v.dot(self.n))
    }
}

/// ∫ g(ω) dω over the upper hemisphere (local frame, n = +Z) by a midpoint sum over
/// `n_theta` × `n_phi` cells in (θ, φ), in double precision: the brute-force integral the
/// BRDF tests check albedos, pdfs and samplers against.
pub fn hemisphere_sum(n_theta: usize, n_phi: usize, g: impl Fn(DVec3) -> [f64; 3]) -> [f64; 3] {
    use std::f64::consts::PI;
    let (dt, dp) = (0.5 * PI / n_theta as f64, 2.0 * PI / n_phi as f64);
    let mut acc = [0.0; 3];
    for i in 0..n_theta {
        let t = (i as f64 + 0.5) * dt;
        for j in 0..n_phi {
            let p = (j as f64 + 0.5) * dp;
            let w = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
            let v = g(w);
            let a = t.sin() * dt * dp;
            for c in 0..3 {
                acc[c] += v[c] * a;
            }
        }
    }
    acc
}

/// Mirror reflection of `v` (pointing away from the surface) about `n`: 2(v·n)n − v.
#[inline]
pub fn reflect(v: DVec3, n: DVec3) -> DVec3 {
    2.0 * v.dot(n) * n - v
}
