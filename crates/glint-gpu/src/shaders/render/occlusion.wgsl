// render/occlusion.wgsl — specular occlusion from the shadowed transfer
// (glint_core::brdf::occlusion; docs/realtime.md). Rust port: shade/occlusion.rs. Part of the
// render module, assembled in order by shaders.rs.

// The visible share of the specular lobe around r at a mesh vertex with shadowed transfer
// T_i = ∫ V max(n·ω, 0) Y_i dω (order `order`, at `t0` in `transfer`): T and the
// unoccluded transfer A_l Y_i(n), each low-passed by the lobe (a Gaussian of variance
// 2m² per axis: band factor exp(−l(l+1)m²)), are read at r and divided.
// With the vertex's self radiance S_i = ∫ (1 − V) L_self max(n·ω, 0) Y_i dω at `s0`
// (s0 > 0), also the radiance the occluded share of the lobe receives from the object
// itself: (1 − visible share) × the mean of L_self over the lobe's occluded part (S and
// the occluded weight, both low-passed and read at r, divided), bounded by SELF_MEAN_BOUND
// × its mean over all of the vertex's occluded directions (S_00 over the occluded
// Y_00 weight), which alone stands where the lobe's occluded part is below SELF_LOBE_MIN
// of the lobe. Returns (visible share, that radiance).
fn transfer_specular(t0: u32, s0: u32, order: u32, n: vec3f, r: vec3f, m: f32) -> vec4f {
    if order == 2u {
        return transfer_specular_order2(t0, s0, n, r, m);
    }
    var y: array<f32, 81>;
    sh_unnormalised(r, order, &y);
    let x = dot(n, r);
    var occluded = 0.0;
    var open = 0.0;
    var self_lit = vec3f(0.0);
    var p_prev = 1.0;
    var p = x;
    for (var l = 0u; l <= order; l = l + 1u) {
        let lf = f32(l);
        let g_l = exp(-lf * (lf + 1.0) * m * m);
        var band = 0.0;
        var band_self = vec3f(0.0);
        for (var i = l * l; i < (l + 1u) * (l + 1u); i = i + 1u) {
            let yk = PRT_SH_K[i] * y[i];
            band = band + transfer[t0 + i] * yk;
            if s0 > 0u {
                let s = s0 + 3u * i;
                band_self = band_self + vec3f(transfer[s], transfer[s + 1u], transfer[s + 2u]) * yk;
            }
        }
        occluded = occluded + g_l * band;
        self_lit = self_lit + g_l * band_self;
        // Σ_m A_l Y_lm(n) Y_lm(r) = A_l (2l+1)/(4π) P_l(n·r).
        var p_l = 1.0;
        if l == 1u {
            p_l = x;
        } else if l > 1u {
            let next = ((2.0 * lf - 1.0) * x * p - (lf - 1.0) * p_prev) / lf;
            p_prev = p;
            p = next;
            p_l = p;
        }
        open = open + g_l * PRT_COSINE_LOBE[l] * (2.0 * lf + 1.0) / (4.0 * PI) * p_l;
    }
    if open <= 1e-4 {
        return vec4f(1.0, 0.0, 0.0, 0.0);
    }
    let vis = clamp(occluded / open, 0.0, 1.0);
    var mean_self = vec3f(0.0);
    if s0 > 0u {
        let occ0 = PRT_COSINE_LOBE[0] * PRT_SH_K[0] - transfer[t0];
        if occ0 > 1e-3 {
            mean_self = max(vec3f(transfer[s0], transfer[s0 + 1u], transfer[s0 + 2u]) / occ0, vec3f(0.0));
        }
        let occ_lobe = open - occluded;
        if occ_lobe > SELF_LOBE_MIN * open {
            mean_self = min(max(self_lit / occ_lobe, vec3f(0.0)), SELF_MEAN_BOUND * mean_self);
        }
    }
    return vec4f(vis, (1.0 - vis) * mean_self);
}

