//! The path tracer's multiple scattering in a white furnace: a white conductor sphere
//! (F0 = 1) under uniform radiance 1 sends back exactly 1 from every pixel with
//! `multiple` scattering (energy compensation, glint_core::brdf::scattering), at every
//! roughness of both microfacet models; with `single` it loses the energy of the
//! microfacets' inter-reflections (the test can fail). A convex sphere sees only the
//! furnace, so the answer is the map's radiance, independent of the BSDF's form.

use glam::DVec3;
use glint_core::brdf::{Distribution, Material, Scattering};
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::image::RgbImage;
use glint_scene::camera::{Camera, Projection};
use glint_scene::mesh::Sphere;
use glint_scene::scene::{Environment, Object, Scene, Shape};
use glint_trace::integrator::{render, Settings};
use glint_trace::scene::TraceScene;

fn furnace_sphere(material: Material, scattering: Scattering) -> Scene {
    let mut white = RgbImage::new(64, 32);
    white.pixels.iter_mut().for_each(|p| *p = [1.0; 3]);
    let environment = Environment::new(
        EnvMap::latlong(white, LatLongRows::Centre),
        "white furnace".into(),
        0.0,
    )
    .unwrap();
    Scene {
        name: "furnace".into(),
        environment,
        objects: vec![Object::new(
            Shape::Sphere(Sphere {
                center: [0.0; 3],
                radius: 1.0,
            }),
            material,
        )],
        camera: Camera::look_at(
            DVec3::new(0.0, 0.0, 4.0),
            DVec3::ZERO,
            DVec3::Y,
            Projection::Orthographic { half_width: 1.0 },
            40,
            40,
        ),
        max_depth: 16,
        spp: 64,
        reference: None,
        scattering,
        ground: None,
        warnings: vec![],
        lights: vec![],
    }
}

/// Mean radiance (red) and its standard error over the pixels whose normal faces the
/// camera by cos ≥ 0.15 (whole pixels on the sphere, grazing angles included).
fn sphere_mean(scene: &Scene) -> (f64, f64) {
    let ts = TraceScene::new(scene).unwrap();
    let settings = Settings {
        spp: scene.spp,
        max_depth: scene.max_depth,
        seed: 7,
        passes: 16,
    };
    let img = render(&ts, settings, &|_| {});
    let (mut sum, mut var, mut n) = (0.0, 0.0, 0.0);
    for (rgb, (se, normal)) in img.rgb.iter().zip(img.se.iter().zip(&img.normal)) {
        let len = DVec3::from(normal.map(|x| x as f64)).length();
        if len > 0.99 && normal[2] as f64 >= 0.15 * len {
            sum += rgb[0] as f64;
            var += (se[0] as f64).powi(2);
            n += 1.0;
        }
    }
    assert!(n > 500.0, "{n} sphere pixels");
    (sum / n, var.sqrt() / n)
}

#[test]
fn a_white_rough_conductor_reflects_the_whole_furnace_with_multiple_scattering() {
    for model in [Distribution::Beckmann, Distribution::Ggx] {
        for m in [0.1, 0.3, 0.5, 0.8, 1.0] {
            let metal = Material::CookTorrance {
                m,
                f0: [1.0; 3],
                model,
            };
            let (mean, se) = sphere_mean(&furnace_sphere(metal.clone(), Scattering::Multiple));
            assert!(
                (mean - 1.0).abs() <= 0.01 + 3.0 * se,
                "{model:?} m {m}: multiple {mean} ± {se}"
            );
            if m >= 0.5 {
                let (single, se) = sphere_mean(&furnace_sphere(metal, Scattering::Single));
                assert!(single + 3.0 * se < 0.95, "{model:?} m {m}: single {single}");
            }
        }
    }
}
