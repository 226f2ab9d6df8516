//! The JSON document of SH coefficients that `glint sh --format json` prints and
//! `glint bake` writes as sh.json (field order as documented in docs/cli.md).

use crate::reference::ErrorReport;
use serde::Serialize;

/// The basis string of the JSON output.
pub const BASIS: &str = "real SH, no Condon-Shortley phase, index l*l+l+m";
/// The frame string of the JSON output (the world frame, [`crate::envmap::FRAME`]).
pub use crate::envmap::FRAME;

/// SH coefficients with where they came from.
#[derive(Serialize)]
pub struct ShJson {
    /// The input file as given.
    pub input: String,
    /// Its layout name.
    pub layout: &'static str,
    /// Width of the file (of one face for face sets).
    pub width: usize,
    /// Height of the file.
    pub height: usize,
    /// Highest band.
    pub order: usize,
    /// [`BASIS`].
    pub basis: &'static str,
    /// [`FRAME`].
    pub frame: &'static str,
    /// "radiance" (L_lm) or "irradiance" (E_lm = A_l L_lm).
    pub kind: &'static str,
    /// The deringing window's name.
    pub window: &'static str,
    /// RGB coefficients, index l² + l + m.
    pub coefficients: Vec<[f64; 3]>,
    /// Texels that were NaN, infinite or negative (set to 0).
    pub invalid_texels: usize,
    /// The error report against the brute-force irradiance, when asked for (with
    /// extraction: the residual's SH plus the lights, against the original map).
    pub report: Option<ErrorReport>,
    /// The extracted lights, when asked for (the coefficients are then the residual's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lights: Option<Vec<crate::lights::LightEntry>>,
    /// With extraction and a report: the same order's error without extraction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub report_without_extraction: Option<ErrorReport>,
    /// With `--target-error`: the order and extraction chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chosen: Option<Choice>,
}

/// What `glint sh --target-error` chose: the smallest order (and whether to extract
/// lights) whose mean relative irradiance error meets the target.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Choice {
    /// The target, a fraction (0.02 = 2%).
    pub target_error: f64,
    /// The order chosen.
    pub order: usize,
    /// Whether lights are extracted.
    pub extract_lights: bool,
    /// Its mean relative error.
    pub mean_rel_error: f64,
    /// Whether the target is met (false: the best candidate, order 8 with extraction).
    pub met: bool,
}
