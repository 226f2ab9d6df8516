//! Bounding volume hierarchy over a mesh's triangles.
//!
//! - **Build** (`build.rs`): binned SAH (16 bins per axis) into a binary tree, then
//!   collapsed into an 8-wide tree (`wide.rs`): each node holds the boxes of up to 8
//!   children as structure-of-arrays rows, leaves hold their triangles in blocks of 4,
//!   also as structure-of-arrays, copied in traversal order.
//! - **Traversal** (`traverse.rs`): one ray against the 8 boxes of a node at once (AVX2, or
//!   two 4-wide halves with SSE2, or a portable scalar loop), then against 4 triangles at
//!   once; closest hit visits children nearest first and skips those beyond the current
//!   hit, any hit stops at the first hit.
//! - **Triangle test**: the watertight test of Woop, Benthin & Wald (2013), so rays cannot
//!   slip through edges shared by two triangles.
//!
//! Every kernel does the same IEEE operations in the same order, so all three give the
//! same hits, bit for bit (tested); [`Kernel::best`] picks the fastest the CPU has.

mod build;
mod cut;
mod traverse;
mod wide;

pub use cut::HemisphereCut;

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
#[derive(Clone, Copy, Debug, PartialEq)]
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

/// Which instruction set the traversal uses. All give identical results.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// 8 boxes per instruction (x86-64 with AVX2, detected at run time).
    Avx2,
    /// 4 boxes and 4 triangles per instruction (x86-64's baseline SSE2).
    Sse2,
    /// Portable scalar loops over the same data.
    Scalar,
}

impl Kernel {
    /// Every kernel, fastest first.
    pub const ALL: [Kernel; 3] = [Kernel::Avx2, Kernel::Sse2, Kernel::Scalar];

    /// The fastest kernel this CPU runs.
    pub fn best() -> Kernel {
        Kernel::ALL
            .into_iter()
            .find(|k| k.available())
            .unwrap_or(Kernel::Scalar)
    }

    /// Whether this CPU runs the kernel.
    pub fn available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse2 => true,
            Kernel::Scalar => true,
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }

    /// Lower-case name ("avx2", "sse2", "scalar").
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Avx2 => "avx2",
            Kernel::Sse2 => "sse2",
            Kernel::Scalar => "scalar",
        }
    }
}

/// The BVH of one mesh: an 8-wide tree over blocks of 4 triangles.
pub struct Bvh {
    nodes: Vec<wide::Node8>,
    blocks: Vec<wide::TriBlock>,
    /// Original triangle index of each lane of each block.
    block_ids: Vec<[u32; 4]>,
    /// Depth of the 8-wide tree (the root alone is 1).
    depth: usize,
    /// Largest side of the mesh's bounding box (0 for an empty mesh).
    extent: f32,
    kernel: Kernel,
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
        let d = r.dir.to_array();
        let a = r.dir.abs();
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
            inv_dir: (Vec3A::ONE / r.dir).clamp(Vec3A::splat(-f32::MAX), Vec3A::splat(f32::MAX)),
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
/// The SIMD kernels do these operations lane by lane in the same order.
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

impl Bvh {
    /// Builds the BVH of `mesh`, traversed with [`Kernel::best`].
    pub fn build(mesh: &Mesh) -> Bvh {
        let binary = build::binary_tree(mesh);
        let (nodes, blocks, block_ids, depth) = wide::collapse(&binary, mesh);
        let root = binary.nodes[0].bounds;
        Bvh {
            nodes,
            blocks,
            block_ids,
            depth,
            extent: (root.max - root.min).max_element().max(0.0),
            kernel: Kernel::best(),
        }
    }

    /// The same tree traversed with `kernel`; `None` when this CPU lacks it.
    pub fn with_kernel(mut self, kernel: Kernel) -> Option<Bvh> {
        kernel.available().then(|| {
            self.kernel = kernel;
            self
        })
    }

    /// The kernel traversals use.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Number of 8-wide nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Number of 4-triangle leaf blocks.
    pub fn block_count(&self) -> usize {
        self.blocks.len()
    }

    /// Depth of the tree (a root alone is 1).
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Closest hit along `ray` (of two at the same distance, the lower triangle index).
    pub fn closest(&self, ray: &Ray) -> Option<TriHit> {
        traverse::closest(self, ray, None)
    }

    /// True when anything intersects `ray` before `ray.t_max`.
    pub fn any_hit(&self, ray: &Ray) -> bool {
        traverse::any_hit(self, ray)
    }

    /// [`Bvh::any_hit_stream`] for rays leaving the point of `cut`: each ray that starts
    /// exactly at the cut's point and heads into its hemisphere (d·n, in f64, above
    /// 10⁻⁹ |d|) starts from the cut's entries instead of the root; the others take the
    /// whole tree. Same answers as [`Bvh::any_hit`] for every ray.
    pub fn any_hit_stream_cut(&self, cut: &HemisphereCut, rays: &[Ray], out: &mut [bool]) {
        traverse::any_hit_stream_cut(self, Some(cut), rays, out)
    }

    /// [`Bvh::closest`] of a ray leaving the point of `cut`: from the cut's entries where
    /// the ray starts exactly at its point and heads into its hemisphere, else from the
    /// root. The same hit as [`Bvh::closest`] (which breaks ties of distance by the
    /// triangle index, so the visiting order does not matter).
    pub fn closest_cut(&self, cut: &HemisphereCut, ray: &Ray) -> Option<TriHit> {
        traverse::closest(self, ray, Some(cut))
    }

    /// [`Bvh::any_hit`] of every ray into `out` (same length): several rays traversed
    /// interleaved on this thread, so one ray's memory latency overlaps the others' work.
    /// Same answers as one call per ray.
    pub fn any_hit_stream(&self, rays: &[Ray], out: &mut [bool]) {
        traverse::any_hit_stream(self, rays, out)
    }

    /// Shadow rays in parallel: one bool per ray (true = occluded).
    pub fn any_hit_batch(&self, rays: &[Ray]) -> Vec<bool> {
        let mut out = vec![false; rays.len()];
        out.par_chunks_mut(1024)
            .zip(rays.par_chunks(1024))
            .for_each(|(o, r)| self.any_hit_stream(r, o));
        out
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