// transfer_specular at order 2 written out: the same operations in the same order, with
// no local array (llvmpipe keeps an array indexed in a loop in memory, lane by lane).
fn transfer_specular_order2(t0: u32, s0: u32, n: vec3f, r: vec3f, m: f32) -> vec4f {
    // sh_unnormalised(r, 2), step by step.
    let y0 = 1.0;
    let y2 = r.z * 1.0 * 1.0;
    let y6 = (3.0 * r.z * y2 - 1.0 * 1.0) / 2.0;
    let c1 = 1.0 * r.x - 0.0 * r.y;
    let s1 = 0.0 * r.x + 1.0 * r.y;
    let y3 = 1.0 * c1;
    let y1 = 1.0 * s1;
    let p21 = r.z * 3.0 * 1.0;
    let y7 = p21 * c1;
    let y5 = p21 * s1;
    let c2 = c1 * r.x - s1 * r.y;
    let s2 = s1 * r.x + c1 * r.y;
    let y8 = 3.0 * c2;
    let y4 = 3.0 * s2;
    let yk = array<f32, 9>(
        PRT_SH_K[0] * y0, PRT_SH_K[1] * y1, PRT_SH_K[2] * y2, PRT_SH_K[3] * y3, PRT_SH_K[4] * y4,
        PRT_SH_K[5] * y5, PRT_SH_K[6] * y6, PRT_SH_K[7] * y7, PRT_SH_K[8] * y8);
    let x = dot(n, r);
    let t = array<f32, 9>(
        transfer[t0], transfer[t0 + 1u], transfer[t0 + 2u], transfer[t0 + 3u], transfer[t0 + 4u],
        transfer[t0 + 5u], transfer[t0 + 6u], transfer[t0 + 7u], transfer[t0 + 8u]);
    let band0 = 0.0 + t[0] * yk[0];
    let band1 = ((0.0 + t[1] * yk[1]) + t[2] * yk[2]) + t[3] * yk[3];
    let band2 = ((((0.0 + t[4] * yk[4]) + t[5] * yk[5]) + t[6] * yk[6]) + t[7] * yk[7]) + t[8] * yk[8];
    let g0 = exp(-0.0 * (0.0 + 1.0) * m * m);
    let g1 = exp(-1.0 * (1.0 + 1.0) * m * m);
    let g2 = exp(-2.0 * (2.0 + 1.0) * m * m);
    let occluded = ((0.0 + g0 * band0) + g1 * band1) + g2 * band2;
    let p2 = ((2.0 * 2.0 - 1.0) * x * x - (2.0 - 1.0) * 1.0) / 2.0;
    let open = ((0.0 + g0 * PRT_COSINE_LOBE[0] * (2.0 * 0.0 + 1.0) / (4.0 * PI) * 1.0)
        + g1 * PRT_COSINE_LOBE[1] * (2.0 * 1.0 + 1.0) / (4.0 * PI) * x)
        + g2 * PRT_COSINE_LOBE[2] * (2.0 * 2.0 + 1.0) / (4.0 * PI) * p2;
    if open <= 1e-4 {
        return vec4f(1.0, 0.0, 0.0, 0.0);
    }
    let vis = clamp(occluded / open, 0.0, 1.0);
    var mean_self = vec3f(0.0);
    if s0 > 0u {
        let self0 = vec3f(0.0) + transfer_vec3(s0) * yk[0];
        let self1 = ((vec3f(0.0) + transfer_vec3(s0 + 3u) * yk[1]) + transfer_vec3(s0 + 6u) * yk[2]) + transfer_vec3(s0 + 9u) * yk[3];
        let self2 = ((((vec3f(0.0) + transfer_vec3(s0 + 12u) * yk[4]) + transfer_vec3(s0 + 15u) * yk[5]) + transfer_vec3(s0 + 18u) * yk[6]) + transfer_vec3(s0 + 21u) * yk[7]) + transfer_vec3(s0 + 24u) * yk[8];
        let self_lit = ((vec3f(0.0) + g0 * self0) + g1 * self1) + g2 * self2;
        let occ0 = PRT_COSINE_LOBE[0] * PRT_SH_K[0] - transfer[t0];
        if occ0 > 1e-3 {
            mean_self = max(transfer_vec3(s0) / occ0, vec3f(0.0));
        }
        let occ_lobe = open - occluded;
        if occ_lobe > SELF_LOBE_MIN * open {
            mean_self = min(max(self_lit / occ_lobe, vec3f(0.0)), SELF_MEAN_BOUND * mean_self);
        }
    }
    return vec4f(vis, (1.0 - vis) * mean_self);
}
