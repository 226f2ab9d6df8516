//! Criterion benches of the SH stages. `glint bench sh` reports the headline ratio
//! against the streaming-sum floor; these track each stage over time.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glint_core::envmap::{EnvMap, LatLongRows, Layout};
use glint_core::reference::irradiance_brute_force;
use glint_core::sh::{basis, project, rotate};
use glint_core::sphere::fibonacci_sphere;
use glint_core::RgbImage;
use std::hint::black_box;

fn map(w: usize, h: usize) -> EnvMap {
    let mut img = RgbImage::new(w, h);
    for (i, p) in img.pixels.iter_mut().enumerate() {
        let v = ((i * 2654435761) % 1000) as f32 / 100.0;
        *p = [v, 0.5 * v, 0.25 * v];
    }
    EnvMap::latlong(img, LatLongRows::Centre)
}

fn benches(c: &mut Criterion) {
    let env = map(1024, 512);
    let mut g = c.benchmark_group("sh_project_latlong_1024x512");
    for order in [2usize, 8] {
        g.bench_with_input(BenchmarkId::from_parameter(order), &order, |b, &o| {
            b.iter(|| project(black_box(&env), o))
        });
    }
    g.finish();
    let cube = env
        .convert(Layout::Faces, 128, LatLongRows::Centre)
        .unwrap();
    c.bench_function("sh_project_faces_128_order2", |b| {
        b.iter(|| project(black_box(&cube), 2))
    });
    let k = basis::normalisation(8);
    let mut out = vec![0.0; 81];
    c.bench_function("sh_basis_order8", |b| {
        b.iter(|| basis::eval_with(8, &k, black_box([0.48, 0.6, 0.64]), &mut out))
    });
    c.bench_function("sh_basis_order2_fast", |b| {
        b.iter(|| basis::eval_order2(black_box([0.48, 0.6, 0.64])))
    });
    let sh = project(&env, 8);
    let r = rotate::rotation_y(33.0);
    c.bench_function("sh_rotate_order8", |b| {
        b.iter(|| rotate::rotate(black_box(&sh), r))
    });
    let small = map(256, 128);
    let normals = fibonacci_sphere(64);
    c.bench_function("brute_force_irradiance_256x128_64normals", |b| {
        b.iter(|| irradiance_brute_force(black_box(&small), &normals))
    });
}

criterion_group! {
    name = sh;
    config = Criterion::default().sample_size(20);
    targets = benches
}
criterion_main!(sh);
