//! Spherical harmonics: basis, projection of environment maps, irradiance, rotation,
//! windowing, reconstruction and export to other engines' conventions.
//!
//! Coefficients are f64 RGB triplets indexed l² + l + m (docs/conventions.md §SH).
//! "Radiance" coefficients are L_lm = ∫ L(ω) Y_lm(ω) dω; "irradiance" coefficients are
//! E_lm = A_l L_lm, so E(n) = Σ E_lm Y_lm(n) (Ramamoorthi & Hanrahan 2001).

pub mod basis;
pub mod export;
pub mod irradiance;
pub mod json;
pub mod project;
pub mod reconstruct;
pub mod rotate;
pub mod window;

pub use basis::{index, num_coeffs};
pub use irradiance::cosine_lobe;
pub use project::project;

/// What a coefficient vector represents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Coefficients of radiance L.
    Radiance,
    /// Coefficients of irradiance E (the cosine lobe applied).
    Irradiance,
}

impl Kind {
    /// `radiance` or `irradiance`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Radiance => "radiance",
            Kind::Irradiance => "irradiance",
        }
    }
}

/// RGB SH coefficients of bands 0..=order.
#[derive(Clone, Debug, PartialEq)]
pub struct ShCoeffs {
    /// SH order (bands 0..=order).
    pub order: usize,
    /// What the coefficients represent.
    pub kind: Kind,
    /// (order+1)² RGB triplets, index l² + l + m.
    pub coeffs: Vec<[f64; 3]>,
}

impl ShCoeffs {
    /// All-zero coefficients.
    pub fn zeros(order: usize, kind: Kind) -> Self {
        ShCoeffs {
            order,
            kind,
            coeffs: vec![[0.0; 3]; num_coeffs(order)],
        }
    }

    /// Value at unit direction `d`: Σ c_lm Y_lm(d).
    pub fn eval(&self, d: [f64; 3]) -> [f64; 3] {
        let k = basis::normalisation(self.order);
        let mut y = vec![0.0; num_coeffs(self.order)];
        self.eval_with(&k, d, &mut y)
    }

    /// [`ShCoeffs::eval`] with caller-provided constants and scratch space.
    pub fn eval_with(&self, k: &[f64], d: [f64; 3], scratch: &mut [f64]) -> [f64; 3] {
        basis::eval_with(self.order, k, d, scratch);
        let mut out = [0.0; 3];
        for (c, y) in self.coeffs.iter().zip(scratch.iter()) {
            for ch in 0..3 {
                out[ch] += c[ch] * y;
            }
        }
        out
    }

    /// The first bands 0..=order (order must not exceed self.order).
    pub fn truncated(&self, order: usize) -> ShCoeffs {
        assert!(order <= self.order);
        ShCoeffs {
            order,
            kind: self.kind,
            coeffs: self.coeffs[..num_coeffs(order)].to_vec(),
        }
    }

    /// Multiplies band l by `w[l]`.
    pub fn scaled_bands(&self, w: &[f64]) -> ShCoeffs {
        let mut out = self.clone();
        for l in 0..=self.order {
            for m in -(l as i64)..=(l as i64) {
                for ch in 0..3 {
                    out.coeffs[index(l, m)][ch] *= w[l];
                }
            }
        }
        out
    }

    /// Irradiance coefficients E_lm = A_l L_lm of radiance coefficients.
    pub fn to_irradiance(&self) -> ShCoeffs {
        assert_eq!(self.kind, Kind::Radiance, "already irradiance");
        let a: Vec<f64> = (0..=self.order).map(cosine_lobe).collect();
        let mut out = self.scaled_bands(&a);
        out.kind = Kind::Irradiance;
        out
    }
}
