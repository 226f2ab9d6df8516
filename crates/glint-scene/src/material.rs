//! glTF 2.0 materials as the file gives them: the metallic-roughness factors, the core
//! textures (base colour, metallic-roughness, normal, occlusion, emissive) with their
//! texture-coordinate sets, the alpha mode and double-sidedness; and what they are at one
//! surface point ([`GltfMaterial::at`]), which every CPU renderer shades with glint-core's
//! [`Material::Gltf`].
//!
//! Channels (the specification): base colour = factor × texture (sRGB) × COLOR_0;
//! metallic = factor × texture.B, roughness = factor × texture.G; normal = the texture's
//! (2·rgb − 1) with x, y scaled by `scale`, in the tangent frame (T, B = w·(N × T), N);
//! occlusion = 1 + strength·(texture.R − 1); emissive = factor × texture (sRGB).

use crate::texture::{Encoding, Texture};
use glint_core::brdf::Material;
use std::sync::Arc;

/// A texture as a material uses it: the decoded texture and which TEXCOORD set reads it.
#[derive(Clone, Debug)]
pub struct TextureSlot {
    /// The texture (shared by every slot naming it).
    pub texture: Arc<Texture>,
    /// 0 for TEXCOORD_0, 1 for TEXCOORD_1.
    pub tex_coord: u32,
}

impl TextureSlot {
    /// The slot's texture at the point's coordinates.
    #[inline]
    pub fn sample(&self, uv: &[[f32; 2]; 2], encoding: Encoding) -> [f32; 4] {
        self.texture
            .sample(uv[self.tex_coord.min(1) as usize], encoding)
    }
}

/// glTF `alphaMode`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaMode {
    /// OPAQUE: alpha ignored.
    Opaque,
    /// MASK: fully opaque where alpha ≥ `cutoff`, fully transparent below.
    Mask {
        /// `alphaCutoff` (default 0.5).
        cutoff: f32,
    },
    /// BLEND: alpha is the coverage, composited over what lies behind.
    Blend,
}

/// A glTF material (or the specification's default material for primitives without one).
#[derive(Clone, Debug)]
pub struct GltfMaterial {
    /// `name`, else `materials[i]`, else "default material".
    pub name: String,
    /// Index in the file's `materials`; None for the default material.
    pub index: Option<usize>,
    /// `baseColorFactor`, linear RGBA.
    pub base_color_factor: [f32; 4],
    /// `baseColorTexture` (sRGB).
    pub base_color_texture: Option<TextureSlot>,
    /// `metallicFactor`.
    pub metallic_factor: f32,
    /// `roughnessFactor` (perceptual; α = roughness²).
    pub roughness_factor: f32,
    /// `metallicRoughnessTexture` (B metal, G roughness; linear).
    pub metallic_roughness_texture: Option<TextureSlot>,
    /// `normalTexture` (tangent space, linear).
    pub normal_texture: Option<TextureSlot>,
    /// `normalTexture.scale`.
    pub normal_scale: f32,
    /// `occlusionTexture` (R; linear).
    pub occlusion_texture: Option<TextureSlot>,
    /// `occlusionTexture.strength`.
    pub occlusion_strength: f32,
    /// `emissiveFactor` × KHR_materials_emissive_strength, linear RGB in the map's units.
    pub emissive_factor: [f32; 3],
    /// `emissiveTexture` (sRGB).
    pub emissive_texture: Option<TextureSlot>,
    /// `alphaMode` with its cutoff.
    pub alpha_mode: AlphaMode,
    /// `doubleSided`: back faces are shaded with the normal flipped; else culled.
    pub double_sided: bool,
}

/// A material's values at one surface point.
#[derive(Clone, Debug)]
pub struct MaterialSample {
    /// The BRDF there ([`Material::Gltf`]).
    pub bsdf: Material,
    /// Coverage in [0, 1] (1 for OPAQUE; 0 or 1 for MASK).
    pub alpha: f32,
    /// Emitted radiance, linear RGB.
    pub emission: [f32; 3],
    /// Ambient occlusion in [0, 1] (1 without an occlusion texture).
    pub occlusion: f32,
    /// The tangent-space normal (x, y scaled, unnormalised), where there is a normal map.
    pub normal_ts: Option<[f32; 3]>,
}

