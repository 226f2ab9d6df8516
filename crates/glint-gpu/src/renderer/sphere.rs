//! The analytic spheres' pass: ray-cast impostors on the back faces of their bounding
//! cube, each covered pixel running the ray cast once (render/sphere.wgsl), with the
//! sample mask or alpha to coverage by backend.

use super::pipelines::{PipeStage, SphereCoverage};

/// The sphere pipeline for material kind `shade_kind`.
pub(super) fn stage(shade_kind: u32, coverage: SphereCoverage) -> PipeStage {
    PipeStage {
        label: "sphere",
        vs: "vs_sphere",
        fs: match coverage {
            SphereCoverage::SampleMask => "fs_sphere",
            SphereCoverage::AlphaToCoverage => "fs_sphere_coverage",
        },
        cull: Some(wgpu::Face::Front),
        write: true,
        compare: wgpu::CompareFunction::Less,
        shade_kind,
    }
}

/// Draws one sphere (its pipeline and group bound): the 12 triangles of its bounding cube
/// (render/sphere.wgsl vs_sphere).
pub(super) fn draw(pass: &mut wgpu::RenderPass<'_>) {
    pass.draw(0..36, 0..1);
}
