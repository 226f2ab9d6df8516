// render/sphere.wgsl — analytic spheres (ray-cast impostors on their bounding box). Rust port:
// shade/sphere.rs. Part of the render module, assembled in order by shaders.rs.

struct SphereOut {
    @builtin(position) pos: vec4f,
}

@vertex
fn vs_sphere(@builtin(vertex_index) vi: u32) -> SphereOut {
    // 36 vertices of a cube around the sphere (12 triangles).
    var corners = array<vec3f, 8>(
        vec3f(-1.0, -1.0, -1.0), vec3f(1.0, -1.0, -1.0), vec3f(-1.0, 1.0, -1.0), vec3f(1.0, 1.0, -1.0),
        vec3f(-1.0, -1.0, 1.0), vec3f(1.0, -1.0, 1.0), vec3f(-1.0, 1.0, 1.0), vec3f(1.0, 1.0, 1.0));
    var idx = array<u32, 36>(
        0u, 2u, 1u, 1u, 2u, 3u, 4u, 5u, 6u, 5u, 7u, 6u,
        0u, 1u, 4u, 1u, 5u, 4u, 2u, 6u, 3u, 3u, 6u, 7u,
        0u, 4u, 2u, 2u, 4u, 6u, 1u, 3u, 5u, 3u, 7u, 5u);
    let p = obj.sphere.xyz + corners[idx[vi]] * (obj.sphere.w * 1.05);
    return SphereOut(project(p));
}

// Nearest hit distance of the ray (unit direction) with the sphere, or −1. The
// discriminant is r² − |oc − b d|² (no cancellation of b² against |oc|², Haines et al.,
// Ray Tracing Gems ch. 7), and the far root from the product of the roots.
fn hit_sphere(ray: Ray) -> f32 {
    let oc = ray.o - obj.sphere.xyz;
    let b = dot(oc, ray.d);
    let r2 = obj.sphere.w * obj.sphere.w;
    let f = oc - b * ray.d;
    let disc = r2 - dot(f, f);
    if disc < 0.0 {
        return -1.0;
    }
    let c = dot(oc, oc) - r2;
    var sb = 1.0;
    if b < 0.0 {
        sb = -1.0;
    }
    let q = -b - sb * sqrt(disc);
    var t0 = c / q;
    var t1 = q;
    if t0 > t1 {
        let tmp = t0;
        t0 = t1;
        t1 = tmp;
    }
    if t0 > 0.0 {
        return t0;
    }
    if t1 > 0.0 {
        return t1;
    }
    return -1.0;
}

// What a sphere impostor writes: colour, depth, and the MSAA samples its ray hits.
struct SphereSample {
    color: vec4f,
    depth: f32,
    mask: u32,
}

// Standard 4× sample positions (Vulkan / D3D), relative to the pixel's top-left corner.
const SAMPLE_POS = array<vec2f, 4>(vec2f(0.375, 0.125), vec2f(0.875, 0.375), vec2f(0.125, 0.625), vec2f(0.625, 0.875));

// The unit normal where the camera ray through pixel position xy meets the sphere, or n
// where it misses.
fn sphere_normal_at(xy: vec2f, n: vec3f) -> vec3f {
    let r = camera_ray(xy.x, xy.y);
    let t = hit_sphere(r);
    if t <= 0.0 {
        return n;
    }
    return normalize_f(r.o + t * r.d - obj.sphere.xyz);
}

// The pixel's footprint of normals on the sphere: central differences of the analytic
// normal half a pixel either side (one-sided where a neighbour misses), as mesh_footprint.
fn sphere_footprint(xy: vec2f, n: vec3f) -> Footprint {
    if (g.flags & FLAG_SPECULAR_AA) == 0u {
        return Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, n);
    }
    let dndx = sphere_normal_at(xy + vec2f(0.5, 0.0), n) - sphere_normal_at(xy - vec2f(0.5, 0.0), n);
    let dndy = sphere_normal_at(xy + vec2f(0.0, 0.5), n) - sphere_normal_at(xy - vec2f(0.0, 0.5), n);
    return footprint_of(dndx, dndy, n);
}

