//! Light extraction against synthetic maps whose lights are known exactly: a smooth sky
//! with a disc sun, two lamps of different sizes, a strip light. The cap integral is
//! checked against a brute-force quadrature.

use glint_core::envmap::{latlong, EnvMap, LatLongRows};
use glint_core::image::luminance;
use glint_core::lights::{
    cap_clamped_cosine, cap_solid_angle, extract_lights, DistantLight, ExtractSettings, LightCount,
};
use glint_core::RgbImage;

const W: usize = 1024;
const H: usize = 512;
/// Sub-samples per texel side near a disc's edge (anti-aliased edges; at the pole a
/// disc's edge runs along a row, so the coverage is quantised to 1/SUB of a row).
const SUB: usize = 32;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn dir(elevation_deg: f64, azimuth_deg: f64) -> [f64; 3] {
    // θ from +Y, φ = azimuth (docs/conventions.md).
    latlong::direction(
        (90.0 - elevation_deg).to_radians(),
        azimuth_deg.to_radians(),
    )
}

fn sky(d: [f64; 3]) -> [f64; 3] {
    let t = 0.5 + 0.5 * d[1];
    [0.3 + 0.4 * t, 0.4 + 0.5 * t, 0.6 + 0.8 * t * t + 0.1 * d[0]]
}

/// A lat-long map of `sky` with the given discs pasted over it, each disc texel the
/// coverage-weighted blend (a box filter on the sphere: SUB² sub-samples weighted by
/// their solid angle, sin θ).
fn map_with(discs: &[DistantLight]) -> EnvMap {
    let mut img = RgbImage::new(W, H);
    for y in 0..H {
        for x in 0..W {
            let mut acc = [0.0; 3];
            let mut wsum = 0.0;
            let centre = latlong::direction(
                std::f64::consts::PI * (y as f64 + 0.5) / H as f64,
                2.0 * std::f64::consts::PI * (x as f64 + 0.5) / W as f64,
            );
            let texel = 2.0 * std::f64::consts::PI / W as f64;
            let near_edge = discs.iter().any(|l| {
                (angle_deg(centre, l.direction).to_radians() - l.angular_radius).abs() < 2.0 * texel
            });
            let sub = if near_edge { SUB } else { 2 };
            for sy in 0..sub {
                for sx in 0..sub {
                    let u = (x as f64 + (sx as f64 + 0.5) / sub as f64) / W as f64;
                    let v = (y as f64 + (sy as f64 + 0.5) / sub as f64) / H as f64;
                    let d = latlong::direction(
                        std::f64::consts::PI * v,
                        2.0 * std::f64::consts::PI * u,
                    );
                    let wt = (std::f64::consts::PI * v).sin();
                    wsum += wt;
                    let mut c = sky(d);
                    for l in discs {
                        if dot(d, l.direction) >= l.angular_radius.cos() {
                            c = l.radiance;
                        }
                    }
                    for k in 0..3 {
                        acc[k] += wt * c[k];
                    }
                }
            }
            *img.get_mut(x, y) = acc.map(|c| (c / wsum) as f32);
        }
    }
    EnvMap::latlong(img, LatLongRows::Centre)
}

fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    dot(a, b).clamp(-1.0, 1.0).acos().to_degrees()
}

/// ∫ L dω of a lat-long map with texel-centre rows, RGB.
fn map_power(map: &EnvMap) -> [f64; 3] {
    let img = &map.images()[0];
    let mut p = [0.0; 3];
    for y in 0..img.height {
        let om = latlong::texel_solid_angle(LatLongRows::Centre, img.width, img.height, y);
        for x in 0..img.width {
            let t = img.get(x, y);
            for c in 0..3 {
                p[c] += t[c] as f64 * om;
            }
        }
    }
    p
}

