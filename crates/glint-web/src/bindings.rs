//! The page's bindings (wasm32 only): the files the page provides, the bake and SH text
//! entry points, and [`Viewer`], the real-time renderer drawing into the page's canvas
//! through WebGPU. Errors reach the page as JavaScript `Error`s with glint's one-line
//! message; a panic (a bug) is written to the console before it aborts.

use crate::options::PageOptions;
use crate::session;
use glint::interactive::{reduced_size, DynamicResolution};
use glint::orbit::{centre_of, Orbit};
use glint::realtime::Prepared;
use glint_gpu::renderer::{Output, Renderer};
use glint_gpu::Gpu;
use std::path::Path;
use wasm_bindgen::prelude::*;
use web_time::Instant;

fn js(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// Panics go to the console (with their message) instead of an opaque trap.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&format!("glint panicked: {info}").into());
    }));
}

/// Holds `bytes` as the file at `path` for every later load (dropped files, the bundled
/// map; `glint_core::files`).
#[wasm_bindgen]
pub fn provide_file(path: &str, bytes: Vec<u8>) {
    glint_core::files::provide(path, bytes);
}

/// Forgets the dropped files (all under `dropped/`).
#[wasm_bindgen]
pub fn forget_dropped() {
    glint_core::files::forget_under(Path::new(crate::options::DROPPED));
}

/// `glint bake MAP --target TARGET` as a stored .zip of the bundle's files.
#[wasm_bindgen]
pub fn bake_zip(map: &str, target: &str) -> Result<Vec<u8>, JsError> {
    session::bake_zip(Path::new(map), target, &|_| {}).map_err(js)
}

/// `glint sh MAP --format three|filament`.
#[wasm_bindgen]
pub fn sh_text(map: &str, format: &str) -> Result<String, JsError> {
    session::sh_text(Path::new(map), format).map_err(js)
}

/// Decodes the map at `path` (a provided file): one line saying its size, layout and
/// invalid texels, or the decoder's error.
#[wasm_bindgen]
pub fn describe_map(path: &str) -> Result<String, JsError> {
    session::describe_map(Path::new(path)).map_err(js)
}

/// The renderer on the page's canvas.
#[wasm_bindgen]
pub struct Viewer {
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The sRGB view format the frames are drawn in (the canvas's format with the sRGB
    /// suffix: WebGPU canvases are bgra8unorm or rgba8unorm).
    view_format: wgpu::TextureFormat,
    renderer: Renderer,
    prepared: Prepared,
    orbit: Orbit,
    options: PageOptions,
    last_prepare_ms: f64,
    /// Milliseconds to open the WebGPU device.
    device_ms: f64,
    /// Milliseconds to make the last renderer (pipelines, uploads).
    renderer_ms: f64,
    /// The drawing resolution while the camera moves.
    resolution: DynamicResolution,
    /// Whether the camera is moving (the page says so: a drag or the wheel).
    moving: bool,
    /// When the last frame was drawn, and whether it was a moving one.
    last_draw: Option<(Instant, bool)>,
}

/// Whether `b` needs the scene prepared again (bakes, PRT, scene, size) rather than only
/// new frame settings.
fn needs_prepare(a: &PageOptions, b: &PageOptions) -> bool {
    let frame_only = |o: &PageOptions| PageOptions {
        specular: String::new(),
        fis_samples: 0,
        shadows: false,
        exposure_ev: 0.0,
        tonemap: String::new(),
        skybox: false,
        ..o.clone()
    };
    frame_only(a) != frame_only(b)
}

#[wasm_bindgen]
impl Viewer {
    /// Opens WebGPU on `canvas` and prepares the scene `options_json` describes
    /// ([`PageOptions`], fields left out at `glint render`'s defaults).
    pub async fn create(
        canvas: web_sys::HtmlCanvasElement,
        options_json: String,
    ) -> Result<Viewer, JsError> {
        let options = PageOptions::from_json(&options_json).map_err(js)?;
        let (width, height) = (options.width as u32, options.height as u32);
        // The bakes first: nothing of WebGPU is held while the page's thread is busy.
        let t = Instant::now();
        let prepared = session::prepare_page(&options).map_err(js)?;
        let prepare_ms = t.elapsed().as_secs_f64() * 1e3;
        canvas.set_width(width);
        canvas.set_height(height);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::BROWSER_WEBGPU,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| js(format!("cannot draw into the canvas with WebGPU: {e}")))?;
        let t = Instant::now();
        let gpu = Gpu::request(instance, Some(&surface)).await.map_err(js)?;
        let device_ms = t.elapsed().as_secs_f64() * 1e3;
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = caps
            .formats
            .first()
            .copied()
            .ok_or_else(|| js("the canvas offers no WebGPU format"))?;
        let view_format = format.add_srgb_suffix();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width,
            height,
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![view_format],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let t = Instant::now();
        let renderer = prepared.renderer(&gpu).map_err(js)?;
        let renderer_ms = t.elapsed().as_secs_f64() * 1e3;
        let orbit = Orbit::from_camera(&prepared.scene.camera, centre_of(&prepared.scene.objects));
        let mut v = Viewer {
            gpu,
            surface,
            config,
            view_format,
            renderer,
            prepared,
            orbit,
            options,
            last_prepare_ms: prepare_ms,
            device_ms,
            renderer_ms,
            resolution: DynamicResolution::default(),
            moving: false,
            last_draw: None,
        };
        v.apply_frame_settings();
        v.gpu.check("preparing the scene").map_err(js)?;
        Ok(v)
    }

