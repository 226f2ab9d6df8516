//! Linearly transformed cosines (Heitz, Dupuy, Hill & Neubelt 2016, "Real-time
//! polygonal-light shading with linearly transformed cosines"): the specular lobe of each
//! microfacet model as a clamped cosine distorted by a 3×3 matrix, so that its integral
//! over a polygon of directions has a closed form. glint's extracted lights (discs and
//! rectangles at infinity, glint_core::lights) are shaded with it.
//!
//! For view cosine μ = n·v and roughness r (Beckmann m or GGX α, brdf/microfacet.rs), in
//! the local frame (n = +Z, v = (sin θ_v, 0, cos θ_v)), the single-scattering lobe with
//! Fresnel 1, f(l)(n·l) = D G / (4 n·v), is approximated by E_ss(μ, r) · D_M(l) with
//!   D_M(l) = D_o(l_o) |det M⁻¹| / |M⁻¹ l|³,  l_o = M⁻¹ l / |M⁻¹ l|,  D_o(w) = max(0, w_z)/π,
//! D_M integrating to 1 over the sphere. M⁻¹ mixes only x and z (the lobe is symmetric in
//! y); the table stores it divided by its (y, y) entry — the integral over a polygon does
//! not change when M⁻¹ is scaled — as (a, b, c, d) with
//!   M⁻¹ = [[a, 0, b], [0, 1, 0], [c, 0, d]]  (rows),
//! which stays bounded as r → 0 (d → 0 with the lobe's width). E_ss and the Fresnel split
//! come from the DFG table (ibl/dfg.rs), as for the image-based specular, so a source that
//! covers the whole hemisphere gives the split sum's answer.
//!
//! Table layout: N×N texels, row-major; texel (i, j) holds μ = 1 − (i/(N−1))² (column; Heitz's
//! √(1 − cos θ) axis, dense at grazing angles, capped at θ_v = [`MAX_VIEW_ANGLE`]) and
//! r = max(j/(N−1), [`MIN_FIT_ROUGHNESS`]) (row). Lookups are bilinear in (√(1−μ), r).
//!
//! Fitting (Heitz et al.'s procedure): for each entry, M = [X Y Z] · [[m₁₁, 0, m₁₃],
//! [0, m₂₂, 0], [0, 0, 1]] with Z the lobe's mean direction, X = Y × Z, Y = +y; (m₁₁, m₂₂,
//! m₁₃) minimise the cubed-difference error ∫ |f cos − E_ss D_M|³ / (pdf_f + pdf_M),
//! estimated by [`FIT_SAMPLES`]² stratified samples of each of the two densities, by
//! Nelder–Mead, each column warm-started from the previous one along a row (normal
//! incidence is the isotropic fit m₁₁ = m₂₂, m₁₃ = 0). Rows are independent (fitted in
//! parallel, the same bytes on any thread count). The fitted tables are data
//! (`data/ltc_*.bin`, written by `cargo run --release -p glint-core --example fit_ltc`);
//! tests/ltc.rs refits rows of them and checks polygon integrals against brute-force ones.

use super::microfacet::{d, g, Distribution};
use super::sampling::{cosine_hemisphere, microfacet_reflection};
use glam::{DMat3, DVec3};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Edge of the fitted tables.
pub const TABLE_SIZE: usize = 64;
/// Stratified samples per axis of each density in the fitting error.
pub const FIT_SAMPLES: usize = 32;
/// Nelder–Mead restarts per entry.
const RESTARTS: usize = 4;
/// Smallest roughness fitted (the r = 0 row holds this one).
pub const MIN_FIT_ROUGHNESS: f64 = 1e-3;
/// Largest view angle fitted, radians (the μ = 0 column holds this one).
pub const MAX_VIEW_ANGLE: f64 = 1.57;

/// A fitted table: (a, b, c, d) of M⁻¹ per texel (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct LtcTable {
    /// Edge N of the N×N table.
    pub size: usize,
    /// The microfacet model it was fitted to.
    pub distribution: Distribution,
    /// Row-major texels (a, b, c, d).
    pub data: Vec<[f32; 4]>,
}

/// μ of column `i` of an N-texel axis.
pub fn column_cos(i: usize, n: usize) -> f64 {
    let x = i as f64 / (n - 1) as f64;
    (1.0 - x * x).max(MAX_VIEW_ANGLE.cos())
}

