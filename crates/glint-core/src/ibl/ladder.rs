//! Roughness ladders: which roughness each mip level of a prefiltered specular cube holds,
//! and the inverse lookup a renderer uses to pick the (fractional) level for a material.
//! A bake and the runtime that reads it must use the same ladder; every bundle names its
//! ladder in bake.json and in the KTX2 metadata (docs/conventions.md, "Roughness per mip").
//!
//! Roughness here is the microfacet parameter the lobe is filtered with: Beckmann m or
//! GGX α. Engines that expose a *perceptual* roughness r use α = r².

/// Face size of the last level of a [`RoughnessLadder::TexelMatched`] chain, where its
/// roughness reaches 1.
pub const TEXEL_MATCHED_LAST_FACE: usize = 4;

/// A roughness ladder of an L-level chain (level 0 is always the unfiltered mirror map).
/// There is no default: a bake names the ladder its reader uses (`Target::ladder`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoughnessLadder {
    /// Linear in roughness: level k holds roughness k/(L−1) (Beckmann m or GGX α); a
    /// renderer reads level m·(L−1). No target bakes it; the tests and benches compare
    /// the other ladders with it.
    Linear,
    /// glint's principled ladder (`--target glint` and the real-time renderer): the chain
    /// ends at 4×4 faces; level 0 is the mirror map and level k ≥ 1 of L holds roughness
    /// 2^(k−(L−1)), doubling per level, so that every level's lobe (α ≈ 4/s for faces of
    /// s texels) spans about two of its texels — fine levels are not wasted on wide lobes
    /// nor wide lobes crammed into coarse ones. The lookup is the exact inverse: level
    /// α/α₁ below α₁ = 2^(2−L) (between the mirror map and level 1), else (L−1) + log₂ α.
    TexelMatched,
    /// Linear in perceptual roughness, α = r²: level k holds α = (k/(L−1))², the runtime
    /// reads level r·(L−1) = √α·(L−1). What Bevy (environment_map.wesl,
    /// `radiance_level = perceptual_roughness * (levels − 1)`) and the Khronos glTF Sample
    /// Viewer (ibl.glsl `getIBLRadianceGGX`, `lod = roughness * (u_MipCount − 1)`) read.
    PerceptualLinear,
    /// Filament's: level k of L holds perceptual roughness r = 1 − √(1 − k/(L−1)), GGX
    /// α = r² (cmgen.cpp `lodToPerceptualRoughness`), and the runtime reads level
    /// (L−1)·r·(2 − r) (light_indirect.fs `perceptualRoughnessToLod`, with
    /// `iblRoughnessOneLevel` = levels − 1), its exact inverse.
    FilamentQuadratic,
}

impl RoughnessLadder {
    /// Roughness (Beckmann m or GGX α) held by level `k` of a `levels`-level chain.
    pub fn roughness(self, k: usize, levels: usize) -> f64 {
        if levels <= 1 {
            return 0.0;
        }
        let t = k as f64 / (levels - 1) as f64;
        match self {
            RoughnessLadder::Linear => t,
            RoughnessLadder::PerceptualLinear => t * t,
            RoughnessLadder::FilamentQuadratic => (1.0 - (1.0 - t).max(0.0).sqrt()).powi(2),
            RoughnessLadder::TexelMatched if k == 0 => 0.0,
            RoughnessLadder::TexelMatched => (k as f64 - (levels - 1) as f64).exp2(),
        }
    }

    /// The fractional level a runtime reads for roughness `alpha` (the exact inverse of
    /// [`RoughnessLadder::roughness`] between levels), clamped to the chain.
    pub fn level(self, alpha: f64, levels: usize) -> f64 {
        if levels <= 1 {
            return 0.0;
        }
        let last = (levels - 1) as f64;
        let t = match self {
            RoughnessLadder::Linear => alpha,
            RoughnessLadder::PerceptualLinear => alpha.max(0.0).sqrt(),
            RoughnessLadder::FilamentQuadratic => {
                let r = alpha.max(0.0).sqrt().min(1.0);
                r * (2.0 - r)
            }
            RoughnessLadder::TexelMatched => {
                let alpha_1 = (1.0 - last).exp2();
                let level = if alpha <= alpha_1 {
                    alpha.max(0.0) / alpha_1
                } else {
                    last + alpha.log2()
                };
                return level.clamp(0.0, last);
            }
        };
        (t * last).clamp(0.0, last)
    }

    /// The name written into bake.json (`roughness_ladder`).
    pub fn name(self) -> &'static str {
        match self {
            RoughnessLadder::Linear => "linear",
            RoughnessLadder::PerceptualLinear => "perceptual-linear",
            RoughnessLadder::FilamentQuadratic => "filament-quadratic",
            RoughnessLadder::TexelMatched => "texel-matched",
        }
    }

    /// One line defining the ladder (bake.json `roughness_mapping`, KTX2 metadata).
    pub fn description(self) -> &'static str {
        match self {
            RoughnessLadder::Linear => "level k of L: r = k/(L-1); Beckmann m or GGX alpha = r",
            RoughnessLadder::PerceptualLinear => {
                "level k of L: perceptual roughness r = k/(L-1), GGX alpha = r^2; \
read at level r*(L-1)"
            }
            RoughnessLadder::FilamentQuadratic => {
                "level k of L: perceptual roughness r = 1 - sqrt(1 - k/(L-1)), GGX alpha = r^2; \
read at level (L-1)*r*(2-r)"
            }
            RoughnessLadder::TexelMatched => {
                "level 0: mirror; level k >= 1 of L: r = 2^(k-(L-1)) (Beckmann m or GGX alpha; \
the chain ends at 4x4 faces, r = 1); read at level r/r1 below r1 = 2^(2-L), else (L-1) + log2(r)"
            }
        }
    }
}
