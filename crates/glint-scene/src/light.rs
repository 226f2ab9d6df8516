//! glTF KHR_lights_punctual lights: point, spot and directional, placed by their nodes.
//! Units: the specification's candela (point, spot: luminous intensity) and lux
//! (directional: illuminance) are read as radiant intensity (the map's radiance units × sr)
//! and irradiance (the map's radiance units × sr), so that an asset's lights and its map
//! share one scale — the map's, as everywhere in glint (docs/conventions.md).

use glam::DVec3;
use glint_core::brdf::shading::{PointLight, Spot};
use glint_core::lights::DistantLight;

/// Angular radius given to a directional light where a renderer needs a disc (the
/// real-time renderer's distant lights): the sun's, 0.267°.
pub const DIRECTIONAL_ANGULAR_RADIUS: f64 = 0.267 * std::f64::consts::PI / 180.0;

/// What kind of punctual light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PunctualKind {
    /// Emits in every direction from its position.
    Point,
    /// A cone about the node's −Z (angles in radians from the axis).
    Spot {
        /// `innerConeAngle`, in [0, outer_cone).
        inner_cone: f64,
        /// `outerConeAngle`, in (inner_cone, π/2].
        outer_cone: f64,
    },
    /// Parallel light along the node's −Z.
    Directional,
}

/// A light of the scene, world space.
#[derive(Clone, Debug, PartialEq)]
pub struct PunctualLight {
    /// `name`, else `KHR_lights_punctual.lights[i]`.
    pub name: String,
    /// Point, spot or directional.
    pub kind: PunctualKind,
    /// `color` × `intensity`: radiant intensity (point, spot) or irradiance
    /// (directional) per channel, in the map's units.
    pub intensity: [f64; 3],
    /// `range` (point, spot); None: unbounded.
    pub range: Option<f64>,
    /// Position, world (the node's origin).
    pub position: DVec3,
    /// Unit direction the light travels along (the node's −Z), world.
    pub direction: DVec3,
}

impl PunctualLight {
    /// The point or spot light as glint-core's [`PointLight`] (None for a directional
    /// light).
    pub fn point_light(&self) -> Option<PointLight> {
        let spot = match self.kind {
            PunctualKind::Directional => return None,
            PunctualKind::Point => None,
            PunctualKind::Spot {
                inner_cone,
                outer_cone,
            } => Some(Spot {
                direction: self.direction,
                inner_cone,
                outer_cone,
            }),
        };
        Some(PointLight {
            position: self.position,
            intensity: self.intensity,
            spot,
            range: self.range,
        })
    }

    /// The directional light as a disc of [`DIRECTIONAL_ANGULAR_RADIUS`] giving the same
    /// irradiance at normal incidence (radiance E / (π sin²σ)), world frame (None for
    /// point and spot lights).
    pub fn distant_light(&self) -> Option<DistantLight> {
        if self.kind != PunctualKind::Directional {
            return None;
        }
        let s = DIRECTIONAL_ANGULAR_RADIUS.sin();
        let k = 1.0 / (std::f64::consts::PI * s * s);
        Some(DistantLight {
            direction: (-self.direction).to_array(),
            angular_radius: DIRECTIONAL_ANGULAR_RADIUS,
            radiance: self.intensity.map(|e| e * k),
            specular_in_map: false,
            shape_error: 0.0,
        })
    }

    /// The radiance-weighted light arriving at `p` from this light: its unit direction
    /// from `p` towards the light, the distance (∞ for directional), and the irradiance
    /// on a surface facing it (intensity × attenuation / r² for point and spot lights).
    pub fn incident(&self, p: DVec3) -> Option<(DVec3, f64, [f64; 3])> {
        match self.point_light() {
            None => Some((-self.direction, f64::INFINITY, self.intensity)),
            Some(pl) => {
                let d = self.position - p;
                let r2 = d.length_squared();
                if r2 <= 0.0 {
                    return None;
                }
                let r = r2.sqrt();
                let att = pl.attenuation(-d / r, r) / r2;
                (att > 0.0).then(|| (d / r, r, self.intensity.map(|i| i * att)))
            }
        }
    }
}
