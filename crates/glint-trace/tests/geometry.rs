//! Meshes, the teapot and the BVH against independent answers.

use glam::Vec3A;
use glint_core::testing::shared_file;
use glint_scene::mesh::{load_obj, Mesh};
use glint_scene::teapot::{teapot, PAPER_TESSELLATION, PAPER_VERTICES};
use glint_trace::bvh::{closest_brute_force, surface_shadow_rays, Bvh, Kernel, Ray, TriHit};
use glint_trace::rng::Pcg32;
use std::collections::HashMap;

fn edge_use(m: &Mesh) -> HashMap<(u32, u32), usize> {
    let mut e = HashMap::new();
    for t in &m.indices {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *e.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    e
}

#[test]
fn teapot_matches_the_shared_obj_at_12x12_and_the_paper_preset_size() {
    let m = teapot(12);
    assert_eq!((m.positions.len(), m.indices.len()), (4657, 9120));
    if let Some(p) = shared_file("data/mesh/teapot_newell.obj") {
        let obj = load_obj(&p).unwrap();
        assert_eq!((obj.positions.len(), obj.indices.len()), (4657, 9120));
        // Same surface: every vertex of ours is within 1e-5 of one of the OBJ's (6 decimals).
        let mut grid: HashMap<(i64, i64, i64), Vec<[f32; 3]>> = HashMap::new();
        let key = |p: [f32; 3]| {
            (
                (p[0] * 1000.0) as i64,
                (p[1] * 1000.0) as i64,
                (p[2] * 1000.0) as i64,
            )
        };
        for q in &obj.positions {
            grid.entry(key(*q)).or_default().push(*q);
        }
        for v in &m.positions {
            let (kx, ky, kz) = key(*v);
            let mut best = f32::INFINITY;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        for q in grid.get(&(kx + dx, ky + dy, kz + dz)).into_iter().flatten() {
                            best = best.min(Vec3A::from(*q).distance(Vec3A::from(*v)));
                        }
                    }
                }
            }
            assert!(best < 2e-5, "vertex {v:?} is {best} from the OBJ");
        }
    }
    let paper = teapot(PAPER_TESSELLATION);
    assert!(
        paper.positions.len() >= PAPER_VERTICES,
        "{} vertices",
        paper.positions.len()
    );
}

#[test]
fn teapot_seams_are_welded_normals_are_finite_and_outward() {
    for n in [4, 12, 20] {
        let m = teapot(n);
        let edges = edge_use(&m);
        // Welded: no edge is used by more than two triangles, and the open boundary is only
        // the original's (rim, lid seam, where spout and handle meet the body): it grows
        // with n, 16·n edges, not with the number of patch seams (32 patches × 4n).
        assert!(edges.values().all(|c| *c <= 2));
        let boundary = edges.values().filter(|c| **c == 1).count();
        assert_eq!(boundary, 16 * n, "n = {n}: {boundary} boundary edges");
        let mut signed_volume = 0.0f64;
        for (t, tri) in m.indices.iter().enumerate() {
            let p = m.triangle(t);
            signed_volume += p[0].dot(p[1].cross(p[2])) as f64 / 6.0;
            let fnrm = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
            for v in tri {
                let vn = Vec3A::from(m.normals[*v as usize]);
                assert!(vn.is_finite() && (vn.length() - 1.0).abs() < 1e-4);
                let _ = fnrm;
            }
        }
        assert!(
            signed_volume > 0.0,
            "faces point outward (signed volume {signed_volume})"
        );
        // Vertex normals agree with their faces nearly everywhere (the welded handle corner
        // is the known exception, MESHES.md).
        let mut bad = 0;
        for (t, tri) in m.indices.iter().enumerate() {
            let p = m.triangle(t);
            let fnrm = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
            bad += tri
                .iter()
                .filter(|v| Vec3A::from(m.normals[**v as usize]).dot(fnrm) < 0.0)
                .count();
        }
        assert!(
            bad <= 6,
            "n = {n}: {bad} corners whose normal faces away from their triangle"
        );
    }
}

fn random_unit(r: &mut Pcg32) -> Vec3A {
    let z = 2.0 * r.next_f64() - 1.0;
    let phi = 2.0 * std::f64::consts::PI * r.next_f64();
    let s = (1.0 - z * z).sqrt();
    Vec3A::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, z as f32)
}

