//! Portable Float Map decoding.
//!
//! `PF` (RGB) or `Pf` (grey), then width and height, then the scale whose sign gives the
//! byte order (negative: little-endian), each separated by whitespace, one whitespace
//! byte, then float32 samples with rows stored bottom-to-top as the format defines.

use super::check_size;
use crate::{Error, Result, RgbImage};
use std::path::Path;

fn token<'a>(path: &Path, data: &'a [u8], pos: &mut usize) -> Result<&'a str> {
    while *pos < data.len() && data[*pos].is_ascii_whitespace() {
        *pos += 1;
    }
    let start = *pos;
    while *pos < data.len() && !data[*pos].is_ascii_whitespace() {
        *pos += 1;
    }
    if start == *pos || *pos - start > 32 {
        return Err(Error::decode(path, "truncated or malformed PFM header"));
    }
    std::str::from_utf8(&data[start..*pos]).map_err(|_| Error::decode(path, "malformed PFM header"))
}

pub(super) fn decode(path: &Path, bytes: &[u8]) -> Result<RgbImage> {
    let channels = match &bytes[..2] {
        b"PF" => 3,
        b"Pf" => 1,
        _ => return Err(Error::decode(path, "wrong magic (not a PFM file)")),
    };
    let mut pos = 2;
    let w: u64 = token(path, bytes, &mut pos)?
        .parse()
        .map_err(|_| Error::decode(path, "bad PFM width"))?;
    let h: u64 = token(path, bytes, &mut pos)?
        .parse()
        .map_err(|_| Error::decode(path, "bad PFM height"))?;
    let scale: f64 = token(path, bytes, &mut pos)?
        .parse()
        .map_err(|_| Error::decode(path, "bad PFM scale"))?;
    if scale == 0.0 || !scale.is_finite() {
        return Err(Error::decode(path, "PFM scale must be a non-zero number"));
    }
    check_size(path, w, h)?;
    pos += 1; // the single whitespace byte after the scale
    let (w, h) = (w as usize, h as usize);
    let need = w * h * channels * 4;
    let data = bytes.get(pos..pos + need).ok_or_else(|| {
        Error::decode(
            path,
            format!(
                "truncated pixel data ({} of {need} bytes)",
                bytes.len().saturating_sub(pos)
            ),
        )
    })?;
    let little = scale < 0.0;
    let read = |i: usize| {
        let b = [
            data[4 * i],
            data[4 * i + 1],
            data[4 * i + 2],
            data[4 * i + 3],
        ];
        if little {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        }
    };
    let mut img = RgbImage::new(w, h);
    for file_row in 0..h {
        let y = h - 1 - file_row; // bottom-to-top
        for x in 0..w {
            let i = (file_row * w + x) * channels;
            *img.get_mut(x, y) = if channels == 3 {
                [read(i), read(i + 1), read(i + 2)]
            } else {
                [read(i); 3]
            };
        }
    }
    Ok(img)
}
