//! Triangle meshes: the in-memory [`Mesh`] type, OBJ loading (tobj), angle-weighted
//! smooth normals, and analytic spheres.
//!
//! A `Mesh` holds world-space positions, one unit shading normal per vertex (interpolated
//! across each triangle), and triangles as vertex-index triples, counter-clockwise seen
//! from outside. Units are those of the file; +Y up.

use crate::{Error, Result};
use glam::Vec3A;
use std::path::Path;

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions, world space.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub indices: Vec<[u32; 3]>,
    /// Texture coordinates TEXCOORD_0, one per position, or empty.
    pub uv0: Vec<[f32; 2]>,
    /// Texture coordinates TEXCOORD_1, one per position, or empty.
    pub uv1: Vec<[f32; 2]>,
    /// Unit tangents (xyz, world space) with the bitangent's sign in w (glTF: B =
    /// w·(N × T)), one per position, or empty.
    pub tangents: Vec<[f32; 4]>,
    /// Vertex colours COLOR_0 (linear RGBA), one per position, or empty.
    pub colors: Vec<[f32; 4]>,
}

/// An analytic sphere.
#[derive(Clone, Copy, Debug)]
pub struct Sphere {
    /// Centre, world space.
    pub center: [f64; 3],
    /// Radius, scene units (> 0).
    pub radius: f64,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The corners of triangle `t`.
    #[inline]
    pub fn triangle(&self, t: usize) -> [Vec3A; 3] {
        let [a, b, c] = self.indices[t];
        [
            Vec3A::from(self.positions[a as usize]),
            Vec3A::from(self.positions[b as usize]),
            Vec3A::from(self.positions[c as usize]),
        ]
    }

    /// Appends `other`'s triangles (its indices offset), keeping every per-vertex list
    /// per vertex (absent attributes filled with the glTF defaults where the other mesh
    /// has them).
    pub fn append(&mut self, other: Mesh) {
        let (n, m) = (self.positions.len(), other.positions.len());
        fn join<T: Copy>(a: &mut Vec<T>, b: Vec<T>, n: usize, m: usize, default: T) {
            if a.is_empty() && b.is_empty() {
                return;
            }
            a.resize(n, default);
            if b.is_empty() {
                a.extend(std::iter::repeat_n(default, m));
            } else {
                a.extend(b);
            }
        }
        join(&mut self.uv0, other.uv0, n, m, [0.0; 2]);
        join(&mut self.uv1, other.uv1, n, m, [0.0; 2]);
        join(
            &mut self.tangents,
            other.tangents,
            n,
            m,
            [1.0, 0.0, 0.0, 1.0],
        );
        join(&mut self.colors, other.colors, n, m, [1.0; 4]);
        self.positions.extend(other.positions);
        self.normals.extend(other.normals);
        let base = n as u32;
        self.indices
            .extend(other.indices.iter().map(|t| t.map(|i| i + base)));
    }

    /// The mesh with a vertex per triangle corner (every per-vertex list expanded by the
    /// indices), triangles 0, 1, 2, then 3, 4, 5, ….
    pub fn unindexed(&self) -> Mesh {
        fn corners<T: Copy>(v: &[T], indices: &[[u32; 3]]) -> Vec<T> {
            if v.is_empty() {
                return Vec::new();
            }
            indices.iter().flatten().map(|&i| v[i as usize]).collect()
        }
        let n = 3 * self.indices.len() as u32;
        Mesh {
            positions: corners(&self.positions, &self.indices),
            normals: corners(&self.normals, &self.indices),
            uv0: corners(&self.uv0, &self.indices),
            uv1: corners(&self.uv1, &self.indices),
            tangents: corners(&self.tangents, &self.indices),
            colors: corners(&self.colors, &self.indices),
            indices: (0..n).step_by(3).map(|i| [i, i + 1, i + 2]).collect(),
        }
    }

