//! The KTX2 writer → reader round trip: a fuzzed small 2D image or cube with mips,
//! written by glint and read back by the ktx2 crate with the same header.
#![no_main]
use glint_core::encode::ktx2::{encode_ktx2, Ktx2Texture, TexelFormat};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() < 3 {
        return;
    }
    let size = 1usize << (data[0] % 5);
    let faces = if data[1] % 2 == 0 { 1 } else { 6 };
    let format = [TexelFormat::Rgba16f, TexelFormat::Rgba32f, TexelFormat::Rgb9e5][data[2] as usize % 3];
    let mut vals = data[3..].iter().map(|b| *b as f32 / 17.0).cycle();
    let levels: Vec<Vec<glint_core::RgbImage>> = (0..=(data[0] % 5) as usize)
        .map(|k| {
            (0..faces)
                .map(|_| {
                    let s = (size >> k).max(1);
                    let mut img = glint_core::RgbImage::new(s, s);
                    for p in img.pixels.iter_mut() {
                        *p = [vals.next().unwrap_or(0.0), vals.next().unwrap_or(0.0), vals.next().unwrap_or(0.0)];
                    }
                    img
                })
                .collect()
        })
        .collect();
    let bytes = encode_ktx2(&Ktx2Texture { format, levels: &levels, metadata: vec![] }).unwrap();
    let r = ktx2::Reader::new(&bytes[..]).expect("glint's KTX2 parses");
    let h = r.header();
    assert_eq!((h.pixel_width, h.face_count, h.level_count), (size as u32, faces, levels.len() as u32));
});
