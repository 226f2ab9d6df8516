//! Lat-long (equirectangular) mapping, docs/conventions.md §Lat-long.
//!
//! Column i sits at u = (i+0.5)/W, φ = 2πu; direction d = (sin φ sin θ, cos θ, −cos φ sin θ)
//! (u = 0 → −Z, 0.25 → +X, 0.5 → +Z, 0.75 → −X). Rows: [`LatLongRows::Centre`] puts row j
//! at v = (j+0.5)/H (θ = πv), [`LatLongRows::Poles`] (Mitsuba) at v = j/(H−1), so rows 0
//! and H−1 sit on the poles. A texel is the constant radiance over its cell: columns span
//! [i, i+1]/W in u; rows span the band between the midpoints of neighbouring row
//! positions (clamped to the poles), whose exact solid angle is (2π/W)(cos θ₀ − cos θ₁).

use std::f64::consts::PI;

/// Where lat-long rows sit in θ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LatLongRows {
    /// Row j at v = (j+0.5)/H (texel centres; glint's default).
    #[default]
    Centre,
    /// Row j at v = j/(H−1) (rows 0 and H−1 on the poles; Mitsuba's placement).
    Poles,
}

impl LatLongRows {
    /// The name used on the command line and in cases.json (`centre`, `poles`).
    pub fn name(self) -> &'static str {
        match self {
            LatLongRows::Centre => "centre",
            LatLongRows::Poles => "poles",
        }
    }
    /// Parses `centre`/`center`/`poles`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "centre" | "center" => Some(LatLongRows::Centre),
            "poles" => Some(LatLongRows::Poles),
            _ => None,
        }
    }
}

/// θ of row position `j` (may be fractional) for a map `h` rows high.
#[inline]
pub fn row_theta(rows: LatLongRows, h: usize, j: f64) -> f64 {
    match rows {
        LatLongRows::Centre => PI * (j + 0.5) / h as f64,
        LatLongRows::Poles => {
            if h < 2 {
                PI * 0.5
            } else {
                PI * j / (h - 1) as f64
            }
        }
    }
}

/// The θ band [θ₀, θ₁] that row `j` covers.
#[inline]
pub fn row_band(rows: LatLongRows, h: usize, j: usize) -> (f64, f64) {
    match rows {
        LatLongRows::Centre => (PI * j as f64 / h as f64, PI * (j + 1) as f64 / h as f64),
        LatLongRows::Poles => {
            if h < 2 {
                return (0.0, PI);
            }
            let step = PI / (h - 1) as f64;
            (
                ((j as f64 - 0.5) * step).max(0.0),
                ((j as f64 + 0.5) * step).min(PI),
            )
        }
    }
}

/// Exact solid angle of one texel of row `j` in a `w`×`h` map.
#[inline]
pub fn texel_solid_angle(rows: LatLongRows, w: usize, h: usize, j: usize) -> f64 {
    let (t0, t1) = row_band(rows, h, j);
    2.0 * PI / w as f64 * (crate::portable::cos(t0) - crate::portable::cos(t1))
}

/// φ of column position `i` (texel centre at integer i).
#[inline]
pub fn column_phi(w: usize, i: f64) -> f64 {
    2.0 * PI * (i + 0.5) / w as f64
}

/// World direction for (θ, φ).
#[inline]
pub fn direction(theta: f64, phi: f64) -> [f64; 3] {
    let (st, ct) = crate::portable::sin_cos(theta);
    let (sp, cp) = crate::portable::sin_cos(phi);
    [sp * st, ct, -cp * st]
}

/// Continuous texel coordinates (column, row; texel (i, j) centred at (i, j)) of `d`.
#[inline]
pub fn texel_of(rows: LatLongRows, w: usize, h: usize, d: [f64; 3]) -> (f64, f64) {
    let theta = d[1].clamp(-1.0, 1.0).acos();
    let mut phi = d[0].atan2(-d[2]);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    let col = phi / (2.0 * PI) * w as f64 - 0.5;
    (col, row_of_theta(rows, h, theta))
}

/// The continuous row coordinate of polar angle `theta` (texel centres at integers): the
/// row part of [`texel_of`].
#[inline]
pub fn row_of_theta(rows: LatLongRows, h: usize, theta: f64) -> f64 {
    match rows {
        LatLongRows::Centre => theta / PI * h as f64 - 0.5,
        LatLongRows::Poles => theta / PI * (h.max(2) - 1) as f64,
    }
}
