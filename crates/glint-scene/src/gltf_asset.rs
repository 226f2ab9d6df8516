//! glTF 2.0 / GLB assets: the default scene's node hierarchy with every triangle primitive
//! and its material, the textures those materials name (decoded from PNG/JPEG, embedded,
//! data URIs or files beside the asset), and the cameras. World space; +Y up, as glTF.
//!
//! Primitives are gathered per material into one world-space [`Mesh`] each (a
//! [`GltfPart`]), so every renderer sees an object per material. Positions are transformed
//! by the node's world matrix, normals by its inverse transpose, tangents by its linear
//! part (w flipped with the winding where the matrix mirrors). Primitives without normals
//! get angle-weighted ones; a normal-mapped primitive without TANGENT gets MikkTSpace
//! tangents (bevy_mikktspace, the reference algorithm's port), computed on its own
//! vertices, un-indexed.
//!
//! Errors name the file and the glTF path (`materials[3].normalTexture`); extensions the
//! file requires and glint does not read are an error naming them, extensions it only
//! uses are a warning.

use crate::camera::{Camera, Projection};
use crate::light::{PunctualKind, PunctualLight};
use crate::material::{AlphaMode, GltfMaterial, TextureSlot};
use crate::mesh::Mesh;
use crate::texture::{Sampler, Texture, Wrap};
use crate::{Error, Result};
use glam::{DVec3, Mat4};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// Extensions glint reads (all others in `extensionsRequired` refuse the file).
pub const SUPPORTED_EXTENSIONS: &[&str] =
    &["KHR_materials_emissive_strength", "KHR_lights_punctual"];

/// Deepest node hierarchy followed (a node graph with a cycle would recurse forever).
const MAX_DEPTH: usize = 256;

/// The triangles of one material, world space.
#[derive(Clone, Debug)]
pub struct GltfPart {
    /// The geometry (with TEXCOORD_0/1, COLOR_0 and tangents where the file has them).
    pub mesh: Mesh,
    /// Its material (the default material where primitives name none).
    pub material: Arc<GltfMaterial>,
}

impl GltfPart {
    /// The part as a scene object: its mesh, its factors' BRDF and its glTF material.
    pub fn into_object(self) -> crate::object::Object {
        crate::object::Object {
            shape: crate::object::Shape::Mesh {
                mesh: Arc::new(self.mesh),
            },
            material: self.material.factors(),
            gltf: Some(self.material),
        }
    }
}

/// True for paths ending in .gltf or .glb (any case).
pub fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// A camera of the file with its node's world placement.
#[derive(Clone, Copy, Debug)]
pub struct GltfCamera {
    /// Index in `cameras`.
    pub index: usize,
    /// Eye position, world.
    pub origin: DVec3,
    /// Unit view direction (the node's −Z).
    pub forward: DVec3,
    /// Unit up (the node's +Y).
    pub up: DVec3,
    /// The projection.
    pub projection: GltfProjection,
}

/// glTF camera projections.
#[derive(Clone, Copy, Debug)]
pub enum GltfProjection {
    /// `perspective`: vertical field of view in radians, in (0, π).
    Perspective {
        /// `yfov`.
        yfov: f64,
    },
    /// `orthographic`: half extents.
    Orthographic {
        /// `xmag`.
        xmag: f64,
        /// `ymag`.
        ymag: f64,
    },
}

impl GltfCamera {
    /// The glint camera rendering `width`×`height` pixels: the file's vertical field of
    /// view (or vertical half extent) kept, the horizontal one from the image's aspect
    /// (the file's `aspectRatio` describes the viewport it was authored for).
    pub fn camera(&self, width: usize, height: usize) -> Camera {
        let aspect = width.max(1) as f64 / height.max(1) as f64;
        let kind = match self.projection {
            GltfProjection::Perspective { yfov } => Projection::Perspective {
                fov_deg: (2.0 * ((0.5 * yfov).tan() * aspect).atan()).to_degrees(),
            },
            GltfProjection::Orthographic { ymag, .. } => Projection::Orthographic {
                half_width: ymag.abs() * aspect,
            },
        };
        Camera::look_at(
            self.origin,
            self.origin + self.forward,
            self.up,
            kind,
            width,
            height,
        )
    }
}

