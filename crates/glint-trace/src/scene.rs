//! The scene as the path tracer sees it: a glint-scene [`Scene`] with a BVH per mesh and
//! the environment as a sampled emitter ([`EnvLight`]); closest-hit and occlusion queries.

use crate::bvh::{Bvh, Ray, TriHit};
use crate::envlight::EnvLight;
use crate::Result;
use glam::{DVec3, Vec3A};
use glint_scene::mesh::Sphere;
use glint_scene::scene::{Scene, Shape};

/// A scene with its acceleration structures and its sampled environment.
pub struct TraceScene<'a> {
    /// The description.
    pub scene: &'a Scene,
    /// The environment emitter (rotation applied, importance-sampling tables).
    pub env: EnvLight,
    /// One BVH per mesh object (None for spheres), by object index.
    bvhs: Vec<Option<Bvh>>,
}

/// A surface hit.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Distance along the ray.
    pub t: f64,
    /// Hit point, world.
    pub p: DVec3,
    /// Geometric normal, unit, outward.
    pub n_geo: DVec3,
    /// Shading normal, unit (interpolated for meshes).
    pub n_shade: DVec3,
    /// Index of the object hit.
    pub object: usize,
    /// Triangle and barycentrics (b1, b2) of corners 1 and 2, for mesh hits.
    pub tri: u32,
    /// Barycentric of corner 1.
    pub b1: f32,
    /// Barycentric of corner 2.
    pub b2: f32,
}

/// Robust quadratic for a ray–sphere hit with t in (ε, t_max), ε = 10⁻⁹ (1 + radius).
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

impl<'a> TraceScene<'a> {
    /// The acceleration structures and the environment light of `scene`: one BVH per
    /// mesh, the environment's sampling distribution.
    pub fn new(scene: &'a Scene) -> Result<TraceScene<'a>> {
        let env = EnvLight::new(&scene.environment)?;
        let bvhs = scene
            .objects
            .iter()
            .map(|o| match &o.shape {
                Shape::Mesh { mesh } => Some(Bvh::build(mesh)),
                Shape::Sphere(_) => None,
            })
            .collect();
        Ok(TraceScene { scene, env, bvhs })
    }

    /// The BVH of object `i`, when it is a mesh.
    pub fn bvh(&self, i: usize) -> Option<&Bvh> {
        self.bvhs[i].as_ref()
    }

    /// Closest hit along (o, d) with d unit.
    pub fn intersect(&self, o: DVec3, d: DVec3) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut t_max = f64::INFINITY;
        for (i, obj) in self.scene.objects.iter().enumerate() {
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
                Shape::Mesh { mesh } => {
                    let bvh = self.bvhs[i].as_ref().expect("meshes have a BVH");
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
        for (i, obj) in self.scene.objects.iter().enumerate() {
            match &obj.shape {
                Shape::Sphere(s) => {
                    if hit_sphere(s, o, d, f64::INFINITY).is_some() {
                        return true;
                    }
                }
                Shape::Mesh { .. } => {
                    let bvh = self.bvhs[i].as_ref().expect("meshes have a BVH");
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
