//! Cameras of cases.json: orthographic (half_width = horizontal half extent) and
//! perspective (fov_deg = full horizontal field of view), looking from `origin` to
//! `target` with `up`; image right = normalize(forward × up). Pixel (row r, column c),
//! (0, 0) top-left; a sample at (c + ξ₀, r + ξ₁) for the box filter.

use glam::DVec3;

/// A camera.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    /// Eye position (world).
    pub origin: DVec3,
    /// Unit view direction.
    pub forward: DVec3,
    /// Unit image right, forward × up.
    pub right: DVec3,
    /// Unit image up, right × forward.
    pub up: DVec3,
    /// Projection and its parameter.
    pub kind: Projection,
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
}

/// Projection and its parameter.
#[derive(Clone, Copy, Debug)]
pub enum Projection {
    /// Parallel rays.
    Orthographic {
        /// Horizontal half extent of the view, scene units.
        half_width: f64,
    },
    /// Rays from the eye.
    Perspective {
        /// Full horizontal field of view, degrees.
        fov_deg: f64,
    },
}

impl Camera {
    /// A camera looking from `origin` at `target`.
    pub fn look_at(
        origin: DVec3,
        target: DVec3,
        up: DVec3,
        kind: Projection,
        width: usize,
        height: usize,
    ) -> Self {
        let forward = (target - origin).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        Camera {
            origin,
            forward,
            right,
            up,
            kind,
            width,
            height,
        }
    }

    /// [`Camera::look_at`] after checking its inputs: finite vectors, `origin` ≠ `target`,
    /// `up` not parallel to the view direction, a perspective field of view in (0°, 180°)
    /// or an orthographic half width > 0, and a size of at least 1×1. The error names the
    /// offending field (`origin`, `target`, `up`, `fov_deg`, `half_width`, `width`/`height`).
    pub fn checked_look_at(
        origin: DVec3,
        target: DVec3,
        up: DVec3,
        kind: Projection,
        width: usize,
        height: usize,
    ) -> Result<Self, String> {
        for (name, v) in [("origin", origin), ("target", target), ("up", up)] {
            if !v.is_finite() {
                return Err(format!("\"{name}\" has a NaN or infinite component"));
            }
        }
        let view = target - origin;
        if view.length() <= 1e-9 * origin.length().max(1.0) {
            return Err("\"target\" equals \"origin\": no view direction".into());
        }
        if up.length() == 0.0 || view.normalize().cross(up.normalize()).length() < 1e-6 {
            return Err("\"up\" is zero or parallel to the view direction".into());
        }
        match kind {
            Projection::Perspective { fov_deg } if !(fov_deg > 0.0 && fov_deg < 180.0) => {
                return Err(format!(
                    "\"fov_deg\" = {fov_deg} must be in (0, 180) degrees"
                ));
            }
            Projection::Orthographic { half_width }
                if !(half_width > 0.0 && half_width.is_finite()) =>
            {
                return Err(format!("\"half_width\" = {half_width} must be > 0"));
            }
            _ => {}
        }
        if width == 0 || height == 0 {
            return Err("\"width\" and \"height\" must be at least 1".into());
        }
        Ok(Self::look_at(origin, target, up, kind, width, height))
    }

    /// The ray (origin, unit direction) through image position (x, y) in pixels
    /// (x right from the left edge, y down from the top edge).
    pub fn ray(&self, x: f64, y: f64) -> (DVec3, DVec3) {
        let sx = x / self.width as f64 * 2.0 - 1.0;
        let sy = 1.0 - y / self.height as f64 * 2.0;
        let aspect = self.height as f64 / self.width as f64;
        match self.kind {
            Projection::Orthographic { half_width } => {
                let o = self.origin
                    + self.right * (sx * half_width)
                    + self.up * (sy * half_width * aspect);
                (o, self.forward)
            }
            Projection::Perspective { fov_deg } => {
                let t = (fov_deg.to_radians() * 0.5).tan();
                let d = self.forward + self.right * (sx * t) + self.up * (sy * t * aspect);
                (self.origin, d.normalize())
            }
        }
    }
}
