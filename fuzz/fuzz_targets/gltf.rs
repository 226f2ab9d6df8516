//! The glTF/GLB loader on arbitrary bytes (a .glb file, as the loader reads paths):
//! geometry alone, and the whole asset — materials, textures with their samplers and
//! embedded images, cameras.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("glint-fuzz-{}.glb", std::process::id()));
    std::fs::write(&path, data).unwrap();
    if let Ok(m) = glint_scene::mesh::load_gltf(&path) {
        assert_eq!(m.positions.len(), m.normals.len());
    }
    use glint_scene::gltf_asset::{load_gltf_asset, GltfContent};
    if let Ok(asset) = load_gltf_asset(&path, GltfContent::Everything) {
        for part in &asset.parts {
            let n = part.mesh.positions.len();
            assert_eq!(part.mesh.normals.len(), n);
            assert!(part.mesh.uv0.is_empty() || part.mesh.uv0.len() == n);
            assert!(part.mesh.tangents.is_empty() || part.mesh.tangents.len() == n);
            // Every material evaluates (textures read) without panicking.
            let _ = part.material.at(&[[0.3, 0.7], [1.5, -0.2]], [1.0; 4]);
        }
        for c in &asset.cameras {
            let _ = c.camera(64, 48);
        }
    }
});
