// render/scene_rays.wgsl — reflection rays between objects: the scene's ray structure
// (scene_bvh.rs: a top level over the objects, each mesh's packed BVH, the objects'
// records with their transfers) traversed, and a hit shaded with the hit object's
// real-time shading (docs/realtime.md, "Light between objects"). Rust port:
// shade/scene_rays.rs (the traversal: scene_bvh.rs). Part of the render module, assembled
// in order by shaders.rs.

fn scene_u(i: u32) -> u32 {
    return bitcast<u32>(scene_words[i]);
}

fn scene_v3(i: u32) -> vec3f {
    return vec3f(scene_words[i], scene_words[i + 1u], scene_words[i + 2u]);
}

// Whether this object's specular traces rays against the other objects: the view asks
// for them and the scene has another object.
fn scene_rays_on() -> bool {
    if SCENE_RAYS == 2u {
        return (g.flags & FLAG_SCENE_RAYS) != 0u && g.scene_objects > 1u;
    }
    return SCENE_RAYS == 1u;
}

// A hit of a ray against the scene: distance t (< 0: none), the object, and for meshes
// the triangle (BVH order) and the barycentrics of its vertices 1 and 2.
struct SceneHit {
    t: f32,
    object: u32,
    tri: u32,
    b1: f32,
    b2: f32,
}

// An object's record (scene_bvh::Record).
struct SceneRecord {
    shape: u32,
    material: u32,
    model: u32,
    blas: u32,
    sphere: vec4f,
    kd: vec3f,
    ks: f32,
    f0: vec3f,
    m: f32,
    ior: f32,
    layer_base: f32,
    transfer: u32,
    bounce: u32,
    vertex_material: u32,
}

fn scene_record(i: u32) -> SceneRecord {
    let at = scene_u(3u) + SCENE_RECORD_WORDS * i;
    return SceneRecord(
        scene_u(at),
        scene_u(at + 1u),
        scene_u(at + 2u),
        scene_u(at + 3u),
        vec4f(scene_v3(at + 4u), scene_words[at + 7u]),
        scene_v3(at + 8u),
        scene_words[at + 11u],
        scene_v3(at + 12u),
        scene_words[at + 15u],
        scene_words[at + 16u],
        scene_words[at + 17u],
        scene_u(at + 18u),
        scene_u(at + 19u),
        scene_u(at + 20u),
    );
}

// The glTF material of mesh vertex i whose materials start at word `at` (base colour rgb,
// metallic, roughness; scene_bvh.rs).
fn scene_vertex_base(at: u32, i: u32) -> vec3f {
    return scene_v3(at + 5u * i);
}

fn scene_vertex_metal_rough(at: u32, i: u32) -> vec2f {
    return vec2f(scene_words[at + 5u * i + 3u], scene_words[at + 5u * i + 4u]);
}

// The nearest t > 0 of o + t d (d unit) on the sphere of centre c and radius r, or −1
// (scene_bvh::hit_sphere).
fn scene_hit_sphere(o: vec3f, d: vec3f, c: vec3f, r: f32) -> f32 {
    let oc = o - c;
    let b = dot(oc, d);
    let cc = dot(oc, oc) - r * r;
    let disc = b * b - cc;
    if disc < 0.0 {
        return -1.0;
    }
    let s = sqrt(disc);
    let t0 = -b - s;
    if t0 > 0.0 {
        return t0;
    }
    let t1 = -b + s;
    if t1 > 0.0 {
        return t1;
    }
    return -1.0;
}

