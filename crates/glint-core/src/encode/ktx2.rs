//! A small KTX 2.0 writer (Khronos KTX 2.0 specification) for uncompressed float textures:
//! 2D images and cube maps with mip chains, a Basic Data Format Descriptor (Khronos Data
//! Format Specification 1.3), and key/value metadata. No supercompression.
//!
//! Layout: identifier, header (vkFormat, typeSize, pixelWidth/Height, pixelDepth = 0,
//! layerCount = 0, faceCount 1 or 6, levelCount, supercompression 0), index (DFD, KVD,
//! SGD offsets), level index (level 0 = largest first), DFD, KVD, then the level data
//! stored from the smallest level to the largest as the specification requires, each level
//! aligned to lcm(texel size, 4). Within a level, faces follow in the order +X, −X, +Y,
//! −Y, +Z, −Z, rows top to bottom (`KTXorientation` = `rd`).

use crate::{Error, Result, RgbImage};

/// The KTX2 file identifier.
pub const IDENTIFIER: [u8; 12] = [
    0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A,
];

/// Texel formats glint writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexelFormat {
    /// VK_FORMAT_R16G16B16A16_SFLOAT, alpha = 1.
    Rgba16f,
    /// VK_FORMAT_R32G32B32A32_SFLOAT, alpha = 1.
    Rgba32f,
    /// VK_FORMAT_E5B9G9R9_UFLOAT_PACK32 (shared exponent, no alpha).
    Rgb9e5,
    /// VK_FORMAT_B10G11R11_UFLOAT_PACK32 (GL_R11F_G11F_B10F): unsigned 11-, 11- and
    /// 10-bit floats (5-bit exponents, 6/6/5-bit mantissas), no alpha; what Filament's
    /// cmgen writes.
    R11g11b10f,
}

impl TexelFormat {
    /// Every format, in a fixed order.
    pub const ALL: [TexelFormat; 4] = [
        TexelFormat::Rgba16f,
        TexelFormat::Rgb9e5,
        TexelFormat::Rgba32f,
        TexelFormat::R11g11b10f,
    ];

    /// Parses `rgba16f`, `rgba32f`, `rgb9e5`, `r11g11b10f`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "rgba16f" => Some(TexelFormat::Rgba16f),
            "rgba32f" => Some(TexelFormat::Rgba32f),
            "rgb9e5" => Some(TexelFormat::Rgb9e5),
            "r11g11b10f" => Some(TexelFormat::R11g11b10f),
            _ => None,
        }
    }
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            TexelFormat::Rgba16f => "rgba16f",
            TexelFormat::Rgba32f => "rgba32f",
            TexelFormat::Rgb9e5 => "rgb9e5",
            TexelFormat::R11g11b10f => "r11g11b10f",
        }
    }
    /// VkFormat value.
    pub fn vk_format(self) -> u32 {
        match self {
            TexelFormat::Rgba16f => 97,
            TexelFormat::Rgba32f => 109,
            TexelFormat::Rgb9e5 => 123,
            TexelFormat::R11g11b10f => 122,
        }
    }
    /// Bytes per texel.
    pub fn texel_bytes(self) -> usize {
        match self {
            TexelFormat::Rgba16f => 8,
            TexelFormat::Rgba32f => 16,
            TexelFormat::Rgb9e5 | TexelFormat::R11g11b10f => 4,
        }
    }
    fn type_size(self) -> u32 {
        match self {
            TexelFormat::Rgba16f => 2,
            TexelFormat::Rgba32f | TexelFormat::Rgb9e5 | TexelFormat::R11g11b10f => 4,
        }
    }

    /// Encodes one texel.
    pub fn encode(self, p: [f32; 3], out: &mut Vec<u8>) {
        match self {
            TexelFormat::Rgba16f => {
                for v in [p[0], p[1], p[2], 1.0] {
                    out.extend_from_slice(&half::f16::from_f32(v).to_le_bytes());
                }
            }
            TexelFormat::Rgba32f => {
                for v in [p[0], p[1], p[2], 1.0] {
                    out.extend_from_slice(&v.to_le_bytes());
                }
            }
            TexelFormat::Rgb9e5 => out.extend_from_slice(&pack_rgb9e5(p).to_le_bytes()),
            TexelFormat::R11g11b10f => out.extend_from_slice(&pack_r11g11b10f(p).to_le_bytes()),
        }
    }
}

