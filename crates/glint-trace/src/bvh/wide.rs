//! The 8-wide layout and the collapse of the binary SAH tree into it.
//!
//! A node is 224 bytes: six rows of 8 floats (min x, y, z, max x, y, z of its children's
//! boxes, one lane per child) and 8 child references. Unused lanes hold the empty box
//! (min +∞, max −∞), which no slab test hits. Nodes are stored depth first, the root at 0.
//! A triangle block holds 4 triangles as [corner][axis][lane]; a leaf with fewer than 4
//! repeats its last triangle, which cannot change any result.

use super::build::{Aabb, BinaryTree};
use glam::Vec3A;
use glint_scene::mesh::Mesh;

/// Set on a child reference that names a leaf.
pub(super) const LEAF: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 28;
const INDEX_MASK: u32 = (1 << COUNT_SHIFT) - 1;

/// Leaf reference: `count` (1..=7) blocks from block `first`.
fn leaf_ref(first: usize, count: usize) -> u32 {
    assert!(
        first <= INDEX_MASK as usize && (1..8).contains(&count),
        "BVH leaf out of range"
    );
    LEAF | ((count as u32) << COUNT_SHIFT) | first as u32
}

/// (first block, block count) of a leaf reference.
#[inline(always)]
pub(super) fn leaf_blocks(r: u32) -> (usize, usize) {
    ((r & INDEX_MASK) as usize, ((r >> COUNT_SHIFT) & 7) as usize)
}

/// One 8-wide node. Rows 0–2: the children's box minima in x, y, z; rows 3–5: maxima.
#[repr(C, align(32))]
#[derive(Clone, Copy, Debug)]
pub(super) struct Node8 {
    pub bounds: [[f32; 8]; 6],
    pub child: [u32; 8],
}

impl Node8 {
    pub(super) fn empty() -> Node8 {
        let mut bounds = [[f32::INFINITY; 8]; 6];
        for row in &mut bounds[3..] {
            *row = [f32::NEG_INFINITY; 8];
        }
        Node8 {
            bounds,
            child: [0; 8],
        }
    }
    fn set(&mut self, lane: usize, b: &Aabb, child: u32) {
        for a in 0..3 {
            self.bounds[a][lane] = b.min[a];
            self.bounds[3 + a][lane] = b.max[a];
        }
        self.child[lane] = child;
    }
}

/// Four triangles: `v[corner][axis][lane]`.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug)]
pub(super) struct TriBlock {
    pub v: [[[f32; 4]; 3]; 3],
}

impl TriBlock {
    /// Corners of lane `l`.
    pub fn triangle(&self, l: usize) -> [Vec3A; 3] {
        std::array::from_fn(|c| Vec3A::new(self.v[c][0][l], self.v[c][1][l], self.v[c][2][l]))
    }
}

/// Relative cost of testing one ray against one 8-wide node, and against one block of 4
/// triangles (their instruction counts in the kernels are about 50 and 85).
const COST_NODE: f32 = 1.0;
const COST_BLOCK: f32 = 1.7;
/// Largest leaf the collapse forms out of a binary subtree (two blocks).
const MAX_LEAF_TRIS: u32 = 8;

/// How a binary node is best represented as one child of a wide node.
#[derive(Clone, Copy)]
enum As {
    Leaf,
    Node,
}

/// The SAH-optimal collapse (Ylitie, Karras & Laine 2017): for every binary node and
/// every slot count j ≤ 8, the least SAH cost of standing for its subtree with at most
/// j children of a wide node, each a leaf of ≤ 8 triangles or a wide node.
struct Plan {
    /// Cost and form as a single child.
    one: Vec<(f32, As)>,
    /// `dist[n][j - 1]`: least cost with at most j children, and the left subtree's
    /// share of them (0 when the node stands as one child itself).
    dist: Vec<[(f32, u8); 8]>,
    /// First entry in `BinaryTree::order` and triangle count of every subtree.
    range: Vec<(u32, u32)>,
}

impl Plan {
    fn new(bin: &BinaryTree) -> Plan {
        // An empty mesh has a root with no triangles and no children: nothing to plan.
        let n = if bin.order.is_empty() {
            0
        } else {
            bin.nodes.len()
        };
        let mut plan = Plan {
            one: vec![(0.0, As::Leaf); n],
            dist: vec![[(0.0, 0); 8]; n],
            range: vec![(0, 0); n],
        };
        // Children follow their parent in the flattened tree: bottom up is back to front.
        for i in (0..n).rev() {
            let node = &bin.nodes[i];
            let area = node.bounds.area();
            let leaf_cost = |count: u32| area * COST_BLOCK * count.div_ceil(4) as f32;
            if node.count > 0 {
                plan.range[i] = (node.offset, node.count);
                plan.one[i] = (leaf_cost(node.count), As::Leaf);
                plan.dist[i] = [(plan.one[i].0, 0); 8];
                continue;
            }
            let (l, r) = (i + 1, node.offset as usize);
            let count = plan.range[l].1 + plan.range[r].1;
            plan.range[i] = (plan.range[l].0, count);
            // Split the slots between the two subtrees.
            let mut split = [(f32::INFINITY, 0u8); 8];
            for (j, slot) in split.iter_mut().enumerate().skip(1) {
                for k in 1..=j {
                    let c = plan.dist[l][k - 1].0 + plan.dist[r][j - k].0;
                    if c < slot.0 {
                        *slot = (c, k as u8);
                    }
                }
            }
            let as_node = area * COST_NODE + split[7].0;
            plan.one[i] = if count <= MAX_LEAF_TRIS && leaf_cost(count) <= as_node {
                (leaf_cost(count), As::Leaf)
            } else {
                (as_node, As::Node)
            };
            for j in 0..8 {
                plan.dist[i][j] = if split[j].0 < plan.one[i].0 {
                    split[j]
                } else {
                    (plan.one[i].0, 0)
                };
            }
        }
        plan
    }

