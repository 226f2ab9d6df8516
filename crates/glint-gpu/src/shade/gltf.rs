//! render/gltf.wgsl in Rust — glTF metallic-roughness mesh fragments: the material from
//! the fragment's texels, the normal map in the tangent frame, MASK and BLEND coverage,
//! and `shade_gltf`.

use super::*;
use glam::Vec4;

/// The texels a glTF fragment read (what `textureSample` returned), linear: sRGB
/// textures decoded by the sampler, data textures as code/255.
#[derive(Clone, Copy, Debug)]
pub struct GltfTexels {
    /// baseColorTexture.
    pub base_color: Vec4,
    /// metallicRoughnessTexture (G roughness, B metal).
    pub metal_rough: Vec4,
    /// normalTexture.
    pub normal: Vec4,
    /// occlusionTexture (R).
    pub occlusion: Vec4,
    /// emissiveTexture.
    pub emissive: Vec4,
}

/// The attributes a glTF fragment interpolates beside the mesh's: the tangent (xyz, w
/// the bitangent's sign) and the vertex colour.
#[derive(Clone, Copy, Debug)]
pub struct GltfAttributes {
    /// TANGENT, interpolated.
    pub tangent: Vec4,
    /// COLOR_0, interpolated (white where absent).
    pub color: Vec4,
}

/// The material at a fragment (render/gltf.wgsl `GltfShading`).
#[derive(Clone, Copy, Debug)]
pub struct GltfShading {
    /// Diffuse colour (1 − metallic)·base.
    pub kd: Vec3,
    /// mix(0.04, base, metallic).
    pub f0: Vec3,
    /// GGX α = roughness².
    pub m: f32,
    /// Ambient occlusion in [0, 1].
    pub occlusion: f32,
    /// Emitted radiance.
    pub emission: Vec3,
}

/// render/gltf.wgsl's `gltf_diffuse_share`: brdf/gltf.rs's table interpolated at n·v.
pub fn gltf_diffuse_share(n_v: f32) -> f32 {
    let t = glint_core::brdf::gltf::diffuse_share_table();
    let x = n_v.clamp(0.0, 1.0) * 32.0;
    let i = (x as u32).min(31) as usize;
    let f = x - i as f32;
    t[i] + (t[i + 1] - t[i]) * f
}

