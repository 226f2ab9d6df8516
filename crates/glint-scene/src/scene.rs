//! The scene description shared by every renderer: objects (spheres and meshes with their
//! materials), a camera, the environment (a map and its rotation about +Y), and the path
//! tracer's sampling settings. Pure data: acceleration structures (glint-trace) and GPU
//! resources (glint-gpu) are built from it. Frames and units: docs/conventions.md.

use crate::camera::Camera;
pub use crate::object::{Object, Shape};
use crate::Result;
use glint_core::brdf::{Material, Scattering};
use glint_core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use std::path::{Path, PathBuf};

/// Width of the lat-long map that maps in other layouts are resampled to.
pub const LATLONG_RESAMPLE_WIDTH: usize = 2048;

/// The environment: a lat-long map in the file's radiance units and its rotation about +Y.
/// Radiance seen in world direction w is map(R_y(rotation_deg)⁻¹ w) (docs/conventions.md).
#[derive(Clone, Debug)]
pub struct Environment {
    /// The map, always lat-long (other layouts are resampled on construction).
    pub map: EnvMap,
    /// The file it was read from (messages, the viewer's panel).
    pub path: PathBuf,
    /// Rotation about +Y in degrees (right-handed; world = R_y · map).
    pub rotation_deg: f64,
}

impl Environment {
    /// An environment of `map` rotated by `rotation_deg`. Maps in other layouts are
    /// resampled to a 2048×1024 lat-long with texel-centre rows.
    pub fn new(map: EnvMap, path: PathBuf, rotation_deg: f64) -> Result<Environment> {
        let map = if map.layout() == Layout::LatLong {
            map
        } else {
            map.convert(Layout::LatLong, LATLONG_RESAMPLE_WIDTH, LatLongRows::Centre)?
        };
        Ok(Environment {
            map,
            path,
            rotation_deg,
        })
    }

    /// Reads the map at `path` (any format and layout glint-core decodes; lat-long rows
    /// placed as `rows` says).
    pub fn load(path: &Path, rows: LatLongRows, rotation_deg: f64) -> Result<Environment> {
        let map = EnvMap::load(path, LoadOptions { layout: None, rows })?.env;
        Environment::new(map, path.to_path_buf(), rotation_deg)
    }

    /// The lat-long row placement of the map.
    pub fn rows(&self) -> LatLongRows {
        self.map.rows()
    }
}

/// Everything a renderer needs to draw one image.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Case or scene name (messages, file names).
    pub name: String,
    /// The environment light.
    pub environment: Environment,
    /// The objects, in file order.
    pub objects: Vec<Object>,
    /// Punctual lights (a glTF asset's KHR_lights_punctual), world space; every renderer
    /// adds them to the environment's light.
    pub lights: Vec<crate::light::PunctualLight>,
    /// The camera, with the image size.
    pub camera: Camera,
    /// Maximum path length of the path tracer (Mitsuba's meaning: 1 = environment only,
    /// 2 = direct light).
    pub max_depth: u32,
    /// Samples per pixel of the path tracer.
    pub spp: u32,
    /// The reference image, when the case names one.
    pub reference: Option<PathBuf>,
    /// Single or multiple scattering of the microfacet materials, for every renderer
    /// (glint_core::brdf::scattering): the case's `scattering`; without one, `single`
    /// for a case that names a reference (the references' renderer, Mitsuba, scatters
    /// once), else `multiple`. `--scattering` replaces it.
    pub scattering: Scattering,
    /// The ground plane, when there is one (it is also the last of `objects`).
    pub ground: Option<crate::ground::Ground>,
    /// Problems that did not stop loading, one line each naming the file and field
    /// (unknown fields of a scene file, which are ignored); the CLI prints them.
    pub warnings: Vec<String>,
}

impl Scene {
    /// Adds `ground` as the last object (replacing a ground the scene has).
    pub fn set_ground(&mut self, ground: crate::ground::Ground) -> Result<()> {
        ground.check()?;
        if self.ground.is_some() {
            self.objects.pop();
        }
        self.objects.push(ground.object());
        self.ground = Some(ground);
        Ok(())
    }

    /// Index of the first mesh object.
    pub fn first_mesh(&self) -> Option<usize> {
        self.objects
            .iter()
            .position(|o| matches!(o.shape, Shape::Mesh { .. }))
    }

    /// The scene's ground as (height, Lambertian albedo): its ground plane, else a
    /// diffuse mesh that is one horizontal plane (every vertex at one height, every
    /// normal +Y) at or below every sphere's lowest point (a ground given as a mesh, as
    /// the references do).
    pub fn ground_plane(&self) -> Option<(f64, [f64; 3])> {
        if let Some(g) = &self.ground {
            return Some((g.height, g.albedo));
        }
        let lowest_sphere = self
            .objects
            .iter()
            .filter_map(|o| match &o.shape {
                Shape::Sphere(s) => Some(s.center[1] - s.radius),
                Shape::Mesh { .. } => None,
            })
            .fold(f64::INFINITY, f64::min);
        self.objects.iter().find_map(|o| {
            let (Shape::Mesh { mesh }, Material::Diffuse { albedo }) = (&o.shape, &o.material)
            else {
                return None;
            };
            let y = *mesh.positions.first()?.get(1)?;
            let flat = mesh.positions.iter().all(|p| (p[1] - y).abs() <= 1e-5)
                && mesh.normals.iter().all(|n| n[1] > 0.999);
            (flat && y as f64 <= lowest_sphere + 1e-3).then_some((y as f64, *albedo))
        })
    }

    /// True when every object's material is Lambertian.
    pub fn all_diffuse(&self) -> bool {
        self.objects
            .iter()
            .all(|o| matches!(o.material, Material::Diffuse { .. }))
    }
}
