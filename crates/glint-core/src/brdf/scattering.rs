//! Single or multiple scattering of the microfacet materials: one physical model for every
//! renderer (docs/conventions.md, "Scattering").
//!
//! A microfacet BRDF with single scattering (Cook–Torrance, glTF's GGX) loses the energy
//! that bounces more than once between the microfacets: a white conductor of Beckmann
//! m = 1 reflects about 60% of the light at normal incidence instead of all of it. With
//! `multiple`, every renderer scales the specular lobe by the energy compensation of
//! Turquin 2019 and Fdez-Agüera 2019,
//!
//! ```text
//! f_ms(wo, wi) = f_diffuse(wo, wi) + f_spec(wo, wi) · (1 + F0 (1/E_ss(n·wo, r) − 1))
//! ```
//!
//! E_ss(μ, r) the single-scattering directional albedo of the lobe with F = 1 (the DFG
//! table's third column, ibl/dfg.rs). The factor depends on the outgoing direction only,
//! so the lobe's shape and its importance sampling are unchanged: a path tracer samples
//! f_spec as before and multiplies the sample's weight by the factor. The real-time
//! renderer applies the same factor to its split-sum and FIS specular and to the lights'
//! specular, so `glint render` and `glint trace` draw the same material by construction.
//! A white conductor (F0 = 1) then reflects exactly all the light at every angle (to the
//! table's accuracy); a coloured one reflects F0-weighted extra energy, which is the
//! compensation's approximation of the F_avg² series of Kulla & Conty 2017. The scaled
//! BRDF is not reciprocal (the factor depends on wo only); a unidirectional path tracer,
//! which evaluates every vertex with wo towards the camera, does not need reciprocity.

use super::Material;
use crate::brdf::Distribution;
use crate::ibl::dfg::{dfg_table, DfgTable};
use std::sync::OnceLock;

/// Which scattering the microfacet materials are rendered with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scattering {
    /// Single scattering: f_spec as the model writes it (Mitsuba's references, the paper).
    Single,
    /// Single scattering with the energy compensation of the module docs (the default of
    /// every command).
    #[default]
    Multiple,
}

impl Scattering {
    /// The name [`Scattering::parse`] accepts.
    pub fn name(self) -> &'static str {
        match self {
            Scattering::Single => "single",
            Scattering::Multiple => "multiple",
        }
    }

    /// Parses `single` or `multiple`.
    pub fn parse(s: &str) -> Option<Scattering> {
        match s {
            "single" => Some(Scattering::Single),
            "multiple" => Some(Scattering::Multiple),
            _ => None,
        }
    }
}

/// Edge of the E_ss tables (μ and roughness in [0, 1]); the real-time renderer's DFG
/// table has the same size and samples, so both renderers read one E_ss.
pub const TABLE_SIZE: usize = 64;

/// Hammersley half vectors per entry of the E_ss tables.
pub const TABLE_SAMPLES: u32 = 1024;

/// The single-scattering albedos E_ss of both microfacet models, integrated once per
/// process on first use ([`EnergyCompensation::get`]).
pub struct EnergyCompensation {
    beckmann: OnceLock<DfgTable>,
    ggx: OnceLock<DfgTable>,
}

static COMPENSATION: EnergyCompensation = EnergyCompensation {
    beckmann: OnceLock::new(),
    ggx: OnceLock::new(),
};

