//! Render-pass set-up in one place: every pass of the renderer (visibility, HDR, output,
//! shadows) and the benchmark's trivial pass has one colour attachment, cleared, and at
//! most one depth attachment.

/// The colour attachment: `view` (multisampled where `resolve` is given) cleared to `clear`.
pub(crate) struct ColorTarget<'a> {
    pub view: &'a wgpu::TextureView,
    pub resolve: Option<&'a wgpu::TextureView>,
    pub clear: wgpu::Color,
}

/// The depth attachment: cleared to 1 or loaded (a pre-pass's depth), kept or discarded.
pub(crate) struct DepthTarget<'a> {
    pub view: &'a wgpu::TextureView,
    pub load: bool,
    pub store: bool,
}

/// Begins a render pass labelled `label` on `encoder`.
pub(crate) fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    color: ColorTarget,
    depth: Option<DepthTarget>,
) -> wgpu::RenderPass<'e> {
    let store = |keep: bool| {
        if keep {
            wgpu::StoreOp::Store
        } else {
            wgpu::StoreOp::Discard
        }
    };
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: color.view,
            depth_slice: None,
            resolve_target: color.resolve,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(color.clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: depth.map(|d| wgpu::RenderPassDepthStencilAttachment {
            view: d.view,
            depth_ops: Some(wgpu::Operations {
                load: if d.load {
                    wgpu::LoadOp::Load
                } else {
                    wgpu::LoadOp::Clear(1.0)
                },
                store: store(d.store),
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