#[test]
fn bvh_closest_hits_equal_brute_force() {
    let m = teapot(8);
    let bvh = Bvh::build(&m);
    let mut r = Pcg32::new(3, 7);
    let mut hits = 0;
    for _ in 0..3000 {
        let origin = random_unit(&mut r) * 3.0;
        let target = random_unit(&mut r) * 0.6;
        let ray = Ray {
            origin,
            dir: (target - origin).normalize(),
            t_max: f32::INFINITY,
        };
        let a = bvh.closest(&ray);
        let b = closest_brute_force(&m, &ray);
        match (a, b) {
            (Some(a), Some(b)) => {
                hits += 1;
                assert_eq!(a.tri, b.tri, "same triangle");
                assert_eq!(a.t, b.t);
            }
            (None, None) => {}
            (a, b) => panic!("bvh {a:?} vs brute force {b:?}"),
        }
        assert_eq!(bvh.any_hit(&ray), b.is_some());
    }
    assert!(hits > 1000);
}

/// Rays of every kind a renderer shoots: random through the object, from its surface
/// (shadow and PRT rays), along the axes (zero direction components) and from inside.
fn mixed_rays(m: &Mesh, r: &mut Pcg32) -> Vec<Ray> {
    let mut rays = surface_shadow_rays(m, 16, 7);
    for _ in 0..4000 {
        let origin = random_unit(r) * 3.0;
        let target = random_unit(r) * 0.6;
        rays.push(Ray {
            origin,
            dir: (target - origin).normalize(),
            t_max: f32::INFINITY,
        });
    }
    for k in 0..600 {
        let mut d = [0.0f32; 3];
        d[k % 3] = if k % 2 == 0 { 1.0 } else { -1.0 };
        rays.push(Ray {
            origin: random_unit(r) * 0.5,
            dir: Vec3A::from(d),
            t_max: f32::INFINITY,
        });
    }
    rays
}

fn same_hit(a: Option<TriHit>, b: Option<TriHit>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => {
            a.tri == b.tri
                && a.t.to_bits() == b.t.to_bits()
                && a.b1.to_bits() == b.b1.to_bits()
                && a.b2.to_bits() == b.b2.to_bits()
        }
        (None, None) => true,
        _ => false,
    }
}

#[test]
fn every_kernel_gives_the_same_hits_bit_for_bit() {
    let m = teapot(16);
    let mut r = Pcg32::new(5, 9);
    let rays = mixed_rays(&m, &mut r);
    let kernels: Vec<Bvh> = Kernel::ALL
        .into_iter()
        .filter_map(|k| Bvh::build(&m).with_kernel(k))
        .collect();
    assert!(kernels.iter().any(|b| b.kernel() == Kernel::Scalar));
    let reference = &kernels[kernels.len() - 1];
    let mut hits = 0;
    for ray in &rays {
        let c = reference.closest(ray);
        hits += c.is_some() as usize;
        for b in &kernels {
            assert!(
                same_hit(b.closest(ray), c),
                "{:?} closest on {ray:?}",
                b.kernel()
            );
            assert_eq!(
                b.any_hit(ray),
                c.is_some(),
                "{:?} any hit on {ray:?}",
                b.kernel()
            );
        }
    }
    assert!(hits > rays.len() / 4, "{hits} hits of {}", rays.len());
    // The interleaved stream and the parallel batch answer as one call per ray does.
    let single: Vec<bool> = rays.iter().map(|r| reference.any_hit(r)).collect();
    for b in &kernels {
        for len in [0, 1, 3, 5, 1000, rays.len()] {
            let mut out = vec![true; len];
            b.any_hit_stream(&rays[..len], &mut out);
            assert_eq!(out, single[..len], "{:?} stream of {len}", b.kernel());
        }
        assert_eq!(b.any_hit_batch(&rays), single, "{:?} batch", b.kernel());
    }
}

#[test]
fn every_kernel_equals_brute_force_within_a_segment() {
    let m = teapot(6);
    let mut r = Pcg32::new(8, 2);
    let rays = mixed_rays(&m, &mut r);
    for k in Kernel::ALL {
        let Some(bvh) = Bvh::build(&m).with_kernel(k) else {
            continue;
        };
        for ray in rays.iter().step_by(3) {
            let full = closest_brute_force(&m, ray);
            assert!(same_hit(bvh.closest(ray), full), "{k:?} on {ray:?}");
            // Segments ending just before and just after the first hit.
            if let Some(h) = full {
                for t_max in [h.t * 0.999, h.t * 1.001] {
                    let seg = Ray { t_max, ..*ray };
                    let b = closest_brute_force(&m, &seg);
                    assert!(same_hit(bvh.closest(&seg), b), "{k:?} on {seg:?}");
                    assert_eq!(bvh.any_hit(&seg), b.is_some(), "{k:?} on {seg:?}");
                }
            }
        }
    }
}