impl EnergyCompensation {
    /// The process's tables.
    pub fn get() -> &'static EnergyCompensation {
        &COMPENSATION
    }

    /// The DFG table of `dist` ([`TABLE_SIZE`]², [`TABLE_SAMPLES`] per entry).
    pub fn table(&self, dist: Distribution) -> &DfgTable {
        let cell = match dist {
            Distribution::Beckmann => &self.beckmann,
            Distribution::Ggx => &self.ggx,
        };
        cell.get_or_init(|| dfg_table(TABLE_SIZE, dist, TABLE_SAMPLES))
    }

    /// E_ss(μ, r) of `dist`: the directional albedo of its lobe with F = 1 at view cosine
    /// `cos_o` and roughness r (Beckmann m or GGX α; the table clamps r to [0, 1] as the
    /// real-time renderer's does).
    pub fn single_scattering_albedo(&self, dist: Distribution, r: f64, cos_o: f64) -> f64 {
        self.table(dist).lookup(cos_o, r)[2]
    }

    /// The factor 1 + F0 (1/E_ss − 1) that scales `material`'s specular lobe for view
    /// cosine `cos_o` under `scattering` (1 for single scattering and for materials
    /// without a microfacet lobe).
    pub fn specular_scale(
        &self,
        scattering: Scattering,
        material: &Material,
        cos_o: f64,
    ) -> [f64; 3] {
        match (scattering, material.microfacet()) {
            (Scattering::Multiple, Some((dist, r, f0))) => crate::ibl::dfg::multiscatter_factor(
                f0,
                self.single_scattering_albedo(dist, r, cos_o),
            ),
            _ => [1.0; 3],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::hemisphere_sum;
    use glam::DVec3;

    fn conductor(dist: Distribution, m: f64, f0: f64) -> Material {
        Material::CookTorrance {
            m,
            f0: [f0; 3],
            model: dist,
        }
    }

    /// ∫ f cos dω of `material` at view cosine `mu` with the compensation, brute force.
    fn albedo(material: &Material, mu: f64, scattering: Scattering) -> f64 {
        let wo = DVec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
        let k = EnergyCompensation::get().specular_scale(scattering, material, mu);
        hemisphere_sum(1536, 768, |wi| {
            material
                .lobes(wo, wi)
                .with_specular_scale(k)
                .map(|f| f * wi.z)
        })[0]
    }

    #[test]
    fn a_white_conductor_with_multiple_scattering_reflects_everything() {
        // The white furnace on the BRDF itself: the compensated lobe's albedo, summed in
        // double precision over the hemisphere, is 1 at every roughness and angle (to the
        // E_ss table's interpolation and Hammersley error, and the sum's own); single
        // scattering loses energy at roughness (so the check can fail).
        for dist in [Distribution::Beckmann, Distribution::Ggx] {
            for m in [0.1, 0.3, 0.5, 0.8, 1.0] {
                for mu in [0.2, 0.5, 0.9] {
                    let mat = conductor(dist, m, 1.0);
                    let e = albedo(&mat, mu, Scattering::Multiple);
                    assert!((e - 1.0).abs() < 0.01, "{dist:?} m {m} μ {mu}: {e}");
                    if m >= 0.5 && mu >= 0.5 {
                        let single = albedo(&mat, mu, Scattering::Single);
                        assert!(single < 0.9, "{dist:?} m {m} μ {mu}: single {single}");
                    }
                }
            }
        }
    }

    #[test]
    fn single_scattering_and_materials_without_a_lobe_are_unscaled() {
        let c = EnergyCompensation::get();
        let metal = conductor(Distribution::Beckmann, 0.5, 0.9);
        assert_eq!(c.specular_scale(Scattering::Single, &metal, 0.5), [1.0; 3]);
        let diffuse = Material::Diffuse { albedo: [0.5; 3] };
        assert_eq!(
            c.specular_scale(Scattering::Multiple, &diffuse, 0.5),
            [1.0; 3]
        );
        // A coloured conductor: the factor grows with F0 per channel.
        let gold = Material::CookTorrance {
            m: 0.5,
            f0: [1.0, 0.7, 0.3],
            model: Distribution::Ggx,
        };
        let k = c.specular_scale(Scattering::Multiple, &gold, 0.5);
        assert!(k[0] > k[1] && k[1] > k[2] && k[2] > 1.0, "{k:?}");
    }

    #[test]
    fn names_parse_back() {
        for s in [Scattering::Single, Scattering::Multiple] {
            assert_eq!(Scattering::parse(s.name()), Some(s));
        }
        assert_eq!(Scattering::parse("double"), None);
    }
}
