//! The sky pass: the environment drawn first in the HDR pass, one full-screen triangle
//! (render/sky.wgsl), no depth test.

use super::pipelines::PipeStage;
use super::{PipeKind, Renderer};

/// The sky's pipeline.
pub(super) const STAGE: PipeStage = PipeStage {
    label: "sky",
    vs: "vs_sky",
    fs: "fs_sky",
    cull: None,
    write: false,
    compare: wgpu::CompareFunction::Always,
    shade_kind: 255,
};

impl Renderer {
    /// Draws the sky into the HDR pass (the environment group at 0 already bound).
    pub(super) fn draw_sky(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(self.pipelines.scene(PipeKind::Sky));
        pass.set_bind_group(1, &self.dummy_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