/// Roughness of row `j` of an N-texel axis.
pub fn row_roughness(j: usize, n: usize) -> f64 {
    (j as f64 / (n - 1) as f64).max(MIN_FIT_ROUGHNESS)
}

/// The lobe f(l)(n·l) with F = 1 (1/sr) and the density its importance sampling draws l
/// with, for local v and l.
fn lobe(dist: Distribution, r: f64, v: DVec3, l: DVec3) -> (f64, f64) {
    if l.z <= 0.0 {
        return (0.0, 0.0);
    }
    let h = (v + l).normalize();
    let v_h = v.dot(h);
    if v_h <= 0.0 {
        return (0.0, 0.0);
    }
    let dh = d(dist, h.z, r);
    let value = dh * g(dist, h.z, v.z, l.z, v_h, r) / (4.0 * v.z);
    let pdf = super::sampling::microfacet_reflection_pdf(dist, v, l, r);
    (value, pdf)
}

/// A linearly transformed cosine under fitting: the frame and parameters, and the matrix.
#[derive(Clone, Copy, Debug)]
struct Fit {
    m: DMat3,
    inv: DMat3,
    det_inv: f64,
}

impl Fit {
    fn new(frame: DMat3, p: [f64; 3]) -> Fit {
        let s = DMat3::from_cols(
            DVec3::new(p[0], 0.0, 0.0),
            DVec3::new(0.0, p[1], 0.0),
            DVec3::new(p[2], 0.0, 1.0),
        );
        let m = frame * s;
        let inv = m.inverse();
        Fit {
            m,
            inv,
            det_inv: inv.determinant().abs(),
        }
    }
    /// D_M(l) (integrates to 1).
    fn density(&self, l: DVec3) -> f64 {
        let lo = self.inv * l;
        let len = lo.length();
        let z = lo.z / len;
        if z <= 0.0 {
            return 0.0;
        }
        z / PI * self.det_inv / (len * len * len)
    }
    fn sample(&self, u: [f64; 2]) -> DVec3 {
        (self.m * cosine_hemisphere(u).dir).normalize()
    }
}

/// The fitting error of `fit` with amplitude `e_ss` / its [`hemisphere_fraction`] against the lobe (module docs).
fn fit_error(dist: Distribution, r: f64, v: DVec3, e_ss: f64, fit: &Fit) -> f64 {
    let n = FIT_SAMPLES;
    // The amplitude evaluation uses: the lobe's albedo over the LTC's share above the
    // horizon.
    let e_ss = e_ss / hemisphere_fraction(normalised_inverse(fit.m));
    let mut err = 0.0;
    for j in 0..n {
        for i in 0..n {
            let u = [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64];
            // A sample of the LTC.
            let l = fit.sample(u);
            let (f, pdf_f) = lobe(dist, r, v, l);
            let dm = fit.density(l);
            let e = (f - e_ss * dm).abs();
            if pdf_f + dm > 0.0 {
                err += e * e * e / (pdf_f + dm);
            }
            // A sample of the BRDF.
            let s = microfacet_reflection(dist, v, r, u);
            if s.dir.z > 0.0 && s.pdf > 0.0 {
                let l = s.dir.normalize();
                let (f, pdf_f) = lobe(dist, r, v, l);
                let dm = fit.density(l);
                let e = (f - e_ss * dm).abs();
                if pdf_f + dm > 0.0 {
                    err += e * e * e / (pdf_f + dm);
                }
            }
        }
    }
    err / (n * n) as f64
}

/// E_ss and the mean direction (projected to the xz plane) of the lobe, by
/// [`FIT_SAMPLES`]² stratified importance samples ×4.
fn lobe_moments(dist: Distribution, r: f64, v: DVec3) -> (f64, DVec3) {
    let n = 2 * FIT_SAMPLES;
    let (mut e, mut dir) = (0.0, DVec3::ZERO);
    for j in 0..n {
        for i in 0..n {
            let u = [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64];
            let s = microfacet_reflection(dist, v, r, u);
            if s.dir.z <= 0.0 || s.pdf <= 0.0 {
                continue;
            }
            let l = s.dir.normalize();
            let (f, _) = lobe(dist, r, v, l);
            let w = f / s.pdf;
            e += w;
            dir += w * l;
        }
    }
    dir.y = 0.0;
    let dir = if dir.length_squared() > 0.0 {
        dir.normalize()
    } else {
        DVec3::Z
    };
    (e / (n * n) as f64, dir)
}

