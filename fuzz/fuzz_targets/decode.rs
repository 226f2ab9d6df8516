//! Every environment decoder (.hdr, .pfm, .exr, .png/.jpg by magic) on arbitrary bytes:
//! an error or an image whose size matches its pixels, never a panic or a runaway
//! allocation. The first byte picks the file name the decoder is told.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else { return };
    let name = ["f.hdr", "f.pfm", "f.exr", "f.png"][pick as usize % 4];
    if let Ok(d) = glint_core::decode::decode_bytes(Path::new(name), bytes) {
        assert_eq!(d.image.pixels.len(), d.image.width * d.image.height);
    }
});
