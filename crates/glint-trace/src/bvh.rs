//! Bounding volume hierarchy over a mesh's triangles: binned SAH build (16 bins per axis),
//! a flattened depth-first node array (left child follows its parent), closest-hit and
//! any-hit traversal, and the watertight ray–triangle test of Woop, Benthin & Wald (2013),
//! so rays cannot slip through edges shared by two triangles.

use glam::Vec3A;
use glint_scene::mesh::Mesh;
use rayon::prelude::*;

/// A ray: origin, direction (need not be unit), and the far end t_max of the interval
/// (0, t_max) a hit must lie in.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Origin.
    pub origin: Vec3A,
    /// Direction (need not be unit; t is in its units).
    pub dir: Vec3A,
    /// Largest t considered.
    pub t_max: f32,
}

/// A triangle hit: distance, triangle index, barycentrics (b1, b2) of corners 1 and 2.
#[derive(Clone, Copy, Debug)]
pub struct TriHit {
    /// Distance along the ray, in units of its direction.
    pub t: f32,
    /// Triangle index.
    pub tri: u32,
    /// Barycentric of corner 1.
    pub b1: f32,
    /// Barycentric of corner 2.
    pub b2: f32,
}

#[derive(Clone, Copy, Debug, Default)]
struct Aabb {
    min: Vec3A,
    max: Vec3A,
}

impl Aabb {
    fn empty() -> Self {
        Aabb {
            min: Vec3A::splat(f32::INFINITY),
            max: Vec3A::splat(f32::NEG_INFINITY),
        }
    }
    fn grow(&mut self, p: Vec3A) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    fn merge(&mut self, o: &Aabb) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
    }
    fn area(&self) -> f32 {
        let d = (self.max - self.min).max(Vec3A::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }
}

/// A flattened node: interior nodes have `count == 0`, their left child at index + 1 and
/// their right child at `offset`; leaves hold `count` triangles from `offset` in the
/// permuted triangle order.
#[derive(Clone, Copy, Debug)]
struct Node {
    min: [f32; 3],
    max: [f32; 3],
    offset: u32,
    count: u16,
    axis: u16,
}

/// The BVH of one mesh. Triangle data is copied in traversal order for locality.
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle corners in leaf order.
    tris: Vec<[Vec3A; 3]>,
    /// Original triangle index of each entry of `tris`.
    tri_ids: Vec<u32>,
}

/// Precomputed per-ray data of the watertight test.
#[derive(Clone, Copy)]
struct RayPre {
    org: Vec3A,
    inv_dir: Vec3A,
    kx: usize,
    ky: usize,
    kz: usize,
    sx: f32,
    sy: f32,
    sz: f32,
}

impl RayPre {
    fn new(r: &Ray) -> Self {
        let d = r.dir;
        let a = d.abs();
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        RayPre {
            org: r.origin,
            // ±∞ for zero components would give 0·∞ = NaN on slab planes; the largest
            // finite float keeps the slab test exact and NaN-free.
            inv_dir: (Vec3A::ONE / d).clamp(Vec3A::splat(-f32::MAX), Vec3A::splat(f32::MAX)),
            kx,
            ky,
            kz,
            sx: d[kx] / d[kz],
            sy: d[ky] / d[kz],
            sz: 1.0 / d[kz],
        }
    }
}