// The nearest hit nearer than t_max of o + t d, t > 0, against the mesh whose packed BVH
// starts at word `base` of the scene (scene_bvh::SceneBvh::trace_blas).
fn trace_blas(base: u32, o: vec3f, d: vec3f, inv: vec3f, t_max: f32) -> MeshHit {
    let tri_start = base + scene_u(base + 1u);
    let vert_start = base + scene_u(base + 2u);
    var stack: array<u32, SELF_RAY_STACK>;
    stack[0] = 0u;
    var sp = 1u;
    var best_t = t_max;
    var best = MeshHit(-1.0, 0.0, 0.0, 0u);
    while sp > 0u {
        sp = sp - 1u;
        let k = base + 4u + 8u * stack[sp];
        let t0 = (scene_v3(k) - o) * inv;
        let t1 = (scene_v3(k + 4u) - o) * inv;
        let lo = min(t0, t1);
        let hi = max(t0, t1);
        let near = max(max(max(lo.x, lo.y), lo.z), 0.0);
        let far = min(min(min(hi.x, hi.y), hi.z), best_t);
        if near > far {
            continue;
        }
        let a = scene_u(k + 3u);
        let count = scene_u(k + 7u);
        if count == 0u {
            stack[sp] = a + 1u;
            stack[sp + 1u] = a;
            sp = sp + 2u;
            continue;
        }
        for (var tri = a; tri < a + count; tri = tri + 1u) {
            let ti = tri_start + 3u * tri;
            let p0 = scene_v3(vert_start + 6u * scene_u(ti));
            let p1 = scene_v3(vert_start + 6u * scene_u(ti + 1u));
            let p2 = scene_v3(vert_start + 6u * scene_u(ti + 2u));
            // Möller–Trumbore (mesh_bvh::hit_triangle).
            let e1 = p1 - p0;
            let e2 = p2 - p0;
            let pv = cross(d, e2);
            let det = dot(e1, pv);
            if abs(det) < 1e-12 {
                continue;
            }
            let inv_det = 1.0 / det;
            let tv = o - p0;
            let b1 = dot(tv, pv) * inv_det;
            if b1 < 0.0 || b1 > 1.0 {
                continue;
            }
            let qv = cross(tv, e1);
            let b2 = dot(d, qv) * inv_det;
            if b2 < 0.0 || b1 + b2 > 1.0 {
                continue;
            }
            let t = dot(e2, qv) * inv_det;
            if t > 0.0 && t < best_t {
                best_t = t;
                best = MeshHit(t, b1, b2, tri);
            }
        }
    }
    return best;
}

// The nearest hit of o + t d, t > 0, against every object of the scene but `skip`
// (scene_bvh::SceneBvh::trace).
fn trace_scene(o: vec3f, d: vec3f, skip: u32) -> SceneHit {
    let inv = vec3f(safe_inv(d.x), safe_inv(d.y), safe_inv(d.z));
    let node_start = scene_u(1u);
    let order_start = scene_u(2u);
    var stack: array<u32, SCENE_RAY_STACK>;
    stack[0] = 0u;
    var sp = 1u;
    var best_t = 3.4e38;
    var best = SceneHit(-1.0, 0u, 0u, 0.0, 0.0);
    while sp > 0u {
        sp = sp - 1u;
        let k = node_start + 8u * stack[sp];
        let t0 = (scene_v3(k) - o) * inv;
        let t1 = (scene_v3(k + 4u) - o) * inv;
        let lo = min(t0, t1);
        let hi = max(t0, t1);
        let near = max(max(max(lo.x, lo.y), lo.z), 0.0);
        let far = min(min(min(hi.x, hi.y), hi.z), best_t);
        if near > far {
            continue;
        }
        let a = scene_u(k + 3u);
        let count = scene_u(k + 7u);
        if count == 0u {
            stack[sp] = a + 1u;
            stack[sp + 1u] = a;
            sp = sp + 2u;
            continue;
        }
        for (var j = a; j < a + count; j = j + 1u) {
            let object = scene_u(order_start + j);
            if object == skip {
                continue;
            }
            let r = scene_record(object);
            if r.shape == SHAPE_SPHERE {
                let t = scene_hit_sphere(o, d, r.sphere.xyz, r.sphere.w);
                if t > 0.0 && t < best_t {
                    best_t = t;
                    best = SceneHit(t, object, 0u, 0.0, 0.0);
                }
            } else if SCENE_MESHES {
                let h = trace_blas(r.blas, o, d, inv, best_t);
                if h.t > 0.0 {
                    best_t = h.t;
                    best = SceneHit(h.t, object, h.tri, h.b1, h.b2);
                }
            }
        }
    }
    return best;
}