    /// The mesh moved by `world`: positions transformed, normals by the inverse transpose
    /// of its linear part (unit), tangents by the linear part (unit, the sign kept), and
    /// where `world` mirrors the winding and the tangents' signs flipped.
    pub fn transform(&mut self, world: glam::Mat4) {
        use glam::{Mat3, Vec3, Vec4};
        let linear = Mat3::from_mat4(world);
        let nmat = linear.inverse().transpose();
        let flip = world.determinant() < 0.0;
        for p in &mut self.positions {
            *p = world.transform_point3(Vec3::from(*p)).to_array();
        }
        for n in &mut self.normals {
            *n = (nmat * Vec3::from(*n)).normalize_or(Vec3::Y).to_array();
        }
        for t in &mut self.tangents {
            let v = (linear * Vec3::new(t[0], t[1], t[2])).normalize_or(Vec3::X);
            let w = if flip { -t[3] } else { t[3] };
            *t = Vec4::new(v.x, v.y, v.z, w.signum()).to_array();
        }
        if flip {
            for t in &mut self.indices {
                *t = [t[0], t[2], t[1]];
            }
        }
    }

    /// Angle-weighted vertex normals (each face normal weighted by its corner angle).
    pub fn angle_weighted_normals(&self) -> Vec<[f32; 3]> {
        let mut acc = vec![Vec3A::ZERO; self.positions.len()];
        for t in 0..self.indices.len() {
            let p = self.triangle(t);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            if n.length_squared() == 0.0 {
                continue;
            }
            let n = n.normalize();
            for k in 0..3 {
                let e1 = (p[(k + 1) % 3] - p[k]).normalize_or_zero();
                let e2 = (p[(k + 2) % 3] - p[k]).normalize_or_zero();
                let angle = e1.dot(e2).clamp(-1.0, 1.0).acos();
                acc[self.indices[t][k] as usize] += n * angle;
            }
        }
        acc.iter()
            .map(|v| v.normalize_or(Vec3A::Y).to_array())
            .collect()
    }

    /// Checks indices, finiteness and that there are triangles; `name` labels messages.
    pub fn validate(&self, name: &str) -> Result<()> {
        if self.indices.is_empty() {
            return Err(Error::Invalid(format!("{name}: mesh has no faces")));
        }
        let n = self.positions.len() as u32;
        for (t, tri) in self.indices.iter().enumerate() {
            if let Some(bad) = tri.iter().find(|i| **i >= n) {
                return Err(Error::Invalid(format!(
                    "{name}: face {} uses vertex index {} but there are {n} vertices",
                    t + 1,
                    bad + 1
                )));
            }
        }
        if let Some(i) = self
            .positions
            .iter()
            .position(|p| p.iter().any(|c| !c.is_finite()))
        {
            return Err(Error::Invalid(format!(
                "{name}: vertex {} has a NaN or infinite coordinate",
                i + 1
            )));
        }
        let area = |t: usize| {
            let [a, b, c] = self.triangle(t);
            (b - a).cross(c - a).length()
        };
        if !(0..self.triangle_count()).any(|t| area(t) > 0.0) {
            return Err(Error::Invalid(format!(
                "{name}: every one of its {} triangles is degenerate (zero area)",
                self.triangle_count()
            )));
        }
        Ok(())
    }
}

