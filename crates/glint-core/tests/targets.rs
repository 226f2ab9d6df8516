//! Bake targets: each engine's roughness ladder and lookup, ported from its shader line by
//! line (docs/engines.md), sampled from the baked cube, against the brute-force GGX
//! convolution at that roughness; the z mirror Bevy needs is an exact permutation; the
//! diffuse cubes are E/π.

use glint_core::brdf::Distribution;
use glint_core::envmap::{cube, EnvMap, LatLongRows, LoadOptions};
use glint_core::ibl::bundle::{bake_bundle, BundleSettings};
use glint_core::ibl::cubemap::{mirror_z, turn_about_y};
use glint_core::ibl::prefilter::prefiltered_reference;
use glint_core::ibl::target::Target;
use glint_core::ibl::{CubeMips, RoughnessLadder};
use glint_core::reference::texels;

fn bundled() -> EnvMap {
    let p = glint_core::testing::repo_dir().join("assets/venice_sunset_1k.hdr");
    EnvMap::load(
        &p,
        LoadOptions {
            layout: None,
            rows: LatLongRows::Centre,
        },
    )
    .unwrap()
    .env
}

#[test]
fn ladders_invert_exactly() {
    for ladder in [
        RoughnessLadder::Linear,
        RoughnessLadder::PerceptualLinear,
        RoughnessLadder::FilamentQuadratic,
    ] {
        for levels in [1, 2, 6, 9] {
            for k in 0..levels {
                let a = ladder.roughness(k, levels);
                let back = ladder.level(a, levels);
                assert!(
                    (back - k as f64).abs() < 1e-12,
                    "{ladder:?} {k}/{levels}: {back}"
                );
            }
        }
    }
    // Bevy and Khronos: perceptual roughness 0.5 reads the middle level, which holds α = 0.25.
    let l = RoughnessLadder::PerceptualLinear;
    assert_eq!(l.level(0.25, 9), 4.0);
    assert_eq!(l.roughness(4, 9), 0.25);
    // Filament (cmgen's default 5 levels): level 2 holds r = 1 − √½, read back at 4·r(2−r).
    let f = RoughnessLadder::FilamentQuadratic;
    let r = 1.0 - 0.5f64.sqrt();
    assert!((f.roughness(2, 5) - r * r).abs() < 1e-15);
    assert!((f.level(r * r, 5) - 4.0 * r * (2.0 - r)).abs() < 1e-12);
}

/// A cube of `s`² faces whose texels hold their own direction.
fn direction_cube(s: usize) -> Vec<glint_core::RgbImage> {
    (0..6)
        .map(|f| {
            let mut img = glint_core::RgbImage::new(s, s);
            for (i, p) in img.pixels.iter_mut().enumerate() {
                *p = texel_direction(f, s, i).map(|c| c as f32);
            }
            img
        })
        .collect()
}

/// The direction of texel `i` (row-major) of face `f`.
fn texel_direction(f: usize, s: usize, i: usize) -> [f64; 3] {
    cube::direction(f, s, (i % s) as f64 + 0.5, (i / s) as f64 + 0.5)
}

#[test]
fn mirror_z_is_the_cube_of_the_mirrored_directions() {
    // A cube whose texels hold their own direction: the mirrored cube must hold, at each
    // texel centre d, the direction (d.x, d.y, −d.z).
    let s = 8;
    let faces = direction_cube(s);
    let m = mirror_z(&faces);
    for (f, face) in m.iter().enumerate() {
        for (i, p) in face.pixels.iter().enumerate() {
            let d = texel_direction(f, s, i);
            let want = [d[0], d[1], -d[2]];
            for c in 0..3 {
                assert!(
                    (p[c] as f64 - want[c]).abs() < 1e-6,
                    "face {f} texel {i}: {p:?} vs {want:?}"
                );
            }
        }
    }
}

#[test]
fn turn_about_y_is_the_cube_of_the_turned_directions() {
    // A cube whose texels hold their own direction: turned q times, it must hold at each
    // texel centre d the direction R_y(−90°·q)·d, R_y(−90°)·(x, y, z) = (−z, y, x).
    let s = 8;
    let faces = direction_cube(s);
    for q in [1, 2, 3, 4, -1] {
        let turned = turn_about_y(&faces, q);
        for (f, face) in turned.iter().enumerate() {
            for (i, p) in face.pixels.iter().enumerate() {
                let mut want = texel_direction(f, s, i);
                for _ in 0..q.rem_euclid(4) {
                    want = [-want[2], want[1], want[0]];
                }
                for c in 0..3 {
                    assert!(
                        (p[c] as f64 - want[c]).abs() < 1e-6,
                        "q {q} face {f} texel {i}: {p:?} vs {want:?}"
                    );
                }
            }
        }
    }
}

/// The GGX bake for `target` at 128² (four levels down to the targets' 16² last face),
/// with `glint bake`'s sample counts (at most 1024, chosen per level for its error target).
fn bake(env: &EnvMap, target: Target) -> glint_core::ibl::bundle::Bundle {
    let settings = BundleSettings {
        size: 128,
        samples: 1024,
        sample_error: glint_core::ibl::bundle::DEFAULT_SAMPLE_ERROR,
        lut_size: 16,
        model: Distribution::Ggx,
        irradiance_size: 8,
        target,
    };
    bake_bundle(env, settings, None, &|_| {}).unwrap()
}

