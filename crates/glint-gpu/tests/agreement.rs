//! CPU/GPU agreement: the Rust port of the real-time shading (glint_gpu::shade) and the
//! wgpu render of the same sphere scenes agree per pixel. Linear output, 1× MSAA, f32
//! target. Tolerance: 1e-3 relative — f32 arithmetic in both (about 1e-6 relative per
//! operation) plus the GPU's transcendental functions (Vulkan allows a few ulp for exp,
//! pow, sqrt; acos/atan2 a few 1e-6 absolute), far inside 1e-3 except where a lookup lands
//! on a different side of a texel boundary — which bilinear filtering makes continuous.
//! The map is the bundled one, sun included: with the stable sphere intersection and the
//! written-out reflect/refract/normalize/atan2 of both sides, the directions agree to a
//! few ulp even through the glass ball's refraction chain (measured worst: 1e-6).

mod common;
use common::*;
use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::shading::PointLight;
use glint_core::brdf::Material;
use glint_core::envmap::LatLongRows;
use glint_gpu::renderer::Renderer;
use glint_gpu::shade::{MeshFragment, MeshVertex, Shader, Textures};
use glint_gpu::{Frame, Specular};

/// Per-pixel tolerance. 1e-3 relative for f32 arithmetic on both sides (module doc);
/// plus one f16 ulp (2⁻¹⁰ relative; measured worst 9.7e-4) where the adapter cannot
/// render to Rgba32Float (wgpu's OpenGL backend on llvmpipe); and on OpenGL 2e-2 inside
/// glass spheres: the GLSL path compiles the same arithmetic differently (GLSL allows
/// operation fusion without `precise`, which naga does not emit) and the refraction chain
/// magnifies last-bit differences (measured worst 1.3e-2 on llvmpipe GL; 0 on Vulkan).
fn tolerance(r: &Renderer, gpu: &glint_gpu::Gpu, glass: bool) -> f64 {
    let f16 = r.hdr_format() == wgpu::TextureFormat::Rgba16Float;
    let gl = gpu.adapter.get_info().backend == wgpu::Backend::Gl;
    let base = 1e-3 + if f16 { 2f64.powi(-10) } else { 0.0 };
    if gl && glass {
        2e-2
    } else {
        base
    }
}

/// The channels of a GPU pixel `got` whose difference from the port's `want`, relative
/// to |want| (at least 1e-3), exceeds `tol`; `worst` keeps the largest relative difference.
fn channels_beyond(got: [f32; 3], want: [f32; 3], tol: f64, worst: &mut f64) -> usize {
    let mut bad = 0;
    for c in 0..3 {
        let (g, w) = (got[c] as f64, want[c] as f64);
        let rel = (g - w).abs() / w.abs().max(1e-3);
        *worst = worst.max(rel);
        if rel > tol {
            bad += 1;
        }
    }
    bad
}

/// Compares the renders; returns the channels beyond their pixel's tolerance.
fn compare(
    name: &str,
    r: &Renderer,
    gpu: &glint_gpu::Gpu,
    shader: &Shader,
    gpu_img: &[[f32; 3]],
    cpu_img: &[[f32; 3]],
) -> usize {
    let blocks = r.object_blocks();
    let ids = shader.sphere_ids(blocks);
    let mut worst = [0.0f64; 2];
    let mut bad = 0;
    let gl = gpu.adapter.get_info().backend == wgpu::Backend::Gl;
    let (mut glass_channels, mut glass_beyond) = (0usize, 0usize);
    let (mut opaque_channels, mut opaque_beyond) = (0usize, 0usize);
    for ((a, b), id) in gpu_img.iter().zip(cpu_img).zip(&ids) {
        let glass = id
            .is_some_and(|k| blocks[k].material == glint_gpu::uniforms::material_kind::DIELECTRIC);
        let tol = tolerance(r, gpu, glass);
        let beyond = channels_beyond(*a, *b, tol, &mut worst[glass as usize]);
        if gl && glass {
            // On OpenGL a glass pixel may also differ by up to GL_GLASS_OUTLIER where
            // the footprint filter's sun kernel is steep (below); those are counted.
            glass_channels += 3;
            glass_beyond += beyond;
            bad += channels_beyond(*a, *b, GL_GLASS_OUTLIER, &mut 0.0);
        } else if gl && id.is_some() {
            // An opaque sphere's reflection of a glass one (a ray between objects) carries
            // the glass path's OpenGL differences (its refraction magnifies them): few, and
            // within GL_GLASS_OUTLIER (measured 57 of 86685 channels beyond the Vulkan
            // tolerance, 18 beyond 2e-2, worst 8.2e-2).
            opaque_channels += 3;
            opaque_beyond += beyond;
            bad += channels_beyond(*a, *b, GL_GLASS_OUTLIER, &mut 0.0);
        } else {
            bad += beyond;
        }
    }
    if opaque_channels > 0 {
        eprintln!(
            "{name}: {opaque_beyond} of {opaque_channels} opaque channels beyond the Vulkan tolerance on OpenGL"
        );
        assert!(
            opaque_beyond as f64 <= GL_GLASS_OUTLIER_SHARE * opaque_channels as f64,
            "{name}: {opaque_beyond} of {opaque_channels} opaque channels beyond {:.1e} on OpenGL",
            tolerance(r, gpu, false)
        );
    }
    eprintln!(
        "{name}: worst relative difference {:.3e} (glass {:.3e}), {bad} channels beyond tolerance",
        worst[0], worst[1]
    );
    if glass_channels > 0 {
        eprintln!(
            "{name}: {glass_beyond} of {glass_channels} glass channels beyond 2e-2 on OpenGL"
        );
        assert!(
            glass_beyond as f64 <= GL_GLASS_OUTLIER_SHARE * glass_channels as f64,
            "{name}: {glass_beyond} of {glass_channels} glass channels beyond 2e-2 on OpenGL"
        );
    }
    bad
}

/// On OpenGL, the glass lookups' footprint (differences of the directions of neighbouring
/// pixels' paths, render/glass.wgsl) carries the GLSL path's last-bit differences into
/// the sun's Gaussian kernel, whose tail exp(−θ²/2v) magnifies them: at most this share of
/// the glass channels may exceed the 2e-2 tolerance (measured 35 of 8100 channels,
/// 0.4%, with the disc lights), each by at most [`GL_GLASS_OUTLIER`] (measured worst 0.15). Vulkan keeps 1e-3.
const GL_GLASS_OUTLIER_SHARE: f64 = 0.01;
/// See [`GL_GLASS_OUTLIER_SHARE`].
const GL_GLASS_OUTLIER: f64 = 0.25;

