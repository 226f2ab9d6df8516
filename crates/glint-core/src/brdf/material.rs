//! The materials every renderer shares, with the meanings of
//! ../shared/references/cases.json:
//!
//! | type | parameters | BRDF |
//! |---|---|---|
//! | `diffuse` | albedo (RGB) | albedo/π |
//! | `cooktorrance` | m, f0 (RGB), model | F·D·G / (4 (n·l)(n·v)) |
//! | `paper` | kd (RGB), ks, m, f0 (RGB), model | kd/π + ks·F·D·G / (4 (n·l)(n·v)) |
//! | `dielectric` | ior | smooth glass: Fresnel reflection + refraction (delta) |
//! | `gltf` | base_color (RGB), metallic, roughness | glTF 2.0 metallic-roughness (brdf/gltf.rs) |
//!
//! `model` is `beckmann` (default: Beckmann D, Cook–Torrance G, the paper and the
//! references) or `ggx` (GGX D, height-correlated Smith G); m is the Beckmann RMS slope or
//! the GGX α. F is Schlick's with the given f0.

use super::microfacet::{specular, Distribution};
use super::Lobes;
use crate::{Error, Result};
use glam::DVec3;
use std::f64::consts::FRAC_1_PI;

/// A surface material.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// Lambertian.
    Diffuse {
        /// Diffuse albedo (linear RGB, 0..1).
        albedo: [f64; 3],
    },
    /// Cook–Torrance metal (no diffuse part).
    CookTorrance {
        /// Roughness: Beckmann m or GGX α.
        m: f64,
        /// Fresnel reflectance at normal incidence (Schlick), linear RGB.
        f0: [f64; 3],
        /// Microfacet distribution.
        model: Distribution,
    },
    /// The paper's mix: ambient + Lambert k_d + k_s Cook–Torrance.
    Paper {
        /// Diffuse albedo k_d (linear RGB).
        kd: [f64; 3],
        /// Specular weight k_s.
        ks: f64,
        /// Roughness: Beckmann m or GGX α.
        m: f64,
        /// Fresnel reflectance at normal incidence, linear RGB.
        f0: [f64; 3],
        /// Microfacet distribution.
        model: Distribution,
    },
    /// Smooth dielectric (glass): Fresnel reflection and refraction.
    Dielectric {
        /// Index of refraction (inside / outside).
        ior: f64,
    },
    /// glTF 2.0 `pbrMetallicRoughness` (the specification's Appendix B; brdf/gltf.rs):
    /// GGX with α = roughness², height-correlated Smith, Schlick F with
    /// F0 = mix(0.04, base_color, metallic), and the dielectric's diffuse.
    Gltf {
        /// Base colour, linear RGB in [0, 1].
        base_color: [f64; 3],
        /// Metalness in [0, 1].
        metallic: f64,
        /// Perceptual roughness in [0, 1] (α = roughness²).
        roughness: f64,
    },
}

fn rgb(v: &serde_json::Value, field: &str, ctx: &str) -> Result<[f64; 3]> {
    let bad = || {
        Error::Invalid(format!(
            "{ctx}: material field '{field}' must be a number or [r, g, b] in [0, 1]"
        ))
    };
    let c = match v.get(field) {
        Some(serde_json::Value::Number(n)) => [n.as_f64().ok_or_else(bad)?; 3],
        Some(serde_json::Value::Array(a)) if a.len() == 3 => {
            let mut c = [0.0; 3];
            for (i, x) in a.iter().enumerate() {
                c[i] = x.as_f64().ok_or_else(bad)?;
            }
            c
        }
        Some(_) => return Err(bad()),
        None => {
            return Err(Error::Invalid(format!(
                "{ctx}: material lacks field '{field}'"
            )))
        }
    };
    if c.iter().any(|x| !(0.0..=1.0).contains(x)) {
        return Err(bad());
    }
    Ok(c)
}

fn number(v: &serde_json::Value, field: &str, ctx: &str) -> Result<f64> {
    v.get(field)
        .ok_or_else(|| Error::Invalid(format!("{ctx}: material lacks field '{field}'")))?
        .as_f64()
        .ok_or_else(|| Error::Invalid(format!("{ctx}: material field '{field}' must be a number")))
}

/// Checks a roughness value.
pub fn check_roughness(m: f64, ctx: &str) -> Result<f64> {
    if !(m > 0.0 && m <= 2.0) {
        return Err(Error::Invalid(format!(
            "{ctx}: roughness m = {m} is out of range (0, 2]"
        )));
    }
    Ok(m)
}

