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

/// A GLB's first chunk (its JSON), after checking that the declared length fits the file
/// and holds the header and every chunk.
fn glb_json_chunk<'a>(path: &Path, bytes: &'a [u8]) -> Result<&'a [u8]> {
    if bytes.len() < 12 {
        return Err(Error::decode(path, "GLB header truncated"));
    }
    let size = bytes.len() as u64;
    let declared = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes")) as u64;
    if declared > size {
        return Err(Error::decode(
            path,
            format!("GLB header declares {declared} bytes but the file has {size}"),
        ));
    }
    if declared < 20 {
        return Err(Error::decode(
            path,
            format!("GLB header declares {declared} bytes, less than a header and one chunk"),
        ));
    }
    let body = &bytes[12..declared as usize];
    let mut at = 0usize;
    let mut first = None;
    while at < body.len() {
        if body.len() - at < 8 {
            return Err(Error::decode(path, "GLB chunk header truncated"));
        }
        let len = u32::from_le_bytes(body[at..at + 4].try_into().expect("4 bytes")) as usize;
        if len > body.len() - at - 8 {
            return Err(Error::decode(
                path,
                format!(
                    "GLB chunk at byte {} declares {len} bytes past the file's declared end",
                    at + 12
                ),
            ));
        }
        first.get_or_insert(&body[at + 8..at + 8 + len]);
        at += 8 + len;
    }
    Ok(first.unwrap_or(&[]))
}

/// Checks what the gltf crate (1.4) trusts without checking, before it sees the file
/// (each found by fuzzing): a GLB's declared length must fit the file and hold its
/// header and chunks (a length below the header made it allocate 4 GB), and every
/// primitive's POSITION and NORMAL must name an existing VEC3 float accessor and its
/// indices an unsigned SCALAR one (its validation and readers index and match on them
/// unchecked and panic).
fn check_gltf_structure(path: &Path) -> Result<()> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let json: &[u8] = if bytes.len() >= 4 && &bytes[..4] == b"glTF" {
        glb_json_chunk(path, &bytes)?
    } else {
        &bytes
    };
    // JSON the gltf crate cannot parse gets its own error from it. It reads strings with
    // invalid UTF-8 in keys it ignores, so the check reads them lossily.
    let doc = match serde_json::from_slice::<serde_json::Value>(json) {
        Ok(d) => d,
        Err(_) => match serde_json::from_str(&String::from_utf8_lossy(json)) {
            Ok(d) => d,
            Err(_) => return Ok(()),
        },
    };
    // The accessors glint reads, as the spec requires them (the crate's readers assume
    // it: a float index accessor hit its `unreachable!`).
    let accessors = doc["accessors"].as_array().cloned().unwrap_or_default();
    let check = |what: String, index: &serde_json::Value, types: &[&str], components: &[u64]| {
        let Some(i) = index.as_u64() else {
            return Err(Error::decode(
                path,
                format!("{what} is not an accessor index"),
            ));
        };
        let Some(a) = accessors.get(i as usize) else {
            return Err(Error::decode(
                path,
                format!(
                    "{what} names accessor {i}, but there are {}",
                    accessors.len()
                ),
            ));
        };
        let ty = a["type"].as_str().unwrap_or("");
        let component = a["componentType"].as_u64().unwrap_or(0);
        if !types.contains(&ty) || !components.contains(&component) {
            return Err(Error::decode(
                path,
                format!(
                    "{what}: accessor {i} is {ty} of component type {component}, not {} of {components:?}",
                    types.join("/")
                ),
            ));
        }
        Ok(())
    };
    for (mi, mesh) in doc["meshes"].as_array().into_iter().flatten().enumerate() {
        for (pi, prim) in mesh["primitives"]
            .as_array()
            .into_iter()
            .flatten()
            .enumerate()
        {
            let at = format!("meshes[{mi}].primitives[{pi}]");
            for name in ["POSITION", "NORMAL"] {
                let index = &prim["attributes"][name];
                if !index.is_null() {
                    check(format!("{at}.attributes.{name}"), index, &["VEC3"], &[5126])?;
                }
            }
            if !prim["indices"].is_null() {
                let what = format!("{at}.indices");
                check(what, &prim["indices"], &["SCALAR"], &[5121, 5123, 5125])?;
            }
        }
    }
    Ok(())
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
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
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

