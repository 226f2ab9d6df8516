//! The trivial full-screen pass `glint bench frame` measures the real-time frame against:
//! one full-screen triangle writing a constant colour into a colour target of the frame's
//! size, format (rgba16f, the renderer's HDR format) and sample count (resolved when
//! multisampled), submitted and waited for like a frame. It is the least a GPU (or
//! llvmpipe) can spend on a frame of that size, so frame ÷ trivial says how much of the
//! frame is the scene's own work.

use crate::{Gpu, Result};

const SHADER: &str = "
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let x = f32((i << 1u) & 2u);
    let y = f32(i & 2u);
    return vec4f(2.0 * x - 1.0, 2.0 * y - 1.0, 0.0, 1.0);
}
@fragment fn fs() -> @location(0) vec4f {
    return vec4f(0.25, 0.5, 0.75, 1.0);
}
";

/// A full-screen constant-colour pass of a fixed size and sample count.
pub struct TrivialPass {
    pipeline: wgpu::RenderPipeline,
    target: wgpu::TextureView,
    resolve: Option<wgpu::TextureView>,
}

impl TrivialPass {
    /// The pass for `width`×`height` at `msaa` samples (1 or 4).
    pub fn new(gpu: &Gpu, width: u32, height: u32, msaa: u32) -> Result<TrivialPass> {
        let device = &gpu.device;
        let format = wgpu::TextureFormat::Rgba16Float;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("trivial pass"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("trivial pass"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            primitive: Default::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState {
                count: msaa,
                ..Default::default()
            },
            multiview_mask: None,
            cache: None,
        });
        let texture = |samples: u32| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("trivial pass target"),
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let target = texture(msaa);
        let resolve = (msaa > 1).then(|| texture(1));
        gpu.check("creating the trivial pass")?;
        Ok(TrivialPass {
            pipeline,
            target,
            resolve,
        })
    }

    /// Draws the pass once, submits it and waits for the GPU.
    pub fn render(&self, gpu: &Gpu) -> Result<()> {
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        {
            let color = crate::pass::ColorTarget {
                view: &self.target,
                resolve: self.resolve.as_ref(),
                clear: wgpu::Color::BLACK,
            };
            let mut pass = crate::pass::begin(&mut enc, "trivial pass", color, None);
            pass.set_pipeline(&self.pipeline);
            pass.draw(0..3, 0..1);
        }
        gpu.queue.submit([enc.finish()]);
        gpu.wait();
        gpu.check("the trivial pass")
    }
}
