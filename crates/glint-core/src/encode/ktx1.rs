//! A small KTX 1.1 writer (Khronos KTX File Format Specification 1.1) for the uncompressed
//! float cube maps Filament loads (`Ktx1Bundle`, `ktxreader::Ktx1Reader::createTexture`).
//!
//! Layout: identifier, header (endianness 0x04030201, glType, glTypeSize, glFormat,
//! glInternalFormat, glBaseInternalFormat, pixelWidth/Height, pixelDepth 0,
//! numberOfArrayElements 0, numberOfFaces, numberOfMipmapLevels, bytesOfKeyValueData),
//! key/value pairs (each a u32 size, key NUL value NUL, padded to 4 bytes), then per level
//! level 0 first: imageSize (bytes of one face), and each face's rows top to bottom in the
//! order +X, −X, +Y, −Y, +Z, −Z (faces padded to 4 bytes; every format here is).
//!
//! The GL enums per format are what Filament's reader maps (ktxreader `toTextureFormat`,
//! `toPixelDataType`), checked with Filament's own `Ktx1Bundle` in node
//! (tests/engines/filament_check.mjs). For R11F_G11F_B10F this is cmgen's header, which
//! puts R11F_G11F_B10F in glType, glFormat and glBaseInternalFormat alike
//! (tools/cmgen/src/cmgen.cpp, `iblRoughnessPrefilter`): Filament maps the pixel type from
//! glType and does not know the spec's UNSIGNED_INT_10F_11F_11F_REV there.

use super::ktx2::TexelFormat;
use crate::{Error, Result, RgbImage};

/// The KTX 1.1 file identifier.
pub const IDENTIFIER: [u8; 12] = [
    0xAB, 0x4B, 0x54, 0x58, 0x20, 0x31, 0x31, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A,
];

const GL_RGB: u32 = 0x1907;
const GL_FLOAT: u32 = 0x1406;
const GL_HALF_FLOAT: u32 = 0x140B;
const GL_RGB16F: u32 = 0x881B;
const GL_RGB32F: u32 = 0x8815;
const GL_R11F_G11F_B10F: u32 = 0x8C3A;

/// (glType, glTypeSize, glFormat, glInternalFormat, glBaseInternalFormat, bytes per
/// texel) of `format` as Filament reads it, or None where Filament's reader has no pixel
/// type for it (RGB9_E5: `toPixelDataType` does not map UNSIGNED_INT_5_9_9_9_REV).
/// RGB16F loads, but filament.js's `createIblFromKtx1` warns that it is "not an expected
/// floating-point format" (it accepts R11F_G11F_B10F and RGB32F), so the filament target
/// refuses it ([`filament_ibl_format`]).
pub fn gl_header(format: TexelFormat) -> Option<([u32; 5], usize)> {
    match format {
        TexelFormat::R11g11b10f => Some((
            [
                GL_R11F_G11F_B10F,
                1,
                GL_R11F_G11F_B10F,
                GL_R11F_G11F_B10F,
                GL_R11F_G11F_B10F,
            ],
            4,
        )),
        TexelFormat::Rgba16f => Some(([GL_HALF_FLOAT, 2, GL_RGB, GL_RGB16F, GL_RGB], 6)),
        TexelFormat::Rgba32f => Some(([GL_FLOAT, 4, GL_RGB, GL_RGB32F, GL_RGB], 12)),
        TexelFormat::Rgb9e5 => None,
    }
}

/// Whether Filament takes `format` for an IBL cube without complaint: R11F_G11F_B10F
/// (cmgen's) or RGB32F, the formats filament.js's `createIblFromKtx1` expects.
pub fn filament_ibl_format(format: TexelFormat) -> bool {
    matches!(format, TexelFormat::R11g11b10f | TexelFormat::Rgba32f)
}

fn encode_texel(format: TexelFormat, p: [f32; 3], out: &mut Vec<u8>) {
    match format {
        TexelFormat::Rgba16f => {
            for v in p {
                out.extend_from_slice(&half::f16::from_f32(v).to_le_bytes());
            }
        }
        TexelFormat::Rgba32f => {
            for v in p {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        // RGB formats only reach here through `gl_header`; the packed ones encode as in KTX2.
        _ => format.encode(p, out),
    }
}

/// Serialises a cube map (`levels[k][face]`, level k of size s/2^k) to KTX 1.1 bytes with
/// `metadata` as key/value pairs (values NUL-terminated UTF-8; `KTXorientation` =
/// `S=r,T=d` added unless given). Three channels are
/// written (RGB formats: RGB16F, RGB32F, R11F_G11F_B10F).
pub fn encode_ktx1_cube(
    format: TexelFormat,
    levels: &[Vec<RgbImage>],
    metadata: &[(String, String)],
) -> Result<Vec<u8>> {
    let Some((gl, texel_bytes)) = gl_header(format) else {
        return Err(Error::Invalid(format!(
            "KTX1: Filament reads no {} cube maps; use r11g11b10f, rgba16f or rgba32f",
            format.name()
        )));
    };
    if levels.is_empty() || levels.iter().any(|l| l.len() != 6) {
        return Err(Error::Invalid(
            "KTX1: a cube map needs 6 faces per level".into(),
        ));
    }
    let size = levels[0][0].width;
    for (k, l) in levels.iter().enumerate() {
        let s = (size >> k).max(1);
        if l.iter().any(|f| f.width != s || f.height != s) {
            return Err(Error::Invalid(format!(
                "KTX1: level {k} must hold 6 images of {s}x{s}"
            )));
        }
    }
    let mut pairs = metadata.to_vec();
    if !pairs.iter().any(|(k, _)| k == "KTXorientation") {
        // KTX 1.1's syntax for what this writer stores: rows top to bottom.
        pairs.insert(0, ("KTXorientation".into(), "S=r,T=d".into()));
    }
    let kvd = super::ktx2::key_value_data(&pairs);
    let mut out = Vec::new();
    out.extend_from_slice(&IDENTIFIER);
    for v in [
        0x0403_0201,
        gl[0],
        gl[1],
        gl[2],
        gl[3],
        gl[4],
        size as u32,
        size as u32,
        0,
        0,
        6,
        levels.len() as u32,
        kvd.len() as u32,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&kvd);
    for level in levels {
        let face_bytes = level[0].pixels.len() * texel_bytes;
        out.extend_from_slice(&(face_bytes as u32).to_le_bytes());
        for face in level {
            for p in &face.pixels {
                encode_texel(format, *p, &mut out);
            }
            while out.len() % 4 != 0 {
                out.push(0); // cube padding (none for these formats: rows are 4-aligned)
            }
        }
    }
    Ok(out)
}