/// residual + lights = original, and the specular's map + the lights that carry their
/// specular = original, per channel within 0.5%.
fn check_energy(e: &glint_core::lights::Extraction) {
    let lp = e.lights_power();
    let spec = map_power(&e.specular_residual);
    let mut compact = [0.0; 3];
    for l in e.lights.iter().filter(|l| !l.specular_in_map) {
        for (c, x) in l.irradiance().iter().enumerate() {
            compact[c] += x;
        }
    }
    for c in 0..3 {
        let sum = e.residual_power[c] + lp[c];
        let rel = (sum - e.original_power[c]).abs() / e.original_power[c];
        assert!(
            rel < 0.005,
            "channel {c}: residual + lights {sum} vs original {}",
            e.original_power[c]
        );
        let sum = spec[c] + compact[c];
        let rel = (sum - e.original_power[c]).abs() / e.original_power[c];
        assert!(
            rel < 0.005,
            "channel {c}: specular map + compact lights {sum} vs original {}",
            e.original_power[c]
        );
    }
}

/// The light closest in direction to `truth`, with its angle.
fn nearest<'a>(lights: &'a [DistantLight], truth: &DistantLight) -> (&'a DistantLight, f64) {
    lights
        .iter()
        .map(|l| (l, angle_deg(l.direction, truth.direction)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a light")
}

fn check_recovered(found: &DistantLight, angle: f64, truth: &DistantLight, radius_tol: f64) {
    assert!(angle < 0.5, "direction off by {angle:.3}°");
    let (pf, pt) = (luminance(found.irradiance()), luminance(truth.irradiance()));
    assert!(
        (pf - pt).abs() / pt < 0.02,
        "radiance × solid angle {pf} vs {pt} ({:+.2}%)",
        100.0 * (pf / pt - 1.0)
    );
    for c in 0..3 {
        let rel = found.irradiance()[c] / truth.irradiance()[c] - 1.0;
        assert!(rel.abs() < 0.02, "channel {c}: {:+.2}%", 100.0 * rel);
    }
    let rr = found.angular_radius / truth.angular_radius - 1.0;
    assert!(
        rr.abs() < radius_tol,
        "radius {:.3}° vs {:.3}°",
        found.angular_radius.to_degrees(),
        truth.angular_radius.to_degrees()
    );
}

#[test]
fn disc_sun_on_a_smooth_sky() {
    let sun = DistantLight {
        direction: dir(35.0, 130.0),
        angular_radius: 1.5f64.to_radians(),
        radiance: [40000.0, 36000.0, 30000.0],
        specular_in_map: false,
        shape_error: 0.0,
    };
    let map = map_with(&[sun]);
    let e = extract_lights(&map, &ExtractSettings::default()).unwrap();
    assert_eq!(e.lights.len(), 1, "{:?}", e.lights);
    let (l, a) = nearest(&e.lights, &sun);
    check_recovered(l, a, &sun, 0.10);
    check_energy(&e);
    // The residual is the sky: no texel near the sun is brighter than twice the sky there.
    let img = &e.residual.images()[0];
    for (k, p) in img.pixels.iter().enumerate() {
        let d = latlong::direction(
            std::f64::consts::PI * ((k / W) as f64 + 0.5) / H as f64,
            2.0 * std::f64::consts::PI * ((k % W) as f64 + 0.5) / W as f64,
        );
        if angle_deg(d, sun.direction) < 5.0 {
            let s = luminance(sky(d));
            let r = luminance([p[0] as f64, p[1] as f64, p[2] as f64]);
            assert!(
                r <= 2.0 * s,
                "residual {r} vs sky {s} at {:.2}° from the sun",
                angle_deg(d, sun.direction)
            );
        }
    }
}

#[test]
fn sun_at_the_zenith_wraps_across_the_pole() {
    let sun = DistantLight {
        direction: [0.0, 1.0, 0.0],
        angular_radius: 2.0f64.to_radians(),
        radiance: [20000.0; 3],
        specular_in_map: false,
        shape_error: 0.0,
    };
    let e = extract_lights(&map_with(&[sun]), &ExtractSettings::default()).unwrap();
    assert_eq!(
        e.lights.len(),
        1,
        "one region across the pole: {:?}",
        e.lights
    );
    let (l, a) = nearest(&e.lights, &sun);
    check_recovered(l, a, &sun, 0.10);
    check_energy(&e);
}

#[test]
fn two_lamps_of_different_sizes() {
    let small = DistantLight {
        direction: dir(50.0, 40.0),
        angular_radius: 1.0f64.to_radians(),
        radiance: [3000.0, 2500.0, 1800.0],
        specular_in_map: false,
        shape_error: 0.0,
    };
    let large = DistantLight {
        direction: dir(20.0, 250.0),
        angular_radius: 5.0f64.to_radians(),
        radiance: [60.0, 70.0, 80.0],
        specular_in_map: false,
        shape_error: 0.0,
    };
    let e = extract_lights(&map_with(&[small, large]), &ExtractSettings::default()).unwrap();
    assert_eq!(e.lights.len(), 2, "{:?}", e.lights);
    for truth in [small, large] {
        let (l, a) = nearest(&e.lights, &truth);
        check_recovered(l, a, &truth, 0.10);
    }
    // Both lamps are even discs: their reflections are the discs' (the 5° one's too,
    // wider than COMPACT_RADIUS but within MAX_SHAPE_ERROR of its disc).
    let (s, _) = nearest(&e.lights, &small);
    let (l, _) = nearest(&e.lights, &large);
    eprintln!(
        "shape errors: 1° {:.3}, 5° {:.3}",
        s.shape_error, l.shape_error
    );
    assert!(!s.specular_in_map && !l.specular_in_map);
    assert!(
        l.shape_error < 0.5 * glint_core::lights::MAX_SHAPE_ERROR,
        "{}",
        l.shape_error
    );
    check_energy(&e);
    // Asking for one keeps the stronger (radiance × solid angle), the small hot lamp.
    let one = extract_lights(
        &map_with(&[small, large]),
        &ExtractSettings {
            count: LightCount::Count(1),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(one.lights.len(), 1);
    let strong = if luminance(small.irradiance()) > luminance(large.irradiance()) {
        small
    } else {
        large
    };
    assert!(angle_deg(one.lights[0].direction, strong.direction) < 0.5);
    check_energy(&one);
}

#[test]
fn strip_light_becomes_several_discs_with_its_power() {
    // Seven overlapping discs along the horizon make a 2°-wide strip about 14° long.
    let mut parts = vec![];
    for i in 0..7 {
        parts.push(DistantLight {
            direction: dir(10.0, 80.0 + 2.0 * i as f64),
            angular_radius: 1.0f64.to_radians(),
            radiance: [500.0; 3],
            specular_in_map: false,
            shape_error: 0.0,
        });
    }
    let map = map_with(&parts);
    let e = extract_lights(&map, &ExtractSettings::default()).unwrap();
    assert!(
        e.lights.len() >= 2 && e.lights.len() <= 4,
        "{} discs",
        e.lights.len()
    );
    check_energy(&e);
    // A strip is no disc: its reflections come from the map.
    assert!(e.lights.iter().all(|l| l.specular_in_map), "{:?}", e.lights);
    // Every disc lies on the strip (within a degree of its axis, inside its length).
    for l in &e.lights {
        let el = 90.0 - l.direction[1].acos().to_degrees();
        assert!((el - 10.0).abs() < 1.0, "disc at elevation {el:.2}°");
    }
    // Its power is the strip's excess over the sky, within 2%.
    let sa: f64 = e.lights.iter().map(|l| luminance(l.irradiance())).sum();
    let mut truth = 0.0;
    let img = &map.images()[0];
    for y in 0..H {
        let om = latlong::texel_solid_angle(LatLongRows::Centre, W, H, y);
        for x in 0..W {
            let d = latlong::direction(
                std::f64::consts::PI * (y as f64 + 0.5) / H as f64,
                2.0 * std::f64::consts::PI * (x as f64 + 0.5) / W as f64,
            );
            let p = img.get(x, y);
            truth += (luminance([p[0] as f64, p[1] as f64, p[2] as f64]) - luminance(sky(d))) * om;
        }
    }
    assert!(
        (sa / truth - 1.0).abs() < 0.02,
        "strip power {sa} vs {truth}"
    );
}

#[test]
fn a_map_without_concentrated_light_gives_none() {
    let e = extract_lights(&map_with(&[]), &ExtractSettings::default()).unwrap();
    assert!(e.lights.is_empty());
    assert_eq!(e.removed_texels, 0);
}

#[test]
fn cap_integral_matches_quadrature() {
    // ∫_cap max(0, n·ω) dω by a fine polar grid over the cap, n at angle θ from its axis.
    for &sigma_deg in &[0.5f64, 5.0, 20.0, 45.0] {
        let sigma = sigma_deg.to_radians();
        for &theta_deg in &[0.0f64, 30.0, 60.0, 85.0, 90.0, 100.0, 120.0] {
            let theta = theta_deg.to_radians();
            let n = [theta.sin(), theta.cos(), 0.0];
            let (nr, np) = (400, 800);
            let mut sum = 0.0;
            for i in 0..nr {
                let a = sigma * (i as f64 + 0.5) / nr as f64;
                let da = sigma / nr as f64;
                for j in 0..np {
                    let b = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / np as f64;
                    let w = [a.sin() * b.cos(), a.cos(), a.sin() * b.sin()];
                    sum += dot(n, w).max(0.0)
                        * a.sin()
                        * da
                        * (2.0 * std::f64::consts::PI / np as f64);
                }
            }
            let f = cap_clamped_cosine(theta.cos(), sigma);
            let scale = cap_solid_angle(sigma);
            assert!(
                (f - sum).abs() <= 1e-4 * scale,
                "σ {sigma_deg}°, θ {theta_deg}°: {f} vs {sum}"
            );
        }
    }
}

#[test]
fn bad_settings_are_errors() {
    let map = map_with(&[]);
    let s = ExtractSettings {
        threshold: 0.5,
        ..Default::default()
    };
    assert!(extract_lights(&map, &s).is_err());
}

#[test]
fn sun_with_a_glow_becomes_a_core_and_a_halo() {
    // A 0.8° sun inside an aureole: 1/(1 + (angle/2°)²)-shaped glow out to 12°.
    let sun = DistantLight {
        direction: dir(25.0, 300.0),
        angular_radius: 0.8f64.to_radians(),
        radiance: [80000.0, 75000.0, 70000.0],
        specular_in_map: false,
        shape_error: 0.0,
    };
    let glow = |d: [f64; 3]| {
        let a = angle_deg(d, sun.direction);
        if a < 12.0 {
            1500.0 / (1.0 + (a / 2.0).powi(2))
        } else {
            0.0
        }
    };
    let mut map = map_with(&[sun]);
    let img = &mut map.images_mut()[0];
    let mut glow_power = 0.0;
    for y in 0..H {
        let om = latlong::texel_solid_angle(LatLongRows::Centre, W, H, y);
        for x in 0..W {
            let d = latlong::direction(
                std::f64::consts::PI * (y as f64 + 0.5) / H as f64,
                2.0 * std::f64::consts::PI * (x as f64 + 0.5) / W as f64,
            );
            let gl = glow(d);
            let p = img.get_mut(x, y);
            for c in p.iter_mut() {
                *c += gl as f32;
            }
            glow_power += gl * om;
        }
    }
    let e = extract_lights(&map, &ExtractSettings::default()).unwrap();
    check_energy(&e);
    assert_eq!(e.lights.len(), 2, "{:?}", e.lights);
    let (core, a) = nearest(&e.lights, &sun);
    assert!(a < 0.5, "core direction off by {a:.3}°");
    assert!(
        core.angular_radius < 2.0 * sun.angular_radius,
        "core radius {:.2}°",
        core.angular_radius.to_degrees()
    );
    // The sun's core reflects as a disc, its aureole from the map.
    assert!(!core.specular_in_map);
    assert_eq!(e.lights.iter().filter(|l| l.specular_in_map).count(), 1);
    let total: f64 = e.lights.iter().map(|l| luminance(l.irradiance())).sum();
    let truth = luminance(sun.irradiance()) + glow_power;
    assert!(
        (total / truth - 1.0).abs() < 0.02,
        "sun + glow {total} vs {truth}"
    );
}

/// More sources than the light budget (12 lamps, each a core in a glow: two discs each):
/// the lights stay within the budget (8, or the count asked for) and the energy identity
/// holds — a source that does not fit stays in the map whole (regression: the fuzzer
/// found residual + lights 10% above the original when a region's discs overflowed).
#[test]
fn more_sources_than_the_budget_keep_the_energy_identity() {
    let mut lamps = vec![];
    for i in 0..12 {
        let (el, az) = (10.0 + 6.0 * (i % 3) as f64, 30.0 * i as f64);
        lamps.push(DistantLight {
            direction: dir(el, az),
            angular_radius: 2.5f64.to_radians(),
            radiance: [400.0; 3],
            specular_in_map: false,
            shape_error: 0.0,
        });
        lamps.push(DistantLight {
            direction: dir(el, az),
            angular_radius: 0.8f64.to_radians(),
            radiance: [30000.0 + 1000.0 * i as f64; 3],
            specular_in_map: false,
            shape_error: 0.0,
        });
    }
    // Later discs overwrite earlier ones: each lamp is its glow with a hot core.
    let map = map_with(&lamps);
    for count in [
        LightCount::Auto,
        LightCount::Count(1),
        LightCount::Count(3),
        LightCount::Count(8),
    ] {
        let e = extract_lights(
            &map,
            &ExtractSettings {
                count,
                ..Default::default()
            },
        )
        .unwrap();
        let most = match count {
            LightCount::Auto => glint_core::lights::MAX_LIGHTS,
            LightCount::Count(c) => c,
        };
        assert!(
            !e.lights.is_empty() && e.lights.len() <= most,
            "{count:?}: {} lights",
            e.lights.len()
        );
        check_energy(&e);
    }
}

/// A disc's SH coefficients (`DistantLight::sh`, Funk–Hecke) against a brute-force f64
/// projection of the cap: a fine grid in the light's own polar frame (cap and the rest
/// of the sphere sampled apart), the basis evaluated at each direction.
#[test]
fn disc_sh_matches_a_brute_force_projection_of_the_cap() {
    use glint_core::sh::basis;
    for (sigma_deg, elevation, azimuth) in [
        (0.5f64, 35.0, 130.0),
        (8.0, -20.0, 10.0),
        (30.0, 80.0, 250.0),
    ] {
        let light = DistantLight {
            direction: dir(elevation, azimuth),
            angular_radius: sigma_deg.to_radians(),
            radiance: [3.0, 2.0, 1.0],
            specular_in_map: false,
            shape_error: 0.0,
        };
        let order = 4;
        let got = light.sh(order);
        // The light's frame: w towards the light, u and v across it.
        let w = light.direction;
        let a = if w[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let cross = |p: [f64; 3], q: [f64; 3]| {
            [
                p[1] * q[2] - p[2] * q[1],
                p[2] * q[0] - p[0] * q[2],
                p[0] * q[1] - p[1] * q[0],
            ]
        };
        let u = cross(a, w);
        let ul = dot(u, u).sqrt();
        let u = u.map(|x| x / ul);
        let v = cross(w, u);
        let n = basis::num_coeffs(order);
        let k = basis::normalisation(order);
        let mut y = vec![0.0; n];
        let mut want = vec![0.0f64; n];
        let sigma = light.angular_radius;
        let (nt, np) = (400usize, 400usize);
        for it in 0..nt {
            // Midpoint rule in θ over [0, σ] (the cap).
            let t = (it as f64 + 0.5) / nt as f64 * sigma;
            let dt = sigma / nt as f64;
            for ip in 0..np {
                let phi = (ip as f64 + 0.5) / np as f64 * 2.0 * std::f64::consts::PI;
                let dphi = 2.0 * std::f64::consts::PI / np as f64;
                let (st, ct) = t.sin_cos();
                let (sp, cp) = phi.sin_cos();
                let d = [0, 1, 2].map(|c| w[c] * ct + u[c] * st * cp + v[c] * st * sp);
                basis::eval_with(order, &k, d, &mut y);
                for i in 0..n {
                    want[i] += y[i] * st * dt * dphi;
                }
            }
        }
        for i in 0..n {
            for c in 0..3 {
                let expect = want[i] * light.radiance[c];
                let tol = 1e-5 * light.radiance[c] * light.solid_angle().max(1e-6) + 1e-12;
                assert!(
                    (got[i][c] - expect).abs() <= tol.max(1e-4 * expect.abs()),
                    "σ {sigma_deg}°, coefficient {i}, channel {c}: {} vs {expect}",
                    got[i][c]
                );
            }
        }
    }
}
