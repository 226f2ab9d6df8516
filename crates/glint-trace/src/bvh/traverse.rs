//! Traversal of the 8-wide tree: per-ray constants, the box and triangle kernels (AVX,
//! SSE2, scalar), and the closest-hit and any-hit loops, written once as a macro and
//! instantiated per kernel so each is compiled with its instruction set.
//!
//! The slab test picks each axis's near and far plane by the ray's direction sign, so an
//! empty lane (min +∞, max −∞) always misses; a relative margin of 2 ulps on the far
//! distance keeps it conservative (Ize 2013). Every kernel performs the same IEEE
//! operations in the same order as the scalar one (no fused multiply–add), so they agree
//! bit for bit and visit nodes in the same order.

use super::cut::{self, HemisphereCut};
use super::wide::{leaf_blocks, Node8, TriBlock, LEAF};
use super::{intersect_tri, Bvh, Kernel, Ray, RayPre, TriHit};
use std::mem::MaybeUninit;

/// Traversal stack entries: ≤ 7 per level below the root, and the collapsed tree is at
/// most as deep as the binary one (≤ 40 SAH levels + 31 median levels); a hemisphere
/// cut's entries come on top.
const STACK: usize = 512 + cut::MAX_ENTRIES;
/// Rays a stream traversal keeps in flight.
const STREAM_LANES: usize = 4;
/// Relative margin on the slab test's far distance (2 ulps).
const SLAB_MARGIN: f32 = 1.000_000_2;

/// Per-ray constants of the kernels.
pub(super) struct Pre {
    tri: RayPre,
    org: [f32; 3],
    inv: [f32; 3],
    /// The origin's coordinates on the triangle test's axes kx, ky, kz.
    org_k: [f32; 3],
    /// Row of [`Node8::bounds`] holding each axis's near plane, and its far plane.
    near: [usize; 3],
    far: [usize; 3],
}

impl Pre {
    fn new(ray: &Ray) -> Pre {
        let tri = RayPre::new(ray);
        let inv = tri.inv_dir.to_array();
        let near = std::array::from_fn(|a| if inv[a] >= 0.0 { a } else { 3 + a });
        let far = std::array::from_fn(|a| if inv[a] >= 0.0 { 3 + a } else { a });
        let org = tri.org.to_array();
        Pre {
            tri,
            org,
            inv,
            org_k: [org[tri.kx], org[tri.ky], org[tri.kz]],
            near,
            far,
        }
    }
}

/// Which lanes of a triangle block the ray hits, with their (t, b1, b2).
#[derive(Clone, Copy)]
struct BlockHits {
    mask: u32,
    t: [f32; 4],
    b1: [f32; 4],
    b2: [f32; 4],
}

