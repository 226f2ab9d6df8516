//! The wgpu renderer: one HDR pass (skybox, meshes, ray-cast sphere impostors; 4× MSAA
//! with an Rgba16Float target, or 1× with Rgba32Float for exact comparisons where the adapter renders to it; Depth32Float),
//! resolved, then an output pass (exposure, ACES / Khronos PBR Neutral, sRGB by the target
//! format). Headless rendering reads either image back; the viewer draws the output pass
//! into its window surface. Shaders: shaders/render/, shaders/post.wgsl.
//!
//! Modules: `pipelines` (shaders, layouts, pipelines per frame features), `targets`
//! (render targets per image size), `uploads` (textures, buffers, bind groups, readback),
//! `passes` (the frame's passes), `shadows` (the distant lights' shadow maps), `culling`
//! (occlusion culling of mesh triangles at 4× MSAA).

mod culling;
mod material_maps;
mod mesh;
mod passes;
mod pipelines;
mod scene_rays;
mod shadows;
mod sky;
mod sphere;
mod targets;
mod uploads;

pub use uploads::read_texture;
pub(crate) use uploads::upload_rgba32;

use crate::environment::BakedEnvironment;
use crate::frame::Frame;
use crate::uniforms::{
    far_plane, globals, object_block, reflection_rays_traced, scene_bounds, world_sh, Globals,
    ObjectU, FLAG_REFLECTION_RAYS, FLAG_SAMPLE_SHADING, FLAG_SPECULAR_OCCLUSION,
};
use crate::{Error, Gpu, Result};
use culling::Culling;
use glint_core::sh::ShCoeffs;
use glint_scene::prt::{SelfRadiance, Transfer};
use glint_scene::scene::{Object, Shape};
pub use pipelines::SphereCoverage;
use pipelines::{PipeKind, Pipelines};
use targets::Targets;
use uploads::{env_bind_group, object_group, objects_buffer, uniform_buffer, GpuMesh};

pub use crate::uniforms::HDR_MAX;

/// Format of the 8-bit offscreen output.
pub const LDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Format of the shadow maps (depth as f16 + remainder; renderable on every backend).
const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// How an object is drawn.
enum Draw {
    Mesh(GpuMesh),
    /// A ray-cast impostor on the sphere's bounding cube.
    Sphere,
}

/// One object on the GPU.
struct Item {
    draw: Draw,
    /// Group 1: the object's block and transfer.
    group: wgpu::BindGroup,
    /// The pipeline drawing it (follows the material).
    pipe: PipeKind,
    /// Whether a PRT transfer is bound.
    has_transfer: bool,
    /// The bound transfer's coefficients (kept to rebind them with a self radiance).
    transfer: Option<Vec<f32>>,
    /// The bound transfer's coloured bounce (glint_scene::prt::Bounce's data), if baked.
    bounce: Option<Vec<f32>>,
    /// The mesh itself (kept to make the occlusion culling's data when it is turned on).
    mesh: Option<std::sync::Arc<glint_scene::mesh::Mesh>>,
    /// The bound self radiance's coefficients (kept to rebind them with a BVH).
    self_radiance: Option<Vec<f32>>,
    /// The glTF material's textures and the mesh's attributes (glTF pipelines only).
    maps: Option<material_maps::GpuMaterialMaps>,
    /// The object's glTF material where it has textures (its vertex materials are made
    /// from it when a frame first traces rays between objects).
    textured_gltf: Option<std::sync::Arc<glint_scene::material::GltfMaterial>>,
    /// The textured glTF material at the mesh's vertices, for the rays between objects
    /// that hit it (glint_scene's `GltfMaterial::vertex_materials`), made by the first
    /// frame that traces them (`ensure_scene_rays`).
    vertex_materials: Option<Vec<f32>>,
    /// The mesh's packed BVH (crate::mesh_bvh) for the specular occlusion's reflection
    /// rays, bound after the transfer and the self radiance; made by the first frame that
    /// traces rays for this object (`ensure_rays`).
    rays: Option<Vec<f32>>,
}

/// Where the parts of an object's storage data start (floats; 0: absent).
#[derive(Clone, Copy, Debug, Default)]
struct DataOffsets {
    bounce: u32,
    self_radiance: u32,
    rays: u32,
}

