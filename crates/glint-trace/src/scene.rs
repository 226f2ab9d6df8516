//! Scene input: one case of a cases.json (`load_case`) or a scene file of the same shape
//! (`load_scene_file`); schema in docs/scene-format.md. Paths are relative to the JSON
//! file. Errors name the file and the field.

use crate::bvh::{Bvh, Ray, TriHit};
use crate::camera::{Camera, Projection};
use crate::envlight::EnvLight;
use crate::mesh::{load_mesh, Mesh, Sphere};
use crate::{Error, Result};
use glam::{DVec3, Vec3A};
use glint_core::brdf::Material;
use glint_core::envmap::{EnvMap, LatLongRows, LoadOptions};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A shape.
pub enum Shape {
    Sphere(Sphere),
    Mesh { mesh: Arc<Mesh>, bvh: Arc<Bvh> },
}

/// A shape with its material. Mesh materials are two-sided.
pub struct Object {
    pub shape: Shape,
    pub material: Material,
}

/// Everything a renderer needs.
pub struct Scene {
    pub name: String,
    pub env: EnvLight,
    pub env_path: PathBuf,
    pub env_rows: LatLongRows,
    pub env_rotation_deg: f64,
    pub objects: Vec<Object>,
    pub camera: Camera,
    pub max_depth: u32,
    pub spp: u32,
    /// The reference image, when the case names one.
    pub reference: Option<PathBuf>,
}

/// A surface hit.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub t: f64,
    pub p: DVec3,
    /// Geometric normal, unit, outward.
    pub n_geo: DVec3,
    /// Shading normal, unit (interpolated for meshes).
    pub n_shade: DVec3,
    pub object: usize,
    /// Triangle and barycentrics (b1, b2) of corners 1 and 2, for mesh hits.
    pub tri: u32,
    pub b1: f32,
    pub b2: f32,
}

fn field<'a>(v: &'a Value, key: &str, ctx: &str) -> Result<&'a Value> {
    v.get(key)
        .ok_or_else(|| Error::Invalid(format!("{ctx}: missing field \"{key}\"")))
}

fn num(v: &Value, key: &str, ctx: &str) -> Result<f64> {
    field(v, key, ctx)?
        .as_f64()
        .ok_or_else(|| Error::Invalid(format!("{ctx}: field \"{key}\" must be a number")))
}

fn vec3(v: &Value, key: &str, ctx: &str) -> Result<DVec3> {
    let a = field(v, key, ctx)?
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| Error::Invalid(format!("{ctx}: field \"{key}\" must be [x, y, z]")))?;
    let c: Vec<f64> = a.iter().filter_map(|x| x.as_f64()).collect();
    if c.len() != 3 {
        return Err(Error::Invalid(format!(
            "{ctx}: field \"{key}\" must hold 3 numbers"
        )));
    }
    Ok(DVec3::new(c[0], c[1], c[2]))
}

fn parse_object(o: &Value, material: &Value, base: &Path, ctx: &str) -> Result<Object> {
    let material = Material::from_json(material, &format!("{ctx}.material"))?;
    let ty = field(o, "type", ctx)?.as_str().unwrap_or("");
    let shape = match ty {
        "sphere" => {
            let radius = num(o, "radius", ctx)?;
            if !(radius > 0.0 && radius.is_finite()) {
                return Err(Error::Invalid(format!(
                    "{ctx}: sphere radius must be positive"
                )));
            }
            Shape::Sphere(Sphere {
                center: vec3(o, "center", ctx)?.to_array(),
                radius,
            })
        }
        "mesh" => {
            let p = field(o, "path", ctx)?
                .as_str()
                .ok_or_else(|| Error::Invalid(format!("{ctx}: \"path\" must be a string")))?;
            let path = base.join(p);
            let mesh = load_mesh(&path)?;
            let bvh = Bvh::build(&mesh);
            Shape::Mesh {
                mesh: Arc::new(mesh),
                bvh: Arc::new(bvh),
            }
        }
        other => {
            return Err(Error::Invalid(format!(
                "{ctx}: unknown object type '{other}' (sphere, mesh)"
            )))
        }
    };
    Ok(Object { shape, material })
}

