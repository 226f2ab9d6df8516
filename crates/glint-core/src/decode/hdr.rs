//! Radiance RGBE (.hdr) decoding.
//!
//! Header: `#?RADIANCE` (or `#?RGBE`), variable lines, a blank line, then the resolution
//! line. All eight orientations of the resolution line are handled (`-Y H +X W` is the
//! common one: rows top to bottom, columns left to right); the result is always row 0 =
//! top, column 0 = left. Scanlines may be flat, old-style RLE or new-style (per-channel)
//! RLE. A texel decodes as m·2^(e−136) per channel (no +0.5 offset), as Mitsuba and
//! stb_image do; e = 0 is black.

use super::check_size;
use crate::{Error, Result, RgbImage};
use std::path::Path;

const MAX_HEADER: usize = 64 * 1024;

/// One axis of the resolution line: `-Y`, `+Y`, `-X` or `+X`.
#[derive(Clone, Copy)]
struct Axis {
    is_y: bool,
    positive: bool,
    len: usize,
}

fn parse_axis(path: &Path, sign_axis: &str, len: &str) -> Result<Axis> {
    let bad = || {
        Error::decode(
            path,
            format!("bad resolution line near '{sign_axis} {len}'"),
        )
    };
    let (positive, is_y) = match sign_axis {
        "-Y" => (false, true),
        "+Y" => (true, true),
        "-X" => (false, false),
        "+X" => (true, false),
        _ => return Err(bad()),
    };
    let len: u64 = len.parse().map_err(|_| bad())?;
    Ok(Axis {
        is_y,
        positive,
        len: len.min(u64::from(u32::MAX)) as usize,
    })
}

/// Reads the header lines up to the blank line (magic, FORMAT); the offset of the
/// resolution line.
fn read_header(path: &Path, bytes: &[u8]) -> Result<usize> {
    // Header lines up to the blank line, then the resolution line.
    let mut pos = 0;
    let mut format_ok = true;
    let mut first = true;
    loop {
        let end = bytes[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| {
                Error::decode(
                    path,
                    "truncated header (no blank line before the resolution)",
                )
            })?;
        let line = &bytes[pos..pos + end];
        pos += end + 1;
        if pos > MAX_HEADER {
            return Err(Error::decode(path, "header longer than 64 KiB"));
        }
        if first {
            if !(line.starts_with(b"#?")) {
                return Err(Error::decode(path, "wrong magic (not a Radiance file)"));
            }
            first = false;
            continue;
        }
        if line.is_empty() {
            break;
        }
        if let Some(f) = line.strip_prefix(b"FORMAT=") {
            format_ok = f.trim_ascii() == b"32-bit_rle_rgbe";
            if !format_ok {
                return Err(Error::decode(
                    path,
                    format!(
                        "unsupported pixel format '{}' (only 32-bit_rle_rgbe)",
                        String::from_utf8_lossy(f)
                    ),
                ));
            }
        }
    }
    let _ = format_ok;
    Ok(pos)
}

pub(super) fn decode(path: &Path, bytes: &[u8]) -> Result<RgbImage> {
    // Header lines up to the blank line, then the resolution line.
    let mut pos = read_header(path, bytes)?;
    let end = bytes[pos..]
        .iter()
        .position(|&b| b == b'\n')
        .ok_or_else(|| Error::decode(path, "truncated header (no resolution line)"))?;
    let res = String::from_utf8_lossy(&bytes[pos..pos + end]).to_string();
    pos += end + 1;
    let parts: Vec<&str> = res.split_whitespace().collect();
    if parts.len() != 4 {
        return Err(Error::decode(path, format!("bad resolution line '{res}'")));
    }
    let major = parse_axis(path, parts[0], parts[1])?;
    let minor = parse_axis(path, parts[2], parts[3])?;
    if major.is_y == minor.is_y {
        return Err(Error::decode(
            path,
            format!("bad resolution line '{res}' (axes repeat)"),
        ));
    }
    let (width, height) = if major.is_y {
        (minor.len, major.len)
    } else {
        (major.len, minor.len)
    };
    check_size(path, width as u64, height as u64)?;

    // Decode scanlines in file order: `major.len` scanlines of `minor.len` texels.
    let n_lines = major.len;
    let line_len = minor.len;
    let mut rgbe = vec![[0u8; 4]; n_lines * line_len];
    let mut data = &bytes[pos..];
    for (i, line) in rgbe.chunks_exact_mut(line_len).enumerate() {
        data = read_scanline(data, line).map_err(|msg| {
            Error::decode(
                path,
                format!("truncated or corrupt pixel data at scanline {i} of {n_lines}: {msg}"),
            )
        })?;
    }

    // Map file order to row 0 = top (+Y), column 0 = left (−X).
    let mut img = RgbImage::new(width, height);
    for (s, line) in rgbe.chunks_exact(line_len).enumerate() {
        for (t, px) in line.iter().enumerate() {
            let (x, y) = if major.is_y {
                let y = if major.positive { height - 1 - s } else { s };
                let x = if minor.positive { t } else { width - 1 - t };
                (x, y)
            } else {
                let x = if major.positive { s } else { width - 1 - s };
                let y = if minor.positive { height - 1 - t } else { t };
                (x, y)
            };
            *img.get_mut(x, y) = rgbe_to_f32(*px);
        }
    }
    Ok(img)
}