fn sphere_sample(pos: vec4f) -> SphereSample {
    let corner = floor(pos.xy);
    var ray = camera_ray(pos.x, pos.y);
    var t = hit_sphere(ray);
    var mask = 0xffffffffu;
    if g.msaa_samples > 1u {
        mask = 0u;
        var first = -1;
        for (var s = 0; s < 4; s = s + 1) {
            let sp = corner + SAMPLE_POS[s];
            if hit_sphere(camera_ray(sp.x, sp.y)) > 0.0 {
                mask = mask | (1u << u32(s));
                if first < 0 {
                    first = s;
                }
            }
        }
        if t <= 0.0 && first >= 0 {
            let sp = corner + SAMPLE_POS[first];
            ray = camera_ray(sp.x, sp.y);
            t = hit_sphere(ray);
        }
    }
    if t <= 0.0 || mask == 0u {
        discard;
    }
    let p = ray.o + t * ray.d;
    let n = normalize_f(p - obj.sphere.xyz);
    let clip = project(p);
    var e_prt = vec3f(0.0);
    if object_has_prt() {
        e_prt = sphere_grid_transfer(n);
    }
    // The footprint is sampled by the sphere's lights only (render/surface.wgsl's shade;
    // docs/realtime.md, "Specular antialiasing").
    return SphereSample(vec4f(min(shade(p, n, ray.d, e_prt, 1.0, vec3f(0.0), sphere_footprint(pos.xy, n)), vec3f(HDR_MAX)), 1.0), clip.z / clip.w, mask);
}

// The PRT diffuse Σ T_i L_i (plus the coloured bounce where bound) of the sphere's
// transfer at unit normal n: the bilinear blend of its grid's four points about n
// (glint_scene::prt::sphere_grid_weights; rows from +Y, columns from −Z as the lat-long
// map's).
fn sphere_grid_transfer(n: vec3f) -> vec3f {
    let c = sphere_grid_corners(n);
    let order = prt_order();
    let nc = (order + 1u) * (order + 1u);
    var e = vec3f(0.0);
    for (var q = 0u; q < 4u; q = q + 1u) {
        var ec = vec3f(0.0);
        for (var i = 0u; i < nc; i = i + 1u) {
            ec = ec + transfer[c.k[q] * nc + i] * g.sh_rad[i].xyz;
        }
        if obj.bounce_offset > 0u {
            ec = ec + bounce_irradiance(obj.bounce_offset + c.k[q] * nc * 3u, nc);
        }
        e = e + c.w[q] * ec;
    }
    return e;
}

// The four grid points about unit normal n and their bilinear weights.
struct GridCorners {
    k: array<u32, 4>,
    w: array<f32, 4>,
}

fn sphere_grid_corners(n: vec3f) -> GridCorners {
    let theta = acos(clamp(n.y, -1.0, 1.0));
    var phi = atan2(n.x, -n.z);
    if phi < 0.0 {
        phi = phi + 2.0 * PI;
    }
    let fy = theta / PI * f32(SPHERE_GRID_ROWS - 1u);
    let fx = phi / (2.0 * PI) * f32(SPHERE_GRID_COLUMNS);
    let j0 = min(u32(floor(fy)), SPHERE_GRID_ROWS - 2u);
    let i0 = u32(floor(fx)) % SPHERE_GRID_COLUMNS;
    let ty = clamp(fy - f32(j0), 0.0, 1.0);
    let tx = clamp(fx - floor(fx), 0.0, 1.0);
    let i1 = (i0 + 1u) % SPHERE_GRID_COLUMNS;
    let k = array<u32, 4>(j0 * SPHERE_GRID_COLUMNS + i0, j0 * SPHERE_GRID_COLUMNS + i1, (j0 + 1u) * SPHERE_GRID_COLUMNS + i0, (j0 + 1u) * SPHERE_GRID_COLUMNS + i1);
    let w = array<f32, 4>((1.0 - ty) * (1.0 - tx), (1.0 - ty) * tx, ty * (1.0 - tx), ty * tx);
    return GridCorners(k, w);
}

struct SphereFrag {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
    @builtin(sample_mask) mask: u32,
}

// The sphere impostor with exact per-sample coverage (the sample-mask output).
@fragment
fn fs_sphere(in: SphereOut) -> SphereFrag {
    let s = sphere_sample(in.pos);
    return SphereFrag(s.color, s.depth, s.mask);
}

struct SphereCoverageFrag {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
}

// The sphere impostor for backends without a usable sample-mask output (wgpu's OpenGL
// backend): alpha = covered samples / 4 with alpha-to-coverage, so the resolved pixel
// weights the sphere by the same coverage (which samples is the driver's choice).
@fragment
fn fs_sphere_coverage(in: SphereOut) -> SphereCoverageFrag {
    let s = sphere_sample(in.pos);
    var alpha = 1.0;
    if g.msaa_samples > 1u {
        alpha = f32(countOneBits(s.mask & 15u)) / 4.0;
    }
    return SphereCoverageFrag(vec4f(s.color.rgb, alpha), s.depth);
}
