//! The environment map as the scene's only emitter: lookup with the case's rotation about
//! +Y, and importance sampling from a piecewise-constant distribution over the lat-long
//! texel cells (weight = luminance · exact cell solid angle, so the sin θ factor is
//! included), sampled uniformly in (cos θ, φ) within the cell.
//!
//! Radiance seen in world direction w is map(R_y(deg)⁻¹ w) (cases.json conventions),
//! interpolated bilinearly between texel centres with the map's row placement.

use glam::DVec3;
use glint_core::envmap::{latlong, EnvMap, LatLongRows, Layout};
use glint_core::reference::luminance;
use glint_core::sh::rotate::rotation_y;
use glint_scene::Environment;
use std::f64::consts::PI;

/// The environment emitter.
pub struct EnvLight {
    env: EnvMap,
    /// world = rot · map
    rot: [[f64; 3]; 3],
    w: usize,
    h: usize,
    rows: LatLongRows,
    /// Cumulative row weights (h + 1 entries, normalised).
    row_cdf: Vec<f64>,
    /// Per row: cumulative column weights (w + 1 entries, normalised).
    col_cdf: Vec<Vec<f64>>,
    /// Probability of each cell.
    cell_p: Vec<f64>,
}

fn mat_vec(m: &[[f64; 3]; 3], v: DVec3) -> DVec3 {
    DVec3::new(
        m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
        m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
        m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
    )
}

fn mat_t_vec(m: &[[f64; 3]; 3], v: DVec3) -> DVec3 {
    DVec3::new(
        m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
        m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
        m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z,
    )
}

impl EnvLight {
    /// The emitter of a scene's environment (its lat-long map, rotated by its
    /// `rotation_deg` about +Y; glint-scene has resampled other layouts already).
    pub fn new(environment: &Environment) -> glint_core::Result<Self> {
        let env = environment.map.clone();
        let rotation_deg = environment.rotation_deg;
        if env.layout() != Layout::LatLong {
            return Err(glint_core::Error::Invalid(
                "the environment emitter needs a lat-long map".into(),
            ));
        }
        let img = &env.images()[0];
        let (w, h, rows) = (img.width, img.height, env.rows());
        let mean: f64 = img
            .pixels
            .iter()
            .map(|p| luminance(p.map(|v| v as f64)))
            .sum::<f64>()
            / (w * h) as f64;
        let floor = 1e-3 * mean.max(1e-12);
        // A cell's weight: the largest luminance among its texel and 4 neighbours (the
        // bilinear function inside the cell never exceeds it), plus a floor so that every
        // cell can be sampled.
        let lum = |x: usize, y: usize| luminance(img.get(x, y).map(|v| v as f64));
        let mut cell_w = vec![0.0; w * h];
        for y in 0..h {
            let om = latlong::texel_solid_angle(rows, w, h, y);
            for x in 0..w {
                let mut m = lum(x, y);
                m = m.max(lum((x + 1) % w, y)).max(lum((x + w - 1) % w, y));
                if y > 0 {
                    m = m.max(lum(x, y - 1));
                }
                if y + 1 < h {
                    m = m.max(lum(x, y + 1));
                }
                cell_w[y * w + x] = (m + floor) * om;
            }
        }
        let total: f64 = cell_w.iter().sum();
        let mut row_cdf = vec![0.0; h + 1];
        let mut col_cdf = Vec::with_capacity(h);
        for y in 0..h {
            let row = &cell_w[y * w..(y + 1) * w];
            let rs: f64 = row.iter().sum();
            row_cdf[y + 1] = row_cdf[y] + rs / total;
            let mut c = vec![0.0; w + 1];
            for x in 0..w {
                c[x + 1] = c[x] + row[x] / rs.max(1e-300);
            }
            col_cdf.push(c);
        }
        let cell_p = cell_w.iter().map(|v| v / total).collect();
        Ok(EnvLight {
            env,
            rot: rotation_y(rotation_deg),
            w,
            h,
            rows,
            row_cdf,
            col_cdf,
            cell_p,
        })
    }

    /// The map in its own frame (lat-long; other layouts were resampled).
    pub fn map(&self) -> &EnvMap {
        &self.env
    }

    /// The rotation world = R · map (row-major).
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        self.rot
    }

    /// Radiance arriving from world direction `dir` (unit).
    pub fn eval(&self, dir: DVec3) -> [f64; 3] {
        let m = mat_t_vec(&self.rot, dir);
        self.env.radiance(m.to_array()).map(|v| v as f64)
    }

    fn cell_of(&self, m: DVec3) -> (usize, usize) {
        let theta = m.y.clamp(-1.0, 1.0).acos();
        let mut phi = m.x.atan2(-m.z);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let x = ((phi / (2.0 * PI) * self.w as f64) as usize).min(self.w - 1);
        let y = match self.rows {
            LatLongRows::Centre => ((theta / PI * self.h as f64) as usize).min(self.h - 1),
            LatLongRows::Poles => {
                ((theta / PI * (self.h - 1) as f64).round() as usize).min(self.h - 1)
            }
        };
        (x, y)
    }

    /// Pdf (per solid angle) of [`EnvLight::sample`] producing world direction `dir`.
    pub fn pdf(&self, dir: DVec3) -> f64 {
        let m = mat_t_vec(&self.rot, dir);
        let (x, y) = self.cell_of(m);
        self.cell_p[y * self.w + x] / latlong::texel_solid_angle(self.rows, self.w, self.h, y)
    }

    /// A direction from the emitter's distribution: (world direction, radiance, pdf).
    pub fn sample(&self, u: [f64; 2]) -> (DVec3, [f64; 3], f64) {
        let y = find(&self.row_cdf, u[0]);
        let ur = (u[0] - self.row_cdf[y]) / (self.row_cdf[y + 1] - self.row_cdf[y]).max(1e-300);
        let cc = &self.col_cdf[y];
        let x = find(cc, u[1]);
        let uc = (u[1] - cc[x]) / (cc[x + 1] - cc[x]).max(1e-300);
        let (t0, t1) = latlong::row_band(self.rows, self.h, y);
        let cos = t0.cos() + ur.clamp(0.0, 1.0) * (t1.cos() - t0.cos());
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = 2.0 * PI * (x as f64 + uc.clamp(0.0, 1.0)) / self.w as f64;
        let m = DVec3::new(phi.sin() * sin, cos, -phi.cos() * sin);
        let dir = mat_vec(&self.rot, m);
        let pdf =
            self.cell_p[y * self.w + x] / latlong::texel_solid_angle(self.rows, self.w, self.h, y);
        (dir, self.eval(dir), pdf)
    }
}

/// Index i with cdf[i] ≤ u < cdf[i+1] (cdf ascending from 0 to 1).
fn find(cdf: &[f64], u: f64) -> usize {
    let n = cdf.len() - 1;
    let mut lo = 0;
    let mut hi = n;
    while lo + 1 < hi {
        let mid = (lo + hi) / 2;
        if cdf[mid] <= u {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // Skip empty cells.
    while lo + 1 < n && cdf[lo + 1] <= cdf[lo] {
        lo += 1;
    }
    lo
}
