//! The render targets of one image size: the multisampled HDR colour (4× MSAA only), the
//! depth buffer and the resolved HDR image the output pass reads, all at the rendered
//! size (the output's times the supersampling factor), and the offscreen 8-bit sRGB
//! output at the output size.

use super::{DEPTH_FORMAT, LDR_FORMAT};

/// Targets for one image size.
pub(super) struct Targets {
    /// Output size.
    pub width: u32,
    pub height: u32,
    /// The supersampling factor: the HDR targets are `scale` × the output size.
    pub scale: u32,
    pub msaa_color: Option<wgpu::Texture>,
    pub depth: wgpu::Texture,
    /// Single-sample HDR image (the resolve target with MSAA).
    pub hdr: wgpu::Texture,
    /// Offscreen tone-mapped output ([`LDR_FORMAT`]).
    pub ldr: wgpu::Texture,
    /// The output pass's group 0: its uniform and `hdr`.
    pub post_group: wgpu::BindGroup,
}

impl Targets {
    /// Creates the targets of a `width` × `height` image rendered at `scale` × that size.
    pub fn new(
        device: &wgpu::Device,
        [width, height]: [u32; 2],
        scale: u32,
        msaa: u32,
        hdr_format: wgpu::TextureFormat,
        post_layout: &wgpu::BindGroupLayout,
        post_buf: &wgpu::Buffer,
    ) -> Targets {
        let output_size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let rendered_size = wgpu::Extent3d {
            width: width * scale,
            height: height * scale,
            depth_or_array_layers: 1,
        };
        let mk = |label, format, samples, usage, size| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let ra = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let msaa_color = (msaa > 1).then(|| mk("hdr msaa", hdr_format, msaa, ra, rendered_size));
        let depth = mk("depth", DEPTH_FORMAT, msaa, ra, rendered_size);
        let hdr = mk(
            "hdr",
            hdr_format,
            1,
            ra | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
            rendered_size,
        );
        let ldr = mk(
            "ldr",
            LDR_FORMAT,
            1,
            ra | wgpu::TextureUsages::COPY_SRC,
            output_size,
        );
        let post_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post"),
            layout: post_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: post_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(
                        &hdr.create_view(&Default::default()),
                    ),
                },
            ],
        });
        Targets {
            width,
            height,
            scale,
            msaa_color,
            depth,
            hdr,
            ldr,
            post_group,
        }
    }
}
