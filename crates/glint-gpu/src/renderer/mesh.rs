//! The mesh passes: the depth pre-pass (or, with occlusion culling, the visibility
//! pre-pass of renderer/culling.rs) and each mesh drawn with its pipeline for the frame's
//! features, per pixel or per sample (render/mesh.wgsl).

use super::pipelines::{FrameFeatures, PipeStage};
use super::uploads::GpuMesh;
use super::{Draw, PipeKind, Renderer};

/// The pipelines of the mesh passes.
pub(super) fn stage(kind: PipeKind, features: FrameFeatures) -> PipeStage {
    let cull = kind.culls_back()
        || matches!(
            kind,
            PipeKind::MeshDepth(true) | PipeKind::MeshVisibility(true)
        );
    let stage = |label, vs, fs, write, compare, shade_kind| PipeStage {
        label,
        vs,
        fs,
        cull: cull.then_some(wgpu::Face::Back),
        write,
        compare,
        shade_kind,
    };
    match kind {
        PipeKind::MeshDepth(_) => stage(
            "mesh depth",
            "vs_mesh_depth",
            "fs_depth_only",
            true,
            wgpu::CompareFunction::Less,
            255,
        ),
        // LessEqual: of triangles at the same depth the last drawn keeps the sample, as
        // it does in the mesh pass (LessEqual) without culling.
        PipeKind::MeshVisibility(_) => stage(
            "mesh visibility",
            "vs_mesh_visibility",
            "fs_mesh_visibility",
            true,
            wgpu::CompareFunction::LessEqual,
            255,
        ),
        // After the depth pre-pass: every sample whose depth the pre-pass wrote.
        PipeKind::Mesh(k) if features.per_sample => stage(
            "mesh per sample",
            "vs_mesh_per_sample",
            "fs_mesh_per_sample",
            false,
            wgpu::CompareFunction::LessEqual,
            k,
        ),
        PipeKind::Mesh(k) => stage(
            "mesh",
            "vs_mesh",
            "fs_mesh",
            false,
            wgpu::CompareFunction::LessEqual,
            k,
        ),
        // glTF materials, per pixel or per sample: OPAQUE after
        // the pre-pass, MASK writing the depth its fragments keep, BLEND without writes.
        PipeKind::MeshGltf(mode, _) => {
            let (label, vs, fs) = if features.per_sample {
                (
                    "mesh gltf per sample",
                    "vs_mesh_gltf_per_sample",
                    "fs_mesh_gltf_per_sample",
                )
            } else {
                ("mesh gltf", "vs_mesh_gltf", "fs_mesh_gltf")
            };
            stage(
                label,
                vs,
                fs,
                mode == 1,
                wgpu::CompareFunction::LessEqual,
                crate::uniforms::material_kind::PAPER,
            )
        }
        _ => unreachable!("not a mesh pass: {kind:?}"),
    }
}

impl Renderer {
    /// The meshes' depth pre-pass in the HDR pass (PipeKind::MeshDepth), where the
    /// visibility pass has not written the depth (no culling).
    pub(super) fn draw_mesh_depth(&self, pass: &mut wgpu::RenderPass<'_>) {
        for item in self.items.iter().filter(|i| !i.pipe.without_pre_pass()) {
            if let Draw::Mesh(GpuMesh {
                vertices,
                indices,
                count,
            }) = &item.draw
            {
                pass.set_bind_group(1, &item.group, &[]);
                pass.set_pipeline(
                    self.pipelines
                        .scene(PipeKind::MeshDepth(item.pipe.culls_back())),
                );
                pass.set_vertex_buffer(0, vertices.slice(..));
                pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..*count, 0, 0..1);
            }
        }
    }

    /// Draws mesh `i` (its pipeline and group bound), with the culling pass's compacted
    /// index buffer where `culled`.
    pub(super) fn draw_mesh(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        i: usize,
        mesh: &GpuMesh,
        culled: bool,
    ) {
        let culled_indices = self
            .culling
            .as_ref()
            .filter(|_| culled)
            .and_then(|c| c.indices(i));
        let indices = culled_indices.unwrap_or(&mesh.indices);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        if let Some(maps) = &self.items[i].maps {
            pass.set_bind_group(3, &maps.group, &[]);
            pass.set_vertex_buffer(1, maps.attributes.slice(..));
        }
        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.count, 0, 0..1);
    }
}
