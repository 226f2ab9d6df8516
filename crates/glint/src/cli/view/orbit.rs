//! The viewer's orbit camera and its point light.

use glam::DVec3;
use glint_scene::Camera;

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

/// Orbit camera around `target`.
pub(super) struct Orbit {
    pub target: DVec3,
    pub yaw: f64,
    pub pitch: f64,
    pub distance: f64,
    pub base: Camera,
}

impl Orbit {
    /// An orbit that starts at camera `c`, turning about the point of its view axis
    /// nearest to `centre`.
    pub fn from_camera(c: &Camera, centre: DVec3) -> Orbit {
        let along = (centre - c.origin).dot(c.forward).max(1e-3);
        let target = c.origin + c.forward * along;
        let d = c.origin - target;
        let distance = d.length().max(1e-3);
        Orbit {
            target,
            yaw: d.x.atan2(d.z),
            pitch: (d.y / distance).clamp(-1.0, 1.0).asin(),
            distance,
            base: *c,
        }
    }

    pub fn camera(&self, w: usize, h: usize) -> Camera {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let origin = self.target + self.distance * DVec3::new(sy * cp, sp, cy * cp);
        Camera::look_at(origin, self.target, DVec3::Y, self.base.kind, w, h)
    }
}