/// A loaded asset.
#[derive(Clone, Debug)]
pub struct GltfAsset {
    /// One part per material used, in order of first use.
    pub parts: Vec<GltfPart>,
    /// The cameras instanced by nodes of the scene, in node order.
    pub cameras: Vec<GltfCamera>,
    /// The KHR_lights_punctual lights instanced by nodes of the scene, in node order.
    pub lights: Vec<PunctualLight>,
    /// Problems that did not stop loading (extensions used but not read).
    pub warnings: Vec<String>,
}

/// What to read besides geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GltfContent {
    /// Triangles only (materials not read, textures not decoded).
    Geometry,
    /// Triangles, materials with their textures, cameras.
    Everything,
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

/// Component types: float, and the normalized unsigned byte and short.
const FLOAT: &[u64] = &[5126];
const FLOAT_OR_UNORM: &[u64] = &[5126, 5121, 5123];

/// Checks what the gltf crate (1.4) trusts without checking, before it sees the file
/// (each found by fuzzing or by the bad inputs): a GLB's declared length must fit
/// the file and hold its header and chunks (a length below the header made it allocate
/// 4 GB); every primitive attribute glint reads must name an existing accessor of the
/// type the specification gives it, and its indices an unsigned SCALAR one (the crate's
/// readers match on them unchecked and panic); cameras must have a positive aspect and a
/// yfov in (0, π); and every extension in `extensionsRequired` must be one glint reads.
/// Returns the JSON's `extensionsUsed` that glint does not read.
fn check_structure(path: &Path, bytes: &[u8]) -> Result<Vec<String>> {
    let json: &[u8] = if bytes.len() >= 4 && &bytes[..4] == b"glTF" {
        glb_json_chunk(path, bytes)?
    } else {
        bytes
    };
    // JSON the gltf crate cannot parse gets its own error from it. It reads strings with
    // invalid UTF-8 in keys it ignores, so the check reads them lossily.
    let doc = match serde_json::from_slice::<serde_json::Value>(json) {
        Ok(d) => d,
        Err(_) => match serde_json::from_str(&String::from_utf8_lossy(json)) {
            Ok(d) => d,
            Err(_) => return Ok(Vec::new()),
        },
    };
    let fail = |m: String| Error::decode(path, m);
    for (i, e) in doc["extensionsRequired"]
        .as_array()
        .into_iter()
        .flatten()
        .enumerate()
    {
        let name = e.as_str().unwrap_or("?");
        if !SUPPORTED_EXTENSIONS.contains(&name) {
            return Err(fail(format!(
                "extensionsRequired[{i}]: the file requires {name}, which glint does not read (it reads {})",
                SUPPORTED_EXTENSIONS.join(", ")
            )));
        }
    }
    let unread: Vec<String> = doc["extensionsUsed"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|e| e.as_str())
        .filter(|n| !SUPPORTED_EXTENSIONS.contains(n))
        .map(str::to_string)
        .collect();
    let accessors = doc["accessors"].as_array().cloned().unwrap_or_default();
    let check = |what: String, index: &serde_json::Value, types: &[&str], components: &[u64]| {
        let Some(i) = index.as_u64() else {
            return Err(fail(format!("{what} is not an accessor index")));
        };
        let Some(a) = accessors.get(i as usize) else {
            return Err(fail(format!(
                "{what} names accessor {i}, but there are {}",
                accessors.len()
            )));
        };
        let ty = a["type"].as_str().unwrap_or("");
        let component = a["componentType"].as_u64().unwrap_or(0);
        if !types.contains(&ty) || !components.contains(&component) {
            return Err(fail(format!(
                "{what}: accessor {i} is {ty} of component type {component}, not {} of {components:?}",
                types.join("/")
            )));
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
            let attributes: [(&str, &[&str], &[u64]); 6] = [
                ("POSITION", &["VEC3"], FLOAT),
                ("NORMAL", &["VEC3"], FLOAT),
                ("TANGENT", &["VEC4"], FLOAT),
                ("TEXCOORD_0", &["VEC2"], FLOAT_OR_UNORM),
                ("TEXCOORD_1", &["VEC2"], FLOAT_OR_UNORM),
                ("COLOR_0", &["VEC3", "VEC4"], FLOAT_OR_UNORM),
            ];
            for (name, types, components) in attributes {
                let index = &prim["attributes"][name];
                if !index.is_null() {
                    check(format!("{at}.attributes.{name}"), index, types, components)?;
                }
            }
            if !prim["indices"].is_null() {
                let what = format!("{at}.indices");
                check(what, &prim["indices"], &["SCALAR"], &[5121, 5123, 5125])?;
            }
        }
    }
    let lights = doc["extensions"]["KHR_lights_punctual"]["lights"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    for (i, l) in lights.iter().enumerate() {
        let at = format!("extensions.KHR_lights_punctual.lights[{i}]");
        let ty = l["type"].as_str().unwrap_or("");
        if !["point", "spot", "directional"].contains(&ty) {
            return Err(fail(format!(
                "{at}.type '{ty}' is not point, spot or directional"
            )));
        }
        let intensity = l.get("intensity").map_or(Some(1.0), |v| v.as_f64());
        if !intensity.is_some_and(|v| v >= 0.0 && v.is_finite()) {
            return Err(fail(format!("{at}.intensity must be a number ≥ 0")));
        }
        if let Some(r) = l.get("range") {
            if !r.as_f64().is_some_and(|r| r > 0.0 && r.is_finite()) {
                return Err(fail(format!("{at}.range must be a number > 0")));
            }
        }
        if ty == "spot" {
            let s = &l["spot"];
            let inner = s.get("innerConeAngle").map_or(Some(0.0), |v| v.as_f64());
            let outer = s
                .get("outerConeAngle")
                .map_or(Some(std::f64::consts::FRAC_PI_4), |v| v.as_f64());
            let ok = match (inner, outer) {
                (Some(i), Some(o)) => i >= 0.0 && i < o && o <= std::f64::consts::FRAC_PI_2,
                _ => false,
            };
            if !ok {
                return Err(fail(format!(
                    "{at}.spot: cone angles must satisfy 0 ≤ innerConeAngle < outerConeAngle ≤ π/2"
                )));
            }
        }
    }
    for (i, n) in doc["nodes"].as_array().into_iter().flatten().enumerate() {
        let l = &n["extensions"]["KHR_lights_punctual"]["light"];
        if !l.is_null() && l.as_u64().is_none_or(|l| (l as usize) >= lights.len()) {
            return Err(fail(format!(
                "nodes[{i}].extensions.KHR_lights_punctual.light {l} names none of the {} lights",
                lights.len()
            )));
        }
    }
    for (i, c) in doc["cameras"].as_array().into_iter().flatten().enumerate() {
        let p = &c["perspective"];
        if p.is_object() {
            let yfov = p["yfov"].as_f64().unwrap_or(f64::NAN);
            if !(yfov > 0.0 && yfov < std::f64::consts::PI) {
                return Err(fail(format!(
                    "cameras[{i}].perspective.yfov = {yfov} is outside (0, π)"
                )));
            }
            if let Some(a) = p.get("aspectRatio") {
                let a = a.as_f64().unwrap_or(f64::NAN);
                if !(a > 0.0 && a.is_finite()) {
                    return Err(fail(format!(
                        "cameras[{i}].perspective.aspectRatio = {a} is not positive"
                    )));
                }
            }
        }
        let o = &c["orthographic"];
        if o.is_object() {
            for k in ["xmag", "ymag"] {
                let v = o[k].as_f64().unwrap_or(f64::NAN);
                if !(v != 0.0 && v.is_finite()) {
                    return Err(fail(format!(
                        "cameras[{i}].orthographic.{k} = {v} is not a non-zero number"
                    )));
                }
            }
        }
    }
    Ok(unread)
}

/// Decodes base64 text (standard alphabet, padding optional, ASCII whitespace skipped).
fn base64_decode(text: &str) -> std::result::Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in text.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => return Err(format!("byte {i} ('{}') is not base64", c as char)),
        } as u32;
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

