//! The reference path tracer: unidirectional path tracing with next-event estimation of the
//! environment and BSDF sampling, combined by multiple importance sampling (power
//! heuristic), Russian roulette from path depth 5, Mitsuba's `max_depth` meaning (maximum
//! path length: 1 = only the environment, 2 = direct lighting), a box pixel filter, and the
//! standard error of each pixel from independent passes.
//!
//! Materials (glint-core `Material`): diffuse (cosine sampling), cooktorrance and paper
//! (microfacet half-vector sampling, mixed with cosine sampling for paper), gltf (GGX
//! visible normals mixed with cosine sampling by the lobes' Fresnel weights), dielectric
//! (smooth glass: Fresnel reflection or refraction chosen by the Fresnel reflectance,
//! total internal reflection, radiance scaled by (η_i/η_t)² on refraction). Mesh materials
//! are two-sided: the shading normal is flipped towards the viewer when it faces away.
//! With the scene's `multiple` scattering, each vertex scales its microfacet lobe by the
//! energy compensation at its wo (glint_core::brdf::scattering; the sampling unchanged).
//! Deterministic per seed: every (pixel, pass) has its own PCG32 stream.

use crate::envlight::EnvTable;
use crate::rng::{mix64, Pcg32};
use crate::scene::{Hit, TraceScene};
use glam::DVec3;
use glint_core::brdf::microfacet::{fresnel_dielectric, fresnel_schlick};
use glint_core::brdf::sampling::{
    cosine_hemisphere, cosine_hemisphere_pdf, microfacet_reflection, microfacet_reflection_pdf,
};
use glint_core::brdf::{gltf, Distribution, EnergyCompensation, Frame, Material};
use glint_core::image::luminance;
use glint_scene::scene::Shape;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Render settings.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Samples per pixel.
    pub spp: u32,
    /// Path length limit (1: camera ray and emission only, 2: direct lighting).
    pub max_depth: u32,
    /// Seed of the per-pixel random streams.
    pub seed: u64,
    /// Independent passes for the standard error (spp is split evenly; at least 2).
    pub passes: u32,
}

/// A rendered image: mean radiance, its standard error, and the first-hit shading normal
/// (box-filtered; zero where every sample escaped).
pub struct Rendered {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Mean radiance per pixel, row-major.
    pub rgb: Vec<[f32; 3]>,
    /// Standard error of the mean per pixel.
    pub se: Vec<[f32; 3]>,
    /// First-hit shading normal per pixel.
    pub normal: Vec<[f32; 3]>,
    /// Samples taken in total.
    pub samples: u64,
}

/// Passes used for `spp` samples: spp/64 as the references do, but at least 16 (so the
/// standard error has ≥ 15 degrees of freedom and z-scores are nearly normal), at most spp.
pub fn default_passes(spp: u32) -> u32 {
    (spp / 64).max(16).min(spp.max(1))
}

#[inline]
fn mis(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 == 0.0 {
        0.0
    } else {
        a2 / (a2 + b2)
    }
}

/// Probability of sampling the specular lobe of a `paper` material for view cosine.
fn paper_spec_prob(kd: [f64; 3], ks: f64, f0: [f64; 3], cos_o: f64) -> f64 {
    let f = fresnel_schlick(f0, cos_o);
    let s = ks * (f[0] + f[1] + f[2]) / 3.0;
    let d = (kd[0] + kd[1] + kd[2]) / 3.0;
    (s / (s + d).max(1e-12)).clamp(0.05, 0.95)
}

/// Pdf of sampling `wi` from `wo` (local frame) for non-delta materials.
fn bsdf_pdf(m: &Material, wo: DVec3, wi: DVec3) -> f64 {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return 0.0;
    }
    match *m {
        Material::Diffuse { .. } => cosine_hemisphere_pdf(wi),
        Material::CookTorrance { m: r, model, .. } => microfacet_reflection_pdf(model, wo, wi, r),
        Material::Paper {
            kd,
            ks,
            m: r,
            f0,
            model,
        } => {
            let ps = paper_spec_prob(kd, ks, f0, wo.z);
            ps * microfacet_reflection_pdf(model, wo, wi, r)
                + (1.0 - ps) * cosine_hemisphere_pdf(wi)
        }
        Material::Dielectric { .. } => 0.0,
        Material::Gltf {
            base_color,
            metallic,
            roughness,
        } => {
            let ps = gltf::specular_probability(base_color, metallic, wo.z);
            ps * microfacet_reflection_pdf(Distribution::Ggx, wo, wi, gltf::alpha(roughness))
                + (1.0 - ps) * cosine_hemisphere_pdf(wi)
        }
    }
}

