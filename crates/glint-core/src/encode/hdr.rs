//! Radiance RGBE writer: `-Y H +X W`, new-style RLE scanlines (flat for widths the RLE
//! cannot hold). Mantissas are rounded to nearest for the decoder m·2^(e−136).

use crate::RgbImage;

/// Encodes one linear RGB value as RGBE, rounding to nearest for m·2^(e−136).
pub fn f32_to_rgbe(c: [f32; 3]) -> [u8; 4] {
    let v = c[0].max(c[1]).max(c[2]);
    if !(v > 1e-32) || !v.is_finite() {
        return [0; 4];
    }
    // Choose e with v·2^(136−e) < 256 after rounding.
    let (_, mut exp) = frexp(v); // v = f·2^exp, f in [0.5, 1)
    let scale = |exp: i32| 2f32.powi(8 - exp);
    if (v * scale(exp)).round() >= 256.0 {
        exp += 1;
    }
    let s = scale(exp);
    let q = |x: f32| (x * s).round().clamp(0.0, 255.0) as u8;
    [q(c[0]), q(c[1]), q(c[2]), (exp + 128).clamp(0, 255) as u8]
}

fn frexp(v: f32) -> (f32, i32) {
    let bits = v.to_bits();
    let e = ((bits >> 23) & 0xff) as i32;
    if e == 0 {
        let (f, e2) = frexp(v * 2f32.powi(64));
        return (f, e2 - 64);
    }
    (f32::from_bits((bits & 0x807f_ffff) | (126 << 23)), e - 126)
}

/// Encodes `img` as a Radiance .hdr file.
pub fn encode_hdr(img: &RgbImage) -> Vec<u8> {
    let mut out = Vec::with_capacity(img.pixels.len() * 4 + 128);
    out.extend_from_slice(b"#?RADIANCE\n# written by glint\nFORMAT=32-bit_rle_rgbe\n\n");
    out.extend_from_slice(format!("-Y {} +X {}\n", img.height, img.width).as_bytes());
    let w = img.width;
    let mut line = vec![[0u8; 4]; w];
    for y in 0..img.height {
        for (o, p) in line.iter_mut().zip(img.row(y)) {
            *o = f32_to_rgbe(*p);
        }
        if !(8..0x8000).contains(&w) {
            for p in &line {
                out.extend_from_slice(p);
            }
            continue;
        }
        out.extend_from_slice(&[2, 2, (w >> 8) as u8, (w & 0xff) as u8]);
        for c in 0..4 {
            let vals: Vec<u8> = line.iter().map(|p| p[c]).collect();
            rle_channel(&vals, &mut out);
        }
    }
    out
}

/// Run-length encodes one channel of a scanline (runs of ≥ 3 equal bytes become runs).
fn rle_channel(vals: &[u8], out: &mut Vec<u8>) {
    let n = vals.len();
    let mut i = 0;
    while i < n {
        // Find the next run of at least 3.
        let mut j = i;
        let mut run_start = n;
        while j < n {
            let mut k = j + 1;
            while k < n && vals[k] == vals[j] && k - j < 127 {
                k += 1;
            }
            if k - j >= 3 {
                run_start = j;
                break;
            }
            j = k;
        }
        // Literals before the run.
        let mut s = i;
        while s < run_start {
            let len = (run_start - s).min(128);
            out.push(len as u8);
            out.extend_from_slice(&vals[s..s + len]);
            s += len;
        }
        if run_start == n {
            break;
        }
        let mut k = run_start + 1;
        while k < n && vals[k] == vals[run_start] && k - run_start < 127 {
            k += 1;
        }
        out.push(128 + (k - run_start) as u8);
        out.push(vals[run_start]);
        i = k;
    }
}