/// Percent-decoding of a relative URI's path.
fn percent_decode(uri: &str) -> String {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            if let Some(v) = uri
                .get(i + 1..i + 3)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
            {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The encoded bytes of image `image` (a buffer view, a data URI or a file beside the
/// asset).
fn image_bytes(
    path: &Path,
    image: &gltf::Image,
    buffers: &[gltf::buffer::Data],
) -> Result<Vec<u8>> {
    let at = format!("images[{}]", image.index());
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let data = buffers
                .get(view.buffer().index())
                .ok_or_else(|| Error::decode(path, format!("{at}: its buffer is missing")))?;
            let (start, len) = (view.offset(), view.length());
            data.get(start..start.saturating_add(len))
                .map(<[u8]>::to_vec)
                .ok_or_else(|| {
                    Error::decode(
                        path,
                        format!("{at}: buffer view {} runs past its buffer", view.index()),
                    )
                })
        }
        gltf::image::Source::Uri { uri, .. } => uri_bytes(path, &at, uri),
    }
}

/// The bytes a URI of the asset at `path` names: a base64 data URI, or a file beside the
/// asset (percent-decoded, read through `glint_core::files`); `at` names the referrer in
/// messages.
fn uri_bytes(path: &Path, at: &str, uri: &str) -> Result<Vec<u8>> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (meta, data) = rest
            .split_once(',')
            .ok_or_else(|| Error::decode(path, format!("{at}: data URI without a comma")))?;
        if !meta.ends_with(";base64") {
            return Err(Error::decode(
                path,
                format!("{at}: data URI is not base64 ('{meta}')"),
            ));
        }
        base64_decode(data)
            .map_err(|e| Error::decode(path, format!("{at}: data URI is not valid base64: {e}")))
    } else {
        let file = path
            .parent()
            .unwrap_or(Path::new("."))
            .join(percent_decode(uri));
        glint_core::files::read(&file)
            .map_err(|e| Error::decode(path, format!("{at}: cannot read {}: {e}", file.display())))
    }
}

