//! Flags shared by several commands, parsed at the edge into the libraries' plain settings:
//! [`FrameArgs`] (what a real-time frame draws, over a named preset) for `render`, `view`
//! and `validate`; the value parsers of `--size` and `--extract-lights`; and the mapping of
//! the libraries' setting errors to the flags that set them.

use anyhow::{anyhow, Result};
use clap::{Args, ValueEnum};
use glint_core::brdf::Scattering;
use glint_core::lights::{LightCount, MAX_LIGHTS};
use glint_gpu::frame::{FrameSettings, Specular, Tonemap};
use glint_scene::{SceneRequest, SceneSource};
use std::path::PathBuf;

/// A named [`FrameSettings`] preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// `render` and `view`: the split-sum specular, one shading sample per pixel.
    Interactive,
    /// `validate`: FIS with 64 samples (the scattering, like every preset's, is the scene's).
    Validate,
    /// The most accurate stills: `validate`, shaded per MSAA sample and supersampled 2×.
    Quality,
}

impl Preset {
    /// Its settings.
    pub fn settings(self) -> FrameSettings {
        match self {
            Preset::Interactive => FrameSettings::interactive(),
            Preset::Validate => FrameSettings::validate(),
            Preset::Quality => FrameSettings::quality(),
        }
    }
}

/// The specular term on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SpecularArg {
    /// One prefiltered lookup in the dominant direction.
    SplitSum,
    /// Filtered importance sampling of the BRDF over the prefiltered chain (slower, exact
    /// lobe shape at grazing angles).
    Fis,
}

/// The tone mapper on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TonemapArg {
    /// ACES filmic (Narkowicz 2015 fit).
    Aces,
    /// Khronos PBR Neutral.
    #[value(alias = "pbr-neutral", alias = "khronos")]
    Neutral,
    /// Clamp only.
    None,
}

impl From<TonemapArg> for Tonemap {
    fn from(t: TonemapArg) -> Tonemap {
        match t {
            TonemapArg::Aces => Tonemap::Aces,
            TonemapArg::Neutral => Tonemap::Neutral,
            TonemapArg::None => Tonemap::None,
        }
    }
}

/// FIS samples of `--specular fis` where neither `--fis-samples` nor the preset gives a
/// count.
pub const DEFAULT_FIS_SAMPLES: u32 = 16;

/// What a real-time frame draws: a preset, changed by the flags given (every command's
/// default preset is its own: `validate` for validate, `interactive` for the others).
#[derive(Args, Clone, Debug, Default, PartialEq)]
pub struct FrameArgs {
    /// Settings preset the flags below change (default: validate for `glint validate`,
    /// interactive otherwise).
    #[arg(long, value_enum)]
    pub preset: Option<Preset>,
    /// Specular term (default: the preset's; split-sum for interactive, fis for validate).
    #[arg(long, value_enum)]
    pub specular: Option<SpecularArg>,
    /// BRDF samples per pixel of --specular fis (1..=256; default: the preset's, else 16).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub fis_samples: Option<u32>,
    /// Leave out the specular term.
    #[arg(long)]
    pub no_specular: bool,
    /// Leave out the diffuse (SH or PRT) term.
    #[arg(long)]
    pub no_diffuse: bool,
    /// Black background instead of the environment.
    #[arg(long)]
    pub no_skybox: bool,
    /// No shadow maps for the extracted lights.
    #[arg(long)]
    pub no_shadows: bool,
    /// No specular occlusion of meshes (on by default: the specular lobe's share that
    /// the mesh's PRT visibility finds occluded takes the mesh's own baked radiance;
    /// docs/realtime.md, "Specular occlusion").
    #[arg(long)]
    pub no_specular_occlusion: bool,
    /// No specular antialiasing of meshes (each pixel's lobe widened by the spread of the
    /// mesh's normals over it; docs/realtime.md, "Specular antialiasing").
    #[arg(long)]
    pub no_specular_aa: bool,
    /// No reflection rays against the mesh itself in the specular occlusion of polished
    /// meshes (the SH occlusion and self radiance instead; docs/realtime.md, "Ray-traced
    /// self reflections").
    #[arg(long)]
    pub no_reflection_rays: bool,
    /// No reflection rays between objects (each object's reflections show the environment
    /// only; docs/realtime.md, "Light between objects").
    #[arg(long)]
    pub no_scene_rays: bool,
    /// Meshes shaded once per MSAA sample, not once per pixel (4 shading samples per pixel
    /// at 4× MSAA, 4–7× the mesh pass on llvmpipe; docs/realtime.md, "Per-sample
    /// shading").
    #[arg(long)]
    pub sample_shading: bool,
    /// Frames rendered at K × the image size per axis and box-filtered down, before
    /// exposure and tone mapping (1..=4; K² times the frame's cost; docs/realtime.md,
    /// "Supersampling"; default: the preset's).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=4))]
    pub supersample: Option<u32>,
    /// MSAA samples, 1 or 4 (default 4).
    #[arg(long, value_parser = ["1", "4"])]
    pub msaa: Option<String>,
    /// Exposure in stops (scale 2^EV; default 0).
    #[arg(long, allow_negative_numbers = true)]
    pub exposure: Option<f32>,
    /// Tone mapper of PNG output (default aces).
    #[arg(long, value_enum)]
    pub tonemap: Option<TonemapArg>,
}

