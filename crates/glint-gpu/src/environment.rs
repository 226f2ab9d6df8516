//! What the real-time renderer needs from an environment map, baked on the CPU with
//! glint-core (or on the GPU, [`crate::bake`]): the lat-long map itself (skybox and
//! mirror/refraction lookups, with its row placement), its SH radiance coefficients (map
//! frame), prefiltered specular cubes (one per microfacet model in use; level k holds
//! roughness k/(levels − 1)) and the DFG tables of both models.

use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::scattering::{TABLE_SAMPLES, TABLE_SIZE};
use glint_core::brdf::EnergyCompensation;
use glint_core::envmap::{EnvMap, LatLongRows, Layout};
use glint_core::ibl::cubemap::CubeMips;
use glint_core::ibl::dfg::{dfg_table, DfgTable};
use glint_core::ibl::ladder::TEXEL_MATCHED_LAST_FACE;
use glint_core::ibl::prefilter::{prefilter, PrefilterParams};
use glint_core::ibl::RoughnessLadder;
use glint_core::sh::{project, ShCoeffs};
use glint_core::{Result, RgbImage};

/// Bake settings.
#[derive(Clone, Copy, Debug)]
pub struct EnvOptions {
    /// Edge of the prefiltered cube's level 0 (power of two).
    pub cube_size: usize,
    /// Importance samples per prefiltered texel.
    pub samples: u32,
    /// DFG table edge.
    pub dfg_size: usize,
    /// SH order of the lighting (diffuse irradiance and PRT), 0..=8.
    pub sh_order: usize,
    /// Widest lat-long map kept for the skybox (wider maps are resampled).
    pub max_sky_width: usize,
}

impl Default for EnvOptions {
    fn default() -> Self {
        EnvOptions {
            cube_size: 256,
            samples: 512,
            dfg_size: 64,
            sh_order: 2,
            max_sky_width: 4096,
        }
    }
}

/// The baked environment.
#[derive(Clone, Debug)]
pub struct BakedEnvironment {
    /// The lat-long map (map frame) and its row placement.
    pub latlong: RgbImage,
    /// Row placement of `latlong` (docs/conventions.md).
    pub rows: LatLongRows,
    /// SH radiance coefficients in the map frame.
    pub sh: ShCoeffs,
    /// Prefiltered cubes, one per model in use.
    pub specular: Vec<(Distribution, CubeMips)>,
    /// Where some extracted lights keep their specular in the map but a uniform disc
    /// stands for them (`DistantLight::specular_in_map` with a `shape_error` < 1): the
    /// same cubes prefiltered from the map without any extracted light, which the split
    /// sum reads instead of `specular` as far as a lobe is wide enough for the disc to
    /// stand for the source (render/surface.wgsl's `disc_share`); the same models in the
    /// same order.
    pub specular_without_lights: Option<Vec<(Distribution, CubeMips)>>,
    /// DFG tables: [Beckmann, GGX].
    pub dfg: [DfgTable; 2],
}

/// Index of a model in the DFG array and the shader's `kind.y`.
pub fn model_index(d: Distribution) -> usize {
    match d {
        Distribution::Beckmann => 0,
        Distribution::Ggx => 1,
    }
}

/// The maps a bake reads: the SH (diffuse light) from `diffuse`, the prefiltered cubes and
/// the lat-long map from `specular`. One map is both; they differ where extracted lights
/// keep their specular in the map (glint_core::lights::Extraction::specular_residual).
#[derive(Clone, Copy)]
pub struct BakeSources<'a> {
    /// The map the SH are projected from.
    pub diffuse: &'a EnvMap,
    /// The map the specular cubes are prefiltered from.
    pub specular: &'a EnvMap,
    /// The map without any extracted light, prefiltered as well into
    /// [`BakedEnvironment::specular_without_lights`] where disc-like lights share their
    /// reflections with their discs (glint_gpu::uniforms::disc_shares_specular).
    pub specular_without_lights: Option<&'a EnvMap>,
}

impl<'a> From<&'a EnvMap> for BakeSources<'a> {
    fn from(env: &'a EnvMap) -> Self {
        BakeSources {
            diffuse: env,
            specular: env,
            specular_without_lights: None,
        }
    }
}

