// render/self_rays.wgsl — reflection rays against the object's own mesh (mesh_bvh.rs;
// docs/realtime.md). Rust port: shade/self_rays.rs. Part of the render module, assembled in
// order by shaders.rs.

// Whether this object's specular occlusion traces rays against its mesh: the view asks
// for them, the specular term is FIS (the quality mode), a packed BVH is bound and the
// lobe is narrow enough for a few rays (SELF_RAY_MAX_M).
fn self_rays_on() -> bool {
    if SELF_RAYS == 2u {
        return (g.flags & FLAG_REFLECTION_RAYS) != 0u && g.specular_samples > 0u && obj.rays_offset > 0u && obj.m <= SELF_RAY_MAX_M;
    }
    return SELF_RAYS == 1u;
}

fn transfer_word(i: u32) -> u32 {
    return bitcast<u32>(transfer[i]);
}

fn transfer_vec3(i: u32) -> vec3f {
    return vec3f(transfer[i], transfer[i + 1u], transfer[i + 2u]);
}

// 1/x, with |x| < 1e-20 taken as ±1e20 (mesh_bvh::safe_inv).
fn safe_inv(x: f32) -> f32 {
    if abs(x) < 1e-20 {
        return select(1e20, -1e20, x < 0.0);
    }
    return 1.0 / x;
}

// A hit of a ray against the mesh: distance t (< 0: none), the barycentrics of the
// triangle's vertices 1 and 2, the triangle (BVH order).
struct MeshHit {
    t: f32,
    b1: f32,
    b2: f32,
    tri: u32,
}