/// Indices out of range and non-finite coordinates, found on an OBJ's text with line
/// numbers (tobj would otherwise panic or accept them).
fn check_obj_text(path: &Path, text: &str) -> Result<()> {
    let nv = text
        .lines()
        .filter(|l| l.trim_start().starts_with("v "))
        .count();
    let nn = text
        .lines()
        .filter(|l| l.trim_start().starts_with("vn "))
        .count();
    for (ln, line) in text.lines().enumerate() {
        let l = line.trim_start();
        if let Some(rest) = l.strip_prefix("v ") {
            if rest
                .split_whitespace()
                .take(3)
                .any(|c| c.parse::<f32>().map(|v| !v.is_finite()).unwrap_or(true))
            {
                return Err(Error::decode(
                    path,
                    format!(
                        "line {}: vertex coordinate is NaN, infinite or not a number",
                        ln + 1
                    ),
                ));
            }
        } else if let Some(rest) = l.strip_prefix("f ") {
            for corner in rest.split_whitespace() {
                let mut parts = corner.split('/');
                let vi: i64 = parts.next().and_then(|s| s.parse().ok()).ok_or_else(|| {
                    Error::decode(path, format!("line {}: bad face corner '{corner}'", ln + 1))
                })?;
                let resolved = if vi < 0 { nv as i64 + vi + 1 } else { vi };
                if resolved < 1 || resolved > nv as i64 {
                    return Err(Error::decode(
                        path,
                        format!(
                            "line {}: face index {vi} out of range (1..={nv} vertices)",
                            ln + 1
                        ),
                    ));
                }
                if let Some(ni) = parts.nth(1).filter(|s| !s.is_empty()) {
                    let ni: i64 = ni.parse().map_err(|_| {
                        Error::decode(path, format!("line {}: bad normal index", ln + 1))
                    })?;
                    let r = if ni < 0 { nn as i64 + ni + 1 } else { ni };
                    if r < 1 || r > nn as i64 {
                        return Err(Error::decode(
                            path,
                            format!("line {}: normal index {ni} out of range (1..={nn})", ln + 1),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Loads an OBJ file: every object, triangulated, with its `vn` normals when every vertex
/// has one, else angle-weighted normals. Errors name the file and, where it can, the line.
pub fn load_obj(path: &Path) -> Result<Mesh> {
    let text = glint_core::files::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let name = path.display().to_string();
    check_obj_text(path, &text)?;
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) =
        tobj::load_obj_buf(&mut std::io::BufReader::new(text.as_bytes()), &opts, |_| {
            Err(tobj::LoadError::OpenFileFailed)
        })
        .map_err(|e| Error::decode(path, format!("invalid OBJ: {e}")))?;
    let mut mesh = Mesh::default();
    let mut all_normals = true;
    for m in &models {
        let base = mesh.positions.len() as u32;
        let p = &m.mesh.positions;
        for v in p.chunks_exact(3) {
            mesh.positions.push([v[0], v[1], v[2]]);
        }
        if m.mesh.normals.len() == p.len() {
            for v in m.mesh.normals.chunks_exact(3) {
                mesh.normals.push(
                    Vec3A::new(v[0], v[1], v[2])
                        .normalize_or(Vec3A::Y)
                        .to_array(),
                );
            }
        } else {
            all_normals = false;
        }
        for t in m.mesh.indices.chunks_exact(3) {
            mesh.indices.push([base + t[0], base + t[1], base + t[2]]);
        }
    }
    if mesh.indices.is_empty() {
        return Err(Error::decode(path, "OBJ has no faces"));
    }
    if !all_normals || mesh.normals.len() != mesh.positions.len() {
        mesh.normals = mesh.angle_weighted_normals();
    }
    mesh.validate(&name)?;
    Ok(mesh)
}

/// Loads every triangle primitive of a glTF 2.0 / GLB file's default scene, each
/// transformed by its node's world matrix, into one mesh (geometry only: materials and
/// textures are not read; [`crate::gltf_asset`] reads them).
pub fn load_gltf(path: &Path) -> Result<Mesh> {
    let asset = crate::gltf_asset::load_gltf_asset(path, crate::gltf_asset::GltfContent::Geometry)?;
    let mut parts = asset.parts.into_iter();
    let mut mesh = parts.next().expect("an asset has a part").mesh;
    for p in parts {
        mesh.append(p.mesh);
    }
    Ok(mesh)
}

/// Loads a mesh by extension: .obj, .gltf or .glb.
pub fn load_mesh(path: &Path) -> Result<Mesh> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("obj") => load_obj(path),
        Some("gltf") | Some("glb") => load_gltf(path),
        _ => Err(Error::Invalid(format!(
            "{}: unknown mesh format (use .obj, .gltf or .glb)",
            path.display()
        ))),
    }
}
