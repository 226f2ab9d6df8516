//! Bake targets: what each engine's runtime reads from an IBL bake, and one writer per
//! target. The bake itself ([`super::bundle::bake_bundle`]) is the same for all; a target
//! fixes the microfacet model, the roughness ladder, the diffuse quantity, the frame of
//! the cube faces, the formats the engine can sample, and the files. docs/engines.md
//! cites, per target, the engine source lines followed.
//!
//! | target | specular | diffuse | frame of the cubes | other files |
//! |---|---|---|---|---|
//! | glint | model of the bake, [`RoughnessLadder::TexelMatched`] | irradiance E | world | dfg.ktx2/.exr, sh.json |
//! | bevy | GGX, [`RoughnessLadder::PerceptualLinear`] | E/π | z mirrored (Bevy negates z) | — |
//! | khronos | GGX, perceptual-linear | E/π (Lambertian cube) | the viewer's (world turned 90° about +Y, its default `environmentRotation`) | GGX LUT |
//! | filament | GGX, [`RoughnessLadder::FilamentQuadratic`] (KTX 1.1) | pre-scaled SH (E/π) | world | skybox, sh.txt |
//! | three | — | — | — | LightProbe JSON in three.js's frame |

mod bevy;
mod filament;
mod glint;
mod khronos;
mod three;

use super::bundle::{Bundle, SourceInfo, WriteSettings};
use super::ladder::{RoughnessLadder, TEXEL_MATCHED_LAST_FACE};
use crate::brdf::Distribution;
use crate::encode::ktx2::TexelFormat;
use crate::{Error, Result, RgbImage};

/// The engine a bake is for (`glint bake --target`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Target {
    /// glint's own bundle (its renderer, and any engine that reads glint's metadata).
    #[default]
    Glint,
    /// Bevy 0.20 `EnvironmentMapLight` (specular and diffuse KTX2 cubes).
    Bevy,
    /// The Khronos glTF Sample Viewer (GGX and Lambertian cubes, GGX LUT).
    Khronos,
    /// Filament: cmgen's deploy files (ibl.ktx with the SH, skybox.ktx, sh.txt; KTX 1.1).
    Filament,
    /// three.js: a `LightProbe` (order-2 SH) in three.js's frame.
    Three,
}

impl Target {
    /// Every target, in a fixed order.
    pub const ALL: [Target; 5] = [
        Target::Glint,
        Target::Bevy,
        Target::Khronos,
        Target::Filament,
        Target::Three,
    ];