// The radiance object h.object sends from hit h of the ray o + t d back along −d, seen
// through a ray lobe of roughness m_ray: its real-time shading at the hit (the
// interpolated normal facing the ray; its PRT diffuse and bounce where it has a
// transfer, else the SH irradiance; the split sum with the hit's lobe widened by the
// ray's, as self_hit_radiance does; the lights with their shadows), without occlusion
// there (one bounce). Glass spheres refract the environment (glass_through); glass
// meshes pass it straight through.
fn scene_hit_radiance(h: SceneHit, o: vec3f, d: vec3f, m_ray: f32) -> vec3f {
    var r = scene_record(h.object);
    var p = o + h.t * d;
    var n = vec3f(0.0, 1.0, 0.0);
    var kappa = 0.0;
    var e = vec3f(0.0);
    let order = prt_order();
    let nc = (order + 1u) * (order + 1u);
    if r.shape == SHAPE_SPHERE {
        n = normalize_f(p - r.sphere.xyz);
        kappa = 1.0 / r.sphere.w;
        if r.material == MATERIAL_DIELECTRIC {
            return glass_through(p, d, r.sphere.xyz, r.sphere.w, r.ior);
        }
        if r.transfer > 0u {
            // Its grid transfer at the hit's normal (sphere_grid_transfer's, from the
            // scene's words).
            let c = sphere_grid_corners(n);
            for (var q = 0u; q < 4u; q = q + 1u) {
                var ec = vec3f(0.0);
                for (var i = 0u; i < nc; i = i + 1u) {
                    ec = ec + scene_words[r.transfer + c.k[q] * nc + i] * g.sh_rad[i].xyz;
                }
                if r.bounce > 0u {
                    ec = ec + scene_bounce(r.bounce + c.k[q] * nc * 3u, nc);
                }
                e = e + c.w[q] * ec;
            }
        }
    } else if SCENE_MESHES {
        if r.material == MATERIAL_DIELECTRIC {
            return env_radiance(d);
        }
        let ti = r.blas + scene_u(r.blas + 1u) + 3u * h.tri;
        let vert_start = r.blas + scene_u(r.blas + 2u);
        let i0 = scene_u(ti);
        let i1 = scene_u(ti + 1u);
        let i2 = scene_u(ti + 2u);
        let b0 = 1.0 - h.b1 - h.b2;
        let q0 = scene_v3(vert_start + 6u * i0);
        let q1 = scene_v3(vert_start + 6u * i1);
        let q2 = scene_v3(vert_start + 6u * i2);
        let n0 = scene_v3(vert_start + 6u * i0 + 3u);
        let n1 = scene_v3(vert_start + 6u * i1 + 3u);
        let n2 = scene_v3(vert_start + 6u * i2 + 3u);
        p = b0 * q0 + h.b1 * q1 + h.b2 * q2;
        n = normalize_f(b0 * n0 + h.b1 * n1 + h.b2 * n2);
        kappa = (edge_curvature(q0, q1, n0, n1) + edge_curvature(q1, q2, n1, n2) + edge_curvature(q2, q0, n2, n0)) / 3.0;
        if r.vertex_material > 0u {
            // A textured glTF material: its values at the hit from its vertices' (the
            // textures are the object's own pass's only).
            let vm = r.vertex_material;
            let base = b0 * scene_vertex_base(vm, i0) + h.b1 * scene_vertex_base(vm, i1) + h.b2 * scene_vertex_base(vm, i2);
            let mr = b0 * scene_vertex_metal_rough(vm, i0) + h.b1 * scene_vertex_metal_rough(vm, i1) + h.b2 * scene_vertex_metal_rough(vm, i2);
            r.kd = base * (1.0 - mr.x);
            r.ks = 1.0;
            r.f0 = vec3f(0.04) + (base - vec3f(0.04)) * mr.x;
            r.m = mr.y * mr.y;
        }
        if r.transfer > 0u {
            for (var i = 0u; i < nc; i = i + 1u) {
                let t = b0 * scene_words[r.transfer + i0 * nc + i] + h.b1 * scene_words[r.transfer + i1 * nc + i] + h.b2 * scene_words[r.transfer + i2 * nc + i];
                e = e + t * g.sh_rad[i].xyz;
            }
            if r.bounce > 0u {
                e = e + b0 * scene_bounce(r.bounce + i0 * nc * 3u, nc) + h.b1 * scene_bounce(r.bounce + i1 * nc * 3u, nc) + h.b2 * scene_bounce(r.bounce + i2 * nc * 3u, nc);
            }
        }
    }
    if !SCENE_OPAQUE {
        return vec3f(0.0);
    }
    if dot(n, d) > 0.0 {
        n = -n;
        kappa = -kappa;
    }
    let weights = material_weights_of(r.material, r.kd, r.ks);
    let kd = weights.xyz;
    let ks = weights.w;
    let spread = m_ray * abs(1.0 + 2.0 * kappa * h.t);
    let m = sqrt(r.m * r.m + spread * spread);
    let v = -d;
    let n_v = clamp(dot(n, v), 1e-4, 1.0);
    var color = kd * g.ambient.xyz;
    if (g.flags & FLAG_DIFFUSE) != 0u {
        if r.transfer > 0u {
            color = color + kd / PI * max(e, vec3f(0.0));
        } else {
            var irr = sh_sum_irr(n, g.sh_order);
            if r.shape == SHAPE_SPHERE {
                irr = irr + g.sphere_ground.xyz * (0.5 * (1.0 - n.y));
            }
            color = color + kd * max(irr, vec3f(0.0));
        }
    }
    var ms = vec3f(1.0);
    if ks > 0.0 && (g.flags & FLAG_SPECULAR) != 0u {
        let ab = dfg(n_v, r.m, r.model);
        if (g.flags & FLAG_MULTISCATTER) != 0u {
            ms = multiscatter(r.f0, ab);
        }
        let rr = dominant_direction(n, reflect_f(d, n), m);
        color = color + ks * (prefiltered(rr, m, i32(r.layer_base)) * (r.f0 * ab.x + vec3f(ab.y)) * ms);
    }
    let fp = Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, n);
    return add_lights(color, Surface(p, n, d, v, kd, ks, r.f0, r.model, m, ms, fp, 0.0));
}

