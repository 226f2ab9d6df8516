//! A linear floating-point RGB image, row 0 at the top.

/// Rec. 709 luminance weights.
pub const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// Luminance of a linear Rec. 709 triplet.
#[inline]
pub fn luminance(c: [f64; 3]) -> f64 {
    LUMINANCE[0] * c[0] + LUMINANCE[1] * c[1] + LUMINANCE[2] * c[2]
}

/// Linear RGB radiance in the file's units, row-major, row 0 = top row of the file.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Row-major linear RGB, top row first.
    pub pixels: Vec<[f32; 3]>,
}

impl RgbImage {
    /// An image of `width`×`height` black texels.
    pub fn new(width: usize, height: usize) -> Self {
        RgbImage {
            width,
            height,
            pixels: vec![[0.0; 3]; width * height],
        }
    }

    /// The texel at column `x`, row `y`.
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> [f32; 3] {
        self.pixels[y * self.width + x]
    }

    /// Mutable texel at column `x`, row `y`.
    #[inline]
    pub fn get_mut(&mut self, x: usize, y: usize) -> &mut [f32; 3] {
        &mut self.pixels[y * self.width + x]
    }

    /// Row `y` as texels.
    #[inline]
    pub fn row(&self, y: usize) -> &[[f32; 3]] {
        &self.pixels[y * self.width..(y + 1) * self.width]
    }

    /// All channels as one flat slice (r, g, b, r, g, b, ...).
    pub fn as_flat(&self) -> &[f32] {
        self.pixels.as_flattened()
    }

    /// Replaces NaN, infinite and negative channel values with 0 and returns how many
    /// texels had at least one such channel.
    pub fn sanitize(&mut self) -> usize {
        let mut bad = 0;
        for p in &mut self.pixels {
            let mut hit = false;
            for c in p.iter_mut() {
                if !c.is_finite() || *c < 0.0 {
                    *c = 0.0;
                    hit = true;
                }
            }
            bad += hit as usize;
        }
        bad
    }

    /// Copies the `w`×`h` block whose top-left texel is (`x0`, `y0`).
    pub fn crop(&self, x0: usize, y0: usize, w: usize, h: usize) -> RgbImage {
        let mut out = RgbImage::new(w, h);
        for y in 0..h {
            out.pixels[y * w..(y + 1) * w].copy_from_slice(
                &self.pixels[(y0 + y) * self.width + x0..(y0 + y) * self.width + x0 + w],
            );
        }
        out
    }

    /// The image turned by 180° (used by the vertical cross, whose −Z cell is upside down).
    pub fn rotated_180(&self) -> RgbImage {
        let mut out = self.clone();
        out.pixels.reverse();
        out
    }

    /// Writes `src` with its top-left texel at (`x0`, `y0`).
    pub fn blit(&mut self, src: &RgbImage, x0: usize, y0: usize) {
        for y in 0..src.height {
            let dst = (y0 + y) * self.width + x0;
            self.pixels[dst..dst + src.width].copy_from_slice(src.row(y));
        }
    }
}

/// Khronos PBR Neutral tone mapping of linear RGB (the real-time output pass's `neutral`,
/// the Render Fidelity metric's tone curve).
pub fn pbr_neutral(c: [f32; 3]) -> [f32; 3] {
    let start = 0.8 - 0.04;
    let desaturation = 0.15;
    let x = c[0].min(c[1]).min(c[2]);
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let c = c.map(|v| v - offset);
    let peak = c[0].max(c[1]).max(c[2]);
    if peak < start {
        return c;
    }
    let d = 1.0 - start;
    let new_peak = 1.0 - d * d / (peak + d - start);
    let c = c.map(|v| v * new_peak / peak);
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    c.map(|v| v + (new_peak - v) * g)
}

/// The sRGB electro-optical transfer function (IEC 61966-2-1): an encoded value `v` in
/// [0, 1] to linear.
#[inline]
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB transfer function's inverse of [`srgb_to_linear`]: a linear value, clamped to
/// [0, 1], to its encoded value.
#[inline]
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}
