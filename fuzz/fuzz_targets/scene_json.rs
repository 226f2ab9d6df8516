//! Scene files and cases on arbitrary JSON. The environment is replaced by a small map
//! written once, so that parsing goes past it into objects, materials and the camera.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

fn map() -> &'static PathBuf {
    static MAP: OnceLock<PathBuf> = OnceLock::new();
    MAP.get_or_init(|| {
        let p = std::env::temp_dir().join(format!("glint-fuzz-{}.hdr", std::process::id()));
        let mut img = glint_core::RgbImage::new(8, 4);
        img.pixels.iter_mut().for_each(|x| *x = [1.0, 0.5, 0.25]);
        std::fs::write(&p, glint_core::encode::encode_hdr(&img)).unwrap();
        p
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(mut v) = serde_json::from_slice::<serde_json::Value>(data) else { return };
    if let Some(o) = v.as_object_mut() {
        o.insert("env".into(), map().to_string_lossy().into_owned().into());
    }
    let file = std::env::temp_dir().join("scene.json");
    let _ = glint_scene::file::scene_from_value(&v, &file);
});
