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
/// Format version.
pub const VERSION: u32 = 1;
/// Header size in bytes.
pub const HEADER_LEN: usize = 40;

/// Serialises transfer vectors (docs/prt-format.md): a 40-byte little-endian header —
/// magic "GLINTPRT", version u32, order u32, vertex count u32, mode u32 (0 unshadowed,
/// 1 shadowed, 2 interreflected), rays u32, bounces u32, albedo f32, coefficient count
/// u32 — then vertex count × (order+1)² f32, vertex-major.
pub fn encode(t: &Transfer, p: &PrtParams) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_LEN + t.data.len() * 4);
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
    for v in &t.data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// Reads a .prt file.
pub fn decode(path: &Path, bytes: &[u8]) -> Result<Transfer> {
    if bytes.len() < HEADER_LEN || &bytes[..8] != MAGIC {
        return Err(Error::decode(path, "not a glint PRT file (wrong magic)"));
    }
    let u = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    if u(8) != VERSION {
        return Err(Error::decode(
            path,
            format!("unsupported PRT version {}", u(8)),
        ));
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
    let need = HEADER_LEN
        + nv.checked_mul(nc * 4)
            .ok_or_else(|| Error::decode(path, "vertex count overflows"))?;
    if bytes.len() != need {
        return Err(Error::decode(
            path,
            format!("PRT file is {} bytes, header says {need}", bytes.len()),
        ));
    }
    let data = bytes[HEADER_LEN..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    Ok(Transfer {
        order,
        mode,
        vertices: nv,
        data,
    })
}
