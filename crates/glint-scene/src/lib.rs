//! glint-scene: the scene description every glint renderer reads — cameras, meshes and
//! their loaders (OBJ, glTF/GLB), the Newell teapot, the paper's built-in scenes, scene
//! files and cases.json, the environment (a map and its rotation), and PRT transfer data
//! with its .prt format. Pure data: no BVH, no sampling tables, no GPU.
//!
//! Frames and conventions: docs/conventions.md; the scene schema: docs/scene-format.md.
//!
//! # Quickstart
//! ```
//! use glint_scene::{load, SceneRequest, SceneSource};
//!
//! // The paper's teapot under the bundled map, at a small size.
//! let mut request = SceneRequest::new(SceneSource::Builtin("paper-teapot".into()));
//! request.environment = Some(glint_scene::builtin::default_environment_path());
//! request.size = Some((64, 36));
//! let scene = load(&request)?;
//! assert_eq!((scene.camera.width, scene.camera.height), (64, 36));
//! assert_eq!(scene.objects.len(), 1);
//!
//! // A mesh alone: the Newell teapot from its Bezier patches, 8×8 per patch.
//! let mesh = glint_scene::teapot::teapot(8);
//! assert!(mesh.triangle_count() > 1000);
//! # Ok::<(), glint_scene::Error>(())
//! ```
#![warn(missing_docs)]

pub mod builtin;
pub mod camera;
pub mod file;
pub mod gltf_asset;
pub mod ground;
pub mod light;
pub mod material;
pub mod mesh;
pub mod object;
pub mod prt;
pub mod scene;
pub mod source;
pub mod teapot;
pub mod texture;

pub use camera::{Camera, Projection};
pub use glint_core::{Error, Result};
pub use ground::Ground;
pub use mesh::{load_mesh, Mesh, Sphere};
pub use prt::Transfer;
pub use scene::{Environment, Object, Scene, Shape};
pub use source::{load, SceneRequest, SceneSource};