/// Nelder–Mead minimisation of `f` over three parameters from `start` with initial steps
/// `step` (deterministic; at most `iterations` steps, or until the simplex's values agree
/// to `tolerance` relative).
fn nelder_mead(
    f: impl Fn([f64; 3]) -> f64,
    start: [f64; 3],
    step: [f64; 3],
    iterations: usize,
    tolerance: f64,
) -> [f64; 3] {
    let mut pts = [start; 4];
    for k in 0..3 {
        pts[k + 1][k] += step[k];
    }
    let mut vals = pts.map(&f);
    let lin = |a: [f64; 3], b: [f64; 3], t: f64| [0, 1, 2].map(|k| a[k] + t * (b[k] - a[k]));
    for _ in 0..iterations {
        // Order best to worst.
        let mut idx = [0, 1, 2, 3];
        idx.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
        pts = idx.map(|k| pts[k]);
        vals = idx.map(|k| vals[k]);
        let spread = (vals[3] - vals[0]).abs();
        if spread <= tolerance * (vals[0].abs() + vals[3].abs()) + 1e-300 {
            break;
        }
        let centroid = [0, 1, 2].map(|k| (pts[0][k] + pts[1][k] + pts[2][k]) / 3.0);
        let reflected = lin(centroid, pts[3], -1.0);
        let fr = f(reflected);
        if fr < vals[0] {
            let expanded = lin(centroid, pts[3], -2.0);
            let fe = f(expanded);
            if fe < fr {
                pts[3] = expanded;
                vals[3] = fe;
            } else {
                pts[3] = reflected;
                vals[3] = fr;
            }
        } else if fr < vals[2] {
            pts[3] = reflected;
            vals[3] = fr;
        } else {
            let (contracted, fc) = if fr < vals[3] {
                let c = lin(centroid, reflected, 0.5);
                (c, f(c))
            } else {
                let c = lin(centroid, pts[3], 0.5);
                (c, f(c))
            };
            if fc < vals[3].min(fr) {
                pts[3] = contracted;
                vals[3] = fc;
            } else {
                for k in 1..4 {
                    pts[k] = lin(pts[0], pts[k], 0.5);
                    vals[k] = f(pts[k]);
                }
            }
        }
    }
    let best = (0..4).min_by(|&a, &b| vals[a].total_cmp(&vals[b])).unwrap();
    pts[best]
}

/// The normalised M⁻¹ entries (a, b, c, d) of a fitted matrix M.
fn table_entry(m: DMat3) -> [f32; 4] {
    let inv = m.inverse();
    // glam is column-major: inv.col(c)[r] is row r, column c.
    let s = inv.col(1).y;
    [
        (inv.col(0).x / s) as f32,
        (inv.col(2).x / s) as f32,
        (inv.col(0).z / s) as f32,
        (inv.col(2).z / s) as f32,
    ]
}

/// Fits one entry at (μ, r) from the parameters `start` (m₁₁, m₂₂, m₁₃) of a nearby entry
/// (module docs); `isotropic` forces m₁₁ = m₂₂, m₁₃ = 0 (normal incidence). Returns M and
/// the fitted parameters.
pub fn fit_entry(
    dist: Distribution,
    n_v: f64,
    r: f64,
    start: [f64; 3],
    isotropic: bool,
) -> (DMat3, [f64; 3]) {
    let v = DVec3::new((1.0 - n_v * n_v).max(0.0).sqrt(), 0.0, n_v);
    let (e_ss, avg) = lobe_moments(dist, r, v);
    if isotropic {
        let f = |p: [f64; 3]| {
            let s = p[0].abs().max(1e-7);
            fit_error(dist, r, v, e_ss, &Fit::new(DMat3::IDENTITY, [s, s, 0.0]))
        };
        let p = nelder_mead(f, start, [0.1 * start[0], 0.0, 0.0], 300, 1e-6);
        let s = p[0].abs().max(1e-7);
        (Fit::new(DMat3::IDENTITY, [s, s, 0.0]).m, [s, s, 0.0])
    } else {
        let z = avg;
        let x = DVec3::new(z.z, 0.0, -z.x);
        let frame = DMat3::from_cols(x, DVec3::Y, z);
        let f = |p: [f64; 3]| {
            let q = [p[0].abs().max(1e-7), p[1].abs().max(1e-7), p[2]];
            fit_error(dist, r, v, e_ss, &Fit::new(frame, q))
        };
        // Restarted from its own answer until it stops moving (Nelder–Mead stalls on
        // the narrow valleys of the grazing entries).
        let mut p = start;
        for _ in 0..RESTARTS {
            let sc = 0.1 * p[0].abs().max(p[1].abs());
            p = nelder_mead(f, p, [sc, sc, sc], 300, 1e-7);
        }
        let q = [p[0].abs().max(1e-7), p[1].abs().max(1e-7), p[2]];
        (Fit::new(frame, q).m, q)
    }
}