// The coloured bounce's irradiance Σ_i B_ic · sh_bounce_ic from word `at` of the scene
// (bounce_irradiance's, for another object).
fn scene_bounce(at: u32, nc: u32) -> vec3f {
    var e = vec3f(0.0);
    for (var i = 0u; i < nc; i = i + 1u) {
        let k = at + 3u * i;
        e = e + vec3f(scene_words[k], scene_words[k + 1u], scene_words[k + 2u]) * g.sh_bounce[i].xyz;
    }
    return e;
}

// The reflection ray against the other objects from p (offset along the geometric
// normal ng) in the dominant direction of lobe m about n: the radiance it brings back,
// seen through the lobe (xyz), and whether it hit (w: 1 or 0). A direction behind the
// triangle's plane keeps the environment. One ray per pixel: the footprint's spread is
// in m, which widens the hit's lobe.
fn scene_ray(p: vec3f, n: vec3f, ng: vec3f, d: vec3f, m: f32) -> vec4f {
    // Only where the frame traces them and the lobe is glossy enough (SCENE_RAY_MAX_M).
    if !scene_rays_on() || m > SCENE_RAY_MAX_M {
        return vec4f(0.0);
    }
    let r = dominant_direction(n, reflect_f(d, n), m);
    if dot(r, ng) <= 0.0 {
        return vec4f(0.0);
    }
    let o = p + ng * (SELF_RAY_OFFSET * obj.sphere.w);
    let h = trace_scene(o, r, obj.scene_index);
    if h.t <= 0.0 {
        return vec4f(0.0);
    }
    return vec4f(scene_hit_radiance(h, o, r, m), 1.0);
}

// The share of a lobe of roughness m that sees the hit of its scene ray, for an object
// whose PRT visibility finds the share spec_vis of the lobe unoccluded: the occluded
// share 1 − spec_vis where the transfer's order resolves the lobe, the whole lobe (the
// one ray's) where it does not, weighed by the lobe's first band beyond the transfer,
// g = exp(−(L+1)(L+2) m²) (the band factors of transfer_specular). Wide lobes thus see
// the hit only over their occluded part, a mirror's over all of it (docs/realtime.md,
// "Light between objects").
fn scene_hit_share(m: f32, spec_vis: f32) -> f32 {
    let l = f32(prt_order()) + 1.0;
    let g = exp(-l * (l + 1.0) * m * m);
    return g + (1.0 - g) * (1.0 - spec_vis);
}
