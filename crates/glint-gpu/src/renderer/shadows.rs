//! Shadow maps of the distant lights: one orthographic depth map per shadowed light
//! (an array layer of an Rgba16Float texture holding depth as f16 + remainder, which
//! every backend renders to and reads with textureLoad), rendered before the HDR pass
//! with the light's globals ([`crate::uniforms::shadow_globals`]) and read by
//! render/distant_lights.wgsl's `shadow_visibility` (PCSS). docs/realtime.md, "Shadows".

use super::pipelines::PipeStage;
use super::uploads::{uniform_buffer, GpuMesh};
use super::{Draw, PipeKind, Renderer, DEPTH_FORMAT, SHADOW_FORMAT};
use crate::pass::{ColorTarget, DepthTarget};
use crate::uniforms::{shadow_globals, Globals, MAX_SHADOWED_LIGHTS, SHADOW_MAP_SIZE};

/// The shadow maps and what their passes bind.
pub(super) struct ShadowMaps {
    /// Layers with a map (0 for the placeholder bound when no light casts shadows).
    pub layers: u32,
    color: wgpu::Texture,
    depth: Option<wgpu::Texture>,
    /// The maps' array view, as group 2 binds it.
    view: wgpu::TextureView,
    /// Group 2 of the HDR pass: the maps and the scene's ray structure.
    pub group: wgpu::BindGroup,
    /// Per layer: the light's globals and group 0 of its pass.
    lights: Vec<(wgpu::Buffer, wgpu::BindGroup)>,
}

impl ShadowMaps {
    /// Maps for `layers` lights (0: a 1×1 placeholder). At least two array layers are
    /// made: wgpu's OpenGL backend makes one-layer textures plain 2D textures.
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        globals_layout: &wgpu::BindGroupLayout,
        layers: u32,
        scene_rays: &wgpu::Buffer,
    ) -> ShadowMaps {
        let size = if layers == 0 { 1 } else { SHADOW_MAP_SIZE };
        let extent = |l: u32| wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: l,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow maps"),
            size: extent(layers.max(2)),
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let depth = (layers > 0).then(|| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some("shadow depth"),
                size: extent(1),
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
        });
        let view = color.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let group = frame_group(device, layout, &view, scene_rays);
        let lights = (0..layers)
            .map(|_| {
                let buf = uniform_buffer(device, "shadow globals", size_of::<Globals>() as u64);
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("shadow globals"),
                    layout: globals_layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: buf.as_entire_binding(),
                    }],
                });
                (buf, group)
            })
            .collect();
        ShadowMaps {
            layers,
            color,
            depth,
            view,
            group,
            lights,
        }
    }

    /// Binds group 2 again with `scene_rays` (the scene's ray structure changed).
    pub fn rebind(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        scene_rays: &wgpu::Buffer,
    ) {
        self.group = frame_group(device, layout, &self.view, scene_rays);
    }
}

/// Group 2 of the HDR pass: the shadow maps' array `view` and the scene's ray structure.
fn frame_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    view: &wgpu::TextureView,
    scene_rays: &wgpu::Buffer,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shadow maps and scene rays"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(view),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: scene_rays.as_entire_binding(),
            },
        ],
    })
}

/// Distant lights of `g` that get a shadow map.
pub(super) fn shadowed_lights(g: &Globals) -> u32 {
    if g.flags & crate::uniforms::FLAG_SHADOWS == 0 {
        return 0;
    }
    (g.distant_count as usize).min(MAX_SHADOWED_LIGHTS) as u32
}

/// The shadow passes' pipelines (depth into the light's orthographic frame).
pub(super) fn stage(kind: PipeKind) -> PipeStage {
    let (label, vs, fs, cull) = match kind {
        PipeKind::ShadowMesh => ("shadow mesh", "vs_shadow_mesh", "fs_shadow_mesh", None),
        PipeKind::ShadowMeshGltf => ("shadow gltf", "vs_shadow_gltf", "fs_shadow_gltf", None),
        PipeKind::ShadowSphere => (
            "shadow sphere",
            "vs_sphere",
            "fs_shadow_sphere",
            Some(wgpu::Face::Front),
        ),
        _ => unreachable!("not a shadow pass: {kind:?}"),
    };
    PipeStage {
        label,
        vs,
        fs,
        cull,
        write: true,
        compare: wgpu::CompareFunction::Less,
        shade_kind: 255,
    }
}

impl Renderer {
    /// Records one shadow pass per shadowed distant light of `g` (maps made or grown on
    /// first need).
    pub(super) fn shadow_passes(&mut self, encoder: &mut wgpu::CommandEncoder, g: &Globals) {
        let n = shadowed_lights(g);
        if n == 0 {
            return;
        }
        if self.shadows.layers < n {
            self.shadows = ShadowMaps::new(
                &self.device,
                &self.pipelines.shadow_layout,
                &self.pipelines.shadow_globals_layout,
                n,
                &self.scene_rays.buf,
            );
        }
        self.pipelines.ensure(PipeKind::ShadowMesh);
        self.pipelines.ensure(PipeKind::ShadowMeshGltf);
        self.pipelines.ensure(PipeKind::ShadowSphere);
        let depth_view = self
            .shadows
            .depth
            .as_ref()
            .expect("maps with layers have a depth buffer")
            .create_view(&Default::default());
        for i in 0..n as usize {
            let (buf, group) = &self.shadows.lights[i];
            self.queue
                .write_buffer(buf, 0, bytemuck::bytes_of(&shadow_globals(g, i)));
            let layer = self
                .shadows
                .color
                .create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: i as u32,
                    array_layer_count: Some(1),
                    ..Default::default()
                });
            // The far plane everywhere nothing is drawn (packed depth 1 + 0).
            let color = ColorTarget {
                view: &layer,
                resolve: None,
                clear: wgpu::Color {
                    r: 1.0,
                    g: 0.0,
                    b: 0.0,
                    a: 1.0,
                },
            };
            let depth = DepthTarget {
                view: &depth_view,
                load: false,
                store: false,
            };
            let mut pass = crate::pass::begin(encoder, "shadow", color, Some(depth));
            pass.set_bind_group(0, group, &[]);
            for item in &self.items {
                pass.set_bind_group(1, &item.group, &[]);
                match &item.draw {
                    Draw::Mesh(GpuMesh {
                        vertices,
                        indices,
                        count,
                    }) => {
                        // MASK and BLEND meshes with their coverage (the material's
                        // textures bound as in the mesh pass).
                        match (&item.maps, item.pipe.without_pre_pass()) {
                            (Some(maps), true) => {
                                pass.set_pipeline(self.pipelines.scene(PipeKind::ShadowMeshGltf));
                                pass.set_bind_group(3, &maps.group, &[]);
                                pass.set_vertex_buffer(1, maps.attributes.slice(..));
                            }
                            _ => pass.set_pipeline(self.pipelines.scene(PipeKind::ShadowMesh)),
                        }
                        pass.set_vertex_buffer(0, vertices.slice(..));
                        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                        pass.draw_indexed(0..*count, 0, 0..1);
                    }
                    Draw::Sphere => {
                        pass.set_pipeline(self.pipelines.scene(PipeKind::ShadowSphere));
                        pass.draw(0..36, 0..1);
                    }
                }
            }
        }
    }
}