    /// The binary nodes standing for `n`'s subtree as at most `j` children.
    fn children(&self, bin: &BinaryTree, n: usize, j: usize, out: &mut Vec<usize>) {
        let k = self.dist[n][j - 1].1 as usize;
        if k == 0 {
            out.push(n);
        } else {
            self.children(bin, n + 1, k, out);
            self.children(bin, bin.nodes[n].offset as usize, j - k, out);
        }
    }
}

struct Collapse<'a> {
    bin: &'a BinaryTree,
    mesh: &'a Mesh,
    plan: Plan,
    nodes: Vec<Node8>,
    blocks: Vec<TriBlock>,
    ids: Vec<[u32; 4]>,
    depth: usize,
}

/// Collapses `bin` into 8-wide nodes by the SAH-optimal plan ([`Plan`]). Returns
/// (nodes, blocks, lane ids, depth).
pub(super) fn collapse(
    bin: &BinaryTree,
    mesh: &Mesh,
) -> (Vec<Node8>, Vec<TriBlock>, Vec<[u32; 4]>, usize) {
    let mut c = Collapse {
        bin,
        mesh,
        plan: Plan::new(bin),
        nodes: Vec::with_capacity(bin.nodes.len() / 8 + 1),
        blocks: Vec::with_capacity(bin.order.len() / 3 + 1),
        ids: Vec::with_capacity(bin.order.len() / 3 + 1),
        depth: 1,
    };
    c.nodes.push(Node8::empty());
    if !bin.order.is_empty() {
        if matches!(c.plan.one[0].1, As::Leaf) {
            // The whole mesh is one leaf: a root with a single child.
            let r = c.leaf(0);
            c.nodes[0].set(0, &bin.nodes[0].bounds, r);
        } else {
            c.interior(0, 0, 1);
        }
    }
    (c.nodes, c.blocks, c.ids, c.depth)
}

impl Collapse<'_> {
    /// Fills node `at` with the children the plan gives binary node `b`.
    fn interior(&mut self, at: usize, b: usize, depth: usize) {
        self.depth = self.depth.max(depth);
        let mut kids = Vec::with_capacity(8);
        let (l, r) = (b + 1, self.bin.nodes[b].offset as usize);
        let mut best = (f32::INFINITY, 0);
        for k in 1..8 {
            let c = self.plan.dist[l][k - 1].0 + self.plan.dist[r][7 - k].0;
            if c < best.0 {
                best = (c, k);
            }
        }
        self.plan.children(self.bin, l, best.1, &mut kids);
        self.plan.children(self.bin, r, 8 - best.1, &mut kids);
        for (lane, &k) in kids.iter().enumerate() {
            let child = match self.plan.one[k].1 {
                As::Leaf => self.leaf(k),
                As::Node => {
                    let i = self.nodes.len();
                    self.nodes.push(Node8::empty());
                    self.interior(i, k, depth + 1);
                    i as u32
                }
            };
            let bounds = self.bin.nodes[k].bounds;
            self.nodes[at].set(lane, &bounds, child);
        }
    }

    /// Writes the triangles of binary subtree `b` as blocks; returns the leaf reference.
    fn leaf(&mut self, b: usize) -> u32 {
        self.depth = self.depth.max(2);
        let (start, count) = self.plan.range[b];
        let tris = &self.bin.order[start as usize..(start + count) as usize];
        let first = self.blocks.len();
        for chunk in tris.chunks(4) {
            let mut block = TriBlock {
                v: [[[0.0; 4]; 3]; 3],
            };
            let mut ids = [0u32; 4];
            for lane in 0..4 {
                let id = chunk[lane.min(chunk.len() - 1)];
                let corners = self.mesh.triangle(id as usize);
                for (c, p) in corners.iter().enumerate() {
                    for a in 0..3 {
                        block.v[c][a][lane] = p[a];
                    }
                }
                ids[lane] = id;
            }
            self.blocks.push(block);
            self.ids.push(ids);
        }
        leaf_ref(first, self.blocks.len() - first)
    }
}
