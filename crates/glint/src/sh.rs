//! `glint sh`'s computation: a loaded map → its SH lighting (optionally around the map's
//! extracted lights), windowed and rotated, with the error report against the brute-force
//! irradiance per order, and the order (and whether to extract) that meets an error target.
//! The CLI parses the flags into [`ShSettings`], calls [`compute`] and prints.

use crate::{Error, Result};
use glint_core::envmap::{LatLongRows, Layout, Loaded};
use glint_core::lights::{
    extract_lights, DistantLight, ExtractSettings, Extraction, LightCount, LightEntry,
};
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

impl ShSettings {
    /// Checks the order (0..=8) and the error target (a positive fraction).
    pub fn check(&self) -> Result<()> {
        if self.order > 8 {
            return Err(Error::setting(
                "order",
                format!("{} is out of range 0..=8", self.order),
            ));
        }
        if let Some(t) = self.target_error {
            if !(t > 0.0 && t.is_finite()) {
                return Err(Error::setting(
                    "target_error",
                    format!("{t} is not a positive fraction"),
                ));
            }
        }
        Ok(())
    }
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

/// The lights of `loaded` (resampled to lat-long where it is in another layout).
fn extract_from(loaded: &Loaded, count: LightCount, threshold: f64) -> Result<Extraction> {
    let ll = if loaded.env.layout() == Layout::LatLong {
        loaded.env.clone()
    } else {
        loaded
            .env
            .convert(Layout::LatLong, LATLONG_RESAMPLE_WIDTH, LatLongRows::Centre)?
    };
    extract_lights(&ll, &ExtractSettings { count, threshold })
}

/// The brute-force luminance irradiance of `loaded` (rotated by `rotate_y` degrees about
/// +Y) at the report's Fibonacci normals, and the normals.
fn brute_force_reference(
    loaded: &Loaded,
    rotate_y: f64,
    progress: &dyn Fn(ShProgress),
) -> (Vec<[f64; 3]>, Vec<f64>) {
    progress(ShProgress::Stage("brute-force reference"));
    let normals = fibonacci_sphere(reference::REPORT_NORMALS);
    let mut t = reference::texels(&loaded.env);
    if rotate_y != 0.0 {
        t.rotate(sh::rotate::rotation_y(rotate_y));
    }
    let mut brute = Vec::with_capacity(normals.len());
    for chunk in normals.chunks(100) {
        brute.extend(reference::irradiance_luminance_brute_force(&t, chunk));
        progress(ShProgress::BruteForce {
            done: brute.len(),
            total: normals.len(),
        });
    }
    (normals, brute)
}

/// `c` rotated by `deg` degrees about +Y.
fn rotated(c: ShCoeffs, deg: f64) -> ShCoeffs {
    if deg != 0.0 {
        sh::rotate::rotate(&c, sh::rotate::rotation_y(deg))
    } else {
        c
    }
}

/// The map's SH and its residual's after extraction, rotated, to the projection order.
struct Projections {
    full: Option<ShCoeffs>,
    residual: Option<ShCoeffs>,
    window: Window,
}

impl Projections {
    /// The output: order `o` of the residual's SH (with lights) or of the map's, windowed.
    fn pick(&self, o: usize, use_lights: bool) -> ShCoeffs {
        let source = if use_lights {
            self.residual.as_ref().expect("projected when extracting")
        } else {
            self.full
                .as_ref()
                .expect("projected without extraction or for a report")
        };
        sh::window::apply(&source.truncated(o), self.window).coeffs
    }
}

/// The brute-force reference the report compares SH irradiance with.
struct Reference<'a> {
    normals: &'a [[f64; 3]],
    brute: &'a [f64],
    lights: &'a [DistantLight],
}

/// The report's parts: the errors per order, the order chosen for an error target, the
/// chosen output's error (with the lights where it uses them) and, then, without them.
#[derive(Default)]
struct Report {
    per_order: Vec<(usize, ErrorReport, Option<ErrorReport>)>,
    chosen: Option<Choice>,
    report: Option<ErrorReport>,
    report_without: Option<ErrorReport>,
}

