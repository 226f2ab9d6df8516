//! GPU baking (`glint bake --gpu`, `glint render --gpu-bake`): the SH projection and the
//! specular prefilter as wgpu compute passes (shaders/bake.wgsl), so that a changing map
//! (a video frame) can be re-lit every frame. Same quadrature as the CPU code:
//! - SH: one invocation per (lat-long row, coefficient) sums L·Y(d)·ω over the row's texel
//!   centres in f32;
//!   the H row moments are added in f64 on the CPU (deterministic order);
//! - prefilter: glint-core's lobe samples (Hammersley half vectors, filtered importance
//!   sampling lods) and its clamp-to-edge trilinear taps of the source mips. Level 0 (the
//!   mirror level) is the source resampled, as on the CPU.
//!
//! The source cube and its mips are built on the CPU (a resample, linear in the texels).

use crate::environment::{lat_long, BakedEnvironment, EnvOptions};
use crate::renderer::upload_rgba32;
use crate::{Error, Gpu, Result};
use glint_core::brdf::microfacet::Distribution;
use glint_core::envmap::{latlong, EnvMap};
use glint_core::ibl::cubemap::CubeMips;
use glint_core::ibl::prefilter::{
    level_sample_counts, level_samples, mirror_level, PrefilterParams,
};
use glint_core::sh::{basis, Kind, ShCoeffs};
use glint_core::RgbImage;
use wgpu::util::DeviceExt;

/// Compute pipelines for baking on one device.
pub struct GpuBaker {
    project: wgpu::ComputePipeline,
    prefilter: wgpu::ComputePipeline,
}

/// Reads a storage buffer back as f32s.
fn read_back(gpu: &Gpu, src: &wgpu::Buffer) -> Result<Vec<f32>> {
    let size = src.size();
    let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("bake readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    enc.copy_buffer_to_buffer(src, 0, &staging, 0, size);
    gpu.queue.submit([enc.finish()]);
    Ok(bytemuck::pod_collect_to_vec::<u8, f32>(
        &gpu.map_read(&staging)?,
    ))
}

impl GpuBaker {
    /// Compiles the compute pipelines.
    pub fn new(gpu: &Gpu) -> Result<GpuBaker> {
        let module = gpu
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("bake.wgsl"),
                source: wgpu::ShaderSource::Wgsl(crate::shaders::bake_source().into()),
            });
        let mk = |entry: &str| {
            gpu.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: None,
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                })
        };
        let baker = GpuBaker {
            project: mk("project_rows"),
            prefilter: mk("prefilter_level"),
        };
        gpu.check("creating the bake pipelines")?;
        Ok(baker)
    }

    /// SH radiance coefficients of a lat-long `env` (order ≤ 8).
    pub fn project_sh(&self, gpu: &Gpu, env: &EnvMap, order: usize) -> Result<ShCoeffs> {
        if order > 8 {
            return Err(Error::Invalid(format!("GPU SH order {order} above 8")));
        }
        let env = lat_long(env, 8192)?;
        let img = &env.images()[0];
        let (w, h) = (img.width, img.height);
        let nc = basis::num_coeffs(order);
        let rows: Vec<f32> = (0..h)
            .flat_map(|j| {
                let th = latlong::row_theta(env.rows(), h, j as f64);
                let om = latlong::texel_solid_angle(env.rows(), w, h, j);
                [th.cos() as f32, th.sin() as f32, om as f32, 0.0]
            })
            .collect();
        let k: Vec<f32> = basis::normalisation(order)
            .iter()
            .map(|&v| v as f32)
            .collect();
        let dev = &gpu.device;
        let tex = upload_rgba32(
            dev,
            &gpu.queue,
            "sh source",
            (w as u32, h as u32),
            1,
            &[vec![img.pixels.as_slice()]],
        );
        let params = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("project params"),
            contents: bytemuck::cast_slice(&[w as u32, h as u32, order as u32, 0]),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let rows_buf = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("rows"),
            contents: bytemuck::cast_slice(&rows),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let k_buf = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("knorm"),
            contents: bytemuck::cast_slice(&k),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let moments = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("moments"),
            size: (h * nc * 16) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let group = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("project"),
            layout: &self.project.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(
                        &tex.create_view(&Default::default()),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: rows_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: k_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: moments.as_entire_binding(),
                },
            ],
        });
        let mut enc = dev.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.project);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups((h as u32).div_ceil(64), nc as u32, 1);
        }
        gpu.queue.submit([enc.finish()]);
        let m = read_back(gpu, &moments)?;
        let mut sh = ShCoeffs::zeros(order, Kind::Radiance);
        for j in 0..h {
            for i in 0..nc {
                for c in 0..3 {
                    sh.coeffs[i][c] += m[(j * nc + i) * 4 + c] as f64;
                }
            }
        }
        Ok(sh)
    }

    /// The prefiltered specular cube of `source` (levels ≥ 1 on the GPU), each level with
    /// the samples glint-core's `level_sample_counts` gives it.
    pub fn prefilter(
        &self,
        gpu: &Gpu,
        source: &CubeMips,
        params: PrefilterParams,
    ) -> Result<CubeMips> {
        self.prefilter_counted(gpu, source, params, &level_sample_counts(source, params))
    }

    /// One prefiltered level of face size `s` from the source cube (`view`, of face size
    /// and levels `src`) with the lobe `samples` (glint-core's `level_samples`): a compute
    /// pass, read back.
    fn prefilter_level(
        &self,
        gpu: &Gpu,
        view: &wgpu::TextureView,
        s: usize,
        (src_size, src_levels): (u32, u32),
        samples: &[([f32; 3], f32, usize, f32)],
    ) -> Result<Vec<RgbImage>> {
        let dev = &gpu.device;
        let wsum: f32 = samples.iter().map(|s| s.1).sum();
        let lobe: Vec<f32> = samples
            .iter()
            .flat_map(|(l, w, lv, fr)| [l[0], l[1], l[2], *w, *lv as f32, *fr, 0.0, 0.0])
            .collect();
        let lobe_buf = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("lobe"),
            contents: bytemuck::cast_slice(if lobe.is_empty() { &[0f32; 8] } else { &lobe }),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let mut p = [0u8; 32];
        p[..16].copy_from_slice(bytemuck::cast_slice(&[
            s as u32,
            src_size,
            src_levels,
            samples.len() as u32,
        ]));
        p[16..].copy_from_slice(bytemuck::cast_slice(&[
            if wsum > 0.0 { 1.0 / wsum } else { 0.0 },
            0.0f32,
            0.0,
            0.0,
        ]));
        let pbuf = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("prefilter params"),
            contents: &p,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let outb = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("prefiltered level"),
            size: (6 * s * s * 16) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let group = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("prefilter"),
            layout: &self.prefilter.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: pbuf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: lobe_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: outb.as_entire_binding(),
                },
            ],
        });
        let mut enc = dev.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.prefilter);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups((s as u32).div_ceil(8), (s as u32).div_ceil(8), 6);
        }
        gpu.queue.submit([enc.finish()]);
        let data = read_back(gpu, &outb)?;
        Ok((0..6)
            .map(|f| {
                let mut img = RgbImage::new(s, s);
                for (i, px) in img.pixels.iter_mut().enumerate() {
                    let o = (f * s * s + i) * 4;
                    *px = [data[o], data[o + 1], data[o + 2]];
                }
                img
            })
            .collect())
    }

    /// [`GpuBaker::prefilter`] with level k taking `counts[k]` samples.
    pub fn prefilter_counted(
        &self,
        gpu: &Gpu,
        source: &CubeMips,
        params: PrefilterParams,
        counts: &[u32],
    ) -> Result<CubeMips> {
        if params.size == 0 || !params.size.is_power_of_two() || params.samples == 0 {
            return Err(Error::Invalid(
                "prefilter: size must be a power of two and samples ≥ 1".into(),
            ));
        }
        let dev = &gpu.device;
        let src_size = source.size() as u32;
        let src_levels = source.levels.len() as u32;
        let levels: Vec<Vec<&[[f32; 3]]>> = source
            .levels
            .iter()
            .map(|l| l.iter().map(|f| f.pixels.as_slice()).collect())
            .collect();
        let tex = upload_rgba32(
            dev,
            &gpu.queue,
            "prefilter source",
            (src_size, src_size),
            6,
            &levels,
        );
        let view = tex.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let levels = params.levels();
        if counts.len() < levels {
            return Err(Error::Invalid(format!(
                "prefilter: {} sample counts for {levels} levels",
                counts.len()
            )));
        }
        let mut out = Vec::with_capacity(levels);
        for k in 0..levels {
            let s = (params.size >> k).max(1);
            if k == 0 {
                out.push(mirror_level(source, s));
                continue;
            }
            let samples = level_samples(k, levels, params, source, counts[k]);
            let faces = self.prefilter_level(gpu, &view, s, (src_size, src_levels), &samples)?;
            out.push(faces);
        }
        Ok(CubeMips { levels: out })
    }
}

