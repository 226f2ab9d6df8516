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
use glam::Vec3A;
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
    bake_impl(mesh, bvh, p, &all, Some(others), progress)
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
    bake_impl(mesh, bvh, p, vertices, None, progress)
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
    others: Option<Occluder<'_>>,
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
                for (ray, b) in rays.iter().zip(blocked.iter()) {
                    let d = ray.dir.as_dvec3();
                    if !(*b || others.is_some_and(|f| f(origin.as_dvec3(), d))) {
                        basis::eval_with(p.order, &k, d.to_array(), y);
                        for i in 0..n {
                            t[i] += w * y[i];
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