#[test]
fn empty_and_single_triangle_meshes() {
    let ray = Ray {
        origin: Vec3A::new(0.2, 0.2, 1.0),
        dir: Vec3A::new(0.0, 0.0, -1.0),
        t_max: f32::INFINITY,
    };
    let empty = Mesh {
        positions: vec![],
        normals: vec![],
        indices: vec![],
        ..Default::default()
    };
    let one = Mesh {
        positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        normals: vec![[0.0, 0.0, 1.0]; 3],
        indices: vec![[0, 1, 2]],
        ..Default::default()
    };
    for k in Kernel::ALL {
        let Some(bvh) = Bvh::build(&empty).with_kernel(k) else {
            continue;
        };
        assert!(bvh.closest(&ray).is_none() && !bvh.any_hit(&ray));
        let bvh = Bvh::build(&one).with_kernel(k).unwrap();
        let h = bvh.closest(&ray).expect("the triangle is hit");
        assert_eq!((h.tri, h.t), (0, 1.0));
        assert!((h.b1 - 0.2).abs() < 1e-6 && (h.b2 - 0.2).abs() < 1e-6);
        assert!(bvh.any_hit(&ray));
        assert!(!bvh.any_hit(&Ray { t_max: 0.5, ..ray }));
    }
}

#[test]
fn the_wide_tree_is_full_and_shallow() {
    // The SAH-optimal collapse fills nodes: the paper teapot's 87320 triangles in blocks
    // of 4 need at least 87320/4 leaves, and 8-wide nodes over them at least 1/7 as many.
    let m = teapot(PAPER_TESSELLATION);
    let bvh = Bvh::build(&m);
    let blocks = bvh.block_count();
    assert!(
        blocks >= m.triangle_count() / 4 && blocks < m.triangle_count() / 3 + 1,
        "{blocks}"
    );
    assert!(bvh.node_count() < blocks / 4, "{} nodes", bvh.node_count());
    assert!(bvh.depth() <= 10, "depth {}", bvh.depth());
}

