//! Writing images and other outputs atomically.
//!
//! Every output is written to a temporary file beside its destination and renamed into
//! place, so a failed or interrupted write never leaves a partial file under the final
//! name.

mod exr;
mod hdr;
pub mod ktx1;
pub mod ktx2;
mod pfm;
pub mod temporaries;

use crate::{Error, Result, RgbImage};
use std::io::Write;
use std::path::Path;

pub use hdr::encode_hdr;
pub use pfm::encode_pfm;

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| Error::Invalid(format!("{}: not a file path", path.display())))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = dir.join(tmp_name);
    let guard = temporaries::Temporary::new(&tmp);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        guard.commit(|tmp| std::fs::rename(tmp, path))
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::io(path, e));
    }
    Ok(())
}

/// Output image formats, chosen by the file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// Radiance RGBE (.hdr).
    Hdr,
    /// OpenEXR (.exr), f32.
    Exr,
    /// Portable float map (.pfm).
    Pfm,
}

impl ImageFormat {
    /// The format for `path`'s extension (`.hdr`, `.exr`, `.pfm`).
    pub fn from_path(path: &Path) -> Result<Self> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("hdr") => Ok(ImageFormat::Hdr),
            Some("exr") => Ok(ImageFormat::Exr),
            Some("pfm") => Ok(ImageFormat::Pfm),
            _ => Err(Error::Invalid(format!(
                "{}: unknown output extension (use .hdr, .exr or .pfm)",
                path.display()
            ))),
        }
    }
}

/// Encodes `img` in `format` into memory.
pub fn encode(img: &RgbImage, format: ImageFormat) -> Result<Vec<u8>> {
    match format {
        ImageFormat::Hdr => Ok(encode_hdr(img)),
        ImageFormat::Exr => exr::encode_exr(img),
        ImageFormat::Pfm => Ok(encode_pfm(img)),
    }
}

/// Writes `img` to `path` atomically, in the format its extension names.
pub fn save(img: &RgbImage, path: &Path) -> Result<()> {
    let bytes = encode(img, ImageFormat::from_path(path)?)?;
    write_atomic(path, &bytes)
}

/// Encodes 8-bit sRGB RGB pixels as PNG.
pub fn encode_png_rgb8(out: &mut Vec<u8>, width: u32, height: u32, rgb: &[u8]) -> Result<()> {
    use image::ImageEncoder;
    image::codecs::png::PngEncoder::new(out)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::Invalid(format!("cannot encode PNG: {e}")))
}

/// Linear radiance → 8-bit sRGB for viewing: scaled by `exposure`, ACES filmic tone curve
/// (Narkowicz 2015 fit), then the sRGB transfer function.
pub fn tonemap_srgb8(rgb: &[[f32; 3]], exposure: f32) -> Vec<u8> {
    fn aces(x: f32) -> f32 {
        let (a, b, c, d, e) = (2.51, 0.03, 2.43, 0.59, 0.14);
        ((x * (a * x + b)) / (x * (c * x + d) + e)).clamp(0.0, 1.0)
    }
    use crate::image::linear_to_srgb;
    rgb.iter()
        .flat_map(|p| {
            p.map(|v| (linear_to_srgb(aces((v * exposure).max(0.0))) * 255.0 + 0.5) as u8)
        })
        .collect()
}
