//! Image-based-lighting bake stages (Karis 2013 split sum): the specular prefilter of the
//! environment, irradiance cube maps, and the DFG table. Each stage is a pure function of
//! its inputs; `glint bake` writes their results as one bundle.

pub mod bundle;
pub mod cubemap;
pub mod dfg;
pub mod irradiance;
pub mod ladder;
pub mod prefilter;
pub mod target;

pub use cubemap::CubeMips;
pub use ladder::RoughnessLadder;