    /// The name `--target` takes.
    pub fn name(self) -> &'static str {
        match self {
            Target::Glint => "glint",
            Target::Bevy => "bevy",
            Target::Khronos => "khronos",
            Target::Filament => "filament",
            Target::Three => "three",
        }
    }

    /// Parses a target name.
    pub fn parse(s: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == s)
    }

    /// The engine and the version whose code the target follows.
    pub fn engine(self) -> &'static str {
        match self {
            Target::Glint => "glint",
            Target::Bevy => "Bevy 0.20 (bevy_pbr light_probe/environment_map.wesl)",
            Target::Khronos => "Khronos glTF Sample Viewer (source/Renderer/shaders/ibl.glsl)",
            Target::Filament => {
                "Filament 1.53 (cmgen iblRoughnessPrefilter, light_indirect.fs perceptualRoughnessToLod)"
            }
            Target::Three => "three.js r187 (LightProbe, SphericalHarmonics3, equirectUv)",
        }
    }

    /// The roughness ladder the engine's lookup reads.
    pub fn ladder(self) -> RoughnessLadder {
        match self {
            Target::Glint | Target::Three => RoughnessLadder::TexelMatched,
            Target::Bevy | Target::Khronos => RoughnessLadder::PerceptualLinear,
            Target::Filament => RoughnessLadder::FilamentQuadratic,
        }
    }

    /// Face size of the specular cube's last level for a level-0 face of `size`. glint's
    /// texel-matched ladder ends at 4×4 faces, where its roughness reaches 1. The engines read level r·(L−1) for whatever L the
    /// file has, so the chain stops at 16×16 faces (or `size`, if smaller): on the
    /// perceptual ladder the rough levels of a full chain land on 4×4 … 1×1 faces, whose
    /// bilinear reconstruction of the lobe alone is off by 3% (measured at α = 0.51 on
    /// 4×4), while with 16×16 last faces the engines' lookups match the brute-force
    /// convolution within 2% (measured worst 1.8%, at α = 1; tests/targets.rs). Filament's
    /// cmgen stops at 16×16 too (`IBL_DEFAULT_MIN_LOD_SIZE`).
    pub fn min_face(self, size: usize) -> usize {
        match self {
            Target::Glint | Target::Three => size.min(TEXEL_MATCHED_LAST_FACE),
            Target::Bevy | Target::Khronos | Target::Filament => size.min(16),
        }
    }

    /// The texel format when none is asked for: R11F_G11F_B10F for Filament (what cmgen
    /// writes), rgba16f for the others.
    pub fn default_format(self) -> TexelFormat {
        match self {
            Target::Filament => TexelFormat::R11g11b10f,
            _ => TexelFormat::Rgba16f,
        }
    }

    /// The microfacet model when none is asked for.
    pub fn default_model(self) -> Distribution {
        match self {
            Target::Glint | Target::Three => Distribution::Beckmann,
            Target::Bevy | Target::Khronos | Target::Filament => Distribution::Ggx,
        }
    }

    /// Whether the target writes a prefiltered specular cube.
    pub fn needs_specular(self) -> bool {
        !matches!(self, Target::Three)
    }

    /// Checks that the engine can use a bake of `model` stored as `format`.
    pub fn check(self, model: Distribution, format: TexelFormat) -> Result<()> {
        self.check_model(model)?;
        self.check_format(format)
    }

    /// Checks that the engine reads prefiltered cubes of `model`.
    pub fn check_model(self, model: Distribution) -> Result<()> {
        let engine_model = matches!(self, Target::Bevy | Target::Khronos | Target::Filament);
        if engine_model && model != Distribution::Ggx {
            return Err(Error::setting(
                "model",
                format!(
                    "the {} target reads GGX prefiltered cubes: the model must be ggx",
                    self.name()
                ),
            ));
        }
        Ok(())
    }

    /// Checks that the engine can sample textures of `format`.
    pub fn check_format(self, format: TexelFormat) -> Result<()> {
        if self == Target::Bevy && format == TexelFormat::Rgba32f {
            return Err(Error::setting(
                "format",
                "Bevy cannot filter rgba32f textures without the float32-filterable device \
feature; rgba16f or rgb9e5 for the bevy target",
            ));
        }
        if self == Target::Filament && !crate::encode::ktx1::filament_ibl_format(format) {
            let why = if crate::encode::ktx1::gl_header(format).is_none() {
                "Filament's KTX1 reader has no pixel type for it (ktxreader toPixelDataType)"
            } else {
                "filament.js createIblFromKtx1 expects R11F_G11F_B10F or RGB32F"
            };
            return Err(Error::setting(
                "format",
                format!(
                    "{} for the filament target: {why}; r11g11b10f (cmgen's) or rgba32f",
                    format.name()
                ),
            ));
        }
        Ok(())
    }
}

/// `faces` × `scale` (E → E/π for the engines that read the Lambertian radiance).
pub(super) fn scaled(faces: &[RgbImage], scale: f32) -> Vec<RgbImage> {
    faces
        .iter()
        .map(|f| RgbImage {
            width: f.width,
            height: f.height,
            pixels: f.pixels.iter().map(|p| p.map(|c| c * scale)).collect(),
        })
        .collect()
}

/// The KTX metadata of a target's file: the writer, `glint.target`,
/// `glint.content` and, for the specular cube, `glint.roughness_mapping`.
pub(super) fn target_metadata(
    target: Target,
    content: &str,
    ladder: Option<RoughnessLadder>,
) -> Vec<(String, String)> {
    let mut m = vec![
        ("glint.target".to_string(), target.name().to_string()),
        ("glint.content".to_string(), content.to_string()),
    ];
    if let Some(l) = ladder {
        m.push(("glint.roughness_mapping".into(), l.description().into()));
    }
    super::bundle::metadata(m)
}

/// Writes `bundle` as `target` expects into `dir` (which must exist), each file
/// atomically, bake.json last. Returns the names written.
pub(super) fn write(
    target: Target,
    out_files: &mut dyn super::bundle::FileSink,
    bundle: &mut Bundle,
    source: &SourceInfo,
    out: WriteSettings,
    started: web_time::Instant,
) -> Result<Vec<&'static str>> {
    target.check_format(out.format)?;
    match target {
        Target::Glint => glint::write(out_files, bundle, source, out, started),
        Target::Bevy => bevy::write(out_files, bundle, source, out, started),
        Target::Khronos => khronos::write(out_files, bundle, source, out, started),
        Target::Filament => filament::write(out_files, bundle, source, out, started),
        Target::Three => three::write(out_files, bundle, source, started),
    }
}
