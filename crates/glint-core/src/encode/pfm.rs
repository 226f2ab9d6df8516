//! PFM writer: `PF`, little-endian (scale −1), rows bottom-to-top.

use crate::RgbImage;

/// Encodes `img` as a colour PFM file.
pub fn encode_pfm(img: &RgbImage) -> Vec<u8> {
    let mut out = format!("PF\n{} {}\n-1.0\n", img.width, img.height).into_bytes();
    out.reserve(img.pixels.len() * 12);
    for y in (0..img.height).rev() {
        for p in img.row(y) {
            for c in p {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    out
}