/// A BSDF sample: direction (local), weight f·cos/pdf, pdf, and whether it is a delta.
struct BsdfSample {
    wi: DVec3,
    weight: [f64; 3],
    pdf: f64,
    delta: bool,
}

/// Samples `m` from `wo`; `specular_scale` multiplies its specular lobe (the
/// multiple-scattering compensation at this wo, glint_core::brdf::scattering; the lobe's
/// shape, so its sampling, is unchanged).
fn sample_bsdf(
    m: &Material,
    wo: DVec3,
    entering: bool,
    specular_scale: [f64; 3],
    rng: &mut Pcg32,
) -> Option<BsdfSample> {
    match *m {
        Material::Dielectric { ior } => {
            // Local frame: +Z is the outward normal; `entering` says where wo is.
            let (eta, cos_o) = if entering {
                (ior, wo.z)
            } else {
                (1.0 / ior, -wo.z)
            };
            let (f, cos_t) = fresnel_dielectric(cos_o, eta);
            if rng.next_f64() < f {
                let wi = DVec3::new(-wo.x, -wo.y, wo.z);
                Some(BsdfSample {
                    wi,
                    weight: [1.0; 3],
                    pdf: 0.0,
                    delta: true,
                })
            } else {
                // Refraction: wi = −wo/η + (cos_o/η − cos_t) n, n on wo's side.
                let n = if entering { DVec3::Z } else { -DVec3::Z };
                let wi = (-wo / eta + n * (cos_o / eta - cos_t)).normalize();
                let scale = 1.0 / (eta * eta);
                Some(BsdfSample {
                    wi,
                    weight: [scale; 3],
                    pdf: 0.0,
                    delta: true,
                })
            }
        }
        _ => {
            if wo.z <= 0.0 {
                return None;
            }
            let u = rng.next_2d();
            let wi = match *m {
                Material::Diffuse { .. } => cosine_hemisphere(u).dir,
                Material::CookTorrance { m: r, model, .. } => {
                    microfacet_reflection(model, wo, r, u).dir
                }
                Material::Paper {
                    kd,
                    ks,
                    m: r,
                    f0,
                    model,
                } => {
                    if rng.next_f64() < paper_spec_prob(kd, ks, f0, wo.z) {
                        microfacet_reflection(model, wo, r, u).dir
                    } else {
                        cosine_hemisphere(u).dir
                    }
                }
                Material::Gltf {
                    base_color,
                    metallic,
                    roughness,
                } => {
                    if rng.next_f64() < gltf::specular_probability(base_color, metallic, wo.z) {
                        microfacet_reflection(Distribution::Ggx, wo, gltf::alpha(roughness), u).dir
                    } else {
                        cosine_hemisphere(u).dir
                    }
                }
                Material::Dielectric { .. } => unreachable!(),
            };
            if wi.z <= 0.0 {
                return None;
            }
            let pdf = bsdf_pdf(m, wo, wi);
            if pdf <= 0.0 {
                return None;
            }
            let f = m.lobes(wo, wi).with_specular_scale(specular_scale);
            let c = wi.z / pdf;
            Some(BsdfSample {
                wi,
                weight: [f[0] * c, f[1] * c, f[2] * c],
                pdf,
                delta: false,
            })
        }
    }
}

/// Offset of a spawned ray origin from its surface point.
#[inline]
fn offset(p: DVec3, n: DVec3, dir: DVec3) -> DVec3 {
    let eps = 1e-5 * (1.0 + p.abs().max_element());
    if dir.dot(n) >= 0.0 {
        p + n * eps
    } else {
        p - n * eps
    }
}