impl FrameArgs {
    /// The settings: `default`'s preset (unless `--preset` names another) changed by the
    /// flags given.
    pub fn settings(&self, default: Preset) -> FrameSettings {
        let mut f = self.preset.unwrap_or(default).settings();
        let preset_fis = f.specular.fis_samples();
        let fis = self.fis_samples.unwrap_or(if preset_fis > 0 {
            preset_fis
        } else {
            DEFAULT_FIS_SAMPLES
        });
        match self.specular {
            Some(SpecularArg::SplitSum) => f.specular = Specular::SplitSum,
            Some(SpecularArg::Fis) => f.specular = Specular::Fis(fis),
            None if self.fis_samples.is_some() && preset_fis > 0 => f.specular = Specular::Fis(fis),
            None => {}
        }
        if self.no_specular {
            f.specular = Specular::Off;
        }
        f.diffuse &= !self.no_diffuse;
        f.skybox &= !self.no_skybox;
        f.shadows &= !self.no_shadows;
        f.specular_occlusion &= !self.no_specular_occlusion;
        f.specular_aa &= !self.no_specular_aa;
        f.reflection_rays &= !self.no_reflection_rays;
        f.scene_rays &= !self.no_scene_rays;
        f.sample_shading |= self.sample_shading;
        if let Some(k) = self.supersample {
            f.supersample = k;
        }
        if let Some(m) = &self.msaa {
            f.msaa = if m == "1" { 1 } else { 4 };
        }
        if let Some(ev) = self.exposure {
            f.exposure_ev = ev;
        }
        if let Some(t) = self.tonemap {
            f.tonemap = t.into();
        }
        f
    }
}

/// The flag that sets a settings field of the libraries (`glint_core::Error::Setting`):
/// `--` and the field with `-` for `_`, but for the fields set by a flag of another name.
pub fn flag_of(field: &str) -> String {
    match field {
        "lights" => "--light".into(),
        "specular" => "--fis-samples".into(),
        "exposure_ev" => "--exposure".into(),
        "max_spp" => "--spp-limit".into(),
        _ => format!("--{}", field.replace('_', "-")),
    }
}

/// How every command names a scene (render, view, trace, bench frame): `--scene` (a
/// built-in scene, a mesh or a scene file) or `--cases FILE --case NAME`, the map of
/// built-in scenes and meshes, its rotation, the image size and an optional ground.
#[derive(Args, Clone, Debug)]
pub struct SceneSourceArgs {
    /// Built-in scene (paper, paper-teapot, paper-glass), a mesh (.obj, .gltf, .glb) or a
    /// scene JSON file (one case of a cases.json).
    #[arg(long, default_value = "paper")]
    pub scene: String,
    /// A cases.json (with --case): that case with its camera, instead of --scene.
    #[arg(long, requires = "case")]
    pub cases: Option<PathBuf>,
    /// Case name in --cases.
    #[arg(long, requires = "cases")]
    pub case: Option<String>,
    /// Environment map for built-in scenes and meshes (default: the bundled
    /// venice_sunset_1k.hdr).
    #[arg(long)]
    pub env: Option<PathBuf>,
    /// Lat-long row placement of --env: centre or poles.
    #[arg(long, value_enum, default_value = "centre")]
    pub latlong_rows: crate::cli::sh::RowsArg,
    /// Environment rotation about +Y in degrees (default: the scene's).
    #[arg(long)]
    pub env_rotation: Option<f64>,
    /// Image size WxH (default: 1280x720 for built-in scenes and meshes, the scene's own
    /// otherwise).
    #[arg(long)]
    pub size: Option<String>,
    /// Add a shadow-catching ground plane under the objects (12×12 units, diffuse, of
    /// this albedo; default 0.5).
    #[arg(long, value_name = "ALBEDO", num_args = 0..=1, default_missing_value = "0.5")]
    pub ground: Option<f64>,
    /// Render through the glTF's camera N (0-based, among those its scene's nodes
    /// instance; default: its first camera, else a framing of its bounds).
    #[arg(long, value_name = "N")]
    pub camera: Option<usize>,
    /// Scattering of the microfacet materials in every renderer (default: the scene's;
    /// `multiple` for built-in scenes, meshes and scene files, `single` for cases with a
    /// Mitsuba reference; docs/conventions.md, "Scattering").
    #[arg(long, value_enum)]
    pub scattering: Option<ScatteringArg>,
}

/// `--scattering`: the microfacet materials' single scattering, or single scattering with
/// the energy compensation (glint_core::brdf::scattering).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ScatteringArg {
    /// The model as written (Mitsuba's references, the paper): rough metals lose the
    /// energy of the microfacets' inter-reflections.
    Single,
    /// Energy-compensated: a white rough metal reflects all the light.
    Multiple,
}

impl From<ScatteringArg> for Scattering {
    fn from(s: ScatteringArg) -> Scattering {
        match s {
            ScatteringArg::Single => Scattering::Single,
            ScatteringArg::Multiple => Scattering::Multiple,
        }
    }
}

