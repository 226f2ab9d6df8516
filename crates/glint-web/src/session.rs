//! What the page does, without the browser: prepare a scene for the real-time renderer,
//! bake a map for an engine into a .zip, and write the map's SH as three.js or Filament
//! text. Each is the library entry point `glint render`, `glint bake` and `glint sh` call,
//! with their defaults, so the page's outputs are the CLI's bytes (the browser test checks
//! it). Input files are read through `glint_core::files`: the page provides them first.

use crate::zip::zip_stored;
use glint::bake::{bake_into, BakeSettings};
use glint::realtime::{prepare, Prepared};
use glint::sh::{compute, ShSettings};
use glint_core::envmap::{EnvMap, LatLongRows, LoadOptions};
use glint_core::ibl::bundle::{BundleSettings, WriteSettings};
use glint_core::ibl::target::Target;
use glint_core::lights::AUTO_THRESHOLD;
use glint_core::sh::export;
use glint_core::sh::window::Window;
use glint_core::{Error, Result};
use std::path::Path;

use crate::options::PageOptions;

/// The scene and its bakes for the renderer, as `glint render` prepares them (CPU bakes).
pub fn prepare_page(options: &PageOptions) -> Result<Prepared> {
    let (request, settings) = options.settings()?;
    prepare(&request, &settings, None)
}

/// `glint bake MAP --target TARGET`'s settings (every flag at its default).
pub fn bake_settings(target: Target) -> BakeSettings {
    BakeSettings {
        bundle: BundleSettings {
            model: target.default_model(),
            target,
            ..BundleSettings::default()
        },
        write: WriteSettings {
            format: target.default_format(),
            previews: false,
        },
        layout: None,
        rows: LatLongRows::Centre,
        extract: None,
    }
}

/// The bundle `glint bake MAP --target TARGET` writes, as a stored .zip of its files (no
/// folder inside); `stage` is told each stage's name.
pub fn bake_zip(map: &Path, target: &str, stage: &dyn Fn(&str)) -> Result<Vec<u8>> {
    let target = Target::parse(target).ok_or_else(|| {
        Error::setting(
            "target",
            format!("'{target}': expected glint, bevy, khronos, filament or three"),
        )
    })?;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    bake_into(map, &mut files, &bake_settings(target), None, stage)?;
    zip_stored(&files)
}

/// The map's order-2 radiance SH as `glint sh MAP --format three` (27 numbers for
/// three.js's SphericalHarmonics3.fromArray) or `--format filament` (Filament's
/// IndirectLight irradiance text) prints it.
pub fn sh_text(map: &Path, format: &str) -> Result<String> {
    let loaded = EnvMap::load(
        map,
        LoadOptions {
            layout: None,
            rows: LatLongRows::Centre,
        },
    )?;
    let settings = ShSettings {
        order: 2,
        report: false,
        target_error: None,
        extract: None,
        light_threshold: AUTO_THRESHOLD,
        rotate_y: 0.0,
        window: Window::None,
        irradiance: false,
    };
    let res = compute(map, &loaded, &settings, &|_| {})?;
    match format {
        "three" => Ok(export::three_js_text(&res.radiance)),
        "filament" => Ok(export::filament_text(&res.radiance)),
        f => Err(Error::setting(
            "format",
            format!("'{f}': expected three or filament"),
        )),
    }
}

/// One line about the map at `path`: its size and layout, and the NaN, infinite or
/// negative texels the decoder set to 0 (decoding errors as glint's one-line messages).
pub fn describe_map(path: &Path) -> Result<String> {
    let loaded = EnvMap::load(
        path,
        LoadOptions {
            layout: None,
            rows: LatLongRows::Centre,
        },
    )?;
    let name = path
        .file_name()
        .unwrap_or(path.as_os_str())
        .to_string_lossy();
    let mut line = format!(
        "{name}: {}x{} {}",
        loaded.width,
        loaded.height,
        loaded.env.layout().name()
    );
    if loaded.invalid_texels > 0 {
        line += &format!(
            ", {} NaN, infinite or negative texels set to 0",
            loaded.invalid_texels
        );
    }
    Ok(line)
}
