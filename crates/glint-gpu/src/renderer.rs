//! The wgpu renderer: one HDR pass (skybox, meshes, ray-cast sphere impostors; 4× MSAA
//! with an Rgba16Float target, or 1× with Rgba32Float for exact comparisons; Depth32Float),
//! resolved, then an output pass (exposure, ACES / Khronos PBR Neutral, sRGB by the target
//! format). Headless rendering reads either image back; the viewer draws the output pass
//! into its window surface. Shaders: shaders/render.wgsl, shaders/post.wgsl.

use crate::environment::BakedEnvironment;
use crate::uniforms::{far_plane, globals, object_block, world_sh, Globals, ObjectU, View};
use crate::{Error, Gpu, Result};
use glint_core::sh::ShCoeffs;
use glint_scene::prt::Transfer;
use glint_scene::scene::{Object, Shape};
use std::collections::HashMap;
use wgpu::util::DeviceExt;

/// Largest radiance written to the HDR target (the f16 maximum is 65504).
pub const HDR_MAX: f32 = 65000.0;

/// Format of the 8-bit offscreen output.
pub const LDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

enum Draw {
    Mesh(GpuMesh),
    Sphere,
}

struct Item {
    draw: Draw,
    group: wgpu::BindGroup,
}

struct Targets {
    width: u32,
    height: u32,
    msaa_color: Option<wgpu::Texture>,
    depth: wgpu::Texture,
    hdr: wgpu::Texture,
    ldr: wgpu::Texture,
    post_group: wgpu::BindGroup,
}

/// A scene on the GPU.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    msaa: u32,
    hdr_format: wgpu::TextureFormat,
    globals_buf: wgpu::Buffer,
    objects_buf: wgpu::Buffer,
    post_buf: wgpu::Buffer,
    obj_layout: wgpu::BindGroupLayout,
    post_layout: wgpu::BindGroupLayout,
    env_group: wgpu::BindGroup,
    sky_pipe: wgpu::RenderPipeline,
    /// (sphere?, material kind) → pipeline specialised for that kind.
    object_pipes: HashMap<(bool, u32), wgpu::RenderPipeline>,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    post_module: wgpu::ShaderModule,
    post_pipes: HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>,
    items: Vec<Item>,
    has_transfer: Vec<bool>,
    item_keys: Vec<(bool, u32)>,
    dummy_group: wgpu::BindGroup,
    object_blocks: Vec<ObjectU>,
    prt_order: usize,
    far: f32,
    targets: Option<Targets>,
    /// Environment data the uniforms are filled from.
    env: BakedEnvironment,
    sh_cache: Option<(f64, ShCoeffs)>,
    /// The last globals uploaded.
    pub last_globals: Option<Globals>,
}

fn tex_entry(binding: u32, dim: wgpu::TextureViewDimension) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::VERTEX,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: dim,
            multisampled: false,
        },
        count: None,
    }
}

fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::VERTEX,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// Uploads RGB f32 texels as an Rgba32Float texture (`layers` array layers per level).
pub(crate) fn upload_rgba32(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    size: (u32, u32),
    layers: u32,
    levels: &[Vec<&[[f32; 3]]>],
) -> wgpu::Texture {
    let tex = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: layers,
        },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (k, level) in levels.iter().enumerate() {
        let w = (size.0 >> k).max(1);
        let h = (size.1 >> k).max(1);
        let mut bytes: Vec<f32> = Vec::with_capacity((w * h * layers * 4) as usize);
        for layer in level {
            for p in layer.iter() {
                bytes.extend_from_slice(&[p[0], p[1], p[2], 0.0]);
            }
        }
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &tex,
                mip_level: k as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(&bytes),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(w * 16),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: layers,
            },
        );
    }
    tex
}