impl Reference<'_> {
    /// Every order's errors, the choice for `target`, and the output's errors (at `order`
    /// unless a target chooses another).
    fn report(&self, p: &Projections, order: usize, target: Option<f64>) -> Report {
        let full = p.full.as_ref().expect("projected for the report");
        let per_order: Vec<_> = REPORT_ORDERS
            .into_iter()
            .map(|o| {
                let with = p.residual.as_ref().map(|r| self.lit(&r.truncated(o)));
                (o, self.plain(&full.truncated(o)), with)
            })
            .collect();
        let chosen = target.map(|t| choose_order(&per_order, t));
        let order = chosen.as_ref().map_or(order, |c| c.order);
        let lights = chosen
            .as_ref()
            .map_or(p.residual.is_some(), |c| c.extract_lights);
        let (report, report_without) = if lights {
            (
                self.lit(&p.pick(order, true)),
                Some(self.plain(&p.pick(order, false))),
            )
        } else {
            (self.plain(&p.pick(order, false)), None)
        };
        Report {
            per_order,
            chosen,
            report: Some(report),
            report_without,
        }
    }

    /// The error of `c`'s irradiance alone.
    fn plain(&self, c: &ShCoeffs) -> ErrorReport {
        let e = reference::relative_errors_luminance(&c.to_irradiance(), self.normals, self.brute);
        reference::summarise(&e, self.normals.len())
    }

    /// The error of `c`'s irradiance plus the extracted lights'.
    fn lit(&self, c: &ShCoeffs) -> ErrorReport {
        let e = reference::relative_errors_luminance_lit(
            &c.to_irradiance(),
            self.lights,
            self.normals,
            self.brute,
        );
        reference::summarise(&e, self.normals.len())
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
    args.check()?;
    let target = args.target_error;
    let report_asked = args.report || target.is_some();
    // Lights: asked for, or considered by the error target (automatic detection).
    let extract = args.extract.or(target.map(|_| LightCount::Auto));
    let extraction = match extract {
        Some(count) => {
            progress(ShProgress::Stage("extracting lights"));
            Some(extract_from(loaded, count, args.light_threshold)?)
        }
        None => None,
    };
    let lights: Vec<DistantLight> = extraction
        .as_ref()
        .map(|e| {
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
    // The original map's SH (only needed without extraction, or for the comparison).
    let projections = Projections {
        full: (extraction.is_none() || report_asked)
            .then(|| rotated(sh::project(&loaded.env, proj_order), args.rotate_y)),
        residual: extraction
            .as_ref()
            .map(|e| rotated(sh::project(&e.residual, proj_order), args.rotate_y)),
        window,
    };
    let Report {
        per_order,
        chosen,
        report,
        report_without,
    } = if report_asked {
        let (normals, brute) = brute_force_reference(loaded, args.rotate_y, progress);
        let r = Reference {
            normals: &normals,
            brute: &brute,
            lights: &lights,
        };
        r.report(&projections, args.order, target)
    } else {
        Report::default()
    };
    let order = chosen.as_ref().map_or(args.order, |c| c.order);
    let use_lights = chosen
        .as_ref()
        .map_or(extraction.is_some(), |c| c.extract_lights);
    let radiance = projections.pick(order, use_lights);
    let out = if args.irradiance {
        radiance.to_irradiance()
    } else {
        radiance.clone()
    };
    let lights = if use_lights { lights } else { vec![] };
    let json = ShJson {
        input: input.display().to_string(),
        layout: loaded.env.layout().name(),
        width: loaded.width,
        height: loaded.height,
        order,
        basis: BASIS,
        frame: FRAME,
        kind: out.kind.name(),
        window: window.name(),
        coefficients: out.coeffs,
        invalid_texels: loaded.invalid_texels,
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
