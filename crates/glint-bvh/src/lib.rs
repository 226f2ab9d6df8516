//! glint's bounding-volume hierarchy builder: a binary tree over primitive boxes (binned
//! SAH on the boxes' centres), flattened depth first. It knows nothing of what the
//! primitives are: glint-trace collapses the tree of a mesh's triangles into its 8-wide
//! CPU layout, glint-gpu packs the same kind of tree into the f32 words the shaders
//! traverse, and a top level over objects builds from the objects' boxes alike.
//!
//! The build is deterministic (the same boxes and [`BuildParams`] give the same tree) and
//! single-threaded; callers compute the boxes in parallel where that pays.

#![warn(missing_docs)]

use glam::Vec3A;

/// An axis-aligned box (world units; empty when `min > max` on an axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Vec3A,
    /// Upper corner.
    pub max: Vec3A,
}

impl Aabb {
    /// The empty box (merging it changes nothing).
    pub fn empty() -> Self {
        Aabb {
            min: Vec3A::splat(f32::INFINITY),
            max: Vec3A::splat(f32::NEG_INFINITY),
        }
    }
    /// The box of `points`.
    pub fn of_points(points: impl IntoIterator<Item = Vec3A>) -> Self {
        let mut b = Aabb::empty();
        for p in points {
            b.grow(p);
        }
        b
    }
    /// Grows the box to hold `p`.
    pub fn grow(&mut self, p: Vec3A) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    /// Grows the box to hold `o`.
    pub fn merge(&mut self, o: &Aabb) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
    }
    /// The box's centre.
    pub fn centre(&self) -> Vec3A {
        (self.min + self.max) * 0.5
    }
    /// Surface area (0 for an empty box).
    pub fn area(&self) -> f32 {
        let d = (self.max - self.min).max(Vec3A::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }
}

/// How a tree is built. A node of `n` primitives at depth `d` (the root is at 0):
/// - is a leaf when `n ≤ leaf_size` or `d ≥ max_depth`;
/// - is split at the median of its centres on the longest axis of their box when
///   `d ≥ median_depth`;
/// - otherwise is split where the binned SAH (`bins` bins per axis over the centres' box;
///   the cost of a split is Σ area_side × n_side) is cheapest, unless a leaf costs less
///   (area × n) and `n ≤ sah_leaf_size`; a node whose centres all fall in one bin, or
///   whose SAH split leaves a side empty, is split at the median.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuildParams {
    /// SAH bins per axis.
    pub bins: usize,
    /// Nodes of at most this many primitives are leaves.
    pub leaf_size: usize,
    /// The SAH may keep up to this many primitives in a leaf.
    pub sah_leaf_size: usize,
    /// From this depth on every split is a median split, so the depth stays within
    /// `median_depth + ⌈log₂ n⌉`.
    pub median_depth: usize,
    /// Nodes at this depth are leaves, whatever their size (a bound for fixed traversal
    /// stacks); `usize::MAX` for none.
    pub max_depth: usize,
}

/// The most SAH bins per axis.
pub const MAX_BINS: usize = 32;

/// A node: a leaf holds `count > 0` primitives from `offset` in [`BinaryTree::order`]; an
/// interior node (`count == 0`) has its left child right after it and its right child at
/// `offset`.
#[derive(Clone, Copy, Debug)]
pub struct BinNode {
    /// The box of every primitive below the node.
    pub bounds: Aabb,
    /// First entry in `order` (leaf) or the right child's index (interior node).
    pub offset: u32,
    /// Primitives in the leaf; 0 for an interior node.
    pub count: u32,
}

/// The binary tree, flattened depth first (the root is node 0).
#[derive(Clone, Debug)]
pub struct BinaryTree {
    /// The nodes.
    pub nodes: Vec<BinNode>,
    /// Primitive index of each leaf entry.
    pub order: Vec<u32>,
}

struct Item {
    bounds: Aabb,
    centroid: Vec3A,
    id: u32,
}

impl BinaryTree {
    /// Builds the tree of the primitives with boxes `boxes` (primitive i has box i).
    /// No primitives give one node with `count` 0 and an empty `order` (callers check
    /// `order.is_empty()`).
    pub fn build(boxes: &[Aabb], params: &BuildParams) -> BinaryTree {
        assert!(
            (2..=MAX_BINS).contains(&params.bins) && params.leaf_size >= 1,
            "BuildParams out of range: {params:?}"
        );
        let mut items: Vec<Item> = boxes
            .iter()
            .enumerate()
            .map(|(i, b)| Item {
                bounds: *b,
                centroid: b.centre(),
                id: i as u32,
            })
            .collect();
        let mut builder = Builder {
            params,
            nodes: Vec::with_capacity(2 * items.len().max(1)),
        };
        let n = items.len();
        builder.node(&mut items, 0, n, 0);
        BinaryTree {
            nodes: builder.nodes,
            order: items.iter().map(|i| i.id).collect(),
        }
    }

