//! glTF MASK and BLEND coverage in the shadow maps (render/shadow.wgsl `fs_shadow_gltf`):
//! a sun straight above a white floor and a quad between them, the floor seen from below
//! the quad; the shadow under a quad that covers half of it (a MASK checker, or BLEND at
//! α = ½) lets through about half of the sun an opaque quad stops, as the path tracer's
//! shadow rays do (transmittance 1 − α).

mod common;

use common::*;
use glam::DVec3;
use glint_core::brdf::Material;
use glint_scene::camera::{Camera, Projection};
use glint_scene::material::{AlphaMode, GltfMaterial, TextureSlot};
use glint_scene::mesh::Mesh;
use glint_scene::scene::{Object, Shape};
use glint_scene::texture::Texture;
use std::sync::Arc;

/// A horizontal square at height `y`, half-size `s`, facing up, with coordinates.
fn square(y: f32, s: f32) -> Mesh {
    Mesh {
        positions: vec![[-s, y, -s], [s, y, -s], [s, y, s], [-s, y, s]],
        normals: vec![[0.0, 1.0, 0.0]; 4],
        indices: vec![[0, 2, 1], [0, 3, 2]],
        uv0: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        ..Default::default()
    }
}

/// The quad over the floor: None for no quad, else its glTF alpha mode and the base
/// colour texture's alphas (a 2 × 2 texture, nearest).
fn scene(cover: Option<(AlphaMode, [u8; 4])>) -> Vec<Object> {
    let floor = Object {
        shape: Shape::Mesh {
            mesh: Arc::new(square(0.0, 20.0)),
        },
        material: Material::Diffuse {
            albedo: [0.8, 0.8, 0.8],
        },
        gltf: None,
    };
    let mut objects = vec![floor];
    if let Some((mode, alphas)) = cover {
        let mut tex = Texture {
            width: 2,
            height: 2,
            rgba8: alphas.iter().flat_map(|&a| [40, 40, 40, a]).collect(),
            ..Texture::solid([0; 4])
        };
        tex.sampler.mag_nearest = true;
        let mut m = GltfMaterial::default_material();
        m.alpha_mode = mode;
        m.double_sided = true;
        m.base_color_texture = Some(TextureSlot {
            texture: Arc::new(tex),
            tex_coord: 0,
        });
        let m = Arc::new(m);
        objects.push(Object {
            shape: Shape::Mesh {
                mesh: Arc::new(square(1.5, 1.0)),
            },
            material: m.factors(),
            gltf: Some(m),
        });
    }
    objects
}

/// The mean luminance of the floor right under the quad, lit by a sun straight above,
/// seen from a camera below the quad's height.
fn shade_under(gpu: &glint_gpu::Gpu, cover: Option<(AlphaMode, [u8; 4])>) -> f64 {
    let (w, h) = (96usize, 64usize);
    let camera = Camera::look_at(
        DVec3::new(0.0, 0.4, 4.0),
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::Y,
        Projection::Perspective { fov_deg: 30.0 },
        w,
        h,
    );
    let env = small_env(&bundled_env(glint_core::envmap::LatLongRows::Centre));
    let objects = scene(cover);
    let mut r = glint_gpu::renderer::Renderer::new(gpu, &objects, &camera, env, &[], 1).unwrap();
    let mut view = frame_of(camera);
    view.settings.shadows = true;
    view.distant_lights = vec![glint_core::lights::DistantLight {
        direction: [0.0, 1.0, 0.0],
        angular_radius: 0.005,
        radiance: [2.0e5, 2.0e5, 2.0e5],
        specular_in_map: false,
        shape_error: 0.0,
    }];
    let img = r.render_linear(gpu, &view).unwrap();
    // The floor's pixels around the origin: rows −2 … +4 from the middle see the floor
    // between z ≈ −0.6 and 0.8 (under the quad, which spans ±1), columns ±8 within
    // x ≈ ±0.2.
    let mut sum = 0.0;
    let mut n = 0;
    for y in h / 2 - 2..h / 2 + 5 {
        for x in w / 2 - 8..w / 2 + 8 {
            let c = img[y * w + x];
            sum += 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
            n += 1;
        }
    }
    sum / n as f64
}

#[test]
fn mask_and_blend_quads_pass_their_share_of_the_sun() {
    let Some(gpu) = gpu() else { return };
    let open = shade_under(&gpu, None);
    let opaque = shade_under(&gpu, Some((AlphaMode::Opaque, [255; 4])));
    assert!(
        opaque < 0.5 * open,
        "an opaque quad shadows the floor: {opaque} against {open}"
    );
    let half = 0.5 * (open + opaque);
    let checker = shade_under(
        &gpu,
        Some((AlphaMode::Mask { cutoff: 0.5 }, [255, 0, 0, 255])),
    );
    let blend = shade_under(&gpu, Some((AlphaMode::Blend, [128; 4])));
    eprintln!(
        "floor under the quad: open {open:.3}, opaque {opaque:.3}, MASK checker {checker:.3}, BLEND ½ {blend:.3}"
    );
    // The sampled region sees several checker cells (each a quarter of the quad) and
    // hashed texels with the shadow filter's taps: within a tenth of the sun's share.
    let tol = 0.1 * (open - opaque);
    assert!(
        (checker - half).abs() < tol,
        "MASK checker: {checker} against {half}"
    );
    assert!(
        (blend - half).abs() < tol,
        "BLEND ½: {blend} against {half}"
    );
}