/// Watertight ray–triangle intersection; returns (t, b1, b2) with t in (0, t_max).
#[inline(always)]
fn intersect_tri(p: &RayPre, v: &[Vec3A; 3], t_max: f32) -> Option<(f32, f32, f32)> {
    let a = (v[0] - p.org).to_array();
    let b = (v[1] - p.org).to_array();
    let c = (v[2] - p.org).to_array();
    let (ax, ay) = (a[p.kx] - p.sx * a[p.kz], a[p.ky] - p.sy * a[p.kz]);
    let (bx, by) = (b[p.kx] - p.sx * b[p.kz], b[p.ky] - p.sy * b[p.kz]);
    let (cx, cy) = (c[p.kx] - p.sx * c[p.kz], c[p.ky] - p.sy * c[p.kz]);
    let mut u = cx * by - cy * bx;
    let mut vv = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    if u == 0.0 || vv == 0.0 || w == 0.0 {
        // Edge cases in double precision, as the paper prescribes.
        u = (cx as f64 * by as f64 - cy as f64 * bx as f64) as f32;
        vv = (ax as f64 * cy as f64 - ay as f64 * cx as f64) as f32;
        w = (bx as f64 * ay as f64 - by as f64 * ax as f64) as f32;
    }
    if (u < 0.0 || vv < 0.0 || w < 0.0) && (u > 0.0 || vv > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + vv + w;
    if det == 0.0 {
        return None;
    }
    let (az, bz, cz) = (p.sz * a[p.kz], p.sz * b[p.kz], p.sz * c[p.kz]);
    let t = u * az + vv * bz + w * cz;
    let inv = 1.0 / det;
    let t = t * inv;
    if !(t > 0.0 && t < t_max) {
        return None;
    }
    Some((t, vv * inv, w * inv))
}

/// max/min without NaN fix-ups (maxss/minss): slab distances are never NaN here except
/// for 0·∞ on a box face, where either answer is conservative.
#[inline(always)]
fn fmax(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}
#[inline(always)]
fn fmin(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

#[inline(always)]
fn hit_box(p: &RayPre, n: &Node, t_max: f32) -> bool {
    let t0 = (Vec3A::from(n.min) - p.org) * p.inv_dir;
    let t1 = (Vec3A::from(n.max) - p.org) * p.inv_dir;
    let (near, far) = (t0.min(t1), t0.max(t1));
    let tmin = fmax(fmax(near.x, near.y), fmax(near.z, 0.0));
    let tmax = fmin(fmin(far.x, far.y), fmin(far.z, t_max));
    // A relative margin of 2 ulps keeps the slab test conservative (Ize 2013).
    tmin <= tmax * 1.000_000_2
}

const BINS: usize = 16;
const MAX_LEAF: usize = 4;

struct BuildTri {
    bounds: Aabb,
    centroid: Vec3A,
    id: u32,
}

impl Bvh {
    /// Builds the BVH of `mesh`.
    pub fn build(mesh: &Mesh) -> Bvh {
        let mut items: Vec<BuildTri> = (0..mesh.triangle_count())
            .into_par_iter()
            .map(|t| {
                let p = mesh.triangle(t);
                let mut b = Aabb::empty();
                for v in p {
                    b.grow(v);
                }
                BuildTri {
                    bounds: b,
                    centroid: (b.min + b.max) * 0.5,
                    id: t as u32,
                }
            })
            .collect();
        let mut nodes = Vec::with_capacity(2 * items.len().max(1));
        let n = items.len();
        build_rec(&mut items, 0, n, &mut nodes);
        let tri_ids: Vec<u32> = items.iter().map(|i| i.id).collect();
        let tris = tri_ids.iter().map(|&i| mesh.triangle(i as usize)).collect();
        Bvh {
            nodes,
            tris,
            tri_ids,
        }
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Closest hit along `ray`.
    pub fn closest(&self, ray: &Ray) -> Option<TriHit> {
        let p = RayPre::new(ray);
        let mut best: Option<TriHit> = None;
        let mut t_max = ray.t_max;
        let mut stack = [0u32; 64];
        let mut sp = 0;
        let mut idx = 0usize;
        loop {
            let n = &self.nodes[idx];
            if hit_box(&p, n, t_max) {
                if n.count > 0 {
                    for k in n.offset as usize..n.offset as usize + n.count as usize {
                        if let Some((t, b1, b2)) = intersect_tri(&p, &self.tris[k], t_max) {
                            t_max = t;
                            best = Some(TriHit {
                                t,
                                tri: self.tri_ids[k],
                                b1,
                                b2,
                            });
                        }
                    }
                } else {
                    // Visit the near child first.
                    let (first, second) = if ray.dir[n.axis as usize] < 0.0 {
                        (n.offset as usize, idx + 1)
                    } else {
                        (idx + 1, n.offset as usize)
                    };
                    stack[sp] = second as u32;
                    sp += 1;
                    idx = first;
                    continue;
                }
            }
            if sp == 0 {
                break;
            }
            sp -= 1;
            idx = stack[sp] as usize;
        }
        best
    }

    /// True when anything intersects `ray` before `ray.t_max`.
    pub fn any_hit(&self, ray: &Ray) -> bool {
        let p = RayPre::new(ray);
        let mut stack = [0u32; 64];
        let mut sp = 0;
        let mut idx = 0usize;
        loop {
            let n = &self.nodes[idx];
            if hit_box(&p, n, ray.t_max) {
                if n.count > 0 {
                    for k in n.offset as usize..n.offset as usize + n.count as usize {
                        if intersect_tri(&p, &self.tris[k], ray.t_max).is_some() {
                            return true;
                        }
                    }
                } else {
                    stack[sp] = n.offset;
                    sp += 1;
                    idx += 1;
                    continue;
                }
            }
            if sp == 0 {
                return false;
            }
            sp -= 1;
            idx = stack[sp] as usize;
        }
    }

    /// Shadow rays in parallel: one bool per ray (true = occluded).
    pub fn any_hit_batch(&self, rays: &[Ray]) -> Vec<bool> {
        rays.par_iter().map(|r| self.any_hit(r)).collect()
    }
}

/// Incoherent shadow rays for benchmarks: from every `stride`-th vertex of `mesh`
/// (offset 2·10⁻⁴ along its normal), `per_vertex` cosine-distributed directions from the
/// vertex's Owen-scrambled Sobol sequence.
pub fn surface_shadow_rays(mesh: &Mesh, per_vertex: u32, stride: usize) -> Vec<Ray> {
    use glint_core::brdf::{sampling::cosine_hemisphere, sequence::sobol_owen, Frame};
    (0..mesh.positions.len())
        .step_by(stride.max(1))
        .flat_map(|v| {
            let n = Vec3A::from(mesh.normals[v]);
            let f = Frame::from_normal(n.as_dvec3());
            let o = Vec3A::from(mesh.positions[v]) + n * 2e-4;
            (0..per_vertex).map(move |k| Ray {
                origin: o,
                dir: Vec3A::from(
                    f.to_world(cosine_hemisphere(sobol_owen(k, v as u32)).dir)
                        .as_vec3(),
                ),
                t_max: f32::INFINITY,
            })
        })
        .collect()
}

/// Brute-force closest hit over every triangle (for tests).
pub fn closest_brute_force(mesh: &Mesh, ray: &Ray) -> Option<TriHit> {
    let p = RayPre::new(ray);
    let mut best: Option<TriHit> = None;
    let mut t_max = ray.t_max;
    for t in 0..mesh.triangle_count() {
        if let Some((th, b1, b2)) = intersect_tri(&p, &mesh.triangle(t), t_max) {
            t_max = th;
            best = Some(TriHit {
                t: th,
                tri: t as u32,
                b1,
                b2,
            });
        }
    }
    best
}

fn build_rec(items: &mut [BuildTri], start: usize, end: usize, nodes: &mut Vec<Node>) -> usize {
    let mut bounds = Aabb::empty();
    let mut cb = Aabb::empty();
    for it in &items[start..end] {
        bounds.merge(&it.bounds);
        cb.grow(it.centroid);
    }
    let me = nodes.len();
    nodes.push(Node {
        min: bounds.min.to_array(),
        max: bounds.max.to_array(),
        offset: start as u32,
        count: (end - start) as u16,
        axis: 0,
    });
    let n = end - start;
    if n <= MAX_LEAF {
        return me;
    }
    // Binned SAH over the centroid bounds.
    let extent = cb.max - cb.min;
    let mut best = (f32::INFINITY, 0usize, 0usize); // (cost, axis, split bin)
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let mut bins = [(Aabb::empty(), 0usize); BINS];
        let scale = BINS as f32 / extent[axis];
        for it in &items[start..end] {
            let b = (((it.centroid[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
            bins[b].0.merge(&it.bounds);
            bins[b].1 += 1;
        }
        let mut right_area = [0f32; BINS];
        let mut right_count = [0usize; BINS];
        let mut acc = Aabb::empty();
        let mut cnt = 0;
        for b in (1..BINS).rev() {
            acc.merge(&bins[b].0);
            cnt += bins[b].1;
            right_area[b] = acc.area();
            right_count[b] = cnt;
        }
        let mut left = Aabb::empty();
        let mut lc = 0;
        for b in 1..BINS {
            left.merge(&bins[b - 1].0);
            lc += bins[b - 1].1;
            if lc == 0 || right_count[b] == 0 {
                continue;
            }
            let cost = left.area() * lc as f32 + right_area[b] * right_count[b] as f32;
            if cost < best.0 {
                best = (cost, axis, b);
            }
        }
    }
    let leaf_cost = bounds.area() * n as f32;
    let (axis, mid) = if best.0.is_finite() && (best.0 < leaf_cost || n > u16::MAX as usize / 2) {
        let (_, axis, split) = best;
        let scale = BINS as f32 / extent[axis];
        let mut i = start;
        let mut j = end;
        while i < j {
            let b = (((items[i].centroid[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
            if b < split {
                i += 1;
            } else {
                j -= 1;
                items.swap(i, j);
            }
        }
        (axis, i)
    } else if n > MAX_LEAF * 4 || !best.0.is_finite() {
        // Degenerate centroids (all equal) or SAH prefers a leaf that is too big: median split.
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        items[start..end].sort_by(|a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
        (axis, start + n / 2)
    } else {
        return me;
    };
    if mid == start || mid == end {
        let m = start + n / 2;
        build_children(items, start, m, end, axis, me, nodes);
    } else {
        build_children(items, start, mid, end, axis, me, nodes);
    }
    me
}

fn build_children(
    items: &mut [BuildTri],
    start: usize,
    mid: usize,
    end: usize,
    axis: usize,
    me: usize,
    nodes: &mut Vec<Node>,
) {
    build_rec(items, start, mid, nodes);
    let right = build_rec(items, mid, end, nodes);
    nodes[me].count = 0;
    nodes[me].offset = right as u32;
    nodes[me].axis = axis as u16;
}