fn check(
    camera: glint_scene::camera::Camera,
    rotation: f64,
    lights: bool,
    sh_order: usize,
    specular_samples: u32,
    name: &str,
) {
    let Some(gpu) = gpu() else { return };
    let map = bundled_env(LatLongRows::Poles);
    let mut env = small_env_order(&map, sh_order);
    if lights {
        // The cubes without the extracted lights, which the split sum blends towards
        // for the disc-like light below (disc_share): here the same cubes, dimmed and
        // tinted so the blend shows.
        let mut without = env.specular.clone();
        for (_, c) in &mut without {
            for level in &mut c.levels {
                for face in level.iter_mut() {
                    for p in &mut face.pixels {
                        *p = [0.5 * p[0], 0.6 * p[1], 0.8 * p[2]];
                    }
                }
            }
        }
        env.specular_without_lights = Some(without);
    }
    // The four spheres, and behind the camera a red wall that only their reflections and
    // refractions show (rays between objects: the top level, a mesh's BVH, a diffuse hit).
    let mut objects = four_spheres();
    objects.push(wall_behind_the_camera());
    let mut r = Renderer::new(&gpu, &objects, &camera, env, &[], 1).unwrap();
    let mut view = frame_of(camera);
    view.env_rotation_deg = rotation;
    view.ambient = [0.05, 0.05, 0.05];
    view.settings.specular = Specular::from_samples(specular_samples);
    if lights {
        view.lights = vec![PointLight::new(
            glam::DVec3::new(2.0, 3.0, 3.0),
            [20.0, 18.0, 15.0],
        )];
        // Extracted-style disc lights: a small sun, a wide one straddling the horizon of
        // many normals whose specular stays in the map as extraction marks an uneven
        // source this wide, and a wide disc-like one whose reflections the split sum
        // shares with its disc (the shadow maps are not ported: shadows off).
        view.distant_lights = vec![
            glint_core::lights::DistantLight {
                direction: [0.4, 0.8, 0.45],
                angular_radius: 0.01,
                radiance: [9000.0, 8500.0, 8000.0],
                specular_in_map: false,
                shape_error: 0.0,
            },
            glint_core::lights::DistantLight {
                direction: [-0.7, 0.1, 0.7],
                angular_radius: 0.35,
                radiance: [3.0, 3.5, 4.0],
                specular_in_map: true,
                shape_error: 1.0,
            },
            glint_core::lights::DistantLight {
                direction: [0.6, 0.5, -0.62],
                angular_radius: 0.25,
                radiance: [6.0, 5.0, 4.0],
                specular_in_map: true,
                shape_error: 0.4,
            },
        ];
        view.settings.shadows = false;
        // A ground under the spheres, brighter in red and darker in blue than the map's
        // lower half.
        view.sphere_ground = [0.3, 0.1, -0.05];
    }
    let gpu_img = r.render_linear(&gpu, &view).unwrap();
    let g = r.last_globals.unwrap();
    let tex = Textures::new(r.environment());
    let shader = Shader {
        g: &g,
        tex: &tex,
        scene: r.scene_bvh(),
    };
    if lights {
        // The disc-like light's share is between 0 and 1 for a mid lobe (disc_share; FIS
        // hands over at wider lobes than the split sum).
        let m = if specular_samples == 0 {
            [0.01, 0.06, 0.3]
        } else {
            [0.1, 0.2, 0.5]
        };
        let t = m.map(|m| shader.disc_share(m));
        assert!(
            t[0] == 0.0 && t[1] > 0.0 && t[1] < 1.0 && t[2] == 1.0,
            "{t:?}"
        );
    }
    let spheres = &r.object_blocks()[..4];
    let cpu_img = shader.render_spheres(spheres);
    let bad = compare(name, &r, &gpu, &shader, &gpu_img, &cpu_img);
    let gl = gpu.adapter.get_info().backend == wgpu::Backend::Gl;
    if lights && !gl {
        // The disc lights on the glTF wall's specular, seen in the spheres: their LTC edge
        // sums cancel in f32 as gltf_mesh_fragments_agree's (measured 3 channels, worst
        // 3.2e-3), within the same outlier bounds (OpenGL's wider ones are compare's).
        let mut worst = 0.0f64;
        let far = gpu_img
            .iter()
            .zip(&cpu_img)
            .map(|(a, b)| channels_beyond(*a, *b, LTC_OUTLIER, &mut worst))
            .sum::<usize>();
        assert!(
            (bad as f64) <= LTC_OUTLIER_SHARE * (3 * gpu_img.len()) as f64 && far == 0,
            "{name}: GPU and CPU shading differ ({bad} channels, {far} beyond {LTC_OUTLIER})"
        );
    } else {
        assert_eq!(bad, 0, "{name}: GPU and CPU shading differ");
    }
    // The rays between objects are exercised: the spheres show each other and the wall.
    assert_eq!(
        g.scene_objects, 5,
        "{name}: the scene's ray structure is bound"
    );
    let alone = Shader {
        g: &g,
        tex: &tex,
        scene: None,
    }
    .render_spheres(spheres);
    let changed = cpu_img
        .iter()
        .zip(&alone)
        .filter(|(a, b)| (0..3).any(|c| (a[c] - b[c]).abs() > 0.01 * b[c].abs().max(0.05)))
        .count();
    assert!(
        changed > cpu_img.len() / 50,
        "{name}: only {changed} pixels see another object"
    );
}