/// The DFG table of `dist` with `size`² entries of [`TABLE_SAMPLES`] half vectors: the
/// process's shared table (glint_core::brdf::EnergyCompensation, the path tracer's E_ss)
/// at its size, integrated here otherwise.
fn dfg_of(size: usize, dist: Distribution) -> DfgTable {
    if size == TABLE_SIZE {
        EnergyCompensation::get().table(dist).clone()
    } else {
        dfg_table(size, dist, TABLE_SAMPLES)
    }
}

impl BakedEnvironment {
    /// Bakes `env` (one map, or [`BakeSources`]) for the models in `models` (at least
    /// Beckmann is always baked) with glint-core on the CPU.
    pub fn bake<'a>(
        env: impl Into<BakeSources<'a>>,
        models: &[Distribution],
        opts: EnvOptions,
    ) -> Result<BakedEnvironment> {
        Self::bake_with(
            env.into(),
            models,
            opts,
            &|ll, order| Ok(project(ll, order)),
            &|source, params| Ok(prefilter(source, params)?.0),
        )
    }

    /// [`BakedEnvironment::bake`] with the SH projection and the specular prefilter supplied
    /// (the GPU baker passes its compute passes).
    pub fn bake_with(
        env: BakeSources,
        models: &[Distribution],
        opts: EnvOptions,
        project_sh: &dyn Fn(&EnvMap, usize) -> Result<ShCoeffs>,
        prefilter_cube: &dyn Fn(&CubeMips, PrefilterParams) -> Result<CubeMips>,
    ) -> Result<BakedEnvironment> {
        let ll = lat_long(env.specular, opts.max_sky_width)?;
        let sh = if std::ptr::eq(env.diffuse, env.specular) {
            project_sh(&ll, opts.sh_order)?
        } else {
            project_sh(&lat_long(env.diffuse, opts.max_sky_width)?, opts.sh_order)?
        };
        let mut wanted = vec![Distribution::Beckmann];
        for m in models {
            if !wanted.contains(m) {
                wanted.push(*m);
            }
        }
        // One prefiltered cube per wanted model from the lat-long map `ll`.
        let cubes = |ll: &EnvMap| -> Result<Vec<(Distribution, CubeMips)>> {
            let source = CubeMips::from_env(ll, opts.cube_size)?;
            let mut out = vec![];
            for &distribution in &wanted {
                let params = PrefilterParams {
                    size: opts.cube_size,
                    samples: opts.samples,
                    // A fixed count: the real-time tolerances were measured with it.
                    error_target: 0.0,
                    distribution,
                    ladder: RoughnessLadder::TexelMatched,
                    min_face: TEXEL_MATCHED_LAST_FACE.min(opts.cube_size),
                };
                out.push((distribution, prefilter_cube(&source, params)?));
            }
            Ok(out)
        };
        let specular = cubes(&ll)?;
        let specular_without_lights = match env.specular_without_lights {
            Some(map) => Some(cubes(&lat_long(map, opts.max_sky_width)?)?),
            None => None,
        };
        Ok(BakedEnvironment {
            rows: ll.rows(),
            latlong: ll.images()[0].clone(),
            sh,
            specular,
            specular_without_lights,
            dfg: [
                dfg_of(opts.dfg_size, Distribution::Beckmann),
                dfg_of(opts.dfg_size, Distribution::Ggx),
            ],
        })
    }

    /// Number of mip levels of the prefiltered cubes.
    pub fn levels(&self) -> usize {
        self.specular[0].1.levels.len()
    }

    /// Edge of level 0 of the prefiltered cubes.
    pub fn cube_size(&self) -> usize {
        self.specular[0].1.size()
    }

    /// First array layer (of 6 per model) of `model`'s prefiltered cube; models that were
    /// not baked fall back to the first cube.
    pub fn layer_base(&self, model: Distribution) -> usize {
        6 * self
            .specular
            .iter()
            .position(|(d, _)| *d == model)
            .unwrap_or(0)
    }
}

/// `env` as a lat-long map no wider than `max_width` (its own rows kept when it is one).
pub fn lat_long(env: &EnvMap, max_width: usize) -> Result<EnvMap> {
    if env.layout() == Layout::LatLong && env.images()[0].width <= max_width {
        return Ok(env.clone());
    }
    let w = if env.layout() == Layout::LatLong {
        max_width
    } else {
        (4 * env.images()[0].width).min(max_width)
    };
    env.convert(Layout::LatLong, w, env.rows())
}