impl GltfMaterial {
    /// The specification's default material: white, metallic 1, roughness 1, opaque,
    /// single-sided.
    pub fn default_material() -> GltfMaterial {
        GltfMaterial {
            name: "default material".into(),
            index: None,
            base_color_factor: [1.0; 4],
            base_color_texture: None,
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive_factor: [0.0; 3],
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
        }
    }

    /// The bound textures with their slot names (`baseColorTexture`, …).
    pub fn textures(&self) -> impl Iterator<Item = (&'static str, &TextureSlot)> {
        [
            ("baseColorTexture", &self.base_color_texture),
            ("metallicRoughnessTexture", &self.metallic_roughness_texture),
            ("normalTexture", &self.normal_texture),
            ("occlusionTexture", &self.occlusion_texture),
            ("emissiveTexture", &self.emissive_texture),
        ]
        .into_iter()
        .filter_map(|(n, s)| s.as_ref().map(|s| (n, s)))
    }

    /// The BRDF of the factors alone (what renderers without textures use).
    pub fn factors(&self) -> Material {
        Material::Gltf {
            base_color: [0, 1, 2].map(|c| self.base_color_factor[c].clamp(0.0, 1.0) as f64),
            metallic: self.metallic_factor.clamp(0.0, 1.0) as f64,
            roughness: self.roughness_factor.clamp(0.0, 1.0) as f64,
        }
    }

    /// The material at each vertex of `mesh` as rays between objects read it (the
    /// real-time renderer's hits, which cannot read the textures): base colour (linear
    /// RGB, × factor × COLOR_0), metallic and roughness, 5 floats per vertex — the mean of
    /// [`GltfMaterial::at`] at the vertex's coordinates and at the centroids of the
    /// triangles around it (a prefilter over the vertex's neighbourhood: texture detail
    /// finer than the mesh averages out instead of aliasing).
    pub fn vertex_materials(&self, mesh: &crate::mesh::Mesh) -> Vec<f32> {
        let n = mesh.positions.len();
        let uv_of = |uv: &[[f32; 2]], i: usize| uv.get(i).copied().unwrap_or([0.0; 2]);
        let color_of = |i: usize| mesh.colors.get(i).copied().unwrap_or([1.0; 4]);
        let mut sum = vec![[0.0f64; 5]; n];
        let mut count = vec![0u32; n];
        let mut add = |v: usize, uv: [[f32; 2]; 2], color: [f32; 4]| {
            if let Material::Gltf {
                base_color,
                metallic,
                roughness,
            } = self.at(&uv, color).bsdf
            {
                let s = &mut sum[v];
                for c in 0..3 {
                    s[c] += base_color[c];
                }
                s[3] += metallic;
                s[4] += roughness;
                count[v] += 1;
            }
        };
        for v in 0..n {
            add(v, [uv_of(&mesh.uv0, v), uv_of(&mesh.uv1, v)], color_of(v));
        }
        for t in &mesh.indices {
            let [a, b, c] = t.map(|i| i as usize);
            let mean2 = |uv: &[[f32; 2]]| {
                let (p, q, r) = (uv_of(uv, a), uv_of(uv, b), uv_of(uv, c));
                [(p[0] + q[0] + r[0]) / 3.0, (p[1] + q[1] + r[1]) / 3.0]
            };
            let centroid = [mean2(&mesh.uv0), mean2(&mesh.uv1)];
            let (ca, cb, cc) = (color_of(a), color_of(b), color_of(c));
            let color = std::array::from_fn(|k| (ca[k] + cb[k] + cc[k]) / 3.0);
            for v in [a, b, c] {
                add(v, centroid, color);
            }
        }
        sum.iter()
            .zip(&count)
            .flat_map(|(s, &k)| s.map(|x| (x / k.max(1) as f64) as f32))
            .collect()
    }

