//! glint-core: environment maps, spherical harmonics and their reference integrals.
//!
//! No GPU or window dependencies. Conventions (world frame, lat-long mapping, cube faces,
//! SH basis) are fixed once in `docs/conventions.md`; every module cites them where it
//! uses them.
//!
//! Data flow: [`decode`] (file → linear [`RgbImage`]) → [`envmap`] (layout: texel ↔
//! direction, exact solid angles, lookup) → [`sh`] (projection, irradiance, rotation,
//! windowing) → [`reference`] (brute-force integrals that check the fast path) and
//! [`encode`] (atomic writers).

pub mod brdf;
pub mod decode;
pub mod encode;
pub mod envmap;
pub mod error;
pub mod ibl;
pub mod image;
pub mod reference;
pub mod sh;
pub mod sphere;
#[doc(hidden)]
pub mod testing;

pub use error::{Error, Result};
pub use image::RgbImage;