/// Largest value E5B9G9R9 holds: (511/512)·2^16.
pub const RGB9E5_MAX: f32 = 511.0 / 512.0 * 65536.0;

/// Packs RGB into E5B9G9R9 (EXT_texture_shared_exponent rules, rounding to nearest).
pub fn pack_rgb9e5(p: [f32; 3]) -> u32 {
    let c = p.map(|v| {
        if v.is_finite() {
            v.clamp(0.0, RGB9E5_MAX)
        } else {
            0.0
        }
    });
    let maxc = c[0].max(c[1]).max(c[2]);
    if maxc <= 0.0 {
        return 0;
    }
    let mut exp = (maxc.log2().floor() as i32).max(-16) + 1 + 15; // biased shared exponent
    let scale = |e: i32| 2f32.powi(e - 15 - 9);
    if (maxc / scale(exp)).round() >= 512.0 {
        exp += 1;
    }
    let exp = exp.clamp(0, 31);
    let s = scale(exp);
    let m = c.map(|v| ((v / s).round() as u32).min(511));
    m[0] | (m[1] << 9) | (m[2] << 18) | ((exp as u32) << 27)
}

/// Unpacks E5B9G9R9.
pub fn unpack_rgb9e5(v: u32) -> [f32; 3] {
    let e = (v >> 27) as i32;
    let s = 2f32.powi(e - 15 - 9);
    [
        (v & 511) as f32 * s,
        ((v >> 9) & 511) as f32 * s,
        ((v >> 18) & 511) as f32 * s,
    ]
}

/// Packs a non-negative value into an unsigned float with a 5-bit exponent (bias 15) and
/// `mbits` mantissa bits, rounding to nearest even; values above the largest finite one
/// (65024 for 6 bits, 64512 for 5) clamp to it, NaN and negatives give 0.
fn pack_ufloat(v: f32, mbits: u32) -> u32 {
    let max_finite = (30 << mbits) | ((1 << mbits) - 1);
    if v.is_nan() || v <= 0.0 {
        return 0;
    }
    if v.is_infinite() {
        return max_finite;
    }
    let bits = v.to_bits();
    let exp = ((bits >> 23) & 0xff) as i32 - 127 + 15;
    let packed = if exp <= 0 {
        // Denormal: v / 2^(1-15-mbits), rounded; 2^mbits carries into the smallest normal.
        (v as f64 * 2f64.powi(14 + mbits as i32)).round_ties_even() as u32
    } else {
        let shift = 23 - mbits;
        let mantissa = bits & 0x7f_ffff;
        let mut m = mantissa >> shift;
        let rem = mantissa & ((1 << shift) - 1);
        let half = 1 << (shift - 1);
        if rem > half || (rem == half && m & 1 == 1) {
            m += 1; // a carry out of the mantissa moves into the exponent
        }
        ((exp as u32) << mbits) + m
    };
    packed.min(max_finite)
}

fn unpack_ufloat(v: u32, mbits: u32) -> f32 {
    let e = (v >> mbits) as i32;
    let m = (v & ((1 << mbits) - 1)) as f32;
    let scale = (1u32 << mbits) as f32;
    match e {
        0 => m / scale * 2f32.powi(-14),
        31 if m == 0.0 => f32::INFINITY,
        31 => f32::NAN,
        _ => (1.0 + m / scale) * 2f32.powi(e - 15),
    }
}

/// Packs RGB into B10G11R11 (R in bits 0–10, G in 11–21, B in 22–31; each rounded to
/// nearest, clamped to 0..=65024 for R, G and 64512 for B).
pub fn pack_r11g11b10f(p: [f32; 3]) -> u32 {
    pack_ufloat(p[0], 6) | (pack_ufloat(p[1], 6) << 11) | (pack_ufloat(p[2], 5) << 22)
}

