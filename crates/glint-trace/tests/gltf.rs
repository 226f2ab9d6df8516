//! The path tracer on glTF materials: a textured quad in a white furnace (uniform
//! radiance 1) shows, texel by texel, the directional albedo of the glTF BRDF of that
//! texel's base colour — a brute-force double-precision integral of glint-core's BRDF
//! (itself tested against the specification's closed form); MASK cut-outs let the
//! furnace through.

use glam::DVec3;
use glint_core::brdf::Material;
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::image::RgbImage;
use glint_scene::camera::{Camera, Projection};
use glint_scene::material::{AlphaMode, GltfMaterial, TextureSlot};
use glint_scene::mesh::Mesh;
use glint_scene::scene::{Environment, Object, Scene, Shape};
use glint_scene::texture::{Sampler, Texture};
use glint_trace::integrator::{render, Settings};
use glint_trace::scene::TraceScene;
use std::sync::Arc;

/// ∫ f(wo, wi) cos θ_i dω_i for the glTF BRDF (glint-core's brute-force hemisphere sum).
fn albedo(m: &Material, wo: DVec3) -> [f64; 3] {
    glint_core::brdf::hemisphere_sum(1024, 256, |wi| m.eval(wo, wi).map(|f| f * wi.z))
}

/// A quad spanning [−1, 1]² at z = 0 facing +Z, u along +X, v down (−Y), and an
/// orthographic camera looking at it head-on, `px` pixels square, in a furnace of
/// radiance 1.
fn furnace_scene(material: GltfMaterial, px: usize) -> Scene {
    furnace_of(material, px, 1.0)
}

/// [`furnace_scene`] with the furnace's radiance `radiance`.
fn furnace_of(material: GltfMaterial, px: usize, radiance: f32) -> Scene {
    let mesh = Mesh {
        positions: vec![
            [-1.0, -1.0, 0.0],
            [1.0, -1.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 1.0, 0.0],
        ],
        normals: vec![[0.0, 0.0, 1.0]; 4],
        indices: vec![[0, 1, 2], [0, 2, 3]],
        uv0: vec![[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]],
        ..Mesh::default()
    };
    let mut white = RgbImage::new(64, 32);
    white.pixels.iter_mut().for_each(|p| *p = [radiance; 3]);
    let environment = Environment::new(
        EnvMap::latlong(white, LatLongRows::Centre),
        "white furnace".into(),
        0.0,
    )
    .unwrap();
    let material = Arc::new(material);
    let camera = Camera::look_at(
        DVec3::new(0.0, 0.0, 3.0),
        DVec3::ZERO,
        DVec3::Y,
        Projection::Orthographic { half_width: 1.0 },
        px,
        px,
    );
    Scene {
        name: "furnace".into(),
        environment,
        objects: vec![Object {
            shape: Shape::Mesh {
                mesh: Arc::new(mesh),
            },
            material: material.factors(),
            gltf: Some(material),
        }],
        camera,
        max_depth: 2,
        spp: 256,
        reference: None,
        // The tests compare with the single-scattering albedo of the BRDF.
        scattering: glint_core::brdf::Scattering::Single,
        ground: None,
        warnings: vec![],
        lights: vec![],
    }
}

/// A 2×2 texture (nearest filtering): red, white / green, blue; alpha 255 except the
/// blue texel's `blue_alpha`.
fn checker(blue_alpha: u8) -> TextureSlot {
    TextureSlot {
        texture: Arc::new(Texture {
            width: 2,
            height: 2,
            rgba8: vec![
                255, 0, 0, 255, 255, 255, 255, 255, //
                0, 255, 0, 255, 0, 0, 255, blue_alpha,
            ],
            sampler: Sampler {
                mag_nearest: true,
                ..Sampler::default()
            },
            label: "checker".into(),
        }),
        tex_coord: 0,
    }
}

/// The mean and standard error of the pixels of quadrant (qx, qy) (0 = left / top),
/// away from its edges.
fn quadrant(r: &glint_trace::integrator::Rendered, qx: usize, qy: usize) -> ([f64; 3], [f64; 3]) {
    let half = r.width / 2;
    let (mut m, mut v, mut n) = ([0.0; 3], [0.0; 3], 0.0);
    for y in qy * half + 2..(qy + 1) * half - 2 {
        for x in qx * half + 2..(qx + 1) * half - 2 {
            let i = y * r.width + x;
            for c in 0..3 {
                m[c] += r.rgb[i][c] as f64;
                v[c] += (r.se[i][c] as f64).powi(2);
            }
            n += 1.0;
        }
    }
    (m.map(|x| x / n), v.map(|x| x.sqrt() / n))
}

