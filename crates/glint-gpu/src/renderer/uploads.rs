//! Scene and environment data put on the GPU: textures (Rgba32Float), the environment's
//! bind group (group 0), one object bind group per object (group 1: its uniform block and
//! its PRT transfer), mesh vertex/index buffers, and texture readback.

use crate::environment::BakedEnvironment;
use crate::{Gpu, Result};
use glint_scene::mesh::Mesh;
use wgpu::util::DeviceExt;

/// Bytes of one object's uniform block in the objects buffer (the dynamic-offset
/// alignment every backend accepts).
pub(crate) const OBJECT_BLOCK_BYTES: u64 = 256;

/// A triangle mesh on the GPU: interleaved position + normal (24 bytes per vertex).
pub(super) struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    /// Index count.
    pub count: u32,
}

impl GpuMesh {
    pub fn upload(device: &wgpu::Device, mesh: &Mesh) -> GpuMesh {
        let verts: Vec<f32> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .flat_map(|(p, n)| [p[0], p[1], p[2], n[0], n[1], n[2]])
            .collect();
        GpuMesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("vertices"),
                contents: bytemuck::cast_slice(&verts),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("indices"),
                contents: bytemuck::cast_slice(&mesh.indices),
                // Storage: the occlusion culling's compaction reads it (renderer/culling.rs).
                usage: wgpu::BufferUsages::INDEX | wgpu::BufferUsages::STORAGE,
            }),
            count: 3 * mesh.indices.len() as u32,
        }
    }
}

/// The objects' uniform buffer, room for `count` blocks (at least one).
pub(super) fn objects_buffer(device: &wgpu::Device, count: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("objects"),
        size: OBJECT_BLOCK_BYTES * count.max(1) as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// A uniform buffer of `size` bytes that is written by the queue.
pub(super) fn uniform_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Uploads RGB f32 texels as an Rgba32Float texture (`layers` array layers per level),
/// to be bound as a 2D texture or 2D array.
///
/// A square texture whose layer count is a multiple of 6 gets one more, zero, layer:
/// wgpu's OpenGL backend creates such textures as cube (array) textures, which then cannot
/// be bound as the 2D arrays the shaders read (wgpu-hal 30, gles `get_info_from_desc`).
/// The shaders never read the extra layer.
pub(crate) fn upload_rgba32(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    size: (u32, u32),
    layers: u32,
    levels: &[Vec<&[[f32; 3]]>],
) -> wgpu::Texture {
    let cube_compatible = size.0 == size.1 && layers.is_multiple_of(6);
    let tex = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: layers + cube_compatible as u32,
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

/// Group 0: the globals, the prefiltered cube (all models' faces as array layers, one mip
/// per level), the DFG tables (one layer per model) and the lat-long sky.
pub(super) fn env_bind_group(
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

/// Group 1 of object slot `slot`: its block of `objects_buf` and its transfer, followed by
/// its self radiance where one is bound (or a
/// 16-byte dummy storage buffer).
pub(super) fn object_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    objects_buf: &wgpu::Buffer,
    slot: usize,
    transfer: Option<&[f32]>,
) -> wgpu::BindGroup {
    let tbuf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("transfer"),
        contents: match transfer {
            Some(t) => bytemuck::cast_slice(t),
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
                    offset: OBJECT_BLOCK_BYTES * slot as u64,
                    size: wgpu::BufferSize::new(OBJECT_BLOCK_BYTES),
                }),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: tbuf.as_entire_binding(),
            },
        ],
    })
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
