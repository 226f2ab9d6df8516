//! `--target khronos`: the three textures of the Khronos glTF Sample Viewer's IBL.
//!
//! Followed (KhronosGroup/glTF-Sample-Viewer, source/Renderer/shaders/ibl.glsl):
//! - `getIBLRadianceGGX`: `lod = roughness * float(u_MipCount - 1)` with the material's
//!   perceptual roughness: level k of ggx.ktx2 holds r = k/(L−1), GGX α = r²
//!   ([`crate::ibl::RoughnessLadder::PerceptualLinear`]).
//! - `getSpecularSample` / `getDiffuseLight`: `textureLod(u_GGXEnvSampler,
//!   u_EnvRotation * reflection, lod)`: the cubes are indexed by the world direction
//!   (glTF's frame is glint's: right-handed, +Y up) turned by the viewer's
//!   `u_EnvRotation`, which is `rotateY(environmentRotation)` with the default
//!   `environmentRotation: 90.0` ("the front face of the environment is +Z"). The viewer's
//!   own cubes (`panoramaToCubeMap`, u = ½ + atan2(z, x)/2π) hold glint's lat-long
//!   direction R_y(−90°)·c at cube direction c, so that at the default rotation a world
//!   direction sees the map as glint does. ggx.ktx2 and lambertian.ktx2 are written the
//!   same way ([`crate::ibl::cubemap::turn_about_y`], one quarter turn): they replace the
//!   viewer's cubes with no change to its settings. OpenGL/KTX face orientation.
//! - `getIBLRadianceLambertian`: `(FmsEms + k_D) * irradiance` with k_D the diffuse
//!   colour: lambertian.ktx2 holds E/π.
//! - `f_ab = texture(u_GGXLUT, vec2(NdotV, roughness)).rg`: ggx_lut.ktx2, R = scale,
//!   G = bias of F0 (B = their sum, E_ss), texel centres at N·V = (i + ½)/N and perceptual
//!   roughness r = (j + ½)/N (GGX α = r²), row 0 first; rgba16f so WebGL filters it.

use super::{scaled, target_metadata, Target};
use crate::brdf::Distribution;
use crate::encode::ktx2::{encode_ktx2, Ktx2Texture, TexelFormat};
use crate::ibl::bundle::{
    finish_bundle, write_files, BakeJsonExtras, Bundle, FileSink, SourceInfo, WriteSettings,
    DFG_SAMPLES,
};
use crate::ibl::cubemap::turn_about_y;
use crate::ibl::dfg::dfg_grid;
use crate::{Result, RgbImage};
use web_time::Instant;

/// How ggx_lut.ktx2 is laid out (its metadata and bake.json).
pub const KHRONOS_LUT_LAYOUT: &str = "R = scale, G = bias of F0 (B = E_ss); texel (i, j): \
N.V = (i+0.5)/N, perceptual roughness r = (j+0.5)/N with GGX alpha = r^2; row 0 first";

/// The GGX LUT in the Sample Viewer's layout (texel-centred, perceptual roughness).
pub fn khronos_lut(size: usize, samples: u32) -> RgbImage {
    let centre = |k: usize| (k as f64 + 0.5) / size as f64;
    let grid = dfg_grid(size, Distribution::Ggx, samples, centre, |j| {
        centre(j).powi(2)
    });
    RgbImage {
        width: size,
        height: size,
        pixels: grid.iter().map(|e| e.map(|c| c as f32)).collect(),
    }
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
    // The viewer's cube frame: one quarter turn about +Y (module doc).
    let ggx: Vec<Vec<RgbImage>> = bundle
        .specular
        .levels
        .iter()
        .map(|l| turn_about_y(l, 1))
        .collect();
    let lambertian = vec![turn_about_y(
        &scaled(&bundle.irradiance, std::f32::consts::FRAC_1_PI),
        1,
    )];
    let lut = khronos_lut(bundle.settings.lut_size, DFG_SAMPLES);
    let tag = |content| target_metadata(Target::Khronos, content, None);
    let ggx_meta = target_metadata(
        Target::Khronos,
        "GGX prefiltered radiance, in the viewer's cube frame (read at rotateY(90 deg) * direction)",
        Some(ladder),
    );
    let files = vec![
        (
            "ggx.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: out.format,
                levels: &ggx,
                metadata: ggx_meta,
            })?,
        ),
        (
            "lambertian.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: out.format,
                levels: &lambertian,
                metadata: tag(
                    "E/pi (Lambertian radiance for albedo 1), in the viewer's cube frame",
                ),
            })?,
        ),
        (
            "ggx_lut.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: TexelFormat::Rgba16f,
                levels: &[vec![lut]],
                metadata: tag(KHRONOS_LUT_LAYOUT),
            })?,
        ),
    ];
    let names = write_files(out_files, &files)?;
    let extras = BakeJsonExtras {
        format: out.format.name(),
        diffuse: Some("lambertian.ktx2: E/pi, what the viewer multiplies by the diffuse colour"),
        dfg_layout: Some(KHRONOS_LUT_LAYOUT),
    };
    finish_bundle(out_files, bundle, source, extras, names, (t, started))
}
