//! Where a scene comes from — a built-in scene, a mesh file, a scene file or one case of a
//! cases.json — and the one loader every command uses ([`load`]).

use crate::builtin::{
    builtin_scene, default_environment_path, is_builtin, is_mesh_file, mesh_scene,
};
use crate::camera::Camera;
use crate::file::{load_case, load_scene_file};
use crate::scene::{Environment, Scene};
use crate::{Error, Result};
use glint_core::brdf::Scattering;
use glint_core::envmap::LatLongRows;
use std::path::{Path, PathBuf};

/// Largest image side of a render by default (`--max-image-side` raises it;
/// [`glint_core::limits`]).
pub const MAX_IMAGE_SIDE: usize = glint_core::limits::Limits::DEFAULT.max_image_side as usize;

/// Image size of built-in and mesh scenes when none is requested.
pub const DEFAULT_SIZE: (usize, usize) = (1280, 720);

/// A scene's origin.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneSource {
    /// A built-in scene (`paper`, `paper-teapot`, `paper-glass`).
    Builtin(String),
    /// A mesh file (.obj, .gltf, .glb) under the polished metal of the teapot.
    MeshFile(PathBuf),
    /// A scene file (one case object at the top level).
    SceneFile(PathBuf),
    /// Case `name` of the cases.json `cases`.
    Case {
        /// The cases.json.
        cases: PathBuf,
        /// The case's name.
        name: String,
    },
}

impl SceneSource {
    /// A name as the commands take it: a mesh file by its extension, a built-in scene name
    /// (unless a file of that name exists), otherwise a scene file.
    pub fn from_name(name: &str) -> SceneSource {
        let path = Path::new(name);
        if is_mesh_file(path) {
            SceneSource::MeshFile(path.to_path_buf())
        } else if is_builtin(name) && !path.exists() && !glint_core::files::is_file(path) {
            SceneSource::Builtin(name.to_string())
        } else {
            SceneSource::SceneFile(path.to_path_buf())
        }
    }

    /// True for scenes that take their map from the request (built-in scenes and meshes).
    pub fn takes_environment(&self) -> bool {
        matches!(self, SceneSource::Builtin(_) | SceneSource::MeshFile(_))
    }
}

/// What to load and how to adjust it.
#[derive(Clone, Debug)]
pub struct SceneRequest {
    /// The scene.
    pub source: SceneSource,
    /// Map of built-in and mesh scenes (default: the bundled venice_sunset_1k.hdr); scene
    /// files and cases name their own.
    pub environment: Option<PathBuf>,
    /// Lat-long row placement of `environment`.
    pub rows: LatLongRows,
    /// Rotation about +Y in degrees replacing the scene's (built-in scenes: 0).
    pub rotation_deg: Option<f64>,
    /// Image size replacing the scene's (built-in and mesh scenes: 1280×720).
    pub size: Option<(usize, usize)>,
    /// Add a ground plane: under the objects at the defaults, with the given albedo
    /// (replaces a ground the scene has).
    pub ground: Option<f64>,
    /// The glTF camera to render through (index among the cameras the scene's nodes
    /// instance; glTF mesh files only). None: the file's first, else the framing.
    pub camera: Option<usize>,
    /// Single or multiple scattering replacing the scene's ([`Scene::scattering`]).
    pub scattering: Option<Scattering>,
}

impl SceneRequest {
    /// A request for `source` with every adjustment left at the scene's own.
    pub fn new(source: SceneSource) -> SceneRequest {
        SceneRequest {
            source,
            environment: None,
            rows: LatLongRows::Centre,
            rotation_deg: None,
            size: None,
            ground: None,
            camera: None,
            scattering: None,
        }
    }
}

/// A copy of `camera` rendering `width`×`height` pixels.
pub fn resized(camera: &Camera, width: usize, height: usize) -> Camera {
    Camera {
        width,
        height,
        ..*camera
    }
}

/// Loads the scene a request names and applies its adjustments.
pub fn load(req: &SceneRequest) -> Result<Scene> {
    if req.camera.is_some()
        && !matches!(&req.source, SceneSource::MeshFile(p) if crate::gltf_asset::is_gltf(p))
    {
        return Err(Error::setting(
            "camera",
            "a camera is chosen only for a glTF/GLB scene (scene files and cases give theirs)",
        ));
    }
    let mut scene = match &req.source {
        SceneSource::Builtin(_) | SceneSource::MeshFile(_) => {
            let path = req
                .environment
                .clone()
                .unwrap_or_else(default_environment_path);
            if !glint_core::files::is_file(&path) {
                return Err(Error::setting(
                    "env",
                    format!("{}: environment map not found", path.display()),
                ));
            }
            let environment = Environment::load(&path, req.rows, req.rotation_deg.unwrap_or(0.0))?;
            let (w, h) = req.size.unwrap_or(DEFAULT_SIZE);
            match &req.source {
                SceneSource::Builtin(name) => builtin_scene(name, environment, w, h)?,
                SceneSource::MeshFile(p) => mesh_scene(p, environment, w, h, req.camera)?,
                _ => unreachable!("matched above"),
            }
        }
        SceneSource::SceneFile(p) => {
            if !glint_core::files::is_file(p) {
                return Err(Error::Invalid(format!(
                    "unknown scene '{}' (built-in scenes: {}; or a mesh or scene JSON file)",
                    p.display(),
                    crate::builtin::BUILTIN_SCENES.join(", ")
                )));
            }
            load_scene_file(p)?
        }
        SceneSource::Case { cases, name } => load_case(cases, name)?,
    };
    if let Some((w, h)) = req.size {
        scene.camera = resized(&scene.camera, w, h);
    }
    if let Some(r) = req.rotation_deg {
        scene.environment.rotation_deg = r;
    }
    if let Some(s) = req.scattering {
        scene.scattering = s;
    }
    if let Some(albedo) = req.ground {
        let mut g = scene
            .ground
            .unwrap_or_else(|| crate::ground::Ground::under(&scene.objects));
        g.albedo = [albedo; 3];
        scene.set_ground(g)?;
    }
    Ok(scene)
}