/// The normalised M⁻¹ of a fitted M, as [`LtcTable::inverse_matrix`] returns it.
pub fn normalised_inverse(m: DMat3) -> DMat3 {
    let e = table_entry(m);
    let e = e.map(|x| x as f64);
    DMat3::from_cols(
        DVec3::new(e[0], 0.0, e[2]),
        DVec3::Y,
        DVec3::new(e[1], 0.0, e[3]),
    )
}

/// Fits row `j` (one roughness) of an N×N table: the N entries along μ, warm-started
/// from normal incidence towards grazing.
pub fn fit_row(dist: Distribution, n: usize, j: usize) -> Vec<[f32; 4]> {
    let r = row_roughness(j, n);
    let mut params = [r.max(0.01), r.max(0.01), 0.0];
    (0..n)
        .map(|i| {
            let (m, p) = fit_entry(dist, column_cos(i, n), r, params, i == 0);
            params = p;
            table_entry(m)
        })
        .collect()
}

/// Fits the whole N×N table of `dist` (rows in parallel).
pub fn fit_table(dist: Distribution, n: usize) -> LtcTable {
    let rows: Vec<Vec<[f32; 4]>> = (0..n)
        .into_par_iter()
        .map(|j| fit_row(dist, n, j))
        .collect();
    LtcTable {
        size: n,
        distribution: dist,
        data: rows.into_iter().flatten().collect(),
    }
}

impl LtcTable {
    /// The table as little-endian f32 bytes (a, b, c, d per texel, row-major).
    pub fn to_bytes(&self) -> Vec<u8> {
        self.data
            .iter()
            .flat_map(|t| t.iter().flat_map(|x| x.to_le_bytes()))
            .collect()
    }
    /// Reads [`LtcTable::to_bytes`]' layout of an N×N table.
    pub fn from_bytes(dist: Distribution, bytes: &[u8]) -> Option<LtcTable> {
        let texels = bytes.len() / 16;
        let n = (texels as f64).sqrt().round() as usize;
        if n < 2 || n * n * 16 != bytes.len() {
            return None;
        }
        let f = |k: usize| f32::from_le_bytes(bytes[4 * k..4 * k + 4].try_into().unwrap());
        Some(LtcTable {
            size: n,
            distribution: dist,
            data: (0..texels)
                .map(|t| [f(4 * t), f(4 * t + 1), f(4 * t + 2), f(4 * t + 3)])
                .collect(),
        })
    }
    /// The fitted table of `dist` shipped with glint (data/ltc_*.bin).
    pub fn get(dist: Distribution) -> &'static LtcTable {
        static BECKMANN: OnceLock<LtcTable> = OnceLock::new();
        static GGX: OnceLock<LtcTable> = OnceLock::new();
        let (cell, bytes): (_, &[u8]) = match dist {
            Distribution::Beckmann => (&BECKMANN, include_bytes!("../../data/ltc_beckmann.bin")),
            Distribution::Ggx => (&GGX, include_bytes!("../../data/ltc_ggx.bin")),
        };
        cell.get_or_init(|| LtcTable::from_bytes(dist, bytes).expect("bundled LTC table"))
    }
    /// Bilinear lookup at (μ, r): the normalised M⁻¹ (module docs).
    pub fn inverse_matrix(&self, n_v: f64, r: f64) -> DMat3 {
        let n = self.size;
        let last = (n - 1) as f64;
        let x = ((1.0 - n_v.clamp(0.0, 1.0)).sqrt() * last).clamp(0.0, last);
        let y = (r * last).clamp(0.0, last);
        let (x0, y0) = (
            (x.floor() as usize).min(n - 2),
            (y.floor() as usize).min(n - 2),
        );
        let (fx, fy) = (x - x0 as f64, y - y0 as f64);
        let at = |x: usize, y: usize| self.data[y * n + x];
        let mut e = [0.0; 4];
        for (k, ek) in e.iter_mut().enumerate() {
            let top = at(x0, y0)[k] as f64 * (1.0 - fx) + at(x0 + 1, y0)[k] as f64 * fx;
            let bot = at(x0, y0 + 1)[k] as f64 * (1.0 - fx) + at(x0 + 1, y0 + 1)[k] as f64 * fx;
            *ek = top * (1.0 - fy) + bot * fy;
        }
        DMat3::from_cols(
            DVec3::new(e[0], 0.0, e[2]),
            DVec3::Y,
            DVec3::new(e[1], 0.0, e[3]),
        )
    }
}