#[inline(always)]
fn fmax(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}
#[inline(always)]
fn fmin(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// The scalar box kernel: lane by lane what the SIMD kernels do 4 or 8 at a time.
#[inline(always)]
fn node_scalar(n: &Node8, p: &Pre, t_max: f32, dist: &mut [f32; 8]) -> u32 {
    let mut mask = 0;
    for i in 0..8 {
        let tn = |a: usize| (n.bounds[p.near[a]][i] - p.org[a]) * p.inv[a];
        let tf = |a: usize| (n.bounds[p.far[a]][i] - p.org[a]) * p.inv[a];
        let tmin = fmax(fmax(tn(0), tn(1)), fmax(tn(2), 0.0));
        let tmax = fmin(fmin(tf(0), tf(1)), fmin(tf(2), t_max));
        dist[i] = tmin;
        if tmin <= tmax * SLAB_MARGIN {
            mask |= 1 << i;
        }
    }
    mask
}

/// The scalar triangle kernel.
#[inline(always)]
fn block_scalar(b: &TriBlock, p: &Pre, t_max: f32) -> BlockHits {
    let mut h = BlockHits {
        mask: 0,
        t: [0.0; 4],
        b1: [0.0; 4],
        b2: [0.0; 4],
    };
    for l in 0..4 {
        if let Some((t, b1, b2)) = intersect_tri(&p.tri, &b.triangle(l), t_max) {
            h.mask |= 1 << l;
            (h.t[l], h.b1[l], h.b2[l]) = (t, b1, b2);
        }
    }
    h
}

/// Pushes the children of `child` whose bit is set in `mask`, in ascending lane order;
/// returns the new stack size.
#[inline(always)]
fn push_scalar(
    stack: &mut [MaybeUninit<u32>],
    mut sp: usize,
    child: &[u32; 8],
    mut mask: u32,
) -> usize {
    while mask != 0 {
        stack[sp].write(child[mask.trailing_zeros() as usize]);
        sp += 1;
        mask &= mask - 1;
    }
    sp
}

/// Inserts the children of `child` whose bit is set in `mask`, with their entry
/// distances, into `hit[..n]` (kept sorted farthest first); returns the new length.
#[inline(always)]
fn insert_far_first(
    hit: &mut [(u32, f32)],
    mut n: usize,
    child: &[u32; 8],
    mut mask: u32,
    dist: &[f32; 8],
) -> usize {
    while mask != 0 {
        let i = mask.trailing_zeros() as usize;
        let e = (child[i], dist[i]);
        let mut j = n;
        while j > 0 && hit[j - 1].1 < e.1 {
            hit[j] = hit[j - 1];
            j -= 1;
        }
        hit[j] = e;
        n += 1;
        mask &= mask - 1;
    }
    n
}

/// Defines `$any(bvh, pre, t_max) -> bool` and `$closest(bvh, pre, t_max) -> Option<TriHit>`
/// over the box kernel `$node`, the triangle kernel `$block` and the stack push `$push`.
macro_rules! traversals {
    ($(#[$attr:meta])* fn $any:ident, $closest:ident, $stream:ident; $node:path, $block:path, $push:path) => {
        /// Any hit of every ray of `rays` into `out`, [`STREAM_LANES`] rays interleaved:
        /// each round takes one step (a node or a leaf) of every ray in flight, so the
        /// memory latency of one ray's step overlaps the work of the others. A finished
        /// ray's lane takes the next ray. Each ray's own steps are those of `$any`.
        $(#[$attr])*
        fn $stream(bvh: &Bvh, cut: Option<&HemisphereCut>, rays: &[Ray], out: &mut [bool]) {
            struct Lane {
                pre: Pre,
                t_max: f32,
                ray: usize,
                sp: usize,
                stack: [MaybeUninit<u32>; STACK + 8],
            }
            let mut lanes: [Lane; STREAM_LANES] = std::array::from_fn(|_| Lane {
                pre: Pre::new(&Ray {
                    origin: glam::Vec3A::ZERO,
                    dir: glam::Vec3A::X,
                    t_max: 0.0,
                }),
                t_max: 0.0,
                ray: usize::MAX,
                sp: 0,
                stack: [MaybeUninit::uninit(); STACK + 8],
            });
            let mut next = 0;
            let mut dist = [0f32; 8];
            // Starts the next ray that needs any traversal on `lane`: from the root, or
            // from the cut's entries that its slab tests hit (a ray hitting none of them
            // hits nothing and is answered at once).
            let mut start = |lane: &mut Lane, next: &mut usize, out: &mut [bool]| {
                while *next < rays.len() {
                    let ray = &rays[*next];
                    lane.pre = Pre::new(ray);
                    lane.t_max = ray.t_max;
                    lane.ray = *next;
                    *next += 1;
                    match cut {
                        Some(c) if c.applies(ray) => {
                            lane.sp = 0;
                            for node in &c.nodes {
                                let mask = $node(node, &lane.pre, lane.t_max, &mut dist);
                                lane.sp = $push(&mut lane.stack, lane.sp, &node.child, mask);
                            }
                        }
                        _ => {
                            lane.stack[0].write(0);
                            lane.sp = 1;
                        }
                    }
                    if lane.sp > 0 {
                        return;
                    }
                    out[lane.ray] = false;
                }
                lane.ray = usize::MAX;
            };
            for lane in &mut lanes {
                start(lane, &mut next, out);
            }
            let mut dist = [0f32; 8];
            loop {
                let mut busy = false;
                for lane in &mut lanes {
                    if lane.ray == usize::MAX {
                        continue;
                    }
                    busy = true;
                    lane.sp -= 1;
                    // SAFETY: entries below `sp` were written before `sp` passed them.
                    let cur = unsafe { lane.stack[lane.sp].assume_init() };
                    let mut hit = false;
                    if cur & LEAF != 0 {
                        let (first, count) = leaf_blocks(cur);
                        for b in &bvh.blocks[first..first + count] {
                            if $block(b, &lane.pre, lane.t_max).mask != 0 {
                                hit = true;
                                break;
                            }
                        }
                    } else {
                        let node = &bvh.nodes[cur as usize];
                        let mask = $node(node, &lane.pre, lane.t_max, &mut dist);
                        lane.sp = $push(&mut lane.stack, lane.sp, &node.child, mask);
                    }
                    if hit || lane.sp == 0 {
                        out[lane.ray] = hit;
                        start(lane, &mut next, out);
                    }
                }
                if !busy {
                    return;
                }
            }
        }

        $(#[$attr])*
        fn $any(bvh: &Bvh, p: &Pre, t_max: f32) -> bool {
            // 8 spare entries: a SIMD push stores all 8 lanes.
            let mut stack = [MaybeUninit::<u32>::uninit(); STACK + 8];
            stack[0].write(0);
            let mut sp = 1usize;
            let mut dist = [0f32; 8];
            while sp > 0 {
                sp -= 1;
                // SAFETY: entries below `sp` were written before `sp` passed them.
                let cur = unsafe { stack[sp].assume_init() };
                if cur & LEAF != 0 {
                    let (first, count) = leaf_blocks(cur);
                    for b in &bvh.blocks[first..first + count] {
                        if $block(b, p, t_max).mask != 0 {
                            return true;
                        }
                    }
                } else {
                    let node = &bvh.nodes[cur as usize];
                    let mask = $node(node, p, t_max, &mut dist);
                    sp = $push(&mut stack, sp, &node.child, mask);
                }
            }
            false
        }

        $(#[$attr])*
        fn $closest(
            bvh: &Bvh,
            p: &Pre,
            t_max: f32,
            cut: Option<&HemisphereCut>,
        ) -> Option<TriHit> {
            let mut stack = [std::mem::MaybeUninit::<(u32, f32)>::uninit(); STACK];
            let mut sp = 0usize;
            let mut cur = 0u32;
            let mut dist = [0f32; 8];
            // The closest hit so far bounds the boxes visited (`t_max`); the triangle
            // test takes hits up to and including it (`t_test`), so that of two hits at
            // the same distance the lower triangle index wins, whatever the visiting
            // order (a cut visits in another order than the root does).
            let mut t_max = t_max;
            let mut t_test = t_max;
            let mut best: Option<(f32, f32, u32)> = None; // b1, b2, triangle
            if let Some(c) = cut {
                // Start from the cut's entries the ray hits, nearest on top.
                let mut hit = [(0u32, 0f32); cut::MAX_ENTRIES];
                let mut n = 0;
                for node in &c.nodes {
                    let mask = $node(node, p, t_max, &mut dist);
                    n = insert_far_first(&mut hit, n, &node.child, mask, &dist);
                }
                if n == 0 {
                    return None;
                }
                for (slot, e) in stack[..n - 1].iter_mut().zip(&hit) {
                    slot.write(*e);
                }
                sp = n - 1;
                cur = hit[n - 1].0;
            }
            loop {
                if cur & LEAF != 0 {
                    let (first, count) = leaf_blocks(cur);
                    for k in first..first + count {
                        let h = $block(&bvh.blocks[k], p, t_test);
                        let mut m = h.mask;
                        while m != 0 {
                            let l = m.trailing_zeros() as usize;
                            let id = bvh.block_ids[k][l];
                            let closer = match best {
                                None => true,
                                Some(b) => h.t[l] < t_max || (h.t[l] == t_max && id < b.2),
                            };
                            if closer {
                                t_max = h.t[l];
                                t_test = t_max.next_up();
                                best = Some((h.b1[l], h.b2[l], id));
                            }
                            m &= m - 1;
                        }
                    }
                } else {
                    let node = &bvh.nodes[cur as usize];
                    let mask = $node(node, p, t_max, &mut dist);
                    if mask != 0 {
                        // Hit children sorted farthest first; the nearest is visited now.
                        let mut hit = [(0u32, 0f32); 8];
                        let n = insert_far_first(&mut hit, 0, &node.child, mask, &dist);
                        for (slot, e) in stack[sp..sp + n - 1].iter_mut().zip(&hit) {
                            slot.write(*e);
                        }
                        sp += n - 1;
                        cur = hit[n - 1].0;
                        continue;
                    }
                }
                // Pop, skipping what lies beyond the closest hit so far.
                loop {
                    if sp == 0 {
                        return best.map(|(b1, b2, id)| TriHit {
                            t: t_max,
                            tri: id,
                            b1,
                            b2,
                        });
                    }
                    sp -= 1;
                    // SAFETY: entries below `sp` were written before `sp` passed them.
                    let (node, near) = unsafe { stack[sp].assume_init() };
                    if near <= t_max * SLAB_MARGIN {
                        cur = node;
                        break;
                    }
                }
            }
        }
    };
}

traversals!(fn any_hit_scalar, closest_scalar, any_hit_stream_scalar; node_scalar, block_scalar, push_scalar);

#[cfg(target_arch = "x86_64")]
mod x86 {
    //! The SIMD kernels. They are plain inlined functions so that they inline into the
    //! traversals below, which carry the `target_feature` and run only when
    //! [`Kernel::available`] said so; their intrinsics are therefore sound to execute.
    use super::*;
    use std::arch::x86_64::*;

    /// The SSE2 triangle kernel: the watertight test on 4 triangles. A block with a zero
    /// edge function in any lane goes to the scalar kernel, whose double-precision
    /// re-evaluation the test prescribes there.
    #[inline(always)]
    pub(super) fn block_sse2(b: &TriBlock, p: &Pre, t_max: f32) -> BlockHits {
        // SAFETY: SSE2 is part of x86-64; TriBlock rows are 4 floats, 16-byte aligned
        // (repr align 16), and every store writes 4 floats into an array of 4.
        unsafe {
            let r = &p.tri;
            let o = [
                _mm_set1_ps(p.org_k[0]),
                _mm_set1_ps(p.org_k[1]),
                _mm_set1_ps(p.org_k[2]),
            ];
            // kx, ky, kz are < 3 by construction (RayPre::new): no bounds check.
            let rel = |c: usize| {
                let corner = b.v[c].as_ptr();
                [
                    _mm_sub_ps(_mm_load_ps(corner.add(r.kx).cast::<f32>()), o[0]),
                    _mm_sub_ps(_mm_load_ps(corner.add(r.ky).cast::<f32>()), o[1]),
                    _mm_sub_ps(_mm_load_ps(corner.add(r.kz).cast::<f32>()), o[2]),
                ]
            };
            let (a, bb, c) = (rel(0), rel(1), rel(2));
            let (sx, sy, sz) = (_mm_set1_ps(r.sx), _mm_set1_ps(r.sy), _mm_set1_ps(r.sz));
            let shear = |q: &[__m128; 3]| {
                (
                    _mm_sub_ps(q[0], _mm_mul_ps(sx, q[2])),
                    _mm_sub_ps(q[1], _mm_mul_ps(sy, q[2])),
                )
            };
            let ((ax, ay), (bx, by), (cx, cy)) = (shear(&a), shear(&bb), shear(&c));
            let u = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
            let v = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
            let w = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
            let zero = _mm_setzero_ps();
            let on_edge = _mm_or_ps(
                _mm_or_ps(_mm_cmpeq_ps(u, zero), _mm_cmpeq_ps(v, zero)),
                _mm_cmpeq_ps(w, zero),
            );
            if _mm_movemask_ps(on_edge) != 0 {
                return block_scalar(b, p, t_max);
            }
            let neg = _mm_or_ps(
                _mm_or_ps(_mm_cmplt_ps(u, zero), _mm_cmplt_ps(v, zero)),
                _mm_cmplt_ps(w, zero),
            );
            let pos = _mm_or_ps(
                _mm_or_ps(_mm_cmpgt_ps(u, zero), _mm_cmpgt_ps(v, zero)),
                _mm_cmpgt_ps(w, zero),
            );
            let det = _mm_add_ps(_mm_add_ps(u, v), w);
            let t = _mm_add_ps(
                _mm_add_ps(
                    _mm_mul_ps(u, _mm_mul_ps(sz, a[2])),
                    _mm_mul_ps(v, _mm_mul_ps(sz, bb[2])),
                ),
                _mm_mul_ps(w, _mm_mul_ps(sz, c[2])),
            );
            let inv = _mm_div_ps(_mm_set1_ps(1.0), det);
            let t = _mm_mul_ps(t, inv);
            let ok = _mm_andnot_ps(
                _mm_and_ps(neg, pos),
                _mm_and_ps(
                    _mm_cmpneq_ps(det, zero),
                    _mm_and_ps(_mm_cmpgt_ps(t, zero), _mm_cmplt_ps(t, _mm_set1_ps(t_max))),
                ),
            );
            let mut h = BlockHits {
                mask: _mm_movemask_ps(ok) as u32,
                t: [0.0; 4],
                b1: [0.0; 4],
                b2: [0.0; 4],
            };
            _mm_storeu_ps(h.t.as_mut_ptr(), t);
            _mm_storeu_ps(h.b1.as_mut_ptr(), _mm_mul_ps(v, inv));
            _mm_storeu_ps(h.b2.as_mut_ptr(), _mm_mul_ps(w, inv));
            h
        }
    }

    /// The SSE2 box kernel: the 8 lanes as two halves of 4.
    #[inline(always)]
    pub(super) fn node_sse2(n: &Node8, p: &Pre, t_max: f32, dist: &mut [f32; 8]) -> u32 {
        // SAFETY: SSE2 is part of x86-64; loads and stores are 4 floats at offset 0 or 4
        // of 8-float rows (the loads 16-byte aligned: Node8 is repr align 32).
        unsafe {
            let mut mask = 0;
            for half in 0..2 {
                // `near` and `far` are < 6 by construction (Pre::new): no bounds check.
                let row =
                    |k: usize| _mm_load_ps(n.bounds.as_ptr().add(k).cast::<f32>().add(4 * half));
                let tn = |a: usize| {
                    _mm_mul_ps(
                        _mm_sub_ps(row(p.near[a]), _mm_set1_ps(p.org[a])),
                        _mm_set1_ps(p.inv[a]),
                    )
                };
                let tf = |a: usize| {
                    _mm_mul_ps(
                        _mm_sub_ps(row(p.far[a]), _mm_set1_ps(p.org[a])),
                        _mm_set1_ps(p.inv[a]),
                    )
                };
                let tmin = _mm_max_ps(
                    _mm_max_ps(tn(0), tn(1)),
                    _mm_max_ps(tn(2), _mm_setzero_ps()),
                );
                let tmax = _mm_min_ps(
                    _mm_min_ps(tf(0), tf(1)),
                    _mm_min_ps(tf(2), _mm_set1_ps(t_max)),
                );
                let hit = _mm_cmple_ps(tmin, _mm_mul_ps(tmax, _mm_set1_ps(SLAB_MARGIN)));
                _mm_storeu_ps(dist.as_mut_ptr().add(4 * half), tmin);
                mask |= (_mm_movemask_ps(hit) as u32) << (4 * half);
            }
            mask
        }
    }

    /// The AVX box kernel: 8 lanes at once.
    #[inline(always)]
    pub(super) fn node_avx(n: &Node8, p: &Pre, t_max: f32, dist: &mut [f32; 8]) -> u32 {
        // SAFETY: called only from the AVX traversals (see the module note); rows are 8
        // floats, 32-byte aligned (Node8 is repr align 32); `dist` is 8 floats.
        unsafe {
            // `near` and `far` are < 6 by construction (Pre::new): no bounds check.
            let row = |k: usize| _mm256_load_ps(n.bounds.as_ptr().add(k).cast::<f32>());
            let tn = |a: usize| {
                _mm256_mul_ps(
                    _mm256_sub_ps(row(p.near[a]), _mm256_set1_ps(p.org[a])),
                    _mm256_set1_ps(p.inv[a]),
                )
            };
            let tf = |a: usize| {
                _mm256_mul_ps(
                    _mm256_sub_ps(row(p.far[a]), _mm256_set1_ps(p.org[a])),
                    _mm256_set1_ps(p.inv[a]),
                )
            };
            let tmin = _mm256_max_ps(
                _mm256_max_ps(tn(0), tn(1)),
                _mm256_max_ps(tn(2), _mm256_setzero_ps()),
            );
            let tmax = _mm256_min_ps(
                _mm256_min_ps(tf(0), tf(1)),
                _mm256_min_ps(tf(2), _mm256_set1_ps(t_max)),
            );
            let hit =
                _mm256_cmp_ps::<_CMP_LE_OQ>(tmin, _mm256_mul_ps(tmax, _mm256_set1_ps(SLAB_MARGIN)));
            _mm256_storeu_ps(dist.as_mut_ptr(), tmin);
            _mm256_movemask_ps(hit) as u32
        }
    }

    /// For each 8-bit mask, the lanes of its set bits in ascending order (then zeros).
    static COMPRESS: [[u32; 8]; 256] = {
        let mut t = [[0u32; 8]; 256];
        let mut m = 0;
        while m < 256 {
            let (mut lane, mut n) = (0, 0);
            while lane < 8 {
                if m & (1 << lane) != 0 {
                    t[m][n] = lane as u32;
                    n += 1;
                }
                lane += 1;
            }
            m += 1;
        }
        t
    };

    /// The AVX2 push: the hit children compressed into lane order by one permutation and
    /// stored at once (the stack has 8 spare entries).
    #[inline(always)]
    fn push_avx2(stack: &mut [MaybeUninit<u32>], sp: usize, child: &[u32; 8], mask: u32) -> usize {
        assert!(sp + 8 <= stack.len());
        // SAFETY: called only from the AVX2 traversals; 8 u32 are read from `child` and
        // the mask's table row, and written at `sp`, which the assert keeps in bounds.
        unsafe {
            let kids = _mm256_loadu_si256(child.as_ptr().cast());
            let order = _mm256_loadu_si256(COMPRESS[(mask & 0xff) as usize].as_ptr().cast());
            let packed = _mm256_permutevar8x32_epi32(kids, order);
            _mm256_storeu_si256(stack.as_mut_ptr().add(sp).cast(), packed);
        }
        sp + mask.count_ones() as usize
    }

    traversals!(#[target_feature(enable = "avx2")] fn any_hit_avx, closest_avx, any_hit_stream_avx; node_avx, block_sse2, push_avx2);
    traversals!(#[target_feature(enable = "sse2")] fn any_hit_sse2, closest_sse2, any_hit_stream_sse2; node_sse2, block_sse2, push_scalar);

    pub(super) fn any_hit(k: Kernel, bvh: &Bvh, p: &Pre, t_max: f32) -> Option<bool> {
        match k {
            // SAFETY: Kernel::Avx2 is only set after `is_x86_feature_detected!("avx2")`.
            Kernel::Avx2 => Some(unsafe { any_hit_avx(bvh, p, t_max) }),
            // SAFETY: SSE2 is part of x86-64.
            Kernel::Sse2 => Some(unsafe { any_hit_sse2(bvh, p, t_max) }),
            Kernel::Scalar => None,
        }
    }

    pub(super) fn any_hit_stream(
        k: Kernel,
        bvh: &Bvh,
        cut: Option<&HemisphereCut>,
        rays: &[Ray],
        out: &mut [bool],
    ) -> bool {
        match k {
            // SAFETY: as above.
            Kernel::Avx2 => unsafe { any_hit_stream_avx(bvh, cut, rays, out) },
            // SAFETY: SSE2 is part of x86-64.
            Kernel::Sse2 => unsafe { any_hit_stream_sse2(bvh, cut, rays, out) },
            Kernel::Scalar => return false,
        }
        true
    }

    pub(super) fn closest(
        k: Kernel,
        bvh: &Bvh,
        p: &Pre,
        t_max: f32,
        cut: Option<&HemisphereCut>,
    ) -> Option<Option<TriHit>> {
        match k {
            // SAFETY: as above.
            Kernel::Avx2 => Some(unsafe { closest_avx(bvh, p, t_max, cut) }),
            // SAFETY: SSE2 is part of x86-64.
            Kernel::Sse2 => Some(unsafe { closest_sse2(bvh, p, t_max, cut) }),
            Kernel::Scalar => None,
        }
    }
}

/// Any hit of `ray` with the tree's kernel.
pub(super) fn any_hit(bvh: &Bvh, ray: &Ray) -> bool {
    let p = Pre::new(ray);
    #[cfg(target_arch = "x86_64")]
    if let Some(r) = x86::any_hit(bvh.kernel, bvh, &p, ray.t_max) {
        return r;
    }
    any_hit_scalar(bvh, &p, ray.t_max)
}

/// Any hit of each of `rays` into `out` (same length), rays interleaved.
pub(super) fn any_hit_stream(bvh: &Bvh, rays: &[Ray], out: &mut [bool]) {
    any_hit_stream_cut(bvh, None, rays, out)
}

/// [`any_hit_stream`], the rays that `cut` applies to starting from it.
pub(super) fn any_hit_stream_cut(
    bvh: &Bvh,
    cut: Option<&HemisphereCut>,
    rays: &[Ray],
    out: &mut [bool],
) {
    assert_eq!(rays.len(), out.len());
    #[cfg(target_arch = "x86_64")]
    if x86::any_hit_stream(bvh.kernel, bvh, cut, rays, out) {
        return;
    }
    any_hit_stream_scalar(bvh, cut, rays, out)
}

/// Closest hit of `ray` with the tree's kernel: from `cut` where it applies to the ray,
/// else from the root.
pub(super) fn closest(bvh: &Bvh, ray: &Ray, cut: Option<&HemisphereCut>) -> Option<TriHit> {
    let p = Pre::new(ray);
    let cut = cut.filter(|c| c.applies(ray));
    #[cfg(target_arch = "x86_64")]
    if let Some(r) = x86::closest(bvh.kernel, bvh, &p, ray.t_max, cut) {
        return r;
    }
    closest_scalar(bvh, &p, ray.t_max, cut)
}
