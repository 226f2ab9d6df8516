//! glTF materials on the GPU (group 3 of the glTF mesh pipelines, render/gltf.wgsl): each
//! material's five core textures as mipmapped RGBA8 textures (base colour and emissive in
//! an sRGB format, so the sampler decodes before it filters, as texture.rs does on the
//! CPU), each with its glTF sampler, and the per-vertex attributes the shader reads
//! beside the positions (TEXCOORD_0, TEXCOORD_1, TANGENT, COLOR_0; vertex buffer 1).
//! Absent textures are 1×1 white (the factor alone); mip levels are made on the CPU
//! (glint_scene::texture::Texture::mip_chain).

use glint_scene::material::{GltfMaterial, TextureSlot};
use glint_scene::mesh::Mesh;
use glint_scene::texture::{Encoding, Sampler, Texture, Wrap};
use web_time::{Duration, Instant};
use wgpu::util::DeviceExt;

/// Bytes per vertex of the attribute buffer: uv0 (2 f32), uv1 (2), tangent (4), colour (4).
pub(super) const ATTRIBUTE_STRIDE: u64 = 48;

/// The slots in binding order: (textures at 0..5, samplers at 5..10).
const SLOTS: usize = 5;

/// The bind-group layout of group 3: five filterable 2D textures, then their samplers.
pub(super) fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let mut entries = Vec::new();
    for b in 0..SLOTS as u32 {
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: b,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        });
    }
    for b in 0..SLOTS as u32 {
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: SLOTS as u32 + b,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        });
    }
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("gltf material"),
        entries: &entries,
    })
}

/// Time spent making a material's textures: mip levels on the CPU, then the upload.
#[derive(Clone, Copy, Debug, Default)]
pub struct TextureTimes {
    /// Making the mip chains.
    pub mips: Duration,
    /// Creating and writing the GPU textures.
    pub upload: Duration,
}

/// A material's group 3 and a mesh's attribute buffer.
pub(super) struct GpuMaterialMaps {
    pub group: wgpu::BindGroup,
    pub attributes: wgpu::Buffer,
}

fn address(w: Wrap) -> wgpu::AddressMode {
    match w {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
        Wrap::Mirror => wgpu::AddressMode::MirrorRepeat,
    }
}

fn sampler(device: &wgpu::Device, s: &Sampler, levels: u32) -> wgpu::Sampler {
    let filter = |nearest| {
        if nearest {
            wgpu::FilterMode::Nearest
        } else {
            wgpu::FilterMode::Linear
        }
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("gltf sampler"),
        address_mode_u: address(s.wrap_u),
        address_mode_v: address(s.wrap_v),
        address_mode_w: wgpu::AddressMode::Repeat,
        // Nearest magnification is the shader's (render/gltf.wgsl `slot_coord`: the
        // footprint's mean of the nearest texels, through a linear filter).
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: filter(s.min_nearest),
        mipmap_filter: if s.mip_linear {
            wgpu::MipmapFilterMode::Linear
        } else {
            wgpu::MipmapFilterMode::Nearest
        },
        lod_min_clamp: 0.0,
        lod_max_clamp: if s.mipmaps { levels as f32 } else { 0.0 },
        // Anisotropic filtering where every filter is linear (WebGPU's rule): the
        // footprint's long axis, which a trilinear read blurs at grazing angles.
        anisotropy_clamp: if s.mipmaps && s.mip_linear && !s.min_nearest {
            16
        } else {
            1
        },
        ..Default::default()
    })
}

/// Uploads `t` with its mip chain; the times spent are added to `times`.
fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    t: &Texture,
    encoding: Encoding,
    times: &mut TextureTimes,
) -> (wgpu::Texture, u32) {
    let start = Instant::now();
    let chain = if t.sampler.mipmaps {
        t.mip_chain(encoding)
    } else {
        Vec::new()
    };
    let made = Instant::now();
    let levels = 1 + chain.len() as u32;
    let format = match encoding {
        Encoding::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
        Encoding::Linear => wgpu::TextureFormat::Rgba8Unorm,
    };
    let tex = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&t.label),
        size: wgpu::Extent3d {
            width: t.width as u32,
            height: t.height as u32,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let write = |level: u32, w: usize, h: usize, bytes: &[u8]| {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &tex,
                mip_level: level,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w as u32),
                rows_per_image: Some(h as u32),
            },
            wgpu::Extent3d {
                width: w as u32,
                height: h as u32,
                depth_or_array_layers: 1,
            },
        );
    };
    write(0, t.width, t.height, &t.rgba8);
    for (k, (w, h, bytes)) in chain.iter().enumerate() {
        write(k as u32 + 1, *w, *h, bytes);
    }
    times.mips += made - start;
    times.upload += made.elapsed();
    (tex, levels)
}

/// The per-vertex attributes of `mesh` (defaults where it lacks them: uv 0, tangent
/// +X with w = 1, colour white).
fn attributes(mesh: &Mesh) -> Vec<f32> {
    let n = mesh.positions.len();
    let mut out = Vec::with_capacity(n * 12);
    for i in 0..n {
        let uv0 = mesh.uv0.get(i).copied().unwrap_or([0.0; 2]);
        let uv1 = mesh.uv1.get(i).copied().unwrap_or([0.0; 2]);
        let t = mesh
            .tangents
            .get(i)
            .copied()
            .unwrap_or([1.0, 0.0, 0.0, 1.0]);
        let c = mesh.colors.get(i).copied().unwrap_or([1.0; 4]);
        out.extend_from_slice(&uv0);
        out.extend_from_slice(&uv1);
        out.extend_from_slice(&t);
        out.extend_from_slice(&c);
    }
    out
}

/// The group 3 of `material` and the attribute buffer of `mesh`; the texture times are
/// added to `times`.
pub(super) fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
    material: &GltfMaterial,
    mesh: &Mesh,
    times: &mut TextureTimes,
) -> GpuMaterialMaps {
    let white = Texture::solid([255; 4]);
    let slots: [(&Option<TextureSlot>, Encoding); SLOTS] = [
        (&material.base_color_texture, Encoding::Srgb),
        (&material.metallic_roughness_texture, Encoding::Linear),
        (&material.normal_texture, Encoding::Linear),
        (&material.occlusion_texture, Encoding::Linear),
        (&material.emissive_texture, Encoding::Srgb),
    ];
    let mut views = Vec::new();
    let mut samplers = Vec::new();
    for (slot, encoding) in slots {
        let t = slot.as_ref().map_or(&white, |s| &*s.texture);
        let (tex, levels) = upload_texture(device, queue, t, encoding, times);
        views.push(tex.create_view(&Default::default()));
        samplers.push(sampler(device, &t.sampler, levels));
    }
    let mut entries = Vec::new();
    for (b, v) in views.iter().enumerate() {
        entries.push(wgpu::BindGroupEntry {
            binding: b as u32,
            resource: wgpu::BindingResource::TextureView(v),
        });
    }
    for (b, s) in samplers.iter().enumerate() {
        entries.push(wgpu::BindGroupEntry {
            binding: (SLOTS + b) as u32,
            resource: wgpu::BindingResource::Sampler(s),
        });
    }
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("gltf material"),
        layout,
        entries: &entries,
    });
    let attributes = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("gltf attributes"),
        contents: bytemuck::cast_slice(&attributes(mesh)),
        usage: wgpu::BufferUsages::VERTEX,
    });
    GpuMaterialMaps { group, attributes }
}