/// ∫ over the upper hemisphere of D_M for the normalised M⁻¹ `inv` (the part of the
/// fitted lobe above the horizon, ≤ 1): the hemisphere l_z > 0 maps to the half space
/// n'·w > 0 with n' ∝ the last row of M, over which the clamped cosine integrates to
/// (1 + n'_z)/2. Dividing by it keeps a light over the whole hemisphere at E_ss.
pub fn hemisphere_fraction(inv: DMat3) -> f64 {
    // M⁻¹ = [[a, 0, b], [0, 1, 0], [c, 0, d]] (rows): M's last row ∝ (−c, 0, a)/(ad − bc).
    let (a, b, c, d) = (inv.col(0).x, inv.col(2).x, inv.col(0).z, inv.col(2).z);
    let det = a * d - b * c;
    let n = DVec3::new(-c, 0.0, a) * det.signum();
    0.5 * (1.0 + n.z / n.length())
}

/// Most vertices of a polygon [`polygon_integral`] takes.
pub const MAX_POLYGON_VERTICES: usize = 8;

/// ∫ over the spherical polygon with vertex directions `verts` (local frame, in order,
/// edges great arcs, at most [`MAX_POLYGON_VERTICES`]) of D_M for the normalised M⁻¹
/// `inv`: the polygon is transformed by M⁻¹, clipped to the upper hemisphere, and its
/// clamped-cosine integral summed edge by edge (Lambert's formula, ÷π). Counter-clockwise
/// seen from the origin is positive; the absolute value is returned (a one-sided light
/// facing the surface).
pub fn polygon_integral(inv: DMat3, verts: &[DVec3]) -> f64 {
    let mut poly = [DVec3::ZERO; MAX_POLYGON_VERTICES + 1];
    let n = verts.len().min(MAX_POLYGON_VERTICES);
    for k in 0..n {
        poly[k] = inv * verts[k];
    }
    let mut clipped = [DVec3::ZERO; MAX_POLYGON_VERTICES + 1];
    let mut m = 0;
    for k in 0..n {
        let a = poly[k];
        let b = poly[(k + 1) % n];
        if a.z > 0.0 {
            clipped[m] = a;
            m += 1;
        }
        if (a.z > 0.0) != (b.z > 0.0) {
            let t = a.z / (a.z - b.z);
            clipped[m] = a + t * (b - a);
            m += 1;
        }
    }
    if m < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    for k in 0..m {
        let a = clipped[k].normalize();
        let b = clipped[(k + 1) % m].normalize();
        sum += edge_integral(a, b);
    }
    (sum / (2.0 * PI)).abs()
}

/// z component of the edge integral acos(a·b) · (a × b)/|a × b| for unit a, b.
pub fn edge_integral(a: DVec3, b: DVec3) -> f64 {
    let c = a.cross(b);
    let s = c.length();
    if s < 1e-300 {
        return 0.0;
    }
    let theta = s.atan2(a.dot(b));
    theta * c.z / s
}

/// The local frame of a shading point for LTC lookups: rows t, b, n with t along v's
/// tangential part (v = (sin θ_v, 0, cos θ_v) in it). `v` and `n` unit, world.
pub fn shading_frame(n: DVec3, v: DVec3) -> DMat3 {
    let t = v - n * n.dot(v);
    let t = if t.length_squared() > 1e-20 {
        t.normalize()
    } else {
        super::Frame::from_normal(n).t
    };
    let b = n.cross(t);
    DMat3::from_cols(t, b, n).transpose()
}

