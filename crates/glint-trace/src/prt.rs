//! Precomputed radiance transfer for diffuse surfaces (Sloan, Kautz & Snyder 2002; the
//! paper's eq. 9–11): per vertex a transfer vector T with E(x) ≈ Σ_i T_i(x) L_i for the
//! lighting's SH radiance coefficients L_i, so the outgoing radiance of a diffuse surface
//! of albedo ρ is (ρ/π) Σ T_i L_i.
//!
//! - unshadowed: T_lm = ∫ max(0, n·ω) Y_lm(ω) dω = A_l Y_lm(n) (analytic);
//! - shadowed: T_lm = ∫ V(ω) max(0, n·ω) Y_lm(ω) dω, estimated with R cosine-distributed
//!   directions (in f32, the rays' precision) from an Owen-scrambled Sobol sequence
//!   (seeded by the vertex index):
//!   T_lm ≈ (π/R) Σ_k V(ω_k) Y_lm(ω_k), the paper's G(ω) = V(ω)(N·ω);
//! - interreflected: B further bounces of diffuse light between surfaces, each bounce
//!   T^b(x) = (ρ/R) Σ_{k blocked} T^{b−1}(y_k), with y_k the first hit of ray k and
//!   T^{b−1}(y_k) interpolated from its triangle's vertices; T = Σ_b T^b.
//!
//! Ray origins are offset along the geometric normal by 10⁻⁴ of the mesh size (no
//! self-shadow acne). The bakes trace each vertex's rays (shadow rays, and the closest hits
//! of interreflection and self-radiance) from its hemisphere cut
//! ([`crate::bvh::HemisphereCut`]), which gives the same answers as the whole tree.
//! Deterministic: the same mesh and parameters give the same bits.

use crate::bvh::{Bvh, HemisphereCut, Ray};
use crate::{Error, Result};
use glam::{DVec3, Vec3A};
use glint_core::brdf::sampling::cosine_hemisphere_f32_batch;
use glint_core::brdf::sequence::SobolOwen;
use glint_core::brdf::Frame;
use glint_core::sh::{basis, cosine_lobe};
use glint_scene::mesh::Mesh;
pub use glint_scene::prt::{Mode, PrtParams, SelfRadiance, Transfer};
use rayon::prelude::*;

/// Fewest rays per vertex for which the bakes trace from a hemisphere cut (measured: a
/// cut costs about 1 µs, 64 shadow rays trace 1.3× faster from it).
const CUT_MIN_RAYS: usize = 32;