/// One camera path; returns (radiance, first-hit shading normal or zero).
/// The environment's radiance where a ray escapes (at `at`, located in the emitter's
/// table `prev_table` of the vertex it left) and its MIS weight against that vertex's
/// BSDF sample (pdf `prev_pdf`; weight 1 after a delta lobe or the camera).
#[inline]
fn escaped_radiance(
    scene: &TraceScene,
    at: crate::envlight::MapPoint,
    prev_delta: bool,
    prev_pdf: f64,
    prev_table: EnvTable,
) -> ([f64; 3], f64) {
    if prev_delta {
        (scene.env.eval_at(at), 1.0)
    } else {
        // MIS against the emitter's table of the vertex the ray left.
        let (le, pdf) = scene.env.eval_and_pdf_at(at, prev_table);
        (le, mis(prev_pdf, pdf))
    }
}

/// A path vertex as its next-event estimate reads it: the hit, the shading frame, the
/// outgoing direction in it and in the world.
struct Shading<'a> {
    h: &'a Hit,
    frame: Frame,
    wo: DVec3,
    wo_world: DVec3,
    /// The scale of the material's specular lobe at this wo: the multiple-scattering
    /// compensation of the scene's scattering (glint_core::brdf::scattering).
    specular_scale: [f64; 3],
}

impl Shading<'_> {
    /// The vertex's BSDF value towards local `wi`, the specular lobe scaled.
    #[inline]
    fn eval(&self, material: &Material, wi: DVec3) -> [f64; 3] {
        material
            .lobes(self.wo, wi)
            .with_specular_scale(self.specular_scale)
    }
}

/// The next-event estimate of the environment at vertex `v` (an emitter sample drawn with
/// `u_light` from `table`): the BSDF value, the radiance and the MIS-weighted cosine over
/// the pdf, where the sample is above both normals and unoccluded.
#[inline]
fn next_event(
    scene: &TraceScene,
    material: &glint_core::brdf::Material,
    v: &Shading,
    u_light: [f64; 2],
    table: EnvTable,
) -> Option<([f64; 3], [f64; 3], f64)> {
    let h = v.h;
    let (wi_w, le, pdf_e) = scene.env.sample(u_light, table);
    let wi = v.frame.to_local(wi_w);
    if pdf_e > 0.0 && wi.z > 0.0 && wi_w.dot(h.n_geo) * v.wo_world.dot(h.n_geo) > 0.0 {
        let f = v.eval(material, wi);
        if f.iter().any(|x| *x > 0.0) {
            let seen = scene.transmittance(offset(h.p, h.n_geo, wi_w), wi_w);
            if seen > 0.0 {
                let w = seen * mis(pdf_e, bsdf_pdf(material, v.wo, wi)) * wi.z / pdf_e;
                return Some((f, le, w));
            }
        }
    }
    None
}

/// The radiance a punctual light sends through vertex `v` towards the previous one:
/// f · E · cos θ_i, E the light's irradiance at the vertex (intensity × attenuation / r²,
/// or a directional light's), times the transmittance of the segment to it; zero where
/// the light is below either normal.
#[inline]
fn punctual_light(
    scene: &TraceScene,
    material: &Material,
    v: &Shading,
    light: &glint_scene::light::PunctualLight,
) -> [f64; 3] {
    let h = v.h;
    let Some((wi_w, dist, e)) = light.incident(h.p) else {
        return [0.0; 3];
    };
    let wi = v.frame.to_local(wi_w);
    if wi.z <= 0.0 || wi_w.dot(h.n_geo) * v.wo_world.dot(h.n_geo) <= 0.0 {
        return [0.0; 3];
    }
    let f = v.eval(material, wi);
    if f.iter().all(|x| *x <= 0.0) {
        return [0.0; 3];
    }
    let o = offset(h.p, h.n_geo, wi_w);
    let seen = scene.transmittance_within(o, wi_w, dist - (o - h.p).length());
    [0, 1, 2].map(|c| f[c] * e[c] * wi.z * seen)
}

