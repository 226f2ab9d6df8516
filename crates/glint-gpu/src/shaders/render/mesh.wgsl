// render/mesh.wgsl — the mesh passes: vertex transfer, depth pre-pass, visibility pre-pass,
// fragment shading. Rust port: shade/mesh.rs. Part of the render module, assembled in order by
// shaders.rs.

// `@invariant`: the depth pre-pass (vs_mesh_depth) and the mesh pass compute the same
// clip position, bit for bit, so LessEqual accepts exactly the samples the pre-pass kept.
struct MeshOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) e_prt: vec3f,
    @location(3) spec_vis: f32,
    @location(4) self_lit: vec3f,
}

@vertex
fn vs_mesh(@location(0) position: vec3f, @location(1) normal: vec3f, @builtin(vertex_index) vi: u32) -> MeshOut {
    return mesh_vertex(position, normal, vi);
}

// The mesh pass shaded per sample (Frame::sample_shading at 4× MSAA; docs/realtime.md,
// "Per-sample shading"): the normal and the transfer's outputs interpolated at each
// sample, the position and a copy of the normal at the pixel's centre. The position
// stays the centre's: the view direction hardly changes within a pixel, and positions
// interpolated at the samples start reflection rays off the surface (llvmpipe: the
// polished teapot's highlights came out 10% dark), while the footprint's derivatives
// need the centre's values (a pixel's step whatever the sample pattern).
struct MeshSampleOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) world: vec3f,
    @location(1) @interpolate(perspective, sample) normal: vec3f,
    @location(2) @interpolate(perspective, sample) e_prt: vec3f,
    @location(3) @interpolate(perspective, sample) spec_vis: f32,
    @location(4) @interpolate(perspective, sample) self_lit: vec3f,
    @location(5) normal_centre: vec3f,
}

@vertex
fn vs_mesh_per_sample(@location(0) position: vec3f, @location(1) normal: vec3f, @builtin(vertex_index) vi: u32) -> MeshSampleOut {
    let o = mesh_vertex(position, normal, vi);
    return MeshSampleOut(o.pos, o.world, o.normal, o.e_prt, o.spec_vis, o.self_lit, o.normal);
}

fn mesh_vertex(position: vec3f, normal: vec3f, vi: u32) -> MeshOut {
    var e = vec3f(0.0);
    var spec_vis = 1.0;
    var self_lit = vec3f(0.0);
    if object_has_prt() {
        let order = prt_order();
        let nc = (order + 1u) * (order + 1u);
        for (var i = 0u; i < nc; i = i + 1u) {
            e = e + transfer[vi * nc + i] * g.sh_rad[i].xyz;
        }
        if obj.bounce_offset > 0u {
            e = e + bounce_irradiance(obj.bounce_offset + vi * nc * 3u, nc);
        }
        if (g.flags & FLAG_SPECULAR_OCCLUSION) != 0u && obj.ks > 0.0 {
            // Per vertex, for the side the transfer was baked for (a vertex seen from
            // behind keeps 1).
            let d = view_dir_to(position);
            let nn = normalize_f(normal);
            if dot(nn, d) < 0.0 {
                let r = dominant_direction(nn, reflect_f(d, nn), obj.m);
                var s0 = 0u;
                if obj.self_offset > 0u {
                    s0 = obj.self_offset + vi * nc * 3u;
                }
                let st = transfer_specular(vi * nc, s0, order, nn, r, obj.m);
                spec_vis = st.x;
                self_lit = st.yzw;
            }
        }
    }
    return MeshOut(project(position), position, normal, e, spec_vis, self_lit);
}

// The coloured bounce transfer's irradiance Σ_i B_ic · sh_bounce_ic, its coefficients
// from float `at` of `transfer` (nc × 3 channels; glint_scene::prt::Bounce).
fn bounce_irradiance(at: u32, nc: u32) -> vec3f {
    var e = vec3f(0.0);
    for (var i = 0u; i < nc; i = i + 1u) {
        let k = at + 3u * i;
        e = e + vec3f(transfer[k], transfer[k + 1u], transfer[k + 2u]) * g.sh_bounce[i].xyz;
    }
    return e;
}

struct DepthOut {
    @builtin(position) @invariant pos: vec4f,
}

