//! Debevec angular light probe (docs/conventions.md §Angular probe).
//!
//! Pixel (c, r) of an S×S image: x = 2(c+0.5)/S − 1 (right), y = 1 − 2(r+0.5)/S (up),
//! ρ = √(x²+y²), θ = πρ from the forward direction −Z, d = (sin θ·x/ρ, sin θ·y/ρ, −cos θ).
//! Centre = −Z, right = +X, up = +Y, the rim ρ = 1 = +Z. Pixels with ρ > 1 carry no
//! direction. dΩ = π sin(πρ)/ρ dx dy; a texel's solid angle is that integrand over the
//! part of the texel inside the unit disc, by Gauss–Legendre quadrature (4×4 points on
//! whole texels, sub-cells of at most 1/64 of the radius, 2×2 points each, on
//! texels the rim cuts); the texel's
//! direction is the solid-angle-weighted mean direction over the same points.

use std::f64::consts::PI;

/// Direction of normalised image coordinates (x right, y up), ρ ≤ 1.
#[inline]
pub fn direction_xy(x: f64, y: f64) -> [f64; 3] {
    let rho = (x * x + y * y).sqrt();
    if rho < 1e-12 {
        return [0.0, 0.0, -1.0];
    }
    let (st, ct) = (PI * rho.min(1.0)).sin_cos();
    [st * x / rho, st * y / rho, -ct]
}

/// Continuous pixel coordinates (x, y) ∈ [0, S]² of direction `d`.
#[inline]
pub fn texel_of(size: usize, d: [f64; 3]) -> (f64, f64) {
    let theta = (-d[2]).clamp(-1.0, 1.0).acos();
    let rho = theta / PI;
    let rxy = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let (nx, ny) = if rxy < 1e-15 {
        (0.0, 0.0)
    } else {
        (rho * d[0] / rxy, rho * d[1] / rxy)
    };
    let s = size as f64;
    ((nx + 1.0) * 0.5 * s, (1.0 - ny) * 0.5 * s)
}

/// Direction of continuous pixel coordinates, or None outside the disc.
#[inline]
pub fn direction(size: usize, px: f64, py: f64) -> Option<[f64; 3]> {
    let s = size as f64;
    let x = 2.0 * px / s - 1.0;
    let y = 1.0 - 2.0 * py / s;
    if x * x + y * y > 1.0 {
        None
    } else {
        Some(direction_xy(x, y))
    }
}

/// dΩ/(dx dy) = π sin(πρ)/ρ inside the unit disc, 0 outside.
#[inline]
fn density(x: f64, y: f64) -> f64 {
    let rho = (x * x + y * y).sqrt();
    if rho > 1.0 {
        0.0
    } else if rho < 1e-9 {
        PI * PI
    } else {
        PI * (PI * rho).sin() / rho
    }
}

const GL4_X: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GL4_W: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];
const GL2_X: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];

/// Solid angle and mean direction of texel (c, r) of an S×S probe.
pub fn texel_geometry(size: usize, c: usize, r: usize) -> (f64, [f64; 3]) {
    let h = 2.0 / size as f64;
    let x0 = c as f64 * h - 1.0; // left edge in x
    let y1 = 1.0 - r as f64 * h; // top edge in y
                                 // Distances from the centre to the nearest and farthest texel points.
    let nearest = |lo: f64, hi: f64| {
        if lo > 0.0 {
            lo
        } else if hi < 0.0 {
            -hi
        } else {
            0.0
        }
    };
    let far = |lo: f64, hi: f64| lo.abs().max(hi.abs());
    let (xa, xb, ya, yb) = (x0, x0 + h, y1 - h, y1);
    let rmin = (nearest(xa, xb).powi(2) + nearest(ya, yb).powi(2)).sqrt();
    let rmax = (far(xa, xb).powi(2) + far(ya, yb).powi(2)).sqrt();
    if rmin >= 1.0 {
        return (0.0, [0.0, 0.0, 1.0]);
    }
    let mut omega = 0.0;
    let mut dir = [0.0; 3];
    let mut add = |x: f64, y: f64, w: f64| {
        let f = density(x, y) * w;
        if f > 0.0 {
            omega += f;
            let d = direction_xy(x, y);
            for k in 0..3 {
                dir[k] += f * d[k];
            }
        }
    };
    if rmax <= 1.0 {
        let half = h * 0.5;
        let (cx, cy) = (x0 + half, y1 - half);
        for (i, xi) in GL4_X.iter().enumerate() {
            for (j, yj) in GL4_X.iter().enumerate() {
                add(
                    cx + half * xi,
                    cy + half * yj,
                    GL4_W[i] * GL4_W[j] * half * half,
                );
            }
        }
    } else {
        // Sub-cells of at most 1/64 of the disc radius (and at least 8×8 per texel).
        let n = ((h * 64.0).ceil() as usize).max(8);
        let sub = h / n as f64;
        let half = sub * 0.5;
        for i in 0..n {
            for j in 0..n {
                let cx = x0 + (i as f64 + 0.5) * sub;
                let cy = y1 - (j as f64 + 0.5) * sub;
                for xi in GL2_X {
                    for yj in GL2_X {
                        add(cx + half * xi, cy + half * yj, half * half);
                    }
                }
            }
        }
    }
    let n = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
    if n > 0.0 {
        (omega, [dir[0] / n, dir[1] / n, dir[2] / n])
    } else {
        (omega, [0.0, 0.0, 1.0])
    }
}