/// A quad (two triangles) facing the spheres from behind the camera (z = 6) with a
/// textured glTF material: a 2×2 red, white, green and blue base colour over it and
/// stripes of metallic and roughness, so the rays that hit it read its vertices'
/// materials (scene_bvh.rs, glint_scene `GltfMaterial::vertex_materials`), different at
/// each corner.
fn wall_behind_the_camera() -> glint_scene::scene::Object {
    use glint_scene::material::{GltfMaterial, TextureSlot};
    use glint_scene::texture::Texture;
    use std::sync::Arc;
    let texture = |rgba8: Vec<u8>| {
        Some(TextureSlot {
            texture: Arc::new(Texture {
                width: 2,
                height: 2,
                rgba8,
                ..Texture::solid([0; 4])
            }),
            tex_coord: 0,
        })
    };
    let mut m = GltfMaterial::default_material();
    m.base_color_texture = texture(vec![
        230, 40, 30, 255, 240, 240, 240, 255, //
        40, 200, 60, 255, 40, 60, 220, 255,
    ]);
    // G roughness, B metallic; rough enough that the lights' highlights on it stay broad
    // (a sharp one reflected in a sphere magnifies f32's differences past the tolerance).
    m.metallic_roughness_texture = texture(vec![
        0, 255, 0, 255, 0, 170, 200, 255, //
        0, 220, 60, 255, 0, 150, 255, 255,
    ]);
    let mut object = wall_mesh();
    if let glint_scene::scene::Shape::Mesh { mesh } = &mut object.shape {
        let mut with_uv = (**mesh).clone();
        with_uv.uv0 = vec![[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
        *mesh = Arc::new(with_uv);
    }
    object.material = m.factors();
    object.gltf = Some(Arc::new(m));
    object
}

/// The wall's quad, diffuse red.
fn wall_mesh() -> glint_scene::scene::Object {
    let positions = vec![
        [-4.0, -4.0, 6.0],
        [4.0, -4.0, 6.0],
        [4.0, 4.0, 6.0],
        [-4.0, 4.0, 6.0],
    ];
    let mesh = glint_scene::mesh::Mesh {
        normals: vec![[0.0, 0.0, -1.0]; 4],
        positions,
        indices: vec![[0, 2, 1], [0, 3, 2]],
        ..Default::default()
    };
    glint_scene::scene::Object {
        shape: glint_scene::scene::Shape::Mesh {
            mesh: std::sync::Arc::new(mesh),
        },
        material: Material::Diffuse {
            albedo: [0.9, 0.1, 0.1],
        },
        gltf: None,
    }
}

#[test]
fn orthographic_spheres_agree() {
    check(
        ortho(160, 160),
        0.0,
        false,
        2,
        0,
        "orthographic, SH order 2 (unrolled)",
    );
}

/// The lit spheres with FIS (16 samples), the disc-like light's share read per sample.
#[test]
fn perspective_lit_spheres_with_fis_agree() {
    check(
        perspective(200, 150),
        70.0,
        true,
        2,
        16,
        "perspective, rotated 70°, point light and disc lights, FIS 16",
    );
}

#[test]
fn perspective_rotated_lit_spheres_agree() {
    check(
        perspective(200, 150),
        70.0,
        true,
        4,
        0,
        "perspective, rotated 70°, point light and disc lights, SH order 4 (recurrence)",
    );
}

/// The FIS specular path (`Frame::specular_samples` > 0). Exact on Vulkan (measured worst
/// 8e-7); on wgpu's OpenGL backend within the f16 target's ulp since the prefiltered cube
/// is an atlas of one texture level (it was up to 15% darker on the GGX sphere while the
/// cube was a mip chain: llvmpipe's OpenGL reads a `textureLoad` whose level differs
/// between neighbouring pixels as zero for some of them; docs/realtime.md).
#[test]
fn filtered_importance_sampling_agrees() {
    check(
        ortho(160, 160),
        0.0,
        false,
        2,
        32,
        "orthographic, specular by FIS (32 samples)",
    );
    check(
        perspective(200, 150),
        70.0,
        true,
        2,
        16,
        "perspective, rotated 70°, point light, specular by FIS (16 samples)",
    );
}

#[test]
fn orthographic_rotated_spheres_agree() {
    check(
        ortho(160, 160),
        70.0,
        false,
        8,
        0,
        "orthographic, rotated 70°, SH order 8",
    );
}

/// The sphere cases of ../shared/references/cases.json, with their maps, row placement,
/// rotation and cameras.
#[test]
fn shared_sphere_cases_agree() {
    let Some(cases) = glint_core::testing::shared_file("references/cases.json") else {
        return;
    };
    let Some(gpu) = gpu() else { return };
    let mut n = 0;
    for name in glint_scene::file::case_names(&cases).unwrap() {
        let scene = glint_scene::file::load_case(&cases, &name).unwrap();
        if !scene
            .objects
            .iter()
            .all(|o| matches!(o.shape, glint_scene::scene::Shape::Sphere(_)))
        {
            continue;
        }
        n += 1;
        let env = small_env(&scene.environment.map);
        let mut r = Renderer::new(&gpu, &scene.objects, &scene.camera, env, &[], 1).unwrap();
        let mut view = frame_of(scene.camera);
        view.env_rotation_deg = scene.environment.rotation_deg;
        let gpu_img = r.render_linear(&gpu, &view).unwrap();
        let g = r.last_globals.unwrap();
        let tex = Textures::new(r.environment());
        let shader = Shader {
            g: &g,
            tex: &tex,
            scene: r.scene_bvh(),
        };
        let cpu_img = shader.render_spheres(r.object_blocks());
        let bad = compare(&name, &r, &gpu, &shader, &gpu_img, &cpu_img);
        assert_eq!(bad, 0, "{name}: GPU and CPU shading differ");
    }
    assert!(n >= 5, "the shared set has at least five sphere cases");
}

fn aces(x: f32) -> f32 {
    ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
}

fn srgb8(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    255.0
        * if v <= 0.003_130_8 {
            12.92 * v
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        }
}

/// The output pass (exposure, ACES / PBR Neutral / none, sRGB by the target format) equals
/// the same curves applied on the CPU to the GPU's linear image, within the 8-bit
/// quantisation (±1 code value: the GPU's sRGB encoding may round either way).
#[test]
fn output_pass_matches_the_tone_curves() {
    let Some(gpu) = gpu() else { return };
    let env = small_env(&bundled_env(LatLongRows::Centre));
    let objects = four_spheres();
    let camera = ortho(96, 96);
    let mut r = Renderer::new(&gpu, &objects, &camera, env, &[], 1).unwrap();
    for (tonemap, ev) in [
        (glint_gpu::Tonemap::Aces, 0.0f32),
        (glint_gpu::Tonemap::Neutral, 0.5),
        (glint_gpu::Tonemap::None, -1.0),
    ] {
        let mut view = frame_of(camera);
        view.settings.tonemap = tonemap;
        view.settings.exposure_ev = ev;
        let linear = r.render_linear(&gpu, &view).unwrap();
        let ldr = r.render_srgb8(&gpu, &view).unwrap();
        let scale = 2f32.powf(ev);
        let mut worst = 0.0f32;
        for (i, p) in linear.iter().enumerate() {
            let c = p.map(|v| (v * scale).max(0.0));
            let t = match tonemap {
                glint_gpu::Tonemap::Aces => c.map(aces),
                glint_gpu::Tonemap::Neutral => glint_core::image::pbr_neutral(c),
                glint_gpu::Tonemap::None => c,
            };
            for ch in 0..3 {
                let d = (srgb8(t[ch]) - ldr[3 * i + ch] as f32).abs();
                worst = worst.max(d);
            }
        }
        eprintln!("{tonemap:?}: worst difference {worst:.2} code values");
        assert!(worst <= 1.0 + 1e-3, "{tonemap:?}: {worst} code values");
    }
}

/// Supersampling (Frame::supersample): a 2× supersampled 48² frame is the 96² frame of the
/// same camera with each 2×2 block averaged, in the linear readback (the means taken
/// here in f64; the f32 results may differ by their last bit) and in the tone-mapped
/// output, whose pass (post.wgsl `fs_post`) averages the rendered texels itself (±1
/// code value of the CPU curve applied to the linear means, as
/// `output_pass_matches_the_tone_curves`).
#[test]
fn supersampling_averages_the_rendered_pixels() {
    let Some(gpu) = gpu() else { return };
    let env = small_env(&bundled_env(LatLongRows::Centre));
    let objects = four_spheres();
    let (w, k) = (48usize, 2usize);
    let large = ortho(w * k, w * k);
    let small = ortho(w, w);
    let mut r = Renderer::new(&gpu, &objects, &large, env, &[], 1).unwrap();
    let full = r.render_linear(&gpu, &frame_of(large)).unwrap();
    let mut view = frame_of(small);
    view.settings.supersample = k as u32;
    let linear = r.render_linear(&gpu, &view).unwrap();
    let ldr = r.render_srgb8(&gpu, &view).unwrap();
    assert_eq!(linear.len(), w * w);
    assert_eq!(ldr.len(), 3 * w * w);
    let (mut worst, mut worst_ldr) = (0.0f64, 0.0f32);
    for y in 0..w {
        for x in 0..w {
            let mut mean = [0f64; 3];
            for (dy, dx) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                let p = full[(k * y + dy) * k * w + k * x + dx];
                for c in 0..3 {
                    mean[c] += p[c] as f64 / 4.0;
                }
            }
            let got = linear[y * w + x];
            for c in 0..3 {
                let d = (got[c] as f64 - mean[c]).abs() / mean[c].abs().max(1e-3);
                worst = worst.max(d);
                let t = aces(mean[c].max(0.0) as f32);
                worst_ldr = worst_ldr.max((srgb8(t) - ldr[3 * (y * w + x) + c] as f32).abs());
            }
        }
    }
    eprintln!("supersampled: worst {worst:.2e} relative, {worst_ldr:.2} code values");
    assert!(worst <= 1e-6, "linear readback: {worst:.2e} relative");
    assert!(
        worst_ldr <= 1.0 + 1e-3,
        "tone-mapped output: {worst_ldr} code values"
    );
    // The supersampled frame differs from the plain one (at the spheres' edges).
    let plain = r.render_linear(&gpu, &frame_of(small)).unwrap();
    let differ = plain.iter().zip(&linear).filter(|(a, b)| a != b).count();
    assert!(
        differ > w,
        "{differ} pixels differ from the frame without supersampling"
    );
}

/// The tilted planar quad of the mesh agreement tests, in its frame (normal n, in-plane axes
/// a and b), half width 0.9: corner normals n + lean·(s a + t b) (a dome's, leaning
/// outwards), times `sign` (−1: seen from behind); a paper material; per vertex the
/// shadowed order-2 transfer of a partly occluded vertex and a self radiance.
struct DomeQuad {
    n: glam::Vec3,
    a: glam::Vec3,
    b: glam::Vec3,
    normals: Vec<glam::Vec3>,
}

/// The quad's corners in (a, b) units and its two triangles.
const QUAD_UV: [(f32, f32); 4] = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
const QUAD_TRIS: [[usize; 3]; 2] = [[0, 1, 2], [0, 2, 3]];
/// A transfer of a partly occluded vertex: visibility-weighted cosine, order 2.
const QUAD_TRANSFER: [f32; 9] = [0.62, 0.28, 0.41, 0.17, 0.06, -0.09, 0.05, 0.11, -0.04];

impl DomeQuad {
    fn new(sign: f32, lean: f32) -> DomeQuad {
        use glam::Vec3;
        let n = Vec3::new(0.3, 0.45, 0.84).normalize();
        let a = n.cross(Vec3::Y).normalize();
        let b = n.cross(a);
        let normals = QUAD_UV
            .iter()
            .map(|&(s, t)| (sign * (n + lean * (s * a + t * b))).normalize())
            .collect();
        DomeQuad { n, a, b, normals }
    }

    fn corner(&self, i: usize) -> glam::Vec3 {
        let (s, t) = QUAD_UV[i];
        0.9 * s * self.a + 0.9 * t * self.b
    }

    fn objects(&self) -> Vec<glint_scene::scene::Object> {
        use glint_scene::scene::{Object, Shape};
        let mesh = glint_scene::mesh::Mesh {
            positions: (0..4).map(|i| self.corner(i).to_array()).collect(),
            normals: self.normals.iter().map(|v| v.to_array()).collect(),
            indices: QUAD_TRIS.iter().map(|t| t.map(|i| i as u32)).collect(),
            ..Default::default()
        };
        vec![Object {
            shape: Shape::Mesh {
                mesh: std::sync::Arc::new(mesh),
            },
            material: Material::Paper {
                kd: [0.5, 0.35, 0.2],
                ks: 0.6,
                // Above SELF_RAY_MAX_M: the SH occlusion (the planar quad would see none
                // of its own reflection rays hit; prt_mesh_reflection_rays_agree).
                m: 0.16,
                f0: [0.9, 0.7, 0.5],
                model: Distribution::Beckmann,
            },
            gltf: None,
        }]
    }

    fn transfers() -> Vec<Option<glint_scene::prt::Transfer>> {
        vec![Some(glint_scene::prt::Transfer {
            order: 2,
            mode: glint_scene::prt::Mode::Shadowed,
            vertices: 4,
            data: QUAD_TRANSFER.repeat(4),
            bounce: Some(glint_scene::prt::Bounce {
                rays: 1,
                data: DomeQuad::bounce(),
            }),
        })]
    }

    /// A coloured bounce transfer for the four vertices (9 coefficients × RGB each),
    /// different per vertex and channel, its band-0 term a few tenths of the transfer's.
    fn bounce() -> Vec<f32> {
        (0..4 * 27)
            .map(|i| {
                let band0 = (i % 27) < 3;
                (if band0 { 0.4 } else { 0.05 }) * (1.0 + 0.5 * (i as f32 * 1.37).sin())
            })
            .collect()
    }

    /// A self radiance for each vertex: 9 coefficients × RGB, positive at the lobe.
    fn self_radiance() -> Vec<f32> {
        (0..27)
            .map(|i| 0.15 + 0.1 * (i as f32 * 0.71).sin())
            .collect()
    }

    fn bind_self_radiance(r: &mut Renderer) {
        r.set_self_radiance(&[Some(glint_scene::prt::SelfRadiance {
            order: 2,
            vertices: 4,
            data: DomeQuad::self_radiance().repeat(4),
        })])
        .unwrap();
    }

    /// A diffuse sphere behind the camera, about the quad's mirror direction of the view,
    /// that part of the quad's reflection rays between objects hit (render/scene_rays.wgsl:
    /// the hit's share of the lobe from the PRT visibility, `scene_hit_share`), with no
    /// transfer of its own.
    fn reflected_sphere(&self) -> glint_scene::scene::Object {
        let r = glam::Vec3::new(0.0, 0.0, -1.0).reflect(self.n);
        // Far and large: 36° across from the quad, clear of the camera's view.
        let c = 30.0 * r + glam::Vec3::new(0.0, 0.0, 2.0);
        sphere(
            c.as_dvec3().to_array(),
            18.0,
            Material::Diffuse {
                albedo: [0.7, 0.3, 0.2],
            },
        )
    }

    /// The tests' view: PRT, specular occlusion, a rotated map, ambient, a point light
    /// close to the quad (so that every pixel's shading differs), and with FIS (`fis`
    /// samples) a disc light, so that the footprint's normals are sampled by the FIS
    /// samples and by the light's taps.
    fn view(&self, camera: glint_scene::camera::Camera, fis: u32) -> Frame {
        let mut view = frame_of(camera);
        view.settings.prt = true;
        view.settings.specular_occlusion = true;
        view.env_rotation_deg = 30.0;
        view.ambient = [0.05, 0.05, 0.05];
        view.lights = vec![PointLight::new(
            (0.8 * self.n + 0.3 * self.a).as_dvec3(),
            [2.0, 1.8, 1.5],
        )];
        view.settings.specular = Specular::from_samples(fis);
        if fis > 0 {
            view.distant_lights = vec![glint_core::lights::DistantLight {
                direction: (self.n + 0.2 * self.b).normalize().as_dvec3().to_array(),
                angular_radius: 0.02,
                radiance: [400.0, 380.0, 350.0],
                specular_in_map: false,
                shape_error: 0.0,
            }];
            view.settings.shadows = false;
        }
        view
    }

    /// The plane hit of the camera ray through pixel coordinates (x, y) (pixel centres at
    /// +0.5), and its (a, b) coordinates in corner units.
    fn hit(&self, shader: &Shader, x: f32, y: f32) -> (glam::Vec3, f32, f32) {
        let ray = shader.camera_ray(x, y);
        let s = -ray.o.dot(self.n) / ray.d.dot(self.n);
        let p = ray.o + s * ray.d;
        (p, p.dot(self.a) / 0.9, p.dot(self.b) / 0.9)
    }

    /// Barycentrics of (u, v) in triangle `tri` (extrapolated outside it).
    fn bary(tri: &[usize; 3], u: f32, v: f32) -> [f32; 3] {
        let [p0, p1, p2] = tri.map(|i| QUAD_UV[i]);
        let det = (p1.0 - p0.0) * (p2.1 - p0.1) - (p2.0 - p0.0) * (p1.1 - p0.1);
        let w1 = ((u - p0.0) * (p2.1 - p0.1) - (p2.0 - p0.0) * (v - p0.1)) / det;
        let w2 = ((p1.0 - p0.0) * (v - p0.1) - (u - p0.0) * (p1.1 - p0.1)) / det;
        [1.0 - w1 - w2, w1, w2]
    }

    /// The interpolated (unnormalized) vertex normal at (u, v) of triangle `tri`.
    fn lerp_normal(&self, tri: &[usize; 3], u: f32, v: f32) -> glam::Vec3 {
        let w = DomeQuad::bary(tri, u, v);
        (0..3).map(|k| w[k] * self.normals[tri[k]]).sum()
    }

    /// The triangle of (u, v).
    fn triangle(u: f32, v: f32) -> &'static [usize; 3] {
        if v <= u {
            &QUAD_TRIS[0]
        } else {
            &QUAD_TRIS[1]
        }
    }

    /// Two pixels (screen space) in (a, b) units, for an image `w` pixels wide: pixels
    /// closer than that to an edge or to the diagonal are the rasterizer's.
    fn margin(&self, shader: &Shader, w: usize) -> f32 {
        let pixel = 2.4 / w as f32; // orthographic half width 1.2
        2.0 * pixel / 0.9 / self.n.dot(-shader.camera_ray(0.5, 0.5).d).max(0.1)
    }

    fn inside(&self, u: f32, v: f32, margin: f32) -> bool {
        u.abs() <= 1.0 - margin && v.abs() <= 1.0 - margin && (u - v).abs() >= margin
    }

    /// The pixels of a `w`×`h` image the tests compare (away from the edges and the
    /// diagonal: [`DomeQuad::margin`]), each with its triangle and the fragment the
    /// rasterizer gives its centre: the plane hit, the interpolated normal and vertex
    /// outputs (`vertex`, per corner), and `dpdxFine`/`dpdyFine` of the normalized normal —
    /// the odd pixel's minus the even one's in the 2×2 quad, extrapolated in the same
    /// triangle as the helper pixels are — times `derivative_scale`.
    fn fragments(
        &self,
        shader: &Shader,
        (w, h): (usize, usize),
        vertex: &[MeshVertex],
        derivative_scale: f32,
    ) -> Vec<QuadPixel> {
        let unit = |v: glam::Vec3| v / v.length();
        let margin = self.margin(shader, w);
        let mut out = vec![];
        for y in 0..h {
            for x in 0..w {
                let (p, u, v) = self.hit(shader, x as f32 + 0.5, y as f32 + 0.5);
                if !self.inside(u, v, margin) {
                    continue;
                }
                let tri = DomeQuad::triangle(u, v);
                let at = |px: usize, py: usize| {
                    let (_, u, v) = self.hit(shader, px as f32 + 0.5, py as f32 + 0.5);
                    unit(self.lerp_normal(tri, u, v))
                };
                let frag = MeshFragment {
                    world: p,
                    normal: self.lerp_normal(tri, u, v),
                    vertex: MeshVertex::blend(tri.map(|k| vertex[k]), DomeQuad::bary(tri, u, v)),
                    dndx: (at(x | 1, y) - at(x & !1, y)) * derivative_scale,
                    dndy: (at(x, y | 1) - at(x, y & !1)) * derivative_scale,
                    ng: self.n,
                };
                out.push(QuadPixel { x, y, tri, frag });
            }
        }
        out
    }

    /// The fragments of pixel `px`'s four samples at the standard 4× positions (which
    /// llvmpipe uses on Vulkan and OpenGL alike): the normal and vertex outputs at the
    /// sample, the position and the derivatives at the pixel's centre.
    fn sample_fragments(
        &self,
        shader: &Shader,
        px: &QuadPixel,
        vertex: &[MeshVertex],
    ) -> [MeshFragment; 4] {
        const SAMPLES: [(f32, f32); 4] = [
            (0.375, 0.125),
            (0.875, 0.375),
            (0.125, 0.625),
            (0.625, 0.875),
        ];
        SAMPLES.map(|(sx, sy)| {
            let (_, su, sv) = self.hit(shader, px.x as f32 + sx, px.y as f32 + sy);
            MeshFragment {
                normal: self.lerp_normal(px.tri, su, sv),
                vertex: MeshVertex::blend(
                    px.tri.map(|k| vertex[k]),
                    DomeQuad::bary(px.tri, su, sv),
                ),
                ..px.frag
            }
        })
    }
}

