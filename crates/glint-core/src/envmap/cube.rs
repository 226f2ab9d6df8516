//! Cube faces in the OpenGL / KTX convention (docs/conventions.md §Cube faces).
//!
//! Face order px, nx, py, ny, pz, nz. Texel (c, r) of a face of size S, row 0 at the top of
//! the stored image: s = (c+0.5)/S, t = (r+0.5)/S,
//! direction = normalize(AXIS + (2s−1)·RIGHT + (2t−1)·DOWN) with the table below, which is the OpenGL major-axis rule. The faces are
//! sampled with the unmodified world direction.

/// Face names in storage order.
pub const FACE_NAMES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

/// (AXIS, RIGHT, DOWN) of each face.
pub const FACE_FRAMES: [[[f64; 3]; 3]; 6] = [
    [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]], // px
    [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]], // nx
    [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],   // py
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]], // ny
    [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]],  // pz
    [[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]], // nz
];

/// Direction (not normalised) through face-plane coordinates a = 2s−1, b = 2t−1.
#[inline]
pub fn face_point(face: usize, a: f64, b: f64) -> [f64; 3] {
    let [axis, right, down] = FACE_FRAMES[face];
    [
        axis[0] + a * right[0] + b * down[0],
        axis[1] + a * right[1] + b * down[1],
        axis[2] + a * right[2] + b * down[2],
    ]
}

/// Normalised direction of continuous texel coordinates (x, y) ∈ [0, S]² on `face`.
#[inline]
pub fn direction(face: usize, size: usize, x: f64, y: f64) -> [f64; 3] {
    let a = 2.0 * x / size as f64 - 1.0;
    let b = 2.0 * y / size as f64 - 1.0;
    normalize(face_point(face, a, b))
}

#[inline]
pub(crate) fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// A coordinate type of the major-axis rule (f64 for the bake, f32 for inner loops).
pub trait FaceCoord: Copy + PartialOrd + std::ops::Neg<Output = Self> {
    /// Zero.
    const ZERO: Self;
    /// |x|.
    fn abs(self) -> Self;
}

impl FaceCoord for f64 {
    const ZERO: f64 = 0.0;
    fn abs(self) -> f64 {
        f64::abs(self)
    }
}

impl FaceCoord for f32 {
    const ZERO: f32 = 0.0;
    fn abs(self) -> f32 {
        f32::abs(self)
    }
}

/// The OpenGL major-axis rule, once for every precision: the face of `d`, its
/// face-plane coordinates (sc, tc) before the division, and the major axis' |d| (ma):
/// s = (sc/ma + 1)/2, t = (tc/ma + 1)/2.
#[inline(always)]
pub fn major_axis<T: FaceCoord>(d: [T; 3]) -> (usize, T, T, T) {
    let (ax, ay, az) = (d[0].abs(), d[1].abs(), d[2].abs());
    if ax >= ay && ax >= az {
        if d[0] > T::ZERO {
            (0, -d[2], -d[1], ax)
        } else {
            (1, d[2], -d[1], ax)
        }
    } else if ay >= az {
        if d[1] > T::ZERO {
            (2, d[0], d[2], ay)
        } else {
            (3, d[0], -d[2], ay)
        }
    } else if d[2] > T::ZERO {
        (4, d[0], -d[1], az)
    } else {
        (5, -d[0], -d[1], az)
    }
}

/// Face and continuous texel coordinates (x, y) ∈ [0, S]² of direction `d` (major axis).
#[inline]
pub fn texel_of(size: usize, d: [f64; 3]) -> (usize, f64, f64) {
    let (face, sc, tc, ma) = major_axis(d);
    let s = (sc / ma + 1.0) * 0.5;
    let t = (tc / ma + 1.0) * 0.5;
    (face, s * size as f64, t * size as f64)
}

/// [`texel_of`] in f32 for inner loops: face and face coordinates (s, t) ∈ [0, 1]² of `d`
/// by the same major-axis rule (tested against [`texel_of`]).
#[inline(always)]
pub fn face_st_f32(d: [f32; 3]) -> (usize, f32, f32) {
    let (face, sc, tc, ma) = major_axis(d);
    let inv = 0.5 / ma;
    (face, sc * inv + 0.5, tc * inv + 0.5)
}

/// Solid angle subtended by the face-plane rectangle [0, a]×[0, b] (unit distance).
#[inline]
fn area_element(a: f64, b: f64) -> f64 {
    (a * b).atan2((a * a + b * b + 1.0).sqrt())
}

/// Exact solid angle of texel (c, r) of a face of size `size`.
#[inline]
pub fn texel_solid_angle(size: usize, c: usize, r: usize) -> f64 {
    let s = size as f64;
    let a0 = 2.0 * c as f64 / s - 1.0;
    let a1 = 2.0 * (c + 1) as f64 / s - 1.0;
    let b0 = 2.0 * r as f64 / s - 1.0;
    let b1 = 2.0 * (r + 1) as f64 / s - 1.0;
    area_element(a1, b1) - area_element(a0, b1) - area_element(a1, b0) + area_element(a0, b0)
}

/// Cells (column, row) of each face in the horizontal cross (4×3 cells).
pub const CROSS_HORIZONTAL_CELLS: [(usize, usize); 6] =
    [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)];
/// Cells (column, row) of each face in the vertical cross (3×4 cells); nz is turned 180°.
pub const CROSS_VERTICAL_CELLS: [(usize, usize); 6] =
    [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (1, 3)];