impl DataOffsets {
    /// Sets `block`'s offsets to these.
    fn write(self, block: &mut ObjectU) {
        block.bounce_offset = self.bounce;
        block.self_offset = self.self_radiance;
        block.rays_offset = self.rays;
    }
}

/// The glTF material of `o` where it is a mesh with a textured one (whose vertex
/// materials the rays between objects read).
fn textured_gltf_of(o: &Object) -> Option<std::sync::Arc<glint_scene::material::GltfMaterial>> {
    match (&o.gltf, &o.shape) {
        (Some(g), Shape::Mesh { .. }) if g.has_textures() => Some(g.clone()),
        _ => None,
    }
}

/// An object's storage data: its transfer, then its coloured bounce, its self radiance
/// and its packed BVH where present, with their offsets.
fn object_data(
    transfer: &[f32],
    bounce: Option<&[f32]>,
    self_radiance: Option<&[f32]>,
    rays: Option<&[f32]>,
) -> (Vec<f32>, DataOffsets) {
    let mut data = transfer.to_vec();
    // The transfer is never empty (≥ 1 vertex × 9 coefficients): offset 0 is "none".
    let mut append = |part: Option<&[f32]>| match part {
        Some(p) => {
            let at = data.len() as u32;
            data.extend_from_slice(p);
            at
        }
        None => 0,
    };
    let offsets = DataOffsets {
        bounce: append(bounce),
        self_radiance: append(self_radiance),
        rays: append(rays),
    };
    (data, offsets)
}

/// Where the output pass draws: a view of `format`, the image's top-left corner at
/// `offset` pixels (the viewer leaves room for its panel).
pub struct Output<'a> {
    /// The texture view drawn into.
    pub view: &'a wgpu::TextureView,
    /// Its format (sRGB formats encode, linear ones do not).
    pub format: wgpu::TextureFormat,
    /// Top-left corner of the image in the view, pixels.
    pub offset: [u32; 2],
    /// The size the image is shown at, pixels; None: the camera's. Larger than the camera's
    /// image, each rendered pixel covers a block of shown ones (nearest): the viewers draw
    /// at a fraction of the resolution while the camera moves on slow adapters
    /// (`glint::interactive::DynamicResolution`).
    pub display: Option<[u32; 2]>,
}

pub use material_maps::TextureTimes;
pub use scene_rays::traces_scene_rays;