/// Bevy 0.20, environment_map.wesl `compute_radiances` (single probe):
///   radiance_level = perceptual_roughness * f32(smallest_specular_mip_level)
///   radiance_sample_dir.z = -radiance_sample_dir.z
///   textureSampleLevel(specular_environment_map, sampler, dir, radiance_level)
/// on the cube as written (z-mirrored). The Khronos viewer (ibl.glsl getIBLRadianceGGX):
///   lod = roughness * float(u_MipCount - 1); textureLod(u_GGXEnvSampler, reflection, lod)
/// on the cube as written, with u_EnvRotation = rotateY(90°) (gltf-viewer's default
/// `environmentRotation: 90.0`; gl-matrix's rotateY: (x, y, z) → (z, y, −x)). Filament 1.53
/// (light_indirect.fs `prefilteredRadiance`, ColorPassDescriptorSet.cpp):
///   iblRoughnessOneLevel = float(ibl.getLevelCount() - 1)
///   lod = frameUniforms.iblRoughnessOneLevel * perceptualRoughness * (2.0 - perceptualRoughness)
///   textureLod(light_iblSpecular, r, lod)
/// on the cube as written (world frame).
fn engine_lookup(target: Target, written: &CubeMips, r: [f64; 3], perceptual: f64) -> [f32; 3] {
    let smallest = (written.levels.len() - 1) as f64;
    match target {
        Target::Bevy => written.sample([r[0], r[1], -r[2]], perceptual * smallest),
        Target::Khronos => written.sample([r[2], r[1], -r[0]], perceptual * smallest),
        Target::Filament => {
            let one_level = smallest;
            written.sample(r, one_level * perceptual * (2.0 - perceptual))
        }
        _ => unreachable!(),
    }
}

/// The perceptual roughness the engine's material has when its lookup reads level `k` of
/// `levels`: k/(L−1) for Bevy and Khronos; for Filament the root of r(2−r) = k/(L−1),
/// cmgen's `lodToPerceptualRoughness` (a = 2, b = −1: (√(a² + 4b·lod) − a)/(2b)).
fn perceptual_at_level(target: Target, k: usize, levels: usize) -> f64 {
    let lod = k as f64 / (levels - 1) as f64;
    match target {
        Target::Filament => {
            let (a, b) = (2.0f64, -1.0f64);
            (((a * a + 4.0 * b * lod).sqrt() - a) / (2.0 * b)).clamp(0.0, 1.0)
        }
        _ => lod,
    }
}

#[test]
fn engine_lookups_of_the_baked_cube_match_brute_force_ggx() {
    let env = bundled();
    let soa = texels(&env);
    let dirs = [
        [0.0, 1.0, 0.0],
        [0.6, 0.3, -0.74],
        [-0.5, 0.1, 0.86],
        [0.9, -0.2, 0.39],
        [-0.3, -0.9, -0.3],
    ];
    for target in [Target::Bevy, Target::Khronos, Target::Filament] {
        let b = bake(&env, target);
        let written = match target {
            Target::Bevy => CubeMips {
                levels: b.specular.levels.iter().map(|l| mirror_z(l)).collect(),
            },
            Target::Khronos => CubeMips {
                levels: b
                    .specular
                    .levels
                    .iter()
                    .map(|l| turn_about_y(l, 1))
                    .collect(),
            },
            _ => b.specular.clone(),
        };
        let levels = written.levels.len();
        let mut worst = 0.0f64;
        // Every level above the mirror one, at the perceptual roughness the engine reads it for.
        for k in 1..levels {
            let perceptual = perceptual_at_level(target, k, levels);
            for d in dirs {
                let n = glam::DVec3::from(d).normalize().to_array();
                let got = engine_lookup(target, &written, n, perceptual);
                let want = prefiltered_reference(
                    &env,
                    &soa,
                    n,
                    perceptual * perceptual,
                    Distribution::Ggx,
                );
                let lum = |c: [f64; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
                let rel = (lum(got.map(|c| c as f64)) - lum(want)).abs() / lum(want);
                worst = worst.max(rel);
                assert!(
                    rel < 0.02,
                    "{}: r = {perceptual:.3}, n = {n:?}: {got:?} vs brute force {want:?} ({:.2}%)",
                    target.name(),
                    rel * 100.0
                );
            }
        }
        eprintln!(
            "{}: worst relative difference {:.2}%",
            target.name(),
            worst * 100.0
        );
    }
}

#[test]
fn engine_targets_refuse_what_the_engine_cannot_read() {
    use glint_core::encode::ktx2::TexelFormat;
    assert!(Target::Bevy
        .check(Distribution::Beckmann, TexelFormat::Rgba16f)
        .is_err());
    assert!(Target::Bevy
        .check(Distribution::Ggx, TexelFormat::Rgba32f)
        .is_err());
    assert!(Target::Bevy
        .check(Distribution::Ggx, TexelFormat::Rgb9e5)
        .is_ok());
    assert!(Target::Khronos
        .check(Distribution::Beckmann, TexelFormat::Rgba16f)
        .is_err());
    assert!(Target::Glint
        .check(Distribution::Beckmann, TexelFormat::Rgba32f)
        .is_ok());
    // Filament: GGX only; its KTX1 reader maps no RGB9_E5 pixel type, and filament.js
    // warns about RGB16F IBLs.
    assert!(Target::Filament
        .check(Distribution::Beckmann, TexelFormat::R11g11b10f)
        .is_err());
    assert!(Target::Filament
        .check(Distribution::Ggx, TexelFormat::Rgb9e5)
        .is_err());
    assert!(Target::Filament
        .check(Distribution::Ggx, TexelFormat::Rgba16f)
        .is_err());
    for f in [TexelFormat::R11g11b10f, TexelFormat::Rgba32f] {
        assert!(Target::Filament.check(Distribution::Ggx, f).is_ok());
    }
    assert_eq!(Target::Filament.default_format(), TexelFormat::R11g11b10f);
}