fn env_bind_group(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
    globals_buf: &wgpu::Buffer,
    env: &BakedEnvironment,
) -> wgpu::BindGroup {
    let n = env.cube_size() as u32;
    let layers = 6 * env.specular.len() as u32;
    let levels: Vec<Vec<&[[f32; 3]]>> = (0..env.levels())
        .map(|k| {
            env.specular
                .iter()
                .flat_map(|(_, c)| c.levels[k].iter().map(|f| f.pixels.as_slice()))
                .collect()
        })
        .collect();
    let cube = upload_rgba32(device, queue, "prefiltered cube", (n, n), layers, &levels);
    let dfg_px: Vec<Vec<[f32; 3]>> = env
        .dfg
        .iter()
        .map(|t| {
            t.data
                .iter()
                .map(|e| [e[0] as f32, e[1] as f32, e[2] as f32])
                .collect()
        })
        .collect();
    let ds = env.dfg[0].size as u32;
    let dfg = upload_rgba32(
        device,
        queue,
        "dfg",
        (ds, ds),
        2,
        &[dfg_px.iter().map(|v| v.as_slice()).collect()],
    );
    let sky = upload_rgba32(
        device,
        queue,
        "sky",
        (env.latlong.width as u32, env.latlong.height as u32),
        1,
        &[vec![env.latlong.pixels.as_slice()]],
    );
    let array_view = |t: &wgpu::Texture| {
        t.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        })
    };
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("environment"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: globals_buf.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&array_view(&cube)),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::TextureView(&array_view(&dfg)),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: wgpu::BindingResource::TextureView(
                    &sky.create_view(&wgpu::TextureViewDescriptor::default()),
                ),
            },
        ],
    })
}

/// Where the output pass draws: a view of `format`, the image's top-left corner at
/// `offset` pixels (the viewer leaves room for its panel).
pub struct Output<'a> {
    pub view: &'a wgpu::TextureView,
    pub format: wgpu::TextureFormat,
    pub offset: [u32; 2],
}

/// What a pipeline draws.
#[derive(Clone, Copy)]
enum PipeKind {
    Sky,
    /// A mesh pipeline for material kind k.
    Mesh(u32),
    /// A sphere-impostor pipeline for material kind k.
    Sphere(u32),
}

/// (sphere?, material kind code of the shader).
fn pipe_key(o: &Object) -> (bool, u32) {
    let kind = match o.material {
        glint_core::brdf::Material::Diffuse { .. } => 0,
        glint_core::brdf::Material::CookTorrance { .. } => 1,
        glint_core::brdf::Material::Paper { .. } => 2,
        glint_core::brdf::Material::Dielectric { .. } => 3,
    };
    (matches!(o.shape, Shape::Sphere(_)), kind)
}

/// A render pipeline of render.wgsl; object pipelines are specialised for one material
/// kind through the `SHADE_KIND` override constant.
fn make_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    hdr_format: wgpu::TextureFormat,
    msaa: u32,
    kind: PipeKind,
) -> wgpu::RenderPipeline {
    let (label, vs, fs, cull, write, compare, shade_kind) = match kind {
        PipeKind::Sky => (
            "sky",
            "vs_sky",
            "fs_sky",
            None,
            false,
            wgpu::CompareFunction::Always,
            255,
        ),
        PipeKind::Mesh(k) => (
            "mesh",
            "vs_mesh",
            "fs_mesh",
            None,
            true,
            wgpu::CompareFunction::Less,
            k,
        ),
        // Back faces of the bounding box: each covered pixel runs the ray cast once.
        PipeKind::Sphere(k) => (
            "sphere",
            "vs_sphere",
            "fs_sphere",
            Some(wgpu::Face::Front),
            true,
            wgpu::CompareFunction::Less,
            k,
        ),
    };
    let vlayout = [Some(wgpu::VertexBufferLayout {
        array_stride: 24,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
    })];
    let buffers: &[Option<wgpu::VertexBufferLayout>] = match kind {
        PipeKind::Mesh(_) => &vlayout,
        _ => &[],
    };
    let constants = [("SHADE_KIND", shade_kind as f64)];
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        zero_initialize_workgroup_memory: true,
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            compilation_options: options.clone(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: cull,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(write),
            depth_compare: Some(compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: msaa,
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: hdr_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The group-1 bind group of object slot `slot` with its transfer (or a dummy buffer).
fn object_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    objects_buf: &wgpu::Buffer,
    slot: usize,
    transfer: Option<&Transfer>,
) -> wgpu::BindGroup {
    let tbuf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("transfer"),
        contents: match transfer {
            Some(t) => bytemuck::cast_slice(&t.data),
            None => bytemuck::cast_slice(&[0f32; 4]),
        },
        usage: wgpu::BufferUsages::STORAGE,
    });
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("object"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: objects_buf,
                    offset: 256 * slot as u64,
                    size: wgpu::BufferSize::new(256),
                }),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: tbuf.as_entire_binding(),
            },
        ],
    })
}

