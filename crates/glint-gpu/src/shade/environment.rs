//! render/environment.wgsl in Rust — environment lookups: the lat-long sky, the prefiltered cube, the DFG table, SH irradiance.

use super::*;

impl Shader<'_> {
    pub(super) fn sky_texel(&self, x: i32, y: i32) -> Vec3 {
        let (w, h) = (self.tex.sky_w as i32, self.tex.sky_h as i32);
        let xx = ((x % w) + w) % w;
        let yy = y.clamp(0, h - 1);
        t3(self.tex.sky[(yy * w + xx) as usize])
    }

    /// `env_radiance`.
    pub fn env_radiance(&self, world_dir: Vec3) -> Vec3 {
        let d = normalize(self.to_map(world_dir));
        let (w, h) = (self.g.latlong_width as f32, self.g.latlong_height as f32);
        let theta = atan2_precise((d.x * d.x + d.z * d.z).sqrt(), d.y);
        let mut phi = atan2_precise(d.x, -d.z);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let x = phi / (2.0 * PI) * w - 0.5;
        let y = if self.g.latlong_rows == 0 {
            theta / PI * h - 0.5
        } else {
            theta / PI * (h - 1.0)
        };
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i32, y0 as i32);
        let top = mix(self.sky_texel(xi, yi), self.sky_texel(xi + 1, yi), fx);
        let bot = mix(
            self.sky_texel(xi, yi + 1),
            self.sky_texel(xi + 1, yi + 1),
            fx,
        );
        mix(top, bot, fy)
    }

    pub(super) fn cube_texel(
        &self,
        face: i32,
        i: i32,
        j: i32,
        n: i32,
        level: i32,
        base: i32,
    ) -> Vec3 {
        let data = &self.tex.cube[level as usize];
        if i >= 0 && i < n && j >= 0 && j < n {
            return t3(data[(base + face) as usize][(j * n + i) as usize]);
        }
        let nf = n as f32;
        let a = 2.0 * (i as f32 + 0.5) / nf - 1.0;
        let b = 2.0 * (j as f32 + 0.5) / nf - 1.0;
        let (qf, s, t) = face_st(face_point(face, a, b));
        let ii = ((s * nf).floor() as i32).clamp(0, n - 1);
        let jj = ((t * nf).floor() as i32).clamp(0, n - 1);
        t3(data[(base + qf) as usize][(jj * n + ii) as usize])
    }

    pub(super) fn cube_bilinear(&self, d: Vec3, level: i32, base: i32) -> Vec3 {
        let n = ((self.g.cube_size as i32) >> level).max(1);
        let (f, s, t) = face_st(d);
        let x = s * n as f32 - 0.5;
        let y = t * n as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i32, y0 as i32);
        let top = mix(
            self.cube_texel(f, xi, yi, n, level, base),
            self.cube_texel(f, xi + 1, yi, n, level, base),
            fx,
        );
        let bot = mix(
            self.cube_texel(f, xi, yi + 1, n, level, base),
            self.cube_texel(f, xi + 1, yi + 1, n, level, base),
            fx,
        );
        mix(top, bot, fy)
    }

    /// `specular_lod`: the level of roughness `r` on the texel-matched ladder.
    pub fn specular_lod(&self, r: f32) -> f32 {
        let last = (self.g.specular_levels - 1) as f32;
        if self.g.specular_levels <= 1 {
            return 0.0;
        }
        let r1 = (1.0 - last).exp2();
        if r <= r1 {
            return r.max(0.0) / r1;
        }
        (last + r.log2()).clamp(0.0, last)
    }

    /// `prefiltered`.
    pub fn prefiltered(&self, world_dir: Vec3, r: f32, base: i32) -> Vec3 {
        let d = self.to_map(world_dir);
        let lod = self.specular_lod(r);
        let l0 = lod.floor();
        let t = lod - l0;
        let a = self.cube_bilinear(d, l0 as i32, base);
        if t == 0.0 {
            return a;
        }
        mix(a, self.cube_bilinear(d, l0 as i32 + 1, base), t)
    }

    /// `dfg`.
    pub fn dfg(&self, mu: f32, r: f32, model: u32) -> Vec3 {
        let n = self.g.dfg_size as i32;
        let last = (n - 1) as f32;
        let x = mu.clamp(0.0, 1.0) * last;
        let y = r.clamp(0.0, 1.0) * last;
        let x0 = (x.floor() as i32).min(n - 2);
        let y0 = (y.floor() as i32).min(n - 2);
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let t = &self.tex.dfg[model as usize];
        let at = |i: i32, j: i32| t3(t[(j * n + i) as usize]);
        let top = mix(at(x0, y0), at(x0 + 1, y0), fx);
        let bot = mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx);
        mix(top, bot, fy)
    }

    /// `sh_sum_irr`.
    pub fn sh_sum_irr(&self, d: Vec3, order: u32) -> Vec3 {
        if order == 2 {
            let c = |i: usize| v3(self.g.sh_irr[i]);
            return c(0)
                + c(1) * d.y
                + c(2) * d.z
                + c(3) * d.x
                + c(4) * (6.0 * d.x * d.y)
                + c(5) * (3.0 * d.z * d.y)
                + c(6) * (1.5 * d.z * d.z - 0.5)
                + c(7) * (3.0 * d.z * d.x)
                + c(8) * (3.0 * (d.x * d.x - d.y * d.y));
        }
        let y = sh_unnormalised(d, order);
        let mut acc = Vec3::ZERO;
        for (i, yi) in y
            .iter()
            .enumerate()
            .take(((order + 1) * (order + 1)) as usize)
        {
            acc += v3(self.g.sh_irr[i]) * *yi;
        }
        acc
    }
}