    /// Whether any of the five core textures is bound.
    pub fn has_textures(&self) -> bool {
        [
            &self.base_color_texture,
            &self.metallic_roughness_texture,
            &self.normal_texture,
            &self.occlusion_texture,
            &self.emissive_texture,
        ]
        .iter()
        .any(|t| t.is_some())
    }

    /// The coverage at a point (what [`GltfMaterial::at`] gives as `alpha`), reading only
    /// the base colour's alpha: 1 for OPAQUE, 0 or 1 by the cutoff for MASK, the alpha for
    /// BLEND.
    pub fn coverage(&self, uv: &[[f32; 2]; 2], color: [f32; 4]) -> f32 {
        if self.alpha_mode == AlphaMode::Opaque {
            return 1.0;
        }
        let texel = self
            .base_color_texture
            .as_ref()
            .map_or(1.0, |t| t.sample(uv, Encoding::Srgb)[3]);
        self.coverage_of(self.base_color_factor[3] * color[3] * texel)
    }

    /// The coverage of base-colour alpha `a` under the alpha mode.
    fn coverage_of(&self, a: f32) -> f32 {
        match self.alpha_mode {
            AlphaMode::Opaque => 1.0,
            AlphaMode::Mask { cutoff } => {
                if a >= cutoff {
                    1.0
                } else {
                    0.0
                }
            }
            AlphaMode::Blend => a.clamp(0.0, 1.0),
        }
    }

