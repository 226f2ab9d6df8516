//! Resource limits on sizes that come from input, checked before anything is allocated.
//!
//! The defaults keep a hostile or mistaken file from taking the machine's memory; a user
//! with a larger map or image raises them (the CLI's `--max-texels`, `--max-side`,
//! `--max-image-side`, `--max-spp`; docs/robustness.md) up to [`Limits::CEILING`], which
//! is what the code is built for (`usize` offsets, `u32` GPU sizes). The limits are
//! process-wide: set once at start-up, read by every decoder and scene loader.

use crate::{Error, Result};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

/// How messages name a limit (a [`Limits`] field name such as `max_side`): the front end
/// sets it once ([`set_naming`]; the CLI names its flag, `--max-side`), else the field.
static NAMING: OnceLock<fn(&str) -> String> = OnceLock::new();

/// Sets how messages name the limits (once per process; later calls change nothing).
pub fn set_naming(naming: fn(&str) -> String) {
    let _ = NAMING.set(naming);
}

/// The name of limit `field` ([`Limits`]' field name) as messages give it.
pub fn name(field: &str) -> String {
    match NAMING.get() {
        Some(f) => f(field),
        None => format!("the {field} limit"),
    }
}

/// The limits in force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest width or height of a decoded image, texels.
    pub max_side: u64,
    /// Largest texel count of a decoded image (3 × 4 bytes each once decoded).
    pub max_texels: u64,
    /// Largest width or height of a rendered image (`--size`, scene files), pixels.
    pub max_image_side: u64,
    /// Largest samples per pixel in a scene file.
    pub max_spp: u64,
}

impl Limits {
    /// The defaults: 32768 per side and 2²⁷ texels (16384×8192, 1.5 GiB as f32 RGB)
    /// for decoded images, 16384 per side for renders, 2²⁰ spp.
    pub const DEFAULT: Limits = Limits {
        max_side: 32768,
        max_texels: 1 << 27,
        max_image_side: 16384,
        max_spp: 1 << 20,
    };

    /// The most each limit may be raised to: 65536 per side and 2³² texels (48 GiB as
    /// f32 RGB) for decoded images, 65536 per side for renders, 2³⁰ spp.
    pub const CEILING: Limits = Limits {
        max_side: 65536,
        max_texels: 1 << 32,
        max_image_side: 65536,
        max_spp: 1 << 30,
    };

    /// Checks every field against 1..=[`Limits::CEILING`].
    pub fn check(&self) -> Result<()> {
        let c = Limits::CEILING;
        for (name, v, max) in [
            ("max_side", self.max_side, c.max_side),
            ("max_texels", self.max_texels, c.max_texels),
            ("max_image_side", self.max_image_side, c.max_image_side),
            ("max_spp", self.max_spp, c.max_spp),
        ] {
            if !(1..=max).contains(&v) {
                return Err(Error::Invalid(format!(
                    "{} {v} is out of range 1..={max}",
                    self::name(name)
                )));
            }
        }
        Ok(())
    }
}

static MAX_SIDE: AtomicU64 = AtomicU64::new(Limits::DEFAULT.max_side);
static MAX_TEXELS: AtomicU64 = AtomicU64::new(Limits::DEFAULT.max_texels);
static MAX_IMAGE_SIDE: AtomicU64 = AtomicU64::new(Limits::DEFAULT.max_image_side);
static MAX_SPP: AtomicU64 = AtomicU64::new(Limits::DEFAULT.max_spp);

/// The limits in force ([`Limits::DEFAULT`] unless [`set`] changed them).
pub fn current() -> Limits {
    Limits {
        max_side: MAX_SIDE.load(Ordering::Relaxed),
        max_texels: MAX_TEXELS.load(Ordering::Relaxed),
        max_image_side: MAX_IMAGE_SIDE.load(Ordering::Relaxed),
        max_spp: MAX_SPP.load(Ordering::Relaxed),
    }
}

/// Puts `limits` in force for the whole process, after [`Limits::check`].
pub fn set(limits: Limits) -> Result<()> {
    limits.check()?;
    MAX_SIDE.store(limits.max_side, Ordering::Relaxed);
    MAX_TEXELS.store(limits.max_texels, Ordering::Relaxed);
    MAX_IMAGE_SIDE.store(limits.max_image_side, Ordering::Relaxed);
    MAX_SPP.store(limits.max_spp, Ordering::Relaxed);
    Ok(())
}
