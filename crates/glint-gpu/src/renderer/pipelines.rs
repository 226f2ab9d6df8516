//! Shader modules, bind-group layouts and render pipelines of the renderer: the sky, one
//! pipeline per (shape, material kind) in use — specialised through the render shaders'
//! `SHADE_KIND` override, so each fragment shader holds only its material's code — and the
//! output pass, one per output format.

use super::{DEPTH_FORMAT, SHADOW_FORMAT};
use crate::shaders;
use crate::uniforms::{
    material_kind_of, reflection_rays_traced, Globals, ObjectU, FLAG_REFLECTION_RAYS,
    FLAG_SAMPLE_SHADING, FLAG_SPECULAR_OCCLUSION, SHAPE_MESH,
};
use glint_core::brdf::Material;
use glint_scene::material::AlphaMode;
use glint_scene::scene::{Object, Shape};
use std::collections::HashMap;

/// A pipeline's entry points, culling, depth test and `SHADE_KIND` (255: none; the
/// shaders' generic path).
pub(super) struct PipeStage {
    pub label: &'static str,
    pub vs: &'static str,
    pub fs: &'static str,
    pub cull: Option<wgpu::Face>,
    pub write: bool,
    pub compare: wgpu::CompareFunction,
    pub shade_kind: u32,
}

/// What a pipeline draws.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(super) enum PipeKind {
    Sky,
    /// Triangle meshes of material kind k.
    Mesh(u32),
    /// Meshes of glTF metallic-roughness materials with their textures (render/gltf.wgsl),
    /// by alpha mode: 0 OPAQUE (after the depth pre-pass), 1 MASK (cut-outs, writing their
    /// own depth), 2 BLEND (blended over what is drawn, last, without depth writes); and
    /// whether the material is single-sided (`doubleSided` false: back faces culled).
    MeshGltf(u32, bool),
    /// Ray-cast sphere impostors of material kind k.
    Sphere(u32),
    /// Meshes into a shadow map.
    ShadowMesh,
    /// glTF MASK and BLEND meshes into a shadow map, with their coverage
    /// (render/shadow.wgsl `fs_shadow_gltf`).
    ShadowMeshGltf,
    /// Sphere impostors into a shadow map.
    ShadowSphere,
    /// The depth pre-pass of the meshes: depth only, so that the mesh pass that follows
    /// shades each covered sample once (compare LessEqual, no depth write) instead of
    /// once per overlapping triangle (llvmpipe shades before it tests when the triangles
    /// come back to front). With back faces culled (for single-sided glTF meshes) or not.
    MeshDepth(bool),
    /// The depth pre-pass with occlusion culling: depth, and each sample's nearest
    /// triangle into an Rgba8Unorm target (renderer/culling.rs); back faces culled or not.
    MeshVisibility(bool),
}

impl PipeKind {
    /// The pipeline that draws `o`: meshes of glTF materials (with or without textures)
    /// the glTF pipeline of their alpha mode.
    pub fn of(o: &Object) -> PipeKind {
        let kind = material_kind_of(&o.material);
        let gltf = o.gltf.is_some() || matches!(o.material, Material::Gltf { .. });
        match o.shape {
            Shape::Sphere(_) => PipeKind::Sphere(kind),
            Shape::Mesh { .. } if gltf => PipeKind::MeshGltf(
                match o.gltf.as_ref().map(|g| g.alpha_mode) {
                    Some(AlphaMode::Mask { .. }) => 1,
                    Some(AlphaMode::Blend) => 2,
                    _ => 0,
                },
                o.gltf.as_ref().is_some_and(|g| !g.double_sided),
            ),
            Shape::Mesh { .. } => PipeKind::Mesh(kind),
        }
    }

    /// True for meshes the depth pre-pass and occlusion culling leave out (glTF MASK and
    /// BLEND: their coverage is known only to their own fragments).
    pub fn without_pre_pass(self) -> bool {
        matches!(self, PipeKind::MeshGltf(1 | 2, _))
    }

    /// Whether the pipeline culls back faces: glTF's `doubleSided` false.
    pub fn culls_back(self) -> bool {
        matches!(self, PipeKind::MeshGltf(_, true))
    }
}

