//! The built-in scenes of the paper (Xu & Fu 2015, fig. 5–7): a polished-metal Newell
//! teapot (`paper-teapot`), glass balls of several sizes (`paper-glass`), and both together
//! (`paper`, the default of `glint render` and `glint view`). The teapot is the paper's
//! preset tessellation (teapot::PAPER_TESSELLATION, ≥ 42739 vertices), centred, largest
//! extent 2, resting with its base at y = −0.49; the balls rest on the same (invisible)
//! floor. Cameras are perspective, +Y up, 40° horizontal field of view. [`mesh_scene`]
//! puts any OBJ/glTF under a map the same way.

use crate::camera::{Camera, Projection};
use crate::mesh::{load_mesh, Mesh, Sphere};
use crate::scene::{Environment, Object, Scene, Shape};
use crate::teapot::{teapot, PAPER_TESSELLATION};
use crate::{Error, Result};
use glam::DVec3;
use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::Material;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Names of the built-in scenes.
pub const BUILTIN_SCENES: [&str; 3] = ["paper", "paper-teapot", "paper-glass"];

/// The polished metal of the teapot (paper model: a little diffuse, a sharp silver lobe).
pub fn teapot_material() -> Material {
    Material::Paper {
        kd: [0.08, 0.08, 0.08],
        ks: 1.0,
        m: 0.08,
        f0: [0.95, 0.93, 0.88],
        model: Distribution::Beckmann,
    }
}

/// Glass of the balls.
pub fn glass_material() -> Material {
    Material::Dielectric { ior: 1.5 }
}

/// y of the floor the objects rest on.
const FLOOR: f64 = -0.49;

fn teapot_object(offset: [f32; 3]) -> Object {
    let mut mesh: Mesh = teapot(PAPER_TESSELLATION);
    // Rest the base on the floor, then move.
    let ymin = mesh
        .positions
        .iter()
        .map(|p| p[1])
        .fold(f32::INFINITY, f32::min);
    for p in &mut mesh.positions {
        p[0] += offset[0];
        p[1] += offset[1] + FLOOR as f32 - ymin;
        p[2] += offset[2];
    }
    Object::new(
        Shape::Mesh {
            mesh: Arc::new(mesh),
        },
        teapot_material(),
    )
}

fn ball(x: f64, z: f64, radius: f64) -> Object {
    Object::new(
        Shape::Sphere(Sphere {
            center: [x, FLOOR + radius, z],
            radius,
        }),
        glass_material(),
    )
}

/// True if `name` is a built-in scene.
pub fn is_builtin(name: &str) -> bool {
    BUILTIN_SCENES.contains(&name)
}

/// Builds built-in scene `name` at `width`×`height` under `environment`.
pub fn builtin_scene(
    name: &str,
    environment: Environment,
    width: usize,
    height: usize,
) -> Result<Scene> {
    let (objects, origin, target) = match name {
        "paper-teapot" => (
            vec![teapot_object([0.0, 0.0, 0.0])],
            DVec3::new(0.0, 0.9, 3.6),
            DVec3::new(0.0, -0.05, 0.0),
        ),
        "paper-glass" => (
            vec![
                ball(-0.75, 0.0, 0.5),
                ball(0.45, -0.2, 0.38),
                ball(1.15, 0.55, 0.25),
                ball(-0.05, 0.75, 0.16),
            ],
            DVec3::new(0.0, 0.9, 3.6),
            DVec3::new(0.1, -0.1, 0.1),
        ),
        "paper" => (
            vec![
                teapot_object([-0.55, 0.0, -0.2]),
                ball(0.95, -0.1, 0.42),
                ball(0.55, 0.75, 0.24),
                ball(1.45, 0.7, 0.16),
            ],
            DVec3::new(0.15, 1.0, 4.4),
            DVec3::new(0.2, -0.1, 0.1),
        ),
        other => {
            return Err(Error::Invalid(format!(
                "unknown scene '{other}' (built-in scenes: {}; or a scene JSON file)",
                BUILTIN_SCENES.join(", ")
            )))
        }
    };
    let max = glint_core::limits::current().max_image_side as usize;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(Error::Invalid(format!(
            "image width and height must be in 1..={max} ({} raises it)",
            glint_core::limits::name("max_image_side")
        )));
    }
    let camera = Camera::look_at(
        origin,
        target,
        DVec3::Y,
        Projection::Perspective { fov_deg: 40.0 },
        width,
        height,
    );
    Ok(scene_of(name.to_string(), environment, objects, camera))
}