/// A scene on the GPU.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipelines: Pipelines,
    globals_buf: wgpu::Buffer,
    objects_buf: wgpu::Buffer,
    post_buf: wgpu::Buffer,
    env_group: wgpu::BindGroup,
    /// Group 1 for the sky (which reads no object data).
    dummy_group: wgpu::BindGroup,
    items: Vec<Item>,
    /// Time spent making and uploading the glTF materials' textures (mip levels on the
    /// CPU, then the upload), summed over every `set_objects`.
    texture_times: TextureTimes,
    /// The object blocks as uploaded, one per item.
    object_blocks: Vec<ObjectU>,
    /// SH order of the bound transfers (0 without).
    prt_order: usize,
    /// Far clipping distance covering every object.
    far: f32,
    /// Bounding sphere of every object (what the shadow maps cover).
    bounds: [f32; 4],
    /// Shadow maps of the distant lights.
    shadows: shadows::ShadowMaps,
    /// The scene's ray structure (rays between objects).
    scene_rays: scene_rays::SceneRays,
    targets: Option<Targets>,
    /// Environment data the uniforms are filled from.
    env: BakedEnvironment,
    /// World-frame SH for the last rotation, degrees.
    sh_cache: Option<(f64, ShCoeffs)>,
    /// The last globals uploaded.
    pub last_globals: Option<Globals>,
    /// Occlusion culling of mesh triangles (renderer/culling.rs): its pipelines and the
    /// meshes' data, made when culling is on (not at all where it stays off).
    culling: Option<Culling>,
    /// Whether the adapter supports culling at this sample count.
    culling_supported: bool,
    /// Whether frames use it (by default on CPU adapters).
    culling_on: bool,
    /// Whether the adapter shades per sample ([`Gpu::sample_shading_supported`]).
    sample_shading_supported: bool,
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
        let max = gpu.device.limits().max_texture_dimension_2d as usize;
        if camera.width > max || camera.height > max {
            return Err(Error::Invalid(format!(
                "a {}x{} image is larger than this GPU's largest texture ({max} per side)",
                camera.width, camera.height
            )));
        }
        let atlas_width = crate::uniforms::cube_atlas_width(env.cube_size());
        if env.levels() > crate::uniforms::MAX_SPECULAR_LEVELS || atlas_width > max {
            return Err(Error::Invalid(format!(
                "a prefiltered cube of {}² with {} levels does not fit this GPU's textures ({max} per side, {} levels at most)",
                env.cube_size(),
                env.levels(),
                crate::uniforms::MAX_SPECULAR_LEVELS
            )));
        }
        let device = gpu.device.clone();
        let queue = gpu.queue.clone();
        let blends = objects.iter().any(|o| {
            o.gltf
                .as_ref()
                .is_some_and(|g| g.alpha_mode == glint_scene::material::AlphaMode::Blend)
        });
        let hdr_format = hdr_format(gpu, msaa, blends);
        let coverage = SphereCoverage::for_backend(gpu.adapter.get_info().backend);
        let pipelines = Pipelines::new(&device, msaa, hdr_format, coverage);
        let globals_buf = uniform_buffer(&device, "globals", size_of::<Globals>() as u64);
        let post_buf = uniform_buffer(&device, "post", 32);
        let env_group = env_bind_group(&device, &queue, &pipelines.env_layout, &globals_buf, &env);
        let objects_buf = objects_buffer(&device, objects.len());
        let dummy_group = object_group(&device, &pipelines.object_layout, &objects_buf, 0, None);
        let scene_rays = scene_rays::SceneRays::new(&device);
        let shadows = shadows::ShadowMaps::new(
            &device,
            &pipelines.shadow_layout,
            &pipelines.shadow_globals_layout,
            0,
            0,
            &scene_rays.buf,
        );
        let culling_supported = Culling::supported(gpu, msaa);
        let culling_on =
            culling_supported && gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let mut r = Renderer {
            culling: None,
            culling_supported,
            culling_on,
            sample_shading_supported: gpu.sample_shading_supported(),
            device,
            queue,
            pipelines,
            globals_buf,
            objects_buf,
            post_buf,
            env_group,
            dummy_group,
            items: vec![],
            texture_times: TextureTimes::default(),
            object_blocks: vec![],
            prt_order: 0,
            far: far_plane(objects, camera),
            bounds: scene_bounds(objects),
            shadows,
            scene_rays,
            targets: None,
            env,
            sh_cache: None,
            last_globals: None,
        };
        r.set_objects(objects, transfers)?;
        gpu.check("creating the renderer")?;
        Ok(r)
    }

    /// Replaces the objects (and their transfers).
    pub fn set_objects(
        &mut self,
        objects: &[Object],
        transfers: &[Option<Transfer>],
    ) -> Result<()> {
        self.prt_order = transfer_order(objects, transfers)?;
        self.bounds = scene_bounds(objects);
        let device = &self.device;
        if self.objects_buf.size() < objects_buffer_size(objects.len()) {
            self.objects_buf = objects_buffer(device, objects.len());
        }
        self.items.clear();
        self.object_blocks.clear();
        for (i, o) in objects.iter().enumerate() {
            let tr = transfers.get(i).and_then(|t| t.as_ref());
            let bounce = tr.and_then(|t| t.bounce.as_ref()).map(|b| b.data.clone());
            let mut block = object_block(o, &self.env, tr.is_some());
            block.scene_index = i as u32;
            let data = tr.map(|t| object_data(&t.data, bounce.as_deref(), None, None));
            if let Some((_, offsets)) = &data {
                offsets.write(&mut block);
            }
            self.object_blocks.push(block);
            let group = object_group(
                device,
                &self.pipelines.object_layout,
                &self.objects_buf,
                i,
                data.as_ref().map(|(d, _)| &d[..]),
            );
            let draw = match &o.shape {
                Shape::Sphere(_) => Draw::Sphere,
                Shape::Mesh { mesh, .. } => Draw::Mesh(GpuMesh::upload(device, mesh)),
            };
            let pipe = PipeKind::of(o);
            self.pipelines.ensure(pipe);
            if matches!(pipe, PipeKind::Mesh(_) | PipeKind::MeshGltf(..)) {
                self.pipelines
                    .ensure(PipeKind::MeshDepth(pipe.culls_back()));
            }
            let maps = match (&o.shape, pipe) {
                (Shape::Mesh { mesh }, PipeKind::MeshGltf(..)) => {
                    let default = glint_scene::material::GltfMaterial::default_material();
                    Some(material_maps::upload(
                        device,
                        &self.queue,
                        &self.pipelines.material_layout,
                        o.gltf.as_deref().unwrap_or(&default),
                        mesh,
                        &mut self.texture_times,
                    ))
                }
                _ => None,
            };
            self.items.push(Item {
                draw,
                group,
                pipe,
                has_transfer: tr.is_some(),
                transfer: tr.map(|t| t.data.clone()),
                bounce,
                mesh: match &o.shape {
                    Shape::Mesh { mesh, .. } => Some(mesh.clone()),
                    Shape::Sphere(_) => None,
                },
                self_radiance: None,
                maps,
                textured_gltf: textured_gltf_of(o),
                vertex_materials: None,
                rays: None,
            });
        }
        self.reset_scene_rays();
        // The culling's data follows the objects; where culling is off it is made when
        // it is turned on.
        if self.culling_on {
            self.make_culling();
        } else {
            self.culling = None;
        }
        self.write_objects();
        Ok(())
    }

    /// Makes the culling pipelines (once) and the current meshes' culling data, and sets
    /// each object block's `triangle_base` (the caller writes the blocks).
    fn make_culling(&mut self) {
        let device = &self.device;
        let msaa = self.pipelines.msaa;
        let culling = self
            .culling
            .get_or_insert_with(|| Culling::new(device, msaa));
        let meshes: Vec<_> = self
            .items
            .iter()
            .map(|item| match (&item.mesh, &item.draw) {
                (Some(mesh), Draw::Mesh(gpu_mesh)) if !item.pipe.without_pre_pass() => {
                    Some((&**mesh, gpu_mesh))
                }
                _ => None,
            })
            .collect();
        if let Some(bases) = culling.set_meshes(&meshes) {
            for (block, base) in self.object_blocks.iter_mut().zip(bases) {
                block.triangle_base = base;
            }
            self.pipelines.ensure(PipeKind::MeshVisibility(false));
            self.pipelines.ensure(PipeKind::MeshVisibility(true));
        }
    }

    /// Time spent on the glTF materials' textures so far: making their mip levels and
    /// uploading them.
    pub fn texture_times(&self) -> TextureTimes {
        self.texture_times
    }

    /// Whether frames cull the mesh triangles that hold no sample after the depth
    /// pre-pass (renderer/culling.rs; on by default on CPU adapters, where it makes
    /// multisampled frames several times faster, and off elsewhere).
    pub fn occlusion_culling(&self) -> bool {
        self.culling_on && self.culling.as_ref().is_some_and(Culling::ready)
    }

    /// Turns occlusion culling on or off; on needs 4× MSAA, compute shaders, a backend
    /// other than wgpu's OpenGL, and a mesh among the objects.
    pub fn set_occlusion_culling(&mut self, on: bool) -> Result<()> {
        if on && self.culling_supported && self.culling.is_none() {
            self.make_culling();
            self.write_objects();
        }
        if on && !self.culling.as_ref().is_some_and(Culling::ready) {
            return Err(Error::Invalid(
                "occlusion culling needs 4x MSAA, compute shaders, a backend other than OpenGL and a mesh"
                    .into(),
            ));
        }
        self.culling_on = on;
        Ok(())
    }

    /// Updates the materials of the objects (same shapes, same order).
    pub fn set_materials(&mut self, objects: &[Object]) {
        for ((item, block), o) in self
            .items
            .iter_mut()
            .zip(self.object_blocks.iter_mut())
            .zip(objects)
        {
            item.pipe = PipeKind::of(o);
            self.pipelines.ensure(item.pipe);
            item.textured_gltf = textured_gltf_of(o);
            item.vertex_materials = None;
            if let (PipeKind::MeshGltf(..), None, Shape::Mesh { mesh }) =
                (item.pipe, &item.maps, &o.shape)
            {
                let default = glint_scene::material::GltfMaterial::default_material();
                item.maps = Some(material_maps::upload(
                    &self.device,
                    &self.queue,
                    &self.pipelines.material_layout,
                    o.gltf.as_deref().unwrap_or(&default),
                    mesh,
                    &mut self.texture_times,
                ));
                self.pipelines.ensure(PipeKind::MeshDepth(false));
                self.pipelines.ensure(PipeKind::MeshDepth(true));
            }
            let kept = *block;
            *block = object_block(o, &self.env, block.has_prt == 1);
            block.bounce_offset = kept.bounce_offset;
            block.self_offset = kept.self_offset;
            block.triangle_base = kept.triangle_base;
            block.rays_offset = kept.rays_offset;
            block.scene_index = kept.scene_index;
        }
        self.write_objects();
    }

    /// Binds each mesh's self radiance (glint_scene::prt::SelfRadiance, baked for this
    /// environment, rotation and material) after its transfer, or unbinds it where
    /// `per_object[i]` is None; the specular lobe's occluded share then reads it
    /// (docs/realtime.md). A self radiance needs the object's transfer, at its order.
    pub fn set_self_radiance(&mut self, per_object: &[Option<SelfRadiance>]) -> Result<()> {
        for (i, item) in self.items.iter().enumerate() {
            let s = per_object.get(i).and_then(|s| s.as_ref());
            let Some(s) = s else { continue };
            let Some(t) = &item.transfer else {
                return Err(Error::Invalid(format!(
                    "object {i}: a self radiance needs the object's PRT transfer"
                )));
            };
            let n = (self.prt_order + 1) * (self.prt_order + 1);
            if s.order != self.prt_order || s.data.len() != t.len() * 3 || t.len() != s.vertices * n
            {
                return Err(Error::Invalid(format!(
                    "object {i}: self radiance of order {} for {} vertices does not match its transfer",
                    s.order, s.vertices
                )));
            }
        }
        for i in 0..self.items.len() {
            let item = &mut self.items[i];
            if item.transfer.is_none() {
                continue;
            }
            let s = per_object.get(i).and_then(|s| s.as_ref());
            if s.is_none() && item.self_radiance.is_none() {
                // Nothing bound before or now: the group stays.
                continue;
            }
            item.self_radiance = s.map(|s| s.data.clone());
            self.bind_object_data(i);
        }
        self.write_objects();
        Ok(())
    }

    /// Rebinds object `i`'s storage data (its transfer, bounce, self radiance and BVH, as
    /// its item holds them) and sets its block's offsets (the caller writes the blocks).
    fn bind_object_data(&mut self, i: usize) {
        let item = &mut self.items[i];
        let Some(t) = &item.transfer else { return };
        let (data, offsets) = object_data(
            t,
            item.bounce.as_deref(),
            item.self_radiance.as_deref(),
            item.rays.as_deref(),
        );
        offsets.write(&mut self.object_blocks[i]);
        item.group = object_group(
            &self.device,
            &self.pipelines.object_layout,
            &self.objects_buf,
            i,
            Some(&data),
        );
    }

    /// Makes and binds the packed BVH of each mesh whose specular occlusion traces
    /// reflection rays in a frame with globals `g`, once: the BVH takes tens of
    /// milliseconds and megabytes on large meshes (61 ms, 3.8 MB for the paper scene's
    /// 87k-triangle teapot), so a renderer whose frames trace none never makes one.
    fn ensure_rays(&mut self, g: &Globals) {
        if g.flags & FLAG_SPECULAR_OCCLUSION == 0 {
            return;
        }
        let mut made = false;
        for i in 0..self.items.len() {
            let b = &self.object_blocks[i];
            let wanted = scene_rays::is_glossy(b)
                && b.has_prt == 1
                && reflection_rays_traced(
                    g.flags & FLAG_REFLECTION_RAYS != 0,
                    g.specular_samples,
                    b.m,
                );
            let item = &mut self.items[i];
            let Some(mesh) = item.mesh.as_ref().filter(|_| wanted && item.rays.is_none()) else {
                continue;
            };
            item.rays = Some(crate::mesh_bvh::Bvh::build(mesh).words);
            self.bind_object_data(i);
            made = true;
        }
        if made {
            self.write_objects();
        }
    }

    /// Format of the HDR target (what `render_linear` reads back).
    pub fn hdr_format(&self) -> wgpu::TextureFormat {
        self.pipelines.hdr_format
    }

    /// How sphere impostors write MSAA coverage (chosen for the backend by
    /// [`SphereCoverage::for_backend`]).
    pub fn sphere_coverage(&self) -> SphereCoverage {
        self.pipelines.coverage
    }

    /// Overrides the sphere coverage mode (tests compare the two on one backend); the
    /// sample mask fails at pipeline creation where the backend cannot write it.
    pub fn set_sphere_coverage(&mut self, gpu: &Gpu, coverage: SphereCoverage) -> Result<()> {
        self.pipelines.set_coverage(coverage);
        for item in &self.items {
            self.pipelines.ensure(item.pipe);
        }
        gpu.check("creating the sphere pipelines")
    }

    /// Sets each object's `has_prt` flag to `prt` where a transfer is bound.
    fn sync_prt(&mut self, prt: bool) {
        let mut changed = false;
        for (b, item) in self.object_blocks.iter_mut().zip(&self.items) {
            let want = (prt && item.has_transfer) as u32;
            if b.has_prt != want {
                b.has_prt = want;
                changed = true;
            }
        }
        if changed {
            self.write_objects();
        }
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

    /// Targets for a `width` × `height` output rendered at `scale` × that size.
    fn ensure_targets(&mut self, width: u32, height: u32, scale: u32) {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height && t.scale == scale)
        {
            return;
        }
        self.targets = Some(Targets::new(
            &self.device,
            [width, height],
            scale,
            self.pipelines.msaa,
            self.pipelines.hdr_format,
            &self.pipelines.post_layout,
            &self.post_buf,
        ));
    }

    /// Binds group 2 again (the shadow maps with the scene's ray structure).
    fn rebind_frame_group(&mut self) {
        self.shadows.rebind(
            &self.device,
            &self.pipelines.shadow_layout,
            &self.scene_rays.buf,
        );
    }

    /// The scene's ray structure the last frame bound (rays between objects), if any.
    pub fn scene_bvh(&self) -> Option<&crate::scene_bvh::SceneBvh> {
        self.scene_rays.bound()
    }

    /// The uniforms for `view` (SH rotated on the CPU, cached per rotation).
    pub fn globals_for(&mut self, view: &Frame) -> Globals {
        let deg = view.env_rotation_deg;
        if self.sh_cache.as_ref().is_none_or(|(d, _)| *d != deg) {
            self.sh_cache = Some((deg, world_sh(&self.env, deg)));
        }
        let sh = &self.sh_cache.as_ref().expect("cached above").1;
        let mut g = globals(view, &self.env, sh, self.prt_order, self.far, self.bounds);
        g.msaa_samples = self.pipelines.msaa;
        if self.pipelines.msaa == 1 || !self.sample_shading_supported {
            // One sample per pixel is the pixel; without the capability, per pixel.
            g.flags &= !FLAG_SAMPLE_SHADING;
        }
        g
    }

    /// The largest supersampling factor whose rendered size for `view`'s camera fits the
    /// adapter's largest texture (at least 1).
    pub(super) fn supersample_limit(&self, view: &Frame) -> u32 {
        let side = view.camera.width.max(view.camera.height).max(1) as u32;
        (self.device.limits().max_texture_dimension_2d / side).max(1)
    }

    /// Renders one frame offscreen and waits for the GPU to finish it.
    pub fn render(&mut self, gpu: &Gpu, view: &Frame) -> Result<()> {
        if view.settings.supersample_factor() > self.supersample_limit(view) {
            return Err(Error::Invalid(format!(
                "a {}x{} image supersampled {}× is larger than this GPU's largest texture ({} per side)",
                view.camera.width,
                view.camera.height,
                view.settings.supersample_factor(),
                self.device.limits().max_texture_dimension_2d
            )));
        }
        let mut enc = self.device.create_command_encoder(&Default::default());
        self.encode(&mut enc, view, None);
        gpu.queue.submit([enc.finish()]);
        gpu.wait();
        gpu.check("rendering")
    }

    /// Renders `view` and reads back the linear HDR image (before exposure and tone
    /// mapping), row-major RGB; supersampled, each pixel the mean of its rendered
    /// pixels ([`box_downsample`]).
    pub fn render_linear(&mut self, gpu: &Gpu, view: &Frame) -> Result<Vec<[f32; 3]>> {
        self.render(gpu, view)?;
        let t = self.targets.as_ref().expect("targets made by render");
        let rendered: Vec<[f32; 3]> =
            if self.pipelines.hdr_format == wgpu::TextureFormat::Rgba32Float {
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
            };
        Ok(box_downsample(
            rendered,
            (t.width * t.scale) as usize,
            t.scale as usize,
        ))
    }

    /// Renders `view` and reads back the tone-mapped 8-bit sRGB image, row-major RGB.
    pub fn render_srgb8(&mut self, gpu: &Gpu, view: &Frame) -> Result<Vec<u8>> {
        self.render(gpu, view)?;
        let t = self.targets.as_ref().expect("targets made by render");
        let bytes = read_texture(gpu, &t.ldr, 4)?;
        Ok(bytes
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect())
    }
}

