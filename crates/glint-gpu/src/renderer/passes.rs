//! The passes of a frame: the shadow passes (renderer/shadows.rs), the visibility pre-pass
//! and its compute passes when culling (renderer/culling.rs), the HDR pass (sky, then
//! every object with its pipeline for the frame's features and its bind group; resolved
//! when multisampled) and the output pass (exposure, tone mapping, sRGB by the target
//! format) into the caller's view or the offscreen sRGB target.

use super::pipelines::FrameFeatures;
use super::{Draw, Output, Renderer, LDR_FORMAT};
use crate::frame::Frame;
use crate::pass::{ColorTarget, DepthTarget};

impl Renderer {
    /// Records the HDR pass and the output pass into `encoder`; the output goes to
    /// `output` or, when None, to the offscreen sRGB target.
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &Frame,
        output: Option<Output<'_>>,
    ) {
        // Output size, and the rendered size (FrameSettings::supersample times it), the factor
        // lowered where the rendered size would exceed the largest texture (`render`
        // reports that as an error; a window drawn through `encode` gets the largest
        // factor that fits).
        let (w, h) = (view.camera.width as u32, view.camera.height as u32);
        let fit = self.supersample_limit(view);
        let fitted;
        let view = if view.settings.supersample_factor() > fit {
            let mut f = view.clone();
            f.settings.supersample = fit;
            fitted = f;
            &fitted
        } else {
            view
        };
        let k = view.settings.supersample_factor();
        let (rw, rh) = (w * k, h * k);
        self.ensure_targets(w, h, k);
        self.sync_prt(view.settings.prt);
        let mut g = self.globals_for(view);
        self.ensure_rays(&g);
        self.ensure_scene_rays(&mut g);
        self.queue
            .write_buffer(&self.globals_buf, 0, bytemuck::bytes_of(&g));
        self.last_globals = Some(g);
        self.shadow_passes(encoder, &g);
        let culled = self.occlusion_culling();
        if culled {
            self.visibility_pass(encoder, rw, rh);
        }
        // Each object's pipeline specialised for what this frame uses.
        let features: Vec<FrameFeatures> = self
            .object_blocks
            .iter()
            .map(|b| FrameFeatures::of(&g, b))
            .collect();
        for (item, f) in self.items.iter().zip(&features) {
            self.pipelines.ensure_for(item.pipe, *f);
        }
        self.hdr_pass(encoder, culled, &features);
        let offset = output.as_ref().map(|o| o.offset).unwrap_or([0, 0]);
        // Shown at `display`: the rendered pixel of a shown one is at (p − offset)·w/display
        // (exactly 1 when shown at the camera's size).
        let shown = output
            .as_ref()
            .and_then(|o| o.display)
            .filter(|d| d[0] > 0 && d[1] > 0)
            .unwrap_or([w, h]);
        let to_rendered = w as f32 / shown[0] as f32;
        self.queue.write_buffer(
            &self.post_buf,
            0,
            bytemuck::cast_slice(&[
                g.exposure,
                g.tonemap,
                offset[0] as f32,
                offset[1] as f32,
                k as f32,
                to_rendered,
                h as f32 / shown[1] as f32,
                0.0,
            ]),
        );
        self.output_pass(encoder, output, offset, shown, g.tonemap as u32);
    }

    /// The depth pre-pass with occlusion culling (renderer/culling.rs): depth and each
    /// sample's nearest mesh triangle, then the marking and compaction passes.
    fn visibility_pass(&mut self, encoder: &mut wgpu::CommandEncoder, width: u32, height: u32) {
        let culling = self.culling.as_mut().expect("culling is on");
        culling.ensure_target(width, height);
        let culling = self.culling.as_ref().expect("culling is on");
        let t = self.targets.as_ref().expect("targets made by encode");
        let depth_view = t.depth.create_view(&Default::default());
        {
            let color = ColorTarget {
                view: culling.target_view().expect("made above"),
                resolve: None,
                clear: super::culling::Culling::clear_color(),
            };
            let depth = DepthTarget {
                view: &depth_view,
                load: false,
                store: true,
            };
            let mut pass = crate::pass::begin(encoder, "visibility", color, Some(depth));
            pass.set_bind_group(0, &self.env_group, &[]);
            pass.set_bind_group(2, &self.shadows.group, &[]);
            for (i, item) in self.items.iter().enumerate() {
                if let Some((positions, vertices)) = culling.positions(i) {
                    pass.set_pipeline(
                        self.pipelines
                            .scene(super::PipeKind::MeshVisibility(item.pipe.culls_back())),
                    );
                    pass.set_bind_group(1, &item.group, &[]);
                    pass.set_vertex_buffer(0, positions.slice(..));
                    pass.draw(0..vertices, 0..1);
                }
            }
        }
        culling.encode(encoder);
    }

    /// The HDR pass; `culled`: after [`Renderer::visibility_pass`], which wrote the
    /// depth, so the meshes draw their culled indices without a pre-pass of their own.
    /// `features[i]`: what item i's pipeline is specialised for.
    fn hdr_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        culled: bool,
        features: &[FrameFeatures],
    ) {
        let t = self.targets.as_ref().expect("targets made by encode");
        let hdr_view = t.hdr.create_view(&Default::default());
        let msaa_view = t
            .msaa_color
            .as_ref()
            .map(|m| m.create_view(&Default::default()));
        let depth_view = t.depth.create_view(&Default::default());
        let (view_tex, resolve) = match &msaa_view {
            Some(m) => (m, Some(&hdr_view)),
            None => (&hdr_view, None),
        };
        let color = ColorTarget {
            view: view_tex,
            resolve,
            clear: wgpu::Color::BLACK,
        };
        let depth = DepthTarget {
            view: &depth_view,
            load: culled,
            store: false,
        };
        let mut pass = crate::pass::begin(encoder, "hdr", color, Some(depth));
        pass.set_bind_group(0, &self.env_group, &[]);
        pass.set_bind_group(2, &self.shadows.group, &[]);
        self.draw_sky(&mut pass);
        // The meshes' depth pre-pass (done by the visibility pass when culled), then
        // every object with its pipeline for the frame's features.
        if !culled {
            self.draw_mesh_depth(&mut pass);
        }
        for i in self.draw_order() {
            let (item, f) = (&self.items[i], &features[i]);
            pass.set_bind_group(1, &item.group, &[]);
            pass.set_pipeline(self.pipelines.scene_for(item.pipe, *f));
            match &item.draw {
                Draw::Mesh(mesh) => self.draw_mesh(&mut pass, i, mesh, culled),
                Draw::Sphere => super::sphere::draw(&mut pass),
            }
        }
    }

    /// The order objects are drawn in: in scene order, the glTF MASK meshes after the
    /// others, then the BLEND ones from the farthest bounding-sphere centre to the nearest
    /// (each blended over what lies behind it).
    fn draw_order(&self) -> Vec<usize> {
        let eye = self.last_globals.as_ref().map_or(glam::Vec3::ZERO, |g| {
            glam::Vec3::from_slice(&g.cam.origin[..3])
        });
        let rank = |i: usize| match self.items[i].pipe {
            super::PipeKind::MeshGltf(1, _) => 1,
            super::PipeKind::MeshGltf(2, _) => 2,
            _ => 0,
        };
        let mut order: Vec<usize> = (0..self.items.len()).collect();
        let distance = |i: usize| {
            let s = self.object_blocks[i].sphere;
            (glam::Vec3::new(s[0], s[1], s[2]) - eye).length()
        };
        order.sort_by(|&a, &b| {
            rank(a).cmp(&rank(b)).then_with(|| {
                if rank(a) == 2 {
                    distance(b).total_cmp(&distance(a))
                } else {
                    a.cmp(&b)
                }
            })
        });
        order
    }

    fn output_pass(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        output: Option<Output<'_>>,
        offset: [u32; 2],
        [w, h]: [u32; 2],
        tonemap: u32,
    ) {
        let t = self.targets.as_ref().expect("targets made by encode");
        let (out_view, format) = match output {
            Some(o) => (o.view.clone(), o.format),
            None => (t.ldr.create_view(&Default::default()), LDR_FORMAT),
        };
        let pipe = self.pipelines.post(format, tonemap);
        let color = ColorTarget {
            view: &out_view,
            resolve: None,
            clear: wgpu::Color::BLACK,
        };
        let mut pass = crate::pass::begin(encoder, "post", color, None);
        pass.set_pipeline(pipe);
        pass.set_bind_group(0, &t.post_group, &[]);
        pass.set_viewport(
            offset[0] as f32,
            offset[1] as f32,
            w as f32,
            h as f32,
            0.0,
            1.0,
        );
        pass.draw(0..3, 0..1);
    }
}
