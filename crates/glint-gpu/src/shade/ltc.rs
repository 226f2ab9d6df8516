//! render/ltc.wgsl in Rust — linearly transformed cosines: the specular lobe over a light's
//! polygon (f32, the shader's operations in its order; the tables are
//! glint_core::brdf::ltc's, as uploaded).

use glam::{Mat3, Vec3};
use glint_core::brdf::ltc::{LtcTable, DISC_RULE_CENTRE, OCTAGON_SCALE, TABLE_SIZE};
use glint_core::brdf::Distribution;
use std::f32::consts::PI;

fn lerp4(a: [f32; 4], b: [f32; 4], t: f32) -> [f32; 4] {
    [0, 1, 2, 3].map(|k| a[k] * (1.0 - t) + b[k] * t)
}

/// `ltc_inverse`.
pub fn ltc_inverse(mu: f32, r: f32, model: u32) -> Mat3 {
    let n = TABLE_SIZE as i32;
    let last = (n - 1) as f32;
    let x = ((1.0 - mu.clamp(0.0, 1.0)).max(0.0).sqrt() * last).clamp(0.0, last);
    let y = (r * last).clamp(0.0, last);
    let x0 = (x.floor() as i32).min(n - 2);
    let y0 = (y.floor() as i32).min(n - 2);
    let (fx, fy) = (x - x0 as f32, y - y0 as f32);
    let dist = if model == 1 {
        Distribution::Ggx
    } else {
        Distribution::Beckmann
    };
    let t = &LtcTable::get(dist).data;
    let at = |i: i32, j: i32| t[(j * n + i) as usize];
    let top = lerp4(at(x0, y0), at(x0 + 1, y0), fx);
    let bot = lerp4(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx);
    let e = lerp4(top, bot, fy);
    Mat3::from_cols(
        Vec3::new(e[0], 0.0, e[2]),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(e[1], 0.0, e[3]),
    )
}

/// `ltc_hemisphere_fraction`.
pub fn ltc_hemisphere_fraction(inv: Mat3) -> f32 {
    let (a, b, c, d) = (inv.x_axis.x, inv.z_axis.x, inv.x_axis.z, inv.z_axis.z);
    let det = a * d - b * c;
    let nz = a * wgsl_sign(det);
    0.5 * (1.0 + nz / (c * c + a * a).sqrt())
}

fn wgsl_sign(x: f32) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `ltc_edge`.
pub fn ltc_edge(a: Vec3, b: Vec3) -> f32 {
    let c = a.cross(b);
    let s = c.length();
    if s < 1e-20 {
        return 0.0;
    }
    s.atan2(a.dot(b)) * c.z / s
}

fn normalize_f(v: Vec3) -> Vec3 {
    v / v.dot(v).sqrt()
}

/// `ltc_clipped_integral`.
pub fn ltc_clipped_integral(p: &[Vec3; 8], count: usize) -> f32 {
    let mut q = [Vec3::ZERO; 9];
    let mut m = 0;
    for k in 0..count {
        let a = p[k];
        let b = p[(k + 1) % count];
        if a.z > 0.0 {
            q[m] = a;
            m += 1;
        }
        if (a.z > 0.0) != (b.z > 0.0) {
            let t = a.z / (a.z - b.z);
            q[m] = a + t * (b - a);
            m += 1;
        }
    }
    if m < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    for k in 0..m {
        sum += ltc_edge(normalize_f(q[k]), normalize_f(q[(k + 1) % m]));
    }
    (sum / (2.0 * PI)).abs()
}

/// `frame_of`: (t, b, c) as columns.
pub fn frame_of(c: Vec3) -> Mat3 {
    let sgn = if c.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sgn + c.z);
    let bb = c.x * c.y * a;
    let t = Vec3::new(1.0 + sgn * c.x * c.x * a, sgn * bb, -sgn * c.x);
    let b = Vec3::new(bb, sgn + c.y * c.y * a, -c.y);
    Mat3::from_cols(t, b, c)
}

/// `ltc_frame`.
pub fn ltc_frame(n: Vec3, v: Vec3) -> Mat3 {
    let mut t = v - n * n.dot(v);
    let tl = t.dot(t);
    if tl > 1e-12 {
        t /= tl.sqrt();
    } else {
        t = frame_of(n).x_axis;
    }
    let b = n.cross(t);
    Mat3::from_cols(t, b, n).transpose()
}

/// `ltc_lobe`.
pub fn ltc_lobe(model: u32, n: Vec3, v: Vec3, m: f32, l: Vec3) -> f32 {
    let n_l = n.dot(l);
    if n_l <= 0.0 {
        return 0.0;
    }
    super::microfacet_dv(model, n, l, v, n_l, m).1 * n_l
}

/// `ltc_density`.
pub fn ltc_density(lp: Vec3, det: f32, frac: f32) -> f32 {
    let len = lp.length();
    (lp.z / len).max(0.0) / PI * det / (len * len * len) / frac
}

/// `ltc_disc`.
#[allow(clippy::too_many_arguments)]
pub fn ltc_disc(
    inv: Mat3,
    model: u32,
    n: Vec3,
    v: Vec3,
    m: f32,
    c: Vec3,
    cos_s: f32,
    sin_s: f32,
    e_ss: f32,
) -> f32 {
    let fr = frame_of(c);
    let rad = sin_s / cos_s.max(1e-6) * OCTAGON_SCALE as f32;
    let im = inv * ltc_frame(n, v);
    let p: [Vec3; 8] = std::array::from_fn(|k| {
        let a = k as f32 * std::f32::consts::FRAC_PI_4;
        im * normalize_f(c + rad * (a.cos() * fr.x_axis + a.sin() * fr.y_axis))
    });
    let frac = ltc_hemisphere_fraction(inv);
    let i = ltc_clipped_integral(&p, 8) / frac;
    let det = inv.determinant().abs();
    let rho = (2.0f32 / 3.0).sqrt() * sin_s.atan2(cos_s);
    let (sr, cr) = (rho.sin(), rho.cos());
    let centre = DISC_RULE_CENTRE as f32;
    let mut sf = centre * ltc_lobe(model, n, v, m, c);
    let mut sd = centre * ltc_density(im * c, det, frac);
    let ring = (1.0 - centre) / 8.0;
    for k in 0..8 {
        let a = k as f32 * std::f32::consts::FRAC_PI_4;
        let l = fr.x_axis * (sr * a.cos()) + fr.y_axis * (sr * a.sin()) + c * cr;
        sf += ring * ltc_lobe(model, n, v, m, l);
        sd += ring * ltc_density(im * l, det, frac);
    }
    let w = i.min(1.0);
    let mut ratio = 1.0;
    if sd * e_ss > 0.0 {
        ratio = sf / (e_ss * sd);
    }
    let q = sd * 2.0 * PI * (1.0 - cos_s) / i.max(1e-30);
    let trust = (1.0 - q.max(1e-30).ln().abs()).clamp(0.0, 1.0);
    i * (1.0 + (1.0 - w) * trust * (ratio - 1.0))
}
