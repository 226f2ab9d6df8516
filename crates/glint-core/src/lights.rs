//! Concentrated light sources in an environment map: extraction as analytic disc lights
//! and the smooth residual map that stays image-based.
//!
//! Nine SH coefficients cannot hold a sun or a lamp (docs/realtime.md, "Extracted
//! lights"). [`extract_lights`] finds the map's concentrated bright regions, removes each
//! from the map — the removed texels are filled by Shepard interpolation from a ring of
//! texels around them, never above the original texel — and returns them as
//! [`DistantLight`]s: a direction, an angular radius (a disc at infinity) and a mean
//! radiance. Energy is conserved by construction: a light's power is
//! Σ (original − residual) · ΔΩ over its texels, so residual + lights = original up to
//! floating-point rounding.
//!
//! Frames and units: directions are unit vectors in the map's frame (docs/conventions.md;
//! world = R_y(rotation) · map); radiance is in the map's units; a light's
//! [`DistantLight::irradiance`] (radiance × solid angle) is the irradiance it gives a
//! surface facing it.
//!
//! Detection ("auto" threshold, documented in docs/realtime.md): a texel is a candidate
//! when its luminance exceeds [`AUTO_THRESHOLD`] × the map's mean luminance (the
//! solid-angle-weighted mean, Σ Y ΔΩ / 4π). Candidates are grouped into 8-connected
//! regions (wrapping in longitude and across the poles); each region grows into
//! neighbours above [`GROW_FRACTION`] of the threshold and then by [`RIM_TEXELS`] texels to
//! take the anti-aliased rim. Regions are ranked by luminous power; automatic mode keeps
//! those carrying at least [`AUTO_MIN_POWER_FRACTION`] of the map's power, up to
//! [`MAX_LIGHTS`]; `count` keeps the `count` strongest. Regions larger than
//! [`MAX_REGION_SOLID_ANGLE`] are not concentrated sources and stay in the map. A region
//! whose second angular moments differ by more than [`ELONGATION_SPLIT`]× (a strip light,
//! a window) becomes several discs along its long axis.

use crate::envmap::{EnvMap, Layout};
use crate::image::luminance;
use crate::{Error, Result};
use serde::Serialize;

/// Threshold of the automatic detection, × the map's mean luminance.
pub const AUTO_THRESHOLD: f64 = 12.0;
/// Regions grow into neighbours brighter than this fraction of the threshold.
pub const GROW_FRACTION: f64 = 0.25;
/// Texels added around each grown region (the anti-aliased rim and bilinear spread).
pub const RIM_TEXELS: usize = 2;
/// Width of the ring of texels outside a region that its fill is interpolated from.
pub const RING_TEXELS: usize = 2;
/// A source's core holds the connected texels brighter than this fraction of its peak;
/// the rest of its region (a sun's glow) becomes a second, wider disc, its halo.
pub const CORE_FRACTION: f64 = 0.02;
/// A halo (the region outside its core) with less than this share of the region's
/// luminous power joins the core.
pub const HALO_MIN_FRACTION: f64 = 0.1;
/// Widest halo extracted, radians (as the radius of the disc of equal second moment).
pub const MAX_HALO_RADIUS: f64 = 0.4;
/// Smallest peak luminance, × the map's mean, of a source kept in automatic mode.
pub const AUTO_MIN_PEAK: f64 = 50.0;
/// Smallest share of the map's luminous power a region needs in automatic mode.
pub const AUTO_MIN_POWER_FRACTION: f64 = 0.02;
/// At most this many lights are extracted (also the real-time renderer's limit).
pub const MAX_LIGHTS: usize = 8;
/// Regions larger than this (sr) are not treated as concentrated sources.
pub const MAX_REGION_SOLID_ANGLE: f64 = 1.0;
/// Ratio of the principal second moments above which a region is split into discs.
pub const ELONGATION_SPLIT: f64 = 4.0;
/// Most discs one elongated region becomes.
pub const MAX_DISCS_PER_REGION: usize = 4;
/// Largest angular radius of a disc light, radians.
pub const MAX_ANGULAR_RADIUS: f64 = 1.0;
/// Widest source whose reflections the disc stands for, radians (2°, four times the
/// sun's radius): wider ones — a softbox, a sky's glow, a sun's aureole — keep their
/// specular in the map ([`DistantLight::specular_in_map`]), where the prefiltered map
/// holds their true shape (docs/realtime.md, "Extracted lights").
pub const COMPACT_RADIUS: f64 = 0.0349;
/// Largest [`DistantLight::shape_error`] of a source wider than [`COMPACT_RADIUS`] whose
/// reflections the disc still stands for (shaded by LTC, render/ltc.wgsl): a lamp or a
/// softbox of roughly even radiance. Sources further from a uniform disc — a sky's glow,
/// a sun's aureole, a strip — keep their specular in the map.
pub const MAX_SHAPE_ERROR: f64 = 0.35;
/// Ring texels used per fill (evenly subsampled when the ring is longer).
const MAX_RING_SAMPLES: usize = 512;

