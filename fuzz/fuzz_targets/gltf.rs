//! The glTF/GLB loader on arbitrary bytes (a .glb file, as the loader reads paths).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("glint-fuzz-{}.glb", std::process::id()));
    std::fs::write(&path, data).unwrap();
    if let Ok(m) = glint_scene::mesh::load_gltf(&path) {
        assert_eq!(m.positions.len(), m.normals.len());
    }
});