/// What a frame uses of the shading, for the mesh and sphere pipelines: the render shaders'
/// feature overrides (`FIS_SPECULAR`, `DISTANT_LIGHTS`, `POINT_LIGHTS`,
/// `IRRADIANCE_ORDER_2`, `PRT_STATE`, `MODEL`). A pipeline specialised for a frame's features
/// holds only the code that frame runs: llvmpipe executes both sides of a branch on a
/// uniform and every loop body at least once, so the code compiled out is time saved.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(super) struct FrameFeatures {
    /// Specular by run-time importance sampling (`specular_samples` > 0).
    pub fis_specular: bool,
    /// Extracted distant lights.
    pub distant_lights: bool,
    /// Point lights.
    pub point_lights: bool,
    /// The irradiance SH is of order 2.
    pub irradiance_order_2: bool,
    /// Whether the object's PRT transfer is on; None: read from its block.
    pub prt: Option<bool>,
    /// The object's microfacet model code (`ObjectU::model`); None: read from its block.
    pub model: Option<u32>,
    /// Whether the object's specular occlusion traces reflection rays against its mesh
    /// (`ObjectU::rays_offset` > 0, PRT, specular occlusion, reflection rays and FIS on,
    /// m ≤ SELF_RAY_MAX_M);
    /// None: read from its block.
    pub self_rays: Option<bool>,
    /// Whether the object's specular traces rays against the other objects
    /// (`Globals::scene_objects` > 1, `FLAG_SCENE_RAYS`, a lobe narrow enough); None: read
    /// from the globals.
    pub scene_rays: Option<bool>,
    /// Whether the other objects of the scene's ray structure include a mesh
    /// (`Globals::scene_meshes`); None: assume so.
    pub scene_meshes: Option<bool>,
    /// Whether the other objects include one that is not glass (`Globals::scene_opaque`);
    /// None: assume so.
    pub scene_opaque: Option<bool>,
    /// Meshes shaded per sample (`FLAG_SAMPLE_SHADING`): the mesh pipeline's entry points
    /// `vs_mesh_per_sample` and `fs_mesh_per_sample`.
    pub per_sample: bool,
    /// The order of the bound transfers (`Globals::prt_order`) where the object's PRT is
    /// on; None: read from the globals.
    pub prt_order: Option<u32>,
}

impl FrameFeatures {
    /// Every decision left to the uniforms (the pipelines that do not shade).
    pub const GENERIC: FrameFeatures = FrameFeatures {
        fis_specular: true,
        distant_lights: true,
        point_lights: true,
        irradiance_order_2: false,
        prt: None,
        model: None,
        self_rays: None,
        scene_rays: None,
        scene_meshes: None,
        scene_opaque: None,
        per_sample: false,
        prt_order: None,
    };

    /// The features of a frame with globals `g` for the object of block `b`.
    pub fn of(g: &Globals, b: &ObjectU) -> FrameFeatures {
        let has_prt = b.has_prt == 1;
        let model = b.model;
        FrameFeatures {
            fis_specular: g.specular_samples > 0,
            distant_lights: g.distant_count > 0,
            point_lights: g.light_count > 0,
            irradiance_order_2: g.sh_order == 2,
            prt: Some(has_prt),
            model: Some(model),
            self_rays: Some(
                has_prt
                    && g.flags & FLAG_SPECULAR_OCCLUSION != 0
                    && b.rays_offset > 0
                    && reflection_rays_traced(
                        g.flags & FLAG_REFLECTION_RAYS != 0,
                        g.specular_samples,
                        b.m,
                    ),
            ),
            scene_rays: Some(
                g.scene_objects > 1
                    && g.flags & crate::uniforms::FLAG_SCENE_RAYS != 0
                    && super::scene_rays::traces_scene_rays(b),
            ),
            scene_meshes: Some(g.scene_meshes > (b.shape == SHAPE_MESH) as u32),
            scene_opaque: Some(
                g.scene_opaque > (b.material != crate::uniforms::material_kind::DIELECTRIC) as u32,
            ),
            per_sample: g.flags & FLAG_SAMPLE_SHADING != 0 && b.shape == SHAPE_MESH,
            prt_order: has_prt.then_some(g.prt_order),
        }
    }