/// A vertex's continuation: the BSDF sample (in the shading frame, glass in the geometric
/// one) with its frame, and the continuation ray traced — its world direction, its hit,
/// and where it escapes, its point of the emitter's `table` located ahead (the map's
/// texels load while the next-event estimate runs). None where the sample fails or a
/// shading-normal sample leaves through the geometry.
#[allow(clippy::type_complexity)]
#[inline]
fn continuation(
    scene: &TraceScene,
    material: &Material,
    v: &Shading,
    table: EnvTable,
    rng: &mut Pcg32,
) -> (
    Option<(BsdfSample, Frame)>,
    Option<(DVec3, Option<Hit>, Option<crate::envlight::MapPoint>)>,
) {
    let h = v.h;
    let is_glass = material.is_delta();
    let entering = v.wo_world.dot(h.n_geo) > 0.0;
    let s = if is_glass {
        let f = Frame::from_normal(h.n_geo);
        let wo_g = f.to_local(v.wo_world);
        sample_bsdf(material, wo_g, entering, v.specular_scale, rng).map(|s| (s, f))
    } else {
        sample_bsdf(material, v.wo, true, v.specular_scale, rng).map(|s| (s, v.frame))
    };
    let next = s.as_ref().and_then(|(s, f)| {
        let wi_w = f.to_world(s.wi);
        if !is_glass && wi_w.dot(h.n_geo) * v.wo_world.dot(h.n_geo) <= 0.0 {
            return None; // shading-normal sample that leaves through the geometry
        }
        let next_hit = scene.intersect_covered(offset(h.p, h.n_geo, wi_w), wi_w, rng);
        let at = next_hit.is_none().then(|| scene.env.locate(wi_w, table));
        Some((wi_w, next_hit, at))
    });
    (s, next)
}

/// Russian roulette past the fifth vertex: continues with probability q = max(β) (at
/// most 0.95), dividing β by q; false where the path ends.
#[inline]
fn russian_roulette(beta: &mut [f64; 3], rng: &mut Pcg32) -> bool {
    let q = beta[0].max(beta[1]).max(beta[2]).min(0.95);
    if q <= 0.0 || rng.next_f64() >= q {
        return false;
    }
    for b in beta.iter_mut() {
        *b /= q;
    }
    true
}

