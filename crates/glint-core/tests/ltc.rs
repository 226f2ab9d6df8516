//! Linearly transformed cosines (brdf/ltc.rs) against independent answers: the polygon
//! integral of the plain cosine against a brute-force quadrature, the fitted lobes'
//! integrals over lights of several sizes and places against the BRDF integrated by brute
//! force (double precision), and the bundled tables against a refit.

use glam::{DMat3, DVec3};
use glint_core::brdf::ltc::{
    fit_row, hemisphere_fraction, polygon_integral, shading_frame, LtcTable, TABLE_SIZE,
};
use glint_core::brdf::microfacet::{d, g};
use glint_core::brdf::{Distribution, EnergyCompensation};

/// A spherical rectangle seen from the origin: centre direction `c` (unit), half extents
/// `hu`, `hv` (tangents of the half angles) along unit tangents `u`, `v` ⟂ c.
struct Rect {
    c: DVec3,
    u: DVec3,
    v: DVec3,
    hu: f64,
    hv: f64,
}

impl Rect {
    fn new(c: DVec3, hu: f64, hv: f64, twist: f64) -> Rect {
        let c = c.normalize();
        let up = if c.y.abs() < 0.9 { DVec3::Y } else { DVec3::X };
        let u0 = up.cross(c).normalize();
        let v0 = c.cross(u0);
        let (s, co) = twist.sin_cos();
        Rect {
            c,
            u: co * u0 + s * v0,
            v: -s * u0 + co * v0,
            hu,
            hv,
        }
    }
    fn corners(&self) -> Vec<DVec3> {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(a, b)| (self.c + a * self.hu * self.u + b * self.hv * self.v).normalize())
            .collect()
    }
    /// ∫ f(ω) dω over the rectangle by the midpoint rule on its gnomonic plane
    /// (dω = dx dy / |p|³), `k`² points.
    fn integrate(&self, k: usize, f: impl Fn(DVec3) -> f64) -> f64 {
        let mut sum = 0.0;
        let (dx, dy) = (2.0 * self.hu / k as f64, 2.0 * self.hv / k as f64);
        for j in 0..k {
            for i in 0..k {
                let x = -self.hu + (i as f64 + 0.5) * dx;
                let y = -self.hv + (j as f64 + 0.5) * dy;
                let p = self.c + x * self.u + y * self.v;
                let l = p.length();
                sum += f(p / l) * dx * dy / (l * l * l);
            }
        }
        sum
    }
}

#[test]
fn the_polygon_integral_of_the_cosine_is_the_form_factor() {
    // Identity M⁻¹: ∫_P max(0, z)/π, rectangles above, across and below the horizon.
    for (c, hu, hv, tw) in [
        (DVec3::new(0.0, 0.0, 1.0), 0.3, 0.2, 0.0),
        (DVec3::new(0.5, 0.2, 0.8), 0.6, 0.1, 0.4),
        (DVec3::new(0.9, 0.1, 0.05), 0.5, 0.4, 1.0),
        (DVec3::new(0.3, -0.6, -0.2), 0.2, 0.7, 0.2),
        (DVec3::new(-0.2, 0.1, -1.0), 0.3, 0.3, 0.0),
    ] {
        let r = Rect::new(c, hu, hv, tw);
        let exact = r.integrate(1200, |w| w.z.max(0.0) / std::f64::consts::PI);
        let ltc = polygon_integral(DMat3::IDENTITY, &r.corners());
        assert!(
            (ltc - exact).abs() <= 2e-5 * exact.max(1e-3),
            "{c:?}: {ltc} vs {exact}"
        );
    }
}

/// The fitted lobe's integral E_ss ∫_P D_M against ∫_P f cos brute force, for light `r`
/// at roughness `m`, view angle θ_v. Returns (ltc, exact).
fn lobe_over(dist: Distribution, m: f64, theta_v: f64, r: &Rect) -> (f64, f64) {
    let n = DVec3::Z;
    let v = DVec3::new(theta_v.sin(), 0.0, theta_v.cos());
    let table = LtcTable::get(dist);
    let mu = v.z;
    let e_ss = EnergyCompensation::get().single_scattering_albedo(dist, m, mu);
    let frame = shading_frame(n, v);
    let verts: Vec<DVec3> = r.corners().iter().map(|&p| frame * p).collect();
    let inv = table.inverse_matrix(mu, m);
    let ltc = e_ss * polygon_integral(inv, &verts) / hemisphere_fraction(inv);
    let exact = r.integrate(600, |l| {
        if l.z <= 0.0 {
            return 0.0;
        }
        let h = (v + l).normalize();
        let v_h = v.dot(h);
        d(dist, h.z, m) * g(dist, h.z, v.z, l.z, v_h, m) / (4.0 * v.z)
    });
    (ltc, exact)
}