/// An analytic light at infinity: a disc of uniform radiance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DistantLight {
    /// Unit direction towards the light's centre (map frame unless stated otherwise).
    pub direction: [f64; 3],
    /// Angular radius of the disc, radians.
    pub angular_radius: f64,
    /// Mean radiance over the disc, linear RGB in the map's units.
    pub radiance: [f64; 3],
    /// The light's specular stays in the map: a source the disc does not represent in
    /// reflections (wider than [`COMPACT_RADIUS`], or an elongated region split into
    /// discs) is left in [`Extraction::specular_residual`], which the real-time
    /// renderer's specular prefilter reads, and the disc carries only its diffuse light
    /// and shadows. False for compact sources (suns, lamps), for wider single sources
    /// that a uniform disc represents within [`MAX_SHAPE_ERROR`], and for lights not
    /// taken from a map.
    pub specular_in_map: bool,
    /// How far the uniform disc is from the source it was made of: the total-variation
    /// distance (0…1) between the source's luminous power over its texels and the
    /// disc's (texels on the disc's edge counted by the share of them inside it); 0 for
    /// lights not taken from a map, 1 for a region split into several discs.
    pub shape_error: f64,
}

impl DistantLight {
    /// Why glint's real-time renderer takes the light's specular from the disc or from the
    /// map ([`COMPACT_RADIUS`], [`MAX_SHAPE_ERROR`]), for reports (`glint sh`, the viewer).
    pub fn specular_reason(&self) -> String {
        if !self.specular_in_map {
            if self.angular_radius <= COMPACT_RADIUS {
                "disc (compact)".into()
            } else {
                format!(
                    "disc (wider than 2°, but a uniform disc within {:.0}% of it)",
                    100.0 * self.shape_error
                )
            }
        } else if self.shape_error >= 1.0 {
            "map (elongated: split into discs, which would not reflect like it)".into()
        } else {
            format!(
                "map for narrow lobes, the disc for wide ones (wider than 2° and {:.0}% from a uniform disc, over {:.0}%)",
                100.0 * self.shape_error,
                100.0 * MAX_SHAPE_ERROR
            )
        }
    }

    /// Solid angle of the disc, sr: 2π(1 − cos σ).
    pub fn solid_angle(&self) -> f64 {
        cap_solid_angle(self.angular_radius)
    }

    /// Radiance × solid angle: the irradiance on a surface facing the light, RGB.
    pub fn irradiance(&self) -> [f64; 3] {
        let o = self.solid_angle();
        self.radiance.map(|c| c * o)
    }

    /// Irradiance on a surface with unit normal `n`: the disc's radiance integrated
    /// against the clamped cosine, with the part below the horizon removed
    /// ([`cap_clamped_cosine`]).
    pub fn irradiance_at(&self, n: [f64; 3]) -> [f64; 3] {
        let c = n[0] * self.direction[0] + n[1] * self.direction[1] + n[2] * self.direction[2];
        let k = cap_clamped_cosine(c, self.angular_radius);
        self.radiance.map(|l| l * k)
    }

    /// The disc's SH radiance coefficients up to `order` (docs/conventions.md' basis, the
    /// light's frame), exact for a uniform cap of half-angle σ: by Funk–Hecke,
    /// c_lm = 2π L Y_lm(ω₀) ∫_{cos σ}^1 P_l(t) dt, with ∫_c^1 P_0 = 1 − c and
    /// ∫_c^1 P_l = (P_{l−1}(c) − P_{l+1}(c))/(2l + 1). RGB per coefficient, index l² + l + m.
    pub fn sh(&self, order: usize) -> Vec<[f64; 3]> {
        let n = crate::sh::basis::num_coeffs(order);
        let k = crate::sh::basis::normalisation(order);
        let mut y = vec![0.0; n];
        crate::sh::basis::eval_with(order, &k, self.direction, &mut y);
        let c = self.angular_radius.clamp(0.0, MAX_ANGULAR_RADIUS).cos();
        // P_0 … P_{order+1} at c.
        let mut p = vec![1.0, c];
        for l in 1..=order {
            let next = ((2 * l + 1) as f64 * c * p[l] - l as f64 * p[l - 1]) / (l + 1) as f64;
            p.push(next);
        }
        let mut out = vec![[0.0; 3]; n];
        for l in 0..=order {
            let band = if l == 0 {
                1.0 - c
            } else {
                (p[l - 1] - p[l + 1]) / (2 * l + 1) as f64
            };
            for i in l * l..(l + 1) * (l + 1) {
                let w = 2.0 * std::f64::consts::PI * band * y[i];
                out[i] = self.radiance.map(|r| r * w);
            }
        }
        out
    }

