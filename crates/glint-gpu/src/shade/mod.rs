//! The real-time shading of shaders/render/ in Rust (f32, same operations in the same
//! order), for scenes of analytic spheres: the reference the GPU render is tested against
//! (`cpu_gpu_agreement`), so that the BRDF and SH code cannot drift between the two.
//! It reads the same uniform blocks ([`crate::uniforms`]) and the same texel data as the
//! GPU upload ([`Textures`]). One sample per pixel at the pixel centre (the MSAA = 1 path).

mod brdf;
mod distant_lights;
mod environment;
mod glass;
mod gltf;
mod ltc;
mod mesh;
mod occlusion;
mod scene_rays;
mod self_rays;
mod sphere;
mod surface;

pub use brdf::*;
pub use distant_lights::*;
pub use environment::*;
pub use gltf::*;
pub use ltc::*;
pub use mesh::MeshFragment;
pub use occlusion::*;
pub use self_rays::*;
pub use sphere::*;
pub use surface::ViewHit;

use crate::environment::BakedEnvironment;
use crate::mesh_bvh::Bvh;
use crate::uniforms::{
    material_kind, reflection_rays_traced, Globals, ObjectU, FLAG_DIFFUSE, FLAG_MULTISCATTER,
    FLAG_REFLECTION_RAYS, FLAG_SCENE_RAYS, FLAG_SKYBOX, FLAG_SPECULAR, FLAG_SPECULAR_AA,
    FLAG_SPECULAR_OCCLUSION, FOOTPRINT_MAX, FOOTPRINT_TAPS, FOOTPRINT_VARIANCE, SELF_LOBE_MIN,
    SELF_MEAN_BOUND, SELF_RAY_GATE, SELF_RAY_OFFSET,
};
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;

/// Texel data exactly as uploaded.
pub struct Textures {
    /// Lat-long map, row-major RGB.
    pub sky: Vec<[f32; 3]>,
    /// Lat-long width, texels.
    pub sky_w: usize,
    /// Lat-long height, texels.
    pub sky_h: usize,
    /// `cube[level][layer]` = face texels (6 layers per model).
    pub cube: Vec<Vec<Vec<[f32; 3]>>>,
    /// `dfg[model]` = N×N texels (A, B, E_ss).
    pub dfg: [Vec<[f32; 3]>; 2],
    /// Edge of each DFG table, texels.
    pub dfg_size: usize,
}

impl Textures {
    /// The data of `env` as the renderer uploads it.
    pub fn new(env: &BakedEnvironment) -> Textures {
        let levels = env.levels();
        let cube = (0..levels)
            .map(|k| {
                env.specular
                    .iter()
                    .chain(env.specular_without_lights.iter().flatten())
                    .flat_map(|(_, c)| c.levels[k].iter().map(|f| f.pixels.clone()))
                    .collect()
            })
            .collect();
        let dfg = [0, 1].map(|m| {
            env.dfg[m]
                .data
                .iter()
                .map(|e| [e[0] as f32, e[1] as f32, e[2] as f32])
                .collect()
        });
        Textures {
            sky: env.latlong.pixels.clone(),
            sky_w: env.latlong.width,
            sky_h: env.latlong.height,
            cube,
            dfg,
            dfg_size: env.dfg[0].size,
        }
    }
}

fn v3(a: [f32; 4]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

fn t3(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}

fn mix(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    a * (1.0 - t) + b * t
}

/// `reflect_f`.
fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - (2.0 * n.dot(i)) * n
}

/// `normalize_f`.
fn normalize(v: Vec3) -> Vec3 {
    v / v.dot(v).sqrt()
}

/// `refract_f`.
fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
    let d = n.dot(i);
    let k = 1.0 - eta * eta * (1.0 - d * d);
    if k < 0.0 {
        Vec3::ZERO
    } else {
        eta * i - (eta * d + k.sqrt()) * n
    }
}

/// A camera ray.
#[derive(Clone, Copy)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction (unit for perspective rays).
    pub d: Vec3,
}