/// A compared pixel of the dome quad: its column, row, triangle and centre fragment.
struct QuadPixel {
    x: usize,
    y: usize,
    tri: &'static [usize; 3],
    frag: MeshFragment,
}

/// A mesh with a PRT transfer, specular occlusion and specular antialiasing (render/mesh.wgsl
/// `vs_mesh` and `fs_mesh`): a planar quad tilted towards the orthographic camera whose
/// corner normals lean outwards (a dome's), so that the interpolated normal changes from
/// pixel to pixel and the footprint widens the lobe. The port interpolates the corners'
/// normals and vertex outputs with the pixel's barycentrics in its triangle (linear under
/// an orthographic camera) and takes `dpdxFine`/`dpdyFine` as the differences of the
/// normalized normal across the 2×2 quad, extrapolated in the same triangle as the
/// rasterizer's helper pixels are. Pixels within two of the quad's edges or of its
/// diagonal are left out (coverage there is the rasterizer's); the rest must agree like
/// the spheres. Seen from the front (the transfer side: PRT diffuse and the occluded
/// specular share) and from behind (two-sided: the flipped normal, visibility 1). A
/// point light near the quad makes every pixel differ.
#[test]
fn prt_mesh_with_specular_occlusion_agrees() {
    use glam::Vec3;
    let Some(gpu) = gpu() else { return };
    let map = bundled_env(LatLongRows::Poles);
    let env = small_env_order(&map, 2);
    let t = QUAD_TRANSFER;
    let self_rad = DomeQuad::self_radiance();
    let bounce = DomeQuad::bounce();
    for (label, normal_sign, with_self, fis, with_sphere) in [
        ("front", 1.0f32, false, 0u32, false),
        ("front, self radiance", 1.0, true, 0, false),
        ("behind", -1.0, true, 0, false),
        (
            "front, self radiance, FIS 16, disc lights",
            1.0,
            true,
            16,
            false,
        ),
        ("front, a sphere in its reflections", 1.0, true, 0, true),
    ] {
        let quad = DomeQuad::new(normal_sign, 0.9);
        let (w, h) = (48usize, 48usize);
        let camera = ortho(w, h);
        let mut objects = quad.objects();
        let mut transfers = DomeQuad::transfers();
        if with_sphere {
            objects.push(quad.reflected_sphere());
            transfers.push(None);
        }
        let mut r = Renderer::new(&gpu, &objects, &camera, env.clone(), &transfers, 1).unwrap();
        if with_self {
            DomeQuad::bind_self_radiance(&mut r);
        }
        let view = quad.view(camera, fis);
        let gpu_img = r.render_linear(&gpu, &view).unwrap();
        let g = r.last_globals.unwrap();
        let tex = Textures::new(r.environment());
        let shader = Shader {
            g: &g,
            tex: &tex,
            scene: r.scene_bvh(),
        };
        let obj = &r.object_blocks()[0];
        assert_eq!(obj.has_prt, 1);
        assert_eq!(obj.self_offset > 0, with_self);
        assert!(
            obj.bounce_offset > 0,
            "the renderer binds the bounce transfer"
        );
        let vertex: Vec<MeshVertex> = (0..4)
            .map(|i| {
                shader.mesh_vertex(
                    obj,
                    quad.corner(i),
                    quad.normals[i],
                    &t,
                    Some(&bounce[i * 27..(i + 1) * 27]),
                    Some(&self_rad),
                )
            })
            .collect();
        if normal_sign > 0.0 {
            assert!(
                vertex
                    .iter()
                    .all(|v| v.spec_vis > 0.05 && v.spec_vis < 0.95),
                "the occlusion is exercised: {vertex:?}"
            );
            assert_eq!(
                vertex.iter().any(|v| v.self_lit.min_element() > 0.01),
                with_self,
                "the self radiance is read only where bound: {vertex:?}"
            );
        }
        let (mut compared, mut bad, mut worst, mut widened) = (0, 0, 0.0f64, 0.0f64);
        let (mut self_share, mut reflecting) = (0.0f64, 0usize);
        let tol = tolerance(&r, &gpu, false);
        let no_scene = Shader {
            scene: None,
            ..shader
        };
        for px in quad.fragments(&shader, (w, h), &vertex, 1.0) {
            let frag = px.frag;
            let want = shader.mesh_fragment(obj, &frag, None);
            let env_only = no_scene.mesh_fragment(obj, &frag, None);
            if ((want - env_only).length() / want.length()) as f64 > 10.0 * tol {
                reflecting += 1;
            }
            let flat = MeshFragment {
                dndx: Vec3::ZERO,
                dndy: Vec3::ZERO,
                ..frag
            };
            let flat = shader.mesh_fragment(obj, &flat, None);
            widened = widened.max(((want - flat).length() / flat.length()) as f64);
            let unlit = MeshFragment {
                vertex: MeshVertex {
                    self_lit: Vec3::ZERO,
                    ..frag.vertex
                },
                ..frag
            };
            let without = shader.mesh_fragment(obj, &unlit, None);
            self_share = self_share.max(((want - without).length() / want.length()) as f64);
            let got = gpu_img[px.y * w + px.x];
            compared += 1;
            bad += channels_beyond(got, want.to_array(), tol, &mut worst);
        }
        assert!(
            widened > 5.0 * tol,
            "{label}: the footprint changes the shading by {widened:.2e} only"
        );
        if with_self && normal_sign > 0.0 {
            assert!(
                self_share > 10.0 * tol,
                "{label}: the self radiance changes the shading by {self_share:.2e} only"
            );
        }
        check_reflecting(label, with_sphere, reflecting, compared);
        eprintln!("PRT mesh ({label}): {compared} pixels, {reflecting} reflecting another object, worst relative difference {worst:.3e}, {bad} beyond {tol:.1e}");
        assert!(compared > 600, "{label}: {compared} pixels compared");
        assert_eq!(bad, 0, "{label}: GPU and CPU mesh shading differ");
    }
}

