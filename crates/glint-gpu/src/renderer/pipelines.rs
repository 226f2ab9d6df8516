//! Shader modules, bind-group layouts and render pipelines of the renderer: the sky, one
//! pipeline per (shape, material kind) in use — specialised through render.wgsl's
//! `SHADE_KIND` override, so each fragment shader holds only its material's code — and the
//! output pass, one per output format.

use super::{DEPTH_FORMAT, SHADOW_FORMAT};
use crate::uniforms::{material_kind_of, wgsl_constants};
use glint_scene::scene::{Object, Shape};
use std::collections::HashMap;

/// What a pipeline draws.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(super) enum PipeKind {
    Sky,
    /// Triangle meshes of material kind k.
    Mesh(u32),
    /// Ray-cast sphere impostors of material kind k.
    Sphere(u32),
    /// Meshes into a shadow map.
    ShadowMesh,
    /// Sphere impostors into a shadow map.
    ShadowSphere,
    /// The depth pre-pass of the meshes: depth only, so that the mesh pass that follows
    /// shades each covered sample once (compare LessEqual, no depth write) instead of
    /// once per overlapping triangle (llvmpipe shades before it tests when the triangles
    /// come back to front).
    MeshDepth,
}

impl PipeKind {
    /// The pipeline that draws `o`.
    pub fn of(o: &Object) -> PipeKind {
        let kind = material_kind_of(&o.material);
        match o.shape {
            Shape::Sphere(_) => PipeKind::Sphere(kind),
            Shape::Mesh { .. } => PipeKind::Mesh(kind),
        }
    }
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

/// How sphere impostors mark the MSAA samples they cover.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SphereCoverage {
    /// The fragment shader's sample-mask output: exactly the samples the ray hits.
    SampleMask,
    /// Alpha-to-coverage with alpha = covered samples / 4 (the driver picks the samples).
    /// For backends whose shader translation cannot write the sample mask: naga's GLSL
    /// output for wgpu's OpenGL backend (wgpu 30) assigns it with the wrong type.
    AlphaToCoverage,
}

impl SphereCoverage {
    /// The mode `backend` supports: the sample mask except on OpenGL/GLES.
    pub fn for_backend(backend: wgpu::Backend) -> SphereCoverage {
        match backend {
            wgpu::Backend::Gl => SphereCoverage::AlphaToCoverage,
            _ => SphereCoverage::SampleMask,
        }
    }
}

/// The renderer's shaders, layouts and pipelines (created on first use).
pub(super) struct Pipelines {
    device: wgpu::Device,
    /// MSAA samples of the HDR pass.
    pub msaa: u32,
    /// How sphere pipelines write coverage.
    pub coverage: SphereCoverage,
    /// Format of the HDR target.
    pub hdr_format: wgpu::TextureFormat,
    module: wgpu::ShaderModule,
    post_module: wgpu::ShaderModule,
    /// Group 0: globals, prefiltered cube, DFG, sky.
    pub env_layout: wgpu::BindGroupLayout,
    /// Group 1: object block and PRT transfer.
    pub object_layout: wgpu::BindGroupLayout,
    /// The output pass: its uniform and the resolved HDR image.
    pub post_layout: wgpu::BindGroupLayout,
    /// Group 2: the shadow maps.
    pub shadow_layout: wgpu::BindGroupLayout,
    /// Group 0 of the shadow passes: the light's globals only.
    pub shadow_globals_layout: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
    shadow_pipeline_layout: wgpu::PipelineLayout,
    scene: HashMap<PipeKind, wgpu::RenderPipeline>,
    post: HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>,
}

