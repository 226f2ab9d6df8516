//! The wgpu instance, adapter, device and queue. Any adapter will do (on machines without a
//! GPU, Mesa's software Vulkan, llvmpipe); with none, the error says what to install.

use crate::{Error, Result};
use std::sync::{Arc, Mutex};

/// A device and its queue. wgpu errors (validation, out of memory, device lost) are
/// captured instead of panicking; [`Gpu::check`] turns the first one into an error.
pub struct Gpu {
    /// The wgpu instance.
    pub instance: wgpu::Instance,
    /// The adapter the device was opened on.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The first wgpu error since the last [`Gpu::check`], one line.
    errors: Arc<Mutex<Option<String>>>,
}

/// The first line of a wgpu error report, with its innermost cause (wgpu's reports span
/// several lines: the call, the resource, the cause).
fn one_line(e: &dyn std::error::Error) -> String {
    let mut msg = e.to_string();
    let mut cause = e.source();
    let mut last = None;
    while let Some(c) = cause {
        last = Some(c.to_string());
        cause = c.source();
    }
    if let Some(c) = last {
        if !msg.contains(&c) {
            msg = format!("{msg}: {c}");
        }
    }
    let msg = msg.split_whitespace().collect::<Vec<_>>().join(" ");
    // Shader compilers report every error with its candidates; the first is the cause.
    const MAX: usize = 400;
    match msg.char_indices().nth(MAX) {
        Some((i, _)) => format!("{} …", &msg[..i]),
        None => msg,
    }
}

/// The message for a machine without any adapter.
pub const NO_ADAPTER: &str = "no GPU adapter found (wgpu). On a machine without a GPU install \
Mesa's software Vulkan: apt install mesa-vulkan-drivers libvulkan1";

impl Gpu {
    /// A headless device on the first adapter wgpu finds.
    pub fn new() -> Result<Gpu> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        Self::with_instance(instance, None)
    }

    /// A device on `instance` able to present to `surface` when given (blocks until the
    /// adapter answers; in the browser, where nothing may block, use [`Gpu::request`]).
    pub fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu> {
        pollster::block_on(Self::request(instance, surface))
    }

    /// [`Gpu::with_instance`] as a future: the browser's WebGPU answers on its event loop.
    pub async fn request(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: surface,
                ..Default::default()
            })
            .await
            .map_err(|e| Error::Invalid(format!("{NO_ADAPTER} ({e})")))?;
        let limits = wgpu::Limits {
            max_texture_dimension_2d: adapter.limits().max_texture_dimension_2d.min(16384),
            max_storage_buffer_binding_size: adapter.limits().max_storage_buffer_binding_size,
            max_buffer_size: adapter.limits().max_buffer_size,
            ..wgpu::Limits::default()
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("glint"),
                required_features: wgpu::Features::empty(),
                required_limits: limits,
                ..Default::default()
            })
            .await
            .map_err(|e| Error::Gpu(format!("cannot open the GPU device: {e}")))?;
        let errors = Arc::new(Mutex::new(None::<String>));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let mut first = sink.lock().unwrap_or_else(|p| p.into_inner());
            first.get_or_insert_with(|| one_line(&e));
        }));
        let sink = errors.clone();
        device.set_device_lost_callback(move |reason, msg| {
            if reason != wgpu::DeviceLostReason::Destroyed {
                let mut first = sink.lock().unwrap_or_else(|p| p.into_inner());
                first.get_or_insert_with(|| format!("device lost ({reason:?}): {msg}"));
            }
        });
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            errors,
        })
    }

    /// The first wgpu error captured since the last call, as [`Error::Gpu`] prefixed with
    /// `what` (what glint was doing); Ok when there was none.
    pub fn check(&self, what: &str) -> Result<()> {
        let mut first = self.errors.lock().unwrap_or_else(|p| p.into_inner());
        match first.take() {
            Some(e) => Err(Error::Gpu(format!("{what}: {e}"))),
            None => Ok(()),
        }
    }

    /// Whether the adapter can shade per sample (wgpu's `MULTISAMPLED_SHADING`: sample
    /// interpolation in shaders), which [`crate::frame::FrameSettings::sample_shading`] needs.
    pub fn sample_shading_supported(&self) -> bool {
        self.adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::MULTISAMPLED_SHADING)
    }

    /// Adapter name and backend, for reports.
    pub fn describe(&self) -> (String, String) {
        let info = self.adapter.get_info();
        (info.name, format!("{:?}", info.backend).to_lowercase())
    }

    /// Maps `staging` (MAP_READ, its copy already submitted), waits, and returns its bytes.
    pub fn map_read(&self, staging: &wgpu::Buffer) -> Result<Vec<u8>> {
        let slice = staging.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.wait();
        self.check("reading back from the GPU")?;
        rx.recv()
            .map_err(|_| Error::Gpu("GPU readback lost".into()))?
            .map_err(|e| Error::Gpu(format!("GPU readback failed: {e}")))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| Error::Gpu(format!("GPU readback failed: {e:?}")))?;
        let out = data.to_vec();
        drop(data);
        staging.unmap();
        Ok(out)
    }

    /// Blocks until all submitted work is done (or the device is lost).
    pub fn wait(&self) {
        if let Err(e) = self.device.poll(wgpu::PollType::wait_indefinitely()) {
            let mut first = self.errors.lock().unwrap_or_else(|p| p.into_inner());
            first.get_or_insert_with(|| format!("waiting for the GPU: {e}"));
        }
    }
}