impl SceneSourceArgs {
    /// The scene these arguments name.
    pub fn source(&self) -> SceneSource {
        match (&self.cases, &self.case) {
            (Some(cases), Some(case)) => SceneSource::Case {
                cases: cases.clone(),
                name: case.clone(),
            },
            _ => SceneSource::from_name(&self.scene),
        }
    }

    /// The request: the scene and its adjustments.
    pub fn request(&self) -> Result<SceneRequest> {
        Ok(SceneRequest {
            source: self.source(),
            environment: self.env.clone(),
            rows: self.latlong_rows.into(),
            rotation_deg: self.env_rotation,
            size: self.size.as_deref().map(parse_size).transpose()?,
            ground: self.ground,
            camera: self.camera,
            scattering: self.scattering.map(Into::into),
        })
    }
}

/// `--size WxH`: sides in 1..= the image-side limit in force (`--max-image-side`).
pub fn parse_size(s: &str) -> Result<(usize, usize)> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| anyhow!("--size must be WxH, e.g. 1280x720, not '{s}'"))?;
    let side = |v: &str, what: &str| -> Result<usize> {
        v.trim()
            .parse()
            .map_err(|_| anyhow!("--size: bad {what} '{v}'"))
    };
    let (w, h) = (side(w, "width")?, side(h, "height")?);
    let max = glint_core::limits::current().max_image_side as usize;
    if w == 0 || h == 0 || w > max || h > max {
        anyhow::bail!(
            "--size {s}: width and height must be in 1..={max} (--max-image-side raises it)"
        );
    }
    Ok((w, h))
}

/// `--extract-lights auto|K|off`: None for off.
pub fn parse_extract_lights(s: &str) -> Result<Option<LightCount>> {
    match s {
        "off" => Ok(None),
        _ => parse_light_count(s).map(Some),
    }
}

/// `--extract-lights auto|K` (commands where leaving the flag out means off).
pub fn parse_light_count(s: &str) -> Result<LightCount> {
    match s {
        "auto" => Ok(LightCount::Auto),
        _ => match s.parse::<usize>() {
            Ok(n) if (1..=MAX_LIGHTS).contains(&n) => Ok(LightCount::Count(n)),
            _ => Err(anyhow!(
                "--extract-lights: expected auto, off or a count 1..={MAX_LIGHTS}, got {s:?}"
            )),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Wrap {
        #[command(flatten)]
        a: FrameArgs,
    }

    fn settings(args: &[&str], default: Preset) -> FrameSettings {
        let mut argv = vec!["glint"];
        argv.extend(args);
        Wrap::try_parse_from(argv).unwrap().a.settings(default)
    }

    /// No flags: the command's preset; flags change only what they name; `--specular fis`
    /// takes the preset's FIS count where it has one, else 16.
    #[test]
    fn flags_change_the_preset() {
        assert_eq!(
            settings(&[], Preset::Interactive),
            FrameSettings::interactive()
        );
        assert_eq!(settings(&[], Preset::Validate), FrameSettings::validate());
        assert_eq!(
            settings(&["--preset", "quality"], Preset::Validate),
            FrameSettings::quality()
        );
        assert_eq!(
            settings(&["--specular", "fis"], Preset::Interactive).specular,
            Specular::Fis(16)
        );
        assert_eq!(
            settings(&["--specular", "fis"], Preset::Validate).specular,
            Specular::Fis(64)
        );
        assert_eq!(
            settings(&["--fis-samples", "32"], Preset::Validate).specular,
            Specular::Fis(32)
        );
        assert_eq!(
            settings(&["--fis-samples", "32"], Preset::Interactive).specular,
            Specular::SplitSum
        );
        assert_eq!(
            settings(&["--specular", "split-sum"], Preset::Validate).specular,
            Specular::SplitSum
        );
        let f = settings(
            &[
                "--no-shadows",
                "--supersample",
                "3",
                "--msaa",
                "1",
                "--tonemap",
                "neutral",
            ],
            Preset::Interactive,
        );
        assert_eq!(
            f,
            FrameSettings {
                shadows: false,
                supersample: 3,
                msaa: 1,
                tonemap: Tonemap::Neutral,
                ..FrameSettings::interactive()
            }
        );
        assert!(Wrap::try_parse_from(["glint", "--supersample", "5"]).is_err());
        assert!(Wrap::try_parse_from(["glint", "--msaa", "2"]).is_err());
    }

    #[test]
    fn sizes_and_light_counts_parse_or_name_their_flag() {
        assert_eq!(parse_size("640x360").unwrap(), (640, 360));
        for bad in ["12", "0x10", "axb"] {
            assert!(parse_size(bad).unwrap_err().to_string().contains("--size"));
        }
        assert_eq!(parse_extract_lights("off").unwrap(), None);
        assert_eq!(
            parse_extract_lights("3").unwrap(),
            Some(LightCount::Count(3))
        );
        assert!(parse_extract_lights("0")
            .unwrap_err()
            .to_string()
            .contains("--extract-lights"));
    }
}
