//! Decoding image files into linear [`RgbImage`]s.
//!
//! The format is chosen by the file's magic bytes, not its extension:
//! Radiance RGBE (`#?`), OpenEXR (`76 2f 31 01`), PFM (`PF`/`Pf`), PNG and JPEG (sRGB,
//! converted to linear). Every decoder checks the declared size against the limits in force
//! ([`crate::limits`]; by default [`MAX_SIDE`] and [`MAX_TEXELS`]) before allocating, and every decoded image is sanitised: NaN, infinite
//! and negative channels become 0 and are counted in [`Decoded::invalid_texels`].

mod exr;
mod hdr;
mod ldr;
mod pfm;

use crate::{Error, Result, RgbImage};
use std::path::Path;

/// Largest accepted width or height by default, in texels (`--max-side` raises it).
pub const MAX_SIDE: u64 = crate::limits::Limits::DEFAULT.max_side;
/// Largest accepted texel count by default (16384×8192 = 2²⁷, 1.5 GiB as f32 RGB;
/// `--max-texels` raises it).
pub const MAX_TEXELS: u64 = crate::limits::Limits::DEFAULT.max_texels;

/// A decoded image and how many of its texels were invalid (replaced by 0).
#[derive(Clone, Debug)]
pub struct Decoded {
    /// The decoded texels (linear RGB).
    pub image: RgbImage,
    /// Texels with a NaN, infinite or negative channel, set to 0.
    pub invalid_texels: usize,
}

/// Refuses dimensions beyond the limits, before anything is allocated.
pub fn check_size(path: &Path, width: u64, height: u64) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::decode(
            path,
            format!("image has zero size ({width}x{height})"),
        ));
    }
    let l = crate::limits::current();
    if width > l.max_side || height > l.max_side || width * height > l.max_texels {
        return Err(Error::TooLarge {
            path: path.to_path_buf(),
            width,
            height,
            limit: format!(
                "at most {} per side and {} texels; {} and {} raise it",
                l.max_side,
                l.max_texels,
                crate::limits::name("max_side"),
                crate::limits::name("max_texels")
            ),
        });
    }
    Ok(())
}

/// Image file formats glint reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Radiance RGBE (.hdr).
    Hdr,
    /// OpenEXR (.exr).
    Exr,
    /// Portable float map (.pfm).
    Pfm,
    /// PNG (sRGB, decoded to linear).
    Png,
    /// JPEG (sRGB, decoded to linear).
    Jpeg,
}

/// Identifies the format from the first bytes of a file.
pub fn sniff(bytes: &[u8]) -> Option<Format> {
    if bytes.starts_with(b"#?") {
        Some(Format::Hdr)
    } else if bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
        Some(Format::Exr)
    } else if bytes.starts_with(b"PF") || bytes.starts_with(b"Pf") {
        Some(Format::Pfm)
    } else if bytes.starts_with(&[0x89, b'P', b'N', b'G']) {
        Some(Format::Png)
    } else if bytes.starts_with(&[0xff, 0xd8, 0xff]) {
        Some(Format::Jpeg)
    } else {
        None
    }
}

/// Reads and decodes the image at `path`, then sanitises it.
pub fn load(path: &Path) -> Result<Decoded> {
    let bytes = crate::files::read(path).map_err(|e| Error::io(path, e))?;
    decode_bytes(path, &bytes)
}

/// Decodes an in-memory file; `path` is used in messages only.
pub fn decode_bytes(path: &Path, bytes: &[u8]) -> Result<Decoded> {
    if bytes.is_empty() {
        return Err(Error::decode(path, "file is empty"));
    }
    let mut image = match sniff(bytes) {
        Some(Format::Hdr) => hdr::decode(path, bytes)?,
        Some(Format::Exr) => exr::decode(path, bytes)?,
        Some(Format::Pfm) => pfm::decode(path, bytes)?,
        Some(Format::Png) | Some(Format::Jpeg) => ldr::decode(path, bytes)?,
        None => {
            return Err(Error::decode(
                path,
                "unrecognised file format (wrong magic: expected Radiance .hdr, OpenEXR, PFM, PNG or JPEG)",
            ))
        }
    };
    let invalid_texels = image.sanitize();
    Ok(Decoded {
        image,
        invalid_texels,
    })
}
