//! Shadow maps of the distant lights: one orthographic depth map per shadowed light
//! (an array layer of an Rgba16Float texture holding depth as f16 + remainder, which
//! every backend renders to and reads with textureLoad), rendered before the HDR pass
//! with the light's globals ([`crate::uniforms::shadow_globals`]) and read by
//! render/distant_lights.wgsl's `shadow_visibility` (PCSS); and of the point and spot
//! lights: a cube of six 90° perspective faces per light in a second array
//! ([`crate::uniforms::punctual_shadow_globals`]), read by render/surface.wgsl's
//! `punctual_shadow`. docs/realtime.md, "Shadows".

use super::pipelines::PipeStage;
use super::uploads::{uniform_buffer, GpuMesh};
use super::{Draw, PipeKind, Renderer, DEPTH_FORMAT, SHADOW_FORMAT};
use crate::pass::{ColorTarget, DepthTarget};
use crate::uniforms::{
    punctual_shadow_globals, shadow_globals, Globals, MAX_SHADOWED_LIGHTS, PUNCTUAL_SHADOW_SIZE,
    SHADOW_MAP_SIZE,
};

/// One array of shadow maps (a layer per map) and its passes' targets and globals, made
/// once with the array.
struct MapArray {
    /// Layers with a map (0 for the placeholder bound when no light casts shadows).
    layers: u32,
    /// The maps' array view, as group 2 binds it.
    view: wgpu::TextureView,
    /// The passes' depth buffer (None for the placeholder).
    depth: Option<wgpu::TextureView>,
    /// Per layer: its view as a pass's target, the pass's globals and its group 0.
    passes: Vec<(wgpu::TextureView, wgpu::Buffer, wgpu::BindGroup)>,
}

impl MapArray {
    /// `layers` maps of `size`² (0: a 1×1 placeholder). At least two array layers are
    /// made, and never a multiple of six: wgpu's OpenGL backend makes one-layer textures
    /// plain 2D textures, and square ones of 6k layers cube maps (wgpu-hal's
    /// `get_info_from_desc`), which its 2D-array views then read as zeros.
    fn new(
        device: &wgpu::Device,
        globals_layout: &wgpu::BindGroupLayout,
        layers: u32,
        size: u32,
    ) -> MapArray {
        let size = if layers == 0 { 1 } else { size };
        let extent = |l: u32| wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: l,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow maps"),
            size: extent(match layers.max(2) {
                l if l % 6 == 0 => l + 1,
                l => l,
            }),
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let depth = (layers > 0).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("shadow depth"),
                    size: extent(1),
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: DEPTH_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });
        let view = color.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let passes = (0..layers)
            .map(|layer| {
                let target = color.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: layer,
                    array_layer_count: Some(1),
                    ..Default::default()
                });
                let buf = uniform_buffer(device, "shadow globals", size_of::<Globals>() as u64);
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("shadow globals"),
                    layout: globals_layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: buf.as_entire_binding(),
                    }],
                });
                (target, buf, group)
            })
            .collect();
        MapArray {
            layers,
            view,
            depth,
            passes,
        }
    }
}

/// The shadow maps and what their passes bind: the distant lights' (orthographic,
/// [`SHADOW_MAP_SIZE`]) and the point lights' cubes (six 90° faces each,
/// [`PUNCTUAL_SHADOW_SIZE`]).
pub(super) struct ShadowMaps {
    distant: MapArray,
    punctual: MapArray,
    /// Group 2 of the HDR pass: the maps and the scene's ray structure.
    pub group: wgpu::BindGroup,
}

impl ShadowMaps {
    /// Maps for `distant` distant lights and `punctual` point lights (0: placeholders).
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        globals_layout: &wgpu::BindGroupLayout,
        distant: u32,
        punctual: u32,
        scene_rays: &wgpu::Buffer,
    ) -> ShadowMaps {
        let distant = MapArray::new(device, globals_layout, distant, SHADOW_MAP_SIZE);
        let punctual = MapArray::new(device, globals_layout, 6 * punctual, PUNCTUAL_SHADOW_SIZE);
        let group = frame_group(device, layout, &distant.view, &punctual.view, scene_rays);
        ShadowMaps {
            distant,
            punctual,
            group,
        }
    }

    /// Binds group 2 again with `scene_rays` (the scene's ray structure changed).
    pub fn rebind(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        scene_rays: &wgpu::Buffer,
    ) {
        self.group = frame_group(
            device,
            layout,
            &self.distant.view,
            &self.punctual.view,
            scene_rays,
        );
    }
}

/// Group 2 of the HDR pass: the distant lights' shadow maps' array `view`, the scene's ray
/// structure and the point lights' maps' array `punctual`.
fn frame_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    view: &wgpu::TextureView,
    punctual: &wgpu::TextureView,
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
                resource: wgpu::BindingResource::TextureView(punctual),
            },
            wgpu::BindGroupEntry {
                binding: 2,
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

/// Point lights of `g` that get a cube of shadow maps: those whose block names its first
/// layer (`LightU::cone[2]` ≥ 0, as `globals` sets it where the frame has shadows).
pub(super) fn shadowed_point_lights(g: &Globals) -> u32 {
    g.lights[..g.light_count as usize]
        .iter()
        .take_while(|l| l.cone[2] >= 0.0)
        .count() as u32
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
    /// Records one shadow pass per shadowed distant light of `g` and six per shadowed point
    /// light (maps made or grown on first need).
    pub(super) fn shadow_passes(&mut self, encoder: &mut wgpu::CommandEncoder, g: &Globals) {
        let (n, np) = (shadowed_lights(g), shadowed_point_lights(g));
        if n == 0 && np == 0 {
            return;
        }
        if self.shadows.distant.layers < n || self.shadows.punctual.layers < 6 * np {
            self.shadows = ShadowMaps::new(
                &self.device,
                &self.pipelines.shadow_layout,
                &self.pipelines.shadow_globals_layout,
                n.max(self.shadows.distant.layers),
                np.max(self.shadows.punctual.layers / 6),
                &self.scene_rays.buf,
            );
        }
        self.pipelines.ensure(PipeKind::ShadowMesh);
        self.pipelines.ensure(PipeKind::ShadowMeshGltf);
        self.pipelines.ensure(PipeKind::ShadowSphere);
        for i in 0..n as usize {
            self.shadow_pass(encoder, false, i, &shadow_globals(g, i));
        }
        for i in 0..np as usize {
            for face in 0..6 {
                self.shadow_pass(
                    encoder,
                    true,
                    6 * i + face,
                    &punctual_shadow_globals(g, i, face),
                );
            }
        }
    }

    /// Records the shadow pass of `layer` of the distant (or, `punctual`, the point)
    /// lights' maps with the globals `pass_globals`.
    fn shadow_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        punctual: bool,
        layer: usize,
        pass_globals: &Globals,
    ) {
        let maps = if punctual {
            &self.shadows.punctual
        } else {
            &self.shadows.distant
        };
        let depth_view = maps
            .depth
            .as_ref()
            .expect("maps with layers have a depth buffer");
        let (target, buf, group) = &maps.passes[layer];
        self.queue
            .write_buffer(buf, 0, bytemuck::bytes_of(pass_globals));
        // The far plane everywhere nothing is drawn (packed depth 1 + 0).
        let color = ColorTarget {
            view: target,
            resolve: None,
            clear: wgpu::Color {
                r: 1.0,
                g: 0.0,
                b: 0.0,
                a: 1.0,
            },
        };
        let depth = DepthTarget {
            view: depth_view,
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
                    // MASK and BLEND meshes with their coverage (the material's textures
                    // bound as in the mesh pass).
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