impl Renderer {
    /// Puts `objects` and `env` on the GPU; `transfers[i]` is the PRT bake of mesh object i
    /// (its vertex count must match). `msaa` is 1 or 4.
    pub fn new(
        gpu: &Gpu,
        objects: &[Object],
        camera: &glint_scene::camera::Camera,
        env: BakedEnvironment,
        transfers: &[Option<Transfer>],
        msaa: u32,
    ) -> Result<Renderer> {
        if msaa != 1 && msaa != 4 {
            return Err(Error::Invalid(format!("MSAA must be 1 or 4, not {msaa}")));
        }
        let device = gpu.device.clone();
        let queue = gpu.queue.clone();
        let hdr_format = if msaa == 1 {
            wgpu::TextureFormat::Rgba32Float
        } else {
            wgpu::TextureFormat::Rgba16Float
        };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("shaders/common.wgsl"),
                    include_str!("shaders/render.wgsl")
                )
                .into(),
            ),
        });
        let post_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("post.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("shaders/common.wgsl"),
                    include_str!("shaders/post.wgsl")
                )
                .into(),
            ),
        });
        let env_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("environment"),
            entries: &[
                uniform_entry(0),
                tex_entry(1, wgpu::TextureViewDimension::D2Array),
                tex_entry(2, wgpu::TextureViewDimension::D2Array),
                tex_entry(3, wgpu::TextureViewDimension::D2),
            ],
        });
        let obj_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[
                uniform_entry(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
            ],
        });
        let post_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post"),
            entries: &[
                uniform_entry(0),
                tex_entry(1, wgpu::TextureViewDimension::D2),
            ],
        });
        let globals_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let post_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("post"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let env_group = env_bind_group(&device, &queue, &env_layout, &globals_buf, &env);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(&env_layout), Some(&obj_layout)],
            immediate_size: 0,
        });
        let sky_pipe = make_pipeline(&device, &module, &layout, hdr_format, msaa, PipeKind::Sky);
        let far = far_plane(objects, camera);
        let objects_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("objects"),
            size: (256 * objects.len().max(1)) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let dummy_group = object_group(&device, &obj_layout, &objects_buf, 0, None);
        let mut r = Renderer {
            objects_buf,
            dummy_group,
            device,
            queue,
            msaa,
            hdr_format,
            globals_buf,
            post_buf,
            obj_layout,
            post_layout,
            env_group,
            sky_pipe,
            object_pipes: HashMap::new(),
            module,
            layout,
            post_module,
            post_pipes: HashMap::new(),
            items: vec![],
            has_transfer: vec![],
            item_keys: vec![],
            object_blocks: vec![],
            prt_order: 0,
            far,
            targets: None,
            env,
            sh_cache: None,
            last_globals: None,
        };
        r.set_objects(objects, transfers)?;
        Ok(r)
    }

    /// Replaces the objects (and their transfers).
    pub fn set_objects(
        &mut self,
        objects: &[Object],
        transfers: &[Option<Transfer>],
    ) -> Result<()> {
        let device = &self.device;
        let mut order = None;
        for (i, t) in transfers.iter().enumerate() {
            if let Some(t) = t {
                if let Some(Object {
                    shape: Shape::Mesh { mesh, .. },
                    ..
                }) = objects.get(i)
                {
                    if t.vertices != mesh.positions.len() {
                        return Err(Error::Invalid(format!(
                            "PRT transfer has {} vertices, the mesh {}",
                            t.vertices,
                            mesh.positions.len()
                        )));
                    }
                }
                if order.is_some_and(|o| o != t.order) {
                    return Err(Error::Invalid("PRT transfers of different orders".into()));
                }
                order = Some(t.order);
            }
        }
        self.prt_order = order.unwrap_or(0);
        if self.prt_order > crate::uniforms::MAX_SH_ORDER {
            return Err(Error::Invalid("PRT order above 8".into()));
        }
        if self.objects_buf.size() < (256 * objects.len().max(1)) as u64 {
            self.objects_buf = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("objects"),
                size: (256 * objects.len().max(1)) as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
        }
        self.items.clear();
        self.has_transfer.clear();
        self.item_keys = objects.iter().map(pipe_key).collect();
        self.object_blocks.clear();
        for (i, o) in objects.iter().enumerate() {
            let tr = transfers.get(i).and_then(|t| t.as_ref());
            let block = object_block(o, &self.env, tr.is_some());
            self.object_blocks.push(block);
            let group = object_group(device, &self.obj_layout, &self.objects_buf, i, tr);
            let draw = match &o.shape {
                Shape::Sphere(_) => Draw::Sphere,
                Shape::Mesh { mesh, .. } => {
                    let verts: Vec<f32> = mesh
                        .positions
                        .iter()
                        .zip(&mesh.normals)
                        .flat_map(|(p, n)| [p[0], p[1], p[2], n[0], n[1], n[2]])
                        .collect();
                    Draw::Mesh(GpuMesh {
                        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                            label: Some("vertices"),
                            contents: bytemuck::cast_slice(&verts),
                            usage: wgpu::BufferUsages::VERTEX,
                        }),
                        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                            label: Some("indices"),
                            contents: bytemuck::cast_slice(&mesh.indices),
                            usage: wgpu::BufferUsages::INDEX,
                        }),
                        count: 3 * mesh.indices.len() as u32,
                    })
                }
            };
            self.has_transfer.push(tr.is_some());
            self.items.push(Item { draw, group });
        }
        self.write_objects();
        for o in objects {
            self.ensure_object_pipe(o);
        }
        Ok(())
    }

    fn ensure_object_pipe(&mut self, o: &Object) {
        let key = pipe_key(o);
        if !self.object_pipes.contains_key(&key) {
            let kind = if key.0 {
                PipeKind::Sphere(key.1)
            } else {
                PipeKind::Mesh(key.1)
            };
            let p = make_pipeline(
                &self.device,
                &self.module,
                &self.layout,
                self.hdr_format,
                self.msaa,
                kind,
            );
            self.object_pipes.insert(key, p);
        }
    }

    /// Updates the materials of the objects (same shapes, same order).
    pub fn set_materials(&mut self, objects: &[Object]) {
        for o in objects {
            self.ensure_object_pipe(o);
        }
        self.item_keys = objects.iter().map(pipe_key).collect();
        for (i, o) in objects.iter().enumerate().take(self.object_blocks.len()) {
            let has_prt = self.object_blocks[i].kind[3] == 1;
            self.object_blocks[i] = object_block(o, &self.env, has_prt);
        }
        self.write_objects();
    }

    fn write_objects(&self) {
        if !self.object_blocks.is_empty() {
            self.queue.write_buffer(
                &self.objects_buf,
                0,
                bytemuck::cast_slice(&self.object_blocks),
            );
        }
    }

    /// The object blocks as uploaded (for the CPU port).
    pub fn object_blocks(&self) -> &[ObjectU] {
        &self.object_blocks
    }

    /// The environment in use.
    pub fn environment(&self) -> &BakedEnvironment {
        &self.env
    }

    fn ensure_targets(&mut self, width: u32, height: u32) {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height)
        {
            return;
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let mk = |label, format, samples, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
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
        let msaa_color = (self.msaa > 1).then(|| mk("hdr msaa", self.hdr_format, self.msaa, ra));
        let depth = mk("depth", DEPTH_FORMAT, self.msaa, ra);
        let hdr = mk(
            "hdr",
            self.hdr_format,
            1,
            ra | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
        );
        let ldr = mk("ldr", LDR_FORMAT, 1, ra | wgpu::TextureUsages::COPY_SRC);
        let post_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post"),
            layout: &self.post_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.post_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(
                        &hdr.create_view(&Default::default()),
                    ),
                },
            ],
        });
        self.targets = Some(Targets {
            width,
            height,
            msaa_color,
            depth,
            hdr,
            ldr,
            post_group,
        });
    }

    fn post_pipeline(&mut self, format: wgpu::TextureFormat) -> &wgpu::RenderPipeline {
        if !self.post_pipes.contains_key(&format) {
            let layout = self
                .device
                .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("post"),
                    bind_group_layouts: &[Some(&self.post_layout)],
                    immediate_size: 0,
                });
            let pipe = self
                .device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some("post"),
                    layout: Some(&layout),
                    vertex: wgpu::VertexState {
                        module: &self.post_module,
                        entry_point: Some("vs_post"),
                        compilation_options: Default::default(),
                        buffers: &[],
                    },
                    primitive: Default::default(),
                    depth_stencil: None,
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &self.post_module,
                        entry_point: Some("fs_post"),
                        compilation_options: Default::default(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format,
                            blend: None,
                            write_mask: wgpu::ColorWrites::ALL,
                        })],
                    }),
                    multiview_mask: None,
                    cache: None,
                });
            self.post_pipes.insert(format, pipe);
        }
        &self.post_pipes[&format]
    }

    /// The uniforms for `view` (SH rotated on the CPU, cached per rotation).
    pub fn globals_for(&mut self, view: &View) -> Globals {
        let deg = view.env_rotation_deg;
        if self.sh_cache.as_ref().is_none_or(|(d, _)| *d != deg) {
            self.sh_cache = Some((deg, world_sh(&self.env, deg)));
        }
        let sh = &self.sh_cache.as_ref().unwrap().1;
        let mut g = globals(view, &self.env, sh, self.prt_order, self.far);
        g.flags[1] = self.msaa;
        g
    }

    /// Records the HDR pass and the output pass into `encoder`; the output goes to
    /// `output` (format `format`) or, when None, to the offscreen sRGB target.
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &View,
        output: Option<Output<'_>>,
    ) {
        let (w, h) = (view.camera.width as u32, view.camera.height as u32);
        self.ensure_targets(w, h);
        let g = self.globals_for(view);
        // PRT on/off: the object blocks' has_prt flag follows the view.
        let want: Vec<u32> = self
            .has_transfer
            .iter()
            .map(|&t| (view.prt && t) as u32)
            .collect();
        let mut changed = false;
        for (b, wnt) in self.object_blocks.iter_mut().zip(&want) {
            if b.kind[3] != *wnt {
                b.kind[3] = *wnt;
                changed = true;
            }
        }
        if changed {
            self.write_objects();
        }
        self.queue
            .write_buffer(&self.globals_buf, 0, bytemuck::bytes_of(&g));
        self.last_globals = Some(g);
        let t = self.targets.as_ref().unwrap();
        let hdr_view = t.hdr.create_view(&Default::default());
        let msaa_view = t
            .msaa_color
            .as_ref()
            .map(|m| m.create_view(&Default::default()));
        let depth_view = t.depth.create_view(&Default::default());
        {
            let (view_tex, resolve) = match &msaa_view {
                Some(m) => (m, Some(&hdr_view)),
                None => (&hdr_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("hdr"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: view_tex,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.env_group, &[]);
            pass.set_pipeline(&self.sky_pipe);
            pass.set_bind_group(1, &self.dummy_group, &[]);
            pass.draw(0..3, 0..1);
            for (item, key) in self.items.iter().zip(&self.item_keys) {
                pass.set_bind_group(1, &item.group, &[]);
                pass.set_pipeline(&self.object_pipes[key]);
                match &item.draw {
                    Draw::Mesh(m) => {
                        pass.set_vertex_buffer(0, m.vertices.slice(..));
                        pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                        pass.draw_indexed(0..m.count, 0, 0..1);
                    }
                    Draw::Sphere => {
                        pass.draw(0..36, 0..1);
                    }
                }
            }
        }
        let offset = output.as_ref().map(|o| o.offset).unwrap_or([0, 0]);
        self.queue.write_buffer(
            &self.post_buf,
            0,
            bytemuck::cast_slice(&[g.output[0], g.output[1], offset[0] as f32, offset[1] as f32]),
        );
        let (out_view, format) = match output {
            Some(o) => (o.view.clone(), o.format),
            None => (
                self.targets
                    .as_ref()
                    .unwrap()
                    .ldr
                    .create_view(&Default::default()),
                LDR_FORMAT,
            ),
        };
        self.post_pipeline(format);
        let t = self.targets.as_ref().unwrap();
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("post"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &out_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.post_pipes[&format]);
        pass.set_bind_group(0, &t.post_group, &[]);
        pass.set_viewport(
            offset[0] as f32,
            offset[1] as f32,
            w as f32,
            h as f32,
            0.0,
            1.0,
        );
        pass.draw(0..3, 0..1);
    }

    /// Renders one frame offscreen and waits for the GPU to finish it.
    pub fn render(&mut self, gpu: &Gpu, view: &View) {
        let mut enc = self.device.create_command_encoder(&Default::default());
        self.encode(&mut enc, view, None);
        gpu.queue.submit([enc.finish()]);
        gpu.wait();
    }

    /// Renders `view` and reads back the linear HDR image (before exposure and tone
    /// mapping), row-major RGB.
    pub fn render_linear(&mut self, gpu: &Gpu, view: &View) -> Result<Vec<[f32; 3]>> {
        self.render(gpu, view);
        let t = self.targets.as_ref().unwrap();
        Ok(if self.hdr_format == wgpu::TextureFormat::Rgba32Float {
            let bytes = read_texture(gpu, &t.hdr, 16)?;
            bytemuck::pod_collect_to_vec::<u8, f32>(&bytes)
                .chunks_exact(4)
                .map(|p| [p[0], p[1], p[2]])
                .collect()
        } else {
            let bytes = read_texture(gpu, &t.hdr, 8)?;
            bytemuck::pod_collect_to_vec::<u8, u16>(&bytes)
                .chunks_exact(4)
                .map(|p| [0, 1, 2].map(|c| half::f16::from_bits(p[c]).to_f32()))
                .collect()
        })
    }

    /// Renders `view` and reads back the tone-mapped 8-bit sRGB image, row-major RGB.
    pub fn render_srgb8(&mut self, gpu: &Gpu, view: &View) -> Result<Vec<u8>> {
        self.render(gpu, view);
        let t = self.targets.as_ref().unwrap();
        let bytes = read_texture(gpu, &t.ldr, 4)?;
        Ok(bytes
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect())
    }
}

/// Reads a single-sample texture of `bpp` bytes per texel back, rows unpadded.
pub fn read_texture(gpu: &Gpu, tex: &wgpu::Texture, bpp: u32) -> Result<Vec<u8>> {
    let (w, h) = (tex.width(), tex.height());
    let row = w * bpp;
    let padded = row.div_ceil(256) * 256;
    let buf = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: (padded * h) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    enc.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: tex,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buf,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        tex.size(),
    );
    gpu.queue.submit([enc.finish()]);
    let data = gpu.map_read(&buf)?;
    let mut out = Vec::with_capacity((row * h) as usize);
    for y in 0..h as usize {
        out.extend_from_slice(&data[y * padded as usize..y * padded as usize + row as usize]);
    }
    Ok(out)
}
