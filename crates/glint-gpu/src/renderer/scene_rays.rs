//! The scene's ray structure on the GPU ([`crate::scene_bvh`]): made when a frame's
//! glossy surfaces trace rays between objects (`FLAG_SCENE_RAYS`, more than one object,
//! some lobe narrow enough), remade when the objects' blocks change (materials, PRT on or
//! off), bound in group 2 beside the shadow maps (render/scene_rays.wgsl).

use super::Renderer;
use crate::scene_bvh::{SceneBvh, SceneObject};
use crate::uniforms::{material_kind, Globals, ObjectU, FLAG_SCENE_RAYS, SCENE_RAY_MAX_M};
use wgpu::util::DeviceExt;

/// What group 2 binds for the rays between objects.
pub(super) struct SceneRays {
    /// The packed structure (a placeholder of 8 zero words while none is made).
    pub buf: wgpu::Buffer,
    /// The structure bound, with the blocks it was made from.
    built: Option<(SceneBvh, Vec<ObjectU>)>,
    /// Per object, its mesh's packed BVH (made once).
    blas: Vec<Option<Vec<f32>>>,
}

impl SceneRays {
    /// Nothing made yet.
    pub fn new(device: &wgpu::Device) -> SceneRays {
        SceneRays {
            buf: placeholder(device),
            built: None,
            blas: vec![],
        }
    }

    /// The structure bound, if any.
    pub fn bound(&self) -> Option<&SceneBvh> {
        self.built.as_ref().map(|(s, _)| s)
    }
}

fn placeholder(device: &wgpu::Device) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("scene rays"),
        contents: bytemuck::cast_slice(&[0f32; 8]),
        usage: wgpu::BufferUsages::STORAGE,
    })
}

/// Whether block `b`'s material has a microfacet lobe (a metal, or the paper's mix with
/// k_s > 0): what the reflection rays, against the mesh itself or the scene, serve.
pub(crate) fn is_glossy(b: &ObjectU) -> bool {
    b.material == material_kind::COOK_TORRANCE || (b.material == material_kind::PAPER && b.ks > 0.0)
}

/// Whether an object of block `b` traces rays between objects: glass spheres (their
/// reflection and refraction), and a specular part with a lobe (before the footprint's
/// widening) of at most [`SCENE_RAY_MAX_M`].
pub fn traces_scene_rays(b: &ObjectU) -> bool {
    let per_texel = b.gltf_mode[1] >> crate::uniforms::GLTF_ROUGHNESS_TEXTURE_BIT & 1 == 1;
    (is_glossy(b) && (b.m <= SCENE_RAY_MAX_M || per_texel))
        || (b.material == material_kind::DIELECTRIC && b.shape == crate::uniforms::SHAPE_SPHERE)
}

impl Renderer {
    /// Forgets the structure (the objects changed).
    pub(super) fn reset_scene_rays(&mut self) {
        self.scene_rays.built = None;
        self.scene_rays.blas = vec![None; self.items.len()];
        self.scene_rays.buf = placeholder(&self.device);
        self.rebind_frame_group();
    }

    /// Makes (or remakes, where the blocks changed) and binds the structure when a frame
    /// with globals `g` traces rays between objects, and sets `g.scene_objects` to the
    /// objects it holds (0 where the frame traces none).
    pub(super) fn ensure_scene_rays(&mut self, g: &mut Globals) {
        let wanted = g.flags & FLAG_SCENE_RAYS != 0
            && self.items.len() > 1
            && self.object_blocks.iter().any(traces_scene_rays);
        if !wanted {
            g.scene_objects = 0;
            g.scene_meshes = 0;
            g.scene_opaque = 0;
            return;
        }
        g.scene_objects = self.items.len() as u32;
        g.scene_meshes = self.items.iter().filter(|i| i.mesh.is_some()).count() as u32;
        g.scene_opaque = self
            .object_blocks
            .iter()
            .filter(|b| b.material != material_kind::DIELECTRIC)
            .count() as u32;
        if self.scene_rays.built.as_ref().is_some_and(|(_, blocks)| {
            bytemuck::cast_slice::<_, u8>(blocks)
                == bytemuck::cast_slice::<_, u8>(&self.object_blocks)
        }) {
            return;
        }
        if self.scene_rays.blas.len() != self.items.len() {
            self.scene_rays.blas = vec![None; self.items.len()];
        }
        for (i, item) in self.items.iter_mut().enumerate() {
            if let (None, Some(mesh)) = (&self.scene_rays.blas[i], &item.mesh) {
                self.scene_rays.blas[i] = Some(crate::mesh_bvh::Bvh::build(mesh).words);
            }
            if let (None, Some(g), Some(mesh)) =
                (&item.vertex_materials, &item.textured_gltf, &item.mesh)
            {
                item.vertex_materials = Some(g.vertex_materials(mesh));
            }
        }
        let objects: Vec<SceneObject<'_>> = self
            .items
            .iter()
            .zip(&self.object_blocks)
            .zip(&self.scene_rays.blas)
            .map(|((item, block), blas)| {
                let prt = block.has_prt == 1;
                SceneObject {
                    mesh: item.mesh.as_deref(),
                    block,
                    bvh: blas.as_deref(),
                    transfer: item.transfer.as_deref().filter(|_| prt),
                    bounce: item.bounce.as_deref().filter(|_| prt),
                    vertex_materials: item.vertex_materials.as_deref(),
                }
            })
            .collect();
        let scene = SceneBvh::build(&objects);
        self.scene_rays.buf = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("scene rays"),
                contents: bytemuck::cast_slice(&scene.words),
                usage: wgpu::BufferUsages::STORAGE,
            });
        self.scene_rays.built = Some((scene, self.object_blocks.clone()));
        self.rebind_frame_group();
    }
}