fn trace_path(
    scene: &TraceScene,
    o: DVec3,
    mut d: DVec3,
    max_depth: u32,
    rng: &mut Pcg32,
) -> ([f64; 3], DVec3) {
    let mut l = [0.0f64; 3];
    let mut beta = [1.0f64; 3];
    let mut first_normal = DVec3::ZERO;
    let mut prev_pdf = 0.0;
    let mut prev_delta = true; // the camera ray counts as "delta": no MIS on env hits
    let mut prev_table = EnvTable::Plain;
    let mut depth = 0u32; // index of the current path vertex (0 = first surface)

    // The camera ray's intersection; later each vertex traces its continuation ray
    // before its next-event estimate (below).
    let mut hit: Option<Hit> = scene.intersect_covered(o, d, rng);
    let mut escape = None;
    loop {
        // The next-event sample's numbers are drawn first so that its table entry and
        // texels load while the vertex is set up (EnvLight::prefetch).
        let u_light = rng.next_2d();
        // The emitter's table this vertex samples (EnvTable::for_material).
        let table = hit.as_ref().map_or(EnvTable::Plain, |h| {
            EnvTable::for_material(&scene.scene.objects[h.object].material)
        });
        scene.env.prefetch(u_light, table);
        let Some(h) = hit else {
            let at = escape.unwrap_or_else(|| scene.env.locate(d, prev_table));
            let (le, w) = escaped_radiance(scene, at, prev_delta, prev_pdf, prev_table);
            for c in 0..3 {
                l[c] += beta[c] * le[c] * w;
            }
            break;
        };
        let obj = &scene.scene.objects[h.object];
        // Meshes are two-sided, but for single-sided glTF materials (whose back faces
        // the rays pass, TraceScene::coverage_along).
        let two_sided = matches!(obj.shape, Shape::Mesh { .. })
            && obj.gltf.as_ref().is_none_or(|g| g.double_sided);
        let wo_world = -d;
        // A glTF material's values at the hit (textures, normal map, emission).
        let point = scene.gltf_at(&h);
        let material = point
            .as_ref()
            .map_or_else(|| obj.material.clone(), |p| p.sample.bsdf.clone());
        if let Some(p) = &point {
            // Emission, found by the path (no next-event estimate of emitters).
            for c in 0..3 {
                l[c] += beta[c] * p.sample.emission[c] as f64;
            }
        }
        let is_glass = material.is_delta();
        // Shading normal: flipped towards the viewer for two-sided (mesh) materials.
        let n_shade = point.as_ref().map_or(h.n_shade, |p| p.n_shade);
        let mut ns = n_shade;
        if two_sided && !is_glass && wo_world.dot(ns) < 0.0 {
            ns = -ns;
        }
        if depth == 0 {
            first_normal = n_shade;
        }
        if depth + 1 >= max_depth {
            break;
        }
        let frame = Frame::from_normal(ns);
        let wo = frame.to_local(wo_world);
        // The continuation by sampling the BSDF, and its ray traced, before the
        // next-event estimate: where the ray escapes, the map's texels it reads load
        // while the estimate runs (EnvLight::locate). The random numbers are drawn in
        // the same order as without the reordering (the estimate draws none).
        let specular_scale =
            EnergyCompensation::get().specular_scale(scene.scene.scattering, &material, wo.z);
        let shading = Shading {
            h: &h,
            frame,
            wo,
            wo_world,
            specular_scale,
        };
        let (s, next) = continuation(scene, &material, &shading, table, rng);
        // Next-event estimation of the environment, then of the punctual lights (delta
        // lights: no MIS, every light every vertex).
        if !is_glass && wo.z > 0.0 {
            if let Some((f, le, w)) = next_event(scene, &material, &shading, u_light, table) {
                for c in 0..3 {
                    l[c] += beta[c] * f[c] * le[c] * w;
                }
            }
            for light in &scene.scene.lights {
                let e = punctual_light(scene, &material, &shading, light);
                for c in 0..3 {
                    l[c] += beta[c] * e[c];
                }
            }
        }
        // Continue the path.
        let (Some((s, _)), Some((wi_w, next_hit, at))) = (s, next) else {
            break;
        };
        for c in 0..3 {
            beta[c] *= s.weight[c];
        }
        prev_pdf = s.pdf;
        prev_delta = s.delta;
        prev_table = table;
        d = wi_w;
        hit = next_hit;
        escape = at;
        depth += 1;
        if depth >= 5 && !russian_roulette(&mut beta, rng) {
            break;
        }
        if luminance(beta) == 0.0 {
            break;
        }
    }
    (l, first_normal)
}

