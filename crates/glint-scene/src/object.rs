//! What a scene holds: objects, each a shape (an analytic sphere or a shared triangle mesh)
//! with its material. World space (docs/conventions.md).

use crate::mesh::{Mesh, Sphere};
use glint_core::brdf::Material;
use std::sync::Arc;

/// A shape: an analytic sphere or a triangle mesh (shared, so scenes clone cheaply).
#[derive(Clone, Debug)]
pub enum Shape {
    /// An analytic sphere.
    Sphere(Sphere),
    /// A triangle mesh.
    Mesh {
        /// The mesh, world space.
        mesh: Arc<Mesh>,
    },
}

/// A shape with its material. Mesh materials are two-sided.
#[derive(Clone, Debug)]
pub struct Object {
    /// The geometry, in world space.
    pub shape: Shape,
    /// Its material (glint-core's four models).
    pub material: Material,
}