    /// Applies new options: the scene is prepared again (bakes, PRT) when the scene, map,
    /// size or a bake setting changed, else only the frame settings change. On an error
    /// the current scene stays.
    pub fn set_options(&mut self, options_json: &str) -> Result<(), JsError> {
        let options = PageOptions::from_json(options_json).map_err(js)?;
        options.settings().map_err(js)?;
        if needs_prepare(&self.options, &options) {
            let t = Instant::now();
            let prepared = session::prepare_page(&options).map_err(js)?;
            let r = Instant::now();
            let renderer = prepared.renderer(&self.gpu).map_err(js)?;
            self.renderer_ms = r.elapsed().as_secs_f64() * 1e3;
            self.gpu.check("preparing the scene").map_err(js)?;
            let new_scene = options.scene != self.options.scene
                || (options.width, options.height) != (self.options.width, self.options.height);
            if new_scene {
                self.orbit =
                    Orbit::from_camera(&prepared.scene.camera, centre_of(&prepared.scene.objects));
            }
            if (options.width, options.height) != (self.options.width, self.options.height) {
                self.config.width = options.width as u32;
                self.config.height = options.height as u32;
                self.surface.configure(&self.gpu.device, &self.config);
            }
            self.prepared = prepared;
            self.renderer = renderer;
            self.last_prepare_ms = t.elapsed().as_secs_f64() * 1e3;
        }
        self.options = options;
        self.apply_frame_settings();
        Ok(())
    }

    fn apply_frame_settings(&mut self) {
        if let Ok((_, s)) = self.options.settings() {
            let f = &mut self.prepared.view.settings;
            f.specular = s.frame.specular;
            f.shadows = s.frame.shadows;
            f.exposure_ev = s.frame.exposure_ev;
            f.tonemap = s.frame.tonemap;
            f.skybox = s.frame.skybox;
        }
    }

    /// Turns the orbit camera by a drag of (dx, dy) CSS pixels.
    pub fn turn(&mut self, dx: f64, dy: f64) {
        self.orbit.turn(dx, dy);
    }