/// [`BakedEnvironment::bake`] with the SH projection and the prefilter on the GPU.
pub fn bake_environment<'a>(
    gpu: &Gpu,
    env: impl Into<crate::environment::BakeSources<'a>>,
    models: &[Distribution],
    opts: EnvOptions,
) -> Result<BakedEnvironment> {
    let baker = GpuBaker::new(gpu)?;
    BakedEnvironment::bake_with(
        env.into(),
        models,
        opts,
        &|ll, order| baker.project_sh(gpu, ll, order),
        &|source, params| baker.prefilter(gpu, source, params),
    )
}

/// The GPU's compute passes as the SH projection and prefilter of glint-core's bundle bake
/// (`glint bake --gpu`).
pub struct GpuBakeBackend<'a> {
    gpu: &'a Gpu,
    baker: GpuBaker,
}

impl<'a> GpuBakeBackend<'a> {
    /// Compiles the compute pipelines on `gpu`.
    pub fn new(gpu: &'a Gpu) -> Result<GpuBakeBackend<'a>> {
        Ok(GpuBakeBackend {
            gpu,
            baker: GpuBaker::new(gpu)?,
        })
    }
}

impl glint_core::ibl::bundle::BakeBackend for GpuBakeBackend<'_> {
    fn project_sh(&self, env: &EnvMap, order: usize) -> Result<ShCoeffs> {
        self.baker.project_sh(self.gpu, env, order)
    }

    fn prefilter(
        &self,
        source: &CubeMips,
        params: PrefilterParams,
        counts: &[u32],
    ) -> Result<CubeMips> {
        self.baker
            .prefilter_counted(self.gpu, source, params, counts)
    }
}
