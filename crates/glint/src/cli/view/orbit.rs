//! The viewer's point light (the orbit camera is glint::orbit's).

use glam::DVec3;

/// The viewer's point light, placed on a sphere around the orbit target.
pub(super) struct LightControl {
    pub on: bool,
    pub intensity: f64,
    pub azimuth: f64,
    pub elevation: f64,
    pub distance: f64,
}

impl LightControl {
    pub fn light(&self, target: DVec3) -> Option<glint_core::brdf::shading::PointLight> {
        if !self.on {
            return None;
        }
        let (sa, ca) = self.azimuth.to_radians().sin_cos();
        let (se, ce) = self.elevation.to_radians().sin_cos();
        Some(glint_core::brdf::shading::PointLight::new(
            target + self.distance * DVec3::new(sa * ce, se, ca * ce),
            [self.intensity; 3],
        ))
    }
}