/// render/gltf.wgsl's `footprint_cdf`: P(X < s) for X = A + B, A and B uniform and
/// centred of widths `a` and `b` (texels): the share of a pixel's footprint, along one
/// texel axis, within `s` of its centre's side.
pub fn footprint_cdf(s: f32, a: f32, b: f32) -> f32 {
    let (hi, lo) = (a.max(b), a.min(b));
    let (outer, inner) = (0.5 * (hi + lo), 0.5 * (hi - lo));
    if s >= outer {
        return 1.0;
    }
    if s <= -outer {
        return 0.0;
    }
    if s.abs() <= inner {
        return 0.5 + s / hi;
    }
    let r = outer - s.abs();
    let tail = r * r / (2.0 * hi * lo);
    if s > 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// render/gltf.wgsl's `magnified_coordinate`: texel coordinate `x` (texel k spans
/// [k, k + 1)) of a nearest-magnified texture moved so that a linear filter returns the
/// mean of the nearest texels over a footprint of widths `a` and `b` texels (the pixel's
/// two edges projected on the axis); `x` itself where the footprint spans a texel.
pub fn magnified_coordinate(x: f32, a: f32, b: f32) -> f32 {
    if a + b >= 1.0 {
        return x;
    }
    // WGSL's round() takes ties to even: at a texel's centre both edges are beyond the
    // footprint, so the tie does not matter.
    let e = x.round_ties_even();
    e - 0.5 + footprint_cdf(x - e, a, b)
}

impl Shader<'_> {
    /// render/gltf.wgsl's `shade_gltf`.
    pub fn shade_gltf(
        &self,
        obj: &ObjectU,
        at: ViewHit,
        e_prt: Vec3,
        spec_vis: f32,
        mat: &GltfShading,
        fp: &Footprint,
    ) -> Vec3 {
        let ViewHit { p, n, d } = at;
        let model = 1;
        let v = -d;
        let n_v = n.dot(v).clamp(1e-4, 1.0);
        let kd = mat.kd * gltf_diffuse_share(n_v);
        let lobe = super::surface::lobe_widths(mat.m, fp);
        let m_part = lobe[2];
        let f0 = mat.f0;
        let g = self.g;
        let mut color = self.environment_diffuse(obj, kd, n, e_prt) * mat.occlusion;
        let mut ms = Vec3::ONE;
        let mut surface = Surface {
            p,
            n,
            d,
            v,
            kd,
            ks: 1.0,
            f0,
            model,
            m_part,
            ms,
            fp: *fp,
            disc_t: self.disc_share(lobe[0]),
        };
        if g.flags & FLAG_SPECULAR != 0 {
            let (mut spec, ab, m_s) = self.environment_specular(obj, &surface, lobe);
            ms = m_s;
            // A ray against the other objects (render/gltf.wgsl, as `shade`).
            let (lit, hit) = self.scene_ray(obj, p, n, fp.ng, at.d, lobe[0]);
            let mut share = hit;
            if obj.has_prt == 1 && g.flags & FLAG_SPECULAR_OCCLUSION != 0 {
                if hit > 0.0 {
                    // The hit seen by the lobe's share the visibility finds occluded.
                    share = self.scene_hit_share(lobe[0], spec_vis);
                } else {
                    let rho = (f0 + kd).min(Vec3::ONE);
                    spec *= spec_vis + (1.0 - spec_vis) * rho;
                }
            }
            spec = spec * (1.0 - share) + share * lit * (f0 * ab.x + Vec3::splat(ab.y));
            color += spec * ms * mat.occlusion;
        }
        color += mat.emission;
        surface.ms = ms;
        self.add_lights(color, &surface)
    }

    /// render/gltf.wgsl's `fs_mesh_gltf` for a fragment `frag` (as `mesh_fragment` takes
    /// it) with its glTF attributes and texels: the colour and its alpha, or None where a
    /// MASK material discards it.
    pub fn gltf_fragment(
        &self,
        obj: &ObjectU,
        frag: &MeshFragment,
        attributes: &GltfAttributes,
        texels: &GltfTexels,
    ) -> Option<Vec4> {
        let d = self.view_dir_to(frag.world);
        let fp_in = self.mesh_footprint(frag, d);
        let base = Vec4::from(obj.gltf_base) * attributes.color * texels.base_color;
        let factors = obj.gltf_factors;
        let metallic = (factors[0] * texels.metal_rough.z).clamp(0.0, 1.0);
        let roughness = (factors[1] * texels.metal_rough.y).clamp(0.0, 1.0);
        // The occlusion texture only without a PRT transfer (render/gltf.wgsl).
        let occlusion = if obj.has_prt == 1 {
            1.0
        } else {
            (1.0 + factors[3] * (texels.occlusion.x - 1.0)).clamp(0.0, 1.0)
        };
        let base_rgb = base.truncate().clamp(Vec3::ZERO, Vec3::ONE);
        let mat = GltfShading {
            kd: base_rgb * (1.0 - metallic),
            f0: Vec3::splat(0.04) + (base_rgb - Vec3::splat(0.04)) * metallic,
            m: roughness * roughness,
            occlusion,
            emission: v3(obj.gltf_emissive) * texels.emissive.truncate(),
        };
        let interpolated = normalize(frag.normal);
        let mut n = interpolated;
        if obj.gltf_mode[2] == 1 && obj.gltf_mode[3] == 1 {
            let tan = attributes.tangent.truncate();
            let t = tan - n * n.dot(tan);
            let tl = t.dot(t);
            if tl > 0.0 {
                let t = t / tl.sqrt();
                let w = if attributes.tangent.w < 0.0 {
                    -1.0
                } else {
                    1.0
                };
                let b = w * n.cross(t);
                let nt = texels.normal;
                let ts = Vec3::new(
                    (nt.x * 2.0 - 1.0) * factors[2],
                    (nt.y * 2.0 - 1.0) * factors[2],
                    nt.z * 2.0 - 1.0,
                );
                n = normalize(t * ts.x + b * ts.y + n * ts.z);
            }
        }
        let mut fp = fp_in;
        let mut spec_vis = frag.vertex.spec_vis.clamp(0.0, 1.0);
        if interpolated.dot(d) > 0.0 {
            n = -n;
            fp.dndx = -fp.dndx;
            fp.dndy = -fp.dndy;
            spec_vis = 1.0;
        }
        let mode = obj.gltf_mode[0];
        if mode == 1 && base.w < obj.gltf_emissive[3] {
            return None;
        }
        let alpha = if mode == 2 {
            base.w.clamp(0.0, 1.0)
        } else {
            1.0
        };
        let at = ViewHit {
            p: frag.world,
            n,
            d,
        };
        let c = self
            .shade_gltf(obj, at, frag.vertex.e_prt, spec_vis, &mat, &fp)
            .min(Vec3::splat(crate::uniforms::HDR_MAX));
        Some(c.extend(alpha))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The footprint's mean of a nearest-magnified 1-D texture, brute force: the pixel's
    /// square sampled on a 400 × 400 grid, each point's texel read nearest.
    fn brute_mean(texels: &[f32], x: f32, a: f32, b: f32) -> f64 {
        let n = 400;
        let mut sum = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let (p, q) = (
                    (i as f32 + 0.5) / n as f32 - 0.5,
                    (j as f32 + 0.5) / n as f32 - 0.5,
                );
                let k = (x + p * a + q * b).floor() as usize;
                sum += texels[k.min(texels.len() - 1)] as f64;
            }
        }
        sum / (n * n) as f64
    }

    /// A linear filter's read of `texels` at texel coordinate `c` (clamped to the edge).
    fn linear(texels: &[f32], c: f32) -> f64 {
        let t = c - 0.5;
        let k = t.floor();
        let w = (t - k) as f64;
        let at = |i: f32| texels[(i.max(0.0) as usize).min(texels.len() - 1)] as f64;
        (1.0 - w) * at(k) + w * at(k + 1.0)
    }

    #[test]
    fn a_magnified_read_is_the_footprints_mean_of_the_nearest_texels() {
        let texels = [0.1f32, 0.9, 0.3, 0.7, 0.2];
        let mut worst = 0.0f64;
        for &(a, b) in &[
            (0.3f32, 0.0f32),
            (0.2, 0.15),
            (0.05, 0.4),
            (0.45, 0.5),
            (0.01, 0.01),
        ] {
            for i in 0..200 {
                let x = 1.0 + 3.0 * (i as f32 + 0.37) / 200.0;
                let got = linear(&texels, magnified_coordinate(x, a, b));
                let want = brute_mean(&texels, x, a, b);
                worst = worst.max((got - want).abs());
            }
        }
        // The grid's own error: a step crossing 400 rows leaves at most 1/400 per step
        // (times the texels' largest step, 0.8).
        assert!(worst < 0.8 / 400.0 + 1e-4, "worst {worst}");
    }

    #[test]
    fn a_footprint_of_a_texel_or_more_reads_linearly_and_the_cdf_is_a_distribution() {
        assert_eq!(magnified_coordinate(2.3, 0.7, 0.4), 2.3);
        assert_eq!(magnified_coordinate(2.3, 0.0, 0.0), 2.5);
        for &(a, b) in &[(0.3f32, 0.1f32), (0.2, 0.2), (0.0, 0.5)] {
            let mut prev = 0.0;
            for i in -60..=60 {
                let s = i as f32 / 100.0;
                let f = footprint_cdf(s, a, b);
                assert!(f >= prev && (0.0..=1.0).contains(&f));
                assert!(
                    (f + footprint_cdf(-s, a, b) - 1.0).abs() < 1e-6,
                    "symmetric"
                );
                prev = f;
            }
        }
    }
}