    /// The override constants.
    fn constants(&self) -> [(&'static str, f64); 11] {
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        [
            ("FIS_SPECULAR", b(self.fis_specular)),
            ("DISTANT_LIGHTS", b(self.distant_lights)),
            ("POINT_LIGHTS", b(self.point_lights)),
            ("IRRADIANCE_ORDER_2", b(self.irradiance_order_2)),
            ("PRT_STATE", self.prt.map_or(2.0, b)),
            ("MODEL", self.model.map_or(255.0, f64::from)),
            ("SELF_RAYS", self.self_rays.map_or(2.0, b)),
            ("SCENE_RAYS", self.scene_rays.map_or(2.0, b)),
            ("SCENE_MESHES", b(self.scene_meshes.unwrap_or(true))),
            ("SCENE_OPAQUE", b(self.scene_opaque.unwrap_or(true))),
            ("PRT_ORDER", self.prt_order.map_or(255.0, f64::from)),
        ]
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
    /// Group 3 of the glTF mesh pipelines: the material's textures and samplers.
    pub material_layout: wgpu::BindGroupLayout,
    /// Groups 0–3 of the glTF mesh pipelines.
    gltf_layout: wgpu::PipelineLayout,
    /// The glTF shadow pipeline's groups: the light's globals, the object, none, the
    /// material.
    shadow_gltf_layout: wgpu::PipelineLayout,
    /// Group 0 of the shadow passes: the light's globals only.
    pub shadow_globals_layout: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
    shadow_pipeline_layout: wgpu::PipelineLayout,
    scene: HashMap<(PipeKind, FrameFeatures), wgpu::RenderPipeline>,
    post: HashMap<(wgpu::TextureFormat, u32), wgpu::RenderPipeline>,
}

impl Pipelines {
    /// Compiles the shaders and creates the layouts and the sky pipeline.
    pub fn new(
        device: &wgpu::Device,
        msaa: u32,
        hdr_format: wgpu::TextureFormat,
        coverage: SphereCoverage,
    ) -> Pipelines {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render"),
            source: wgpu::ShaderSource::Wgsl(shaders::render_source().into()),
        });
        let post_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("post.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::post_source().into()),
        });
        let env_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("environment"),
            entries: &[
                uniform_entry(0),
                tex_entry(1, wgpu::TextureViewDimension::D2Array),
                tex_entry(2, wgpu::TextureViewDimension::D2Array),
                tex_entry(3, wgpu::TextureViewDimension::D2),
                tex_entry(4, wgpu::TextureViewDimension::D2Array),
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
            label: Some("shadow maps and scene rays"),
            entries: &[
                tex_entry(0, wgpu::TextureViewDimension::D2Array),
                tex_entry(1, wgpu::TextureViewDimension::D2Array),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
            ],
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
        let material_layout = super::material_maps::layout(device);
        let gltf_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render gltf"),
            bind_group_layouts: &[
                Some(&env_layout),
                Some(&object_layout),
                Some(&shadow_layout),
                Some(&material_layout),
            ],
            immediate_size: 0,
        });
        let shadow_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow"),
                bind_group_layouts: &[Some(&shadow_globals_layout), Some(&object_layout)],
                immediate_size: 0,
            });
        let shadow_gltf_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow gltf"),
            bind_group_layouts: &[
                Some(&shadow_globals_layout),
                Some(&object_layout),
                None,
                Some(&material_layout),
            ],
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
            material_layout,
            gltf_layout,
            shadow_gltf_layout,
            shadow_globals_layout,
            layout,
            shadow_pipeline_layout,
            scene: HashMap::new(),
            post: HashMap::new(),
        };
        p.ensure(PipeKind::Sky);
        p
    }

    /// Creates the generic pipeline of `kind` if it does not exist yet.
    pub fn ensure(&mut self, kind: PipeKind) {
        self.ensure_for(kind, FrameFeatures::GENERIC);
    }

    /// Creates the pipeline of `kind` specialised for `features` (only meshes and
    /// spheres shade; the others take the generic one) if it does not exist yet.
    pub fn ensure_for(&mut self, kind: PipeKind, features: FrameFeatures) {
        let key = Self::key(kind, features);
        if !self.scene.contains_key(&key) {
            let pipe = self.create_scene_pipeline(kind, key.1);
            self.scene.insert(key, pipe);
        }
    }

    fn key(kind: PipeKind, features: FrameFeatures) -> (PipeKind, FrameFeatures) {
        match kind {
            PipeKind::Mesh(_) | PipeKind::MeshGltf(..) | PipeKind::Sphere(_) => (kind, features),
            _ => (kind, FrameFeatures::GENERIC),
        }
    }

    /// Switches the sphere pipelines to `coverage` (recreated on next use).
    pub fn set_coverage(&mut self, coverage: SphereCoverage) {
        if coverage != self.coverage {
            self.coverage = coverage;
            self.scene
                .retain(|k, _| !matches!(k.0, PipeKind::Sphere(_)));
        }
    }

    /// The generic pipeline of `kind` (created by [`Pipelines::ensure`]).
    pub fn scene(&self, kind: PipeKind) -> &wgpu::RenderPipeline {
        self.scene_for(kind, FrameFeatures::GENERIC)
    }

    /// The pipeline of `kind` for `features` (created by [`Pipelines::ensure_for`]).
    pub fn scene_for(&self, kind: PipeKind, features: FrameFeatures) -> &wgpu::RenderPipeline {
        &self.scene[&Self::key(kind, features)]
    }

    /// The output-pass pipeline drawing into `format` with tone mapper `tonemap` (the
    /// globals' code), created on first use.
    pub fn post(&mut self, format: wgpu::TextureFormat, tonemap: u32) -> &wgpu::RenderPipeline {
        let key = (format, tonemap);
        if !self.post.contains_key(&key) {
            let pipe = self.create_post_pipeline(format, tonemap);
            self.post.insert(key, pipe);
        }
        &self.post[&key]
    }

    /// The entry points, culling, depth test and material kind of `kind`'s pipeline:
    /// each pass's file says its own (sky.rs, mesh.rs, sphere.rs, shadows.rs).
    fn stage(&self, kind: PipeKind, features: FrameFeatures) -> PipeStage {
        match kind {
            PipeKind::Sky => super::sky::STAGE,
            PipeKind::MeshDepth(_)
            | PipeKind::MeshVisibility(_)
            | PipeKind::Mesh(_)
            | PipeKind::MeshGltf(..) => super::mesh::stage(kind, features),
            PipeKind::Sphere(k) => super::sphere::stage(k, self.coverage),
            PipeKind::ShadowMesh | PipeKind::ShadowMeshGltf | PipeKind::ShadowSphere => {
                super::shadows::stage(kind)
            }
        }
    }

    fn create_scene_pipeline(
        &self,
        kind: PipeKind,
        features: FrameFeatures,
    ) -> wgpu::RenderPipeline {
        let shadow = matches!(
            kind,
            PipeKind::ShadowMesh | PipeKind::ShadowMeshGltf | PipeKind::ShadowSphere
        );
        let st = self.stage(kind, features);
        let vlayout = [Some(wgpu::VertexBufferLayout {
            array_stride: 24,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
        })];
        // The visibility pre-pass reads unindexed positions (culling::CulledMesh).
        let positions = [Some(wgpu::VertexBufferLayout {
            array_stride: 12,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3],
        })];
        // glTF meshes: their attributes in a second buffer (material_maps.rs).
        let gltf_buffers = [
            vlayout[0].clone(),
            Some(wgpu::VertexBufferLayout {
                array_stride: super::material_maps::ATTRIBUTE_STRIDE,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![
                    2 => Float32x2, 3 => Float32x2, 4 => Float32x4, 5 => Float32x4
                ],
            }),
        ];
        let buffers: &[Option<wgpu::VertexBufferLayout>] = match kind {
            PipeKind::MeshGltf(..) | PipeKind::ShadowMeshGltf => &gltf_buffers,
            PipeKind::Mesh(_) | PipeKind::ShadowMesh | PipeKind::MeshDepth(_) => &vlayout,
            PipeKind::MeshVisibility(_) => &positions,
            _ => &[],
        };
        let (msaa, format, layout) = if kind == PipeKind::ShadowMeshGltf {
            (1, SHADOW_FORMAT, &self.shadow_gltf_layout)
        } else if shadow {
            (1, SHADOW_FORMAT, &self.shadow_pipeline_layout)
        } else if matches!(kind, PipeKind::MeshVisibility(_)) {
            (self.msaa, super::culling::TRIANGLE_ID_FORMAT, &self.layout)
        } else if matches!(kind, PipeKind::MeshGltf(..)) {
            (self.msaa, self.hdr_format, &self.gltf_layout)
        } else {
            (self.msaa, self.hdr_format, &self.layout)
        };
        let [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10] = features.constants();
        let constants = [
            ("SHADE_KIND", st.shade_kind as f64),
            c0,
            c1,
            c2,
            c3,
            c4,
            c5,
            c6,
            c7,
            c8,
            c9,
            c10,
        ];
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            zero_initialize_workgroup_memory: true,
        };
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(st.label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &self.module,
                    entry_point: Some(st.vs),
                    compilation_options: options.clone(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    cull_mode: st.cull,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(st.write),
                    depth_compare: Some(st.compare),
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
                    entry_point: Some(st.fs),
                    compilation_options: options,
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: matches!(kind, PipeKind::MeshGltf(2, _))
                            .then_some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: if matches!(kind, PipeKind::MeshDepth(_)) {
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

    fn create_post_pipeline(
        &self,
        format: wgpu::TextureFormat,
        tonemap: u32,
    ) -> wgpu::RenderPipeline {
        let constants = [("TONEMAP", f64::from(tonemap))];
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
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        zero_initialize_workgroup_memory: true,
                    },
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
