//! Occlusion culling of mesh triangles for multisampled frames (on by default on CPU
//! adapters such as llvmpipe; docs/benchmarks.md, "Real-time frames").
//!
//! Why: llvmpipe (Mesa 22.3) runs a multisampled fragment shader on every group of
//! pixels a triangle covers even when the per-sample early depth test has rejected all
//! of their samples (without MSAA it skips such groups), so behind the depth pre-pass
//! every hidden triangle was still shaded in full, and 4× MSAA made the `paper` scene's
//! mesh shading about 5.7× dearer than at 1×.
//!
//! How: the depth pre-pass draws each mesh unindexed and writes, per sample, the number
//! of the nearest triangle covering it into a target of the frame's samples
//! ([`TRIANGLE_ID_FORMAT`]; each mesh numbers its triangles from its object block's
//! `triangle_base`). A compute pass marks every triangle that holds at least one sample,
//! and a second one writes each mesh's culled index buffer: a marked triangle keeps its
//! three indices, an unmarked one repeats its first index three times, a zero-area
//! triangle the rasteriser drops before any fragment. The mesh pass then draws the culled
//! indices against the pre-pass depth (LessEqual): every sample is covered by the same
//! triangle as without culling, in the same draw order, so the image is the same (tested
//! bit for bit); only triangles that hold no sample are gone.

use super::uploads::GpuMesh;
use glint_scene::mesh::Mesh;
use wgpu::util::DeviceExt;

