//! Windowing against ringing: band l of the radiance coefficients is scaled by σ_l.
//!
//! - Hann:    σ_l = ½(1 + cos(π l/(N+1)))
//! - Lanczos: σ_l = sinc(l/(N+1)) = sin(π l/(N+1)) / (π l/(N+1))
//! - Auto:    the Lanczos family σ_l(w) = sinc(l/w) for l < w, 0 for l ≥ w, with the
//!   largest (weakest) cutoff w for which the reconstructed irradiance is non-negative in
//!   every channel at the 4096 check directions of a Fibonacci sphere (Sloan 2017,
//!   "Deringing Spherical Harmonics"; Filament's cmgen does the same with sinc⁴). No
//!   window at all when the irradiance is already non-negative. w = 1 keeps only band 0,
//!   which is non-negative for a non-negative map, so a cutoff always exists.
//!
//! N is the order (highest band).

use super::{cosine_lobe, Kind, ShCoeffs};
use crate::sphere::fibonacci_sphere;

/// A window choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Window {
    /// No window.
    None,
    /// Hann window over the bands.
    Hann,
    /// Lanczos σ-factors.
    Lanczos,
    /// The smallest Hann cutoff that removes negative irradiance.
    Auto,
}

impl Window {
    /// `none`, `hann`, `lanczos`, `auto`.
    pub fn name(self) -> &'static str {
        match self {
            Window::None => "none",
            Window::Hann => "hann",
            Window::Lanczos => "lanczos",
            Window::Auto => "auto",
        }
    }
    /// Parses a window name.
    pub fn parse(s: &str) -> Option<Window> {
        match s {
            "none" => Some(Window::None),
            "hann" => Some(Window::Hann),
            "lanczos" | "sinc" => Some(Window::Lanczos),
            "auto" => Some(Window::Auto),
            _ => None,
        }
    }
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        let px = std::f64::consts::PI * x;
        px.sin() / px
    }
}

/// σ_l of the Lanczos family with cutoff `w` (see the module doc).
pub fn lanczos_cutoff(l: usize, w: f64) -> f64 {
    if l == 0 {
        1.0
    } else if l as f64 >= w {
        0.0
    } else {
        sinc(l as f64 / w)
    }
}

/// The fixed weights σ_0..σ_order of `window` (Auto is resolved by [`apply`]).
pub fn weights(window: Window, order: usize) -> Vec<f64> {
    let n1 = (order + 1) as f64;
    (0..=order)
        .map(|l| match window {
            Window::None | Window::Auto => 1.0,
            Window::Hann => 0.5 * (1.0 + (std::f64::consts::PI * l as f64 / n1).cos()),
            Window::Lanczos => sinc(l as f64 / n1),
        })
        .collect()
}

/// Number of check directions of the auto window.
pub const AUTO_CHECK_DIRECTIONS: usize = 4096;

/// Minimum over channels and check directions of the irradiance of windowed radiance
/// coefficients.
fn min_irradiance(radiance: &ShCoeffs, sigma: &[f64], dirs: &[[f64; 3]]) -> f64 {
    let a: Vec<f64> = (0..=radiance.order)
        .map(|l| cosine_lobe(l) * sigma[l])
        .collect();
    let e = radiance.scaled_bands(&a);
    let k = super::basis::normalisation(e.order);
    let mut scratch = vec![0.0; e.coeffs.len()];
    dirs.iter()
        .map(|d| {
            let v = e.eval_with(&k, *d, &mut scratch);
            v[0].min(v[1]).min(v[2])
        })
        .fold(f64::INFINITY, f64::min)
}

/// The result of windowing: the coefficients, the band weights, and for Auto the cutoff
/// chosen (None when no window was needed).
#[derive(Clone, Debug)]
pub struct Windowed {
    /// The windowed coefficients.
    pub coeffs: ShCoeffs,
    /// Weight of each band l.
    pub sigma: Vec<f64>,
    /// Cutoff chosen by Auto (None when no window was needed).
    pub cutoff: Option<f64>,
}

/// Applies `window` to radiance coefficients.
pub fn apply(radiance: &ShCoeffs, window: Window) -> Windowed {
    assert_eq!(
        radiance.kind,
        Kind::Radiance,
        "windows apply to radiance coefficients"
    );
    let order = radiance.order;
    if window != Window::Auto {
        let sigma = weights(window, order);
        return Windowed {
            coeffs: radiance.scaled_bands(&sigma),
            sigma,
            cutoff: None,
        };
    }
    let dirs = fibonacci_sphere(AUTO_CHECK_DIRECTIONS);
    let ones = vec![1.0; order + 1];
    if order == 0 || min_irradiance(radiance, &ones, &dirs) >= 0.0 {
        return Windowed {
            coeffs: radiance.clone(),
            sigma: ones,
            cutoff: None,
        };
    }
    let sig = |w: f64| {
        (0..=order)
            .map(|l| lanczos_cutoff(l, w))
            .collect::<Vec<_>>()
    };
    // Bisection on w in [1, 64(N+1)]: lo always non-negative, hi negative or the limit.
    let (mut lo, mut hi) = (1.0f64, 64.0 * (order + 1) as f64);
    if min_irradiance(radiance, &sig(hi), &dirs) >= 0.0 {
        lo = hi;
    } else {
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if min_irradiance(radiance, &sig(mid), &dirs) >= 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    let sigma = sig(lo);
    Windowed {
        coeffs: radiance.scaled_bands(&sigma),
        sigma,
        cutoff: Some(lo),
    }
}