/// Builds a scene from a case object; `file` is the JSON's path (for relative paths and
/// messages).
pub fn scene_from_value(c: &Value, file: &Path) -> Result<Scene> {
    let base = file.parent().unwrap_or(Path::new("."));
    let name = c
        .get("name")
        .and_then(|n| n.as_str())
        .unwrap_or("scene")
        .to_string();
    let ctx = format!("{}: case {name}", file.display());
    let env_rel = field(c, "env", &ctx)?
        .as_str()
        .ok_or_else(|| Error::Invalid(format!("{ctx}: \"env\" must be a path")))?;
    let env_path = base.join(env_rel);
    let rows = match c.get("env_latlong_rows").and_then(|v| v.as_str()) {
        None => LatLongRows::Centre,
        Some(s) => LatLongRows::parse(s).ok_or_else(|| {
            Error::Invalid(format!(
                "{ctx}: env_latlong_rows must be \"centre\" or \"poles\", not '{s}'"
            ))
        })?,
    };
    let rot = c
        .get("env_rotation_deg")
        .and_then(|v| v.as_f64())
        .unwrap_or(0.0);
    let env = EnvMap::load(&env_path, LoadOptions { layout: None, rows })?.env;
    let env = EnvLight::new(env, rot)?;
    let mut objects = vec![];
    match (c.get("object"), c.get("objects")) {
        (Some(o), _) => objects.push(parse_object(
            o,
            field(c, "material", &ctx)?,
            base,
            &format!("{ctx}.object"),
        )?),
        (None, Some(Value::Array(list))) => {
            for (i, o) in list.iter().enumerate() {
                let m = o
                    .get("material")
                    .or_else(|| c.get("material"))
                    .ok_or_else(|| {
                        Error::Invalid(format!("{ctx}.objects[{i}]: missing field \"material\""))
                    })?;
                objects.push(parse_object(o, m, base, &format!("{ctx}.objects[{i}]"))?);
            }
        }
        _ => {
            return Err(Error::Invalid(format!(
                "{ctx}: needs \"object\" or \"objects\""
            )))
        }
    }
    let cam = field(c, "camera", &ctx)?;
    let cctx = format!("{ctx}.camera");
    let width = num(c, "width", &ctx)? as usize;
    let height = num(c, "height", &ctx)? as usize;
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(Error::Invalid(format!(
            "{ctx}: width and height must be in 1..=16384"
        )));
    }
    let kind = match field(cam, "type", &cctx)?.as_str().unwrap_or("") {
        "orthographic" => Projection::Orthographic {
            half_width: num(cam, "half_width", &cctx)?,
        },
        "perspective" => Projection::Perspective {
            fov_deg: num(cam, "fov_deg", &cctx)?,
        },
        other => {
            return Err(Error::Invalid(format!(
                "{cctx}: unknown camera type '{other}' (orthographic, perspective)"
            )))
        }
    };
    let camera = Camera::look_at(
        vec3(cam, "origin", &cctx)?,
        vec3(cam, "target", &cctx)?,
        vec3(cam, "up", &cctx)?,
        kind,
        width,
        height,
    );
    let max_depth = c.get("max_depth").and_then(|v| v.as_u64()).unwrap_or(16) as u32;
    let spp = c.get("spp").and_then(|v| v.as_u64()).unwrap_or(64) as u32;
    let reference = c
        .get("reference")
        .and_then(|v| v.as_str())
        .map(|r| base.join(r));
    Ok(Scene {
        name,
        env,
        env_path,
        env_rows: rows,
        env_rotation_deg: rot,
        objects,
        camera,
        max_depth,
        spp,
        reference,
    })
}

fn read_json(path: &Path) -> Result<Value> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    serde_json::from_slice(&bytes).map_err(|e| Error::decode(path, format!("invalid JSON: {e}")))
}

/// The names of the cases in a cases.json.
pub fn case_names(cases: &Path) -> Result<Vec<String>> {
    let v = read_json(cases)?;
    let list = v
        .get("cases")
        .and_then(|c| c.as_array())
        .ok_or_else(|| Error::decode(cases, "no \"cases\" array"))?;
    Ok(list
        .iter()
        .filter_map(|c| c.get("name").and_then(|n| n.as_str()).map(String::from))
        .collect())
}

/// Loads case `name` of `cases`.
pub fn load_case(cases: &Path, name: &str) -> Result<Scene> {
    let v = read_json(cases)?;
    let list = v
        .get("cases")
        .and_then(|c| c.as_array())
        .ok_or_else(|| Error::decode(cases, "no \"cases\" array"))?;
    let c = list
        .iter()
        .find(|c| c.get("name").and_then(|n| n.as_str()) == Some(name))
        .ok_or_else(|| Error::Invalid(format!("{}: no case named '{name}'", cases.display())))?;
    scene_from_value(c, cases)
}

