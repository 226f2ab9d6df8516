//! Precomputed radiance transfer data (Sloan, Kautz & Snyder 2002; the paper's eq. 9–11):
//! per vertex a transfer vector T with E(x) ≈ Σ_i T_i(x) L_i for the lighting's SH
//! radiance coefficients L_i, so a diffuse surface of albedo ρ reflects (ρ/π) Σ T_i L_i.
//! The vectors, the parameters they were baked with and the .prt file format
//! (docs/prt-format.md); the bake itself is glint-trace's `prt::bake` (it needs a BVH).

use crate::{Error, Result};
use glint_core::sh::basis;
use std::path::Path;

/// Transfer modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// T = A_l Y_lm(n): the cosine lobe alone (analytic).
    Unshadowed = 0,
    /// Visibility V(ω)(n·ω) by ray casting.
    Shadowed = 1,
    /// Shadowed plus diffuse bounces between surfaces.
    Interreflected = 2,
}

impl Mode {
    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Unshadowed => "unshadowed",
            Mode::Shadowed => "shadowed",
            Mode::Interreflected => "interreflected",
        }
    }
}

/// PRT bake parameters.
#[derive(Clone, Copy, Debug)]
pub struct PrtParams {
    /// SH order, 2..=5.
    pub order: usize,
    /// Rays per vertex (shadowed and interreflected).
    pub rays: u32,
    /// Interreflection bounces.
    pub bounces: u32,
    /// Transfer mode.
    pub mode: Mode,
    /// Albedo for interreflection.
    pub albedo: f64,
}

/// Per-vertex transfer vectors: `data[v * n + i]`, n = (order+1)².
#[derive(Clone, Debug)]
pub struct Transfer {
    /// SH order of the vectors.
    pub order: usize,
    /// How they were baked.
    pub mode: Mode,
    /// Number of vertices.
    pub vertices: usize,
    /// Coefficients, vertex-major.
    pub data: Vec<f32>,
    /// The coloured light one bounce off the scene brings (glint-trace's
    /// `prt::bake_bounce`), if baked.
    pub bounce: Option<Bounce>,
}

/// Per-vertex coloured bounce transfer: at vertex x, the irradiance the scene's surfaces
/// (the mesh itself and every other object) send after one bounce of the lighting,
/// E_bounce,c(x) ≈ Σ_i B_ic(x) L_ic for channel c and the lighting's SH radiance
/// coefficients L (world frame, docs/conventions.md). It depends on the scene's geometry
/// and materials (the albedos that tint the bounce), not on the lighting; the real-time
/// renderer adds it to the shadowed transfer's Σ_i T_i L_i. `data[(v·n + i)·3 + c]`,
/// n = (order+1)² (the transfer's order).
#[derive(Clone, Debug, PartialEq)]
pub struct Bounce {
    /// Rays per vertex it was baked with.
    pub rays: u32,
    /// Coefficients, vertex-major, then coefficient, then channel.
    pub data: Vec<f32>,
}

impl Transfer {
    /// Coefficients of vertex `v`.
    pub fn vertex(&self, v: usize) -> &[f32] {
        let n = basis::num_coeffs(self.order);
        &self.data[v * n..(v + 1) * n]
    }
}

/// Per-vertex SH projection of the radiance a mesh sends to itself: at vertex x with
/// normal n, S_lm(x) = ∫ L_self(x, ω) max(n·ω, 0) Y_lm(ω) dω, where L_self(x, ω) is the
/// radiance leaving the mesh's first hit along ω back towards x, and zero along the
/// directions that escape to the environment. World frame, the environment map's
/// radiance units, the SH basis of docs/conventions.md; `data[(v·n + i)·3 + c]` for
/// coefficient i (n = (order+1)²) and channel c. It depends on the environment, its
/// rotation and the material (unlike [`Transfer`]); the real-time renderer reads it for
/// the specular lobe's occluded share (docs/realtime.md). Baked by glint-trace's
/// `prt::bake_self_radiance`.
#[derive(Clone, Debug)]
pub struct SelfRadiance {
    /// SH order.
    pub order: usize,
    /// Number of vertices.
    pub vertices: usize,
    /// Coefficients, vertex-major, then coefficient, then channel.
    pub data: Vec<f32>,
}