/// With the sphere of [`DomeQuad::reflected_sphere`], part of the quad's pixels (and not
/// all) reflect it: `reflecting` of `compared` changed by it; without, none.
fn check_reflecting(label: &str, with_sphere: bool, reflecting: usize, compared: usize) {
    if with_sphere {
        assert!(
            reflecting > 50 && reflecting + 100 < compared,
            "{label}: {reflecting} of {compared} pixels reflect the sphere"
        );
    } else {
        assert_eq!(reflecting, 0, "{label}: a scene ray without another object");
    }
}

/// The adapter and the bundled map's order-2 environment of the per-sample shading tests;
/// None (skipped, with a message) where the adapter cannot shade per sample.
fn sample_shading_gpu() -> Option<(glint_gpu::Gpu, glint_gpu::environment::BakedEnvironment)> {
    let gpu = gpu()?;
    if !gpu.sample_shading_supported() {
        eprintln!("skipped: the adapter cannot shade per sample");
        return None;
    }
    let map = bundled_env(LatLongRows::Poles);
    let env = small_env_order(&map, 2);
    Some((gpu, env))
}

/// Per-sample shading (Frame::sample_shading; render/mesh.wgsl `vs_mesh_per_sample`,
/// `fs_mesh_per_sample`) at 4× MSAA: the dome-normal quad of
/// `prt_mesh_with_specular_occlusion_agrees` with its self radiance, FIS 16 and a disc
/// light. The port shades each of the pixel's four samples (the standard 4× positions,
/// which llvmpipe uses on Vulkan and OpenGL alike) with the normal and vertex outputs
/// interpolated at the sample, the position at the pixel's centre, and the centre
/// normal's differences scaled by 1/√4 as the footprint, and averages them like the
/// resolve. Pixels within two of the quad's edges or of its diagonal are left out. The
/// tolerance is the f16 one of `tolerance` (a multisampled target is Rgba16Float); and
/// per-sample shading must differ from per-pixel shading there.
#[test]
fn per_sample_mesh_shading_agrees() {
    use glam::Vec3;
    let Some((gpu, env)) = sample_shading_gpu() else {
        return;
    };
    let self_rad = DomeQuad::self_radiance();
    // Normals that lean out more steeply than the other test's, so that a pixel's
    // samples shade visibly differently.
    let quad = DomeQuad::new(1.0, 1.6);
    let (w, h) = (40usize, 40usize);
    let camera = ortho(w, h);
    let objects = quad.objects();
    let transfers = DomeQuad::transfers();
    let mut r = Renderer::new(&gpu, &objects, &camera, env, &transfers, 4).unwrap();
    DomeQuad::bind_self_radiance(&mut r);
    let mut view = quad.view(camera, 16);
    view.settings.msaa = 4;
    view.settings.sample_shading = true;
    let gpu_img = r.render_linear(&gpu, &view).unwrap();
    let g = r.last_globals.unwrap();
    assert_ne!(g.flags & glint_gpu::uniforms::FLAG_SAMPLE_SHADING, 0);
    let tex = Textures::new(r.environment());
    let shader = Shader {
        g: &g,
        tex: &tex,
        scene: r.scene_bvh(),
    };
    let obj = &r.object_blocks()[0];
    let vertex: Vec<MeshVertex> = (0..4)
        .map(|i| {
            shader.mesh_vertex(
                obj,
                quad.corner(i),
                quad.normals[i],
                &QUAD_TRANSFER,
                Some(&DomeQuad::bounce()[i * 27..(i + 1) * 27]),
                Some(&self_rad),
            )
        })
        .collect();
    let tol = tolerance(&r, &gpu, false);
    let (mut compared, mut bad, mut worst, mut per_sample_gain) = (0, 0, 0.0f64, 0.0f64);
    // The centre normal's differences scaled by 1/√4 as each sample's footprint.
    for px in quad.fragments(&shader, (w, h), &vertex, 0.5) {
        let mean: Vec3 = quad
            .sample_fragments(&shader, &px, &vertex)
            .iter()
            .map(|f| shader.mesh_fragment(obj, f, None) / 4.0)
            .sum();
        let per_pixel = MeshFragment {
            dndx: px.frag.dndx * 2.0,
            dndy: px.frag.dndy * 2.0,
            ..px.frag
        };
        let per_pixel = shader.mesh_fragment(obj, &per_pixel, None);
        per_sample_gain = per_sample_gain.max(((mean - per_pixel).length() / mean.length()) as f64);
        compared += 1;
        bad += channels_beyond(gpu_img[px.y * w + px.x], mean.to_array(), tol, &mut worst);
    }
    eprintln!("per-sample mesh shading: {compared} pixels, worst relative difference {worst:.3e}, {bad} beyond {tol:.1e}; per pixel differs by up to {per_sample_gain:.2e}");
    assert!(compared > 300, "{compared} pixels compared");
    assert!(
        per_sample_gain > 5.0 * tol,
        "per-sample shading differs from per-pixel by {per_sample_gain:.2e} only"
    );
    assert_eq!(bad, 0, "GPU and CPU per-sample mesh shading differ");
}