// The meshes' depth pre-pass: the position alone.
@vertex
fn vs_mesh_depth(@location(0) position: vec3f) -> DepthOut {
    return DepthOut(project(position));
}

@fragment
fn fs_depth_only() -> @location(0) vec4f {
    return vec4f(0.0);
}

struct VisibilityOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) @interpolate(flat) triangle: u32,
}

// The depth pre-pass with occlusion culling (renderer/culling.rs): the mesh drawn
// unindexed, three vertices per triangle, each sample keeping the number of the nearest
// triangle that covers it.
@vertex
fn vs_mesh_visibility(@location(0) position: vec3f, @builtin(vertex_index) vi: u32) -> VisibilityOut {
    return VisibilityOut(project(position), obj.triangle_base + vi / 3u);
}

// triangle + 1 in the target's four bytes (renderer/culling.rs TRIANGLE_ID_FORMAT).
@fragment
fn fs_mesh_visibility(in: VisibilityOut) -> @location(0) vec4f {
    return unpack4x8unorm(in.triangle + 1u);
}

fn view_dir_to(p: vec3f) -> vec3f {
    if g.cam.params.x < 0.5 {
        return g.cam.forward.xyz;
    }
    return normalize_f(p - g.cam.origin.xyz);
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4f {
    return mesh_fragment(in.world, in.normal, in.e_prt, in.spec_vis, in.self_lit, in.normal, 1.0);
}

// Per sample: each of the pixel's g.msaa_samples samples covers that share of it, so the
// footprint's extent per axis is 1/√samples of the pixel's.
@fragment
fn fs_mesh_per_sample(in: MeshSampleOut) -> @location(0) vec4f {
    let extent = inverseSqrt(f32(max(g.msaa_samples, 1u)));
    return mesh_fragment(in.world, in.normal, in.e_prt, in.spec_vis, in.self_lit, in.normal_centre, extent);
}

// A mesh fragment at `world` (the pixel centre's) with the interpolated vertex outputs;
// the footprint's derivatives are taken of `normal_d` (the pixel centre's normal),
// `extent` is the shading sample's footprint per axis in pixels (1: the pixel).
fn mesh_fragment(world: vec3f, normal: vec3f, e_prt: vec3f, spec_vis_in: f32, self_lit_in: vec3f, normal_d: vec3f, extent: f32) -> vec4f {
    let d = view_dir_to(world);
    var n = normalize_f(normal);
    var fp = mesh_footprint(world, normalize_f(normal_d), extent, d);
    // The vertex outputs in their range: a pixel that MSAA shades at its centre outside
    // the triangle it partly covers reads them extrapolated (a sliver's visibility was
    // −9 on the Flight Helmet: negative light).
    var spec_vis = clamp(spec_vis_in, 0.0, 1.0);
    var self_lit = max(self_lit_in, vec3f(0.0));
    // Two-sided: the shading normal faces the viewer. The transfer was baked for the
    // vertex normal's side; seen from the other side it says nothing.
    if dot(n, d) > 0.0 {
        n = -n;
        fp.dndx = -fp.dndx;
        fp.dndy = -fp.dndy;
        spec_vis = 1.0;
        self_lit = vec3f(0.0);
    }
    return vec4f(min(shade(world, n, d, e_prt, spec_vis, self_lit, fp), vec3f(HDR_MAX)), 1.0);
}

// The footprint of a mesh fragment at `world` seen along d, from the derivatives of the
// pixel centre's unit normal `nd` (taken in uniform control flow), `extent` the shading
// sample's footprint per axis in pixels. Specular antialiasing: the pixel's spread of
// normals from the 2×2 quad's differences — the m² it adds to the lobe
// (FOOTPRINT_VARIANCE, at most FOOTPRINT_MAX, the derivatives scaled to match), which the
// specular terms sample.
fn mesh_footprint(world: vec3f, nd: vec3f, extent: f32, d: vec3f) -> Footprint {
    let dndx = dpdxFine(nd) * extent;
    let dndy = dpdyFine(nd) * extent;
    var ng = normalize_f(cross(dpdxFine(world), dpdyFine(world)));
    if dot(ng, d) > 0.0 {
        ng = -ng;
    }
    return footprint_of(dndx, dndy, ng);
}
