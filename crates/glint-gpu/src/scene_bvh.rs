//! The scene's ray structure for render/scene_rays.wgsl's rays between objects
//! (docs/realtime.md, "Light between objects"): a top level over every object's bounds
//! (glint-bvh's tree, packed as [`crate::mesh_bvh`] packs a mesh's, leaves holding
//! objects), each object's record (shape, material as its [`ObjectU`] block has it, where
//! its mesh BVH and transfer start), each mesh's packed BVH ([`crate::mesh_bvh::Bvh`]),
//! and each mesh's PRT transfer and coloured bounce, all as f32 words (u32 fields
//! bit-cast) in one storage buffer (group 2, binding 1).
//!
//! Layout, word offsets from the start:
//! - `[0]` object count, `[1]` where the top-level nodes start, `[2]` where the object
//!   order starts, `[3]` where the records start (u32; words 4..8 are zero);
//! - top-level nodes, [`NODE_WORDS`] each: min x y z, `a`, max x y z, `count` — `count`
//!   0: an inner node with children `a` and `a + 1`; otherwise a leaf of objects
//!   `order[a .. a + count]`;
//! - the order: object indices (u32);
//! - the records, [`RECORD_WORDS`] each ([`Record`]);
//! - the meshes' BVH blocks, transfers and bounces, where the records point.
//!
//! [`SceneBvh::trace`] is render/scene_rays.wgsl's `trace_scene`, operation for operation.

use crate::mesh_bvh::{pack_nodes, safe_inv, NODE_WORDS};
use crate::uniforms::{ObjectU, SHAPE_SPHERE};
use glam::Vec3;
use glint_bvh::{Aabb, BinaryTree, BuildParams};
use glint_scene::mesh::Mesh;

/// Words of the header.
pub const SCENE_HEADER_WORDS: usize = 8;
/// Words per object record.
pub const RECORD_WORDS: usize = 24;
/// Entries of the shader's top-level traversal stack (≥ [`TOP_PARAMS`]' depth + 1).
pub const TOP_STACK_SIZE: usize = 16;

/// The top level's build: one object per leaf, at most 15 levels.
pub const TOP_PARAMS: BuildParams = BuildParams {
    bins: 12,
    leaf_size: 1,
    sah_leaf_size: 1,
    median_depth: TOP_STACK_SIZE - 1,
    max_depth: TOP_STACK_SIZE - 1,
};

/// An object's record: what a ray that hits it needs. Word offsets within the record:
/// `[0]` shape (`SHAPE_*`), `[1]` material kind (`MATERIAL_*`), `[2]` model, `[3]` where
/// its mesh BVH block starts (0: a sphere), `[4..8]` bounding sphere (centre, radius; the
/// sphere itself for spheres), `[8..12]` kd rgb, ks, `[12..16]` f0 rgb, m, `[16]` ior,
/// `[17]` first layer of its model's prefiltered cube, `[18]` where its transfer starts
/// (0: none), `[19]` where its coloured bounce starts (0: none), `[20]` where its
/// vertices' glTF materials start (0: none; 5 words per vertex: base colour rgb,
/// metallic, roughness — glint_scene's `GltfMaterial::vertex_materials`), `[21..24]`
/// zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    /// `SHAPE_MESH` or `SHAPE_SPHERE`.
    pub shape: u32,
    /// `MATERIAL_*` code.
    pub material: u32,
    /// 0 Beckmann, 1 GGX.
    pub model: u32,
    /// Where the mesh's packed BVH starts (words; 0: none).
    pub blas: u32,
    /// Bounding sphere: centre, radius.
    pub sphere: [f32; 4],
    /// Diffuse albedo.
    pub kd: Vec3,
    /// Specular weight.
    pub ks: f32,
    /// Fresnel reflectance at normal incidence.
    pub f0: Vec3,
    /// Roughness.
    pub m: f32,
    /// Index of refraction.
    pub ior: f32,
    /// First array layer of the model's prefiltered cube.
    pub layer_base: f32,
    /// Where the transfer starts (words; 0: none).
    pub transfer: u32,
    /// Where the coloured bounce starts (words; 0: none).
    pub bounce: u32,
    /// Where the vertices' glTF materials start (words; 0: none).
    pub vertex_material: u32,
}

