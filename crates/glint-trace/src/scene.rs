//! The scene as the path tracer sees it: a glint-scene [`Scene`] with a BVH per mesh and
//! the environment as a sampled emitter ([`EnvLight`]); closest-hit and occlusion queries.

use crate::bvh::{Bvh, Ray, TriHit};
use crate::envlight::EnvLight;
use crate::Result;
use glam::{DVec3, Vec3A};
use glint_scene::material::MaterialSample;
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
    /// Some object has a glTF material whose coverage can be below one (MASK, BLEND, or
    /// the back faces of a single-sided one).
    has_alpha: bool,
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

/// What a glTF material is at a mesh hit ([`TraceScene::gltf_at`]).
#[derive(Clone, Debug)]
pub struct GltfPoint {
    /// The material's values there (BRDF, coverage, emission, occlusion).
    pub sample: MaterialSample,
    /// The shading normal with the normal map applied (unit; the interpolated normal
    /// where there is no map), oriented as the interpolated normal.
    pub n_shade: DVec3,
}

/// Most surfaces of partial coverage one ray passes before it counts as stopped.
const MAX_PASSED_SURFACES: usize = 64;

/// A point just past the surface at `p` (normal `n`) along `d`.
#[inline]
fn past(p: DVec3, n: DVec3, d: DVec3) -> DVec3 {
    let eps = 1e-5 * (1.0 + p.abs().max_element());
    if d.dot(n) >= 0.0 {
        p + n * eps
    } else {
        p - n * eps
    }
}

/// The texture coordinates (TEXCOORD_0, _1; 0 where absent) and vertex colour (white
/// where absent) of mesh hit `h`, interpolated with its barycentrics.
fn surface_attributes(mesh: &glint_scene::mesh::Mesh, h: &Hit) -> ([[f32; 2]; 2], [f32; 4]) {
    let tri = mesh.indices[h.tri as usize];
    let uv = |set: &[[f32; 2]]| {
        if set.is_empty() {
            [0.0; 2]
        } else {
            lerp3(set, tri, h.b1, h.b2)
        }
    };
    let color = if mesh.colors.is_empty() {
        [1.0; 4]
    } else {
        lerp3(&mesh.colors, tri, h.b1, h.b2)
    };
    ([uv(&mesh.uv0), uv(&mesh.uv1)], color)
}

/// Barycentric interpolation of a per-vertex attribute of triangle `tri`.
#[inline]
fn lerp3<const N: usize>(v: &[[f32; N]], tri: [u32; 3], b1: f32, b2: f32) -> [f32; N] {
    let b0 = 1.0 - b1 - b2;
    let (a, b, c) = (v[tri[0] as usize], v[tri[1] as usize], v[tri[2] as usize]);
    std::array::from_fn(|k| a[k] * b0 + b[k] * b1 + c[k] * b2)
}

impl<'a> TraceScene<'a> {
    /// The glTF material of the object hit at `h`, evaluated there: the texture
    /// coordinates, vertex colour and tangent interpolated with the hit's barycentrics,
    /// the textures read (bilinear on the top level, as texture.rs places texels), the
    /// normal map applied in the frame (T orthogonalised against N, B = w·(N × T), N).
    /// None for objects without a glTF material.
    pub fn gltf_at(&self, h: &Hit) -> Option<GltfPoint> {
        let obj = &self.scene.objects[h.object];
        let gltf = obj.gltf.as_ref()?;
        let Shape::Mesh { mesh } = &obj.shape else {
            return None;
        };
        let tri = mesh.indices[h.tri as usize];
        let (b1, b2) = (h.b1, h.b2);
        let (uv, color) = surface_attributes(mesh, h);
        let sample = gltf.at(&uv, color);
        let n = h.n_shade;
        let n_shade = match (sample.normal_ts, mesh.tangents.is_empty()) {
            (Some(ts), false) => {
                let t4 = lerp3(&mesh.tangents, tri, b1, b2);
                let w = if mesh.tangents[tri[0] as usize][3] < 0.0 {
                    -1.0
                } else {
                    1.0
                };
                let t = DVec3::new(t4[0] as f64, t4[1] as f64, t4[2] as f64);
                let t = (t - n * n.dot(t)).normalize_or_zero();
                if t == DVec3::ZERO {
                    n
                } else {
                    let b = w * n.cross(t);
                    (t * ts[0] as f64 + b * ts[1] as f64 + n * ts[2] as f64).normalize_or(n)
                }
            }
            _ => n,
        };
        Some(GltfPoint { sample, n_shade })
    }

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
        let has_alpha = scene.objects.iter().any(|o| {
            o.gltf.as_ref().is_some_and(|g| {
                g.alpha_mode != glint_scene::material::AlphaMode::Opaque || !g.double_sided
            })
        });
        Ok(TraceScene {
            scene,
            env,
            bvhs,
            has_alpha,
        })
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