impl Pipelines {
    /// Compiles the shaders and creates the layouts and the sky pipeline.
    pub fn new(
        device: &wgpu::Device,
        msaa: u32,
        hdr_format: wgpu::TextureFormat,
        coverage: SphereCoverage,
    ) -> Pipelines {
        let render_src = format!(
            "{}{}{}",
            wgsl_constants(),
            include_str!("../shaders/common.wgsl"),
            include_str!("../shaders/render.wgsl")
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render.wgsl"),
            source: wgpu::ShaderSource::Wgsl(render_src.into()),
        });
        let post_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("post.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("../shaders/common.wgsl"),
                    include_str!("../shaders/post.wgsl")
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
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow maps"),
            entries: &[tex_entry(0, wgpu::TextureViewDimension::D2Array)],
        });
        let shadow_globals_layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("shadow globals"),
                entries: &[uniform_entry(0)],
            });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[
                Some(&env_layout),
                Some(&object_layout),
                Some(&shadow_layout),
            ],
            immediate_size: 0,
        });
        let shadow_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow"),
                bind_group_layouts: &[Some(&shadow_globals_layout), Some(&object_layout)],
                immediate_size: 0,
            });
        let mut p = Pipelines {
            device: device.clone(),
            msaa,
            coverage,
            hdr_format,
            module,
            post_module,
            env_layout,
            object_layout,
            post_layout,
            shadow_layout,
            shadow_globals_layout,
            layout,
            shadow_pipeline_layout,
            scene: HashMap::new(),
            post: HashMap::new(),
        };
        p.ensure(PipeKind::Sky);
        p
    }

    /// Creates the pipeline of `kind` if it does not exist yet.
    pub fn ensure(&mut self, kind: PipeKind) {
        if !self.scene.contains_key(&kind) {
            let pipe = self.create_scene_pipeline(kind);
            self.scene.insert(kind, pipe);
        }
    }

    /// Switches the sphere pipelines to `coverage` (recreated on next use).
    pub fn set_coverage(&mut self, coverage: SphereCoverage) {
        if coverage != self.coverage {
            self.coverage = coverage;
            self.scene.retain(|k, _| !matches!(k, PipeKind::Sphere(_)));
        }
    }

    /// The pipeline of `kind` (created by [`Pipelines::ensure`]).
    pub fn scene(&self, kind: PipeKind) -> &wgpu::RenderPipeline {
        &self.scene[&kind]
    }

    /// The output-pass pipeline drawing into `format`, created on first use.
    pub fn post(&mut self, format: wgpu::TextureFormat) -> &wgpu::RenderPipeline {
        if !self.post.contains_key(&format) {
            let pipe = self.create_post_pipeline(format);
            self.post.insert(format, pipe);
        }
        &self.post[&format]
    }

    fn create_scene_pipeline(&self, kind: PipeKind) -> wgpu::RenderPipeline {
        let shadow = matches!(kind, PipeKind::ShadowMesh | PipeKind::ShadowSphere);
        let (label, vs, fs, cull, write, compare, shade_kind) = match kind {
            PipeKind::ShadowMesh => (
                "shadow mesh",
                "vs_mesh",
                "fs_shadow_mesh",
                None,
                true,
                wgpu::CompareFunction::Less,
                255,
            ),
            PipeKind::ShadowSphere => (
                "shadow sphere",
                "vs_sphere",
                "fs_shadow_sphere",
                Some(wgpu::Face::Front),
                true,
                wgpu::CompareFunction::Less,
                255,
            ),
            PipeKind::Sky => (
                "sky",
                "vs_sky",
                "fs_sky",
                None,
                false,
                wgpu::CompareFunction::Always,
                255,
            ),
            PipeKind::MeshDepth => (
                "mesh depth",
                "vs_mesh_depth",
                "fs_depth_only",
                None,
                true,
                wgpu::CompareFunction::Less,
                255,
            ),
            // After the depth pre-pass: every sample whose depth the pre-pass wrote.
            PipeKind::Mesh(k) => (
                "mesh",
                "vs_mesh",
                "fs_mesh",
                None,
                false,
                wgpu::CompareFunction::LessEqual,
                k,
            ),
            // Back faces of the bounding box: each covered pixel runs the ray cast once.
            PipeKind::Sphere(k) => (
                "sphere",
                "vs_sphere",
                match self.coverage {
                    SphereCoverage::SampleMask => "fs_sphere",
                    SphereCoverage::AlphaToCoverage => "fs_sphere_coverage",
                },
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
            PipeKind::Mesh(_) | PipeKind::ShadowMesh | PipeKind::MeshDepth => &vlayout,
            _ => &[],
        };
        let (msaa, format, layout) = if shadow {
            (1, SHADOW_FORMAT, &self.shadow_pipeline_layout)
        } else {
            (self.msaa, self.hdr_format, &self.layout)
        };
        let constants = [("SHADE_KIND", shade_kind as f64)];
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            zero_initialize_workgroup_memory: true,
        };
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &self.module,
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
                    alpha_to_coverage_enabled: msaa > 1
                        && self.coverage == SphereCoverage::AlphaToCoverage
                        && matches!(kind, PipeKind::Sphere(_)),
                },
                fragment: Some(wgpu::FragmentState {
                    module: &self.module,
                    entry_point: Some(fs),
                    compilation_options: options,
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: if kind == PipeKind::MeshDepth {
                            wgpu::ColorWrites::empty()
                        } else {
                            wgpu::ColorWrites::ALL
                        },
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
    }

    fn create_post_pipeline(&self, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        let layout = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post"),
                bind_group_layouts: &[Some(&self.post_layout)],
                immediate_size: 0,
            });
        self.device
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
            })
    }
}
