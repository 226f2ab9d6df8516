//! `--target bevy`: the two cubes of Bevy 0.20's `EnvironmentMapLight`.
//!
//! Followed (bevy_pbr, crates/bevy_pbr/src/light_probe/environment_map.wesl,
//! `compute_radiances`):
//! - `radiance_level = perceptual_roughness * f32(smallest_specular_mip_level)`: level k
//!   of specular.ktx2 holds perceptual roughness k/(L−1), GGX α = r²
//!   ([`crate::ibl::RoughnessLadder::PerceptualLinear`]).
//! - `irradiance_sample_dir.z = -irradiance_sample_dir.z` ("cube maps are left-handed"),
//!   the same for the radiance direction: both cubes are written z-mirrored
//!   ([`crate::ibl::cubemap::mirror_z`]) so that Bevy sees the map in the world frame.
//! - `out.diffuse = (FmsEms + kD) * radiances.irradiance` with kD = diffuse colour · …:
//!   diffuse.ktx2 holds E/π, the radiance a white Lambertian surface reflects.
//! - Formats: rgba16f or rgb9e5 (rgba32f needs a device feature; refused).
//!
//! Bevy computes its own DFG term, so no LUT is written.

use super::{scaled, target_metadata, Target};
use crate::encode::ktx2::{encode_ktx2, Ktx2Texture};
use crate::ibl::bundle::{
    finish_bundle, write_files, BakeJsonExtras, Bundle, FileSink, SourceInfo, WriteSettings,
};
use crate::ibl::cubemap::mirror_z;
use crate::{Result, RgbImage};
use web_time::Instant;

pub(super) fn write(
    out_files: &mut dyn FileSink,
    bundle: &mut Bundle,
    source: &SourceInfo,
    out: WriteSettings,
    started: Instant,
) -> Result<Vec<&'static str>> {
    let t = Instant::now();
    let ladder = bundle.settings.target.ladder();
    let specular: Vec<Vec<RgbImage>> = bundle.specular.levels.iter().map(|l| mirror_z(l)).collect();
    let diffuse = vec![mirror_z(&scaled(
        &bundle.irradiance,
        std::f32::consts::FRAC_1_PI,
    ))];
    let tag = |content| target_metadata(Target::Bevy, content, Some(ladder));
    let files = vec![
        (
            "specular.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: out.format,
                levels: &specular,
                metadata: tag("GGX prefiltered radiance, faces z-mirrored for Bevy's lookup"),
            })?,
        ),
        (
            "diffuse.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: out.format,
                levels: &diffuse,
                metadata: tag("E/pi (Lambertian radiance for albedo 1), faces z-mirrored"),
            })?,
        ),
    ];
    let names = write_files(out_files, &files)?;
    let extras = BakeJsonExtras {
        format: out.format.name(),
        diffuse: Some("diffuse.ktx2: E/pi, what Bevy multiplies by the diffuse colour"),
        dfg_layout: None,
    };
    finish_bundle(out_files, bundle, source, extras, names, (t, started))
}
