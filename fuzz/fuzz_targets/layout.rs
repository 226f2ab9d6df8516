//! Layout detection and conversion: an image of fuzzed size and texels (NaN and Inf
//! included) read as an environment in any layout, then converted to a small cube.
#![no_main]
use glint_core::envmap::{EnvMap, LatLongRows, Layout};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if data.len() < 3 {
        return;
    }
    let (w, h) = (data[0] as usize % 64 + 1, data[1] as usize % 64 + 1);
    let layout = match data[2] % 6 {
        0 => None,
        k => Some(Layout::ALL[k as usize - 1]),
    };
    let floats: Vec<f32> = data[3..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    let mut img = glint_core::RgbImage::new(w, h);
    for (i, p) in img.pixels.iter_mut().enumerate() {
        for c in 0..3 {
            p[c] = floats.get(3 * i + c).copied().unwrap_or(0.0);
        }
    }
    if let Ok(env) = EnvMap::from_image(Path::new("f.hdr"), img, layout, LatLongRows::Centre) {
        let _ = env.convert(Layout::Faces, 4, LatLongRows::Centre);
    }
});