impl Material {
    /// Parses the `material` object of a cases.json case or scene file; `ctx` names the
    /// file and field in messages.
    pub fn from_json(v: &serde_json::Value, ctx: &str) -> Result<Material> {
        let ty = v
            .get("type")
            .and_then(|t| t.as_str())
            .ok_or_else(|| Error::Invalid(format!("{ctx}: material has no \"type\"")))?;
        let model = match v.get("model").and_then(|m| m.as_str()) {
            None => Distribution::Beckmann,
            Some(s) => Distribution::parse(s).ok_or_else(|| {
                Error::Invalid(format!(
                    "{ctx}: unknown microfacet model '{s}' (beckmann, ggx)"
                ))
            })?,
        };
        Ok(match ty {
            "diffuse" => Material::Diffuse {
                albedo: rgb(v, "albedo", ctx)?,
            },
            "cooktorrance" => Material::CookTorrance {
                m: check_roughness(number(v, "m", ctx)?, ctx)?,
                f0: rgb(v, "f0", ctx)?,
                model,
            },
            "paper" => {
                let ks = number(v, "ks", ctx)?;
                if !(0.0..=1.0).contains(&ks) {
                    return Err(Error::Invalid(format!(
                        "{ctx}: ks = {ks} is out of range [0, 1]"
                    )));
                }
                Material::Paper {
                    kd: rgb(v, "kd", ctx)?,
                    ks,
                    m: check_roughness(number(v, "m", ctx)?, ctx)?,
                    f0: rgb(v, "f0", ctx)?,
                    model,
                }
            }
            "dielectric" => {
                let ior = number(v, "ior", ctx)?;
                if !(ior > 1.0 && ior <= 4.0) {
                    return Err(Error::Invalid(format!(
                        "{ctx}: ior = {ior} is out of range (1, 4]"
                    )));
                }
                Material::Dielectric { ior }
            }
            "gltf" => {
                let unit = |field: &str| -> Result<f64> {
                    let x = number(v, field, ctx)?;
                    if !(0.0..=1.0).contains(&x) {
                        return Err(Error::Invalid(format!(
                            "{ctx}: {field} = {x} is out of range [0, 1]"
                        )));
                    }
                    Ok(x)
                };
                Material::Gltf {
                    base_color: rgb(v, "base_color", ctx)?,
                    metallic: unit("metallic")?,
                    roughness: unit("roughness")?,
                }
            }
            other => {
                return Err(Error::Invalid(format!(
                "{ctx}: unknown material type '{other}' (diffuse, cooktorrance, paper, dielectric, gltf)"
            )))
            }
        })
    }

    /// True for materials with only delta lobes (smooth glass).
    pub fn is_delta(&self) -> bool {
        matches!(self, Material::Dielectric { .. })
    }

    /// The BRDF f(wo, wi) in 1/sr for local unit vectors (n = +Z), without the cosine;
    /// 0 below the surface and for delta materials.
    pub fn eval(&self, wo: DVec3, wi: DVec3) -> [f64; 3] {
        self.lobes(wo, wi).sum()
    }

    /// [`Material::eval`] as its diffuse and specular parts.
    pub fn lobes(&self, wo: DVec3, wi: DVec3) -> Lobes {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Lobes::default();
        }
        match *self {
            Material::Diffuse { albedo } => Lobes {
                diffuse: albedo.map(|a| a * FRAC_1_PI),
                specular: [0.0; 3],
            },
            Material::CookTorrance { m, f0, model } => Lobes {
                diffuse: [0.0; 3],
                specular: specular(model, m, f0, wo, wi),
            },
            Material::Paper {
                kd,
                ks,
                m,
                f0,
                model,
            } => Lobes {
                diffuse: kd.map(|k| k * FRAC_1_PI),
                specular: specular(model, m, f0, wo, wi).map(|s| ks * s),
            },
            Material::Dielectric { .. } => Lobes::default(),
            Material::Gltf {
                base_color,
                metallic,
                roughness,
            } => super::gltf::lobes(base_color, metallic, roughness, wo, wi),
        }
    }

    /// The microfacet lobe's model, roughness (Beckmann m or GGX α) and Schlick F0, for
    /// the materials that have one.
    pub fn microfacet(&self) -> Option<(Distribution, f64, [f64; 3])> {
        match *self {
            Material::CookTorrance { m, f0, model } | Material::Paper { m, f0, model, .. } => {
                Some((model, m, f0))
            }
            Material::Gltf {
                base_color,
                metallic,
                roughness,
            } => Some((
                Distribution::Ggx,
                super::gltf::alpha(roughness),
                super::gltf::f0(base_color, metallic),
            )),
            Material::Diffuse { .. } | Material::Dielectric { .. } => None,
        }
    }
}
