//! The environment map as the scene's only emitter: lookup with the case's rotation about
//! +Y, and importance sampling from a piecewise-constant distribution over the lat-long
//! texel cells (weight = luminance · exact cell solid angle, so the sin θ factor is
//! included): the cell is drawn from an alias table (Walker; Vose's construction) in O(1),
//! then uniformly in (cos θ, φ) within the cell. A second, MIS-compensated table
//! ([`EnvTable::Compensated`]) serves vertices whose BSDF samples spread over the
//! hemisphere.
//!
//! Radiance seen in world direction w is map(R_y(deg)⁻¹ w) (cases.json conventions),
//! interpolated bilinearly between texel centres with the map's row placement.

use glam::DVec3;
use glint_core::envmap::{latlong, EnvMap, LatLongRows, Layout};
use glint_core::image::luminance;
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
    /// Per cell (row-major), everything a sample reads in one place (one cache line
    /// instead of three arrays): its alias-table entry and its pdf; for each
    /// [`EnvTable`] (the compensated one the plain one's copy for a constant map).
    cells: [Vec<Cell>; 2],
    /// Per row: cos θ at the band's two edges.
    band_cos: Vec<(f64, f64)>,
    /// Probability of each cell per table (tests).
    #[cfg(test)]
    cell_p: [Vec<f64>; 2],
}

/// Which of the emitter's two distributions a path vertex samples
/// ([`EnvTable::for_material`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EnvTable {
    /// Cell weight = luminance (the largest of the cell's texel and its 4 neighbours)
    /// plus a floor, times the cell's solid angle: every cell can be drawn.
    Plain = 0,
    /// MIS compensation (Karlík, Šik, Vévoda, Skřivan & Křivánek 2019): the plain weight
    /// less the map's mean, clamped at 0, so the emitter's samples go where the map
    /// exceeds its mean and the BSDF samples take the rest. For vertices whose BSDF
    /// samples spread over the hemisphere.
    Compensated = 1,
}

/// Roughness (Beckmann m or GGX α) from which a glossy lobe counts as broad enough for
/// [`EnvTable::Compensated`]. Measured against the metal-sphere references: from
/// m = 0.3 the compensated table lowers the noise; at m = 0.02–0.05 under small lamps it
/// raised the heavy-tailed error (256 spp bias −1.9% against +0.05%), because the sharper
/// emitter pdf takes weight from the BSDF samples that find the lamps.
pub const COMPENSATED_MIN_ROUGHNESS: f64 = 0.2;

impl EnvTable {
    /// The table for a vertex of `material`: compensated where every lobe is diffuse or
    /// at least [`COMPENSATED_MIN_ROUGHNESS`] rough, plain otherwise.
    pub fn for_material(material: &glint_core::brdf::material::Material) -> EnvTable {
        use glint_core::brdf::material::Material;
        let broad = match material {
            Material::Diffuse { .. } => true,
            Material::CookTorrance { m, .. } | Material::Paper { m, .. } => {
                *m >= COMPENSATED_MIN_ROUGHNESS
            }
            Material::Gltf { roughness, .. } => {
                glint_core::brdf::gltf::alpha(*roughness) >= COMPENSATED_MIN_ROUGHNESS
            }
            _ => false,
        };
        if broad {
            EnvTable::Compensated
        } else {
            EnvTable::Plain
        }
    }
}

/// A world direction's polar angle θ from +Y and azimuth φ ∈ [0, 2π) in the map's frame
/// ([`EnvLight::locate`]).
#[derive(Clone, Copy, Debug)]
pub struct MapPoint {
    theta: f64,
    phi: f64,
}