/// The PRT terms render/mesh.wgsl's `vs_mesh` passes to the fragment (interpolated there).
#[derive(Clone, Copy, Debug)]
pub struct MeshVertex {
    /// The PRT diffuse Σ T_i L_i.
    pub e_prt: Vec3,
    /// The visible share of the specular lobe.
    pub spec_vis: f32,
    /// The lobe's mean radiance from the object itself (its self radiance).
    pub self_lit: Vec3,
}

impl MeshVertex {
    /// No PRT terms: nothing occluded.
    pub const NONE: MeshVertex = MeshVertex {
        e_prt: Vec3::ZERO,
        spec_vis: 1.0,
        self_lit: Vec3::ZERO,
    };

    /// The barycentric blend w₀a + w₁b + w₂c (what the rasteriser interpolates).
    pub fn blend(v: [MeshVertex; 3], w: [f32; 3]) -> MeshVertex {
        MeshVertex {
            e_prt: v[0].e_prt * w[0] + v[1].e_prt * w[1] + v[2].e_prt * w[2],
            spec_vis: v[0].spec_vis * w[0] + v[1].spec_vis * w[1] + v[2].spec_vis * w[2],
            self_lit: v[0].self_lit * w[0] + v[1].self_lit * w[1] + v[2].self_lit * w[2],
        }
    }
}

/// The shading context: uniforms and textures.
pub struct Shader<'a> {
    /// The uniforms.
    pub g: &'a Globals,
    /// The textures.
    pub tex: &'a Textures,
    /// The scene's ray structure, where bound (`Globals::scene_objects` > 0).
    pub scene: Option<&'a crate::scene_bvh::SceneBvh>,
}

impl Shader<'_> {
    /// `camera_ray`.
    pub fn camera_ray(&self, x: f32, y: f32) -> Ray {
        let c = &self.g.cam;
        let sx = x / c.params[2] * 2.0 - 1.0;
        let sy = 1.0 - y / c.params[3] * 2.0;
        let aspect = c.params[3] / c.params[2];
        if c.params[0] < 0.5 {
            let o = v3(c.origin)
                + v3(c.right) * (sx * c.params[1])
                + v3(c.up) * (sy * c.params[1] * aspect);
            return Ray {
                o,
                d: v3(c.forward),
            };
        }
        let t = c.params[1];
        let d = v3(c.forward) + v3(c.right) * (sx * t) + v3(c.up) * (sy * t * aspect);
        Ray {
            o: v3(c.origin),
            d: normalize(d),
        }
    }

    pub(super) fn to_map(&self, w: Vec3) -> Vec3 {
        let r = &self.g.env_rot;
        Vec3::new(v3(r[0]).dot(w), v3(r[1]).dot(w), v3(r[2]).dot(w))
    }
}

/// render/scene.wgsl's `material_weights`: the diffuse albedo and specular weight of `obj` as
/// a material of `kind` (not glass).
fn material_weights(obj: &ObjectU, kind: u32) -> (Vec3, f32) {
    material_weights_of(kind, v3(obj.kd), obj.ks)
}

/// render/scene.wgsl's `material_weights_of`: (kd, ks) of a material of `kind` whose block
/// holds `kd` and `ks`.
fn material_weights_of(kind: u32, kd: Vec3, ks: f32) -> (Vec3, f32) {
    match kind {
        material_kind::DIFFUSE => (kd, 0.0),
        material_kind::COOK_TORRANCE => (Vec3::ZERO, 1.0),
        _ => (kd, ks),
    }
}

