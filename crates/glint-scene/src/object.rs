//! What a scene holds: objects, each a shape (an analytic sphere or a shared triangle mesh)
//! with its material. World space (docs/conventions.md).

use crate::material::GltfMaterial;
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

/// A shape with its material. Mesh materials are two-sided unless a glTF material says
/// otherwise.
#[derive(Clone, Debug)]
pub struct Object {
    /// The geometry, in world space.
    pub shape: Shape,
    /// Its material (glint-core's models); for a glTF material, the BRDF of its factors.
    pub material: Material,
    /// The glTF material with its textures, alpha mode and sidedness, where the object
    /// comes from a glTF asset that keeps its own materials; renderers that read textures
    /// evaluate it per point ([`GltfMaterial::at`]) in place of `material`.
    pub gltf: Option<Arc<GltfMaterial>>,
}

impl Object {
    /// An object of `shape` with the constant `material`.
    pub fn new(shape: Shape, material: Material) -> Object {
        Object {
            shape,
            material,
            gltf: None,
        }
    }
}