#[test]
fn fitted_lobes_integrate_lights_like_the_brdf() {
    // Lights the size of the lobe or larger, centred on the mirror direction and beside
    // it, at normal, oblique and grazing view, the plain LTC integral (no peak
    // correction). The LTC is an approximation: the bounds are its error measured over
    // this set (mean, worst: Beckmann 9.9%, 22%; GGX 9.1%, 53% — GGX within 2% up to 40°,
    // the worst at 82° where the lobe lies along the horizon, a known limit of the fitted
    // cosine) with a margin.
    for dist in [Distribution::Beckmann, Distribution::Ggx] {
        let mut errors = Vec::new();
        for &m in &[0.05f64, 0.12, 0.3, 0.6] {
            for &theta_deg in &[0.0f64, 40.0, 70.0, 82.0] {
                let th = theta_deg.to_radians();
                let refl = DVec3::new(-th.sin(), 0.0, th.cos());
                let w = (2.0 * m).max(0.08);
                for (offset, hu, hv) in [(0.0, w, w), (0.0, 2.0 * w, 0.5 * w), (1.0, w, w)] {
                    // Offset: the light's centre a lobe width towards the normal.
                    let c = (refl + offset * w * DVec3::new(th.cos(), 0.0, th.sin())).normalize();
                    let r = Rect::new(c, hu.min(1.5), hv.min(1.5), 0.3);
                    let (ltc, exact) = lobe_over(dist, m, th, &r);
                    if exact < 1e-3 {
                        continue;
                    }
                    errors.push((ltc - exact).abs() / exact);
                }
            }
        }
        let (mean, worst) = stats(&errors);
        eprintln!(
            "{}: rectangles, LTC mean {mean:.3} worst {worst:.3}",
            dist.name()
        );
        let (mean_max, worst_max) = match dist {
            Distribution::Beckmann => (0.12, 0.27),
            Distribution::Ggx => (0.11, 0.6),
        };
        assert!(
            mean < mean_max && worst < worst_max,
            "{}: mean {mean}, worst {worst}",
            dist.name()
        );
    }
}

#[test]
fn a_light_covering_the_hemisphere_gives_the_albedo() {
    // A huge rectangle around the normal (±89° both ways, clipped by the horizon):
    // E_ss ∫ D_M → E_ss, as the split sum's DFG gives.
    for dist in [Distribution::Beckmann, Distribution::Ggx] {
        for &m in &[0.1, 0.4, 0.9] {
            for &theta_deg in &[10.0f64, 60.0] {
                let th = theta_deg.to_radians();
                let v = DVec3::new(th.sin(), 0.0, th.cos());
                let table = LtcTable::get(dist);
                // The octagon on the horizon (10⁻⁴ above it): all of the hemisphere but
                // slivers below its edges.
                let verts: [DVec3; 8] = std::array::from_fn(|k| {
                    let a = k as f64 * std::f64::consts::FRAC_PI_4;
                    DVec3::new(a.cos(), a.sin(), 1e-4).normalize()
                });
                let frame = shading_frame(DVec3::Z, v);
                let verts: Vec<DVec3> = verts.iter().map(|&p| frame * p).collect();
                let inv = table.inverse_matrix(v.z, m);
                let i = polygon_integral(inv, &verts) / hemisphere_fraction(inv);
                assert!(
                    (i - 1.0).abs() < 2e-3,
                    "{} m {m} θ {theta_deg}: {i}",
                    dist.name()
                );
            }
        }
    }
}

#[test]
fn the_bundled_tables_are_the_fitters_output() {
    // Refit two rows of each model (one smooth, one narrow) and compare to the bundled
    // bytes: the tables are data, but data this code produces.
    for dist in [Distribution::Beckmann, Distribution::Ggx] {
        let table = LtcTable::get(dist);
        assert_eq!(table.size, TABLE_SIZE);
        for j in [3, 40] {
            let row = fit_row(dist, TABLE_SIZE, j);
            let bundled = &table.data[j * TABLE_SIZE..(j + 1) * TABLE_SIZE];
            for (i, (a, b)) in row.iter().zip(bundled).enumerate() {
                for k in 0..4 {
                    // Equal up to the platform's libm in the last bits.
                    assert!(
                        (a[k] - b[k]).abs() <= 1e-4 * (1.0 + b[k].abs()),
                        "{} row {j} column {i}: {a:?} vs {b:?}",
                        dist.name()
                    );
                }
            }
        }
    }
}

/// ∫ over the disc (axis c, radius σ) of g by the midpoint rule in polar coordinates
/// around c (dω = sin ρ dρ dφ).
fn over_disc(c: DVec3, sigma: f64, k: usize, f: impl Fn(DVec3) -> f64) -> f64 {
    let fr = glint_core::brdf::Frame::from_normal(c);
    let mut sum = 0.0;
    let (dr, dp) = (sigma / k as f64, std::f64::consts::TAU / (2 * k) as f64);
    for i in 0..k {
        let rho = (i as f64 + 0.5) * dr;
        for j in 0..2 * k {
            let phi = (j as f64 + 0.5) * dp;
            let l = fr.to_world(DVec3::new(
                rho.sin() * phi.cos(),
                rho.sin() * phi.sin(),
                rho.cos(),
            ));
            sum += f(l) * rho.sin() * dr * dp;
        }
    }
    sum
}