/// File magic of .prt files.
pub const MAGIC: &[u8; 8] = b"GLINTPRT";
/// Format version (2: the coloured bounce block; docs/prt-format.md).
pub const VERSION: u32 = 2;
/// Header size in bytes.
pub const HEADER_LEN: usize = 48;

/// Serialises transfer vectors (docs/prt-format.md): a 48-byte little-endian header —
/// magic "GLINTPRT", version u32, order u32, vertex count u32, mode u32 (0 unshadowed,
/// 1 shadowed, 2 interreflected), rays u32, bounces u32, albedo f32, coefficient count
/// u32, bounce channels u32 (0: no bounce block, 3: one), bounce rays u32 — then vertex
/// count × (order+1)² f32, vertex-major, then the [`Bounce`] block where there is one.
pub fn encode(t: &Transfer, p: &PrtParams) -> Vec<u8> {
    let bounce_len = t.bounce.as_ref().map_or(0, |b| b.data.len());
    let mut out = Vec::with_capacity(HEADER_LEN + (t.data.len() + bounce_len) * 4);
    out.extend_from_slice(MAGIC);
    for v in [
        VERSION,
        t.order as u32,
        t.vertices as u32,
        t.mode as u32,
        p.rays,
        p.bounces,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&(p.albedo as f32).to_le_bytes());
    out.extend_from_slice(&(basis::num_coeffs(t.order) as u32).to_le_bytes());
    let (channels, bounce_rays) = t.bounce.as_ref().map_or((0u32, 0u32), |b| (3, b.rays));
    out.extend_from_slice(&channels.to_le_bytes());
    out.extend_from_slice(&bounce_rays.to_le_bytes());
    for v in &t.data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    if let Some(b) = &t.bounce {
        for v in &b.data {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

/// Reads a .prt file.
pub fn decode(path: &Path, bytes: &[u8]) -> Result<Transfer> {
    if bytes.len() < 12 || &bytes[..8] != MAGIC {
        return Err(Error::decode(path, "not a glint PRT file (wrong magic)"));
    }
    let u = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    if u(8) == 1 {
        return Err(Error::decode(
            path,
            "PRT format version 1 (from a glint without the coloured bounce): bake it again with `glint prt`",
        ));
    }
    if u(8) != VERSION {
        return Err(Error::decode(
            path,
            format!(
                "unsupported PRT version {} (this glint reads {VERSION})",
                u(8)
            ),
        ));
    }
    if bytes.len() < HEADER_LEN {
        return Err(Error::decode(path, "PRT file shorter than its header"));
    }
    let (order, nv, mode, nc) = (u(12) as usize, u(16) as usize, u(20), u(36) as usize);
    if !(2..=5).contains(&order) || nc != basis::num_coeffs(order) {
        return Err(Error::decode(path, "bad PRT order"));
    }
    let mode = match mode {
        0 => Mode::Unshadowed,
        1 => Mode::Shadowed,
        2 => Mode::Interreflected,
        m => return Err(Error::decode(path, format!("bad PRT mode {m}"))),
    };
    let channels = u(40) as usize;
    if channels != 0 && channels != 3 {
        return Err(Error::decode(
            path,
            format!("bad PRT bounce channel count {channels} (0 or 3)"),
        ));
    }
    let floats = nv
        .checked_mul(nc * (1 + channels))
        .ok_or_else(|| Error::decode(path, "vertex count overflows"))?;
    let need = floats
        .checked_mul(4)
        .and_then(|b| b.checked_add(HEADER_LEN))
        .ok_or_else(|| Error::decode(path, "vertex count overflows"))?;
    if bytes.len() != need {
        return Err(Error::decode(
            path,
            format!("PRT file is {} bytes, header says {need}", bytes.len()),
        ));
    }
    let mut all: Vec<f32> = bytes[HEADER_LEN..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let bounce = (channels == 3).then(|| Bounce {
        rays: u(44),
        data: all.split_off(nv * nc),
    });
    Ok(Transfer {
        order,
        mode,
        vertices: nv,
        data: all,
        bounce,
    })
}

/// The transfer of an analytic sphere is baked at the normals of a latitude–longitude grid
/// of [`SPHERE_GRID_ROWS`] × [`SPHERE_GRID_COLUMNS`] points (row j at θ = π j/(rows − 1)
/// from +Y, column i at φ = 2π i/columns, the lat-long convention of docs/conventions.md:
/// n = (sin φ sin θ, cos θ, −cos φ sin θ)), point j·columns + i; a normal's transfer is the
/// bilinear blend of its four grid points ([`sphere_grid_weights`], φ wrapping).
pub const SPHERE_GRID_ROWS: usize = 17;
/// See [`SPHERE_GRID_ROWS`].
pub const SPHERE_GRID_COLUMNS: usize = 32;
/// Points of the sphere grid.
pub const SPHERE_GRID_POINTS: usize = SPHERE_GRID_ROWS * SPHERE_GRID_COLUMNS;

/// The unit normal of sphere-grid point (row j, column i).
pub fn sphere_grid_normal(j: usize, i: usize) -> [f32; 3] {
    let theta = std::f64::consts::PI * j as f64 / (SPHERE_GRID_ROWS - 1) as f64;
    let phi = 2.0 * std::f64::consts::PI * i as f64 / SPHERE_GRID_COLUMNS as f64;
    let (st, ct) = glint_core::portable::sin_cos(theta);
    let (sp, cp) = glint_core::portable::sin_cos(phi);
    [(sp * st) as f32, ct as f32, (-cp * st) as f32]
}

/// The four grid points (indices) and bilinear weights whose blend is the transfer at unit
/// normal `n` (render/sphere.wgsl's `sphere_grid_transfer` places them alike).
pub fn sphere_grid_weights(n: [f32; 3]) -> [(usize, f32); 4] {
    let y = n[1].clamp(-1.0, 1.0);
    let theta = y.acos();
    let mut phi = n[0].atan2(-n[2]);
    if phi < 0.0 {
        phi += 2.0 * std::f32::consts::PI;
    }
    let fy = theta / std::f32::consts::PI * (SPHERE_GRID_ROWS - 1) as f32;
    let fx = phi / (2.0 * std::f32::consts::PI) * SPHERE_GRID_COLUMNS as f32;
    let j0 = (fy.floor() as usize).min(SPHERE_GRID_ROWS - 2);
    let i0 = (fx.floor() as usize) % SPHERE_GRID_COLUMNS;
    let (ty, tx) = (
        (fy - j0 as f32).clamp(0.0, 1.0),
        (fx - fx.floor()).clamp(0.0, 1.0),
    );
    let i1 = (i0 + 1) % SPHERE_GRID_COLUMNS;
    let at = |j: usize, i: usize| j * SPHERE_GRID_COLUMNS + i;
    [
        (at(j0, i0), (1.0 - ty) * (1.0 - tx)),
        (at(j0, i1), (1.0 - ty) * tx),
        (at(j0 + 1, i0), ty * (1.0 - tx)),
        (at(j0 + 1, i1), ty * tx),
    ]
}

/// The sphere of centre `c` and radius `r` as the mesh of its grid points (positions on
/// the sphere, their normals, the grid's quads as triangles): what the PRT bakes trace
/// from, point for point the sphere's transfer.
pub fn sphere_grid_mesh(c: [f64; 3], r: f64) -> crate::mesh::Mesh {
    let mut positions = Vec::with_capacity(SPHERE_GRID_POINTS);
    let mut normals = Vec::with_capacity(SPHERE_GRID_POINTS);
    for j in 0..SPHERE_GRID_ROWS {
        for i in 0..SPHERE_GRID_COLUMNS {
            let n = sphere_grid_normal(j, i);
            positions.push([0, 1, 2].map(|k| (c[k] + r * n[k] as f64) as f32));
            normals.push(n);
        }
    }
    let mut indices = vec![];
    let at = |j: usize, i: usize| (j * SPHERE_GRID_COLUMNS + i % SPHERE_GRID_COLUMNS) as u32;
    for j in 0..SPHERE_GRID_ROWS - 1 {
        for i in 0..SPHERE_GRID_COLUMNS {
            indices.push([at(j, i), at(j + 1, i), at(j + 1, i + 1)]);
            indices.push([at(j, i), at(j + 1, i + 1), at(j, i + 1)]);
        }
    }
    crate::mesh::Mesh {
        positions,
        normals,
        indices,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> PrtParams {
        PrtParams {
            order: 2,
            rays: 16,
            bounces: 0,
            mode: Mode::Shadowed,
            albedo: 0.0,
        }
    }

    #[test]
    fn files_round_trip_with_and_without_the_bounce() {
        let data: Vec<f32> = (0..18).map(|i| i as f32 * 0.25 - 1.0).collect();
        let mut t = Transfer {
            order: 2,
            mode: Mode::Shadowed,
            vertices: 2,
            data,
            bounce: None,
        };
        let path = Path::new("t.prt");
        let plain = decode(path, &encode(&t, &params())).unwrap();
        assert_eq!((plain.data.clone(), plain.bounce), (t.data.clone(), None));
        t.bounce = Some(Bounce {
            rays: 64,
            data: (0..54).map(|i| i as f32 * 0.5).collect(),
        });
        let bytes = encode(&t, &params());
        assert_eq!(bytes.len(), HEADER_LEN + (18 + 54) * 4);
        let back = decode(path, &bytes).unwrap();
        assert_eq!(back.data, t.data);
        assert_eq!(back.bounce, t.bounce);
        // A truncated bounce block is refused.
        let e = decode(path, &bytes[..bytes.len() - 4]).unwrap_err();
        assert!(e.to_string().contains("header says"), "{e}");
    }

    /// The sphere grid's weights: a grid point's normal takes that point (weight 1, or its
    /// duplicates at a pole), the weights sum to 1, and blending the grid's normals
    /// returns the normal within the grid's spacing.
    #[test]
    fn sphere_grid_weights_blend_the_neighbouring_points() {
        let normal =
            |k: usize| sphere_grid_normal(k / SPHERE_GRID_COLUMNS, k % SPHERE_GRID_COLUMNS);
        for j in 1..SPHERE_GRID_ROWS - 1 {
            for i in 0..SPHERE_GRID_COLUMNS {
                let w = sphere_grid_weights(sphere_grid_normal(j, i));
                let at = j * SPHERE_GRID_COLUMNS + i;
                let own: f32 = w.iter().filter(|(k, _)| *k == at).map(|(_, x)| x).sum();
                assert!(own > 0.999, "point ({j}, {i}): {w:?}");
            }
        }
        let mut worst = 0.0f32;
        for k in 0..2000 {
            let z = 1.0 - 2.0 * (k as f32 + 0.5) / 2000.0;
            let a = k as f32 * 2.399963;
            let s = (1.0 - z * z).sqrt();
            let n = [s * a.cos(), z, s * a.sin()];
            let w = sphere_grid_weights(n);
            let sum: f32 = w.iter().map(|(_, x)| x).sum();
            assert!((sum - 1.0).abs() < 1e-5, "{w:?}");
            let mut b = [0.0f32; 3];
            for (p, x) in w {
                let m = normal(p);
                for c in 0..3 {
                    b[c] += x * m[c];
                }
            }
            let d = ((b[0] - n[0]).powi(2) + (b[1] - n[1]).powi(2) + (b[2] - n[2]).powi(2)).sqrt();
            worst = worst.max(d);
        }
        // Half a cell's diagonal: π/16 rows, 2π/32 columns.
        assert!(worst < 0.15, "{worst}");
        let mesh = sphere_grid_mesh([1.0, 2.0, 3.0], 0.5);
        assert_eq!(mesh.positions.len(), SPHERE_GRID_POINTS);
        assert!((mesh.positions[0][1] - 2.5).abs() < 1e-6, "row 0 at +Y");
    }

    #[test]
    fn version_1_files_are_refused_with_what_to_do() {
        let t = Transfer {
            order: 2,
            mode: Mode::Shadowed,
            vertices: 1,
            data: vec![0.0; 9],
            bounce: None,
        };
        let mut bytes = encode(&t, &params());
        bytes[8..12].copy_from_slice(&1u32.to_le_bytes());
        let e = decode(Path::new("old.prt"), &bytes)
            .unwrap_err()
            .to_string();
        assert!(e.contains("version 1") && e.contains("glint prt"), "{e}");
        assert!(e.contains("old.prt"), "{e}");
    }
}
