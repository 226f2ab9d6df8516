//! glint-core: environment maps, spherical harmonics and their reference integrals.
//!
//! No GPU or window dependencies. Conventions (world frame, lat-long mapping, cube faces,
//! SH basis) are fixed once in `docs/conventions.md`; every module cites them where it
//! uses them.
//!
//! Data flow: [`decode`] (file → linear [`RgbImage`]) → [`envmap`] (layout: texel ↔
//! direction, exact solid angles, lookup) → [`sh`] (projection, irradiance, rotation,
//! windowing) → [`mod@reference`] (brute-force integrals that check the fast path) and
//! [`encode`] (atomic writers); [`ibl`] bakes the whole bundle (`ibl::bundle`).
//!
//! # Quickstart
//! ```
//! use glint_core::envmap::{EnvMap, LoadOptions};
//! use glint_core::ibl::bundle::{bake_bundle, BundleSettings};
//!
//! // Load a map (any format and layout; here the bundled lat-long .hdr).
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/venice_sunset_1k.hdr");
//! let map = EnvMap::load(path.as_ref(), LoadOptions::default())?.env;
//!
//! // Order-2 SH radiance, and the irradiance straight up (world +Y).
//! let sh = glint_core::sh::project(&map, 2);
//! let e_up = sh.to_irradiance().eval([0.0, 1.0, 0.0]);
//! assert!(e_up.iter().all(|&e| e > 0.0));
//!
//! // A small IBL bundle in memory (write it with `ibl::bundle::write_bundle`).
//! let settings = BundleSettings { size: 16, samples: 16, lut_size: 16, ..Default::default() };
//! let bundle = bake_bundle(&map, settings, None, &|_stage| {})?;
//! assert_eq!(bundle.specular.levels.len(), 3); // 16², 8², 4² (docs/conventions.md)
//! # Ok::<(), glint_core::Error>(())
//! ```

#![warn(missing_docs)]

pub mod brdf;
pub mod decode;
pub mod encode;
pub mod envmap;
pub mod error;
pub mod files;
pub mod ibl;
pub mod image;
pub mod lights;
pub mod limits;
pub mod portable;
pub mod reference;
pub mod sh;
pub mod sphere;
#[doc(hidden)]
pub mod testing;

pub use error::{Error, Result};
pub use image::RgbImage;
