//! A shadow-catching ground plane: a square of diffuse material at a height, facing +Y,
//! as a regular grid mesh (so that per-vertex PRT can carry its soft shadowing). It is an
//! ordinary mesh object, so every renderer draws it and the path tracer and the
//! real-time renderer still compare like for like. Scene files: docs/scene-format.md.

use crate::mesh::Mesh;
use crate::object::{Object, Shape};
use crate::{Error, Result};
use glint_core::brdf::Material;
use serde_json::Value;
use std::sync::Arc;

/// Quads per side of the ground's grid.
pub const GROUND_GRID: usize = 64;
/// Default edge of the ground, scene units (the shared ground_12x12.obj's).
pub const DEFAULT_GROUND_SIZE: f64 = 12.0;
/// Default albedo of the ground.
pub const DEFAULT_GROUND_ALBEDO: f64 = 0.5;

/// A ground plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    /// Height (y) of the plane.
    pub height: f64,
    /// Edge of the square, centred under x = z = 0, scene units.
    pub size: f64,
    /// Lambertian albedo, RGB in [0, 1].
    pub albedo: [f64; 3],
}

impl Ground {
    /// A ground under every one of `objects` (at their lowest point), of the default
    /// size and albedo.
    pub fn under(objects: &[Object]) -> Ground {
        let mut low = f64::INFINITY;
        for o in objects {
            match &o.shape {
                Shape::Sphere(s) => low = low.min(s.center[1] - s.radius),
                Shape::Mesh { mesh } => {
                    for p in &mesh.positions {
                        low = low.min(p[1] as f64);
                    }
                }
            }
        }
        Ground {
            height: if low.is_finite() { low } else { 0.0 },
            size: DEFAULT_GROUND_SIZE,
            albedo: [DEFAULT_GROUND_ALBEDO; 3],
        }
    }

    /// Checks the values (finite height, positive size, albedo in [0, 1]).
    pub fn check(&self) -> Result<()> {
        if !(self.height.is_finite() && self.size > 0.0 && self.size.is_finite()) {
            return Err(Error::Invalid(format!(
                "ground: height must be finite and size positive, got height {} size {}",
                self.height, self.size
            )));
        }
        if self.albedo.iter().any(|a| !(0.0..=1.0).contains(a)) {
            return Err(Error::Invalid(format!(
                "ground: albedo must be in [0, 1], got {:?}",
                self.albedo
            )));
        }
        Ok(())
    }

    /// The grid mesh: (GROUND_GRID + 1)² vertices, normals +Y, triangles
    /// counter-clockwise seen from above.
    pub fn mesh(&self) -> Mesh {
        let n = GROUND_GRID;
        let half = 0.5 * self.size;
        let mut positions = Vec::with_capacity((n + 1) * (n + 1));
        for j in 0..=n {
            for i in 0..=n {
                let x = -half + self.size * i as f64 / n as f64;
                let z = -half + self.size * j as f64 / n as f64;
                positions.push([x as f32, self.height as f32, z as f32]);
            }
        }
        let mut indices = Vec::with_capacity(2 * n * n);
        let at = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        for j in 0..n {
            for i in 0..n {
                // Seen from above (+Y), x right and z towards the viewer: (i,j) → (i,j+1)
                // → (i+1,j+1) is counter-clockwise.
                indices.push([at(i, j), at(i, j + 1), at(i + 1, j + 1)]);
                indices.push([at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
            }
        }
        Mesh {
            normals: vec![[0.0, 1.0, 0.0]; positions.len()],
            positions,
            indices,
            ..Mesh::default()
        }
    }

    /// The ground as a diffuse mesh object.
    pub fn object(&self) -> Object {
        Object::new(
            Shape::Mesh {
                mesh: Arc::new(self.mesh()),
            },
            Material::Diffuse {
                albedo: self.albedo,
            },
        )
    }

    /// Reads a scene file's `"ground"` entry: `true` (a ground under the objects), or an
    /// object with optional `height`, `size` and `albedo` (a number or [r, g, b]).
    pub fn from_value(v: &Value, objects: &[Object], ctx: &str) -> Result<Option<Ground>> {
        let mut g = Ground::under(objects);
        match v {
            Value::Bool(false) | Value::Null => return Ok(None),
            Value::Bool(true) => {}
            Value::Object(m) => {
                let num = |k: &str| -> Result<Option<f64>> {
                    match m.get(k) {
                        None => Ok(None),
                        Some(x) => x.as_f64().map(Some).ok_or_else(|| {
                            Error::Invalid(format!("{ctx}.ground.{k} must be a number"))
                        }),
                    }
                };
                if let Some(h) = num("height")? {
                    g.height = h;
                }
                if let Some(s) = num("size")? {
                    g.size = s;
                }
                match m.get("albedo") {
                    None => {}
                    Some(Value::Number(a)) => g.albedo = [a.as_f64().unwrap_or(-1.0); 3],
                    Some(Value::Array(a)) if a.len() == 3 => {
                        for (c, x) in a.iter().enumerate() {
                            g.albedo[c] = x.as_f64().ok_or_else(|| {
                                Error::Invalid(format!("{ctx}.ground.albedo must hold numbers"))
                            })?;
                        }
                    }
                    Some(_) => {
                        return Err(Error::Invalid(format!(
                            "{ctx}.ground.albedo must be a number or [r, g, b]"
                        )))
                    }
                }
            }
            _ => {
                return Err(Error::Invalid(format!(
                    "{ctx}.ground must be true, false or an object {{height, size, albedo}}"
                )))
            }
        }
        g.check()
            .map_err(|e| Error::Invalid(format!("{ctx}: {e}")))?;
        Ok(Some(g))
    }
}
