//! glTF textures: an 8-bit RGBA image with its sampler, decoded from PNG or JPEG, and the
//! lookup every CPU renderer uses.
//!
//! Texel placement (glTF 2.0 and WebGPU): texture coordinate (0, 0) is the upper-left
//! corner of the first texel of the first row, texel (i, j) is centred at
//! ((i + ½)/W, (j + ½)/H). Bilinear lookups read the four nearest texel centres, each
//! decoded first (sRGB to linear where the texture holds colour, as a GPU's sRGB format
//! does), then weighted; wrap modes apply per texel index.

use crate::{Error, Result};
use glint_core::image::{linear_to_srgb, srgb_to_linear};
use std::path::Path;
use std::sync::OnceLock;

/// How a texture coordinate outside [0, 1] is folded back (glTF `wrapS`/`wrapT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wrap {
    /// REPEAT (10497), the glTF default.
    #[default]
    Repeat,
    /// CLAMP_TO_EDGE (33071).
    Clamp,
    /// MIRRORED_REPEAT (33648).
    Mirror,
}

impl Wrap {
    /// The texel index `i` folded into 0..n.
    #[inline]
    pub fn index(self, i: i64, n: usize) -> usize {
        let n = n as i64;
        (match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::Clamp => i.clamp(0, n - 1),
            Wrap::Mirror => {
                let p = i.rem_euclid(2 * n);
                if p < n {
                    p
                } else {
                    2 * n - 1 - p
                }
            }
        }) as usize
    }
}

/// A glTF sampler: wrap modes and filters. Absent filters mean linear magnification and
/// trilinear minification (what the Khronos viewer and three.js do).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampler {
    /// Wrap along u (`wrapS`).
    pub wrap_u: Wrap,
    /// Wrap along v (`wrapT`).
    pub wrap_v: Wrap,
    /// Nearest-texel magnification (`magFilter` NEAREST, 9728); else linear.
    pub mag_nearest: bool,
    /// Nearest-texel minification within a level (`minFilter` NEAREST or NEAREST_MIPMAP_*).
    pub min_nearest: bool,
    /// Minification reads the mipmap chain (`minFilter` *_MIPMAP_* or absent).
    pub mipmaps: bool,
    /// Between mip levels linearly (`*_MIPMAP_LINEAR` or absent); else the nearest level.
    pub mip_linear: bool,
}

impl Default for Sampler {
    fn default() -> Self {
        Sampler {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag_nearest: false,
            min_nearest: false,
            mipmaps: true,
            mip_linear: true,
        }
    }
}

/// A decoded texture: 8-bit RGBA texels, row-major from the top row, and its sampler.
#[derive(Clone, Debug)]
pub struct Texture {
    /// Width, texels.
    pub width: usize,
    /// Height, texels.
    pub height: usize,
    /// RGBA8 texels, 4 bytes each, row-major from the top row.
    pub rgba8: Vec<u8>,
    /// How it is sampled.
    pub sampler: Sampler,
    /// Where it came from (`images[3]` and its URI), for messages and the viewer.
    pub label: String,
}

/// glint-core's sRGB decoding of each 8-bit code, made once.
fn srgb_table() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0)))
}

/// How the texels' codes map to values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Colour (base colour, emissive): RGB through the sRGB curve, alpha linear.
    Srgb,
    /// Data (normals, metallic-roughness, occlusion): code/255.
    Linear,
}

impl Texture {
    /// Decodes a PNG or JPEG from `bytes` (by its magic number), refusing sizes beyond the
    /// limits before allocating; `path` and `label` name it in messages.
    pub fn decode(bytes: &[u8], path: &Path, label: &str, sampler: Sampler) -> Result<Texture> {
        let fail = |m: String| Error::decode(path, format!("{label}: {m}"));
        let format = image::guess_format(bytes)
            .map_err(|_| fail("not a PNG or JPEG image (unknown magic number)".into()))?;
        if !matches!(format, image::ImageFormat::Png | image::ImageFormat::Jpeg) {
            return Err(fail(format!(
                "{format:?} images are not supported (PNG, JPEG)"
            )));
        }
        let reader = image::ImageReader::with_format(std::io::Cursor::new(bytes), format);
        let (w, h) = reader
            .into_dimensions()
            .map_err(|e| fail(format!("unreadable image header: {e}")))?;
        glint_core::decode::check_size(path, w as u64, h as u64)
            .map_err(|e| fail(e.to_string()))?;
        let mut reader = image::ImageReader::with_format(std::io::Cursor::new(bytes), format);
        reader.no_limits();
        let img = reader
            .decode()
            .map_err(|e| fail(format!("corrupt image: {e}")))?;
        Ok(Texture {
            width: w as usize,
            height: h as usize,
            rgba8: img.into_rgba8().into_raw(),
            sampler,
            label: label.to_string(),
        })
    }