#[test]
fn closed_mesh_is_watertight_from_inside() {
    // An icosphere is closed: every ray from its centre must hit exactly one triangle,
    // including rays aimed at vertices and edges shared by several triangles.
    let Some(p) = shared_file("data/mesh/icosphere_subdiv3.obj") else {
        return;
    };
    let m = load_obj(&p).unwrap();
    let bvh = Bvh::build(&m);
    let mut dirs: Vec<Vec3A> = m
        .positions
        .iter()
        .map(|v| Vec3A::from(*v).normalize())
        .collect();
    for t in &m.indices {
        for k in 0..3 {
            let (a, b) = (
                Vec3A::from(m.positions[t[k] as usize]),
                Vec3A::from(m.positions[t[(k + 1) % 3] as usize]),
            );
            dirs.push(((a + b) * 0.5).normalize()); // edge midpoints
        }
    }
    let mut r = Pcg32::new(11, 1);
    for _ in 0..20000 {
        dirs.push(random_unit(&mut r));
    }
    for d in dirs {
        let ray = Ray {
            origin: Vec3A::ZERO,
            dir: d,
            t_max: f32::INFINITY,
        };
        assert!(bvh.closest(&ray).is_some(), "ray {d:?} slipped through");
    }
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_obj_files_give_errors_naming_file_and_line() {
    let d = tempfile::tempdir().unwrap();
    let cases = [
        ("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
        (
            "range.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n",
            "line 4",
        ),
        (
            "nan.obj",
            "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
            "line 2",
        ),
        (
            "normal.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//5\n",
            "line 5",
        ),
    ];
    for (name, text, needle) in cases {
        let p = write(d.path(), name, text);
        let e = load_obj(&p).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(needle), "{e}");
    }
    // A valid file without normals gets angle-weighted ones.
    let p = write(d.path(), "ok.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let m = load_obj(&p).unwrap();
    assert_eq!(m.normals[0], [0.0, 0.0, 1.0]);
}

#[test]
fn gltf_primitives_are_loaded_with_their_node_transforms() {
    let d = tempfile::tempdir().unwrap();
    let mut bin = Vec::new();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    for i in [0u16, 1, 2, 0] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    std::fs::write(d.path().join("tri.bin"), &bin).unwrap();
    let json = r#"{
      "asset": {"version": "2.0"},
      "buffers": [{"uri": "tri.bin", "byteLength": 44}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
        {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
      ],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "nodes": [{"children": [1], "translation": [10, 0, 0]}, {"mesh": 0, "scale": [2, 2, 2]}],
      "scenes": [{"nodes": [0]}],
      "scene": 0
    }"#;
    let p = d.path().join("tri.gltf");
    std::fs::write(&p, json).unwrap();
    let m = glint_scene::mesh::load_gltf(&p).unwrap();
    assert_eq!(
        m.positions,
        vec![[10.0, 0.0, 0.0], [12.0, 0.0, 0.0], [10.0, 2.0, 0.0]]
    );
    assert_eq!(m.indices, vec![[0, 1, 2]]);
    assert_eq!(m.normals[0], [0.0, 0.0, 1.0]);
    // A glTF with no triangles is refused.
    let empty = json.replace(r#""indices": 1"#, r#""indices": 1, "mode": 1"#);
    std::fs::write(d.path().join("lines.gltf"), empty).unwrap();
    let e = glint_scene::mesh::load_gltf(&d.path().join("lines.gltf"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no triangle"), "{e}");
}

/// Rays from each vertex of a mesh with concave parts (handle, spout, lid) into its
/// hemisphere, traced from the vertex's hemisphere cut, answer as the whole tree does
/// (any hit, and the same closest hit bit for bit), on every kernel; so do rays the cut
/// must not take (another origin, directions on or below the plane, short segments). The
/// cut is used at most vertices and the rays hit often enough that a wrong cut would show.
#[test]
fn hemisphere_cuts_answer_as_the_whole_tree() {
    use glint_core::brdf::{sampling::cosine_hemisphere, Frame};
    use glint_trace::bvh::HemisphereCut;
    let m = teapot(12);
    let mut r = Pcg32::new(21, 5);
    let eps = 3e-4;
    let kernels: Vec<Bvh> = Kernel::ALL
        .into_iter()
        .filter_map(|k| Bvh::build(&m).with_kernel(k))
        .collect();
    let (mut used, mut entries, mut blocked, mut total) = (0usize, 0usize, 0usize, 0usize);
    let mut cut = HemisphereCut::default();
    for v in (0..m.positions.len()).step_by(5) {
        let n = Vec3A::from(m.normals[v]);
        let o = Vec3A::from(m.positions[v]) + n * eps;
        let f = Frame::from_normal(n.as_dvec3());
        let mut rays: Vec<Ray> = (0..48)
            .map(|_| Ray {
                origin: o,
                dir: f
                    .to_world(cosine_hemisphere(r.next_2d()).dir)
                    .as_vec3()
                    .into(),
                t_max: f32::INFINITY,
            })
            .collect();
        // Rays the cut does not apply to, and segments.
        let t = Vec3A::from(f.t.as_vec3());
        rays.push(Ray {
            origin: o,
            dir: t,
            t_max: f32::INFINITY,
        });
        rays.push(Ray {
            origin: o,
            dir: -n + t * 0.3,
            t_max: f32::INFINITY,
        });
        rays.push(Ray {
            origin: o + t * 1e-3,
            dir: n,
            t_max: f32::INFINITY,
        });
        for k in 0..4 {
            rays.push(Ray {
                t_max: 0.05 * (k + 1) as f32,
                ..rays[k]
            });
        }
        for (i, b) in kernels.iter().enumerate() {
            b.hemisphere_cut(o, n, &mut cut);
            let single: Vec<bool> = rays.iter().map(|ray| b.any_hit(ray)).collect();
            let mut out = vec![false; rays.len()];
            b.any_hit_stream_cut(&cut, &rays, &mut out);
            assert_eq!(out, single, "{:?} at vertex {v}", b.kernel());
            for ray in &rays {
                let (from_cut, whole) = (b.closest_cut(&cut, ray), b.closest(ray));
                assert_eq!(
                    from_cut,
                    whole,
                    "{:?} closest at vertex {v}: {ray:?}",
                    b.kernel()
                );
            }
            if i == 0 {
                used += (cut.entries() > 0) as usize;
                entries += cut.entries();
                blocked += single.iter().filter(|&&h| h).count();
                total += rays.len();
            }
        }
    }
    let vertices = m.positions.len().div_ceil(5);
    assert!(
        used * 10 >= vertices * 7,
        "cut used at {used} of {vertices} vertices"
    );
    assert!(blocked * 10 > total, "{blocked} of {total} rays blocked");
    eprintln!(
        "cut used at {used} of {vertices} vertices, {:.1} entries on average; {blocked} of {total} rays blocked",
        entries as f64 / used.max(1) as f64
    );
}
