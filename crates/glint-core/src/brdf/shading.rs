//! The paper's physical shading model for point lights (Xu & Fu 2015, eq. 2–7, corrected;
//! docs/paper-corrections.md):
//!
//!   L_o = k_d·I_a                                        (ambient)
//!       + (k_d/π)·max(N·L, 0)·I/r²                       (Lambert diffuse)
//!       + k_s·F·D·G / (4 (N·L)(N·V)) · max(N·L, 0)·I/r²  (Cook–Torrance specular)
//!
//! I is the light's radiant intensity (W/sr) at distance r, so I·max(N·L,0)/r² is the
//! irradiance it delivers (inverse-square falloff); I_a is the ambient radiance. The
//! paper writes the Lambert term as k_d·max(N·L,0)·I/r², i.e. with its k_d standing for
//! albedo/π; glint keeps k_d the albedo and divides by π, so the same k_d means the same
//! thing under point lights, environment light and the references.

use super::material::Material;
use super::Frame;
use glam::DVec3;

/// A point light: position (world units) and radiant intensity per channel (W/sr); as
/// glTF's KHR_lights_punctual also a spot (a smooth cone) and a range.
#[derive(Clone, Copy, Debug)]
pub struct PointLight {
    /// Position, world units.
    pub position: DVec3,
    /// Radiant intensity I, W/sr per channel (radiance scale of the map); irradiance I cosθ / r².
    pub intensity: [f64; 3],
    /// The cone of a spot light; None for a point light.
    pub spot: Option<Spot>,
    /// Distance beyond which the light has no effect (glTF `range`, with its smooth
    /// window); None: unbounded.
    pub range: Option<f64>,
}

/// A spot light's cone (KHR_lights_punctual): full intensity inside `inner_cone`, none
/// outside `outer_cone` (radians from the axis), the glTF recommended falloff between.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// Unit direction the spot points along, world.
    pub direction: DVec3,
    /// Inner cone angle, radians, in [0, outer_cone).
    pub inner_cone: f64,
    /// Outer cone angle, radians, in (inner_cone, π/2].
    pub outer_cone: f64,
}

impl PointLight {
    /// A point light (no cone, no range).
    pub fn new(position: DVec3, intensity: [f64; 3]) -> PointLight {
        PointLight {
            position,
            intensity,
            spot: None,
            range: None,
        }
    }

    /// KHR_lights_punctual's scale and offset of the cone falloff:
    /// attenuation = clamp(cos·scale + offset, 0, 1)², scale = 1/max(0.001, cos inner −
    /// cos outer), offset = −cos outer · scale; (0, 1) without a cone.
    pub fn cone_scale_offset(&self) -> (f64, f64) {
        match self.spot {
            None => (0.0, 1.0),
            Some(s) => {
                let scale = 1.0 / (s.inner_cone.cos() - s.outer_cone.cos()).max(0.001);
                (scale, -s.outer_cone.cos() * scale)
            }
        }
    }

    /// The light's attenuation towards a point in unit direction `to_point` from it at
    /// `distance`, besides 1/r²: the cone's smooth falloff and the range's window
    /// clamp(1 − (r/range)⁴, 0, 1) (the KHR_lights_punctual recommendations).
    pub fn attenuation(&self, to_point: DVec3, distance: f64) -> f64 {
        let (scale, offset) = self.cone_scale_offset();
        let cd = self.spot.map_or(0.0, |s| s.direction.dot(to_point));
        let a = (cd * scale + offset).clamp(0.0, 1.0);
        let window = self
            .range
            .map_or(1.0, |r| (1.0 - (distance / r).powi(4)).clamp(0.0, 1.0));
        a * a * window
    }
}

/// Outgoing radiance at `p` with unit normal `n`, viewed from unit direction `v`
/// (towards the viewer), lit by `lights` and ambient radiance `ambient`.
pub fn shade_point_lights(
    material: &Material,
    p: DVec3,
    n: DVec3,
    v: DVec3,
    lights: &[PointLight],
    ambient: [f64; 3],
) -> [f64; 3] {
    let frame = Frame::from_normal(n);
    let wo = frame.to_local(v);
    let kd = match *material {
        Material::Diffuse { albedo } => albedo,
        Material::Paper { kd, .. } => kd,
        Material::Gltf {
            base_color,
            metallic,
            ..
        } => super::gltf::diffuse_color(base_color, metallic),
        _ => [0.0; 3],
    };
    let mut out = [kd[0] * ambient[0], kd[1] * ambient[1], kd[2] * ambient[2]];
    for light in lights {
        let d = light.position - p;
        let r2 = d.length_squared();
        if r2 <= 0.0 {
            continue;
        }
        let r = r2.sqrt();
        let wi = frame.to_local(d / r);
        let f = material.eval(wo, wi);
        let cos = wi.z.max(0.0);
        let att = light.attenuation(-d / r, r);
        for c in 0..3 {
            out[c] += f[c] * cos * light.intensity[c] * att / r2;
        }
    }
    out
}