/// Each `k` × `k` block of a row-major image `width` pixels wide (its height a multiple
/// of `k`) averaged to one pixel: the sum in f64, row by row, then divided by k²; the
/// image itself for k ≤ 1. The output pass (post.wgsl `fs_post`) averages the same
/// texels for its tone-mapped output.
pub fn box_downsample(image: Vec<[f32; 3]>, width: usize, k: usize) -> Vec<[f32; 3]> {
    if k <= 1 {
        return image;
    }
    let (ow, oh) = (width / k, image.len() / width / k);
    let inv = 1.0 / (k * k) as f64;
    let mut out = Vec::with_capacity(ow * oh);
    for y in 0..oh {
        for x in 0..ow {
            let mut s = [0f64; 3];
            for j in 0..k {
                let row = &image[(y * k + j) * width + x * k..][..k];
                for p in row {
                    for c in 0..3 {
                        s[c] += p[c] as f64;
                    }
                }
            }
            out.push(s.map(|v| (v * inv) as f32));
        }
    }
    out
}

/// The HDR target's format: Rgba32Float at 1× MSAA for exact comparisons where the
/// adapter can render to it (wgpu's OpenGL backend may not), else Rgba16Float — also
/// where some object blends (glTF BLEND: Rgba32Float is not blendable without an
/// optional feature).
fn hdr_format(gpu: &Gpu, msaa: u32, blends: bool) -> wgpu::TextureFormat {
    let f32_renderable = gpu
        .adapter
        .get_texture_format_features(wgpu::TextureFormat::Rgba32Float)
        .allowed_usages
        .contains(wgpu::TextureUsages::RENDER_ATTACHMENT);
    if msaa == 1 && f32_renderable && !blends {
        wgpu::TextureFormat::Rgba32Float
    } else {
        wgpu::TextureFormat::Rgba16Float
    }
}

