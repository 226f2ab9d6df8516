//! Point sets on the unit sphere.

/// `n` directions of the Fibonacci sphere: y_i = 1 − (2i+1)/n, φ_i = i·π(3 − √5) (the
/// golden angle), d_i = (√(1−y_i²) cos φ_i, y_i, √(1−y_i²) sin φ_i) in world (x, y, z).
/// Used as the fixed set of normals for SH error reports (n = 2000).
pub fn fibonacci_sphere(n: usize) -> Vec<[f64; 3]> {
    let golden_angle = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - (2.0 * i as f64 + 1.0) / n as f64;
            let r = (1.0 - y * y).max(0.0).sqrt();
            let phi = golden_angle * i as f64;
            let (s, c) = crate::portable::sin_cos(phi);
            [r * c, y, r * s]
        })
        .collect()
}