    /// The light rotated about +Y by `deg` degrees (world = R_y(deg) · map).
    pub fn rotated_y(&self, deg: f64) -> DistantLight {
        let (s, c) = deg.to_radians().sin_cos();
        let [x, y, z] = self.direction;
        DistantLight {
            direction: [x * c + z * s, y, -x * s + z * c],
            ..*self
        }
    }
}

/// Solid angle of a cone of half-angle `sigma`, sr.
pub fn cap_solid_angle(sigma: f64) -> f64 {
    2.0 * std::f64::consts::PI * (1.0 - sigma.cos())
}

/// ∫ max(0, n·ω) dω over a spherical cap of half-angle `sigma` whose axis makes cosine
/// `cos_theta` with n (exact; Snyder 1996, "Area light sources for real-time graphics",
/// the sphere/disc case of Lagarde & de Rousiers 2014, eq. 16 rewritten for a cap): the
/// projected solid angle π sin²σ · cos θ when the cap is above the horizon, the partial
/// form where it straddles it, 0 below.
pub fn cap_clamped_cosine(cos_theta: f64, sigma: f64) -> f64 {
    let s2 = sigma.clamp(0.0, MAX_ANGULAR_RADIUS).sin().powi(2);
    let ct = cos_theta.clamp(-1.0, 1.0);
    if ct * ct > s2 {
        // Wholly above (or wholly below) the horizon.
        return std::f64::consts::PI * s2 * ct.max(0.0);
    }
    let st = (1.0 - ct * ct).sqrt();
    let x = (1.0 / s2 - 1.0).sqrt();
    let y = (-x * ct / st).clamp(-1.0, 1.0);
    let sty = st * (1.0 - y * y).sqrt();
    ((ct * y.acos() - x * sty) * s2 + (sty / x).atan()).max(0.0)
}

/// Which regions [`extract_lights`] keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightCount {
    /// The regions above [`AUTO_MIN_POWER_FRACTION`] of the power, up to [`MAX_LIGHTS`].
    Auto,
    /// The `n` strongest regions (1 ≤ n ≤ [`MAX_LIGHTS`]; fewer when the map has fewer).
    Count(usize),
}

/// Settings of [`extract_lights`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractSettings {
    /// How many lights.
    pub count: LightCount,
    /// Detection threshold, × the map's mean luminance.
    pub threshold: f64,
}

impl Default for ExtractSettings {
    fn default() -> Self {
        ExtractSettings {
            count: LightCount::Auto,
            threshold: AUTO_THRESHOLD,
        }
    }
}

/// The lights found in a map and the map without them.
#[derive(Clone, Debug)]
pub struct Extraction {
    /// The lights, strongest first (map frame).
    pub lights: Vec<DistantLight>,
    /// The map with the lights' texels filled from their surroundings (same layout, size
    /// and row placement as the input).
    pub residual: EnvMap,
    /// The map the specular reads: `residual` with the original texels of the lights
    /// whose specular stays in the map ([`DistantLight::specular_in_map`]) put back, so
    /// that it plus the other lights is the original map.
    pub specular_residual: EnvMap,
    /// ∫ L dω of the original map, RGB.
    pub original_power: [f64; 3],
    /// ∫ L dω of the residual, RGB.
    pub residual_power: [f64; 3],
    /// Texels removed (over all lights).
    pub removed_texels: usize,
}

impl Extraction {
    /// Σ of the lights' irradiance (radiance × solid angle), RGB.
    pub fn lights_power(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for l in &self.lights {
            let e = l.irradiance();
            for c in 0..3 {
                p[c] += e[c];
            }
        }
        p
    }

    /// Share of the original luminous power that moved into the lights.
    pub fn extracted_fraction(&self) -> f64 {
        let o = luminance(self.original_power);
        if o > 0.0 {
            luminance(self.lights_power()) / o
        } else {
            0.0
        }
    }
}

/// Per-texel geometry of a lat-long map: direction per texel, solid angle per row.
struct Grid {
    w: usize,
    h: usize,
    dirs: Vec<[f64; 3]>,
    omega_row: Vec<f64>,
}

impl Grid {
    fn new(map: &EnvMap) -> Grid {
        let img = &map.images()[0];
        let (w, h) = (img.width, img.height);
        let mut dirs = vec![[0.0; 3]; w * h];
        let mut omega_row = vec![0.0; h];
        let mut om = vec![0.0; w];
        for y in 0..h {
            map.row_geometry(0, y, &mut dirs[y * w..(y + 1) * w], &mut om);
            omega_row[y] = om[0];
        }
        Grid {
            w,
            h,
            dirs,
            omega_row,
        }
    }