/// m·2^(e−136), e = 0 → black.
#[inline]
pub fn rgbe_to_f32(p: [u8; 4]) -> [f32; 3] {
    if p[3] == 0 {
        return [0.0; 3];
    }
    let exp = p[3] as i32 - 136;
    let f = if exp >= -126 {
        f32::from_bits(((exp + 127) as u32) << 23)
    } else {
        2f32.powi(exp)
    };
    [p[0] as f32 * f, p[1] as f32 * f, p[2] as f32 * f]
}

fn take(data: &[u8], n: usize) -> std::result::Result<(&[u8], &[u8]), String> {
    if data.len() < n {
        Err("unexpected end of file".into())
    } else {
        Ok(data.split_at(n))
    }
}

/// Reads one scanline into `out`; returns the rest of the data.
fn read_scanline<'a>(data: &'a [u8], out: &mut [[u8; 4]]) -> std::result::Result<&'a [u8], String> {
    let w = out.len();
    if (8..0x8000).contains(&w)
        && data.len() >= 4
        && data[0] == 2
        && data[1] == 2
        && data[2] & 0x80 == 0
    {
        let n = ((data[2] as usize) << 8) | data[3] as usize;
        if n != w {
            return Err(format!("RLE scanline length {n} != width {w}"));
        }
        let mut d = &data[4..];
        for c in 0..4 {
            let mut x = 0;
            while x < w {
                let (h, rest) = take(d, 1)?;
                d = rest;
                let count = h[0] as usize;
                if count > 128 {
                    let run = count - 128;
                    if x + run > w {
                        return Err("RLE run overflows the scanline".into());
                    }
                    let (v, rest) = take(d, 1)?;
                    d = rest;
                    for o in &mut out[x..x + run] {
                        o[c] = v[0];
                    }
                    x += run;
                } else {
                    if count == 0 || x + count > w {
                        return Err("RLE literal overflows the scanline".into());
                    }
                    let (v, rest) = take(d, count)?;
                    d = rest;
                    for (o, &b) in out[x..x + count].iter_mut().zip(v) {
                        o[c] = b;
                    }
                    x += count;
                }
            }
        }
        return Ok(d);
    }
    // Flat or old-style RLE: (1,1,1,n) repeats the previous texel n << shift times.
    let mut d = data;
    let mut x = 0;
    let mut shift = 0;
    while x < w {
        let (p, rest) = take(d, 4)?;
        d = rest;
        if p[0] == 1 && p[1] == 1 && p[2] == 1 {
            if x == 0 {
                return Err("old-style RLE repeat at the start of a scanline".into());
            }
            let n = (p[3] as usize) << shift;
            if x + n > w {
                return Err("old-style RLE run overflows the scanline".into());
            }
            let prev = out[x - 1];
            for o in &mut out[x..x + n] {
                *o = prev;
            }
            x += n;
            shift += 8;
        } else {
            out[x] = [p[0], p[1], p[2], p[3]];
            x += 1;
            shift = 0;
        }
    }
    Ok(d)
}