/// The asset's buffers: the GLB's binary chunk, data URIs and files beside it (through
/// `glint_core::files`, so in-memory assets find theirs), each at least its declared
/// `byteLength` and padded to four bytes as the glTF loaders do.
fn import_buffers(
    path: &Path,
    document: &gltf::Document,
    mut blob: Option<Vec<u8>>,
) -> Result<Vec<gltf::buffer::Data>> {
    let mut out = Vec::new();
    for buffer in document.buffers() {
        let at = format!("buffers[{}]", buffer.index());
        let mut data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| Error::decode(path, format!("{at}: the GLB has no binary chunk")))?,
            gltf::buffer::Source::Uri(uri) => uri_bytes(path, &at, uri)?,
        };
        if data.len() < buffer.length() {
            return Err(Error::decode(
                path,
                format!(
                    "{at}: {} bytes where byteLength says {}",
                    data.len(),
                    buffer.length()
                ),
            ));
        }
        while data.len() % 4 != 0 {
            data.push(0);
        }
        out.push(gltf::buffer::Data(data));
    }
    Ok(out)
}

/// The glint sampler of a glTF sampler.
fn sampler_of(s: &gltf::texture::Sampler) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::ClampToEdge => Wrap::Clamp,
        WrappingMode::MirroredRepeat => Wrap::Mirror,
    };
    let (min_nearest, mipmaps, mip_linear) = match s.min_filter() {
        None => (false, true, true),
        Some(MinFilter::Nearest) => (true, false, false),
        Some(MinFilter::Linear) => (false, false, false),
        Some(MinFilter::NearestMipmapNearest) => (true, true, false),
        Some(MinFilter::LinearMipmapNearest) => (false, true, false),
        Some(MinFilter::NearestMipmapLinear) => (true, true, true),
        Some(MinFilter::LinearMipmapLinear) => (false, true, true),
    };
    Sampler {
        wrap_u: wrap(s.wrap_s()),
        wrap_v: wrap(s.wrap_t()),
        mag_nearest: s.mag_filter() == Some(MagFilter::Nearest),
        min_nearest,
        mipmaps,
        mip_linear,
    }
}