/// A scene of `objects` under `environment` seen by `camera`, with the path tracer's
/// defaults (max_depth 16, 64 spp).
fn scene_of(name: String, environment: Environment, objects: Vec<Object>, camera: Camera) -> Scene {
    Scene {
        name,
        environment,
        objects,
        camera,
        max_depth: 16,
        spp: 64,
        reference: None,
        scattering: glint_core::brdf::Scattering::Multiple,
        ground: None,
        warnings: vec![],
        lights: vec![],
    }
}

/// The lower-case extension of `path` ("" without one).
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default()
}

/// True if `path` names a mesh file glint reads (.obj, .gltf, .glb).
pub fn is_mesh_file(path: &Path) -> bool {
    matches!(extension(path).as_str(), "obj" | "gltf" | "glb")
}

/// True if `path` names an HDR environment file (.hdr, .exr, .pfm).
pub fn is_environment_file(path: &Path) -> bool {
    matches!(extension(path).as_str(), "hdr" | "exr" | "pfm")
}

/// A scene of one mesh file under `environment`. An OBJ gets the teapot's polished metal;
/// a glTF/GLB keeps its materials (an object per material). The camera is the glTF's
/// camera `camera` (by default its first, where it has one), else a perspective camera
/// (40° horizontal) that frames the objects' bounding sphere from +Z, a little above.
pub fn mesh_scene(
    path: &Path,
    environment: Environment,
    width: usize,
    height: usize,
    camera: Option<usize>,
) -> Result<Scene> {
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mesh".into());
    let (objects, cameras, lights, warnings) = if crate::gltf_asset::is_gltf(path) {
        let asset =
            crate::gltf_asset::load_gltf_asset(path, crate::gltf_asset::GltfContent::Everything)?;
        let objects = asset
            .parts
            .into_iter()
            .map(crate::gltf_asset::GltfPart::into_object)
            .collect();
        (objects, asset.cameras, asset.lights, asset.warnings)
    } else {
        let mesh = load_mesh(path)?;
        let object = Object::new(
            Shape::Mesh {
                mesh: Arc::new(mesh),
            },
            teapot_material(),
        );
        (vec![object], Vec::new(), Vec::new(), Vec::new())
    };
    let camera = match (camera, cameras.first()) {
        (Some(n), _) => cameras
            .get(n)
            .ok_or_else(|| {
                Error::setting(
                    "camera",
                    format!(
                        "{}: camera {n} requested, but the scene instances {} camera(s)",
                        path.display(),
                        cameras.len()
                    ),
                )
            })?
            .camera(width, height),
        (None, Some(c)) => c.camera(width, height),
        (None, None) => framing(&objects, width, height),
    };
    let mut scene = scene_of(name, environment, objects, camera);
    scene.warnings = warnings;
    scene.lights = lights;
    Ok(scene)
}

/// A perspective camera (40° horizontal) framing the bounding sphere of the objects'
/// vertices (about their centroid) from +Z, a little above.
pub fn framing(objects: &[Object], width: usize, height: usize) -> Camera {
    let points = || {
        objects.iter().flat_map(|o| match &o.shape {
            Shape::Mesh { mesh } => mesh
                .positions
                .iter()
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                .collect::<Vec<_>>(),
            Shape::Sphere(s) => vec![DVec3::from_array(s.center)],
        })
    };
    let n = points().count().max(1) as f64;
    let c = points().fold(DVec3::ZERO, |a, p| a + p) / n;
    let r = points().map(|p| (p - c).length()).fold(1e-6, f64::max);
    let aspect = height.max(1) as f64 / width.max(1) as f64;
    // The sphere fits the narrower of the two half-angles.
    let half = (20f64.to_radians().tan() * aspect.min(1.0)).atan();
    let distance = 1.1 * r / half.sin();
    let origin = c + distance * DVec3::new(0.0, 0.35, 1.0).normalize();
    Camera::look_at(
        origin,
        c,
        DVec3::Y,
        Projection::Perspective { fov_deg: 40.0 },
        width,
        height,
    )
}

/// The bundled map's path, relative to the repository root (and to where `glint` runs).
pub const BUNDLED_MAP: &str = "assets/venice_sunset_1k.hdr";

/// The bundled map ([`BUNDLED_MAP`]): the working directory's copy, else the
/// repository's.
pub fn default_environment_path() -> PathBuf {
    let local = PathBuf::from(BUNDLED_MAP);
    if glint_core::files::is_file(&local) {
        return local;
    }
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/venice_sunset_1k.hdr"
    ))
}
