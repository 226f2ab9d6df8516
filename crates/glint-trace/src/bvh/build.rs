//! The binary tree the 8-wide BVH is collapsed from: glint-bvh's binned SAH over the
//! triangles' boxes with [`PARAMS`] (16 bins per axis, split down to single triangles —
//! the collapse forms the leaves — where SAH allows leaves of up to 16, median splits
//! below depth 40 so that the tree, and every traversal stack, stays shallow on any input).

use glint_bvh::BuildParams;
pub(super) use glint_bvh::{Aabb, BinaryTree};
use glint_scene::mesh::Mesh;
use rayon::prelude::*;

/// The build of the CPU layout's binary tree.
pub(super) const PARAMS: BuildParams = BuildParams {
    bins: 16,
    leaf_size: 1,
    sah_leaf_size: 16,
    median_depth: 40,
    max_depth: usize::MAX,
};

/// The binary tree of `mesh`'s triangles (boxes computed in parallel).
pub(super) fn binary_tree(mesh: &Mesh) -> BinaryTree {
    let boxes: Vec<Aabb> = (0..mesh.triangle_count())
        .into_par_iter()
        .map(|t| Aabb::of_points(mesh.triangle(t)))
        .collect();
    BinaryTree::build(&boxes, &PARAMS)
}
