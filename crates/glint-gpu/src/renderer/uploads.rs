//! Scene and environment data put on the GPU: textures (Rgba32Float), the environment's
//! bind group (group 0), one object bind group per object (group 1: its uniform block and
//! its PRT transfer), mesh vertex/index buffers, and texture readback.

use crate::environment::BakedEnvironment;
use crate::{Gpu, Result};
use glint_core::brdf::ltc::{self, LtcTable};
use glint_core::brdf::Distribution;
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
    // Each face's levels in one atlas (uniforms::cube_atlas_rows), one layer per face.
    let n = env.cube_size();
    let (width, rows) = (
        crate::uniforms::cube_atlas_width(n),
        crate::uniforms::cube_atlas_rows(n, env.levels()),
    );
    let atlases: Vec<Vec<[f32; 3]>> = env
        .specular
        .iter()
        .chain(env.specular_without_lights.iter().flatten())
        .flat_map(|(_, c)| (0..6).map(move |f| (c, f)))
        .map(|(c, f)| {
            let mut atlas = vec![[0.0f32; 3]; width * n];
            for (k, level) in c.levels.iter().enumerate() {
                let (size, x0, y0) = (
                    (n >> k).max(1),
                    if k == 0 { 0 } else { n },
                    rows[k] as usize,
                );
                for (j, row) in level[f].pixels.chunks_exact(size).enumerate() {
                    let at = (y0 + j) * width + x0;
                    atlas[at..at + size].copy_from_slice(row);
                }
            }
            atlas
        })
        .collect();
    let layers = atlases.len() as u32;
    let cube = upload_rgba32(
        device,
        queue,
        "prefiltered cube atlas",
        (width as u32, n as u32),
        layers,
        &[atlases.iter().map(|a| a.as_slice()).collect()],
    );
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
    let ltc_px: Vec<Vec<[f32; 4]>> = [Distribution::Beckmann, Distribution::Ggx]
        .iter()
        .map(|&d| LtcTable::get(d).data.clone())
        .collect();
    let ltc_bytes: Vec<f32> = ltc_px.iter().flatten().flatten().copied().collect();
    let ltc = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some("ltc"),
            size: wgpu::Extent3d {
                width: ltc::TABLE_SIZE as u32,
                height: ltc::TABLE_SIZE as u32,
                depth_or_array_layers: 2,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(&ltc_bytes),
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
            wgpu::BindGroupEntry {
                binding: 4,
                resource: wgpu::BindingResource::TextureView(&array_view(&ltc)),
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

#[cfg(test)]
mod tests {
    use super::upload_rgba32;

    /// Every texel of every layer and mip level of an uploaded array texture (12 layers, an
    /// incomplete mip chain) reads back through `textureLoad` as it was written, with the
    /// level differing between neighbouring invocations. Not on wgpu's OpenGL backend,
    /// where llvmpipe reads some of those lanes as zero (measured with this test): that is
    /// why the renderer's prefiltered cube, read at a level per pixel and per FIS sample,
    /// is an atlas of one level (uniforms::cube_atlas_rows), and the GPU bake, whose level
    /// is the same for every texel of a dispatch, keeps its mip chain.
    #[test]
    fn array_textures_with_mips_load_what_was_uploaded() {
        let Ok(gpu) = crate::Gpu::new() else {
            eprintln!("skipping: no adapter");
            return;
        };
        if gpu.adapter.get_info().backend == wgpu::Backend::Gl {
            eprintln!("skipping on OpenGL: per-lane mip levels read as zero there (see the doc)");
            return;
        }
        let (size, layers, levels) = (16u32, 12u32, 3usize);
        let value =
            |layer: u32, level: usize, i: u32| [layer as f32, level as f32, i as f32 + 0.25];
        let data: Vec<Vec<Vec<[f32; 3]>>> = (0..levels)
            .map(|k| {
                let n = (size >> k).max(1);
                (0..layers)
                    .map(|l| (0..n * n).map(|i| value(l, k, i)).collect())
                    .collect()
            })
            .collect();
        let refs: Vec<Vec<&[[f32; 3]]>> = data
            .iter()
            .map(|lv| lv.iter().map(|v| v.as_slice()).collect())
            .collect();
        let tex = upload_rgba32(&gpu.device, &gpu.queue, "test", (size, size), layers, &refs);
        let total: u32 = (0..levels)
            .map(|k| (size >> k).max(1).pow(2) * layers)
            .sum();
        let out = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: 16 * total as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let module = gpu.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: None,
            source: wgpu::ShaderSource::Wgsl(
                format!(
                    "@group(0) @binding(0) var t: texture_2d_array<f32>;
                     @group(0) @binding(1) var<storage, read_write> o: array<vec4f>;
                     // Invocation k reads level k mod {levels}: neighbouring lanes of one
                     // SIMD group read different levels.
                     @compute @workgroup_size(64) fn main(@builtin(global_invocation_id) id: vec3u) {{
                         let k = id.x;
                         if k >= {total}u {{ return; }}
                         let lv = k % {levels}u;
                         let n = max(1u, {size}u >> lv);
                         let j = (k / {levels}u) % (n * n * {layers}u);
                         let l = j / (n * n);
                         let i = j % (n * n);
                         o[k] = textureLoad(t, vec2i(i32(i % n), i32(i / n)), i32(l), i32(lv));
                     }}"
                )
                .into(),
            ),
        });
        let pipe = gpu
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: None,
                layout: None,
                module: &module,
                entry_point: None,
                compilation_options: Default::default(),
                cache: None,
            });
        let view = tex.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipe.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: out.as_entire_binding(),
                },
            ],
        });
        let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: out.size(),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipe);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups(total.div_ceil(64), 1, 1);
        }
        enc.copy_buffer_to_buffer(&out, 0, &staging, 0, out.size());
        gpu.queue.submit([enc.finish()]);
        let bytes = gpu.map_read(&staging).unwrap();
        let got: &[[f32; 4]] = bytemuck::cast_slice(&bytes);
        let mut wrong = vec![];
        for (k, read) in got.iter().enumerate().take(total as usize) {
            let lv = k % levels;
            let n = (size >> lv).max(1) as usize;
            let j = (k / levels) % (n * n * layers as usize);
            let (l, i) = (j / (n * n), j % (n * n));
            if read[..3] != data[lv][l][i][..] && wrong.len() < 8 {
                wrong.push((lv, l, i, *read));
            }
        }
        assert!(wrong.is_empty(), "(level, layer, texel, read): {wrong:?}");
    }
}