    /// The 8 neighbours of texel k (longitude wraps; rows beyond a pole continue on the
    /// same row half a turn round).
    fn neighbours(&self, k: usize, out: &mut [usize; 8]) -> usize {
        let (w, h) = (self.w as i64, self.h as i64);
        let (x, y) = ((k % self.w) as i64, (k / self.w) as i64);
        let mut n = 0;
        for dy in -1..=1i64 {
            for dx in -1..=1i64 {
                if dx == 0 && dy == 0 {
                    continue;
                }
                let (mut xx, mut yy) = (x + dx, y + dy);
                if yy < 0 {
                    yy = 0;
                    xx += w / 2;
                } else if yy >= h {
                    yy = h - 1;
                    xx += w / 2;
                }
                xx = xx.rem_euclid(w);
                let kk = (yy * w + xx) as usize;
                if kk != k && !out[..n].contains(&kk) {
                    out[n] = kk;
                    n += 1;
                }
            }
        }
        n
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalize(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        a.map(|c| c / l)
    } else {
        [0.0, 1.0, 0.0]
    }
}

/// A connected bright region: its texels (after growing and the rim), ranked by power.
struct Region {
    texels: Vec<usize>,
    power: f64,
    /// Its brightest texel.
    peak: usize,
}

/// Connected regions seeded above `high`, grown into texels above `low`, then by
/// [`RIM_TEXELS`] rings (two regions can touch after growing their rims; the rim goes to
/// the first); each texel's region number in the returned labels (`u32::MAX`: none).
fn find_regions(grid: &Grid, lum: &[f64], high: f64, low: f64) -> (Vec<u32>, Vec<Region>) {
    let n = grid.w * grid.h;
    let omega = |k: usize| grid.omega_row[k / grid.w];
    let mut label = vec![u32::MAX; n];
    let mut regions: Vec<Region> = vec![];
    let mut nb = [0usize; 8];
    let mut stack = vec![];
    for seed in 0..n {
        if lum[seed] <= high || label[seed] != u32::MAX {
            continue;
        }
        let id = regions.len() as u32;
        let mut texels = vec![seed];
        let mut peak = seed;
        label[seed] = id;
        stack.push(seed);
        while let Some(k) = stack.pop() {
            if lum[k] > lum[peak] {
                peak = k;
            }
            let m = grid.neighbours(k, &mut nb);
            for &kk in &nb[..m] {
                if label[kk] == u32::MAX && lum[kk] > low {
                    label[kk] = id;
                    texels.push(kk);
                    stack.push(kk);
                }
            }
        }
        regions.push(Region {
            texels,
            power: 0.0,
            peak,
        });
    }
    // Two regions can touch after growing their rims; the rim goes to the first.
    for (id, r) in regions.iter_mut().enumerate() {
        let mut frontier = r.texels.clone();
        for _ in 0..RIM_TEXELS {
            let mut next = vec![];
            for &k in &frontier {
                let m = grid.neighbours(k, &mut nb);
                for &kk in &nb[..m] {
                    if label[kk] == u32::MAX {
                        label[kk] = id as u32;
                        next.push(kk);
                    }
                }
            }
            r.texels.extend_from_slice(&next);
            frontier = next;
        }
        r.texels.sort_unstable();
        r.power = r.texels.iter().map(|&k| lum[k] * omega(k)).sum();
    }
    (label, regions)
}

/// The regions to extract, strongest first: at most [`MAX_REGION_SOLID_ANGLE`] each, and
/// for [`LightCount::Auto`] at least [`AUTO_MIN_POWER_FRACTION`] of the map's power `total`
/// with a peak of [`AUTO_MIN_PEAK`] × the `mean` luminance.
fn select_regions(
    grid: &Grid,
    lum: &[f64],
    regions: &[Region],
    count: LightCount,
    total: f64,
    mean: f64,
) -> Vec<usize> {
    let omega = |k: usize| grid.omega_row[k / grid.w];
    let mut order: Vec<usize> = (0..regions.len())
        .filter(|&i| {
            let sa: f64 = regions[i].texels.iter().map(|&k| omega(k)).sum();
            sa <= MAX_REGION_SOLID_ANGLE
        })
        .collect();
    order.sort_by(|&a, &b| {
        regions[b]
            .power
            .total_cmp(&regions[a].power)
            .then(a.cmp(&b))
    });
    match count {
        LightCount::Auto => order
            .into_iter()
            .filter(|&i| {
                regions[i].power >= AUTO_MIN_POWER_FRACTION * total
                    && lum[regions[i].peak] >= AUTO_MIN_PEAK * mean
            })
            .take(MAX_LIGHTS)
            .collect::<Vec<_>>(),
        LightCount::Count(c) => order.into_iter().take(c.min(MAX_LIGHTS)).collect(),
    }
}

/// Finds the map's concentrated sources, removes them, and returns them with the residual.
/// The map must be lat-long (`Environment` maps always are; convert others first).
pub fn extract_lights(map: &EnvMap, settings: &ExtractSettings) -> Result<Extraction> {
    if map.layout() != Layout::LatLong {
        return Err(Error::Invalid(
            "light extraction needs a lat-long map (convert the map first)".into(),
        ));
    }
    if !(settings.threshold > 1.0 && settings.threshold.is_finite()) {
        return Err(Error::Invalid(format!(
            "light extraction threshold must be > 1 × the mean luminance, got {}",
            settings.threshold
        )));
    }
    let img = &map.images()[0];
    let grid = Grid::new(map);
    let lum: Vec<f64> = img
        .pixels
        .iter()
        .map(|p| luminance([p[0] as f64, p[1] as f64, p[2] as f64]))
        .collect();
    let omega = |k: usize| grid.omega_row[k / grid.w];
    let mut total = 0.0;
    for (k, &y) in lum.iter().enumerate() {
        total += y * omega(k);
    }
    let original_power = power_of(img, &grid);
    let mut residual = map.clone();
    if total <= 0.0 {
        return Ok(Extraction {
            lights: vec![],
            specular_residual: residual.clone(),
            residual,
            original_power,
            residual_power: original_power,
            removed_texels: 0,
        });
    }
    let mean = total / (4.0 * std::f64::consts::PI);
    let high = settings.threshold * mean;
    let low = GROW_FRACTION * high;

    let (mut label, regions) = find_regions(&grid, &lum, high, low);
    let keep = select_regions(&grid, &lum, &regions, settings.count, total, mean);
    let mut lights = vec![];
    let mut removed = 0;
    // Texels whose original radiance the specular map keeps (the broad sources').
    let mut in_map: Vec<usize> = vec![];
    let out = &mut residual.images_mut()[0];
    let budget = match settings.count {
        LightCount::Auto => MAX_LIGHTS,
        LightCount::Count(c) => c.min(MAX_LIGHTS),
    };
    for &i in &keep {
        let remaining = budget - lights.len();
        if remaining == 0 {
            break;
        }
        let (core, mut halo) = core_and_halo(&grid, &lum, &label, i as u32, &regions[i]);
        // A halo wider than MAX_HALO_RADIUS (a glowing horizon, not a sun's aureole), or
        // one the light budget has no room for, stays in the map, and the core's fill
        // comes from it.
        let halo_radius = Moments::of(halo.iter().map(|&k| (grid.dirs[k], lum[k] * omega(k))))
            .map_or(0.0, |m| (2.0 * (0.5 * (m.l1 + m.l2)).sqrt()).atan());
        if halo_radius > MAX_HALO_RADIUS || remaining < 2 {
            for &k in &halo {
                label[k] = u32::MAX;
            }
            halo.clear();
        }
        let mut texels = core.clone();
        texels.extend_from_slice(&halo);
        texels.sort_unstable();
        let ring = ring_of(&grid, &label, &texels);
        fill_region(img, out, &grid, &texels, &ring);
        let core_pieces = remaining - usize::from(!halo.is_empty());
        let mut discs = discs_of(img, out, &grid, &core, core_pieces);
        mark_specular_in_map(&mut discs, &core, &mut in_map);
        let mut halo_discs = discs_of(img, out, &grid, &halo, 1);
        mark_specular_in_map(&mut halo_discs, &halo, &mut in_map);
        discs.extend(halo_discs);
        if discs.is_empty() {
            // Nothing above the fill: the texels go back into the map.
            for &k in &texels {
                out.pixels[k] = img.pixels[k];
            }
            continue;
        }
        debug_assert!(discs.len() <= remaining);
        removed += texels.len();
        lights.extend(discs);
    }
    lights.sort_by(|a, b| luminance(b.irradiance()).total_cmp(&luminance(a.irradiance())));
    let residual_power = power_of(&residual.images()[0], &grid);
    let mut specular_residual = residual.clone();
    let spec = &mut specular_residual.images_mut()[0];
    for k in in_map {
        spec.pixels[k] = img.pixels[k];
    }
    Ok(Extraction {
        lights,
        specular_residual,
        residual,
        original_power,
        residual_power,
        removed_texels: removed,
    })
}

/// Marks the discs made from one part of a region (its core or its halo, `texels`) as
/// keeping their specular in the map where one disc does not represent the part: split
/// into several (elongated), or wider than [`COMPACT_RADIUS`] and further than
/// [`MAX_SHAPE_ERROR`] from a uniform disc; their texels join `in_map`.
fn mark_specular_in_map(discs: &mut [DistantLight], texels: &[usize], in_map: &mut Vec<usize>) {
    let broad = discs.len() > 1
        || discs
            .iter()
            .any(|d| d.angular_radius > COMPACT_RADIUS && d.shape_error > MAX_SHAPE_ERROR);
    if broad && !discs.is_empty() {
        for d in discs.iter_mut() {
            d.specular_in_map = true;
        }
        in_map.extend_from_slice(texels);
    }
}

fn power_of(img: &crate::RgbImage, grid: &Grid) -> [f64; 3] {
    let mut p = [0.0; 3];
    for y in 0..grid.h {
        let mut row = [0.0; 3];
        for t in img.row(y) {
            for c in 0..3 {
                row[c] += t[c] as f64;
            }
        }
        for c in 0..3 {
            p[c] += row[c] * grid.omega_row[y];
        }
    }
    p
}

/// Texels within [`RING_TEXELS`] outside the region that belong to no region (other
/// regions' texels are bright and would leak into the fill).
fn ring_of(grid: &Grid, label: &[u32], texels: &[usize]) -> Vec<usize> {
    let mut seen = std::collections::HashSet::new();
    let mut ring = vec![];
    let mut frontier: Vec<usize> = texels.to_vec();
    let mut nb = [0usize; 8];
    let inside: std::collections::HashSet<usize> = texels.iter().copied().collect();
    for _ in 0..RING_TEXELS {
        let mut next = vec![];
        for &k in &frontier {
            let m = grid.neighbours(k, &mut nb);
            for &kk in &nb[..m] {
                if !inside.contains(&kk) && seen.insert(kk) {
                    next.push(kk);
                    if label[kk] == u32::MAX {
                        ring.push(kk);
                    }
                }
            }
        }
        frontier = next;
    }
    ring.sort_unstable();
    ring
}

/// Fills the region's texels of `out` from the ring by Shepard interpolation (weights
/// 1/angle²), never above the original texel.
fn fill_region(
    src: &crate::RgbImage,
    out: &mut crate::RgbImage,
    grid: &Grid,
    texels: &[usize],
    ring: &[usize],
) {
    let step = ring.len().div_ceil(MAX_RING_SAMPLES).max(1);
    let samples: Vec<([f64; 3], [f64; 3])> = ring
        .iter()
        .step_by(step)
        .map(|&k| {
            let p = src.pixels[k];
            (grid.dirs[k], [p[0] as f64, p[1] as f64, p[2] as f64])
        })
        .collect();
    for &k in texels {
        let d = grid.dirs[k];
        let mut acc = [0.0; 3];
        let mut wsum = 0.0;
        for (rd, rc) in &samples {
            // 1 − cos ≈ angle²/2: the weight 1/angle² without an acos.
            let w = 1.0 / (1.0 - dot(d, *rd)).max(1e-12);
            wsum += w;
            for c in 0..3 {
                acc[c] += w * rc[c];
            }
        }
        let orig = src.pixels[k];
        out.pixels[k] = if wsum > 0.0 {
            [0, 1, 2].map(|c| ((acc[c] / wsum) as f32).min(orig[c]).max(0.0))
        } else {
            [0.0; 3]
        };
    }
}

/// A region's core — the texels connected to its peak above [`CORE_FRACTION`] × the peak
/// (and the grow level) — and the rest, its halo. A halo with less than
/// [`HALO_MIN_FRACTION`] of the region's luminous power joins the core.
fn core_and_halo(
    grid: &Grid,
    lum: &[f64],
    label: &[u32],
    id: u32,
    region: &Region,
) -> (Vec<usize>, Vec<usize>) {
    let level = CORE_FRACTION * lum[region.peak];
    let mut in_core = std::collections::HashSet::new();
    let mut stack = vec![region.peak];
    in_core.insert(region.peak);
    let mut nb = [0usize; 8];
    while let Some(k) = stack.pop() {
        let m = grid.neighbours(k, &mut nb);
        for &kk in &nb[..m] {
            if label[kk] == id && lum[kk] > level && in_core.insert(kk) {
                stack.push(kk);
            }
        }
    }
    // The core's anti-aliased rim: RIM_TEXELS more rings inside the region.
    let mut frontier: Vec<usize> = in_core.iter().copied().collect();
    frontier.sort_unstable();
    for _ in 0..RIM_TEXELS {
        let mut next = vec![];
        for &k in &frontier {
            let m = grid.neighbours(k, &mut nb);
            for &kk in &nb[..m] {
                if label[kk] == id && in_core.insert(kk) {
                    next.push(kk);
                }
            }
        }
        frontier = next;
    }
    let (core, halo): (Vec<usize>, Vec<usize>) =
        region.texels.iter().partition(|k| in_core.contains(k));
    let halo_power: f64 = halo
        .iter()
        .map(|&k| lum[k] * grid.omega_row[k / grid.w])
        .sum();
    if halo_power < HALO_MIN_FRACTION * region.power {
        (region.texels.clone(), vec![])
    } else {
        (core, halo)
    }
}

/// The disc light(s) of one region: power Σ (src − out) ΔΩ, direction the excess-
/// luminance-weighted mean, radius from the second angular moments (a uniform disc of
/// radius σ has moment tan²σ/4 on each axis of the tangent plane); elongated regions are
/// cut into up to [`MAX_DISCS_PER_REGION`] pieces along the long axis.
fn discs_of(
    src: &crate::RgbImage,
    out: &crate::RgbImage,
    grid: &Grid,
    texels: &[usize],
    max_pieces: usize,
) -> Vec<DistantLight> {
    let excess: Vec<([f64; 3], f64, [f64; 3])> = texels
        .iter()
        .map(|&k| {
            let o = grid.omega_row[k / grid.w];
            let (a, b) = (src.pixels[k], out.pixels[k]);
            let e = [0, 1, 2].map(|c| (a[c] as f64 - b[c] as f64) * o);
            (grid.dirs[k], luminance(e).max(0.0), e)
        })
        .collect();
    let Some(m) = Moments::of(excess.iter().map(|(d, w, _)| (*d, *w))) else {
        return vec![];
    };
    let most = max_pieces.clamp(1, MAX_DISCS_PER_REGION);
    let pieces = if most > 1 && m.l1 > ELONGATION_SPLIT * m.l2.max(1e-300) {
        ((m.l1 / m.l2.max(1e-300)).sqrt().round() as usize).clamp(2, most)
    } else {
        1
    };
    // Texel angular radius: the floor of any estimate.
    let texel_radius = std::f64::consts::PI / grid.h as f64 * 0.5;
    let mut lights = vec![];
    let (lo, hi) = excess
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), (d, _, _)| {
            let u = m.project(*d).0;
            (lo.min(u), hi.max(u))
        });
    for p in 0..pieces {
        let (a, b) = (
            lo + (hi - lo) * p as f64 / pieces as f64,
            lo + (hi - lo) * (p + 1) as f64 / pieces as f64,
        );
        let part: Vec<&([f64; 3], f64, [f64; 3])> = excess
            .iter()
            .filter(|(d, _, _)| {
                let u = m.project(*d).0;
                pieces == 1 || (u >= a && (u < b || p + 1 == pieces))
            })
            .collect();
        let mut power = [0.0; 3];
        for (_, _, e) in &part {
            for c in 0..3 {
                power[c] += e[c];
            }
        }
        let Some(pm) = Moments::of(part.iter().map(|(d, w, _)| (*d, *w))) else {
            continue;
        };
        // A disc of the piece's mean second moment.
        let var = 0.5 * (pm.l1 + pm.l2);
        let sigma = (2.0 * var.max(0.0).sqrt())
            .atan()
            .clamp(texel_radius, MAX_ANGULAR_RADIUS);
        let light = DistantLight {
            direction: pm.centre,
            angular_radius: sigma,
            radiance: [0.0; 3],
            specular_in_map: false,
            shape_error: 1.0,
        };
        let omega = light.solid_angle();
        let shape_error = if pieces == 1 {
            let texel = std::f64::consts::PI / grid.h as f64;
            let texel_powers: Vec<([f64; 3], f64, f64)> = part
                .iter()
                .zip(texels)
                .map(|((d, w, _), &k)| (*d, *w, grid.omega_row[k / grid.w]))
                .collect();
            disc_shape_error(&texel_powers, pm.centre, sigma, omega, texel)
        } else {
            1.0
        };
        lights.push(DistantLight {
            radiance: power.map(|c| c / omega),
            shape_error,
            ..light
        });
    }
    lights
}

