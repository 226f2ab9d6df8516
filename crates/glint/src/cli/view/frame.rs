//! Drawing one viewer frame: the scene through the renderer's output pass, the egui panel
//! over it, presented to the window or, for screenshots, read back and written as PNG.

use super::Running;
use anyhow::Result;
use std::time::Instant;

/// Where a frame is drawn.
enum FrameTarget {
    /// The window's next surface texture.
    Window(wgpu::SurfaceTexture),
    /// An offscreen texture of the window's format (screenshots).
    Offscreen(wgpu::Texture),
}

impl FrameTarget {
    fn view(&self) -> wgpu::TextureView {
        match self {
            FrameTarget::Window(f) => f.texture.create_view(&Default::default()),
            FrameTarget::Offscreen(t) => t.create_view(&Default::default()),
        }
    }
}

impl Running {
    /// Draws one frame (scene and panel) to the window, or, with `shot`, to an offscreen
    /// texture of the window's format that is written to that PNG.
    pub(super) fn frame(&mut self, shot: Option<&std::path::Path>) -> Result<()> {
        self.poll_pending();
        self.update_view();
        let out = self.run_panel();
        let Some(target) = self.acquire_target(shot.is_some()) else {
            return Ok(());
        };
        let view = target.view();
        let mut enc = self.gpu.device.create_command_encoder(&Default::default());
        self.renderer.encode(
            &mut enc,
            &self.prepared.view,
            Some(glint_gpu::renderer::Output {
                view: &view,
                format: self.config.format,
                offset: [self.panel_px.min(self.config.width - 1), 0],
                display: Some(self.shown),
            }),
        );
        let extra = self.encode_panel(&mut enc, &view, out);
        self.gpu
            .queue
            .submit(extra.into_iter().chain([enc.finish()]));
        self.gpu.check("drawing a frame")?;
        match (target, shot) {
            (FrameTarget::Window(f), _) => self.gpu.queue.present(f),
            (FrameTarget::Offscreen(tex), Some(path)) => self.write_screenshot(&tex, path)?,
            (FrameTarget::Offscreen(_), None) => {}
        }
        self.count_frame();
        Ok(())
    }

    /// The camera for the area right of the panel (its width from the last frame), drawn
    /// at a fraction of the resolution while a drag moves it and frames are slow
    /// (glint::interactive), and the point lights (the panel's light replaces the command
    /// line's first one).
    fn update_view(&mut self) {
        let px = self.panel_px.min(self.config.width - 1);
        let (w, h) = (
            (self.config.width - px) as usize,
            self.config.height as usize,
        );
        let moving = self.drag.is_some();
        let last = self
            .frame_ms
            .back()
            .copied()
            .filter(|_| moving && self.last_moving);
        let d = self.resolution.next(moving, last);
        self.last_moving = moving;
        let (rw, rh) = glint::interactive::reduced_size(w, h, d);
        self.shown = [w as u32, h as u32];
        self.prepared.view.camera = self.orbit.camera(rw, rh);
        let mut lights = self.args_lights.clone();
        if let Some(l) = self.light.light(self.orbit.target) {
            if lights.is_empty() {
                lights.push(l);
            } else {
                lights[0] = l;
            }
        }
        self.prepared.view.lights = lights;
    }

    /// Runs the egui panel and applies what it changed (materials, a scene to load).
    fn run_panel(&mut self) -> egui::FullOutput {
        let raw = self.egui_state.take_egui_input(&self.window);
        let mut changed = false;
        let mut reload = None;
        let mut out = self.egui_ctx.clone().run_ui(raw, |ui| {
            let (c, r) = self.ui(ui);
            changed |= c;
            if r.is_some() {
                reload = r;
            }
        });
        if changed {
            self.renderer.set_materials(&self.prepared.scene.objects);
        }
        if let Some(a) = reload {
            self.args = a.clone();
            self.load(a, "scene".into());
        }
        self.egui_state
            .handle_platform_output(&self.window, std::mem::take(&mut out.platform_output));
        out
    }

    /// The texture to draw into; None when the surface must be reconfigured first.
    fn acquire_target(&mut self, offscreen: bool) -> Option<FrameTarget> {
        if offscreen {
            let tex = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("screenshot"),
                size: wgpu::Extent3d {
                    width: self.config.width,
                    height: self.config.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: self.config.format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            return Some(FrameTarget::Offscreen(tex));
        }
        match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => Some(FrameTarget::Window(f)),
            _ => {
                self.surface.configure(&self.gpu.device, &self.config);
                None
            }
        }
    }

    /// Records the panel over the scene; returns egui's own command buffers.
    fn encode_panel(
        &mut self,
        enc: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        out: egui::FullOutput,
    ) -> Vec<wgpu::CommandBuffer> {
        let ppp = self.window.scale_factor() as f32;
        let jobs = self.egui_ctx.tessellate(out.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point: ppp,
        };
        for (id, deltas) in &out.textures_delta.set {
            for delta in deltas.iter() {
                self.egui_renderer
                    .update_texture(&self.gpu.device, &self.gpu.queue, *id, delta);
            }
        }
        let extra = self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            enc,
            &jobs,
            &screen,
        );
        {
            let pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.egui_renderer
                .render(&mut pass.forget_lifetime(), &jobs, &screen);
        }
        for id in &out.textures_delta.free {
            self.egui_renderer.free_texture(id);
        }
        extra
    }

    /// Reads the offscreen frame back and writes it as PNG (atomically).
    fn write_screenshot(&self, tex: &wgpu::Texture, path: &std::path::Path) -> Result<()> {
        let bytes = glint_gpu::renderer::read_texture(&self.gpu, tex, 4)?;
        let bgra = matches!(
            self.config.format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        let rgb: Vec<u8> = bytes
            .chunks_exact(4)
            .flat_map(|p| {
                if bgra {
                    [p[2], p[1], p[0]]
                } else {
                    [p[0], p[1], p[2]]
                }
            })
            .collect();
        let mut png = vec![];
        glint_core::encode::encode_png_rgb8(&mut png, self.config.width, self.config.height, &rgb)?;
        glint_core::encode::write_atomic(path, &png)?;
        Ok(())
    }

    /// Frame time over the last 60 frames and the frame counters.
    fn count_frame(&mut self) {
        let now = Instant::now();
        self.frame_ms
            .push_back((now - self.last).as_secs_f64() * 1e3);
        if self.frame_ms.len() > 60 {
            self.frame_ms.pop_front();
        }
        self.last = now;
        self.frames += 1;
        if self.pending.is_some() {
            self.frames_while_baking += 1;
        }
    }
}