/// Ray-traced self reflections (render/self_rays.wgsl `trace_mesh`, `self_hit_radiance`; the port's
/// `mesh_bvh::Bvh::trace` and `Shader::self_hit_radiance`): a polished (m = 0.06 ≤
/// SELF_RAY_MAX_M) V of two quads at 90° opening towards the orthographic camera, so that
/// a reflection off one face hits the other; vertex normals lean outwards so that the
/// footprint's taps differ, FIS and a disc light on, the transfer of a partly occluded
/// vertex. The port finds each pixel's triangle with the same BVH and interpolates the
/// vertex normals and outputs (linear under an orthographic camera), `dpdxFine`/`dpdyFine`
/// as in `prt_mesh_with_specular_occlusion_agrees`; pixels within two of a triangle edge
/// are left out. GPU and port must agree like the spheres, and the rays must change the
/// shading (against the port without them).
#[test]
fn prt_mesh_reflection_rays_agree() {
    use glam::Vec3;
    use glint_gpu::mesh_bvh::Bvh;
    use glint_gpu::shade::ObjectRays;
    use glint_scene::mesh::Mesh;
    use glint_scene::prt::{Mode, Transfer};
    use glint_scene::scene::{Object, Shape};
    use std::sync::Arc;
    let Some(gpu) = gpu() else { return };
    let map = bundled_env(LatLongRows::Poles);
    let env = small_env_order(&map, 2);
    // The V: faces x = −z/2 (left) and x = z/2 (right) for z in [0, 2], y in [−0.9, 0.9],
    // 53° apart, so the view's reflection off one face runs into the other.
    let positions: Vec<Vec3> = [
        (-1.0, -0.9, 2.0),
        (0.0, -0.9, 0.0),
        (0.0, 0.9, 0.0),
        (-1.0, 0.9, 2.0),
        (1.0, -0.9, 2.0),
        (1.0, 0.9, 2.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z))
    .collect();
    let face_l = Vec3::new(1.0, 0.0, 0.5).normalize();
    let face_r = Vec3::new(-1.0, 0.0, 0.5).normalize();
    // Vertex normals bent along y, so that the hit triangles are curved (κ ≠ 0).
    let normals: Vec<Vec3> = [
        (face_l, -1.0f32),
        ((face_l + face_r).normalize(), -1.0),
        ((face_l + face_r).normalize(), 1.0),
        (face_l, 1.0),
        (face_r, -1.0),
        (face_r, 1.0),
    ]
    .iter()
    .map(|&(f, s)| (f + 0.25 * s * Vec3::Y).normalize())
    .collect();
    let tris = [[0u32, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]];
    let mesh = Mesh {
        positions: positions.iter().map(|v| v.to_array()).collect(),
        normals: normals.iter().map(|v| v.to_array()).collect(),
        indices: tris.to_vec(),
        ..Default::default()
    };
    let objects = vec![Object {
        shape: Shape::Mesh {
            mesh: Arc::new(mesh.clone()),
        },
        material: Material::Paper {
            kd: [0.5, 0.35, 0.2],
            ks: 0.8,
            m: 0.06,
            f0: [0.9, 0.7, 0.5],
            model: Distribution::Beckmann,
        },
        gltf: None,
    }];
    let t = [0.62f32, 0.28, 0.41, 0.17, 0.06, -0.09, 0.05, 0.11, -0.04];
    let transfer = t.repeat(positions.len());
    // A bounce per vertex, so that the hits' diffuse reads it too (self_hit_radiance).
    let bounce: Vec<f32> = (0..positions.len() * 27)
        .map(|i| 0.1 + 0.05 * (i as f32 * 0.37).sin())
        .collect();
    let transfers = vec![Some(Transfer {
        order: 2,
        mode: Mode::Shadowed,
        vertices: positions.len(),
        data: transfer.clone(),
        bounce: Some(glint_scene::prt::Bounce {
            rays: 1,
            data: bounce.clone(),
        }),
    })];
    let (w, h) = (64usize, 64usize);
    let camera = ortho(w, h);
    let mut r = Renderer::new(&gpu, &objects, &camera, env, &transfers, 1).unwrap();
    let mut view = frame_of(camera);
    view.settings.prt = true;
    view.settings.specular_occlusion = true;
    view.env_rotation_deg = 30.0;
    view.ambient = [0.05, 0.05, 0.05];
    view.settings.specular = Specular::from_samples(16);
    view.distant_lights = vec![glint_core::lights::DistantLight {
        direction: [0.3, 0.8, 0.52],
        angular_radius: 0.05,
        radiance: [300.0, 280.0, 250.0],
        specular_in_map: false,
        shape_error: 0.0,
    }];
    view.settings.shadows = false;
    let gpu_img = r.render_linear(&gpu, &view).unwrap();
    let g = r.last_globals.unwrap();
    let tex = Textures::new(r.environment());
    let shader = Shader {
        g: &g,
        tex: &tex,
        scene: r.scene_bvh(),
    };
    let obj = &r.object_blocks()[0];
    assert!(obj.rays_offset > 0, "the renderer binds the mesh's BVH");
    let bvh = Bvh::build(&mesh);
    let rays = ObjectRays {
        transfer: &transfer,
        bounce: Some(&bounce),
        bvh: &bvh,
    };
    let vertex: Vec<MeshVertex> = (0..positions.len())
        .map(|i| {
            shader.mesh_vertex(
                obj,
                positions[i],
                normals[i],
                &t,
                Some(&bounce[i * 27..(i + 1) * 27]),
                None,
            )
        })
        .collect();
    // The camera ray of pixel (x, y) against the mesh: (triangle index, barycentrics).
    let pick = |x: f32, y: f32| {
        let ray = shader.camera_ray(x + 0.5, y + 0.5);
        bvh.trace(ray.o, ray.d, 0.0).map(|(_, b1, b2, k)| {
            let tri = bvh.triangle(k);
            let index = tris.iter().position(|t| *t == tri).unwrap();
            (index, [1.0 - b1 - b2, b1, b2])
        })
    };
    // Barycentrics of the camera ray of pixel (x, y) in triangle `k`'s plane (extrapolated).
    let bary_in = |k: usize, x: f32, y: f32| {
        let [a, b, c] = tris[k].map(|i| positions[i as usize]);
        let ray = shader.camera_ray(x + 0.5, y + 0.5);
        let nrm = (b - a).cross(c - a);
        let s = (a - ray.o).dot(nrm) / ray.d.dot(nrm);
        let p = ray.o + s * ray.d;
        let area = nrm.dot(nrm);
        let w1 = (p - a).cross(c - a).dot(nrm) / area;
        let w2 = (b - a).cross(p - a).dot(nrm) / area;
        (p, [1.0 - w1 - w2, w1, w2])
    };
    let normal_in = |k: usize, wts: [f32; 3]| {
        (0..3)
            .map(|j| wts[j] * normals[tris[k][j] as usize])
            .sum::<Vec3>()
    };
    let unit = |v: Vec3| v / v.length();
    let tol = tolerance(&r, &gpu, false);
    let (mut compared, mut bad, mut worst, mut ray_share) = (0, 0, 0.0f64, 0.0f64);
    let mut mirror_hits = 0usize;
    for y in 2..h - 2 {
        for x in 2..w - 2 {
            let Some((k, _)) = pick(x as f32, y as f32) else {
                continue;
            };
            // Two pixels inside the triangle's edges.
            let inside = (-2i32..=2).all(|dy| {
                (-2i32..=2).all(|dx| {
                    pick((x as i32 + dx) as f32, (y as i32 + dy) as f32).map(|h| h.0) == Some(k)
                })
            });
            if !inside {
                continue;
            }
            let (p, wts) = bary_in(k, x as f32, y as f32);
            let normal = normal_in(k, wts);
            let interp = MeshVertex::blend(tris[k].map(|i| vertex[i as usize]), wts);
            let at = |px: usize, py: usize| unit(normal_in(k, bary_in(k, px as f32, py as f32).1));
            let dndx = at(x | 1, y) - at(x & !1, y);
            let dndy = at(x, y | 1) - at(x, y & !1);
            let [a, b, c] = tris[k].map(|i| positions[i as usize]);
            let ng = (b - a).cross(c - a);
            let want = shader.mesh_fragment(
                obj,
                &MeshFragment {
                    world: p,
                    normal,
                    vertex: interp,
                    dndx,
                    dndy,
                    ng,
                },
                Some(&rays),
            );
            let without = shader.mesh_fragment(
                obj,
                &MeshFragment {
                    world: p,
                    normal,
                    vertex: interp,
                    dndx,
                    dndy,
                    ng,
                },
                None,
            );
            ray_share = ray_share.max(((want - without).length() / want.length()) as f64);
            let got = gpu_img[y * w + x];
            let ray = shader.camera_ray(x as f32 + 0.5, y as f32 + 0.5);
            let n = unit(normal);
            let r = ray.d - 2.0 * ray.d.dot(n) * n;
            mirror_hits += usize::from(bvh.trace(p + 1e-3 * r, r, 0.0).is_some());
            compared += 1;
            bad += channels_beyond(got, want.to_array(), tol, &mut worst);
        }
    }
    eprintln!(
        "reflection rays: {compared} pixels ({mirror_hits} whose mirror direction hits the mesh), worst relative difference {worst:.3e}, {bad} beyond {tol:.1e}; the rays change the shading by up to {ray_share:.2}"
    );
    assert!(compared > 800, "{compared} pixels compared");
    assert!(
        mirror_hits > compared / 4,
        "only {mirror_hits} of {compared} pixels reflect the mesh"
    );
    assert!(
        ray_share > 0.05,
        "the rays change the shading by {ray_share:.3} only"
    );
    assert_eq!(bad, 0, "GPU and CPU shading with reflection rays differ");
}