/// Loads a scene file (one case object at the top level).
pub fn load_scene_file(path: &Path) -> Result<Scene> {
    scene_from_value(&read_json(path)?, path)
}

/// Robust quadratic for a ray–sphere hit with t in (t_min, t_max).
fn hit_sphere(s: &Sphere, o: DVec3, d: DVec3, t_max: f64) -> Option<f64> {
    let c = DVec3::from_array(s.center);
    let oc = o - c;
    let a = d.length_squared();
    let b = oc.dot(d);
    // Discriminant in the numerically stable form (Hearn & Baker / Ray Tracing Gems ch. 7).
    let l = oc - (b / a) * d;
    let disc = s.radius * s.radius - l.length_squared();
    if disc < 0.0 {
        return None;
    }
    let q = -(b + b.signum() * (a * disc).sqrt());
    let (t0, t1) = {
        let x0 = q / a;
        let x1 = (oc.length_squared() - s.radius * s.radius) / q;
        if x0 < x1 {
            (x0, x1)
        } else {
            (x1, x0)
        }
    };
    let eps = 1e-9 * (1.0 + s.radius);
    if t0 > eps && t0 < t_max {
        Some(t0)
    } else if t1 > eps && t1 < t_max {
        Some(t1)
    } else {
        None
    }
}

impl Scene {
    /// Closest hit along (o, d) with d unit.
    pub fn intersect(&self, o: DVec3, d: DVec3) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut t_max = f64::INFINITY;
        for (i, obj) in self.objects.iter().enumerate() {
            match &obj.shape {
                Shape::Sphere(s) => {
                    if let Some(t) = hit_sphere(s, o, d, t_max) {
                        t_max = t;
                        let p = o + d * t;
                        let n = (p - DVec3::from_array(s.center)) / s.radius;
                        best = Some(Hit {
                            t,
                            p,
                            n_geo: n,
                            n_shade: n,
                            object: i,
                            tri: 0,
                            b1: 0.0,
                            b2: 0.0,
                        });
                    }
                }
                Shape::Mesh { mesh, bvh } => {
                    let ray = Ray {
                        origin: Vec3A::from(o.as_vec3()),
                        dir: Vec3A::from(d.as_vec3()),
                        t_max: t_max.min(f32::MAX as f64) as f32,
                    };
                    if let Some(TriHit { t, tri, b1, b2 }) = bvh.closest(&ray) {
                        let t = t as f64;
                        if t < t_max {
                            t_max = t;
                            let [a, b, c] = mesh.indices[tri as usize];
                            let [pa, pb, pc] = mesh.triangle(tri as usize);
                            let ng = (pb - pa).cross(pc - pa).normalize_or_zero().as_dvec3();
                            let na = Vec3A::from(mesh.normals[a as usize]);
                            let nb = Vec3A::from(mesh.normals[b as usize]);
                            let nc = Vec3A::from(mesh.normals[c as usize]);
                            let ns = (na * (1.0 - b1 - b2) + nb * b1 + nc * b2)
                                .normalize_or(Vec3A::from(ng.as_vec3()))
                                .as_dvec3();
                            // The hit point from barycentrics (more precise than o + t d).
                            let p = (pa * (1.0 - b1 - b2) + pb * b1 + pc * b2).as_dvec3();
                            best = Some(Hit {
                                t,
                                p,
                                n_geo: ng,
                                n_shade: ns,
                                object: i,
                                tri,
                                b1,
                                b2,
                            });
                        }
                    }
                }
            }
        }
        best
    }

    /// True when the segment from `o` along unit `d` (to infinity) is blocked.
    pub fn occluded(&self, o: DVec3, d: DVec3) -> bool {
        for obj in &self.objects {
            match &obj.shape {
                Shape::Sphere(s) => {
                    if hit_sphere(s, o, d, f64::INFINITY).is_some() {
                        return true;
                    }
                }
                Shape::Mesh { bvh, .. } => {
                    let ray = Ray {
                        origin: Vec3A::from(o.as_vec3()),
                        dir: Vec3A::from(d.as_vec3()),
                        t_max: f32::MAX,
                    };
                    if bvh.any_hit(&ray) {
                        return true;
                    }
                }
            }
        }
        false
    }
}