/// [`DistantLight::shape_error`] of a disc (axis `c`, radius `sigma`, solid angle `omega`)
/// for a source of texels (direction, luminous power, solid angle), `texel` the texels'
/// angular size: ½ (Σ_k |P_k − P ΔΩ_k a_k / Ω| + (P − Σ_k P ΔΩ_k a_k / Ω)) / P, a_k the
/// share of texel k inside the disc (linear across one texel at its edge); the second
/// term is the disc's power over texels outside the source.
fn disc_shape_error(
    texels: &[([f64; 3], f64, f64)],
    c: [f64; 3],
    sigma: f64,
    omega: f64,
    texel: f64,
) -> f64 {
    let total: f64 = texels.iter().map(|t| t.1).sum();
    if total <= 0.0 {
        return 1.0;
    }
    let (mut diff, mut inside) = (0.0, 0.0);
    for &(d, p, o) in texels {
        let angle = dot(d, c).clamp(-1.0, 1.0).acos();
        let a = (0.5 + (sigma - angle) / texel).clamp(0.0, 1.0);
        let disc = total * o * a / omega;
        diff += (p - disc).abs();
        inside += disc;
    }
    (0.5 * (diff + (total - inside).max(0.0)) / total).clamp(0.0, 1.0)
}

/// Weighted centre and principal second moments of directions in the tangent plane at
/// the centre (gnomonic coordinates).
struct Moments {
    centre: [f64; 3],
    axis1: [f64; 3],
    axis2: [f64; 3],
    l1: f64,
    l2: f64,
}