/// Renders `scene`; `progress` is called with the number of rows finished.
pub fn render(scene: &TraceScene, s: Settings, progress: &(dyn Fn(usize) + Sync)) -> Rendered {
    let (w, h) = (scene.scene.camera.width, scene.scene.camera.height);
    let passes = s.passes.clamp(1, s.spp.max(1));
    let per_pass = (s.spp / passes).max(1);
    let done = AtomicUsize::new(0);
    // Per row, per pixel: (mean, standard error, first-hit normal).
    type Pixel = ([f32; 3], [f32; 3], [f32; 3]);
    let rows: Vec<Vec<Pixel>> = (0..h)
        .into_par_iter()
        .map(|y| {
            let row: Vec<_> = (0..w)
                .map(|x| {
                    let pix = (y * w + x) as u64;
                    let mut pass_means = Vec::with_capacity(passes as usize);
                    let mut nsum = DVec3::ZERO;
                    for pass in 0..passes {
                        let mut rng =
                            Pcg32::new(mix64(s.seed ^ mix64(pix)), mix64(pass as u64 + 1));
                        let mut acc = [0.0f64; 3];
                        for _ in 0..per_pass {
                            let [ux, uy] = rng.next_2d();
                            let (o, d) = scene.scene.camera.ray(x as f64 + ux, y as f64 + uy);
                            let (l, n) = trace_path(scene, o, d, s.max_depth, &mut rng);
                            for c in 0..3 {
                                acc[c] += if l[c].is_finite() { l[c] } else { 0.0 };
                            }
                            nsum += n;
                        }
                        pass_means.push(acc.map(|v| v / per_pass as f64));
                    }
                    let np = passes as f64;
                    let mut mean = [0.0; 3];
                    for m in &pass_means {
                        for c in 0..3 {
                            mean[c] += m[c] / np;
                        }
                    }
                    let mut se = [0.0; 3];
                    if passes > 1 {
                        for c in 0..3 {
                            let var = pass_means
                                .iter()
                                .map(|m| (m[c] - mean[c]).powi(2))
                                .sum::<f64>()
                                / (np - 1.0);
                            se[c] = (var / np).sqrt();
                        }
                    }
                    let n = nsum / (passes * per_pass) as f64;
                    (
                        mean.map(|v| v as f32),
                        se.map(|v| v as f32),
                        n.as_vec3().to_array(),
                    )
                })
                .collect();
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            row
        })
        .collect();
    let mut out = Rendered {
        width: w,
        height: h,
        rgb: Vec::with_capacity(w * h),
        se: Vec::with_capacity(w * h),
        normal: Vec::with_capacity(w * h),
        samples: (w * h) as u64 * (passes * per_pass) as u64,
    };
    for row in rows {
        for (a, b, c) in row {
            out.rgb.push(a);
            out.se.push(b);
            out.normal.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ g(wi) dω over the upper hemisphere (glint-core's brute-force sum).
    fn hemisphere_sum(g: impl Fn(DVec3) -> [f64; 3]) -> [f64; 3] {
        glint_core::brdf::hemisphere_sum(768, 384, g)
    }

    fn gltf_materials() -> Vec<Material> {
        [(0.0, 0.3), (1.0, 0.3), (0.5, 0.8), (0.2, 0.1)]
            .into_iter()
            .map(|(metallic, roughness)| Material::Gltf {
                base_color: [0.9, 0.5, 0.2],
                metallic,
                roughness,
            })
            .collect()
    }

    #[test]
    fn gltf_sampling_pdf_integrates_to_its_hemisphere_share() {
        // The pdf over the upper hemisphere: the cosine lobe's share integrates to its
        // probability, the visible-normal lobe's to its probability times the fraction of
        // its reflections that stay above the surface (counted over 10⁵ samples).
        let wo = DVec3::new(0.4, 0.1, 0.9).normalize();
        for m in gltf_materials() {
            let Material::Gltf {
                base_color,
                metallic,
                roughness,
            } = m
            else {
                unreachable!()
            };
            let ps = gltf::specular_probability(base_color, metallic, wo.z);
            let mut rng = Pcg32::new(3, 5);
            let n = 100_000;
            let above = (0..n)
                .filter(|_| {
                    let u = rng.next_2d();
                    microfacet_reflection(Distribution::Ggx, wo, gltf::alpha(roughness), u)
                        .dir
                        .z
                        > 0.0
                })
                .count() as f64
                / n as f64;
            let want = (1.0 - ps) + ps * above;
            let total = hemisphere_sum(|wi| [bsdf_pdf(&m, wo, wi); 3])[0];
            assert!((total - want).abs() < 5e-3, "{m:?}: {total} vs {want}");
        }
    }

    #[test]
    fn gltf_sample_weights_estimate_the_directional_albedo() {
        // The mean of f·cos/pdf over the sampler's directions against the brute-force
        // ∫ f cos dω; tolerance 4 standard errors of the estimate.
        let wo = DVec3::new(0.5, -0.2, 0.8).normalize();
        for m in gltf_materials() {
            let want = hemisphere_sum(|wi| m.eval(wo, wi).map(|f| f * wi.z));
            let mut rng = Pcg32::new(7, 11);
            let n = 200_000;
            let (mut sum, mut sum2) = ([0.0; 3], [0.0; 3]);
            for _ in 0..n {
                if let Some(s) = sample_bsdf(&m, wo, true, [1.0; 3], &mut rng) {
                    for c in 0..3 {
                        sum[c] += s.weight[c];
                        sum2[c] += s.weight[c] * s.weight[c];
                    }
                }
            }
            for c in 0..3 {
                let mean = sum[c] / n as f64;
                let se = ((sum2[c] / n as f64 - mean * mean) / n as f64).sqrt();
                assert!(
                    (mean - want[c]).abs() < 4.0 * se + 1e-3 * want[c],
                    "{m:?} channel {c}: {mean} ± {se} vs {}",
                    want[c]
                );
            }
        }
    }
}
