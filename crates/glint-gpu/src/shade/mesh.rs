//! render/mesh.wgsl in Rust — the mesh passes: vertex transfer and fragment shading.

use super::*;

/// What the rasteriser hands render/mesh.wgsl's `fs_mesh` for one pixel: the world
/// position, the interpolated normal and PRT terms, the normal's screen-space differences
/// (`dndx`, `dndy`: WGSL's `dpdxFine`/`dpdyFine` of the normalized interpolated normal) and
/// the triangle's geometric normal `ng` (either side).
#[derive(Clone, Copy, Debug)]
pub struct MeshFragment {
    /// World position.
    pub world: Vec3,
    /// Interpolated vertex normal (not normalized).
    pub normal: Vec3,
    /// Interpolated PRT terms.
    pub vertex: MeshVertex,
    /// ∂n/∂x per pixel.
    pub dndx: Vec3,
    /// ∂n/∂y per pixel.
    pub dndy: Vec3,
    /// The triangle's geometric normal.
    pub ng: Vec3,
}

impl Shader<'_> {
    /// render/mesh.wgsl's `view_dir_to`: the view direction towards `p`.
    pub fn view_dir_to(&self, p: Vec3) -> Vec3 {
        let c = &self.g.cam;
        if c.params[0] < 0.5 {
            return v3(c.forward);
        }
        normalize(p - v3(c.origin))
    }

    /// render/mesh.wgsl's `vs_mesh` per vertex: the PRT diffuse `e_prt` (the vertex's transfer
    /// `t` dotted with the lighting), the specular visibility and the lobe's radiance from
    /// the object itself (from the vertex's self radiance `s`, where the object has one
    /// bound: `obj.self_offset` > 0), for a vertex at `position` with `normal`; `b` the
    /// vertex's coloured bounce transfer (coefficient-major, 3 channels; read where
    /// `obj.bounce_offset` > 0), added to `e_prt` with the whole lighting's SH.
    pub fn mesh_vertex(
        &self,
        obj: &ObjectU,
        position: Vec3,
        normal: Vec3,
        t: &[f32],
        b: Option<&[f32]>,
        s: Option<&[f32]>,
    ) -> MeshVertex {
        let g = self.g;
        let mut out = MeshVertex {
            e_prt: Vec3::ZERO,
            spec_vis: 1.0,
            self_lit: Vec3::ZERO,
        };
        if obj.has_prt == 1 {
            let order = g.prt_order;
            let nc = ((order + 1) * (order + 1)) as usize;
            for (i, ti) in t.iter().enumerate().take(nc) {
                out.e_prt += *ti * v3(g.sh_rad[i]);
            }
            if let Some(b) = b.filter(|_| obj.bounce_offset > 0) {
                out.e_prt += bounce_irradiance(g, b, nc);
            }
            if g.flags & FLAG_SPECULAR_OCCLUSION != 0 && obj.ks > 0.0 {
                let d = self.view_dir_to(position);
                let nn = normalize(normal);
                if nn.dot(d) < 0.0 {
                    let r = dominant_direction(nn, reflect(d, nn), obj.m);
                    let s = s.filter(|_| obj.self_offset > 0);
                    (out.spec_vis, out.self_lit) = transfer_specular(t, s, order, nn, r, obj.m);
                }
            }
        }
        out
    }

    /// render/mesh.wgsl's `fs_mesh` for interpolated `world`, `normal`, `e_prt`, `spec_vis`:
    /// two-sided, the shading normal facing the viewer.
    ///
    /// `dndx` and `dndy` are WGSL's `dpdxFine`/`dpdyFine` of the normalized interpolated
    /// normal: its value at the odd pixel of the 2×2 quad's row (column) minus the even
    /// one's, both from this pixel's triangle; `ng` the triangle's geometric normal (either
    /// side); `rays` the object's transfer and packed BVH where its reflection rays are
    /// traced (`ObjectU::rays_offset` > 0).
    pub fn mesh_fragment(
        &self,
        obj: &ObjectU,
        frag: &MeshFragment,
        rays: Option<&ObjectRays>,
    ) -> Vec3 {
        let MeshFragment {
            world,
            normal,
            vertex,
            ..
        } = *frag;
        let d = self.view_dir_to(world);
        let mut n = normalize(normal);
        let mut fp = self.mesh_footprint(frag, d);
        // The vertex outputs in their range (render/mesh.wgsl: extrapolated at pixel
        // centres outside the triangle).
        let mut v = MeshVertex {
            spec_vis: vertex.spec_vis.clamp(0.0, 1.0),
            self_lit: vertex.self_lit.max(Vec3::ZERO),
            ..vertex
        };
        if n.dot(d) > 0.0 {
            n = -n;
            fp.dndx = -fp.dndx;
            fp.dndy = -fp.dndy;
            v.spec_vis = 1.0;
            v.self_lit = Vec3::ZERO;
        }
        let at = ViewHit { p: world, n, d };
        self.shade_surface(obj, at, v, &fp, rays)
            .min(Vec3::splat(crate::uniforms::HDR_MAX))
    }

    /// render/mesh.wgsl's `mesh_footprint`: the fragment's footprint of normals seen
    /// along `d` (the geometric normal turned towards the viewer; with specular
    /// antialiasing, the normal's differences and the m² they add).
    pub fn mesh_footprint(&self, frag: &MeshFragment, d: Vec3) -> Footprint {
        let (dndx, dndy) = (frag.dndx, frag.dndy);
        let mut ng = normalize(frag.ng);
        if ng.dot(d) > 0.0 {
            ng = -ng;
        }
        Footprint::from_differences(self.g.flags, dndx, dndy, ng)
    }
}

/// render/mesh.wgsl's `bounce_irradiance`: Σ_i B_ic · sh_bounce_ic for one vertex's
/// coloured bounce transfer `b` (`nc` coefficients × 3 channels).
pub(super) fn bounce_irradiance(g: &Globals, b: &[f32], nc: usize) -> Vec3 {
    let mut e = Vec3::ZERO;
    for i in 0..nc {
        let w = g.sh_bounce[i];
        e += Vec3::new(b[3 * i] * w[0], b[3 * i + 1] * w[1], b[3 * i + 2] * w[2]);
    }
    e
}
