//! A mesh's bounding-volume hierarchy packed for render/self_rays.wgsl's reflection rays against the
//! mesh itself (docs/realtime.md, "Ray-traced self reflections"): the binary tree of
//! glint-bvh (the builder the path tracer's BVH uses; [`PARAMS`]: at most [`LEAF_MAX`]
//! triangles per leaf, at most [`MAX_DEPTH`] levels so that the shader's traversal stack
//! of [`STACK_SIZE`] entries cannot overflow), with the triangles' vertex indices and the
//! vertices' positions and normals, all as f32 words (u32 fields bit-cast) appended to the
//! object's transfer buffer at `ObjectU::rays_offset`.
//!
//! Layout, word offsets from the block's start:
//! - `[0]` node count, `[1]` where the triangle list starts, `[2]` where the vertices
//!   start, `[3]` triangle count (u32);
//! - nodes from word 4, [`NODE_WORDS`] each: min x y z, `a`, max x y z, `count` — `count`
//!   0: an inner node whose children are nodes `a` and `a + 1`; otherwise a leaf holding
//!   triangles `a .. a + count` of the list;
//! - the triangle list: three vertex indices (u32) per triangle, in BVH order;
//! - the vertices: position x y z, normal x y z, in the mesh's object frame (= world).
//!
//! [`Bvh::trace`] is the traversal of render/self_rays.wgsl's `trace_mesh`, operation for operation
//! (the port in `shade.rs` calls it).

use glam::Vec3;
use glint_bvh::{Aabb, BinaryTree, BuildParams};
use glint_scene::mesh::Mesh;

/// The build (glint-bvh's binned SAH over the triangles' boxes): 12 bins per axis, at most
/// [`LEAF_MAX`] triangles per leaf, leaves at level [`MAX_DEPTH`] whatever their size.
pub const PARAMS: BuildParams = BuildParams {
    bins: 12,
    leaf_size: LEAF_MAX,
    sah_leaf_size: LEAF_MAX,
    median_depth: MAX_DEPTH,
    max_depth: MAX_DEPTH,
};
/// Most triangles in a leaf (but at level [`MAX_DEPTH`]).
pub const LEAF_MAX: usize = 4;
/// Deepest level of a node (the root is level 0): a node at this level is a leaf.
pub const MAX_DEPTH: usize = 30;
/// Entries of the shader's traversal stack (≥ MAX_DEPTH + 1: each level pushes one
/// sibling).
pub const STACK_SIZE: usize = 32;
/// Words per node.
pub const NODE_WORDS: usize = 8;
/// Words of the block's header.
pub const HEADER_WORDS: usize = 4;

/// A packed BVH (module docs).
#[derive(Clone, Debug)]
pub struct Bvh {
    /// The words, as appended to the transfer buffer.
    pub words: Vec<f32>,
}

/// A packed node: `count` 0 is an inner node with children `a` and `a + 1`, otherwise a
/// leaf of triangles `a .. a + count` of the list.
#[derive(Clone, Copy)]
pub(crate) struct Node {
    pub(crate) bounds: Aabb,
    pub(crate) a: u32,
    pub(crate) count: u32,
}

/// The nodes of `tree` with every inner node's children side by side, each pair placed
/// when its parent is (children after their parents, left before right).
pub(crate) fn pack_nodes(tree: &BinaryTree) -> Vec<Node> {
    let empty = Node {
        bounds: Aabb::empty(),
        a: 0,
        count: 0,
    };
    let mut nodes = vec![empty];
    // (node of the tree, its packed slot)
    let mut todo = vec![(0usize, 0usize)];
    while let Some((t, k)) = todo.pop() {
        let node = tree.nodes[t];
        nodes[k].bounds = node.bounds;
        if node.count > 0 || tree.order.is_empty() {
            nodes[k].a = node.offset;
            nodes[k].count = node.count;
            continue;
        }
        let left = nodes.len();
        nodes.extend([empty, empty]);
        nodes[k].a = left as u32;
        todo.push((node.offset as usize, left + 1));
        todo.push((t + 1, left));
    }
    nodes
}

