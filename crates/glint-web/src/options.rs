//! The page's panel as plain data: what the user chose (JSON from the page's script,
//! checked here at the edge, one-line errors naming the field), and the scene request and
//! real-time settings it stands for. Every field left out keeps `glint render`'s default,
//! so the page and `glint render` of the same scene, size and settings draw the same image.

use glint::realtime::{PrtSource, RealtimeSettings};
use glint_core::lights::{ExtractSettings, LightCount, AUTO_THRESHOLD, MAX_LIGHTS};
use glint_core::{Error, Result};
use glint_gpu::{FrameSettings, Specular, Tonemap};
use glint_scene::{SceneRequest, SceneSource};
use serde::Deserialize;
use std::path::PathBuf;

/// Where the bundled map is provided in the page: the path `glint render` reads it from.
pub use glint_scene::builtin::BUNDLED_MAP;

/// The folder the page provides dropped files under (`glint_core::files`).
pub const DROPPED: &str = "dropped";

/// The panel: scene, map, and the view settings of the viewer (`glint view`).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PageOptions {
    /// A built-in scene name, or a mesh file (.obj, .gltf, .glb) provided under
    /// [`DROPPED`].
    pub scene: String,
    /// The environment map: [`BUNDLED_MAP`] or a provided file.
    pub environment: String,
    /// Drawing size in pixels (the canvas's).
    pub width: usize,
    /// Drawing height in pixels.
    pub height: usize,
    /// SH order of the diffuse lighting, 0..=8.
    pub sh_order: usize,
    /// "split-sum", "fis" or "off".
    pub specular: String,
    /// FIS samples with `specular` "fis".
    pub fis_samples: u32,
    /// "auto", "off" or a count 1..=8.
    pub extract_lights: String,
    /// Shadows of the extracted lights.
    pub shadows: bool,
    /// Shadowed PRT transfer for meshes (else SH irradiance).
    pub prt: bool,
    /// A ground plane under the objects with this albedo; None: the scene's own.
    pub ground: Option<f64>,
    /// Exposure in stops.
    pub exposure_ev: f32,
    /// "aces", "neutral" or "none".
    pub tonemap: String,
    /// The sky drawn behind the objects.
    pub skybox: bool,
    /// Rotation of the map about +Y, degrees.
    pub rotation_deg: f64,
    /// MSAA samples, 1 or 4.
    pub msaa: u32,
}

impl Default for PageOptions {
    /// `glint render`'s defaults (crates/glint/src/cli/render.rs) on the paper scene under
    /// the bundled map, 960×540.
    fn default() -> Self {
        let f = FrameSettings::interactive();
        PageOptions {
            scene: "paper".into(),
            environment: BUNDLED_MAP.into(),
            width: 960,
            height: 540,
            sh_order: 2,
            specular: "split-sum".into(),
            fis_samples: 64,
            extract_lights: "auto".into(),
            shadows: f.shadows,
            prt: true,
            ground: None,
            exposure_ev: f.exposure_ev,
            tonemap: f.tonemap.name().into(),
            skybox: f.skybox,
            rotation_deg: 0.0,
            msaa: f.msaa,
        }
    }
}

/// The largest drawing edge the page asks for (wgpu's default 2D texture limit).
pub const MAX_EDGE: usize = 8192;

impl PageOptions {
    /// Options from the page's JSON (fields left out keep their defaults).
    pub fn from_json(text: &str) -> Result<PageOptions> {
        serde_json::from_str(text).map_err(|e| Error::Invalid(format!("page options: {e}")))
    }