/// Vertices of the regular octagon standing for a disc at infinity (axis `c`, unit; sin σ =
/// `sin_s`): on the gnomonic plane at c, radius tan σ · √(π / (2√2)), the octagon of the
/// disc's area (its solid angle within 10⁻³ of the cap's up to σ = 15°).
pub fn disc_octagon(c: DVec3, sin_s: f64) -> [DVec3; 8] {
    let f = super::Frame::from_normal(c);
    let cos_s = (1.0 - sin_s * sin_s).max(0.0).sqrt();
    let rad = sin_s / cos_s.max(1e-6) * OCTAGON_SCALE;
    std::array::from_fn(|k| {
        let a = k as f64 * std::f64::consts::FRAC_PI_4;
        (c + rad * (a.cos() * f.t + a.sin() * f.b)).normalize()
    })
}

/// √(π / (2√2)): the circumradius of the octagon with a unit circle's area.
pub const OCTAGON_SCALE: f64 = 1.053_896_5;

/// Centre weight of the 9-point disc rule (centre + 8 points at √(2/3) σ, weight 3/32 each:
/// exact for radial polynomials to r⁴ and angular orders to 7 over a uniform disc).
pub const DISC_RULE_CENTRE: f64 = 0.25;

/// The specular lobe over a disc light, as the real-time renderer evaluates it
/// (render/ltc.wgsl's `ltc_disc`), in f64: ∫_disc f(l)(n·l) dl / E_ss for the
/// single-scattering lobe with F = 1; `inv` the lobe's normalised M⁻¹, `frame` the shading
/// frame ([`shading_frame`]), `c` the disc's axis (world, unit), `sin_s` sin σ, `lobe`
/// f·(n·l) at a world direction.
///
/// The LTC integral I over the disc's octagon (fitted lobe, normalised above the
/// horizon) is corrected towards the exact lobe by the ratio ρ = Σ w_k f(l_k)(n·l_k) /
/// Σ w_k E_ss D_M(l_k) over a 9-point rule on the disc ([`DISC_RULE_CENTRE`]), in
/// proportion to how little of the lobe the disc covers: I·(w + (1 − w)ρ), w = min(I, 1).
/// A disc much smaller than the lobe gets the rule's value of the exact lobe; one that
/// covers the lobe gets the LTC's, exact in the limit of the whole hemisphere; between,
/// ρ takes out the fit's shape error (Beckmann's Gaussian lobe against the cosine's
/// heavier tails, up to 25% over a disc the lobe's size). tests/ltc.rs measures it.
pub fn lobe_over_disc(
    inv: DMat3,
    frame: DMat3,
    c: DVec3,
    sin_s: f64,
    e_ss: f64,
    lobe: impl Fn(DVec3) -> f64,
) -> f64 {
    let frac = hemisphere_fraction(inv);
    let local = disc_octagon(c, sin_s).map(|p| frame * p);
    let i = polygon_integral(inv, &local) / frac;
    let det = inv.determinant().abs();
    let density = |l: DVec3| {
        let lp = inv * (frame * l);
        let len = lp.length();
        (lp.z / len).max(0.0) / PI * det / (len * len * len) / frac
    };
    let f = super::Frame::from_normal(c);
    let cos_s = (1.0 - sin_s * sin_s).max(0.0).sqrt();
    // The ring at ρ = √(2/3) σ: sin and cos of it from sin σ, cos σ.
    let rho = (2.0f64 / 3.0).sqrt() * sin_s.atan2(cos_s);
    let (sr, cr) = rho.sin_cos();
    let mut sf = DISC_RULE_CENTRE * lobe(c);
    let mut sd = DISC_RULE_CENTRE * density(c);
    let ring = (1.0 - DISC_RULE_CENTRE) / 8.0;
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4;
        let l = f.to_world(DVec3::new(sr * a.cos(), sr * a.sin(), cr));
        sf += ring * lobe(l);
        sd += ring * density(l);
    }
    let w = i.min(1.0);
    let ratio = if sd * e_ss > 0.0 {
        sf / (e_ss * sd)
    } else {
        1.0
    };
    // The rule is trusted as far as it integrates the fitted lobe over the disc like the
    // exact LTC integral does (q = 1): a lobe narrower than the disc in some direction
    // (grazing views) falls between its points.
    let q = sd * 2.0 * PI * (1.0 - cos_s) / i.max(1e-30);
    let trust = (1.0 - q.max(1e-30).ln().abs()).clamp(0.0, 1.0);
    i * (1.0 + (1.0 - w) * trust * (ratio - 1.0))
}
