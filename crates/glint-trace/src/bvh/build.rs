//! The binary tree the 8-wide BVH is collapsed from: binned SAH over triangle centroids
//! (16 bins per axis), at most [`MAX_LEAF`] triangles per leaf where SAH allows, median
//! splits below depth [`SAH_DEPTH`] so the tree (and every traversal stack) stays
//! shallow on any input.

use glam::Vec3A;
use glint_scene::mesh::Mesh;
use rayon::prelude::*;

const BINS: usize = 16;
/// The binary tree splits down to single triangles; the collapse forms the leaves.
pub(super) const MAX_LEAF: usize = 1;
/// Largest leaf: SAH may keep up to this many triangles together.
pub(super) const MAX_LEAF_SAH: usize = 16;
/// Below this depth every split is a median split: depth ≤ SAH_DEPTH + log₂(n).
const SAH_DEPTH: usize = 40;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug)]
pub(super) struct Aabb {
    pub min: Vec3A,
    pub max: Vec3A,
}

impl Aabb {
    pub fn empty() -> Self {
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
    /// Surface area (0 for an empty box).
    pub fn area(&self) -> f32 {
        let d = (self.max - self.min).max(Vec3A::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }
}

/// A node of the binary tree: a leaf holds `count > 0` triangles from `offset` in
/// [`BinaryTree::order`]; an interior node (`count == 0`) has its left child right
/// after it and its right child at `offset`.
#[derive(Clone, Copy, Debug)]
pub(super) struct BinNode {
    pub bounds: Aabb,
    pub offset: u32,
    pub count: u32,
}

/// The binary SAH tree, flattened depth first.
pub(super) struct BinaryTree {
    pub nodes: Vec<BinNode>,
    /// Original triangle index of each leaf entry.
    pub order: Vec<u32>,
}

struct BuildTri {
    bounds: Aabb,
    centroid: Vec3A,
    id: u32,
}

impl BinaryTree {
    pub fn build(mesh: &Mesh) -> BinaryTree {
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
        build_rec(&mut items, 0, n, 0, &mut nodes);
        BinaryTree {
            nodes,
            order: items.iter().map(|i| i.id).collect(),
        }
    }
}

fn build_rec(
    items: &mut [BuildTri],
    start: usize,
    end: usize,
    depth: usize,
    nodes: &mut Vec<BinNode>,
) -> usize {
    let mut bounds = Aabb::empty();
    let mut cb = Aabb::empty();
    for it in &items[start..end] {
        bounds.merge(&it.bounds);
        cb.grow(it.centroid);
    }
    let me = nodes.len();
    nodes.push(BinNode {
        bounds,
        offset: start as u32,
        count: (end - start) as u32,
    });
    let n = end - start;
    if n <= MAX_LEAF {
        return me;
    }
    let extent = cb.max - cb.min;
    let longest = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let median = |items: &mut [BuildTri]| {
        items[start..end].sort_by(|a, b| {
            a.centroid[longest]
                .total_cmp(&b.centroid[longest])
                .then(a.id.cmp(&b.id))
        });
        start + n / 2
    };
    if depth >= SAH_DEPTH {
        let mid = median(items);
        build_children(items, start, mid, end, depth, me, nodes);
        return me;
    }
    // Binned SAH over the centroid bounds.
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
    let mid = if best.0.is_finite() && best.0 < leaf_cost {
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
        i
    } else if n > MAX_LEAF_SAH || !best.0.is_finite() {
        // Degenerate centroids (all equal) or SAH prefers a leaf that is too big.
        median(items)
    } else {
        return me;
    };
    let mid = if mid == start || mid == end {
        start + n / 2
    } else {
        mid
    };
    build_children(items, start, mid, end, depth, me, nodes);
    me
}

fn build_children(
    items: &mut [BuildTri],
    start: usize,
    mid: usize,
    end: usize,
    depth: usize,
    me: usize,
    nodes: &mut Vec<BinNode>,
) {
    build_rec(items, start, mid, depth + 1, nodes);
    let right = build_rec(items, mid, end, depth + 1, nodes);
    nodes[me].count = 0;
    nodes[me].offset = right as u32;
}