/// The dome quad with a glTF material bound through 1×1 textures (so every fragment
/// reads known texels): base colour, metallic-roughness, a tilting normal map with
/// tangents along the quad's `a` axis, occlusion and emission, each with a factor. The
/// sRGB textures (base colour, emissive) are white: llvmpipe decodes sRGB texels with an
/// approximation that differs from IEC 61966-2-1 by up to 4.3e-3 relative (measured with
/// codes 200, 120, 60 and 90, 60, 200: the whole frame's difference, against 4e-5 with
/// white), more than the shading's tolerance; the colour comes from the factors.
fn gltf_dome(
    quad: &DomeQuad,
) -> (
    Vec<glint_scene::scene::Object>,
    glint_gpu::shade::GltfTexels,
) {
    use glint_scene::material::{GltfMaterial, TextureSlot};
    use glint_scene::scene::{Object, Shape};
    use glint_scene::texture::{Encoding, Texture};
    use std::sync::Arc;
    let slot = |rgba: [u8; 4]| {
        Some(TextureSlot {
            texture: Arc::new(Texture::solid(rgba)),
            tex_coord: 0,
        })
    };
    let mut m = GltfMaterial::default_material();
    m.base_color_factor = [0.78, 0.47, 0.24, 1.0];
    m.base_color_texture = slot([255, 255, 255, 255]);
    m.metallic_factor = 0.6;
    m.roughness_factor = 0.7;
    m.metallic_roughness_texture = slot([0, 150, 120, 255]);
    m.normal_texture = slot([160, 110, 230, 255]);
    m.normal_scale = 0.8;
    m.occlusion_texture = slot([210, 0, 0, 255]);
    m.occlusion_strength = 0.7;
    m.emissive_factor = [0.3, 0.2, 0.1];
    m.emissive_texture = slot([255, 255, 255, 255]);
    m.double_sided = true;
    let texel = |s: &Option<TextureSlot>, e| {
        glam::Vec4::from(s.as_ref().unwrap().texture.sample([0.5, 0.5], e))
    };
    let texels = glint_gpu::shade::GltfTexels {
        base_color: texel(&m.base_color_texture, Encoding::Srgb),
        metal_rough: texel(&m.metallic_roughness_texture, Encoding::Linear),
        normal: texel(&m.normal_texture, Encoding::Linear),
        occlusion: texel(&m.occlusion_texture, Encoding::Linear),
        emissive: texel(&m.emissive_texture, Encoding::Srgb),
    };
    let base = quad.objects().remove(0);
    let Shape::Mesh { mesh } = &base.shape else {
        unreachable!()
    };
    let mut mesh = (**mesh).clone();
    mesh.uv0 = vec![[0.5, 0.5]; 4];
    mesh.tangents = vec![[quad.a.x, quad.a.y, quad.a.z, 1.0]; 4];
    let m = Arc::new(m);
    let object = Object {
        shape: Shape::Mesh {
            mesh: Arc::new(mesh),
        },
        material: m.factors(),
        gltf: Some(m),
    };
    (vec![object], texels)
}

/// glTF fragments (render/gltf.wgsl `fs_mesh_gltf`, shade/gltf.rs): the dome quad of
/// `prt_mesh_with_specular_occlusion_agrees` with a textured glTF material, PRT, specular
/// occlusion, specular antialiasing, a point light and (with FIS) a disc light, seen from
/// the front and from behind; the port gets the texels the 1×1 textures hold and the
/// interpolated tangent. Same pixels and tolerance as the paper-material quad.
#[test]
fn gltf_mesh_fragments_agree() {
    use glint_gpu::shade::GltfAttributes;
    let Some(gpu) = gpu() else { return };
    let map = bundled_env(LatLongRows::Poles);
    let env = small_env_order(&map, 2);
    let t = QUAD_TRANSFER;
    for (label, normal_sign, fis, with_sphere) in [
        ("front", 1.0f32, 0u32, false),
        ("behind", -1.0, 0, false),
        ("front, FIS 16, disc lights", 1.0, 16, false),
        ("front, a sphere in its reflections", 1.0, 0, true),
    ] {
        let quad = DomeQuad::new(normal_sign, 0.9);
        let (w, h) = (48usize, 48usize);
        let camera = ortho(w, h);
        let (mut objects, texels) = gltf_dome(&quad);
        let mut transfers = DomeQuad::transfers();
        if with_sphere {
            objects.push(quad.reflected_sphere());
            transfers.push(None);
        }
        let mut r = Renderer::new(&gpu, &objects, &camera, env.clone(), &transfers, 1).unwrap();
        let mut view = quad.view(camera, fis);
        // The point light as a spot (KHR_lights_punctual's cone and range) whose falloff
        // crosses the quad.
        view.lights[0].spot = Some(glint_core::brdf::shading::Spot {
            direction: -(0.8 * quad.n + 0.6 * quad.a).normalize().as_dvec3(),
            inner_cone: 0.2,
            outer_cone: 0.9,
        });
        view.lights[0].range = Some(2.5);
        let gpu_img = r.render_linear(&gpu, &view).unwrap();
        let g = r.last_globals.unwrap();
        let tex = Textures::new(r.environment());
        let shader = Shader {
            g: &g,
            tex: &tex,
            scene: r.scene_bvh(),
        };
        let obj = &r.object_blocks()[0];
        assert_eq!((obj.has_prt, obj.gltf_mode[2], obj.gltf_mode[3]), (1, 1, 1));
        let vertex: Vec<MeshVertex> = (0..4)
            .map(|i| {
                shader.mesh_vertex(
                    obj,
                    quad.corner(i),
                    quad.normals[i],
                    &t,
                    Some(&DomeQuad::bounce()[i * 27..(i + 1) * 27]),
                    None,
                )
            })
            .collect();
        let attributes = GltfAttributes {
            tangent: quad.a.extend(1.0),
            color: glam::Vec4::ONE,
        };
        let (mut compared, mut bad, mut worst, mut mapped) = (0, 0, 0.0f64, 0.0f64);
        let mut reflecting = 0usize;
        let tol = tolerance(&r, &gpu, false);
        let no_scene = Shader {
            scene: None,
            ..shader
        };
        for px in quad.fragments(&shader, (w, h), &vertex, 1.0) {
            let want = shader
                .gltf_fragment(obj, &px.frag, &attributes, &texels)
                .expect("opaque");
            let env_only = no_scene
                .gltf_fragment(obj, &px.frag, &attributes, &texels)
                .unwrap();
            if ((want - env_only).length() / want.length()) as f64 > 10.0 * tol {
                reflecting += 1;
            }
            let flat = glint_gpu::shade::GltfTexels {
                normal: glam::Vec4::new(0.5, 0.5, 1.0, 1.0),
                ..texels
            };
            let unmapped = shader
                .gltf_fragment(obj, &px.frag, &attributes, &flat)
                .unwrap();
            mapped = mapped.max(((want - unmapped).length() / want.length()) as f64);
            let got = gpu_img[px.y * w + px.x];
            compared += 1;
            bad += channels_beyond(got, want.truncate().to_array(), tol, &mut worst);
        }
        assert!(
            mapped > 10.0 * tol,
            "{label}: the normal map changes the shading by {mapped:.2e} only"
        );
        check_reflecting(label, with_sphere, reflecting, compared);
        eprintln!("glTF mesh ({label}): {compared} pixels, {reflecting} reflecting another object, worst relative difference {worst:.3e}, {bad} beyond {tol:.1e}");
        assert!(compared > 600, "{label}: {compared} pixels compared");
        if fis > 0 {
            // The disc lights' LTC edge sums cancel in f32 (render/ltc.wgsl): a few
            // channels differ in the last bits times that (measured 3 of 2106, worst 3.9e-3).
            assert!(
                (bad as f64) <= LTC_OUTLIER_SHARE * (3 * compared) as f64 && worst <= LTC_OUTLIER,
                "{label}: GPU and CPU glTF shading differ ({bad} channels, worst {worst:.2e})"
            );
        } else {
            assert_eq!(bad, 0, "{label}: GPU and CPU glTF shading differ");
        }
    }
}

