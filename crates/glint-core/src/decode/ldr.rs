//! PNG and JPEG as low-dynamic-range input: 8- or 16-bit sRGB-encoded values, converted
//! to linear with the exact sRGB transfer function; alpha is ignored.

use super::check_size;
use crate::image::srgb_to_linear;
use crate::{Error, Result, RgbImage};
use std::path::Path;

pub(super) fn decode(path: &Path, bytes: &[u8]) -> Result<RgbImage> {
    let reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::decode(path, e.to_string()))?;
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| Error::decode(path, e.to_string()))?;
    check_size(path, w as u64, h as u64)?;
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::decode(path, e.to_string()))?;
    reader.no_limits();
    let dynimg = reader
        .decode()
        .map_err(|e| Error::decode(path, e.to_string()))?;
    let rgb = dynimg.to_rgb32f(); // 8/16-bit values scaled to [0, 1], still sRGB-encoded
    let mut img = RgbImage::new(w as usize, h as usize);
    for (dst, src) in img.pixels.iter_mut().zip(rgb.pixels()) {
        *dst = [
            srgb_to_linear(src.0[0]),
            srgb_to_linear(src.0[1]),
            srgb_to_linear(src.0[2]),
        ];
    }
    Ok(img)
}