/// Unpacks B10G11R11.
pub fn unpack_r11g11b10f(v: u32) -> [f32; 3] {
    [
        unpack_ufloat(v & 0x7ff, 6),
        unpack_ufloat((v >> 11) & 0x7ff, 6),
        unpack_ufloat(v >> 22, 5),
    ]
}

/// A texture to write: `levels[k][face]`, each face square or 2D of the level's size.
pub struct Ktx2Texture<'a> {
    /// Texel format of every level.
    pub format: TexelFormat,
    /// `levels[k][face]`; 1 face for 2D, 6 for cube maps.
    pub levels: &'a [Vec<RgbImage>],
    /// Key/value pairs (values written as NUL-terminated UTF-8); `KTXorientation` = `rd`
    /// is added unless given.
    pub metadata: Vec<(String, String)>,
}

fn align(n: usize, a: usize) -> usize {
    n.div_ceil(a) * a
}

/// The Basic Data Format Descriptor for `format` (dfdTotalSize first).
pub fn data_format_descriptor(format: TexelFormat) -> Vec<u8> {
    // (bitOffset, bitLength, channelType with qualifiers, lower, upper)
    const F: u8 = 0x80; // float
    const S: u8 = 0x40; // signed
    const E: u8 = 0x20; // exponent
    let one = 1.0f32.to_bits();
    let minus_one = (-1.0f32).to_bits();
    let samples: Vec<(u16, u8, u8, u32, u32)> = match format {
        TexelFormat::Rgba16f => (0..4u8)
            .map(|c| {
                (
                    16 * c as u16,
                    15,
                    (if c == 3 { 15 } else { c }) | F | S,
                    minus_one,
                    one,
                )
            })
            .collect(),
        TexelFormat::Rgba32f => (0..4u8)
            .map(|c| {
                (
                    32 * c as u16,
                    31,
                    (if c == 3 { 15 } else { c }) | F | S,
                    minus_one,
                    one,
                )
            })
            .collect(),
        // Shared exponent, as KTX-Software writes it: per channel a 9-bit mantissa
        // (upper 8448) and the shared 5-bit exponent at bit 27 (bias 15, upper 31).
        TexelFormat::Rgb9e5 => (0..3u8)
            .flat_map(|c| [(9 * c as u16, 8, c, 0, 8448), (27, 4, c | E, 15, 31)])
            .collect(),
        // Packed unsigned floats, as KTX-Software's createDFDPacked writes them (suffix
        // UFLOAT: the float qualifier, lower 0.0, upper 1.0): R 11 bits at 0, G 11 at 11,
        // B 10 at 22.
        TexelFormat::R11g11b10f => vec![
            (0, 10, F, 0, one),
            (11, 10, 1 | F, 0, one),
            (22, 9, 2 | F, 0, one),
        ],
    };
    let block_size = 24 + 16 * samples.len();
    let mut d = Vec::with_capacity(4 + block_size);
    d.extend_from_slice(&((4 + block_size) as u32).to_le_bytes()); // dfdTotalSize
    d.extend_from_slice(&0u32.to_le_bytes()); // vendorId 0 (Khronos), descriptorType 0 (basic)
    d.extend_from_slice(&(2u32 | ((block_size as u32) << 16)).to_le_bytes()); // version 2, block size
                                                                              // colorModel RGBSDA (1), primaries BT.709 (1), transfer linear (1), flags straight alpha (0)
    d.extend_from_slice(&[1, 1, 1, 0]);
    d.extend_from_slice(&[0, 0, 0, 0]); // texel block 1×1×1×1
    d.extend_from_slice(&[format.texel_bytes() as u8, 0, 0, 0, 0, 0, 0, 0]); // bytesPlane0..7
    for (offset, len, ty, lower, upper) in samples {
        d.extend_from_slice(&offset.to_le_bytes());
        d.push(len);
        d.push(ty);
        d.extend_from_slice(&[0, 0, 0, 0]); // sample position
        d.extend_from_slice(&lower.to_le_bytes());
        d.extend_from_slice(&upper.to_le_bytes());
    }
    d
}