/// The LTC's and Karis' relative errors of one group of discs.
type Errors = (Vec<f64>, Vec<f64>);

/// Mean and worst |relative error| of a set.
fn stats(v: &[f64]) -> (f64, f64) {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (mean, v.iter().cloned().fold(0.0, f64::max))
}

#[test]
fn discs_reflect_like_the_brdf_at_every_size_roughness_and_angle() {
    use glint_core::brdf::ltc::lobe_over_disc;
    // Discs from the sun's size to a 12° lamp, lobes from near-mirror to rough, at normal,
    // oblique, grazing and nearly tangent view (85°), on the mirror direction and a lobe
    // width to either side of it (towards the horizon too, the disc then partly below it);
    // brute force by a 300 × 600 polar midpoint rule over the disc (converged to < 0.1%).
    // Each group's errors (model × small ≤ 2° / large discs) are held to the measured
    // ones with a margin (mean, worst: Beckmann 1.7%, 15% small and 6.8%, 33% large —
    // the fitted cosine's heavier tails against Beckmann's Gaussian lobe; GGX 0.8%, 22%
    // and 6.9%, 89%, the worst at 85°, where the fitted lobe is poorest), and must beat
    // Karis' representative point (29–125% mean here, up to 1470%) by half.
    let mut groups: std::collections::BTreeMap<(&str, bool), Errors> = Default::default();
    for dist in [Distribution::Beckmann, Distribution::Ggx] {
        let table = LtcTable::get(dist);
        for &m in &[0.02f64, 0.08, 0.2, 0.5] {
            for &theta_deg in &[0.0f64, 45.0, 75.0, 85.0] {
                let th = theta_deg.to_radians();
                let v = DVec3::new(th.sin(), 0.0, th.cos());
                let refl = DVec3::new(-th.sin(), 0.0, th.cos());
                let e_ss = EnergyCompensation::get().single_scattering_albedo(dist, m, v.z);
                let lobe = |l: DVec3| {
                    if l.z <= 0.0 {
                        return 0.0;
                    }
                    let h = (v + l).normalize();
                    d(dist, h.z, m) * g(dist, h.z, v.z, l.z, v.dot(h), m) / (4.0 * v.z)
                };
                for &sigma_deg in &[0.27f64, 2.0, 6.0, 12.0] {
                    let sigma = sigma_deg.to_radians();
                    for offset in [0.0, 1.0, -1.0] {
                        let side = DVec3::new(th.cos(), 0.0, th.sin());
                        let c = (refl + offset * (2.0 * m).max(sigma) * side).normalize();
                        if c.z < -0.5 * sigma.sin() {
                            continue;
                        }
                        let exact = over_disc(c, sigma, 300, lobe);
                        if exact < 1e-4 * e_ss {
                            continue;
                        }
                        let inv = table.inverse_matrix(v.z, m);
                        let frame = shading_frame(DVec3::Z, v);
                        let i = lobe_over_disc(inv, frame, c, sigma.sin(), e_ss, lobe);
                        let rel = (e_ss * i - exact).abs() / exact;
                        // The representative point: the disc's direction nearest the
                        // mirror one.
                        let cr = refl.dot(c);
                        let l_peak = if cr >= sigma.cos() {
                            refl
                        } else {
                            let t = (refl - cr * c).normalize();
                            c * sigma.cos() + t * sigma.sin()
                        };
                        // Karis 2013: the representative point, the lobe widened by the
                        // disc and renormalised (what glint used before).
                        let m_wide = (m + 0.5 * sigma.sin()).min(1.0);
                        let karis = lobe(l_peak)
                            * (m / m_wide).powi(2)
                            * std::f64::consts::PI
                            * sigma.sin().powi(2);
                        let rel_k = (karis - exact).abs() / exact;
                        let g = groups.entry((dist.name(), sigma_deg <= 2.0)).or_default();
                        g.0.push(rel);
                        g.1.push(rel_k);
                    }
                }
            }
        }
    }
    for ((name, small), (ltc, karis)) in &groups {
        let (mean, worst) = stats(ltc);
        let (mean_k, _) = stats(karis);
        eprintln!(
            "{name} small {small}: LTC mean {mean:.3} worst {worst:.3}; Karis mean {mean_k:.3}"
        );
        let (mean_max, worst_max) = match (*name, *small) {
            ("beckmann", true) => (0.03, 0.3),
            ("beckmann", false) => (0.11, 0.55),
            (_, true) => (0.015, 0.35),
            _ => (0.1, 1.1),
        };
        assert!(
            mean < mean_max && worst < worst_max,
            "{name} small {small}: mean {mean}, worst {worst}"
        );
        assert!(
            mean < 0.5 * mean_k,
            "{name} small {small}: LTC {mean} vs Karis {mean_k}"
        );
    }
}