    /// The depth of the deepest node (0 for a single leaf).
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut todo = vec![(0usize, 0usize)];
        while let Some((k, d)) = todo.pop() {
            deepest = deepest.max(d);
            let node = &self.nodes[k];
            if node.count == 0 && !self.order.is_empty() {
                todo.push((k + 1, d + 1));
                todo.push((node.offset as usize, d + 1));
            }
        }
        deepest
    }
}

struct Builder<'a> {
    params: &'a BuildParams,
    nodes: Vec<BinNode>,
}

impl Builder<'_> {
    /// Builds the subtree of `items[start..end]`; returns its node's index.
    fn node(&mut self, items: &mut [Item], start: usize, end: usize, depth: usize) -> usize {
        let mut bounds = Aabb::empty();
        let mut cb = Aabb::empty();
        for it in &items[start..end] {
            bounds.merge(&it.bounds);
            cb.grow(it.centroid);
        }
        let me = self.nodes.len();
        self.nodes.push(BinNode {
            bounds,
            offset: start as u32,
            count: (end - start) as u32,
        });
        let n = end - start;
        if n <= self.params.leaf_size || depth >= self.params.max_depth {
            return me;
        }
        let mid = if depth >= self.params.median_depth {
            median(items, start, end, &cb)
        } else {
            match self.sah_split(items, start, end, &bounds, &cb) {
                Some(mid) => mid,
                None => return me,
            }
        };
        let mid = if mid == start || mid == end {
            start + n / 2
        } else {
            mid
        };
        self.node(items, start, mid, depth + 1);
        let right = self.node(items, mid, end, depth + 1);
        self.nodes[me].count = 0;
        self.nodes[me].offset = right as u32;
        me
    }

    /// The SAH's split of `items[start..end]` (partitioned in place; the index of the
    /// right side's first item), a median split where the SAH finds none or prefers a
    /// leaf too big, or None: a leaf.
    fn sah_split(
        &self,
        items: &mut [Item],
        start: usize,
        end: usize,
        bounds: &Aabb,
        cb: &Aabb,
    ) -> Option<usize> {
        let bins = self.params.bins;
        let n = end - start;
        let extent = cb.max - cb.min;
        let mut best = (f32::INFINITY, 0usize, 0usize); // (cost, axis, split bin)
        for axis in 0..3 {
            if extent[axis] <= 0.0 {
                continue;
            }
            let mut bin = [(Aabb::empty(), 0usize); MAX_BINS];
            let scale = bins as f32 / extent[axis];
            for it in &items[start..end] {
                let b = (((it.centroid[axis] - cb.min[axis]) * scale) as usize).min(bins - 1);
                bin[b].0.merge(&it.bounds);
                bin[b].1 += 1;
            }
            let mut right_area = [0f32; MAX_BINS];
            let mut right_count = [0usize; MAX_BINS];
            let mut acc = Aabb::empty();
            let mut cnt = 0;
            for b in (1..bins).rev() {
                acc.merge(&bin[b].0);
                cnt += bin[b].1;
                right_area[b] = acc.area();
                right_count[b] = cnt;
            }
            let mut left = Aabb::empty();
            let mut lc = 0;
            for b in 1..bins {
                left.merge(&bin[b - 1].0);
                lc += bin[b - 1].1;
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
        if best.0.is_finite() && best.0 < leaf_cost {
            let (_, axis, split) = best;
            let scale = bins as f32 / extent[axis];
            let (mut i, mut j) = (start, end);
            while i < j {
                let b = (((items[i].centroid[axis] - cb.min[axis]) * scale) as usize).min(bins - 1);
                if b < split {
                    i += 1;
                } else {
                    j -= 1;
                    items.swap(i, j);
                }
            }
            Some(i)
        } else if n > self.params.sah_leaf_size || !best.0.is_finite() {
            // Degenerate centres (all equal) or SAH prefers a leaf that is too big.
            Some(median(items, start, end, cb))
        } else {
            None
        }
    }
}

/// Sorts `items[start..end]` by centre on the longest axis of the centres' box `cb`
/// (ties by primitive index); the index of the right half's first item.
fn median(items: &mut [Item], start: usize, end: usize, cb: &Aabb) -> usize {
    let extent = cb.max - cb.min;
    let longest = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    items[start..end].sort_by(|a, b| {
        a.centroid[longest]
            .total_cmp(&b.centroid[longest])
            .then(a.id.cmp(&b.id))
    });
    start + (end - start) / 2
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxes(n: usize, seed: u32) -> Vec<Aabb> {
        let mut s = seed;
        let mut r = || {
            s = s.wrapping_mul(1664525).wrapping_add(1013904223);
            (s >> 8) as f32 / (1u32 << 24) as f32
        };
        (0..n)
            .map(|_| {
                let c = Vec3A::new(r(), r(), r()) * 10.0;
                let h = Vec3A::new(r(), r(), r()) * 0.2;
                Aabb {
                    min: c - h,
                    max: c + h,
                }
            })
            .collect()
    }

    /// Every primitive sits in exactly one leaf, every node's box holds its children's
    /// (and its leaves' primitives'), and the leaf-size, depth and determinism rules hold.
    fn check(tree: &BinaryTree, b: &[Aabb], p: &BuildParams) {
        let mut seen = vec![0u32; b.len()];
        let inside = |outer: &Aabb, inner: &Aabb| {
            outer.min.cmple(inner.min).all() && outer.max.cmpge(inner.max).all()
        };
        let mut todo = vec![(0usize, 0usize)];
        while let Some((k, d)) = todo.pop() {
            let node = tree.nodes[k];
            assert!(d <= p.max_depth);
            if node.count > 0 {
                assert!(
                    node.count as usize <= p.sah_leaf_size.max(p.leaf_size) || d >= p.max_depth
                );
                for &i in &tree.order[node.offset as usize..(node.offset + node.count) as usize] {
                    seen[i as usize] += 1;
                    assert!(inside(&node.bounds, &b[i as usize]));
                }
            } else {
                for c in [k + 1, node.offset as usize] {
                    assert!(inside(&node.bounds, &tree.nodes[c].bounds));
                    todo.push((c, d + 1));
                }
            }
        }
        assert!(seen.iter().all(|&s| s == 1), "every primitive in one leaf");
    }

    #[test]
    fn trees_hold_every_primitive_once_within_their_bounds() {
        let b = boxes(3000, 7);
        for p in [
            CPU,
            BuildParams {
                bins: 12,
                leaf_size: 4,
                sah_leaf_size: 4,
                median_depth: 30,
                max_depth: 30,
            },
            BuildParams {
                bins: 8,
                leaf_size: 2,
                sah_leaf_size: 2,
                median_depth: 3,
                max_depth: 6,
            },
        ] {
            let t = BinaryTree::build(&b, &p);
            check(&t, &b, &p);
            let again = BinaryTree::build(&b, &p);
            assert_eq!(t.order, again.order, "deterministic");
            assert!(t.depth() <= p.max_depth);
        }
    }

    /// glint-trace's parameters (split to single primitives, SAH leaves up to 16).
    const CPU: BuildParams = BuildParams {
        bins: 16,
        leaf_size: 1,
        sah_leaf_size: 16,
        median_depth: 40,
        max_depth: usize::MAX,
    };

    /// Identical boxes (no SAH split exists) still split down to the leaf size by medians.
    #[test]
    fn degenerate_centres_split_by_median() {
        let b = vec![
            Aabb {
                min: Vec3A::ZERO,
                max: Vec3A::ONE
            };
            100
        ];
        let p = CPU;
        let t = BinaryTree::build(&b, &p);
        check(&t, &b, &p);
        assert_eq!(t.nodes.len(), 199, "a full binary tree of single leaves");
        let empty = BinaryTree::build(&[], &p);
        assert_eq!(
            (empty.nodes.len(), empty.order.len(), empty.nodes[0].count),
            (1, 0, 0)
        );
    }

    /// Two well separated clusters: the SAH's first split separates them.
    #[test]
    fn the_sah_separates_clusters() {
        let mut b = boxes(50, 1);
        let far: Vec<Aabb> = boxes(50, 2)
            .into_iter()
            .map(|x| Aabb {
                min: x.min + 100.0,
                max: x.max + 100.0,
            })
            .collect();
        b.extend(far);
        let p = CPU;
        let t = BinaryTree::build(&b, &p);
        let left = &t.nodes[1];
        let right = &t.nodes[t.nodes[0].offset as usize];
        assert!(left.bounds.max.x < 50.0 && right.bounds.min.x > 50.0);
    }
}