    /// The scene request and real-time settings (checked).
    pub fn settings(&self) -> Result<(SceneRequest, RealtimeSettings)> {
        let bad = |field, m: String| Err(Error::setting(field, m));
        if !(1..=MAX_EDGE).contains(&self.width) || !(1..=MAX_EDGE).contains(&self.height) {
            return bad(
                "size",
                format!(
                    "{}x{} is not within 1..={MAX_EDGE}",
                    self.width, self.height
                ),
            );
        }
        if !self.rotation_deg.is_finite() {
            return bad("rotation_deg", "must be a finite number".into());
        }
        if let Some(g) = self.ground {
            if !(0.0..=1.0).contains(&g) {
                return bad("ground", format!("albedo {g} is not in 0..=1"));
            }
        }
        let mut frame = FrameSettings::interactive();
        frame.specular = match self.specular.as_str() {
            "split-sum" => Specular::SplitSum,
            "fis" => Specular::Fis(self.fis_samples),
            "off" => Specular::Off,
            s => return bad("specular", format!("'{s}': expected split-sum, fis or off")),
        };
        frame.tonemap = match self.tonemap.as_str() {
            "aces" => Tonemap::Aces,
            "neutral" => Tonemap::Neutral,
            "none" => Tonemap::None,
            s => return bad("tonemap", format!("'{s}': expected aces, neutral or none")),
        };
        if !matches!(self.msaa, 1 | 4) {
            return bad("msaa", format!("{} samples: expected 1 or 4", self.msaa));
        }
        frame.msaa = self.msaa;
        frame.shadows = self.shadows;
        frame.skybox = self.skybox;
        frame.exposure_ev = self.exposure_ev;
        let count = match self.extract_lights.as_str() {
            "off" => None,
            "auto" => Some(LightCount::Auto),
            s => match s.parse::<usize>() {
                Ok(n) if (1..=MAX_LIGHTS).contains(&n) => Some(LightCount::Count(n)),
                _ => {
                    return bad(
                        "extract_lights",
                        format!("'{s}': expected auto, off or a count 1..={MAX_LIGHTS}"),
                    )
                }
            },
        };
        let mut settings = RealtimeSettings::with_frame(frame);
        settings.sh_order = self.sh_order;
        settings.prt = if self.prt {
            // `glint render`'s 256 rays per vertex; no cache in the page.
            PrtSource::Bake {
                rays: 256,
                bounce_rays: glint::realtime::DEFAULT_BOUNCE_RAYS,
                cache: None,
            }
        } else {
            PrtSource::None
        };
        settings.extract_lights = count.map(|count| ExtractSettings {
            count,
            threshold: AUTO_THRESHOLD,
        });
        settings.check()?;
        let mut request = SceneRequest::new(SceneSource::from_name(&self.scene));
        request.environment = Some(PathBuf::from(&self.environment));
        request.size = Some((self.width, self.height));
        request.rotation_deg = Some(self.rotation_deg);
        request.ground = self.ground;
        Ok((request, settings))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_glint_renders() {
        let (req, s) = PageOptions::default().settings().unwrap();
        let cli = RealtimeSettings::with_frame(FrameSettings::interactive());
        assert_eq!(s.sh_order, 2);
        assert_eq!((s.cube_size, s.samples), (cli.cube_size, cli.samples));
        assert_eq!(format!("{:?}", s.frame), format!("{:?}", cli.frame));
        assert!(matches!(s.prt, PrtSource::Bake { rays: 256, .. }));
        assert!(s.extract_lights.is_some());
        assert_eq!(req.size, Some((960, 540)));
    }

    #[test]
    fn bad_fields_are_named() {
        for (json, field) in [
            (r#"{"specular": "mirror"}"#, "specular"),
            (r#"{"tonemap": "filmic"}"#, "tonemap"),
            (r#"{"extract_lights": "9"}"#, "extract_lights"),
            (r#"{"width": 0}"#, "size"),
            (r#"{"ground": 2.0}"#, "ground"),
            (r#"{"sh_order": 9}"#, "sh_order"),
            (r#"{"msaa": 2}"#, "msaa"),
        ] {
            let e = PageOptions::from_json(json)
                .unwrap()
                .settings()
                .unwrap_err();
            assert!(e.to_string().contains(field), "{json}: {e}");
        }
        let e = PageOptions::from_json(r#"{"colour": 1}"#).unwrap_err();
        assert!(e.to_string().contains("colour"), "{e}");
    }
}
