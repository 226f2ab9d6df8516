//! `--target filament`: what `cmgen --deploy --format=ktx` gives a Filament app, in the
//! containers Filament loads (KTX 1.1: `Ktx1Bundle`, `ktxreader::Ktx1Reader`,
//! `Engine.createIblFromKtx1` / `createSkyFromKtx1` on the web).
//!
//! Followed (google/filament 1.53):
//! - tools/cmgen/src/cmgen.cpp `iblRoughnessPrefilter`: levels from the base size down to
//!   16×16 (`IBL_DEFAULT_MIN_LOD_SIZE`), level k of L prefiltered at perceptual roughness
//!   `lodToPerceptualRoughness(k/(L−1))` = 1 − √(1 − k/(L−1)), GGX α = r²
//!   ([`crate::ibl::RoughnessLadder::FilamentQuadratic`]); the pre-scaled SH stored as the
//!   `sh` key, one "r g b" line per coefficient; R11F_G11F_B10F texels.
//! - shaders/src/light_indirect.fs `perceptualRoughnessToLod`:
//!   `iblRoughnessOneLevel * r * (2 − r)`, with `iblRoughnessOneLevel = levels − 1`
//!   (ColorPassDescriptorSet.cpp `prepareAmbientLight`), and
//!   `textureLod(light_iblSpecular, r, lod)` with the world-space reflection vector:
//!   the cubes are in the world frame, OpenGL faces. cmgen reads a lat-long map with
//!   u = 0.5 + atan2(x, z)/2π (CubemapUtils `equirectangularToCubemap`) and mirrors x
//!   (`mirrorCubemap`, on by default), which together is glint's lat-long convention, so
//!   glint's world-frame cube is the one cmgen writes for the same file.
//! - `Irradiance_SphericalHarmonics(n)` = Σ sh_i·p_i(n) gives E/π: sh.txt and the `sh`
//!   key hold [`crate::sh::export::filament`]'s coefficients (as `cmgen --sh-shader`).
//!
//! Filament computes its own DFG term, so no LUT is written.

use super::{target_metadata, Target};
use crate::encode::ktx1::encode_ktx1_cube;
use crate::ibl::bundle::{
    finish_bundle, write_files, BakeJsonExtras, Bundle, FileSink, SourceInfo, WriteSettings,
};
use crate::sh::export::{filament, filament_text};
use crate::Result;
use web_time::Instant;

/// The `sh` value of ibl.ktx: the 9 pre-scaled coefficients, one "r g b" line each (what
/// cmgen writes and Filament's `Ktx1Bundle::getSphericalHarmonics` and filament.js's
/// `createIblFromKtx1` parse).
pub fn sh_metadata(bundle: &Bundle) -> String {
    filament(&bundle.sh)
        .iter()
        .map(|c| format!("{} {} {}\n", c[0] as f32, c[1] as f32, c[2] as f32))
        .collect()
}

pub(super) fn write(
    out_files: &mut dyn FileSink,
    bundle: &mut Bundle,
    source: &SourceInfo,
    out: WriteSettings,
    started: Instant,
) -> Result<Vec<&'static str>> {
    let t = Instant::now();
    let ladder = bundle.settings.target.ladder();
    let mut ibl_meta = target_metadata(
        Target::Filament,
        "GGX prefiltered radiance, world frame; sh: pre-scaled SH (E/pi)",
        Some(ladder),
    );
    ibl_meta.push(("sh".into(), sh_metadata(bundle)));
    let sky_meta = target_metadata(Target::Filament, "radiance (skybox), world frame", None);
    let files = vec![
        (
            "ibl.ktx",
            encode_ktx1_cube(out.format, &bundle.specular.levels, &ibl_meta)?,
        ),
        (
            "skybox.ktx",
            encode_ktx1_cube(out.format, &bundle.specular.levels[..1], &sky_meta)?,
        ),
        ("sh.txt", filament_text(&bundle.sh).into_bytes()),
    ];
    let names = write_files(out_files, &files)?;
    let extras = BakeJsonExtras {
        format: out.format.name(),
        diffuse: Some(
            "sh.txt and ibl.ktx's sh key: pre-scaled SH; Filament's sum gives E/pi, what it \
multiplies by the diffuse colour",
        ),
        dfg_layout: None,
    };
    finish_bundle(out_files, bundle, source, extras, names, (t, started))
}