/// render/scene.wgsl's `multiscatter`: the compensation factor of the specular terms.
fn multiscatter(f0: Vec3, ab: Vec3) -> Vec3 {
    Vec3::ONE + f0 * (1.0 / ab.z.max(1e-4) - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lookup of the render shaders / this port (f32) is the inverse glint-core's ladder
    /// defines for the bake (`RoughnessLadder::TexelMatched::level`, f64).
    #[test]
    fn specular_lod_is_the_bake_ladders_inverse() {
        use glint_core::ibl::RoughnessLadder;
        let tex = Textures {
            sky: vec![],
            sky_w: 0,
            sky_h: 0,
            cube: vec![],
            dfg: [vec![], vec![]],
            dfg_size: 0,
        };
        for levels in [1u32, 2, 5, 7, 9] {
            let mut g = <Globals as bytemuck::Zeroable>::zeroed();
            g.specular_levels = levels;
            let shader = Shader {
                g: &g,
                tex: &tex,
                scene: None,
            };
            for i in 0..=200 {
                let r = i as f64 / 200.0;
                let want = RoughnessLadder::TexelMatched.level(r, levels as usize);
                let got = shader.specular_lod(r as f32) as f64;
                assert!(
                    (got - want).abs() < 1e-5,
                    "L = {levels}, r = {r}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn transfer_specular_visibility_port_matches_glint_core() {
        // A wall at x > 0.3 over a point with normal +Y (the transfer by quadrature), and
        // the analytic unoccluded transfer, at orders 2..=5 and several roughnesses.
        use glam::DVec3;
        use glint_core::sh::basis;
        let dirs = glint_core::sphere::fibonacci_sphere(20_000);
        for order in 2..=5usize {
            let nc = basis::num_coeffs(order);
            let mut t = vec![0.0f64; nc];
            for d in &dirs {
                if d[1] > 0.0 && d[0] <= 0.3 {
                    for (ti, y) in t.iter_mut().zip(basis::eval(order, *d)) {
                        *ti += 4.0 * std::f64::consts::PI / dirs.len() as f64 * d[1] * y;
                    }
                }
            }
            let t32: Vec<f32> = t.iter().map(|&v| v as f32).collect();
            for m in [0.02f64, 0.1, 0.5] {
                for th in [-1.0f64, 0.0, 0.7, 1.3] {
                    let r = DVec3::new(th.sin(), th.cos(), 0.0);
                    let want = glint_core::brdf::occlusion::transfer_specular_visibility(
                        &t,
                        order,
                        DVec3::Y,
                        r,
                        m,
                    );
                    let got = super::transfer_specular_visibility(
                        &t32,
                        order as u32,
                        Vec3::Y,
                        r.as_vec3(),
                        m as f32,
                    ) as f64;
                    assert!(
                        (got - want).abs() <= 1e-4,
                        "order {order} m {m} θ {th}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn cap_clamped_cosine_port_matches_glint_core() {
        // The f32 port (and so the render shaders, tied to it by the agreement test) against
        // glint-core's f64 integral, across and around the horizon.
        for sigma_deg in [0.2f64, 2.0, 10.0, 30.0, 57.0] {
            let sigma = sigma_deg.to_radians();
            for k in 0..=200 {
                let ct = -1.0 + 2.0 * k as f64 / 200.0;
                let want = glint_core::lights::cap_clamped_cosine(ct, sigma);
                let got = super::cap_clamped_cosine(ct as f32, sigma.sin().powi(2) as f32) as f64;
                let scale = std::f64::consts::PI * sigma.sin().powi(2);
                assert!(
                    (got - want).abs() <= 2e-3 * scale,
                    "σ {sigma_deg}°, cos θ {ct}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn atan2_precise_matches_f64() {
        let mut worst = 0.0f64;
        for i in 0..20000 {
            let a = i as f64 / 20000.0 * 2.0 * std::f64::consts::PI;
            for r in [1e-3, 0.5, 1.0, 7.0] {
                let (y, x) = ((a.sin() * r) as f32, (a.cos() * r) as f32);
                let e = (atan2_precise(y, x) as f64 - (y as f64).atan2(x as f64)).abs();
                worst = worst.max(e.min(2.0 * std::f64::consts::PI - e));
            }
        }
        // Series truncation 2e-8 plus a few f32 roundings of values ≤ π.
        assert!(worst < 1e-6, "worst {worst:e}");
    }
}