/// Loads every triangle primitive of a glTF 2.0 / GLB file, each transformed by its node's
/// world matrix (normals by the inverse transpose), into one mesh. Primitives without
/// normals get angle-weighted ones; non-triangle primitives are skipped.
pub fn load_gltf(path: &Path) -> Result<Mesh> {
    check_gltf_structure(path)?;
    let (doc, buffers, _) =
        gltf::import(path).map_err(|e| Error::decode(path, format!("invalid glTF: {e}")))?;
    let mut gather = GltfGather {
        buffers: &buffers,
        mesh: Mesh::default(),
        missing_normals: false,
    };
    // The default scene's root nodes, else the first scene's, else every node.
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(s) => s.nodes().collect(),
        None => doc.nodes().collect(),
    };
    for n in roots {
        gather
            .visit(n, glam::Mat4::IDENTITY, 0)
            .map_err(|e| Error::decode(path, e))?;
    }
    let GltfGather {
        mut mesh,
        missing_normals,
        ..
    } = gather;
    if mesh.indices.is_empty() {
        return Err(Error::decode(path, "glTF file has no triangle primitives"));
    }
    mesh.validate(&path.display().to_string())?;
    if missing_normals {
        mesh.normals = mesh.angle_weighted_normals();
    }
    Ok(mesh)
}

/// Deepest glTF node hierarchy followed (a node graph with a cycle would recurse forever).
const GLTF_MAX_DEPTH: usize = 256;

/// The triangles of a glTF node tree gathered into one world-space mesh.
struct GltfGather<'a> {
    buffers: &'a [gltf::buffer::Data],
    mesh: Mesh,
    /// A primitive had no normal per position (the mesh gets angle-weighted ones).
    missing_normals: bool,
}

impl GltfGather<'_> {
    /// Adds `node`'s primitives (under the parent's world matrix `parent`) and its
    /// children's.
    fn visit(
        &mut self,
        node: gltf::Node,
        parent: glam::Mat4,
        depth: usize,
    ) -> std::result::Result<(), String> {
        if depth > GLTF_MAX_DEPTH {
            return Err(format!(
                "node hierarchy deeper than {GLTF_MAX_DEPTH} levels (a cycle?)"
            ));
        }
        let world = parent * glam::Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(m) = node.mesh() {
            for prim in m.primitives() {
                if prim.mode() == gltf::mesh::Mode::Triangles {
                    self.add_primitive(&prim, world);
                }
            }
        }
        for c in node.children() {
            self.visit(c, world, depth + 1)?;
        }
        Ok(())
    }

    /// Appends one triangle primitive, transformed by `world` (normals by its inverse
    /// transpose; the winding flipped where `world` mirrors).
    fn add_primitive(&mut self, prim: &gltf::Primitive, world: glam::Mat4) {
        let buffers = self.buffers;
        let reader = prim.reader(|b| Some(&buffers[b.index()]));
        let Some(pos) = reader.read_positions() else {
            return;
        };
        let mesh = &mut self.mesh;
        let base = mesh.positions.len() as u32;
        let pos: Vec<[f32; 3]> = pos.collect();
        let count = pos.len();
        for p in &pos {
            mesh.positions
                .push(world.transform_point3(glam::Vec3::from(*p)).to_array());
        }
        // Normals count as missing unless there is one per position.
        let normals: Vec<[f32; 3]> = reader
            .read_normals()
            .map(|n| n.collect())
            .unwrap_or_default();
        if normals.len() == count {
            let nmat = glam::Mat3::from_mat4(world).inverse().transpose();
            for n in normals {
                mesh.normals.push(
                    (nmat * glam::Vec3::from(n))
                        .normalize_or(glam::Vec3::Y)
                        .to_array(),
                );
            }
        } else {
            self.missing_normals = true;
            mesh.normals
                .extend(std::iter::repeat_n([0.0, 1.0, 0.0], count));
        }
        let idx: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..count as u32).collect(),
        };
        let flip = world.determinant() < 0.0;
        for t in idx.chunks_exact(3) {
            let t = if flip {
                [t[0], t[2], t[1]]
            } else {
                [t[0], t[1], t[2]]
            };
            mesh.indices.push([base + t[0], base + t[1], base + t[2]]);
        }
    }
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