/// Materials and their textures, decoded once per texture.
struct MaterialReader<'a> {
    path: &'a Path,
    buffers: &'a [gltf::buffer::Data],
    textures: HashMap<usize, Arc<Texture>>,
    materials: HashMap<Option<usize>, Arc<GltfMaterial>>,
}

impl MaterialReader<'_> {
    fn slot(
        &mut self,
        info: gltf::texture::Texture,
        tex_coord: u32,
        at: String,
    ) -> Result<TextureSlot> {
        if tex_coord > 1 {
            return Err(Error::decode(
                self.path,
                format!("{at}.texCoord = {tex_coord}: glint reads TEXCOORD_0 and TEXCOORD_1"),
            ));
        }
        let index = info.index();
        if let Some(t) = self.textures.get(&index) {
            return Ok(TextureSlot {
                texture: t.clone(),
                tex_coord,
            });
        }
        let image = info.source();
        let label = format!("{at} (textures[{index}], images[{}])", image.index());
        let bytes = image_bytes(self.path, &image, self.buffers)
            .map_err(|e| Error::decode(self.path, format!("{at}: {}", strip(&e, self.path))))?;
        let texture = Arc::new(Texture::decode(
            &bytes,
            self.path,
            &label,
            sampler_of(&info.sampler()),
        )?);
        self.textures.insert(index, texture.clone());
        Ok(TextureSlot { texture, tex_coord })
    }

    fn material(&mut self, m: gltf::Material) -> Result<Arc<GltfMaterial>> {
        if let Some(done) = self.materials.get(&m.index()) {
            return Ok(done.clone());
        }
        let Some(index) = m.index() else {
            let d = Arc::new(GltfMaterial::default_material());
            self.materials.insert(None, d.clone());
            return Ok(d);
        };
        let at = format!("materials[{index}]");
        let pbr = m.pbr_metallic_roughness();
        let mut out = GltfMaterial::default_material();
        out.name = m.name().map_or_else(|| at.clone(), str::to_string);
        out.index = Some(index);
        out.base_color_factor = pbr.base_color_factor();
        out.metallic_factor = pbr.metallic_factor();
        out.roughness_factor = pbr.roughness_factor();
        let strength = m.emissive_strength().unwrap_or(1.0);
        out.emissive_factor = m.emissive_factor().map(|e| e * strength);
        for (name, v) in [
            ("pbrMetallicRoughness.metallicFactor", out.metallic_factor),
            ("pbrMetallicRoughness.roughnessFactor", out.roughness_factor),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(Error::decode(
                    self.path,
                    format!("{at}.{name} = {v} is outside [0, 1]"),
                ));
            }
        }
        if out
            .base_color_factor
            .iter()
            .any(|c| !(0.0..=1.0).contains(c))
        {
            return Err(Error::decode(
                self.path,
                format!(
                    "{at}.pbrMetallicRoughness.baseColorFactor {:?} is outside [0, 1]",
                    out.base_color_factor
                ),
            ));
        }
        if out
            .emissive_factor
            .iter()
            .any(|c| !(*c >= 0.0 && c.is_finite()))
        {
            return Err(Error::decode(
                self.path,
                format!(
                    "{at}.emissiveFactor {:?} is negative or not finite",
                    out.emissive_factor
                ),
            ));
        }
        if let Some(t) = pbr.base_color_texture() {
            let at = format!("{at}.pbrMetallicRoughness.baseColorTexture");
            out.base_color_texture = Some(self.slot(t.texture(), t.tex_coord(), at)?);
        }
        if let Some(t) = pbr.metallic_roughness_texture() {
            let at = format!("{at}.pbrMetallicRoughness.metallicRoughnessTexture");
            out.metallic_roughness_texture = Some(self.slot(t.texture(), t.tex_coord(), at)?);
        }
        if let Some(t) = m.normal_texture() {
            out.normal_scale = t.scale();
            let at = format!("{at}.normalTexture");
            out.normal_texture = Some(self.slot(t.texture(), t.tex_coord(), at)?);
        }
        if let Some(t) = m.occlusion_texture() {
            out.occlusion_strength = t.strength().clamp(0.0, 1.0);
            let at = format!("{at}.occlusionTexture");
            out.occlusion_texture = Some(self.slot(t.texture(), t.tex_coord(), at)?);
        }
        if let Some(t) = m.emissive_texture() {
            let at = format!("{at}.emissiveTexture");
            out.emissive_texture = Some(self.slot(t.texture(), t.tex_coord(), at)?);
        }
        out.alpha_mode = match m.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => AlphaMode::Mask {
                cutoff: m.alpha_cutoff().unwrap_or(0.5),
            },
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        };
        out.double_sided = m.double_sided();
        let out = Arc::new(out);
        self.materials.insert(Some(index), out.clone());
        Ok(out)
    }
}

