//! `glint sh`'s computation: a loaded map → its SH lighting (optionally around the map's
//! extracted lights), windowed and rotated, with the error report against the brute-force
//! irradiance per order, and the order (and whether to extract) that meets an error target.
//! The CLI parses the flags into [`ShSettings`], calls [`compute`] and prints.

use crate::{Error, Result};
use glint_core::envmap::{LatLongRows, Layout, Loaded};
use glint_core::lights::{extract_lights, DistantLight, ExtractSettings, LightCount, LightEntry};
use glint_core::reference::{self, ErrorReport};
use glint_core::sh::json::{Choice, ShJson, BASIS, FRAME};
use glint_core::sh::{self, window::Window, ShCoeffs};
use glint_core::sphere::fibonacci_sphere;
use glint_scene::scene::LATLONG_RESAMPLE_WIDTH;

/// What `glint sh` computes.
#[derive(Clone, Debug)]
pub struct ShSettings {
    /// The SH order of the output (0..=8); replaced by the chosen one with `target_error`.
    pub order: usize,
    /// Compute the error report against the brute-force irradiance (every order 0..=8).
    pub report: bool,
    /// Choose the lowest order (without, else with, extracted lights) whose mean relative
    /// irradiance error is within this fraction (implies the report, and extraction with
    /// `LightCount::Auto` unless `extract` says otherwise).
    pub target_error: Option<f64>,
    /// Extract the map's lights (the SH is then the residual map's).
    pub extract: Option<LightCount>,
    /// Light detection threshold, × the map's mean luminance.
    pub light_threshold: f64,
    /// Rotation of the environment about +Y, degrees (the SH, the lights and the report's
    /// reference alike).
    pub rotate_y: f64,
    /// Deringing window of the output coefficients.
    pub window: Window,
    /// Output irradiance coefficients (else radiance).
    pub irradiance: bool,
}

