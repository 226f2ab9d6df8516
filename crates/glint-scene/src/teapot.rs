//! The Newell teapot from its 32 bicubic Bezier patches (the 1991 teaset data, public
//! domain, embedded from data/teapot_newell_teaset.txt).
//!
//! Patch p with control points `P[i][j]` (index 4i + j of its 16) is evaluated as
//! S(u, v) = Σ B_i(u) B_j(v) `P[i][j]` on a uniform (N+1)² grid, each quad split along its
//! (i, j)–(i+1, j+1) diagonal. The data's patches face inward, so every triangle is
//! flipped; z-up is turned into +Y up by (x, y, z) → (x, z, −y); vertices closer than
//! 1e-5 (source units) are welded so the seams between patches are shared; triangles of
//! zero area (the collapsed rows at the knob top and the bottom centre) are dropped; the
//! result is centred on its bounding box and scaled so its largest extent is 2. Normals are
//! angle-weighted averages of the incident faces (no NaN at the degenerate corners, no
//! seams). N = 12 reproduces ../shared/data/mesh/teapot_newell.obj (4657 vertices,
//! 9120 triangles).

use crate::mesh::Mesh;
use glam::DVec3;
use std::collections::HashMap;

const DATA: &str = include_str!("../data/teapot_newell_teaset.txt");

/// Tessellation of the paper preset: the smallest N with at least the paper's 42739
/// vertices.
pub const PAPER_TESSELLATION: usize = 37;

/// The paper's vertex count.
pub const PAPER_VERTICES: usize = 42739;

fn parse() -> (Vec<[usize; 16]>, Vec<DVec3>) {
    let mut lines = DATA.lines().map(str::trim).filter(|l| !l.is_empty());
    let np: usize = lines.next().unwrap().parse().unwrap();
    let patches = (0..np)
        .map(|_| {
            let v: Vec<usize> = lines
                .next()
                .unwrap()
                .split(',')
                .map(|s| s.trim().parse::<usize>().unwrap() - 1)
                .collect();
            v.try_into().unwrap()
        })
        .collect();
    let nv: usize = lines.next().unwrap().parse().unwrap();
    let verts = (0..nv)
        .map(|_| {
            let c: Vec<f64> = lines
                .next()
                .unwrap()
                .split(',')
                .map(|s| s.trim().parse().unwrap())
                .collect();
            DVec3::new(c[0], c[1], c[2])
        })
        .collect();
    (patches, verts)
}

fn bernstein(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

/// The teapot tessellated with `n`×`n` quads per patch (n ≥ 1).
pub fn teapot(n: usize) -> Mesh {
    let n = n.max(1);
    let (patches, cp) = parse();
    let mut positions: Vec<DVec3> = vec![];
    let mut welder = Welder::default();
    let mut weld = |p: DVec3, positions: &mut Vec<DVec3>| welder.weld(p, positions);
    let mut tris: Vec<[u32; 3]> = vec![];
    for patch in &patches {
        let mut grid = vec![0u32; (n + 1) * (n + 1)];
        for a in 0..=n {
            let bu = bernstein(a as f64 / n as f64);
            for b in 0..=n {
                let bv = bernstein(b as f64 / n as f64);
                let mut p = DVec3::ZERO;
                for i in 0..4 {
                    for j in 0..4 {
                        p += cp[patch[4 * i + j]] * (bu[i] * bv[j]);
                    }
                }
                grid[a * (n + 1) + b] = weld(p, &mut positions);
            }
        }
        for a in 0..n {
            for b in 0..n {
                let i00 = grid[a * (n + 1) + b];
                let i10 = grid[(a + 1) * (n + 1) + b];
                let i11 = grid[(a + 1) * (n + 1) + b + 1];
                let i01 = grid[a * (n + 1) + b + 1];
                // The data winds inward; flipped triangles face outward.
                for t in [[i00, i11, i10], [i00, i01, i11]] {
                    let (p0, p1, p2) = (
                        positions[t[0] as usize],
                        positions[t[1] as usize],
                        positions[t[2] as usize],
                    );
                    if t[0] != t[1]
                        && t[1] != t[2]
                        && t[0] != t[2]
                        && (p1 - p0).cross(p2 - p0).length() > 1e-12
                    {
                        tris.push(t);
                    }
                }
            }
        }
    }
    // Drop vertices no triangle uses (the collapsed rows), keeping first-use order.
    let mut remap = vec![u32::MAX; positions.len()];
    let mut used = vec![];
    for t in tris.iter_mut() {
        for v in t.iter_mut() {
            if remap[*v as usize] == u32::MAX {
                remap[*v as usize] = used.len() as u32;
                used.push(*v);
            }
            *v = remap[*v as usize];
        }
    }
    framed(used.iter().map(|&i| positions[i as usize]), tris)
}

/// Vertices within WELD_TOLERANCE of each other merged (a hash grid of that cell size).
#[derive(Default)]
struct Welder {
    index_of: HashMap<(i64, i64, i64), Vec<u32>>,
}

/// Distance below which two patch vertices are one.
const WELD_TOLERANCE: f64 = 1e-5;

impl Welder {
    /// The index of `p` in `positions`: an earlier vertex within the tolerance, else `p`
    /// appended.
    fn weld(&mut self, p: DVec3, positions: &mut Vec<DVec3>) -> u32 {
        let tol = WELD_TOLERANCE;
        let cell = |p: DVec3| {
            (
                (p.x / tol).floor() as i64,
                (p.y / tol).floor() as i64,
                (p.z / tol).floor() as i64,
            )
        };
        let (cx, cy, cz) = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = self.index_of.get(&(cx + dx, cy + dy, cz + dz)) {
                        for &i in list {
                            if positions[i as usize].distance(p) < tol {
                                return i;
                            }
                        }
                    }
                }
            }
        }
        let i = positions.len() as u32;
        positions.push(p);
        self.index_of.entry((cx, cy, cz)).or_default().push(i);
        i
    }
}

/// The mesh of `tris` over `points` (the patch data's frame) turned +Y up, its bounding
/// box centred and its largest extent 2, with angle-weighted normals.
fn framed(points: impl Iterator<Item = DVec3>, tris: Vec<[u32; 3]>) -> Mesh {
    // +Y up, centre the bounding box, largest extent 2.
    let pts: Vec<DVec3> = points.map(|p| DVec3::new(p.x, p.z, -p.y)).collect();
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in &pts {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let centre = (lo + hi) * 0.5;
    let scale = 2.0 / (hi - lo).max_element();
    let mut mesh = Mesh {
        positions: pts
            .iter()
            .map(|p| ((*p - centre) * scale).as_vec3().to_array())
            .collect(),
        normals: vec![],
        indices: tris,
        ..Mesh::default()
    };
    mesh.normals = mesh.angle_weighted_normals();
    mesh
}