/// An error's message without the "path: " prefix its Display gives.
fn strip(e: &Error, path: &Path) -> String {
    let s = e.to_string();
    let p = format!("{}: ", path.display());
    s.strip_prefix(&p).map(str::to_string).unwrap_or(s)
}

/// The node walk: parts by material, cameras.
struct Gather<'a> {
    buffers: &'a [gltf::buffer::Data],
    content: GltfContent,
    materials: MaterialReader<'a>,
    /// Index into `parts` of each material's part.
    part_of: HashMap<Option<usize>, usize>,
    parts: Vec<GltfPart>,
    /// Per part: some primitive lacked normals.
    missing_normals: Vec<bool>,
    cameras: Vec<GltfCamera>,
    lights: Vec<PunctualLight>,
}

impl Gather<'_> {
    fn visit(&mut self, node: gltf::Node, parent: Mat4, depth: usize) -> Result<()> {
        if depth > MAX_DEPTH {
            return Err(Error::decode(
                self.materials.path,
                format!("node hierarchy deeper than {MAX_DEPTH} levels (a cycle?)"),
            ));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(m) = node.mesh() {
            for prim in m.primitives() {
                if prim.mode() == gltf::mesh::Mode::Triangles {
                    self.add_primitive(&prim, world, m.index())?;
                }
            }
        }
        if self.content == GltfContent::Everything {
            if let Some(c) = node.camera() {
                self.add_camera(&c, world);
            }
            if let Some(l) = node.light() {
                self.add_light(&l, world);
            }
        }
        for c in node.children() {
            self.visit(c, world, depth + 1)?;
        }
        Ok(())
    }

    fn add_light(&mut self, l: &gltf::khr_lights_punctual::Light, world: Mat4) {
        use gltf::khr_lights_punctual::Kind;
        let kind = match l.kind() {
            Kind::Point => PunctualKind::Point,
            Kind::Directional => PunctualKind::Directional,
            Kind::Spot {
                inner_cone_angle,
                outer_cone_angle,
            } => PunctualKind::Spot {
                inner_cone: inner_cone_angle as f64,
                outer_cone: outer_cone_angle as f64,
            },
        };
        let w = world.as_dmat4();
        let c = l.color();
        let i = l.intensity() as f64;
        self.lights.push(PunctualLight {
            name: l.name().map_or_else(
                || format!("KHR_lights_punctual.lights[{}]", l.index()),
                str::to_string,
            ),
            kind,
            intensity: [c[0] as f64 * i, c[1] as f64 * i, c[2] as f64 * i],
            range: l.range().map(|r| r as f64),
            position: w.transform_point3(DVec3::ZERO),
            direction: w.transform_vector3(-DVec3::Z).normalize_or(-DVec3::Z),
        });
    }

    fn add_camera(&mut self, c: &gltf::Camera, world: Mat4) {
        let projection = match c.projection() {
            gltf::camera::Projection::Perspective(p) => GltfProjection::Perspective {
                yfov: p.yfov() as f64,
            },
            gltf::camera::Projection::Orthographic(o) => GltfProjection::Orthographic {
                xmag: o.xmag() as f64,
                ymag: o.ymag() as f64,
            },
        };
        let w = world.as_dmat4();
        self.cameras.push(GltfCamera {
            index: c.index(),
            origin: w.transform_point3(DVec3::ZERO),
            forward: w.transform_vector3(-DVec3::Z).normalize_or(-DVec3::Z),
            up: w.transform_vector3(DVec3::Y).normalize_or(DVec3::Y),
            projection,
        });
    }

    /// Appends one triangle primitive to its material's part, transformed by `world`.
    fn add_primitive(&mut self, prim: &gltf::Primitive, world: Mat4, mesh: usize) -> Result<()> {
        let key = match self.content {
            GltfContent::Everything => prim.material().index(),
            GltfContent::Geometry => None,
        };
        let part = match self.part_of.get(&key) {
            Some(&p) => p,
            None => {
                let material = match self.content {
                    GltfContent::Everything => self.materials.material(prim.material())?,
                    GltfContent::Geometry => Arc::new(GltfMaterial::default_material()),
                };
                self.parts.push(GltfPart {
                    mesh: Mesh::default(),
                    material,
                });
                self.missing_normals.push(false);
                self.part_of.insert(key, self.parts.len() - 1);
                self.parts.len() - 1
            }
        };
        let buffers = self.buffers;
        let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let Some(pos) = reader.read_positions() else {
            return Ok(());
        };
        let pos: Vec<[f32; 3]> = pos.collect();
        let count = pos.len();
        let normals: Vec<[f32; 3]> = reader
            .read_normals()
            .map(|n| n.collect())
            .unwrap_or_default();
        let mut idx: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..count as u32).collect(),
        };
        idx.truncate(idx.len() / 3 * 3);
        if let Some(bad) = idx.iter().find(|&&i| i as usize >= count) {
            return Err(Error::decode(
                self.materials.path,
                format!(
                    "meshes[{mesh}].primitives[{}].indices: index {bad} but there are {count} vertices",
                    prim.index()
                ),
            ));
        }
        let everything = self.content == GltfContent::Everything;
        let uv = |set: u32| -> Vec<[f32; 2]> {
            reader
                .read_tex_coords(set)
                .filter(|_| everything)
                .map(|t| t.into_f32().collect())
                .filter(|v: &Vec<[f32; 2]>| v.len() == count)
                .unwrap_or_default()
        };
        let mut primitive = Mesh {
            uv0: uv(0),
            uv1: uv(1),
            colors: reader
                .read_colors(0)
                .filter(|_| everything)
                .map(|c| c.into_rgba_f32().collect())
                .filter(|v: &Vec<[f32; 4]>| v.len() == count)
                .unwrap_or_default(),
            tangents: reader
                .read_tangents()
                .filter(|_| everything)
                .map(|t| t.collect())
                .filter(|v: &Vec<[f32; 4]>| v.len() == count)
                .unwrap_or_default(),
            positions: pos,
            normals,
            indices: idx.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        };
        let has_normals = primitive.normals.len() == count;
        if let Some(slot) = &self.parts[part].material.normal_texture {
            let set = |m: &Mesh| if slot.tex_coord == 0 { &m.uv0 } else { &m.uv1 }.len();
            if primitive.tangents.is_empty() && has_normals && set(&primitive) == count {
                // Un-indexed, so that each corner keeps the tangent MikkTSpace gives it.
                primitive = primitive.unindexed();
                let uv = if slot.tex_coord == 0 {
                    &primitive.uv0
                } else {
                    &primitive.uv1
                };
                primitive.tangents =
                    mikktspace_tangents(&primitive.positions, &primitive.normals, uv);
            }
        }
        if !has_normals {
            self.missing_normals[part] = true;
            primitive.normals = vec![[0.0, 1.0, 0.0]; primitive.positions.len()];
        }
        primitive.transform(world);
        self.parts[part].mesh.append(primitive);
        Ok(())
    }
}