/// A hit of [`SceneBvh::trace`]: distance, object, and for meshes the triangle (BVH
/// order) with the barycentrics of its vertices 1 and 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneHit {
    /// Distance along the ray.
    pub t: f32,
    /// The object hit.
    pub object: u32,
    /// Triangle (meshes).
    pub tri: u32,
    /// Barycentric of vertex 1.
    pub b1: f32,
    /// Barycentric of vertex 2.
    pub b2: f32,
}

/// The packed scene (module docs).
#[derive(Clone, Debug, Default)]
pub struct SceneBvh {
    /// The words, as bound.
    pub words: Vec<f32>,
}

/// What [`SceneBvh::build`] packs for one object: its block (the material and bounding
/// sphere as the renderer draws it), its mesh with its packed BVH, transfer and bounce.
pub struct SceneObject<'a> {
    /// Its mesh (None: the sphere of its block).
    pub mesh: Option<&'a Mesh>,
    /// Its block.
    pub block: &'a ObjectU,
    /// Its mesh's packed BVH (meshes).
    pub bvh: Option<&'a [f32]>,
    /// Its PRT transfer, where on.
    pub transfer: Option<&'a [f32]>,
    /// Its coloured bounce, where on.
    pub bounce: Option<&'a [f32]>,
    /// Its vertices' glTF materials, for a textured glTF material.
    pub vertex_materials: Option<&'a [f32]>,
}

/// The bounds of `o`: its mesh's, or its block's sphere's.
fn bounds(o: &SceneObject<'_>) -> Aabb {
    match o.mesh {
        Some(mesh) => Aabb::of_points(mesh.positions.iter().map(|p| glam::Vec3A::from(*p))),
        None => {
            let s = o.block.sphere;
            let c = glam::Vec3A::new(s[0], s[1], s[2]);
            let r = glam::Vec3A::splat(s[3]);
            Aabb {
                min: c - r,
                max: c + r,
            }
        }
    }
}