/// Share of the channels lit by disc lights that may exceed the tolerance, each by at most
/// [`LTC_OUTLIER`] (gltf_mesh_fragments_agree).
const LTC_OUTLIER_SHARE: f64 = 0.01;
/// See [`LTC_OUTLIER_SHARE`].
const LTC_OUTLIER: f64 = 1e-2;

/// glTF fragments shaded per sample (render/gltf.wgsl `fs_mesh_gltf_per_sample`) at 4× MSAA:
/// the textured, normal-mapped dome quad of `gltf_mesh_fragments_agree` with normals leaning
/// as in `per_sample_mesh_shading_agrees`, FIS 16 and a disc light; the port shades each of
/// the four standard sample positions with `gltf_fragment` (normal and transfer at the
/// sample, position at the centre, the centre normal's differences scaled by 1/√4) and
/// averages them like the resolve.
#[test]
fn per_sample_gltf_shading_agrees() {
    use glam::Vec3;
    use glint_gpu::shade::GltfAttributes;
    let Some((gpu, env)) = sample_shading_gpu() else {
        return;
    };
    let quad = DomeQuad::new(1.0, 1.6);
    let (w, h) = (40usize, 40usize);
    let camera = ortho(w, h);
    let (objects, texels) = gltf_dome(&quad);
    let transfers = DomeQuad::transfers();
    let mut r = Renderer::new(&gpu, &objects, &camera, env, &transfers, 4).unwrap();
    let mut view = quad.view(camera, 16);
    view.settings.msaa = 4;
    view.settings.sample_shading = true;
    let gpu_img = r.render_linear(&gpu, &view).unwrap();
    let g = r.last_globals.unwrap();
    let tex = Textures::new(r.environment());
    let shader = Shader {
        g: &g,
        tex: &tex,
        scene: r.scene_bvh(),
    };
    let obj = &r.object_blocks()[0];
    let vertex: Vec<MeshVertex> = (0..4)
        .map(|i| {
            shader.mesh_vertex(
                obj,
                quad.corner(i),
                quad.normals[i],
                &QUAD_TRANSFER,
                Some(&DomeQuad::bounce()[i * 27..(i + 1) * 27]),
                None,
            )
        })
        .collect();
    let attributes = GltfAttributes {
        tangent: quad.a.extend(1.0),
        color: glam::Vec4::ONE,
    };
    let tol = tolerance(&r, &gpu, false);
    let (mut compared, mut bad, mut worst) = (0, 0, 0.0f64);
    for px in quad.fragments(&shader, (w, h), &vertex, 0.5) {
        let mean: Vec3 = quad
            .sample_fragments(&shader, &px, &vertex)
            .iter()
            .map(|f| {
                shader
                    .gltf_fragment(obj, f, &attributes, &texels)
                    .unwrap()
                    .truncate()
                    / 4.0
            })
            .sum();
        compared += 1;
        bad += channels_beyond(gpu_img[px.y * w + px.x], mean.to_array(), tol, &mut worst);
    }
    eprintln!("per-sample glTF shading: {compared} pixels, worst relative difference {worst:.3e}, {bad} beyond {tol:.1e}");
    assert!(compared > 300, "{compared} pixels compared");
    assert_eq!(bad, 0, "GPU and CPU per-sample glTF shading differ");
}

/// Analytic spheres with a PRT transfer on their grid of normals (and a coloured bounce):
/// render/sphere.wgsl's `sphere_grid_transfer` against its port, the diffuse and paper
/// spheres reading a transfer that changes from grid point to grid point, so that the
/// bilinear blend is exercised (and the rays between objects read the grid spheres' blocks).
#[test]
fn spheres_with_grid_transfers_agree() {
    use glint_scene::prt::{Bounce, Mode, Transfer, SPHERE_GRID_POINTS};
    let Some(gpu) = gpu() else { return };
    let map = bundled_env(LatLongRows::Poles);
    let env = small_env_order(&map, 2);
    let camera = perspective(160, 120);
    let objects = four_spheres();
    let grid = |seed: f32| -> (Vec<f32>, Vec<f32>) {
        let t = (0..SPHERE_GRID_POINTS * 9)
            .map(|i| {
                let k = i % 9;
                let base = [1.6, 0.9, 0.5, 0.2, 0.1, -0.05, 0.04, 0.08, -0.03][k];
                base * (1.0 + 0.4 * ((i / 9) as f32 * 0.37 + seed).sin())
            })
            .collect();
        let b = (0..SPHERE_GRID_POINTS * 27)
            .map(|i| {
                0.1 * (1.0 + 0.5 * (i as f32 * 0.11 + seed).cos())
                    * if i % 27 < 3 { 1.0 } else { 0.2 }
            })
            .collect();
        (t, b)
    };
    let data = [grid(0.3), grid(1.7)];
    let transfer = |(t, b): &(Vec<f32>, Vec<f32>)| {
        Some(Transfer {
            order: 2,
            mode: Mode::Shadowed,
            vertices: SPHERE_GRID_POINTS,
            data: t.clone(),
            bounce: Some(Bounce {
                rays: 1,
                data: b.clone(),
            }),
        })
    };
    let transfers = vec![transfer(&data[0]), None, transfer(&data[1]), None];
    let mut r = Renderer::new(&gpu, &objects, &camera, env, &transfers, 1).unwrap();
    let mut view = frame_of(camera);
    view.settings.prt = true;
    view.env_rotation_deg = 40.0;
    let gpu_img = r.render_linear(&gpu, &view).unwrap();
    let g = r.last_globals.unwrap();
    let tex = Textures::new(r.environment());
    let shader = Shader {
        g: &g,
        tex: &tex,
        scene: r.scene_bvh(),
    };
    let blocks = r.object_blocks();
    assert_eq!((blocks[0].has_prt, blocks[2].has_prt), (1, 1));
    assert!(blocks[0].bounce_offset > 0);
    let bound: Vec<Option<glint_gpu::shade::SphereTransfer>> = vec![
        Some((&data[0].0, Some(&data[0].1))),
        None,
        Some((&data[1].0, Some(&data[1].1))),
        None,
    ];
    let cpu_img = shader.render_spheres_with(blocks, &bound);
    let bad = compare("grid transfers", &r, &gpu, &shader, &gpu_img, &cpu_img);
    assert_eq!(
        bad, 0,
        "spheres with grid transfers: GPU and CPU shading differ"
    );
    let plain = shader.render_spheres(blocks);
    let changed = cpu_img.iter().zip(&plain).filter(|(a, b)| a != b).count();
    assert!(
        changed > cpu_img.len() / 20,
        "the transfers are read: {changed} pixels"
    );
}