/// Format of the pre-pass's per-sample triangle numbers: triangle + 1 in the four bytes
/// of an Rgba8Unorm texel (WGSL pack4x8unorm / unpack4x8unorm, exact), 0 where no
/// triangle covers the sample. Rgba8Unorm is multisampled on every backend (WebGPU
/// guarantees it; R32Uint needs adapter-specific format features).
pub(super) const TRIANGLE_ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Triangle numbers are below this (the encoding's triangle + 1 fits in 32 bits).
const MAX_TRIANGLES: u64 = u32::MAX as u64;

/// Threads per workgroup of the marking pass (8 × 8 pixels) and of the compaction (64
/// triangles).
const MARK_TILE: u32 = 8;
const COMPACT_GROUP: u32 = 64;

/// Marks the triangles that hold a sample. `SAMPLES` is the frame's sample count.
const MARK_SHADER: &str = "
override SAMPLES: u32 = 4u;
@group(0) @binding(0) var triangle_ids: texture_multisampled_2d<f32>;
@group(0) @binding(1) var<storage, read_write> visible: array<atomic<u32>>;

@compute @workgroup_size(8, 8)
fn mark(@builtin(global_invocation_id) id: vec3u) {
    let size = textureDimensions(triangle_ids);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let n = arrayLength(&visible);
    for (var s = 0u; s < SAMPLES; s = s + 1u) {
        // triangle + 1, 0 for none (render/mesh.wgsl fs_mesh_visibility)
        let t1 = pack4x8unorm(textureLoad(triangle_ids, vec2i(id.xy), i32(s)));
        if t1 > 0u && t1 - 1u < n {
            atomicStore(&visible[t1 - 1u], 1u);
        }
    }
}
";

/// Writes one mesh's culled index buffer from its indices and the marks.
const COMPACT_SHADER: &str = "
struct Span {
    // the mesh's first triangle in the marks
    base: u32,
    triangles: u32,
    // threads per row of the dispatch (workgroups in x × 64)
    row: u32,
    pad: u32,
}
@group(0) @binding(0) var<uniform> span: Span;
@group(0) @binding(1) var<storage, read> marks: array<u32>;
@group(0) @binding(2) var<storage, read> source: array<u32>;
@group(0) @binding(3) var<storage, read_write> culled: array<u32>;

@compute @workgroup_size(64)
fn compact(@builtin(global_invocation_id) id: vec3u) {
    let t = id.y * span.row + id.x;
    if t >= span.triangles {
        return;
    }
    let i = 3u * t;
    let a = source[i];
    var b = a;
    var c = a;
    if marks[span.base + t] != 0u {
        b = source[i + 1u];
        c = source[i + 2u];
    }
    culled[i] = a;
    culled[i + 1u] = b;
    culled[i + 2u] = c;
}
";

/// One mesh's culling data.
struct CulledMesh {
    /// Unindexed positions, three vertices per triangle (the visibility pre-pass).
    positions: wgpu::Buffer,
    triangles: u32,
    /// The culled index buffer the mesh pass draws.
    indices: wgpu::Buffer,
    /// The compaction's bind group (its span, the marks, the mesh's and the culled
    /// indices).
    group: wgpu::BindGroup,
    /// Workgroups of the compaction, x and y.
    workgroups: [u32; 2],
}

/// The per-sample triangle numbers of one frame size.
struct IdTarget {
    width: u32,
    height: u32,
    view: wgpu::TextureView,
    group: wgpu::BindGroup,
}

/// The culling pipelines and each mesh's culling data.
pub(super) struct Culling {
    device: wgpu::Device,
    msaa: u32,
    mark: wgpu::ComputePipeline,
    compact: wgpu::ComputePipeline,
    mark_layout: wgpu::BindGroupLayout,
    compact_layout: wgpu::BindGroupLayout,
    /// One mark per triangle of every mesh (at least one entry).
    visible: wgpu::Buffer,
    /// Per renderer item: its culling data (None for spheres).
    meshes: Vec<Option<CulledMesh>>,
    /// Whether `meshes` holds the current items' data.
    ready: bool,
    target: Option<IdTarget>,
}

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

impl Culling {
    /// Whether `gpu` can cull at `msaa` samples: multisampled frames and compute shaders,
    /// not on wgpu's OpenGL backend. There (llvmpipe's OpenGL, wgpu 30) the visibility
    /// pre-pass leaves depth and triangle numbers as if it drew nothing, with an R32Uint
    /// and with this byte-encoded target alike: its framebuffer pairs a multisampled
    /// texture (the triangle numbers, read by the compute pass) with the multisampled
    /// depth renderbuffer, and giving the depth a texture too made every frame black.
    /// So GL frames keep the plain pre-pass.
    pub fn supported(gpu: &crate::Gpu, msaa: u32) -> bool {
        msaa > 1
            && gpu.adapter.get_info().backend != wgpu::Backend::Gl
            && gpu
                .adapter
                .get_downlevel_capabilities()
                .flags
                .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
    }

    /// The pipelines, for frames of `msaa` samples.
    pub fn new(device: &wgpu::Device, msaa: u32) -> Culling {
        let mark_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("culling marks"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: true,
                    },
                    count: None,
                },
                storage_entry(1, false),
            ],
        });
        let compact_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("culling compaction"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                storage_entry(1, true),
                storage_entry(2, true),
                storage_entry(3, false),
            ],
        });
        let pipeline = |label, source: &str, layout, constants: &[(&str, f64)]| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(layout)],
                immediate_size: 0,
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                module: &module,
                entry_point: None,
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants,
                    zero_initialize_workgroup_memory: true,
                },
                cache: None,
            })
        };
        let mark = pipeline(
            "culling marks",
            MARK_SHADER,
            &mark_layout,
            &[("SAMPLES", msaa as f64)],
        );
        let compact = pipeline("culling compaction", COMPACT_SHADER, &compact_layout, &[]);
        Culling {
            device: device.clone(),
            msaa,
            visible: marks_buffer(device, 1),
            mark,
            compact,
            mark_layout,
            compact_layout,
            meshes: vec![],
            ready: false,
            target: None,
        }
    }

    /// Makes the culling data of the renderer's items (`meshes[i]`: item i's mesh and its
    /// buffers, None for a sphere) and returns each item's `triangle_base`, or None when
    /// the meshes are beyond the device's storage-binding limits (no culling then).
    pub fn set_meshes(&mut self, meshes: &[Option<(&Mesh, &GpuMesh)>]) -> Option<Vec<u32>> {
        let device = &self.device;
        let limits = device.limits();
        let binding_max = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let total: u64 = meshes
            .iter()
            .flatten()
            .map(|(m, _)| m.indices.len() as u64)
            .sum();
        let largest = meshes
            .iter()
            .flatten()
            .map(|(m, _)| m.indices.len() as u64)
            .max()
            .unwrap_or(0);
        self.meshes.clear();
        self.ready = false;
        if total >= MAX_TRIANGLES || 4 * total > binding_max || 12 * largest > binding_max {
            return None;
        }
        self.visible = marks_buffer(device, total as usize);
        let mut bases = vec![];
        let mut base = 0u32;
        for mesh in meshes {
            bases.push(base);
            let Some((mesh, gpu_mesh)) = mesh else {
                self.meshes.push(None);
                continue;
            };
            let triangles = mesh.indices.len() as u32;
            let positions: Vec<f32> = mesh
                .indices
                .iter()
                .flat_map(|t| t.iter().flat_map(|&i| mesh.positions[i as usize]))
                .collect();
            let positions = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("culling positions"),
                contents: bytemuck::cast_slice(&positions),
                usage: wgpu::BufferUsages::VERTEX,
            });
            let indices = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("culled indices"),
                size: gpu_mesh.indices.size(),
                usage: wgpu::BufferUsages::INDEX | wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            });
            let groups = triangles.div_ceil(COMPACT_GROUP).max(1);
            let max_groups = limits.max_compute_workgroups_per_dimension;
            let workgroups = [groups.min(max_groups), groups.div_ceil(max_groups)];
            let span = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("culling span"),
                contents: bytemuck::cast_slice(&[
                    base,
                    triangles,
                    workgroups[0] * COMPACT_GROUP,
                    0,
                ]),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("culling compaction"),
                layout: &self.compact_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: span.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: self.visible.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: gpu_mesh.indices.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: indices.as_entire_binding(),
                    },
                ],
            });
            self.meshes.push(Some(CulledMesh {
                positions,
                triangles,
                indices,
                group,
                workgroups,
            }));
            base += triangles;
        }
        // The marks buffer changed: the marking pass's group is made again.
        self.target = None;
        // Nothing to cull without a mesh (the passes would only cost).
        self.ready = total > 0;
        Some(bases)
    }

    /// Whether the meshes' culling data is made (it is not without meshes, or where they
    /// exceed the device's limits).
    pub fn ready(&self) -> bool {
        self.ready
    }

    /// Makes (or keeps) the per-sample triangle-number target of a `width` × `height`
    /// frame.
    pub fn ensure_target(&mut self, width: u32, height: u32) {
        if !self
            .target
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height)
        {
            let texture = self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("triangle numbers"),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: self.msaa,
                dimension: wgpu::TextureDimension::D2,
                format: TRIANGLE_ID_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            });
            let view = texture.create_view(&Default::default());
            let group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("culling marks"),
                layout: &self.mark_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: self.visible.as_entire_binding(),
                    },
                ],
            });
            self.target = Some(IdTarget {
                width,
                height,
                view,
                group,
            });
        }
    }

    /// The per-sample triangle-number target made by [`Culling::ensure_target`].
    pub fn target_view(&self) -> Option<&wgpu::TextureView> {
        self.target.as_ref().map(|t| &t.view)
    }

    /// The clear colour of the triangle-number target (no triangle).
    pub fn clear_color() -> wgpu::Color {
        wgpu::Color::TRANSPARENT
    }

    /// Item `i`'s unindexed positions and their vertex count (None for spheres).
    pub fn positions(&self, i: usize) -> Option<(&wgpu::Buffer, u32)> {
        self.meshes
            .get(i)?
            .as_ref()
            .map(|m| (&m.positions, 3 * m.triangles))
    }

    /// Item `i`'s culled index buffer (None for spheres).
    pub fn indices(&self, i: usize) -> Option<&wgpu::Buffer> {
        self.meshes.get(i)?.as_ref().map(|m| &m.indices)
    }

    /// Records the marking and compaction passes (after the visibility pre-pass of a
    /// frame, into the target [`Culling::ensure_target`] made).
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        let Some(target) = &self.target else { return };
        encoder.clear_buffer(&self.visible, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("occlusion culling"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.mark);
        pass.set_bind_group(0, &target.group, &[]);
        pass.dispatch_workgroups(
            target.width.div_ceil(MARK_TILE),
            target.height.div_ceil(MARK_TILE),
            1,
        );
        pass.set_pipeline(&self.compact);
        for m in self.meshes.iter().flatten() {
            pass.set_bind_group(0, &m.group, &[]);
            pass.dispatch_workgroups(m.workgroups[0], m.workgroups[1], 1);
        }
    }
}

/// The marks buffer: one u32 per triangle, at least one.
fn marks_buffer(device: &wgpu::Device, triangles: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("culling marks"),
        size: 4 * triangles.max(1) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}