/// MikkTSpace tangents (xyz, w = handedness) of an un-indexed triangle list.
fn mikktspace_tangents(pos: &[[f32; 3]], normals: &[[f32; 3]], uv: &[[f32; 2]]) -> Vec<[f32; 4]> {
    struct Geometry<'a> {
        pos: &'a [[f32; 3]],
        normals: &'a [[f32; 3]],
        uv: &'a [[f32; 2]],
        out: Vec<[f32; 4]>,
    }
    impl bevy_mikktspace::Geometry for Geometry<'_> {
        fn num_faces(&self) -> usize {
            self.pos.len() / 3
        }
        fn num_vertices_of_face(&self, _face: usize) -> usize {
            3
        }
        fn position(&self, face: usize, vert: usize) -> [f32; 3] {
            self.pos[3 * face + vert]
        }
        fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
            self.normals[3 * face + vert]
        }
        fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
            self.uv[3 * face + vert]
        }
        fn set_tangent(
            &mut self,
            tangent_space: Option<bevy_mikktspace::TangentSpace>,
            face: usize,
            vert: usize,
        ) {
            if let Some(t) = tangent_space {
                // MikkTSpace's sign is for texture coordinates with v up; glTF's v runs
                // down the image and its normal maps' +Y points up it, so the sign is
                // negated (as three.js's GLTFLoader does: computeMikkTSpaceTangents with
                // negateSign).
                let [x, y, z, w] = t.tangent_encoded();
                self.out[3 * face + vert] = [x, y, z, -w];
            }
        }
    }
    let mut g = Geometry {
        pos,
        normals,
        uv,
        out: vec![[1.0, 0.0, 0.0, 1.0]; pos.len()],
    };
    // Degenerate input leaves the defaults (an error only for an empty mesh).
    let _ = bevy_mikktspace::generate_tangents(&mut g);
    g.out
}

