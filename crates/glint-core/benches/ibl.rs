//! Criterion benches of the bake stages (small sizes; `glint bench bake` runs the full
//! 256²/1024-sample bake and compares with the peer).

use criterion::{criterion_group, criterion_main, Criterion};
use glint_core::brdf::Distribution;
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::ibl::dfg::dfg_table;
use glint_core::ibl::irradiance::irradiance_cube_from_sh;
use glint_core::ibl::prefilter::{prefilter, PrefilterParams};
use glint_core::ibl::CubeMips;
use glint_core::sh::project;
use glint_core::RgbImage;
use std::hint::black_box;

fn map() -> EnvMap {
    let (w, h) = (512, 256);
    let mut img = RgbImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let sun = if (x as i64 - 170).abs() < 3 && (y as i64 - 60).abs() < 3 {
                6e4
            } else {
                0.0
            };
            *img.get_mut(x, y) = [1.0 - y as f32 / h as f32 + sun, 0.8 + sun, 0.6 + sun];
        }
    }
    EnvMap::latlong(img, LatLongRows::Centre)
}

fn benches(c: &mut Criterion) {
    let env = map();
    let source = CubeMips::from_env(&env, 64).unwrap();
    c.bench_function("cube_source_64_from_latlong_512", |b| {
        b.iter(|| CubeMips::from_env(black_box(&env), 64).unwrap())
    });
    c.bench_function("prefilter_64_256samples", |b| {
        b.iter(|| {
            prefilter(
                black_box(&source),
                PrefilterParams {
                    size: 64,
                    samples: 256,
                    error_target: 0.0,
                    distribution: Distribution::Beckmann,
                    ladder: glint_core::ibl::ladder::RoughnessLadder::Linear,
                    min_face: 1,
                },
            )
            .unwrap()
        })
    });
    c.bench_function("dfg_32_1024samples", |b| {
        b.iter(|| dfg_table(32, Distribution::Beckmann, 1024))
    });
    let irr = project(&env, 2).to_irradiance();
    c.bench_function("irradiance_cube_32_from_sh", |b| {
        b.iter(|| irradiance_cube_from_sh(black_box(&irr), 32))
    });
}

criterion_group! {
    name = ibl;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(ibl);