/// What [`compute`] is doing, for a progress display.
pub enum ShProgress {
    /// A stage begins.
    Stage(&'static str),
    /// Brute-force irradiance: `done` of `total` normals.
    BruteForce {
        /// Normals done.
        done: usize,
        /// Normals in all.
        total: usize,
    },
}

/// Everything `glint sh` computes.
pub struct ShResult {
    /// The SH document (`glint sh --format json`).
    pub json: ShJson,
    /// The radiance coefficients of the chosen order (windowed, rotated).
    pub radiance: ShCoeffs,
    /// Error per order without extraction, and with it (when lights were extracted).
    pub per_order: Vec<(usize, ErrorReport, Option<ErrorReport>)>,
    /// The extracted lights (world frame) where the output uses them.
    pub lights: Vec<DistantLight>,
}

/// The orders the report and the error target consider.
pub const REPORT_ORDERS: [usize; 9] = [0, 1, 2, 3, 4, 5, 6, 7, 8];

/// The lowest order meeting `target` without extraction, else with it (`per_order` as
/// [`ShResult::per_order`]); where none does, the highest order with extraction, `met`
/// false.
pub fn choose_order(
    per_order: &[(usize, ErrorReport, Option<ErrorReport>)],
    target: f64,
) -> Choice {
    let pick = per_order.iter().find_map(|(o, without, with)| {
        if without.mean_rel_error <= target {
            Some((*o, false, without.mean_rel_error))
        } else {
            with.as_ref()
                .filter(|w| w.mean_rel_error <= target)
                .map(|w| (*o, true, w.mean_rel_error))
        }
    });
    let (order, extract_lights, mean_rel_error, met) = match pick {
        Some((o, ex, err)) => (o, ex, err, true),
        None => {
            let (o, without, with) = per_order.last().expect("orders");
            match with {
                Some(w) => (*o, true, w.mean_rel_error, false),
                None => (*o, false, without.mean_rel_error, false),
            }
        }
    };
    Choice {
        target_error: target,
        order,
        extract_lights,
        mean_rel_error,
        met,
    }
}

/// Computes `glint sh`'s output for `loaded` (read from `input`, the name the document
/// records).
pub fn compute(
    input: &std::path::Path,
    loaded: &Loaded,
    args: &ShSettings,
    progress: &dyn Fn(ShProgress),
) -> Result<ShResult> {
    if args.order > 8 {
        return Err(Error::setting(
            "order",
            format!("{} is out of range 0..=8", args.order),
        ));
    }
    let target = args.target_error;
    if let Some(t) = target {
        if !(t > 0.0 && t.is_finite()) {
            return Err(Error::setting(
                "target_error",
                format!("{t} is not a positive fraction"),
            ));
        }
    }
    let report_asked = args.report || target.is_some();
    // Lights: asked for, or considered by the error target (automatic detection).
    let extract = match (args.extract, target) {
        (Some(c), _) => Some(c),
        (None, Some(_)) => Some(LightCount::Auto),
        (None, None) => None,
    };
    let extraction = match extract {
        Some(count) => {
            progress(ShProgress::Stage("extracting lights"));
            let ll = if loaded.env.layout() == Layout::LatLong {
                loaded.env.clone()
            } else {
                loaded
                    .env
                    .convert(Layout::LatLong, LATLONG_RESAMPLE_WIDTH, LatLongRows::Centre)?
            };
            let settings = ExtractSettings {
                count,
                threshold: args.light_threshold,
            };
            Some((extract_lights(&ll, &settings)?, settings))
        }
        None => None,
    };
    let lights: Vec<DistantLight> = extraction
        .as_ref()
        .map(|(e, _)| {
            e.lights
                .iter()
                .map(|l| l.rotated_y(args.rotate_y))
                .collect()
        })
        .unwrap_or_default();
    progress(ShProgress::Stage("projecting onto SH"));
    let window = args.window;
    // Project to order 8 when a report is asked for (it lists every order); truncate after.
    let proj_order = if report_asked {
        8.max(args.order)
    } else {
        args.order
    };
    let rotate = |c: ShCoeffs| {
        if args.rotate_y != 0.0 {
            sh::rotate::rotate(&c, sh::rotate::rotation_y(args.rotate_y))
        } else {
            c
        }
    };
    // The original map's SH (only needed without extraction, or for the comparison).
    let full = if extraction.is_none() || report_asked {
        Some(rotate(sh::project(&loaded.env, proj_order)))
    } else {
        None
    };
    let full_residual = extraction
        .as_ref()
        .map(|(e, _)| rotate(sh::project(&e.residual, proj_order)));

    // The output: order `o` of the residual's SH (with lights) or of the map's, windowed.
    let pick = |o: usize, use_lights: bool| {
        let source = if use_lights {
            full_residual.as_ref().expect("projected when extracting")
        } else {
            full.as_ref()
                .expect("projected without extraction or for a report")
        };
        sh::window::apply(&source.truncated(o), window).coeffs
    };
    let uses_lights = |c: &Option<Choice>| {
        c.as_ref()
            .map_or(extraction.is_some(), |c| c.extract_lights)
    };
    let mut per_order = vec![];
    let mut report_without = None;
    let mut chosen = None;
    let mut order = args.order;
    let report = if report_asked {
        progress(ShProgress::Stage("brute-force reference"));
        let normals = fibonacci_sphere(reference::REPORT_NORMALS);
        let mut t = reference::texels(&loaded.env);
        if args.rotate_y != 0.0 {
            t.rotate(sh::rotate::rotation_y(args.rotate_y));
        }
        let mut brute = Vec::with_capacity(normals.len());
        for chunk in normals.chunks(100) {
            brute.extend(reference::irradiance_luminance_brute_force(&t, chunk));
            progress(ShProgress::BruteForce {
                done: brute.len(),
                total: normals.len(),
            });
        }
        let full = full.as_ref().expect("projected for the report");
        let plain = |c: &ShCoeffs| {
            reference::summarise(
                &reference::relative_errors_luminance(&c.to_irradiance(), &normals, &brute),
                normals.len(),
            )
        };
        let lit = |c: &ShCoeffs| {
            reference::summarise(
                &reference::relative_errors_luminance_lit(
                    &c.to_irradiance(),
                    &lights,
                    &normals,
                    &brute,
                ),
                normals.len(),
            )
        };
        for o in REPORT_ORDERS {
            let with = full_residual.as_ref().map(|r| lit(&r.truncated(o)));
            per_order.push((o, plain(&full.truncated(o)), with));
        }
        if let Some(t) = target {
            let c = choose_order(&per_order, t);
            order = c.order;
            chosen = Some(c);
        }
        if uses_lights(&chosen) {
            report_without = Some(plain(&pick(order, false)));
            Some(lit(&pick(order, true)))
        } else {
            Some(plain(&pick(order, false)))
        }
    } else {
        None
    };
    let use_lights = uses_lights(&chosen);
    let radiance = pick(order, use_lights);
    let out = if args.irradiance {
        radiance.to_irradiance()
    } else {
        radiance.clone()
    };
    let lights = if use_lights { lights } else { vec![] };
    let img = loaded;
    let json = ShJson {
        input: input.display().to_string(),
        layout: img.env.layout().name(),
        width: img.width,
        height: img.height,
        order,
        basis: BASIS,
        frame: FRAME,
        kind: out.kind.name(),
        window: window.name(),
        coefficients: out.coeffs.clone(),
        invalid_texels: img.invalid_texels,
        report,
        lights: use_lights.then(|| lights.iter().map(LightEntry::from).collect()),
        report_without_extraction: report_without,
        chosen,
    };
    Ok(ShResult {
        json,
        radiance,
        per_order,
        lights,
    })
}