// The nearest hit of o + t d, t > 0, against the object's mesh (mesh_bvh::Bvh::trace).
fn trace_mesh(o: vec3f, d: vec3f) -> MeshHit {
    let base = obj.rays_offset;
    let tri_start = base + transfer_word(base + 1u);
    let vert_start = base + transfer_word(base + 2u);
    let inv = vec3f(safe_inv(d.x), safe_inv(d.y), safe_inv(d.z));
    var stack: array<u32, SELF_RAY_STACK>;
    stack[0] = 0u;
    var sp = 1u;
    var best_t = 3.4e38;
    var best = MeshHit(-1.0, 0.0, 0.0, 0u);
    while sp > 0u {
        sp = sp - 1u;
        let k = base + 4u + 8u * stack[sp];
        let t0 = (transfer_vec3(k) - o) * inv;
        let t1 = (transfer_vec3(k + 4u) - o) * inv;
        let lo = min(t0, t1);
        let hi = max(t0, t1);
        let near = max(max(max(lo.x, lo.y), lo.z), 0.0);
        let far = min(min(min(hi.x, hi.y), hi.z), best_t);
        if near > far {
            continue;
        }
        let a = transfer_word(k + 3u);
        let count = transfer_word(k + 7u);
        if count == 0u {
            stack[sp] = a + 1u;
            stack[sp + 1u] = a;
            sp = sp + 2u;
            continue;
        }
        for (var tri = a; tri < a + count; tri = tri + 1u) {
            let ti = tri_start + 3u * tri;
            let p0 = transfer_vec3(vert_start + 6u * transfer_word(ti));
            let p1 = transfer_vec3(vert_start + 6u * transfer_word(ti + 1u));
            let p2 = transfer_vec3(vert_start + 6u * transfer_word(ti + 2u));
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

// Signed curvature along the edge a → b with vertex normals na, nb: dot(Δn, Δp)/|Δp|²
// (1/R on a sphere of radius R seen from outside; 0 on a degenerate edge).
fn edge_curvature(a: vec3f, b: vec3f, na: vec3f, nb: vec3f) -> f32 {
    let e = b - a;
    let l2 = dot(e, e);
    if l2 <= 0.0 {
        return 0.0;
    }
    return dot(nb - na, e) / l2;
}

// The radiance the mesh sends from hit h back along −d, seen through a ray lobe of
// roughness m_ray: the real-time shading at the hit with its interpolated normal (facing
// the ray) and PRT diffuse, the split sum and the lights, without occlusion (one bounce,
// as the self radiance's bake).
fn self_hit_radiance(h: MeshHit, d: vec3f, m_ray: f32) -> vec3f {
    let base = obj.rays_offset;
    let ti = base + transfer_word(base + 1u) + 3u * h.tri;
    let vert_start = base + transfer_word(base + 2u);
    let i0 = transfer_word(ti);
    let i1 = transfer_word(ti + 1u);
    let i2 = transfer_word(ti + 2u);
    let b0 = 1.0 - h.b1 - h.b2;
    let q0 = transfer_vec3(vert_start + 6u * i0);
    let q1 = transfer_vec3(vert_start + 6u * i1);
    let q2 = transfer_vec3(vert_start + 6u * i2);
    let n0 = transfer_vec3(vert_start + 6u * i0 + 3u);
    let n1 = transfer_vec3(vert_start + 6u * i1 + 3u);
    let n2 = transfer_vec3(vert_start + 6u * i2 + 3u);
    let p = b0 * q0 + h.b1 * q1 + h.b2 * q2;
    var n = normalize_f(b0 * n0 + h.b1 * n1 + h.b2 * n2);
    // The hit is seen through the ray's lobe (roughness m_ray): a spread δ of ray
    // directions reaching a surface of curvature κ at distance t leaves it spread by
    // δ·|1 + 2κt| (a convex mirror adds 2κ per unit of footprint), so the hit's lobe is
    // widened by m_ray·|1 + 2κt|. κ: the triangle's mean signed curvature along its edges
    // (> 0 convex, as seen from the side the ray arrives on).
    var kappa = (edge_curvature(q0, q1, n0, n1) + edge_curvature(q1, q2, n1, n2) + edge_curvature(q2, q0, n2, n0)) / 3.0;
    if dot(n, d) > 0.0 {
        n = -n;
        kappa = -kappa;
    }
    let spread = m_ray * abs(1.0 + 2.0 * kappa * h.t);
    let m = sqrt(obj.m * obj.m + spread * spread);
    let order = prt_order();
    let nc = (order + 1u) * (order + 1u);
    var e = vec3f(0.0);
    for (var i = 0u; i < nc; i = i + 1u) {
        let t = b0 * transfer[i0 * nc + i] + h.b1 * transfer[i1 * nc + i] + h.b2 * transfer[i2 * nc + i];
        e = e + t * g.sh_rad[i].xyz;
    }
    if obj.bounce_offset > 0u {
        let bo = obj.bounce_offset;
        e = e + b0 * bounce_irradiance(bo + i0 * nc * 3u, nc) + h.b1 * bounce_irradiance(bo + i1 * nc * 3u, nc) + h.b2 * bounce_irradiance(bo + i2 * nc * 3u, nc);
    }
    let v = -d;
    let n_v = clamp(dot(n, v), 1e-4, 1.0);
    let weights = material_weights(object_kind());
    let kd = weights.xyz;
    let ks = weights.w;
    let model = object_model();
    let f0 = obj.f0.xyz;
    var color = kd * g.ambient.xyz;
    var ms = vec3f(1.0);
    if (g.flags & FLAG_DIFFUSE) != 0u {
        color = color + kd / PI * max(e, vec3f(0.0));
    }
    if ks > 0.0 && (g.flags & FLAG_SPECULAR) != 0u {
        let ab = dfg(n_v, obj.m, model);
        if (g.flags & FLAG_MULTISCATTER) != 0u {
            ms = multiscatter(f0, ab);
        }
        let r = dominant_direction(n, reflect_f(d, n), m);
        color = color + ks * (prefiltered(r, m, i32(obj.layer_base)) * (f0 * ab.x + vec3f(ab.y)) * ms);
    }
    let fp = Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, n);
    return add_lights(color, Surface(p, n, d, v, kd, ks, f0, model, m, ms, fp, 0.0));
}

// Reflection rays against the mesh itself, one per footprint tap from p (offset along the
// geometric normal), in the dominant direction of lobe m_part about each tap's normal: the
// sum of the radiance they bring back (xyz) and the number that hit (w).
fn self_rays(p: vec3f, n: vec3f, d: vec3f, fp: Footprint, m_part: f32) -> vec4f {
    let taps = tap_count(fp);
    var hits = 0.0;
    var lit = vec3f(0.0);
    let o = p + fp.ng * (SELF_RAY_OFFSET * obj.sphere.w);
    for (var j = 0u; j < taps; j = j + 1u) {
        let nj = tap_normal(n, fp, j);
        let r = dominant_direction(nj, reflect_f(d, nj), m_part);
        // A direction behind the triangle's plane keeps the environment (as the SH
        // occlusion does).
        if dot(r, fp.ng) > 0.0 {
            let h = trace_mesh(o, r);
            if h.t > 0.0 {
                hits = hits + 1.0;
                lit = lit + self_hit_radiance(h, r, m_part);
            }
        }
    }
    return vec4f(lit, hits);
}