    /// The material at a point with texture coordinates `uv` (TEXCOORD_0, _1) and vertex
    /// colour `color` (COLOR_0, white where absent).
    pub fn at(&self, uv: &[[f32; 2]; 2], color: [f32; 4]) -> MaterialSample {
        let mut base = self.base_color_factor;
        for c in 0..4 {
            base[c] *= color[c];
        }
        if let Some(t) = &self.base_color_texture {
            let v = t.sample(uv, Encoding::Srgb);
            for c in 0..4 {
                base[c] *= v[c];
            }
        }
        let (mut metallic, mut roughness) = (self.metallic_factor, self.roughness_factor);
        if let Some(t) = &self.metallic_roughness_texture {
            let v = t.sample(uv, Encoding::Linear);
            metallic *= v[2];
            roughness *= v[1];
        }
        let mut emission = self.emissive_factor;
        if let Some(t) = &self.emissive_texture {
            let v = t.sample(uv, Encoding::Srgb);
            for c in 0..3 {
                emission[c] *= v[c];
            }
        }
        let occlusion = self.occlusion_texture.as_ref().map_or(1.0, |t| {
            1.0 + self.occlusion_strength * (t.sample(uv, Encoding::Linear)[0] - 1.0)
        });
        let normal_ts = self.normal_texture.as_ref().map(|t| {
            let v = t.sample(uv, Encoding::Linear);
            [
                (2.0 * v[0] - 1.0) * self.normal_scale,
                (2.0 * v[1] - 1.0) * self.normal_scale,
                2.0 * v[2] - 1.0,
            ]
        });
        let alpha = self.coverage_of(base[3]);
        MaterialSample {
            bsdf: Material::Gltf {
                base_color: [0, 1, 2].map(|c| base[c].clamp(0.0, 1.0) as f64),
                metallic: metallic.clamp(0.0, 1.0) as f64,
                roughness: roughness.clamp(0.0, 1.0) as f64,
            },
            alpha,
            emission,
            occlusion: occlusion.clamp(0.0, 1.0),
            normal_ts,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slot(rgba: [u8; 4], tex_coord: u32) -> Option<TextureSlot> {
        Some(TextureSlot {
            texture: Arc::new(Texture::solid(rgba)),
            tex_coord,
        })
    }

    #[test]
    fn channels_follow_the_specification() {
        let mut m = GltfMaterial::default_material();
        m.base_color_factor = [0.5, 1.0, 1.0, 1.0];
        m.base_color_texture = slot([255, 188, 0, 255], 0);
        m.metallic_factor = 0.5;
        m.roughness_factor = 0.8;
        // R (occlusion) 0.2, G roughness 1.0, B metallic 0.6.
        m.metallic_roughness_texture = slot([51, 255, 153, 255], 1);
        m.occlusion_texture = m.metallic_roughness_texture.clone();
        m.occlusion_strength = 0.5;
        m.normal_texture = slot([255, 128, 255, 255], 0);
        m.normal_scale = 0.5;
        let s = m.at(&[[0.5, 0.5], [0.5, 0.5]], [1.0, 1.0, 0.5, 1.0]);
        let Material::Gltf {
            base_color,
            metallic,
            roughness,
        } = s.bsdf
        else {
            panic!("not a glTF BRDF");
        };
        assert!((base_color[0] - 0.5).abs() < 1e-6);
        assert!((base_color[1] - 0.50289).abs() < 1e-4);
        assert_eq!(base_color[2], 0.0);
        assert!((metallic - 0.3).abs() < 1e-6 && (roughness - 0.8).abs() < 1e-6);
        assert!((s.occlusion - 0.6).abs() < 1e-6);
        let n = s.normal_ts.unwrap();
        assert!(
            (n[0] - 0.5).abs() < 1e-6 && (n[1] - 0.5 * (2.0 * 128.0 / 255.0 - 1.0)).abs() < 1e-6
        );
    }

    #[test]
    fn mask_cuts_at_the_cutoff_and_blend_keeps_coverage() {
        let mut m = GltfMaterial::default_material();
        m.base_color_factor = [1.0, 1.0, 1.0, 0.4];
        m.alpha_mode = AlphaMode::Mask { cutoff: 0.5 };
        assert_eq!(m.at(&[[0.0; 2]; 2], [1.0; 4]).alpha, 0.0);
        m.alpha_mode = AlphaMode::Mask { cutoff: 0.4 };
        assert_eq!(m.at(&[[0.0; 2]; 2], [1.0; 4]).alpha, 1.0);
        m.alpha_mode = AlphaMode::Blend;
        assert!((m.at(&[[0.0; 2]; 2], [1.0; 4]).alpha - 0.4).abs() < 1e-7);
    }

    #[test]
    fn vertex_materials_average_the_texels_around_each_vertex() {
        use crate::texture::Texture;
        // A quad whose base colour texture is black on the left half, white on the
        // right (linear codes 0 and 255 decode to 0 and 1 either way), nearest.
        let mut tex = Texture {
            width: 2,
            height: 1,
            rgba8: vec![0, 0, 0, 255, 255, 255, 255, 255],
            ..Texture::solid([0; 4])
        };
        tex.sampler.mag_nearest = true;
        let mut m = GltfMaterial::default_material();
        m.metallic_factor = 0.25;
        m.roughness_factor = 0.5;
        m.base_color_texture = Some(TextureSlot {
            texture: std::sync::Arc::new(tex),
            tex_coord: 0,
        });
        let mesh = crate::mesh::Mesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            normals: vec![[0.0, 0.0, 1.0]; 4],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            uv0: vec![[0.01, 0.5], [0.99, 0.5], [0.99, 0.5], [0.01, 0.5]],
            ..Default::default()
        };
        let v = m.vertex_materials(&mesh);
        assert_eq!(v.len(), 4 * 5);
        // Vertex 0: its own texel (black) and the centroids of both triangles (u = 0.663
        // and 0.337: white, black): 1/3. Vertex 1: white and triangle 0's centroid
        // (white): 1. Vertex 2: white, both centroids: 2/3. Vertex 3: black, triangle
        // 1's (black): 0.
        let want = [1.0 / 3.0, 1.0, 2.0 / 3.0, 0.0];
        for (k, w) in want.iter().enumerate() {
            let got = &v[5 * k..5 * k + 5];
            assert!((got[0] - w).abs() < 1e-6, "vertex {k}: {got:?}");
            assert_eq!(got[0], got[1]);
            assert_eq!((got[3], got[4]), (0.25, 0.5));
        }
    }
}