/// One cell of the distribution: drawn with probability `keep` when its slot of the alias
/// table is chosen, else replaced by `alias`; `pdf` is its probability over its solid
/// angle (the density per steradian of directions inside it). Single precision, 12 bytes:
/// the cells of a 1k map (6 MB) and its texels (6 MB) then fit a 16 MB L3 together,
/// where f64 cells (24 bytes) made each draw miss it; `sample`, `pdf` and `eval_and_pdf`
/// read the same rounded pdf, so the estimator stays consistent (the rounding moves each
/// cell's probability by ≤ 6e-8 relative).
#[derive(Clone, Copy, Debug)]
struct Cell {
    keep: f32,
    pdf: f32,
    alias: u32,
}

/// Vose's alias table for the probabilities `p` (summing to 1): (keep, alias).
fn alias_table(p: &[f64]) -> (Vec<f64>, Vec<u32>) {
    let n = p.len();
    let mut keep: Vec<f64> = p.iter().map(|v| v * n as f64).collect();
    let mut alias: Vec<u32> = (0..n as u32).collect();
    let (mut small, mut large): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| keep[i] < 1.0);
    while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
        small.pop();
        alias[s] = l as u32;
        keep[l] -= 1.0 - keep[s];
        if keep[l] < 1.0 {
            large.pop();
            small.push(l);
        }
    }
    // What is left is 1 up to rounding.
    for i in small.into_iter().chain(large) {
        keep[i] = 1.0;
    }
    (keep, alias)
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
        let row_omega: Vec<f64> = (0..h)
            .map(|y| latlong::texel_solid_angle(rows, w, h, y))
            .collect();
        let mut cell_w = vec![0.0; w * h];
        for (y, &om) in row_omega.iter().enumerate() {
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
        let mean_density = cell_w.iter().sum::<f64>() / (row_omega.iter().sum::<f64>() * w as f64);
        let compensated: Vec<f64> = cell_w
            .iter()
            .enumerate()
            .map(|(i, &v)| (v - mean_density * row_omega[i / w]).max(0.0))
            .collect();
        let table = |weights: &[f64]| {
            let total: f64 = weights.iter().sum();
            let cell_p: Vec<f64> = weights.iter().map(|v| v / total).collect();
            let (keep, alias) = alias_table(&cell_p);
            let cells: Vec<Cell> = (0..w * h)
                .map(|i| Cell {
                    keep: keep[i] as f32,
                    pdf: (cell_p[i] / row_omega[i / w]) as f32,
                    alias: alias[i],
                })
                .collect();
            (cells, cell_p)
        };
        let (plain, plain_p) = table(&cell_w);
        // A constant map has nothing above its mean: both tables are the plain one.
        let (comp, comp_p) = if compensated.iter().sum::<f64>() > 0.0 {
            table(&compensated)
        } else {
            (plain.clone(), plain_p.clone())
        };
        #[cfg(not(test))]
        let _ = (plain_p, comp_p);
        let band_cos = (0..h)
            .map(|y| {
                let (t0, t1) = latlong::row_band(rows, h, y);
                (t0.cos(), t1.cos())
            })
            .collect();
        Ok(EnvLight {
            env,
            rot: rotation_y(rotation_deg),
            w,
            h,
            rows,
            cells: [plain, comp],
            band_cos,
            #[cfg(test)]
            cell_p: [plain_p, comp_p],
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
        let (theta, phi) = self.angles(dir);
        self.radiance_at(theta, phi)
    }

    /// [`EnvLight::eval`] and [`EnvLight::pdf`] of one direction, its map angles computed
    /// once (a BSDF-sampled ray that escapes needs both).
    pub fn eval_and_pdf(&self, dir: DVec3, table: EnvTable) -> ([f64; 3], f64) {
        self.eval_and_pdf_at(self.locate(dir, table), table)
    }

    /// Where world direction `dir` (unit) falls on the map, for [`EnvLight::eval_at`] and
    /// [`EnvLight::eval_and_pdf_at`]; asks the cache for the cell and the texels those
    /// read (the cell of `table`), so that other work runs while they load.
    pub fn locate(&self, dir: DVec3, table: EnvTable) -> MapPoint {
        let (theta, phi) = self.angles(dir);
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let (x, y) = self.cell_at(theta, phi);
            let col = self.column_of_phi(phi);
            let row = latlong::row_of_theta(self.rows, self.h, theta);
            let img = &self.env.images()[0];
            // The bilinear lookup's two rows (clamped like it), at its left column.
            let cx = (col.max(0.0) as usize).min(self.w - 1);
            let r0 = (row.max(0.0) as usize).min(self.h - 1);
            let r1 = (r0 + 1).min(self.h - 1);
            // SAFETY: prefetching never faults; every address is in bounds anyway.
            unsafe {
                let cells = &self.cells[table as usize];
                _mm_prefetch::<_MM_HINT_T0>(cells.as_ptr().add(y * self.w + x).cast());
                _mm_prefetch::<_MM_HINT_T0>(img.pixels.as_ptr().add(r0 * self.w + cx).cast());
                _mm_prefetch::<_MM_HINT_T0>(img.pixels.as_ptr().add(r1 * self.w + cx).cast());
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = table;
        MapPoint { theta, phi }
    }

    /// [`EnvLight::eval`] at a located direction.
    pub fn eval_at(&self, p: MapPoint) -> [f64; 3] {
        self.radiance_at(p.theta, p.phi)
    }

    /// [`EnvLight::eval_and_pdf`] at a located direction.
    pub fn eval_and_pdf_at(&self, p: MapPoint, table: EnvTable) -> ([f64; 3], f64) {
        let (x, y) = self.cell_at(p.theta, p.phi);
        (
            self.radiance_at(p.theta, p.phi),
            self.cells[table as usize][y * self.w + x].pdf as f64,
        )
    }

    /// Polar angle θ from +Y and azimuth φ ∈ [0, 2π) of world direction `dir` in the
    /// map's frame, after the normalisation `EnvMap::radiance` applies
    /// (docs/conventions.md, lat-long maps).
    fn angles(&self, dir: DVec3) -> (f64, f64) {
        let m = mat_t_vec(&self.rot, dir);
        let m = m / (m.x * m.x + m.y * m.y + m.z * m.z).sqrt();
        let theta = m.y.clamp(-1.0, 1.0).acos();
        let mut phi = m.x.atan2(-m.z);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        (theta, phi)
    }

    /// The map's radiance at (θ, φ): `EnvMap::radiance`'s bilinear lookup.
    fn radiance_at(&self, theta: f64, phi: f64) -> [f64; 3] {
        self.radiance_at_column(self.column_of_phi(phi), theta)
    }

    /// The continuous column of azimuth φ (texel centres at integers).
    fn column_of_phi(&self, phi: f64) -> f64 {
        phi / (2.0 * PI) * self.w as f64 - 0.5
    }

    /// The map's radiance at continuous column `col` (texel centres at integers, as
    /// latlong::texel_of gives) and polar angle θ, bilinear between texel centres.
    fn radiance_at_column(&self, col: f64, theta: f64) -> [f64; 3] {
        let row = latlong::row_of_theta(self.rows, self.h, theta);
        glint_core::envmap::bilinear(&self.env.images()[0], col, row, true).map(|v| v as f64)
    }

    #[cfg(test)]
    fn cell_of(&self, m: DVec3) -> (usize, usize) {
        let (theta, phi) = self.angles(mat_vec(&self.rot, m));
        self.cell_at(theta, phi)
    }

    fn cell_at(&self, theta: f64, phi: f64) -> (usize, usize) {
        let x = ((phi / (2.0 * PI) * self.w as f64) as usize).min(self.w - 1);
        let y = match self.rows {
            LatLongRows::Centre => ((theta / PI * self.h as f64) as usize).min(self.h - 1),
            LatLongRows::Poles => {
                ((theta / PI * (self.h - 1) as f64).round() as usize).min(self.h - 1)
            }
        };
        (x, y)
    }

    /// Pdf (per solid angle) of [`EnvLight::sample`] with `table` producing world
    /// direction `dir`.
    pub fn pdf(&self, dir: DVec3, table: EnvTable) -> f64 {
        let (theta, phi) = self.angles(dir);
        let (x, y) = self.cell_at(theta, phi);
        self.cells[table as usize][y * self.w + x].pdf as f64
    }

    /// Asks the cache for what [`EnvLight::sample`] of `u` reads first: its alias-table
    /// slot and the texels of the slot's own cell.
    #[inline]
    pub fn prefetch(&self, u: [f64; 2], table: EnvTable) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let cells = &self.cells[table as usize];
            let n = cells.len();
            let i = ((u[0].clamp(0.0, 1.0) * n as f64) as usize).min(n - 1);
            let img = &self.env.images()[0];
            // SAFETY: prefetching never faults; both addresses are in bounds anyway.
            unsafe {
                _mm_prefetch::<_MM_HINT_T0>(cells.as_ptr().add(i).cast());
                _mm_prefetch::<_MM_HINT_T0>(img.pixels.as_ptr().add(i).cast());
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = (u, table);
    }

    /// A direction from the emitter's distribution `table`: (world direction, radiance,
    /// pdf).
    pub fn sample(&self, u: [f64; 2], table: EnvTable) -> (DVec3, [f64; 3], f64) {
        let cells = &self.cells[table as usize];
        // The cell from the alias table with u[0]; the fraction left over places the
        // point in cos θ within the cell, u[1] in φ.
        let n = cells.len();
        let scaled = u[0].clamp(0.0, 1.0) * n as f64;
        let i = (scaled as usize).min(n - 1);
        let frac = (scaled - i as f64).clamp(0.0, 1.0);
        let slot = &cells[i];
        let keep = slot.keep as f64;
        let (cell, ur) = if frac < keep {
            (i, frac / keep)
        } else {
            (
                slot.alias as usize,
                (frac - keep) / (1.0 - keep).max(1e-300),
            )
        };
        let (x, y) = (cell % self.w, cell / self.w);
        let uc = u[1];
        let (c0, c1) = self.band_cos[y];
        let cos = c0 + ur.clamp(0.0, 1.0) * (c1 - c0);
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = 2.0 * PI * (x as f64 + uc.clamp(0.0, 1.0)) / self.w as f64;
        let m = DVec3::new(phi.sin() * sin, cos, -phi.cos() * sin);
        let dir = mat_vec(&self.rot, m);
        let pdf = cells[cell].pdf as f64;
        // The radiance at the point drawn, from its map coordinates (column x + uc, and
        // θ = acos(cos θ)) without the round trip through the world direction.
        let theta = cos.clamp(-1.0, 1.0).acos();
        let radiance = self.radiance_at_column(x as f64 + uc.clamp(0.0, 1.0) - 0.5, theta);
        (dir, radiance, pdf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glint_core::RgbImage;

    /// A small map with a bright spot and a gradient.
    fn light(rows: LatLongRows) -> EnvLight {
        let (w, h) = (32, 16);
        let mut img = RgbImage::new(w, h);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            let (x, y) = (i % w, i / w);
            let v = 0.2 + y as f32 * 0.05 + if (x, y) == (9, 5) { 500.0 } else { 0.0 };
            *p = [v, v * 0.8, v * 0.5];
        }
        let env = EnvMap::from_image(
            std::path::Path::new("t.pfm"),
            img,
            Some(Layout::LatLong),
            rows,
        )
        .unwrap();
        EnvLight::new(&Environment {
            map: env,
            path: "t.pfm".into(),
            rotation_deg: 30.0,
        })
        .unwrap()
    }

    #[test]
    fn alias_table_keeps_every_probability() {
        let p = [0.5, 0.0, 0.125, 0.25, 0.125];
        let (keep, alias) = alias_table(&p);
        let n = p.len() as f64;
        let mut got = [0.0; 5];
        for i in 0..p.len() {
            got[i] += keep[i] / n;
            got[alias[i] as usize] += (1.0 - keep[i]) / n;
        }
        for i in 0..p.len() {
            assert!((got[i] - p[i]).abs() < 1e-15, "{i}: {} vs {}", got[i], p[i]);
        }
    }

    /// Sampled directions land in the cells with the cells' probabilities (a χ² bound at
    /// 400k samples), and the pdf and radiance returned with each sample are `pdf` and
    /// `eval` of its direction.
    #[test]
    fn samples_follow_the_cell_distribution_and_report_their_pdf() {
        for rows in [LatLongRows::Centre, LatLongRows::Poles] {
            let l = light(rows);
            for table in [EnvTable::Plain, EnvTable::Compensated] {
                let cell_p = &l.cell_p[table as usize];
                let n = 400_000usize;
                let mut counts = vec![0usize; cell_p.len()];
                let mut s = 0x2545_f491_4f6c_dd1du64;
                let mut next = || {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    (s >> 11) as f64 / (1u64 << 53) as f64
                };
                for _ in 0..n {
                    let (dir, radiance, pdf) = l.sample([next(), next()], table);
                    let (x, y) = l.cell_of(mat_t_vec(&l.rot, dir));
                    counts[y * l.w + x] += 1;
                    let want_pdf = l.pdf(dir, table);
                    assert!((pdf / want_pdf - 1.0).abs() < 1e-9, "{pdf} vs {want_pdf}");
                    // The radiance returned is the map's in that direction.
                    let want = l.eval(dir);
                    for c in 0..3 {
                        assert!(
                            (radiance[c] - want[c]).abs() <= 1e-4 * want[c].abs().max(1.0),
                            "{radiance:?} vs {want:?}"
                        );
                    }
                }
                // The plain table draws every cell; the compensated one only the cells
                // above the map's mean (here the spot's five).
                let drawn = cell_p.iter().filter(|&&p| p > 0.0).count();
                match table {
                    EnvTable::Plain => assert_eq!(drawn, cell_p.len()),
                    EnvTable::Compensated => assert_eq!(drawn, 5),
                }
                for (&c, &p) in counts.iter().zip(cell_p) {
                    assert!(p > 0.0 || c == 0, "a cell of probability 0 drawn {c} times");
                }
                // Pearson's χ² over the cells that can be drawn: mean (cells − 1), sd
                // √(2·(cells − 1)).
                let chi2: f64 = counts
                    .iter()
                    .zip(cell_p)
                    .filter(|(_, &p)| p > 0.0)
                    .map(|(&c, &p)| (c as f64 - n as f64 * p).powi(2) / (n as f64 * p))
                    .sum();
                let dof = (drawn - 1) as f64;
                assert!(
                    chi2 < dof + 6.0 * (2.0 * dof).sqrt(),
                    "{rows:?} {table:?}: χ² {chi2} for {dof} dof"
                );
            }
        }
    }

    /// The compensated table is the plain weights less their mean per solid angle,
    /// clamped at 0, renormalised: checked cell by cell against that formula in f64.
    #[test]
    fn the_compensated_table_is_the_plain_one_less_its_mean() {
        let l = light(LatLongRows::Centre);
        let [plain, comp] = &l.cell_p;
        let omega: Vec<f64> = (0..l.h)
            .map(|y| latlong::texel_solid_angle(l.rows, l.w, l.h, y))
            .collect();
        // Plain probabilities are weights / total; the mean density is 1 / (4π) of them.
        let total_omega: f64 = omega.iter().sum::<f64>() * l.w as f64;
        let want: Vec<f64> = plain
            .iter()
            .enumerate()
            .map(|(i, &p)| (p - omega[i / l.w] / total_omega).max(0.0))
            .collect();
        let sum: f64 = want.iter().sum();
        for (i, (&c, &w)) in comp.iter().zip(&want).enumerate() {
            assert!((c - w / sum).abs() < 1e-12, "cell {i}: {c} vs {}", w / sum);
        }
    }
}