impl Bvh {
    /// Builds the packed BVH of `mesh` (deterministic: the same mesh gives the same
    /// words). Degenerate triangles stay in the list (they are never hit).
    pub fn build(mesh: &Mesh) -> Bvh {
        let boxes: Vec<Aabb> = (0..mesh.triangle_count())
            .map(|t| Aabb::of_points(mesh.triangle(t)))
            .collect();
        let tree = BinaryTree::build(&boxes, &PARAMS);
        let nodes = pack_nodes(&tree);
        let ids = &tree.order;
        let bits = |x: u32| f32::from_bits(x);
        let tri_start = HEADER_WORDS + NODE_WORDS * nodes.len();
        let vert_start = tri_start + 3 * ids.len();
        let mut words = Vec::with_capacity(vert_start + 6 * mesh.positions.len());
        words.extend([
            bits(nodes.len() as u32),
            bits(tri_start as u32),
            bits(vert_start as u32),
            bits(ids.len() as u32),
        ]);
        for nd in &nodes {
            let (lo, hi) = (nd.bounds.min, nd.bounds.max);
            words.extend([lo.x, lo.y, lo.z, bits(nd.a)]);
            words.extend([hi.x, hi.y, hi.z, bits(nd.count)]);
        }
        for &t in ids {
            words.extend(mesh.indices[t as usize].map(bits));
        }
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            words.extend(p.iter().chain(n.iter()).copied());
        }
        Bvh { words }
    }

    fn u(&self, i: usize) -> u32 {
        self.words[i].to_bits()
    }

    fn v3(&self, i: usize) -> Vec3 {
        Vec3::new(self.words[i], self.words[i + 1], self.words[i + 2])
    }

    /// The three vertex indices of triangle `k` (BVH order).
    pub fn triangle(&self, k: u32) -> [u32; 3] {
        let t = self.u(1) as usize + 3 * k as usize;
        [self.u(t), self.u(t + 1), self.u(t + 2)]
    }

    /// Position and normal of vertex `i`.
    pub fn vertex(&self, i: u32) -> (Vec3, Vec3) {
        let at = self.u(2) as usize + 6 * i as usize;
        (self.v3(at), self.v3(at + 3))
    }

    /// render/self_rays.wgsl's `trace_mesh`: the nearest hit of o + t d, t > `t_min`: (t, b1, b2,
    /// triangle) with barycentrics b1, b2 of vertices 1 and 2, or None.
    pub fn trace(&self, o: Vec3, d: Vec3, t_min: f32) -> Option<(f32, f32, f32, u32)> {
        trace_block(&self.words, 0, o, d, t_min, f32::INFINITY)
    }
}

/// The traversal of a packed BVH block starting at word `base` of `words` (a [`Bvh`]'s
/// words, or a mesh's block inside the scene's structure, crate::scene_bvh): the nearest
/// hit of o + t d with `t_min` < t < `t_max`, as (t, b1, b2, triangle). Render/self_rays.wgsl's
/// `trace_mesh` and render/scene_rays.wgsl's `trace_blas`, operation for operation.
pub(crate) fn trace_block(
    words: &[f32],
    base: usize,
    o: Vec3,
    d: Vec3,
    t_min: f32,
    t_max: f32,
) -> Option<(f32, f32, f32, u32)> {
    let u = |i: usize| words[base + i].to_bits();
    let v3 = |i: usize| Vec3::new(words[base + i], words[base + i + 1], words[base + i + 2]);
    let (tri_start, vert_start) = (u(1) as usize, u(2) as usize);
    let position = |i: u32| v3(vert_start + 6 * i as usize);
    let inv = Vec3::new(safe_inv(d.x), safe_inv(d.y), safe_inv(d.z));
    let mut stack = [0u32; STACK_SIZE];
    let mut sp = 1usize;
    let mut best_t = t_max;
    let mut best: Option<(f32, f32, f32, u32)> = None;
    while sp > 0 {
        sp -= 1;
        let k = HEADER_WORDS + NODE_WORDS * stack[sp] as usize;
        let t0 = (v3(k) - o) * inv;
        let t1 = (v3(k + 4) - o) * inv;
        let near = t0.min(t1).max_element().max(t_min);
        let far = t0.max(t1).min_element().min(best_t);
        if near > far {
            continue;
        }
        let a = u(k + 3);
        let count = u(k + 7);
        if count == 0 {
            stack[sp] = a + 1;
            stack[sp + 1] = a;
            sp += 2;
            continue;
        }
        for tri in a..a + count {
            let t = tri_start + 3 * tri as usize;
            let (p0, p1, p2) = (position(u(t)), position(u(t + 1)), position(u(t + 2)));
            if let Some((t, b1, b2)) = hit_triangle(o, d, p0, p1, p2) {
                if t > t_min && t < best_t {
                    best_t = t;
                    best = Some((t, b1, b2, tri));
                }
            }
        }
    }
    best
}