/// Key/value data as KTX 1.1 and 2.0 both store it: per pair a u32 byte count, the key,
/// NUL, the value, NUL, padded to 4 bytes.
pub(crate) fn key_value_data(pairs: &[(String, String)]) -> Vec<u8> {
    let mut kvd = Vec::new();
    for (k, v) in pairs {
        let mut entry = k.as_bytes().to_vec();
        entry.push(0);
        entry.extend_from_slice(v.as_bytes());
        entry.push(0);
        kvd.extend_from_slice(&(entry.len() as u32).to_le_bytes());
        kvd.extend_from_slice(&entry);
        while kvd.len() % 4 != 0 {
            kvd.push(0);
        }
    }
    kvd
}

/// Serialises `tex` to KTX2 bytes.
pub fn encode_ktx2(tex: &Ktx2Texture) -> Result<Vec<u8>> {
    let levels = tex.levels;
    if levels.is_empty() || levels[0].is_empty() {
        return Err(Error::Invalid("KTX2: no image data".into()));
    }
    let faces = levels[0].len();
    if faces != 1 && faces != 6 {
        return Err(Error::Invalid(format!("KTX2: {faces} faces (need 1 or 6)")));
    }
    let (w, h) = (levels[0][0].width, levels[0][0].height);
    for (k, l) in levels.iter().enumerate() {
        let (ew, eh) = ((w >> k).max(1), (h >> k).max(1));
        if l.len() != faces || l.iter().any(|f| f.width != ew || f.height != eh) {
            return Err(Error::Invalid(format!(
                "KTX2: level {k} must hold {faces} images of {ew}x{eh}"
            )));
        }
    }
    let dfd = data_format_descriptor(tex.format);
    let mut meta = tex.metadata.clone();
    if !meta.iter().any(|(k, _)| k == "KTXorientation") {
        // What this writer stores: rows top to bottom, columns left to right.
        meta.push(("KTXorientation".into(), "rd".into()));
    }
    meta.sort_by(|a, b| a.0.cmp(&b.0)); // the specification requires sorted keys
    let kvd = key_value_data(&meta);
    let n_levels = levels.len();
    let header_len = 12 + 9 * 4 + 4 * 4 + 2 * 8;
    let level_index_len = n_levels * 24;
    let dfd_offset = header_len + level_index_len;
    let kvd_offset = dfd_offset + dfd.len();
    let data_start = kvd_offset + kvd.len();
    let texel_align = match tex.format.texel_bytes() {
        8 => 8,
        16 => 16,
        _ => 4,
    };
    // Level payloads, then their offsets with the smallest level first in the file.
    let payloads: Vec<Vec<u8>> = levels
        .iter()
        .map(|l| {
            let mut b = Vec::with_capacity(l.len() * l[0].pixels.len() * tex.format.texel_bytes());
            for face in l {
                for p in &face.pixels {
                    tex.format.encode(*p, &mut b);
                }
            }
            b
        })
        .collect();
    let mut offsets = vec![0usize; n_levels];
    let mut pos = data_start;
    for k in (0..n_levels).rev() {
        pos = align(pos, texel_align);
        offsets[k] = pos;
        pos += payloads[k].len();
    }
    let mut out = Vec::with_capacity(pos);
    out.extend_from_slice(&IDENTIFIER);
    let faces_u = faces as u32;
    for v in [
        tex.format.vk_format(),
        tex.format.type_size(),
        w as u32,
        h as u32,
        0,
        0,
        faces_u,
        n_levels as u32,
        0,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for v in [
        dfd_offset as u32,
        dfd.len() as u32,
        if kvd.is_empty() { 0 } else { kvd_offset as u32 },
        kvd.len() as u32,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&0u64.to_le_bytes()); // sgd offset
    out.extend_from_slice(&0u64.to_le_bytes()); // sgd length
    for k in 0..n_levels {
        let len = payloads[k].len() as u64;
        out.extend_from_slice(&(offsets[k] as u64).to_le_bytes());
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(&len.to_le_bytes()); // uncompressedByteLength
    }
    out.extend_from_slice(&dfd);
    out.extend_from_slice(&kvd);
    for k in (0..n_levels).rev() {
        out.resize(offsets[k], 0);
        out.extend_from_slice(&payloads[k]);
    }
    Ok(out)
}