impl SceneBvh {
    /// Packs `objects` (deterministic: the same objects give the same words).
    pub fn build(objects: &[SceneObject<'_>]) -> SceneBvh {
        let boxes: Vec<Aabb> = objects.iter().map(bounds).collect();
        let tree = BinaryTree::build(&boxes, &TOP_PARAMS);
        let nodes = pack_nodes(&tree);
        let bits = |x: u32| f32::from_bits(x);
        let node_start = SCENE_HEADER_WORDS;
        let order_start = node_start + NODE_WORDS * nodes.len();
        let record_start = order_start + tree.order.len();
        let mut words = vec![0.0f32; record_start + RECORD_WORDS * objects.len()];
        words[0] = bits(objects.len() as u32);
        words[1] = bits(node_start as u32);
        words[2] = bits(order_start as u32);
        words[3] = bits(record_start as u32);
        for (k, nd) in nodes.iter().enumerate() {
            let at = node_start + NODE_WORDS * k;
            let (lo, hi) = (nd.bounds.min, nd.bounds.max);
            words[at..at + 8].copy_from_slice(&[
                lo.x,
                lo.y,
                lo.z,
                bits(nd.a),
                hi.x,
                hi.y,
                hi.z,
                bits(nd.count),
            ]);
        }
        for (k, &i) in tree.order.iter().enumerate() {
            words[order_start + k] = bits(i);
        }
        for (i, o) in objects.iter().enumerate() {
            let mut append = |part: Option<&[f32]>| match part {
                Some(p) if !p.is_empty() => {
                    let at = words.len() as u32;
                    words.extend_from_slice(p);
                    at
                }
                _ => 0,
            };
            let blas = append(o.bvh);
            let transfer = append(o.transfer);
            let bounce = append(o.bounce);
            let vertex_material = append(o.vertex_materials);
            let b = o.block;
            let rec = [
                bits(b.shape),
                bits(b.material),
                bits(b.model),
                bits(blas),
                b.sphere[0],
                b.sphere[1],
                b.sphere[2],
                b.sphere[3],
                b.kd[0],
                b.kd[1],
                b.kd[2],
                b.ks,
                b.f0[0],
                b.f0[1],
                b.f0[2],
                b.m,
                b.ior,
                b.layer_base,
                bits(transfer),
                bits(bounce),
                bits(vertex_material),
            ];
            let at = record_start + RECORD_WORDS * i;
            words[at..at + rec.len()].copy_from_slice(&rec);
        }
        SceneBvh { words }
    }

    fn u(&self, i: usize) -> u32 {
        self.words[i].to_bits()
    }

    fn v3(&self, i: usize) -> Vec3 {
        Vec3::new(self.words[i], self.words[i + 1], self.words[i + 2])
    }

    /// Objects in the scene.
    pub fn object_count(&self) -> u32 {
        if self.words.is_empty() {
            0
        } else {
            self.u(0)
        }
    }

    /// The record of object `i`.
    pub fn record(&self, i: u32) -> Record {
        let at = self.u(3) as usize + RECORD_WORDS * i as usize;
        let f = |k: usize| self.words[at + k];
        let u = |k: usize| self.u(at + k);
        Record {
            shape: u(0),
            material: u(1),
            model: u(2),
            blas: u(3),
            sphere: [f(4), f(5), f(6), f(7)],
            kd: self.v3(at + 8),
            ks: f(11),
            f0: self.v3(at + 12),
            m: f(15),
            ior: f(16),
            layer_base: f(17),
            transfer: u(18),
            bounce: u(19),
            vertex_material: u(20),
        }
    }

    /// The three vertex indices of triangle `k` (BVH order) of the mesh whose block
    /// starts at `base`.
    pub fn triangle(&self, base: u32, k: u32) -> [u32; 3] {
        let b = base as usize;
        let t = b + self.u(b + 1) as usize + 3 * k as usize;
        [self.u(t), self.u(t + 1), self.u(t + 2)]
    }

    /// Position and normal of vertex `i` of the mesh whose block starts at `base`.
    pub fn vertex(&self, base: u32, i: u32) -> (Vec3, Vec3) {
        let b = base as usize;
        let at = b + self.u(b + 2) as usize + 6 * i as usize;
        (self.v3(at), self.v3(at + 3))
    }

    /// The nearest hit of o + t d, t > `t_min`, against the mesh whose block starts at
    /// `base`, nearer than `t_max` (render/scene_rays.wgsl's `trace_blas`).
    fn trace_blas(
        &self,
        base: u32,
        o: Vec3,
        d: Vec3,
        t_min: f32,
        t_max: f32,
    ) -> Option<(f32, f32, f32, u32)> {
        crate::mesh_bvh::trace_block(&self.words, base as usize, o, d, t_min, t_max)
    }

    /// render/scene_rays.wgsl's `trace_scene`: the nearest hit of o + t d, t > `t_min`,
    /// against every object but `skip`.
    pub fn trace(&self, o: Vec3, d: Vec3, t_min: f32, skip: u32) -> Option<SceneHit> {
        if self.object_count() == 0 {
            return None;
        }
        let inv = Vec3::new(safe_inv(d.x), safe_inv(d.y), safe_inv(d.z));
        let node_start = self.u(1) as usize;
        let order_start = self.u(2) as usize;
        let mut stack = [0u32; TOP_STACK_SIZE];
        let mut sp = 1usize;
        let mut best_t = f32::INFINITY;
        let mut best = None;
        while sp > 0 {
            sp -= 1;
            let k = node_start + NODE_WORDS * stack[sp] as usize;
            let t0 = (self.v3(k) - o) * inv;
            let t1 = (self.v3(k + 4) - o) * inv;
            let near = t0.min(t1).max_element().max(t_min);
            let far = t0.max(t1).min_element().min(best_t);
            if near > far {
                continue;
            }
            let a = self.u(k + 3);
            let count = self.u(k + 7);
            if count == 0 {
                stack[sp] = a + 1;
                stack[sp + 1] = a;
                sp += 2;
                continue;
            }
            for j in a..a + count {
                let object = self.u(order_start + j as usize);
                if object == skip {
                    continue;
                }
                let r = self.record(object);
                if r.shape == SHAPE_SPHERE {
                    let c = Vec3::new(r.sphere[0], r.sphere[1], r.sphere[2]);
                    let t = hit_sphere(o, d, c, r.sphere[3]);
                    if t > t_min && t < best_t {
                        best_t = t;
                        best = Some(SceneHit {
                            t,
                            object,
                            tri: 0,
                            b1: 0.0,
                            b2: 0.0,
                        });
                    }
                } else if let Some((t, b1, b2, tri)) = self.trace_blas(r.blas, o, d, t_min, best_t)
                {
                    best_t = t;
                    best = Some(SceneHit {
                        t,
                        object,
                        tri,
                        b1,
                        b2,
                    });
                }
            }
        }
        best
    }
}

/// render/scene_rays.wgsl's `scene_hit_sphere`: the nearest t > 0 of o + t d (d unit) on the
/// sphere of centre c and radius r, or −1.
pub fn hit_sphere(o: Vec3, d: Vec3, c: Vec3, r: f32) -> f32 {
    let oc = o - c;
    let b = oc.dot(d);
    let cc = oc.dot(oc) - r * r;
    let disc = b * b - cc;
    if disc < 0.0 {
        return -1.0;
    }
    let s = disc.sqrt();
    let t0 = -b - s;
    if t0 > 0.0 {
        return t0;
    }
    let t1 = -b + s;
    if t1 > 0.0 {
        return t1;
    }
    -1.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_bvh::Bvh;
    use crate::uniforms::{ObjectU, SHAPE_MESH};
    use bytemuck::Zeroable;

    /// Two spheres and a closed box mesh: the structure's nearest hit (skipping one
    /// object) is brute force's over every object, for random rays.
    #[test]
    fn nearest_hit_matches_brute_force() {
        let corners: Vec<[f32; 3]> = (0..8)
            .map(|i| {
                let b = |k: u32| if i & (1 << k) != 0 { 0.5 } else { -0.5 };
                [b(0) + 1.5, b(1), b(2) - 0.5]
            })
            .collect();
        let faces = [
            [0u32, 1, 3, 2],
            [4, 6, 7, 5],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 5, 7, 3],
        ];
        let indices: Vec<[u32; 3]> = faces
            .iter()
            .flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]])
            .collect();
        let mesh = Mesh {
            normals: corners
                .iter()
                .map(|p| glam::Vec3::from(*p).normalize().to_array())
                .collect(),
            positions: corners,
            indices,
            ..Default::default()
        };
        let bvh = Bvh::build(&mesh);
        let sphere_block = |c: [f32; 3], r: f32| {
            let mut b = ObjectU::zeroed();
            b.shape = SHAPE_SPHERE;
            b.sphere = [c[0], c[1], c[2], r];
            b
        };
        let mut mesh_block = ObjectU::zeroed();
        mesh_block.shape = SHAPE_MESH;
        let blocks = [
            sphere_block([-1.0, 0.0, 0.0], 0.6),
            sphere_block([0.2, 0.9, 0.4], 0.3),
            mesh_block,
        ];
        let objects: Vec<SceneObject<'_>> = blocks
            .iter()
            .enumerate()
            .map(|(i, b)| SceneObject {
                mesh: (i == 2).then_some(&mesh),
                block: b,
                bvh: (i == 2).then_some(&bvh.words[..]),
                transfer: None,
                bounce: None,
                vertex_materials: None,
            })
            .collect();
        let scene = SceneBvh::build(&objects);
        assert_eq!(
            scene.words,
            SceneBvh::build(&objects).words,
            "deterministic"
        );
        assert_eq!(scene.object_count(), 3);
        let mut state = 777u32;
        let mut rnd = || {
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            (state >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        };
        let mut hits = [0usize; 3];
        for k in 0..3000 {
            let o = Vec3::new(rnd(), rnd(), rnd()) * 3.0;
            let d = Vec3::new(rnd(), rnd(), rnd()).normalize();
            let skip = (k % 4) as u32; // 3: skips none
            let mut want: Option<(f32, u32)> = None;
            for (i, b) in blocks.iter().enumerate() {
                if i as u32 == skip {
                    continue;
                }
                let t = if i == 2 {
                    bvh.trace(o, d, 0.0).map_or(-1.0, |h| h.0)
                } else {
                    hit_sphere(
                        o,
                        d,
                        Vec3::new(b.sphere[0], b.sphere[1], b.sphere[2]),
                        b.sphere[3],
                    )
                };
                if t > 0.0 && want.is_none_or(|(w, _)| t < w) {
                    want = Some((t, i as u32));
                }
            }
            let got = scene.trace(o, d, 0.0, skip).map(|h| (h.t, h.object));
            match (got, want) {
                (Some(g), Some(w)) => {
                    assert_eq!(g.1, w.1, "ray {k}: object");
                    assert!(
                        (g.0 - w.0).abs() <= 1e-5 * w.0.max(1.0),
                        "ray {k}: {g:?} against {w:?}"
                    );
                    hits[w.1 as usize] += 1;
                }
                (None, None) => {}
                _ => panic!("ray {k}: {got:?} against {want:?}"),
            }
        }
        assert!(hits.iter().all(|&h| h > 10), "{hits:?}");
    }
}