/// 1/x, with ±0 taken as a tiny number of the same sign (the slab test's infinities).
pub fn safe_inv(x: f32) -> f32 {
    if x.abs() < 1e-20 {
        if x < 0.0 {
            -1e20
        } else {
            1e20
        }
    } else {
        1.0 / x
    }
}

/// Möller–Trumbore: (t, b1, b2) of the ray o + t d against triangle p0 p1 p2 (either
/// side), None when it misses or is parallel.
pub fn hit_triangle(o: Vec3, d: Vec3, p0: Vec3, p1: Vec3, p2: Vec3) -> Option<(f32, f32, f32)> {
    let e1 = p1 - p0;
    let e2 = p2 - p0;
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv_det = 1.0 / det;
    let tv = o - p0;
    let b1 = tv.dot(pv) * inv_det;
    if !(0.0..=1.0).contains(&b1) {
        return None;
    }
    let qv = tv.cross(e1);
    let b2 = d.dot(qv) * inv_det;
    if b2 < 0.0 || b1 + b2 > 1.0 {
        return None;
    }
    Some((e2.dot(qv) * inv_det, b1, b2))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(mesh: &Mesh, o: Vec3, d: Vec3, t_min: f32) -> Option<f32> {
        let v = |i: u32| Vec3::from(mesh.positions[i as usize]);
        mesh.indices
            .iter()
            .filter_map(|t| hit_triangle(o, d, v(t[0]), v(t[1]), v(t[2])))
            .map(|h| h.0)
            .filter(|&t| t > t_min)
            .min_by(f32::total_cmp)
    }

    /// A closed grid sphere: the BVH's nearest hit is brute force's for random rays from
    /// inside and outside, and the structure respects its bounds.
    #[test]
    fn nearest_hit_matches_brute_force() {
        let (nu, nv) = (24usize, 12usize);
        let mut positions = Vec::new();
        for j in 0..=nv {
            for i in 0..nu {
                let th = std::f32::consts::PI * j as f32 / nv as f32;
                let ph = 2.0 * std::f32::consts::PI * i as f32 / nu as f32;
                positions.push([th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()]);
            }
        }
        let mut indices = Vec::new();
        for j in 0..nv {
            for i in 0..nu {
                let a = (j * nu + i) as u32;
                let b = (j * nu + (i + 1) % nu) as u32;
                indices.push([a, a + nu as u32, b]);
                indices.push([b, a + nu as u32, b + nu as u32]);
            }
        }
        let mesh = Mesh {
            normals: positions.clone(),
            positions,
            indices,
            ..Default::default()
        };
        let bvh = Bvh::build(&mesh);
        assert_eq!(bvh.words, Bvh::build(&mesh).words, "deterministic");
        let nodes = bvh.u(0) as usize;
        assert!(nodes > 1 && nodes < 2 * mesh.indices.len());
        let mut state = 12345u32;
        let mut rnd = || {
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            (state >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        };
        let mut hits = 0;
        for k in 0..2000 {
            let scale = if k % 2 == 0 { 0.5 } else { 2.5 };
            let o = Vec3::new(rnd(), rnd(), rnd()) * scale;
            let d = Vec3::new(rnd(), rnd(), rnd()).normalize();
            let got = bvh.trace(o, d, 1e-4).map(|h| h.0);
            let want = brute(&mesh, o, d, 1e-4);
            match (got, want) {
                (Some(g), Some(w)) => {
                    assert!(
                        (g - w).abs() <= 1e-5 * w.max(1.0),
                        "ray {k}: {g} against {w}"
                    );
                    hits += 1;
                }
                (None, None) => {}
                _ => panic!("ray {k}: {got:?} against {want:?}"),
            }
        }
        assert!(hits > 1000, "{hits} hits");
    }
}
