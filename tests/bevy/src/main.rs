//! Loads glint's `--target bevy` bundles with Bevy's own KTX2 loader
//! (`bevy_image::ktx2::ktx2_buffer_to_image`, Bevy 0.20) and checks what Bevy's
//! `EnvironmentMapLight` needs from its two images: cube views (face count 6), a format
//! Bevy can filter without optional device features, the specular cube's full set of mips
//! as bake.json lists them (Bevy reads level `perceptual_roughness * (mips − 1)`), the
//! diffuse cube one level, and the texel data size the descriptor implies.
//!
//!   cargo run --manifest-path tests/bevy/Cargo.toml -- BUNDLE_DIR...
//!
//! Prints one line per file; exits 1 on any failure. Run by scripts/test.sh.

use bevy_image::ktx2_buffer_to_image;
use bevy_image::CompressedImageFormats;
use std::path::Path;
use wgpu_types::{Features, TextureFormatFeatureFlags, TextureViewDimension};

fn specular_levels(dir: &Path) -> Result<u32, String> {
    let json = std::fs::read_to_string(dir.join("bake.json")).map_err(|e| format!("bake.json: {e}"))?;
    let key = "\"specular_levels\":";
    let at = json.find(key).ok_or("bake.json has no specular_levels")? + key.len();
    json[at..]
        .trim_start()
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .and_then(|n| n.parse().ok())
        .ok_or_else(|| "bad specular_levels".to_string())
}

fn check(path: &Path, levels: u32) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let image = ktx2_buffer_to_image(&bytes, CompressedImageFormats::NONE, false)
        .map_err(|e| format!("Bevy's loader refuses it: {e:?}"))?;
    let desc = &image.texture_descriptor;
    let view = image
        .texture_view_descriptor
        .as_ref()
        .and_then(|v| v.dimension);
    if view != Some(TextureViewDimension::Cube) {
        return Err(format!("view dimension {view:?}, EnvironmentMapLight needs Cube"));
    }
    if desc.size.depth_or_array_layers != 6 {
        return Err(format!("{} layers, a cube has 6", desc.size.depth_or_array_layers));
    }
    let filterable = desc
        .format
        .guaranteed_format_features(Features::empty())
        .flags
        .contains(TextureFormatFeatureFlags::FILTERABLE);
    if !filterable {
        return Err(format!("{:?} is not filterable without device features", desc.format));
    }
    if desc.mip_level_count != levels {
        return Err(format!("{} mips, expected {levels}", desc.mip_level_count));
    }
    let texel = desc.format.block_copy_size(None).unwrap_or(0) as usize;
    let expected: usize = (0..levels)
        .map(|k| ((desc.size.width >> k).max(1) * (desc.size.height >> k).max(1)) as usize * 6 * texel)
        .sum();
    let got = image.data.as_ref().map(|d| d.len()).unwrap_or(0);
    if got != expected {
        return Err(format!("{got} bytes of texels, expected {expected}"));
    }
    Ok(format!(
        "{:?} cube {}x{}, {} mips",
        desc.format, desc.size.width, desc.size.height, desc.mip_level_count
    ))
}

fn main() {
    let mut failed = false;
    for dir in std::env::args().skip(1) {
        let dir = Path::new(&dir);
        let levels = match specular_levels(dir) {
            Ok(l) => l,
            Err(e) => {
                println!("{}: {e}", dir.display());
                failed = true;
                continue;
            }
        };
        for (file, mips) in [("specular.ktx2", levels), ("diffuse.ktx2", 1)] {
            let path = dir.join(file);
            match check(&path, mips) {
                Ok(s) => println!("ok {}: {s}", path.display()),
                Err(e) => {
                    println!("FAILED {}: {e}", path.display());
                    failed = true;
                }
            }
        }
    }
    std::process::exit(failed as i32);
}
