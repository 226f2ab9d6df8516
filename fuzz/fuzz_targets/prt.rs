//! The .prt reader on arbitrary bytes.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(t) = glint_scene::prt::decode(Path::new("f.prt"), data) {
        assert_eq!(t.data.len(), t.vertices * (t.order + 1) * (t.order + 1));
    }
});
