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
            let (mut spec, _, m_s) = self.environment_specular(obj, &surface, lobe);
            ms = m_s;
            if obj.has_prt == 1 && g.flags & FLAG_SPECULAR_OCCLUSION != 0 {
                let rho = (f0 + kd).min(Vec3::ONE);
                spec *= spec_vis + (1.0 - spec_vis) * rho;
            }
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
        let mut spec_vis = frag.vertex.spec_vis;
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