/// Bakes transfer vectors for every vertex of `mesh` (with its BVH).
pub fn bake(
    mesh: &Mesh,
    bvh: &Bvh,
    p: PrtParams,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Transfer> {
    let all: Vec<usize> = (0..mesh.positions.len()).collect();
    bake_vertices(mesh, bvh, p, &all, progress)
}

/// A shadow-ray test against everything else in a scene: `(origin, unit direction)` →
/// blocked.
pub type Occluder<'a> = &'a (dyn Fn(glam::DVec3, glam::DVec3) -> bool + Sync);

/// [`bake`] with the rest of the scene as occluders too (a ground plane shadowed by the
/// objects standing on it): a ray is blocked when it hits the mesh or `others` reports a
/// hit. Occlusion by other objects carries no interreflection from them.
pub fn bake_in_scene(
    mesh: &Mesh,
    bvh: &Bvh,
    p: PrtParams,
    others: Occluder<'_>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Transfer> {
    let all: Vec<usize> = (0..mesh.positions.len()).collect();
    bake_impl(mesh, bvh, p, &all, Others::Opaque(others), progress)
}

/// What a scene lets through along a ray: `(origin, unit direction)` → the fraction of
/// the light from that direction that reaches the origin, in [0, 1] (0: blocked; glint
/// trace's `TraceScene::transmittance`).
pub type Transmission<'a> = &'a (dyn Fn(glam::DVec3, glam::DVec3) -> f64 + Sync);

/// [`bake`] (shadowed) with a visibility in [0, 1] taken from `through` alone, which must
/// see the mesh itself too: for scenes with surfaces that pass part of the light (glTF
/// MASK cut-outs and BLEND coverage), T_lm ≈ (π/R) Σ_k V(ω_k) Y_lm(ω_k) with V the
/// transmittance along ray k. `bvh` (the mesh's) only orders the work; the answers do not
/// depend on it.
pub fn bake_through(
    mesh: &Mesh,
    bvh: &Bvh,
    p: PrtParams,
    through: Transmission<'_>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Transfer> {
    if p.mode != Mode::Shadowed {
        return Err(Error::Invalid(
            "a transfer through partly covering surfaces is baked shadowed only".into(),
        ));
    }
    let all: Vec<usize> = (0..mesh.positions.len()).collect();
    bake_impl(mesh, bvh, p, &all, Others::Through(through), progress)
}

/// Bakes transfer vectors for the listed vertices only (unshadowed or shadowed; the
/// interreflected mode needs every vertex and bakes all). The result holds one vector per
/// listed vertex, in the order given.
pub fn bake_vertices(
    mesh: &Mesh,
    bvh: &Bvh,
    p: PrtParams,
    vertices: &[usize],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Transfer> {
    bake_impl(mesh, bvh, p, vertices, Others::None, progress)
}

/// What blocks a bake's rays besides the mesh's own BVH.
#[derive(Clone, Copy)]
enum Others<'a> {
    /// Nothing: the mesh alone.
    None,
    /// Opaque occluders, on top of the mesh.
    Opaque(Occluder<'a>),
    /// Everything, the mesh included, with partial transmittance.
    Through(Transmission<'a>),
}

/// The direct transfer's rays at one vertex: (triangle, b1, b2) of each blocked ray's
/// closest hit (the interreflected bake's records).
struct VertexRays {
    hits: Vec<(u32, f32, f32)>,
}

/// Adds `p.bounces` bounces of interreflection to `total` (`n` coefficients per vertex):
/// each bounce gathers the previous one's transfer at every vertex's blocked rays' hits
/// (`hits`, per vertex), interpolated over the hit triangle, times albedo / rays.
fn add_bounces(
    mesh: &Mesh,
    hits: &[&[(u32, f32, f32)]],
    p: PrtParams,
    n: usize,
    total: &mut [f64],
) {
    let mut prev = total.to_vec();
    for _ in 0..p.bounces {
        let next: Vec<Vec<f64>> = hits
            .par_iter()
            .map(|vertex_hits| {
                let mut acc = vec![0.0f64; n];
                for &(tri, b1, b2) in *vertex_hits {
                    let [a, b, c] = mesh.indices[tri as usize];
                    let (wa, wb, wc) = ((1.0 - b1 - b2) as f64, b1 as f64, b2 as f64);
                    for i in 0..n {
                        acc[i] += wa * prev[a as usize * n + i]
                            + wb * prev[b as usize * n + i]
                            + wc * prev[c as usize * n + i];
                    }
                }
                let s = p.albedo / p.rays as f64;
                acc.iter().map(|x| x * s).collect()
            })
            .collect();
        prev = next.into_iter().flatten().collect();
        for (t, b) in total.iter_mut().zip(&prev) {
            *t += b;
        }
    }
}

fn bake_impl(
    mesh: &Mesh,
    bvh: &Bvh,
    p: PrtParams,
    vertices: &[usize],
    others: Others<'_>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Transfer> {
    if !(2..=5).contains(&p.order) {
        return Err(Error::Invalid(format!(
            "PRT order {} out of range 2..=5",
            p.order
        )));
    }
    if p.mode != Mode::Unshadowed && p.rays == 0 {
        return Err(Error::Invalid("PRT needs at least 1 ray per vertex".into()));
    }
    let n = basis::num_coeffs(p.order);
    let k = basis::normalisation(p.order);
    let all: Vec<usize>;
    let vertices = if p.mode == Mode::Interreflected && vertices.len() != mesh.positions.len() {
        all = (0..mesh.positions.len()).collect();
        &all[..]
    } else {
        vertices
    };
    let nv = vertices.len();
    let eps = ray_offset(mesh);
    let done = std::sync::atomic::AtomicUsize::new(0);
    // Each worker's rays, their answers and the SH values, reused from vertex to vertex.
    let scratch = || (RayScratch::default(), Vec::<bool>::new(), vec![0.0f64; n]);
    let results: Vec<(Vec<f64>, VertexRays)> = vertices
        .par_iter()
        .map_init(scratch, |(scratch, blocked, y), &v| {
            let nrm = Vec3A::from(mesh.normals[v]).as_dvec3();
            let mut t = vec![0.0f64; n];
            let mut rec = VertexRays { hits: vec![] };
            if p.mode == Mode::Unshadowed {
                basis::eval_with(p.order, &k, nrm.to_array(), y);
                for l in 0..=p.order {
                    for m in 0..(2 * l + 1) {
                        let i = l * l + m;
                        t[i] = cosine_lobe(l) * y[i];
                    }
                }
            } else {
                let origin = vertex_rays(mesh, v, eps, p.rays, scratch);
                let (rays, cut) = scratch.cut_for(bvh, origin);
                let w = std::f64::consts::PI / p.rays as f64;
                blocked.clear();
                blocked.resize(rays.len(), false);
                if let Others::Through(through) = others {
                    for ray in rays {
                        let d = ray.dir.as_dvec3();
                        let v = through(origin.as_dvec3(), d).clamp(0.0, 1.0);
                        if v > 0.0 {
                            basis::eval_with(p.order, &k, d.to_array(), y);
                            for i in 0..n {
                                t[i] += w * v * y[i];
                            }
                        }
                    }
                } else {
                    if p.mode == Mode::Interreflected {
                        for (b, ray) in blocked.iter_mut().zip(rays.iter()) {
                            if let Some(h) = bvh.closest_cut(cut, ray) {
                                rec.hits.push((h.tri, h.b1, h.b2));
                                *b = true;
                            }
                        }
                    } else {
                        // Shadow rays interleaved, from the vertex's cut where it has one
                        // (Bvh::any_hit_stream_cut): same answers as the whole tree.
                        bvh.any_hit_stream_cut(cut, rays, blocked);
                    }
                    let opaque = |d: DVec3| match others {
                        Others::Opaque(f) => f(origin.as_dvec3(), d),
                        _ => false,
                    };
                    for (ray, b) in rays.iter().zip(blocked.iter()) {
                        let d = ray.dir.as_dvec3();
                        if !(*b || opaque(d)) {
                            basis::eval_with(p.order, &k, d.to_array(), y);
                            for i in 0..n {
                                t[i] += w * y[i];
                            }
                        }
                    }
                }
            }
            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
            (t, rec)
        })
        .collect();
    let mut total: Vec<f64> = results
        .iter()
        .flat_map(|(t, _)| t.iter().copied())
        .collect();
    if p.mode == Mode::Interreflected {
        let hits: Vec<&[(u32, f32, f32)]> = results.iter().map(|(_, r)| &r.hits[..]).collect();
        add_bounces(mesh, &hits, p, n, &mut total);
    }
    Ok(Transfer {
        order: p.order,
        mode: p.mode,
        vertices: nv,
        data: total.iter().map(|v| *v as f32).collect(),
        bounce: None,
    })
}

/// The ray origin offset along the normal: 10⁻⁴ of the mesh's largest extent.
fn ray_offset(mesh: &Mesh) -> f32 {
    let (mut lo, mut hi) = (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY));
    for q in &mesh.positions {
        lo = lo.min(Vec3A::from(*q));
        hi = hi.max(Vec3A::from(*q));
    }
    1e-4 * (hi - lo).max_element().max(1e-6)
}

/// A worker's buffers for [`vertex_rays`]: the rays and their local directions.
#[derive(Default)]
struct RayScratch {
    rays: Vec<Ray>,
    local: [Vec<f32>; 3],
    /// The normal of the rays' frame (f32, as the directions were built).
    normal: Vec3A,
    cut: HemisphereCut,
}

impl RayScratch {
    /// The rays just made, which leave `origin`, and their hemisphere cut: built where
    /// there are enough rays to pay for it (a cut costs about 7 rays' traversal), else
    /// empty, so that every ray takes the whole tree. Same answers either way.
    fn cut_for(&mut self, bvh: &Bvh, origin: Vec3A) -> (&[Ray], &HemisphereCut) {
        if self.rays.len() >= CUT_MIN_RAYS {
            bvh.hemisphere_cut(origin, self.normal, &mut self.cut);
        } else {
            self.cut.clear();
        }
        (&self.rays, &self.cut)
    }
}

/// Fills `s.rays` with vertex `v`'s `count` cosine-distributed rays (its own
/// Owen-scrambled Sobol sequence, directions in f32) from its position offset by `eps`
/// along the vertex normal; returns the origin.
fn vertex_rays(mesh: &Mesh, v: usize, eps: f32, count: u32, s: &mut RayScratch) -> Vec3A {
    let nrm = Vec3A::from(mesh.normals[v]).as_dvec3();
    let frame = Frame::from_normal(nrm);
    let origin = Vec3A::from(mesh.positions[v]) + Vec3A::from(nrm.as_vec3()) * eps;
    let (ft, fb, fn_) = (
        Vec3A::from(frame.t.as_vec3()),
        Vec3A::from(frame.b.as_vec3()),
        Vec3A::from(frame.n.as_vec3()),
    );
    s.normal = fn_;
    let sequence = SobolOwen::new(v as u32);
    let n = count as usize;
    for l in &mut s.local {
        l.resize(n, 0.0);
    }
    let [xs, ys, zs] = &mut s.local;
    cosine_hemisphere_f32_batch(&sequence, 0, xs, ys, zs);
    s.rays.clear();
    s.rays.extend((0..n).map(|r| Ray {
        origin,
        dir: ft * xs[r] + fb * ys[r] + fn_ * zs[r],
        t_max: f32::INFINITY,
    }));
    origin
}

/// The radiance leaving a mesh point back along a ray: `(triangle, b1, b2, direction)` of
/// the ray's first hit (barycentrics of corners 1 and 2; the ray's unit direction, so the
/// radiance wanted travels along −direction) → linear RGB.
pub type Outgoing<'a> = &'a (dyn Fn(u32, f32, f32, Vec3A) -> [f32; 3] + Sync);

/// Bakes [`SelfRadiance`] of `mesh` at `order` (0..=5): per vertex, the same `rays`
/// cosine-distributed rays as the shadowed transfer ([`bake`]); each that hits the mesh
/// adds `outgoing` at its first hit, S_lm ≈ (π/R) Σ_{k hits} L_k Y_lm(ω_k): the
/// projection over exactly the directions the shadowed transfer leaves out. Deterministic.
pub fn bake_self_radiance(
    mesh: &Mesh,
    bvh: &Bvh,
    order: usize,
    rays: u32,
    outgoing: Outgoing<'_>,
) -> Result<SelfRadiance> {
    if order > 5 {
        return Err(Error::Invalid(format!(
            "self-radiance order {order} out of range 0..=5"
        )));
    }
    if rays == 0 {
        return Err(Error::Invalid(
            "the self-radiance bake needs at least 1 ray per vertex".into(),
        ));
    }
    let n = basis::num_coeffs(order);
    let k = basis::normalisation(order);
    let eps = ray_offset(mesh);
    let w = std::f64::consts::PI / rays as f64;
    let scratch = || (RayScratch::default(), vec![0.0f64; n]);
    let per_vertex: Vec<Vec<f32>> = (0..mesh.positions.len())
        .into_par_iter()
        .map_init(scratch, |(buf, y), v| {
            let origin = vertex_rays(mesh, v, eps, rays, buf);
            let (traced, cut) = buf.cut_for(bvh, origin);
            let mut acc = vec![[0.0f64; 3]; n];
            for ray in traced {
                if let Some(h) = bvh.closest_cut(cut, ray) {
                    let l = outgoing(h.tri, h.b1, h.b2, ray.dir);
                    basis::eval_with(order, &k, ray.dir.as_dvec3().to_array(), y);
                    for (a, yi) in acc.iter_mut().zip(y.iter()) {
                        for c in 0..3 {
                            a[c] += w * yi * l[c] as f64;
                        }
                    }
                }
            }
            acc.iter().flat_map(|a| a.map(|x| x as f32)).collect()
        })
        .collect();
    Ok(SelfRadiance {
        order,
        vertices: mesh.positions.len(),
        data: per_vertex.concat(),
    })
}

/// What the surface at a bounce ray's hit sends back along the ray, as weights on the
/// lighting (world frame, per channel), for [`bake_bounce`]:
/// L_c ≈ diffuse_c · Σ_i T_i(y) L_ic plus specular_c · Σ_lm g_l(m) Y_lm(reflected) L_lm,c
/// plus through_c · Σ_i Y_i(d) L_ic, with T(y) the hit's irradiance transfer (its shadowed
/// transfer where baked, its grid's for an analytic sphere, else the unshadowed cosine
/// lobe at its normal) and g_l(m) = exp(−(l m)²) the SH attenuation of a reflected lobe of
/// roughness m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HitResponse {
    /// ρ_d/π: the diffuse albedo over π (1/sr), multiplying the hit's irradiance.
    pub diffuse: [f64; 3],
    /// The specular lobe's directional albedo (F0·A + B of the DFG table).
    pub specular: [f64; 3],
    /// The lobe's reflected direction (unit, world) and roughness (Beckmann m or GGX α).
    pub reflected: DVec3,
    /// The lobe's roughness.
    pub m: f64,
    /// What a smooth dielectric lets through along the ray (the lighting behind it).
    pub through: [f64; 3],
}

/// The [`HitResponse`] of the surface at `h` seen along unit `d` (the ray's direction):
/// the object's material, or its glTF material evaluated there (textures, vertex colour,
/// normal map). Diffuse: albedo/π (glTF: (1 − metallic)(1 − 0.04)·base/π, the dielectric
/// Fresnel's share at normal incidence); microfacet lobes: F0·A + B at the hit's view
/// cosine; glass: (1 − F)² of the entry and exit (a straight path through, F the exact
/// Fresnel at the hit's cosine) as `through` and F as a mirror lobe. A hit on the back of
/// a surface sends no diffuse light (the inside of a closed mesh).
pub fn hit_response(
    ts: &crate::scene::TraceScene<'_>,
    h: &crate::scene::Hit,
    d: DVec3,
) -> HitResponse {
    use glint_core::brdf::scattering::EnergyCompensation;
    use glint_core::brdf::Material;
    let obj = &ts.scene.objects[h.object];
    let (material, mut n) = match ts.gltf_at(h) {
        Some(gp) => (gp.sample.bsdf, gp.n_shade),
        None => (obj.material.clone(), h.n_shade),
    };
    let front = n.dot(d) < 0.0;
    if !front {
        n = -n;
    }
    let cos_o = (-n.dot(d)).clamp(1e-4, 1.0);
    let reflected = d - 2.0 * n.dot(d) * n;
    let mut out = HitResponse {
        reflected,
        ..HitResponse::default()
    };
    let inv_pi = std::f64::consts::FRAC_1_PI;
    let lobe = |f0: [f64; 3], dist, m: f64, ks: f64| {
        let [a, b, _] = EnergyCompensation::get().table(dist).lookup(cos_o, m);
        f0.map(|f| ks * (f * a + b))
    };
    match material {
        Material::Diffuse { albedo } => {
            out.diffuse = albedo.map(|a| a * inv_pi);
        }
        Material::CookTorrance { m, f0, model } => {
            out.specular = lobe(f0, model, m, 1.0);
            out.m = m;
        }
        Material::Paper {
            kd,
            ks,
            m,
            f0,
            model,
        } => {
            out.diffuse = kd.map(|k| k * inv_pi);
            out.specular = lobe(f0, model, m, ks);
            out.m = m;
        }
        Material::Gltf {
            base_color,
            metallic,
            roughness,
        } => {
            out.diffuse = base_color.map(|c| (1.0 - metallic) * (1.0 - 0.04) * c * inv_pi);
            out.m = glint_core::brdf::gltf::alpha(roughness);
            out.specular = lobe(
                glint_core::brdf::gltf::f0(base_color, metallic),
                glint_core::brdf::Distribution::Ggx,
                out.m,
                1.0,
            );
        }
        Material::Dielectric { ior } => {
            let f = glint_core::brdf::microfacet::fresnel_dielectric(cos_o, ior).0;
            out.specular = [f; 3];
            out.through = [(1.0 - f) * (1.0 - f); 3];
            return out;
        }
    }
    if !front {
        out.diffuse = [0.0; 3];
    }
    out
}

/// Bakes the coloured one-bounce transfer ([`glint_scene::prt::Bounce`]) of object `object` of `ts` (a mesh, or an analytic sphere on its grid):
/// per vertex, `rays` cosine-distributed rays (the vertex's Owen-scrambled Sobol
/// sequence, as the shadowed transfer's) traced against the whole scene; each that hits a
/// surface y adds what y sends back along it ([`hit_response`], the hit's irradiance
/// transfer from `transfers` where the hit object has one), so that
/// B_ic ≈ (π/R) Σ_{k hits} w_ic(y_k) and E_bounce,c = Σ_i B_ic L_ic. The light y receives
/// is its shadowed transfer plus the bounce `transfers` already hold for it: baked from
/// transfers without bounces it is one bounce, and baked again from its own result, two
/// (and so on). Deterministic.
pub fn bake_bounce(
    ts: &crate::scene::TraceScene<'_>,
    transfers: &[Option<Transfer>],
    object: usize,
    order: usize,
    rays: u32,
) -> Result<glint_scene::prt::Bounce> {
    use glint_scene::scene::Shape;
    // A sphere's transfer lives on its grid's points (glint_scene::prt::sphere_grid_mesh).
    let grid;
    let mesh = match &ts.scene.objects[object].shape {
        Shape::Mesh { mesh } => &**mesh,
        Shape::Sphere(s) => {
            grid = glint_scene::prt::sphere_grid_mesh(s.center, s.radius);
            &grid
        }
    };
    if !(2..=5).contains(&order) || rays == 0 {
        return Err(Error::Invalid(format!(
            "bounce transfer of order {order} with {rays} rays: the order must be 2..=5 and the rays at least 1"
        )));
    }
    for (i, t) in transfers.iter().enumerate() {
        if let (Some(t), Some(o)) = (t, ts.scene.objects.get(i)) {
            let nv = match &o.shape {
                Shape::Mesh { mesh } => mesh.positions.len(),
                Shape::Sphere(_) => glint_scene::prt::SPHERE_GRID_POINTS,
            };
            if t.order != order || t.vertices != nv {
                return Err(Error::Invalid(format!(
                    "object {i}: its transfer (order {}, {} vertices) does not match the bounce's order {order} and its mesh ({nv} vertices)",
                    t.order, t.vertices
                )));
            }
        }
    }
    let n = basis::num_coeffs(order);
    let k = basis::normalisation(order);
    let eps = ray_offset(mesh);
    let w = std::f64::consts::PI / rays as f64;
    let scratch = || (RayScratch::default(), vec![0.0f64; n], vec![0.0f64; n]);
    let per_vertex: Vec<Vec<f32>> = (0..mesh.positions.len())
        .into_par_iter()
        .map_init(scratch, |(buf, y, ty), v| {
            vertex_rays(mesh, v, eps, rays, buf);
            let mut acc = vec![[0.0f64; 3]; n];
            for ray in &buf.rays {
                let d = ray.dir.as_dvec3();
                let Some(h) = ts.intersect(ray.origin.as_dvec3(), d) else {
                    continue;
                };
                let r = hit_response(ts, &h, d);
                if r.diffuse.iter().any(|&c| c > 0.0) {
                    // The hit's irradiance transfer: its bake (with its own bounce where
                    // it has one: one more bounce), interpolated, or the unshadowed
                    // cosine lobe at its normal.
                    let hit_transfer = transfers.get(h.object).and_then(|t| t.as_ref());
                    // The hit's transfer points and their weights: its triangle's
                    // corners, or a sphere's grid points about its normal.
                    let corners: Option<[(usize, f64); 4]> =
                        match (hit_transfer, &ts.scene.objects[h.object].shape) {
                            (Some(_), Shape::Mesh { mesh: hm }) => {
                                let tri = hm.indices[h.tri as usize];
                                let b0 = 1.0 - h.b1 as f64 - h.b2 as f64;
                                Some([
                                    (tri[0] as usize, b0),
                                    (tri[1] as usize, h.b1 as f64),
                                    (tri[2] as usize, h.b2 as f64),
                                    (tri[0] as usize, 0.0),
                                ])
                            }
                            (Some(_), Shape::Sphere(_)) => {
                                let w = glint_scene::prt::sphere_grid_weights(
                                    h.n_shade.as_vec3().to_array(),
                                );
                                Some(w.map(|(k, x)| (k, x as f64)))
                            }
                            _ => None,
                        };
                    match (hit_transfer, corners) {
                        (Some(t), Some(corners)) => {
                            for (vi, bw) in corners {
                                if bw == 0.0 {
                                    continue;
                                }
                                for (i, tv) in t.vertex(vi).iter().enumerate() {
                                    let wt = w * bw * *tv as f64;
                                    for ch in 0..3 {
                                        acc[i][ch] += wt * r.diffuse[ch];
                                    }
                                }
                                if let Some(b) = &t.bounce {
                                    let bv = &b.data[vi * n * 3..(vi + 1) * n * 3];
                                    for i in 0..n {
                                        for ch in 0..3 {
                                            acc[i][ch] +=
                                                w * bw * r.diffuse[ch] * bv[3 * i + ch] as f64;
                                        }
                                    }
                                }
                            }
                        }
                        _ => {
                            let mut nn = h.n_shade;
                            if nn.dot(d) > 0.0 {
                                nn = -nn;
                            }
                            basis::eval_with(order, &k, nn.to_array(), ty);
                            for l in 0..=order {
                                for m in 0..(2 * l + 1) {
                                    let i = l * l + m;
                                    for ch in 0..3 {
                                        acc[i][ch] += w * r.diffuse[ch] * cosine_lobe(l) * ty[i];
                                    }
                                }
                            }
                        }
                    }
                }
                if r.specular.iter().any(|&c| c > 0.0) {
                    basis::eval_with(order, &k, r.reflected.to_array(), y);
                    for l in 0..=order {
                        let g = (-(l as f64 * r.m).powi(2)).exp();
                        for m in 0..(2 * l + 1) {
                            let i = l * l + m;
                            for c in 0..3 {
                                acc[i][c] += w * r.specular[c] * g * y[i];
                            }
                        }
                    }
                }
                if r.through.iter().any(|&c| c > 0.0) {
                    basis::eval_with(order, &k, d.to_array(), y);
                    for (a, yi) in acc.iter_mut().zip(y.iter()) {
                        for c in 0..3 {
                            a[c] += w * r.through[c] * yi;
                        }
                    }
                }
            }
            acc.iter().flat_map(|a| a.map(|x| x as f32)).collect()
        })
        .collect();
    Ok(glint_scene::prt::Bounce {
        rays,
        data: per_vertex.concat(),
    })
}