    /// Whether some surface can pass part of the light (a glTF MASK or BLEND material, a
    /// single-sided one's back faces): then [`TraceScene::transmittance`] differs from
    /// [`TraceScene::occluded`].
    pub fn has_partial_coverage(&self) -> bool {
        self.has_alpha
    }

    /// The coverage of the surface at `h`: its glTF material's alpha there (0 or 1 for
    /// MASK), 1 for every other object.
    pub fn coverage(&self, h: &Hit) -> f64 {
        let obj = &self.scene.objects[h.object];
        match (&obj.gltf, &obj.shape) {
            (Some(g), Shape::Mesh { mesh }) => {
                let (uv, color) = surface_attributes(mesh, h);
                g.coverage(&uv, color) as f64
            }
            _ => 1.0,
        }
    }

    /// The coverage of the surface at `h` met along unit `d`: 0 on the back face (d
    /// along the winding's normal) of a single-sided glTF material — glTF's back-face
    /// culling, for every ray — else [`TraceScene::coverage`].
    pub fn coverage_along(&self, h: &Hit, d: DVec3) -> f64 {
        let single_sided = self.scene.objects[h.object]
            .gltf
            .as_ref()
            .is_some_and(|g| !g.double_sided);
        if single_sided && d.dot(h.n_geo) > 0.0 {
            return 0.0;
        }
        self.coverage(h)
    }

    /// The closest surface along (o, d) that the ray does not pass: a surface of coverage
    /// a stops it with probability a (stochastic transparency; MASK's 0 or 1 exactly), or
    /// the ray continues from it. Draws from `rng` only at surfaces of partial coverage.
    pub fn intersect_covered(
        &self,
        o: DVec3,
        d: DVec3,
        rng: &mut crate::rng::Pcg32,
    ) -> Option<Hit> {
        let mut o = o;
        for _ in 0..MAX_PASSED_SURFACES {
            let h = self.intersect(o, d)?;
            if !self.has_alpha {
                return Some(h);
            }
            let a = self.coverage_along(&h, d);
            if a >= 1.0 || (a > 0.0 && rng.next_f64() < a) {
                return Some(h);
            }
            o = past(h.p, h.n_geo, d);
        }
        None
    }

    /// The fraction of light that reaches `o` from direction `d` (unit): 0 behind an
    /// opaque surface, else the product of (1 − coverage) of the surfaces in between.
    pub fn transmittance(&self, o: DVec3, d: DVec3) -> f64 {
        if !self.has_alpha {
            return if self.occluded(o, d) { 0.0 } else { 1.0 };
        }
        let mut o = o;
        let mut t = 1.0;
        for _ in 0..MAX_PASSED_SURFACES {
            let Some(h) = self.intersect(o, d) else {
                return t;
            };
            t *= 1.0 - self.coverage_along(&h, d);
            if t <= 0.0 {
                return 0.0;
            }
            o = past(h.p, h.n_geo, d);
        }
        0.0
    }

    /// The fraction of light from a point at distance `t_max` along unit `d` that reaches
    /// `o`: [`TraceScene::transmittance`] over the segment (surfaces beyond `t_max` do not
    /// block).
    pub fn transmittance_within(&self, o: DVec3, d: DVec3, t_max: f64) -> f64 {
        if t_max.is_infinite() {
            return self.transmittance(o, d);
        }
        let (mut o, mut left, mut t) = (o, t_max, 1.0);
        for _ in 0..MAX_PASSED_SURFACES {
            let Some(h) = self.intersect(o, d) else {
                return t;
            };
            if h.t >= left * (1.0 - 1e-7) {
                return t;
            }
            t *= 1.0 - self.coverage_along(&h, d);
            if t <= 0.0 {
                return 0.0;
            }
            left -= h.t;
            o = past(h.p, h.n_geo, d);
        }
        0.0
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