    /// A 1×1 texture of one RGBA8 value (tests, defaults).
    pub fn solid(rgba: [u8; 4]) -> Texture {
        Texture {
            width: 1,
            height: 1,
            rgba8: rgba.to_vec(),
            sampler: Sampler::default(),
            label: "solid".into(),
        }
    }

    /// Texel (i, j) decoded.
    #[inline]
    pub fn texel(&self, i: usize, j: usize, encoding: Encoding) -> [f32; 4] {
        let at = 4 * (j * self.width + i);
        let t = &self.rgba8[at..at + 4];
        match encoding {
            Encoding::Srgb => {
                let s = srgb_table();
                [
                    s[t[0] as usize],
                    s[t[1] as usize],
                    s[t[2] as usize],
                    t[3] as f32 / 255.0,
                ]
            }
            Encoding::Linear => [
                t[0] as f32 / 255.0,
                t[1] as f32 / 255.0,
                t[2] as f32 / 255.0,
                t[3] as f32 / 255.0,
            ],
        }
    }

    /// The mipmap chain below the top level, each level half the one above (rounded
    /// down, at least 1) by a box filter over the 2×2 texels it covers (the last row or
    /// column repeated on odd sides), averaged as values: sRGB colour decoded, averaged
    /// and encoded again (rounded to nearest), data codes averaged. Levels from 1 down
    /// to 1×1, RGBA8 each.
    pub fn mip_chain(&self, encoding: Encoding) -> Vec<(usize, usize, Vec<u8>)> {
        let mut out: Vec<(usize, usize, Vec<u8>)> = Vec::new();
        let (mut w, mut h) = (self.width, self.height);
        let mut above: Vec<[f32; 4]> = (0..w * h)
            .map(|k| self.texel(k % w, k / w, encoding))
            .collect();
        while w > 1 || h > 1 {
            let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
            let mut level = Vec::with_capacity(nw * nh);
            for j in 0..nh {
                for i in 0..nw {
                    let mut acc = [0.0f32; 4];
                    for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let x = (2 * i + di).min(w - 1);
                        let y = (2 * j + dj).min(h - 1);
                        let t = above[y * w + x];
                        for c in 0..4 {
                            acc[c] += 0.25 * t[c];
                        }
                    }
                    level.push(acc);
                }
            }
            let bytes = level
                .iter()
                .flat_map(|t| {
                    let code = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
                    match encoding {
                        Encoding::Srgb => [
                            code(linear_to_srgb(t[0])),
                            code(linear_to_srgb(t[1])),
                            code(linear_to_srgb(t[2])),
                            code(t[3]),
                        ],
                        Encoding::Linear => [code(t[0]), code(t[1]), code(t[2]), code(t[3])],
                    }
                })
                .collect();
            out.push((nw, nh, bytes));
            above = level;
            (w, h) = (nw, nh);
        }
        out
    }

    /// The texture at coordinate `uv` on its top level: the nearest texel where the
    /// sampler magnifies by nearest, else bilinear between the four nearest texel centres
    /// (decoded, then weighted); wrap modes per index.
    pub fn sample(&self, uv: [f32; 2], encoding: Encoding) -> [f32; 4] {
        let s = self.sampler;
        let x = uv[0] as f64 * self.width as f64;
        let y = uv[1] as f64 * self.height as f64;
        if !(x.is_finite() && y.is_finite()) {
            return self.texel(0, 0, encoding);
        }
        if s.mag_nearest {
            let i = s.wrap_u.index(x.floor() as i64, self.width);
            let j = s.wrap_v.index(y.floor() as i64, self.height);
            return self.texel(i, j, encoding);
        }
        let (fx, fy) = (x - 0.5, y - 0.5);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = ((fx - x0) as f32, (fy - y0) as f32);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let i0 = s.wrap_u.index(x0, self.width);
        let i1 = s.wrap_u.index(x0 + 1, self.width);
        let j0 = s.wrap_v.index(y0, self.height);
        let j1 = s.wrap_v.index(y0 + 1, self.height);
        let a = self.texel(i0, j0, encoding);
        let b = self.texel(i1, j0, encoding);
        let c = self.texel(i0, j1, encoding);
        let d = self.texel(i1, j1, encoding);
        let mut out = [0.0; 4];
        for k in 0..4 {
            let top = a[k] + (b[k] - a[k]) * tx;
            let bottom = c[k] + (d[k] - c[k]) * tx;
            out[k] = top + (bottom - top) * ty;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_by_two() -> Texture {
        Texture {
            width: 2,
            height: 2,
            rgba8: vec![
                0, 0, 0, 255, 255, 0, 0, 255, //
                0, 255, 0, 255, 255, 255, 255, 255,
            ],
            sampler: Sampler::default(),
            label: "test".into(),
        }
    }

    #[test]
    fn texel_centres_read_their_texel_exactly() {
        let t = two_by_two();
        assert_eq!(
            t.sample([0.25, 0.25], Encoding::Linear),
            [0.0, 0.0, 0.0, 1.0]
        );
        assert_eq!(
            t.sample([0.75, 0.25], Encoding::Linear),
            [1.0, 0.0, 0.0, 1.0]
        );
        assert_eq!(
            t.sample([0.25, 0.75], Encoding::Linear),
            [0.0, 1.0, 0.0, 1.0]
        );
    }

    #[test]
    fn bilinear_halfway_between_centres_and_wraps_by_mode() {
        let mut t = two_by_two();
        // Halfway between the top row's centres: the mean of black and red.
        assert_eq!(t.sample([0.5, 0.25], Encoding::Linear)[0], 0.5);
        // At u = 0 the repeat wraps to the right column: half red.
        assert_eq!(t.sample([0.0, 0.25], Encoding::Linear)[0], 0.5);
        // Clamped, u = 0 reads the left column only.
        t.sampler.wrap_u = Wrap::Clamp;
        assert_eq!(t.sample([0.0, 0.25], Encoding::Linear)[0], 0.0);
        // Mirrored: u = −0.25 is u = 0.25.
        t.sampler.wrap_u = Wrap::Mirror;
        assert_eq!(t.sample([-0.25, 0.25], Encoding::Linear)[0], 0.0);
        assert_eq!(t.sample([1.25, 0.25], Encoding::Linear)[0], 1.0);
    }

    #[test]
    fn srgb_decodes_before_filtering() {
        let t = Texture {
            width: 1,
            height: 1,
            rgba8: vec![188, 128, 0, 128],
            sampler: Sampler::default(),
            label: "test".into(),
        };
        let v = t.sample([0.5, 0.5], Encoding::Srgb);
        // sRGB 188 is linear 0.5029; 128 is 0.2158; alpha stays linear.
        assert!((v[0] - 0.50289).abs() < 1e-4 && (v[1] - 0.21586).abs() < 1e-4);
        assert!((v[3] - 128.0 / 255.0).abs() < 1e-7);
    }

    #[test]
    fn mips_average_values_down_to_one_texel() {
        let t = two_by_two();
        let chain = t.mip_chain(Encoding::Linear);
        assert_eq!(chain.len(), 1);
        let (w, h, px) = &chain[0];
        assert_eq!((*w, *h), (1, 1));
        // Red 2/4, green 2/4, blue 1/4 of 255, rounded.
        assert_eq!(px, &vec![128, 128, 64, 255]);
        // sRGB: black and white average to linear 0.5, code 188.
        let bw = Texture {
            width: 2,
            height: 1,
            rgba8: vec![0, 0, 0, 255, 255, 255, 255, 255],
            sampler: Sampler::default(),
            label: "test".into(),
        };
        assert_eq!(bw.mip_chain(Encoding::Srgb)[0].2[0], 188);
        // A 5×3 texture: 2×1, then 1×1.
        let odd = Texture {
            width: 5,
            height: 3,
            rgba8: vec![7; 60],
            sampler: Sampler::default(),
            label: "test".into(),
        };
        let dims: Vec<_> = odd
            .mip_chain(Encoding::Linear)
            .iter()
            .map(|l| (l.0, l.1))
            .collect();
        assert_eq!(dims, vec![(2, 1), (1, 1)]);
    }

    #[test]
    fn wrap_indices() {
        assert_eq!(Wrap::Repeat.index(-1, 4), 3);
        assert_eq!(Wrap::Mirror.index(4, 4), 3);
        assert_eq!(Wrap::Mirror.index(-1, 4), 0);
        assert_eq!(Wrap::Clamp.index(9, 4), 3);
    }

    #[test]
    fn refuses_what_is_not_an_image() {
        let e = Texture::decode(
            b"not a png",
            Path::new("a.gltf"),
            "images[0]",
            Sampler::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("images[0]") && e.contains("magic"), "{e}");
        // A truncated PNG: the signature and a cut-off header.
        let mut png = Vec::new();
        image::RgbaImage::new(4, 4)
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        png.truncate(40);
        let e = Texture::decode(&png, Path::new("a.gltf"), "images[1]", Sampler::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("images[1]"), "{e}");
    }
}