/// Loads the asset at `path`: its default scene (else the first, else every root node).
pub fn load_gltf_asset(path: &Path, content: GltfContent) -> Result<GltfAsset> {
    let bytes = glint_core::files::read(path).map_err(|e| Error::io(path, e))?;
    let unread = check_structure(path, &bytes)?;
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(&bytes)
        .map_err(|e| Error::decode(path, format!("invalid glTF: {e}")))?;
    let buffers = import_buffers(path, &document, blob)?;
    let mut gather = Gather {
        buffers: &buffers,
        content,
        materials: MaterialReader {
            path,
            buffers: &buffers,
            textures: HashMap::new(),
            materials: HashMap::new(),
        },
        part_of: HashMap::new(),
        parts: Vec::new(),
        missing_normals: Vec::new(),
        cameras: Vec::new(),
        lights: Vec::new(),
    };
    let roots: Vec<gltf::Node> = match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(s) => s.nodes().collect(),
        None => {
            // Every node that is no other node's child.
            let children: std::collections::HashSet<usize> = document
                .nodes()
                .flat_map(|n| n.children().map(|c| c.index()).collect::<Vec<_>>())
                .collect();
            document
                .nodes()
                .filter(|n| !children.contains(&n.index()))
                .collect()
        }
    };
    for n in roots {
        gather.visit(n, Mat4::IDENTITY, 0)?;
    }
    let Gather {
        mut parts,
        missing_normals,
        cameras,
        lights,
        ..
    } = gather;
    parts.retain(|p| !p.mesh.indices.is_empty());
    if parts.is_empty() {
        return Err(Error::decode(path, "glTF file has no triangle primitives"));
    }
    for (p, missing) in parts.iter_mut().zip(missing_normals) {
        p.mesh.validate(&path.display().to_string())?;
        if missing {
            p.mesh.normals = p.mesh.angle_weighted_normals();
        }
    }
    let warnings = if unread.is_empty() || content == GltfContent::Geometry {
        Vec::new()
    } else {
        vec![format!(
            "{}: uses extensions glint does not read (rendered without them): {}",
            path.display(),
            unread.join(", ")
        )]
    };
    Ok(GltfAsset {
        parts,
        cameras,
        lights,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_standard_text_and_refuses_other_bytes() {
        assert_eq!(base64_decode("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(base64_decode("aGVsbG8").unwrap(), b"hello");
        assert!(base64_decode("aGV*bG8=").unwrap_err().contains("byte 3"));
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b.png"), "a b.png");
        assert_eq!(percent_decode("a%2"), "a%2");
    }
}
