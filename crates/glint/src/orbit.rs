//! The orbit camera of the viewers (`glint view` and the web page): it turns about a
//! target point, zooms along its view axis and pans in its image plane. Mouse deltas are in
//! pixels, the wheel in lines; +Y stays up.

use glam::DVec3;
use glint_scene::Camera;

/// Orbit camera around `target`: at `distance`, azimuth `yaw` (radians about +Y from +Z)
/// and elevation `pitch` (radians, within ±1.5), keeping `base`'s projection.
#[derive(Clone, Debug)]
pub struct Orbit {
    /// The point turned about.
    pub target: DVec3,
    /// Azimuth about +Y, radians (0: the camera on +Z of the target).
    pub yaw: f64,
    /// Elevation, radians.
    pub pitch: f64,
    /// Distance to the target, scene units.
    pub distance: f64,
    /// The camera it started from (its projection is kept).
    pub base: Camera,
}

/// Radians per pixel of a drag.
const TURN_PER_PIXEL: f64 = 0.01;
/// Pan per pixel of a drag, × the distance.
const PAN_PER_PIXEL: f64 = 0.002;
/// Zoom per wheel line: the distance shrinks by this fraction.
const ZOOM_PER_LINE: f64 = 0.1;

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

    /// The camera now, drawing `w`×`h` pixels.
    pub fn camera(&self, w: usize, h: usize) -> Camera {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let origin = self.target + self.distance * DVec3::new(sy * cp, sp, cy * cp);
        Camera::look_at(origin, self.target, DVec3::Y, self.base.kind, w, h)
    }

    /// Turns by a drag of (dx, dy) pixels (right and down positive).
    pub fn turn(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx * TURN_PER_PIXEL;
        self.pitch = (self.pitch + dy * TURN_PER_PIXEL).clamp(-1.5, 1.5);
    }

    /// Moves the target by a drag of (dx, dy) pixels in the image plane.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        let c = self.camera(1, 1);
        let s = self.distance * PAN_PER_PIXEL;
        self.target += (-dx * c.right + dy * c.up) * s;
    }

    /// Zooms by `lines` wheel lines (positive: closer).
    pub fn zoom(&mut self, lines: f64) {
        self.distance = (self.distance * (1.0 - ZOOM_PER_LINE * lines)).clamp(0.05, 1e4);
    }
}

/// The mean of the objects' bounding-sphere centres (the orbit's centre; the origin for
/// an empty scene).
pub fn centre_of(objects: &[glint_scene::Object]) -> DVec3 {
    if objects.is_empty() {
        return DVec3::ZERO;
    }
    objects
        .iter()
        .map(glint_gpu::uniforms::bounding_sphere)
        .map(|b| DVec3::new(b[0] as f64, b[1] as f64, b[2] as f64))
        .sum::<DVec3>()
        / objects.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use glint_scene::Projection;

    #[test]
    fn starts_where_the_camera_is_and_turns_about_the_target() {
        let c = Camera::look_at(
            DVec3::new(0.0, 1.0, 5.0),
            DVec3::ZERO,
            DVec3::Y,
            Projection::Perspective { fov_deg: 40.0 },
            64,
            64,
        );
        let mut o = Orbit::from_camera(&c, DVec3::ZERO);
        let start = o.camera(64, 64);
        assert!((start.origin - c.origin).length() < 1e-9);
        o.turn(100.0, 0.0);
        let turned = o.camera(64, 64);
        assert!(((turned.origin - o.target).length() - o.distance).abs() < 1e-9);
        assert!((turned.origin.y - start.origin.y).abs() < 1e-9);
        o.zoom(1.0);
        assert!((o.distance - 0.9 * (c.origin - o.target).length()).abs() < 1e-9);
    }
}