#[test]
fn furnace_texels_show_the_albedo_of_their_base_colour() {
    let mut m = GltfMaterial::default_material();
    m.metallic_factor = 0.0;
    m.roughness_factor = 0.6;
    m.base_color_texture = Some(checker(255));
    let scene = furnace_scene(m, 24);
    let ts = TraceScene::new(&scene).unwrap();
    let settings = Settings {
        spp: 256,
        max_depth: 2,
        seed: 1,
        passes: 16,
    };
    let r = render(&ts, settings, &|_| {});
    for (qx, qy, base) in [
        (0, 0, [1.0, 0.0, 0.0]),
        (1, 0, [1.0, 1.0, 1.0]),
        (0, 1, [0.0, 1.0, 0.0]),
        (1, 1, [0.0, 0.0, 1.0]),
    ] {
        let want = albedo(
            &Material::Gltf {
                base_color: base,
                metallic: 0.0,
                roughness: 0.6,
            },
            DVec3::Z,
        );
        let (got, se) = quadrant(&r, qx, qy);
        for c in 0..3 {
            assert!(
                (got[c] - want[c]).abs() <= 4.0 * se[c] + 2e-3 * want[c] + 1e-4,
                "quadrant ({qx}, {qy}) channel {c}: {} ± {} vs {}",
                got[c],
                se[c],
                want[c]
            );
        }
    }
}

#[test]
fn masked_texels_let_the_furnace_through() {
    let mut m = GltfMaterial::default_material();
    m.metallic_factor = 0.0;
    m.base_color_texture = Some(checker(0));
    m.alpha_mode = AlphaMode::Mask { cutoff: 0.5 };
    let scene = furnace_scene(m, 16);
    let ts = TraceScene::new(&scene).unwrap();
    let settings = Settings {
        spp: 16,
        max_depth: 2,
        seed: 1,
        passes: 4,
    };
    let r = render(&ts, settings, &|_| {});
    // The cut-out (blue) quadrant sees the furnace itself: radiance 1 exactly.
    let (got, _) = quadrant(&r, 1, 1);
    for c in 0..3 {
        assert!((got[c] - 1.0).abs() < 1e-6, "{got:?}");
    }
    // The opaque red one does not.
    assert!(quadrant(&r, 0, 0).0[1] < 0.2);
}

#[test]
fn a_spot_light_lights_the_quad_by_the_inverse_square_law_and_its_cone() {
    use glint_scene::light::{PunctualKind, PunctualLight};
    // A dark furnace (radiance 1e-9) and a spot 1 above the quad's centre pointing down,
    // inner cone 0.3 rad, outer 0.6: each pixel's radiance is f·I·att·cos θ/r², with f
    // the BRDF and att the cone's KHR_lights_punctual falloff, as glint-core writes them.
    let mut m = GltfMaterial::default_material();
    m.metallic_factor = 0.0;
    m.roughness_factor = 0.5;
    m.base_color_factor = [0.8, 0.6, 0.4, 1.0];
    let mut scene = furnace_of(m, 32, 1e-9);
    let light = PunctualLight {
        name: "spot".into(),
        kind: PunctualKind::Spot {
            inner_cone: 0.3,
            outer_cone: 0.6,
        },
        intensity: [10.0, 8.0, 6.0],
        range: None,
        position: DVec3::new(0.0, 0.0, 1.0),
        direction: -DVec3::Z,
    };
    scene.lights = vec![light.clone()];
    let ts = TraceScene::new(&scene).unwrap();
    let settings = Settings {
        spp: 4,
        max_depth: 2,
        seed: 3,
        passes: 2,
    };
    let r = render(&ts, settings, &|_| {});
    let pl = light.point_light().unwrap();
    let material = scene.objects[0].material.clone();
    let (mut lit, mut dark) = (0, 0);
    for y in 0..32 {
        for x in 0..32 {
            // The orthographic pixel centre's point on the quad (the 4 spp jitter
            // within the pixel is what the tolerance allows for: 1/32 of the quad).
            let p = DVec3::new(
                -1.0 + (x as f64 + 0.5) / 16.0,
                1.0 - (y as f64 + 0.5) / 16.0,
                0.0,
            );
            let d = light.position - p;
            let (dist, l) = (d.length(), d.normalize());
            let att = pl.attenuation(-l, dist);
            let f = material.eval(DVec3::Z, l);
            let want: Vec<f64> = (0..3)
                .map(|c| f[c] * light.intensity[c] * att * l.z / (dist * dist))
                .collect();
            let got = r.rgb[y * 32 + x];
            if want[0] > 0.0 {
                lit += 1;
            } else {
                dark += 1;
            }
            for c in 0..3 {
                let tol = 0.06 * want[c] + 2e-4;
                // Pixels the cone's falloff crosses vary within the pixel: left out where
                // the attenuation at a corner differs from the centre's by over 3%.
                let corner = |dx: f64, dy: f64| {
                    let q = p + DVec3::new(dx, dy, 0.0) / 32.0;
                    let d = light.position - q;
                    pl.attenuation(-d.normalize(), d.length())
                };
                let edge = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
                    .iter()
                    .any(|&(dx, dy)| (corner(dx, dy) - att).abs() > 0.03 * att.max(1e-3));
                if !edge {
                    assert!(
                        (got[c] as f64 - want[c]).abs() <= tol,
                        "pixel ({x}, {y}) channel {c}: {} vs {}",
                        got[c],
                        want[c]
                    );
                }
            }
        }
    }
    assert!(lit > 100 && dark > 100, "{lit} lit, {dark} dark pixels");
}
