//! Shared by the GPU tests: the device (a test fails under CI=true when there is none,
//! else skips with a message) and small scenes.

#![allow(dead_code)]

use glam::DVec3;
use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::Material;
use glint_core::envmap::{EnvMap, LatLongRows, LoadOptions};
use glint_gpu::environment::{BakedEnvironment, EnvOptions};
use glint_gpu::Gpu;
use glint_scene::camera::{Camera, Projection};
use glint_scene::mesh::Sphere;
use glint_scene::scene::{Object, Shape};
use std::path::PathBuf;

/// The GPU, or None (skip) outside CI.
pub fn gpu() -> Option<Gpu> {
    match Gpu::new() {
        Ok(g) => Some(g),
        Err(e) => {
            if std::env::var("CI").as_deref() == Ok("true") {
                panic!("CI=true and no GPU adapter: {e}");
            }
            eprintln!("skipping: {e}");
            None
        }
    }
}

pub fn repo_file(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// The bundled map.
pub fn bundled_env(rows: LatLongRows) -> EnvMap {
    EnvMap::load(
        &repo_file("assets/venice_sunset_1k.hdr"),
        LoadOptions { layout: None, rows },
    )
    .unwrap()
    .env
}

pub fn small_env(env: &EnvMap) -> BakedEnvironment {
    small_env_order(env, 2)
}

pub fn small_env_order(env: &EnvMap, sh_order: usize) -> BakedEnvironment {
    BakedEnvironment::bake(
        env,
        &[Distribution::Beckmann, Distribution::Ggx],
        EnvOptions {
            cube_size: 64,
            samples: 64,
            dfg_size: 32,
            sh_order,
            max_sky_width: 4096,
        },
    )
    .unwrap()
}

pub fn sphere(c: [f64; 3], r: f64, material: Material) -> Object {
    Object {
        shape: Shape::Sphere(Sphere {
            center: c,
            radius: r,
        }),
        material,
        gltf: None,
    }
}

/// Four spheres, one per material.
pub fn four_spheres() -> Vec<Object> {
    vec![
        sphere(
            [-0.55, 0.55, 0.0],
            0.5,
            Material::Diffuse {
                albedo: [0.8, 0.5, 0.3],
            },
        ),
        sphere(
            [0.55, 0.55, 0.0],
            0.5,
            Material::CookTorrance {
                m: 0.3,
                f0: [0.95, 0.64, 0.54],
                model: Distribution::Ggx,
            },
        ),
        sphere(
            [-0.55, -0.55, 0.0],
            0.5,
            Material::Paper {
                kd: [0.2, 0.3, 0.6],
                ks: 0.7,
                m: 0.15,
                f0: [0.04; 3],
                model: Distribution::Beckmann,
            },
        ),
        sphere([0.55, -0.55, 0.0], 0.5, Material::Dielectric { ior: 1.5 }),
    ]
}

pub fn ortho(w: usize, h: usize) -> Camera {
    Camera::look_at(
        DVec3::new(0.0, 0.0, 4.0),
        DVec3::ZERO,
        DVec3::Y,
        Projection::Orthographic { half_width: 1.2 },
        w,
        h,
    )
}

pub fn perspective(w: usize, h: usize) -> Camera {
    Camera::look_at(
        DVec3::new(0.6, 0.9, 4.0),
        DVec3::ZERO,
        DVec3::Y,
        Projection::Perspective { fov_deg: 45.0 },
        w,
        h,
    )
}

/// A frame of `camera` with the interactive settings but no specular occlusion (what a
/// renderer draws without glint's preparation).
pub fn frame_of(camera: glint_scene::camera::Camera) -> glint_gpu::Frame {
    glint_gpu::Frame::new(
        camera,
        glint_gpu::FrameSettings {
            specular_occlusion: false,
            ..glint_gpu::FrameSettings::interactive()
        },
    )
}