/// `dominant_direction`: the lobe's dominant direction for the prefiltered lookup
/// (Lagarde & de Rousiers 2014, listing 22).
pub fn dominant_direction(n: Vec3, r: Vec3, a: f32) -> Vec3 {
    let s = (1.0 - a).clamp(0.0, 1.0);
    let f = s * (s.sqrt() + a);
    normalize(n + f * (r - n))
}

/// `sh_unnormalised` (common.wgsl): P̄_lm(d) for bands 0..=order.
pub fn sh_unnormalised(d: Vec3, order: u32) -> [f32; 81] {
    let mut out = [0.0f32; 81];
    let (mut cm, mut sm, mut pmm) = (1.0f32, 0.0f32, 1.0f32);
    for m in 0..=order {
        if m > 0 {
            pmm *= (2 * m - 1) as f32;
            let c = cm * d.x - sm * d.y;
            let s = sm * d.x + cm * d.y;
            cm = c;
            sm = s;
        }
        let mut p_prev = 0.0f32;
        let mut p = pmm;
        for l in m..=order {
            if l == m + 1 {
                p_prev = p;
                p = d.z * (2 * m + 1) as f32 * pmm;
            } else if l > m + 1 {
                let next =
                    ((2 * l - 1) as f32 * d.z * p - (l + m - 1) as f32 * p_prev) / (l - m) as f32;
                p_prev = p;
                p = next;
            }
            let i = (l * l + l) as usize;
            if m == 0 {
                out[i] = p;
            } else {
                out[i + m as usize] = p * cm;
                out[i - m as usize] = p * sm;
            }
        }
    }
    out
}

/// `atan_unit`: atan x for x ∈ [0, 1] (range reduction, Taylor series to x^15).
pub fn atan_unit(x: f32) -> f32 {
    let (a, off) = if x > 0.414_213_56 {
        ((x - 1.0) / (x + 1.0), PI * 0.25)
    } else {
        (x, 0.0)
    };
    let a2 = a * a;
    let p = (((((((-1.0 / 15.0) * a2 + 1.0 / 13.0) * a2 - 1.0 / 11.0) * a2 + 1.0 / 9.0) * a2
        - 1.0 / 7.0)
        * a2
        + 1.0 / 5.0)
        * a2
        - 1.0 / 3.0)
        * a2
        + 1.0;
    off + a * p
}

/// `atan2_precise`.
pub fn atan2_precise(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let mut r = if ay <= ax {
        atan_unit(ay / ax)
    } else {
        PI * 0.5 - atan_unit(ax / ay)
    };
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 {
        r = -r;
    }
    r
}

/// `face_st`: glint-core's f32 major-axis rule, the same operations as the WGSL.
pub fn face_st(d: Vec3) -> (i32, f32, f32) {
    let (face, s, t) = glint_core::envmap::cube::face_st_f32(d.to_array());
    (face as i32, s, t)
}

/// `face_point`.
pub fn face_point(face: i32, a: f32, b: f32) -> Vec3 {
    match face {
        0 => Vec3::new(1.0, -b, -a),
        1 => Vec3::new(-1.0, -b, a),
        2 => Vec3::new(a, 1.0, b),
        3 => Vec3::new(a, -1.0, -b),
        4 => Vec3::new(a, -b, 1.0),
        _ => Vec3::new(-a, -b, -1.0),
    }
}