    /// Pans the orbit camera by a drag of (dx, dy) pixels.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        self.orbit.pan(dx, dy);
    }

    /// Zooms by `lines` wheel lines (positive: closer).
    pub fn zoom(&mut self, lines: f64) {
        self.orbit.zoom(lines);
    }

    /// Says whether the camera is moving: while it is, frames are drawn at a fraction of
    /// the resolution that holds 50 ms a frame (`glint::interactive`); the first frame
    /// after it stops is full resolution.
    pub fn set_moving(&mut self, moving: bool) {
        self.moving = moving;
    }

    /// The resolution divisor of the last frame (1: full).
    pub fn resolution_divisor(&self) -> u32 {
        self.resolution.divisor()
    }

    /// Draws one frame into the canvas. Returns the milliseconds since the previous frame
    /// when both were moving ones (what the page shows as the frame time), else the
    /// milliseconds spent recording and submitting this one.
    pub fn draw(&mut self) -> Result<f64, JsError> {
        let t = Instant::now();
        // The time between two moving frames drawn back to back is the frame time the
        // adapter sustains (getCurrentTexture waits for a free texture).
        let between = match self.last_draw {
            Some((last, true)) if self.moving => Some(last.elapsed().as_secs_f64() * 1e3),
            _ => None,
        };
        // Over 5 s between two moving frames: the pointer rested, not a frame's time.
        let d = self
            .resolution
            .next(self.moving, between.filter(|ms| *ms < 5000.0));
        let (w, h) = (self.config.width as usize, self.config.height as usize);
        let (rw, rh) = reduced_size(w, h, d);
        self.prepared.view.camera = self.orbit.camera(rw, rh);
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            _ => {
                self.surface.configure(&self.gpu.device, &self.config);
                return Ok(0.0);
            }
        };
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.view_format),
            ..Default::default()
        });
        let mut enc = self.gpu.device.create_command_encoder(&Default::default());
        self.renderer.encode(
            &mut enc,
            &self.prepared.view,
            Some(Output {
                view: &view,
                format: self.view_format,
                offset: [0, 0],
                display: Some([w as u32, h as u32]),
            }),
        );
        self.gpu.queue.submit([enc.finish()]);
        self.gpu.check("drawing a frame").map_err(js)?;
        self.gpu.queue.present(frame);
        self.last_draw = Some((Instant::now(), self.moving));
        Ok(between.unwrap_or_else(|| t.elapsed().as_secs_f64() * 1e3))
    }

    /// The adapter and backend, e.g. "WebGPU adapter (browserwebgpu)".
    pub fn adapter(&self) -> String {
        let (name, backend) = self.gpu.describe();
        // Browsers may keep the adapter's name to themselves.
        let name = if name.is_empty() {
            "WebGPU adapter"
        } else {
            &name
        };
        format!("{name} ({backend})")
    }

    /// Milliseconds of the start-up and the last scene preparation, as a JSON object:
    /// "device" (opening WebGPU), "prepare" (all the bakes), of it "bake" (environment)
    /// and "prt", and "renderer" (pipelines and uploads).
    pub fn timings_ms(&self) -> String {
        format!(
            r#"{{"device": {:.1}, "prepare": {:.1}, "bake": {:.1}, "prt": {:.1}, "renderer": {:.1}}}"#,
            self.device_ms,
            self.last_prepare_ms,
            self.prepared.bake_ms,
            self.prepared.prt_ms,
            self.renderer_ms
        )
    }

    /// What the scene holds, one line per item: objects, extracted lights and why each
    /// source was kept or left in the map.
    pub fn describe_scene(&self) -> String {
        let mut lines = vec![format!(
            "{}: {} object(s)",
            self.prepared.scene.name,
            self.prepared.scene.objects.len()
        )];
        if let Some((lights, share)) = &self.prepared.extraction {
            lines.push(format!(
                "{} extracted light(s), {:.1}% of the map's power",
                lights.len(),
                share * 100.0
            ));
            for (i, l) in lights.iter().enumerate() {
                lines.push(format!("light {i}: {}", l.specular_reason()));
            }
        }
        lines.join("\n")
    }
}