impl Moments {
    fn of(items: impl Iterator<Item = ([f64; 3], f64)> + Clone) -> Option<Moments> {
        let mut s = [0.0; 3];
        let mut wsum = 0.0;
        for (d, w) in items.clone() {
            wsum += w;
            for c in 0..3 {
                s[c] += w * d[c];
            }
        }
        if wsum <= 0.0 {
            return None;
        }
        let centre = normalize(s);
        let helper = if centre[1].abs() < 0.9 {
            [0.0, 1.0, 0.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        let t1 = normalize(cross(helper, centre));
        let t2 = cross(centre, t1);
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for (d, w) in items {
            let z = dot(d, centre).max(1e-6);
            let (x, y) = (dot(d, t1) / z, dot(d, t2) / z);
            sxx += w * x * x;
            sxy += w * x * y;
            syy += w * y * y;
        }
        let (sxx, sxy, syy) = (sxx / wsum, sxy / wsum, syy / wsum);
        let tr = 0.5 * (sxx + syy);
        let det = ((0.5 * (sxx - syy)).powi(2) + sxy * sxy).sqrt();
        let (l1, l2) = (tr + det, (tr - det).max(0.0));
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        let (sa, ca) = angle.sin_cos();
        let axis1 = [0, 1, 2].map(|c| ca * t1[c] + sa * t2[c]);
        let axis2 = cross(centre, axis1);
        Some(Moments {
            centre,
            axis1,
            axis2,
            l1,
            l2,
        })
    }

    /// Gnomonic coordinates of `d` along the principal axes.
    fn project(&self, d: [f64; 3]) -> (f64, f64) {
        let z = dot(d, self.centre).max(1e-6);
        (dot(d, self.axis1) / z, dot(d, self.axis2) / z)
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One light as JSON (lights.json, `glint sh --extract-lights`; docs/cli.md).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LightEntry {
    /// "disc".
    pub shape: &'static str,
    /// Unit direction towards the light, world frame (right-handed, +Y up).
    pub direction: [f64; 3],
    /// Angular radius, degrees.
    pub angular_radius_deg: f64,
    /// Solid angle, sr.
    pub solid_angle_sr: f64,
    /// Mean radiance over the disc, RGB, the map's units.
    pub radiance: [f64; 3],
    /// Radiance × solid angle: irradiance on a surface facing the light, RGB.
    pub irradiance: [f64; 3],
    /// Where glint's real-time renderer takes the light's specular from: "disc" (the
    /// analytic light), or "map" (left in the prefiltered map: elongated, or wider than
    /// 2° and uneven; the disc then carries the diffuse light and shadows only).
    pub specular: &'static str,
    /// [`DistantLight::shape_error`]: how far the uniform disc is from the source.
    pub shape_error: f64,
}

impl From<&DistantLight> for LightEntry {
    fn from(l: &DistantLight) -> LightEntry {
        LightEntry {
            shape: "disc",
            direction: l.direction,
            angular_radius_deg: l.angular_radius.to_degrees(),
            solid_angle_sr: l.solid_angle(),
            radiance: l.radiance,
            irradiance: l.irradiance(),
            specular: if l.specular_in_map { "map" } else { "disc" },
            shape_error: l.shape_error,
        }
    }
}

/// The lights.json document a bundle carries beside its files.
#[derive(Clone, Debug, Serialize)]
pub struct LightsJson {
    /// Frame of the directions.
    pub frame: &'static str,
    /// What the numbers mean.
    pub units: &'static str,
    /// Detection settings: "auto" or the count asked for.
    pub count: String,
    /// Detection threshold, × the map's mean luminance.
    pub threshold: f64,
    /// Share of the map's luminous power in the lights.
    pub extracted_fraction: f64,
    /// The lights, strongest first.
    pub lights: Vec<LightEntry>,
}

impl LightsJson {
    /// The document for `extraction`'s lights rotated about +Y by `rotation_deg`.
    pub fn new(extraction: &Extraction, settings: &ExtractSettings, rotation_deg: f64) -> Self {
        LightsJson {
            frame: crate::envmap::FRAME,
            units: "radiance in the map's linear units; irradiance = radiance x solid angle (the irradiance on a surface facing the light); the SH, irradiance and specular files of the bundle hold the residual map (the map with these lights removed)",
            count: match settings.count {
                LightCount::Auto => "auto".into(),
                LightCount::Count(n) => n.to_string(),
            },
            threshold: settings.threshold,
            extracted_fraction: extraction.extracted_fraction(),
            lights: extraction
                .lights
                .iter()
                .map(|l| LightEntry::from(&l.rotated_y(rotation_deg)))
                .collect(),
        }
    }
}