fn objects_buffer_size(count: usize) -> u64 {
    uploads::OBJECT_BLOCK_BYTES * count.max(1) as u64
}

/// The common SH order of the bound transfers (0 without any); checks each transfer's
/// vertex count against its mesh.
fn transfer_order(objects: &[Object], transfers: &[Option<Transfer>]) -> Result<usize> {
    let mut order = None;
    for (i, t) in transfers.iter().enumerate() {
        let Some(t) = t else { continue };
        let (points, what) = match objects.get(i).map(|o| &o.shape) {
            Some(Shape::Mesh { mesh, .. }) => (mesh.positions.len(), "the mesh"),
            Some(Shape::Sphere(_)) => (glint_scene::prt::SPHERE_GRID_POINTS, "a sphere's grid"),
            None => (t.vertices, ""),
        };
        if t.vertices != points {
            return Err(Error::Invalid(format!(
                "PRT transfer has {} vertices, {what} {points}",
                t.vertices
            )));
        }
        if let Some(b) = &t.bounce {
            if b.data.len() != t.data.len() * 3 {
                return Err(Error::Invalid(format!(
                    "object {i}: its bounce transfer has {} coefficients, 3 × its transfer's {}",
                    b.data.len(),
                    t.data.len()
                )));
            }
        }
        if order.is_some_and(|o| o != t.order) {
            return Err(Error::Invalid("PRT transfers of different orders".into()));
        }
        order = Some(t.order);
    }
    let order = order.unwrap_or(0);
    if order > crate::uniforms::MAX_SH_ORDER {
        return Err(Error::Invalid(format!(
            "PRT order {order} above {}",
            crate::uniforms::MAX_SH_ORDER
        )));
    }
    Ok(order)
}
