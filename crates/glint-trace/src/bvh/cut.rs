//! The hemisphere cut: the part of the tree that rays leaving one point into one
//! hemisphere can reach, for batches of rays that share an origin (a PRT vertex's rays).
//!
//! Every ray from `o` hits every box that contains `o` (its slab interval starts at 0), so
//! the nodes whose boxes contain `o` are visited by all of them. The cut replaces them by
//! their other children: a ray's traversal starts from that list instead of the root.
//! Children that lie wholly below the plane through `o` with normal `n` are left out, as
//! are leaves whose triangles all do: a ray with d·n > 0 reaches only points with
//! (x − o)·n = t (d·n) > 0. The plane test keeps a margin of 10⁻⁵ of the tree's extent
//! (far above the f32 rounding of the triangle test at that distance), and a ray that
//! does not start at `o` or whose d·n is not clearly positive takes the whole tree, so
//! every ray gets the same answer as [`super::Bvh::any_hit`] (tested against it).

use super::wide::{leaf_blocks, Node8, LEAF};
use super::{Bvh, Ray};
use glam::{DVec3, Vec3A};

/// Most entries a cut holds; a point where more of the tree is in view uses the whole
/// tree. It also bounds what a cut adds to the traversal stack.
pub(super) const MAX_ENTRIES: usize = 64;
/// The plane margin, relative to the tree's largest extent.
const MARGIN: f64 = 1e-5;

/// The subtrees rays from one point into one hemisphere can reach ([`Bvh::hemisphere_cut`]).
#[derive(Clone, Debug, Default)]
pub struct HemisphereCut {
    pub(super) origin: Vec3A,
    pub(super) normal: DVec3,
    /// The entries, 8 per node (unused lanes empty); empty when the cut is not used.
    pub(super) nodes: Vec<Node8>,
    /// Whether rays use the cut (false where it would exceed [`MAX_ENTRIES`]).
    pub(super) usable: bool,
    entries: usize,
}

impl HemisphereCut {
    /// Number of subtrees and leaves in the cut (0 when unused).
    pub fn entries(&self) -> usize {
        if self.usable {
            self.entries
        } else {
            0
        }
    }

    /// Empties the cut: no ray applies to it, so every ray takes the whole tree.
    pub fn clear(&mut self) {
        self.nodes.clear();
        self.entries = 0;
        self.usable = false;
    }

    /// Whether `ray` may start from the cut: it leaves exactly from the cut's point, into
    /// its hemisphere (d·n, in f64, above 10⁻⁹ |d|), and the cut is in use.
    #[inline]
    pub(super) fn applies(&self, ray: &Ray) -> bool {
        let d = ray.dir.as_dvec3();
        self.usable
            && ray.origin.to_array() == self.origin.to_array()
            && d.dot(self.normal) > 1e-9 * d.length()
    }

    fn push(&mut self, lane_bounds: ([f32; 3], [f32; 3]), child: u32) -> bool {
        if self.entries == MAX_ENTRIES {
            return false;
        }
        let lane = self.entries % 8;
        if lane == 0 {
            self.nodes.push(Node8::empty());
        }
        let node = self.nodes.last_mut().expect("pushed above");
        for a in 0..3 {
            node.bounds[a][lane] = lane_bounds.0[a];
            node.bounds[3 + a][lane] = lane_bounds.1[a];
        }
        node.child[lane] = child;
        self.entries += 1;
        true
    }
}

impl Bvh {
    /// Fills `cut` with the part of the tree that rays leaving `origin` into the
    /// hemisphere around `normal` can reach (see the module notes); then
    /// [`Bvh::any_hit_stream_cut`] traces such rays from it.
    pub fn hemisphere_cut(&self, origin: Vec3A, normal: Vec3A, cut: &mut HemisphereCut) {
        cut.clear();
        cut.origin = origin;
        cut.normal = normal.as_dvec3();
        if cut.normal.length() > 0.5 && origin.is_finite() {
            let margin = MARGIN * self.extent as f64;
            if self.cut_node(0, margin, cut) {
                cut.usable = true;
            } else {
                cut.clear();
            }
        }
    }

    /// Adds node `index`'s reachable children to `cut`; false when the cut is full.
    fn cut_node(&self, index: usize, margin: f64, cut: &mut HemisphereCut) -> bool {
        let node = &self.nodes[index];
        let (o, n) = (cut.origin.to_array(), cut.normal.to_array());
        for lane in 0..8 {
            let lo: [f32; 3] = std::array::from_fn(|a| node.bounds[a][lane]);
            let hi: [f32; 3] = std::array::from_fn(|a| node.bounds[3 + a][lane]);
            if (0..3).any(|a| !(lo[a] <= hi[a])) {
                continue; // an unused lane
            }
            // The box's highest point over the plane.
            let top: f64 = (0..3)
                .map(|a| (if n[a] >= 0.0 { hi[a] } else { lo[a] }) as f64 - o[a] as f64)
                .zip(n)
                .map(|(d, na)| d * na)
                .sum();
            if top < -margin {
                continue;
            }
            let child = node.child[lane];
            let added = if child & LEAF != 0 {
                if self.leaf_below(child, cut, margin) {
                    continue;
                }
                cut.push((lo, hi), child)
            } else if (0..3).all(|a| lo[a] <= o[a] && o[a] <= hi[a]) {
                self.cut_node(child as usize, margin, cut)
            } else {
                cut.push((lo, hi), child)
            };
            if !added {
                return false;
            }
        }
        true
    }

    /// Whether every triangle of leaf `r` lies below the cut's plane by the margin.
    fn leaf_below(&self, r: u32, cut: &HemisphereCut, margin: f64) -> bool {
        let (first, count) = leaf_blocks(r);
        let o = cut.origin.as_dvec3();
        self.blocks[first..first + count].iter().all(|b| {
            (0..4).all(|l| {
                b.triangle(l)
                    .iter()
                    .all(|v| (v.as_dvec3() - o).dot(cut.normal) < -margin)
            })
        })
    }
}
