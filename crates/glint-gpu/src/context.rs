//! The wgpu instance, adapter, device and queue. Any adapter will do (on machines without a
//! GPU, Mesa's software Vulkan, llvmpipe); with none, the error says what to install.

use crate::{Error, Result};

/// A device and its queue.
pub struct Gpu {
    /// The wgpu instance.
    pub instance: wgpu::Instance,
    /// The adapter the device was opened on.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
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

    /// A device on `instance` able to present to `surface` when given.
    pub fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu> {
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: surface,
            ..Default::default()
        }))
        .map_err(|e| Error::Invalid(format!("{NO_ADAPTER} ({e})")))?;
        let limits = wgpu::Limits {
            max_texture_dimension_2d: adapter.limits().max_texture_dimension_2d.min(16384),
            max_storage_buffer_binding_size: adapter.limits().max_storage_buffer_binding_size,
            max_buffer_size: adapter.limits().max_buffer_size,
            ..wgpu::Limits::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("glint"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            ..Default::default()
        }))
        .map_err(|e| Error::Invalid(format!("cannot open the GPU device: {e}")))?;
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
        })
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
        rx.recv()
            .map_err(|_| Error::Invalid("GPU readback lost".into()))?
            .map_err(|e| Error::Invalid(format!("GPU readback failed: {e}")))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| Error::Invalid(format!("GPU readback failed: {e:?}")))?;
        let out = data.to_vec();
        drop(data);
        staging.unmap();
        Ok(out)
    }

    /// Blocks until all submitted work is done.
    pub fn wait(&self) {
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }
}
