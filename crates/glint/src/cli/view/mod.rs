//! `glint view`: the interactive viewer. A winit window drawn by the real-time renderer
//! (glint-gpu) with an egui panel: scene and environment choice (also by dropping a
//! .hdr/.exr/.pfm or .obj/.gltf/.glb on the window), environment rotation and exposure,
//! material parameters, toggles and a frame-time readout. Orbit camera: left-drag orbits,
//! the wheel zooms, right-drag pans. New maps and scenes are baked on a worker thread; the
//! old scene keeps drawing meanwhile, with a spinner in the panel. `--frames N
//! --screenshot F` draws N frames, writes the last one (panel included) and exits.
//!
//! Modules: `orbit` (orbit camera and the panel's point light), `panel` (the egui panel),
//! `loader` (background loading and map/scene choice), `frame` (drawing one frame and the
//! screenshot readback); this file holds the window state and the event loop.

mod frame;
mod loader;
mod orbit;
mod panel;

use crate::cli::render::SceneArgs;
use anyhow::{anyhow, Result};
use clap::Args;
use glam::DVec3;
use glint::orbit::Orbit;
use glint::realtime::Prepared;
use glint_gpu::renderer::Renderer;
use glint_gpu::Gpu;
use loader::{nearby_maps, prepare, prepared_env_text, Loaded};
use orbit::LightControl;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::mpsc::Receiver;
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

/// Arguments of `glint view`.
#[derive(Args, Clone)]
pub struct ViewArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Draw this many frames, then exit (for tests and screenshots).
    #[arg(long)]
    pub frames: Option<u32>,
    /// With --frames: write the last frame (window contents, panel included) to this PNG.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Test flag: after the first frame, re-bake the scene in the background and keep
    /// drawing until it is swapped in (prints the frames drawn meanwhile).
    #[arg(long, hide = true)]
    pub reload_test: bool,
}

struct Running {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    gpu: Gpu,
    renderer: Renderer,
    prepared: Prepared,
    orbit: Orbit,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    pending: Option<(Receiver<Result<Loaded>>, String)>,
    message: String,
    frame_ms: VecDeque<f64>,
    /// The drawing resolution while the camera moves (a drag): glint::interactive.
    resolution: glint::interactive::DynamicResolution,
    /// Whether the last frame was drawn while moving, and its shown size.
    last_moving: bool,
    shown: [u32; 2],
    last: Instant,
    drag: Option<(MouseButton, (f64, f64))>,
    cursor: (f64, f64),
    selected: usize,
    frames: u32,
    args: SceneArgs,
    env_text: String,
    /// Maps offered in the panel: those beside the current one and in ../shared/data/hdr.
    maps: Vec<PathBuf>,
    light: LightControl,
    /// Point lights given on the command line.
    args_lights: Vec<glint_core::brdf::shading::PointLight>,
    /// Width of the panel in pixels (the scene is drawn right of it).
    panel_px: u32,
    /// Frames drawn while a bake was pending.
    frames_while_baking: u32,
    reloads_done: u32,
}

struct App {
    args: ViewArgs,
    running: Option<Running>,
    error: Option<anyhow::Error>,
}

fn centre_of(p: &Prepared) -> DVec3 {
    glint::orbit::centre_of(&p.scene.objects)
}

impl Running {
    fn new(event_loop: &ActiveEventLoop, args: &ViewArgs) -> Result<Running> {
        let attrs = Window::default_attributes()
            .with_title("glint")
            .with_inner_size(winit::dpi::PhysicalSize::new(1280u32, 720u32));
        let window = Arc::new(event_loop.create_window(attrs)?);
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance.create_surface(window.clone())?;
        let gpu = Gpu::with_instance(instance, Some(&surface))?;
        let size = window.inner_size();
        let (w, h) = (size.width.max(1), size.height.max(1));
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| anyhow!("the window surface offers no format"))?;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: w,
            height: h,
            present_mode: wgpu::PresentMode::AutoNoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let mut scene_args = args.scene.clone();
        scene_args.source.size = Some(format!("{w}x{h}"));
        scene_args.all_models = true;
        let prepared = prepare(&scene_args)?;
        let renderer = prepared.renderer(&gpu)?;
        let orbit = Orbit::from_camera(&prepared.scene.camera, centre_of(&prepared));
        let prepared_lights = prepared.view.lights.clone();
        let egui_ctx = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        Ok(Running {
            window,
            surface,
            config,
            gpu,
            renderer,
            message: format!(
                "{} under {}",
                prepared.scene.name,
                prepared.scene.environment.path.display()
            ),
            prepared,
            orbit,
            egui_ctx,
            egui_state,
            egui_renderer,
            pending: None,
            frame_ms: VecDeque::new(),
            resolution: glint::interactive::DynamicResolution::default(),
            last_moving: false,
            shown: [1, 1],
            last: Instant::now(),
            drag: None,
            cursor: (0.0, 0.0),
            selected: 0,
            frames: 0,
            env_text: prepared_env_text(&scene_args),
            maps: nearby_maps(&scene_args),
            frames_while_baking: 0,
            panel_px: 0,
            args_lights: prepared_lights.clone(),
            light: LightControl {
                on: false,
                intensity: 20.0,
                azimuth: 40.0,
                elevation: 45.0,
                distance: 4.0,
            },
            reloads_done: 0,
            args: scene_args,
        })
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match Running::new(event_loop, &self.args) {
            Ok(r) => {
                r.window.request_redraw();
                self.running = Some(r);
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(r) = self.running.as_mut() else {
            return;
        };
        let consumed = r.egui_state.on_window_event(&r.window, &event).consumed;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                r.config.width = size.width.max(1);
                r.config.height = size.height.max(1);
                r.surface.configure(&r.gpu.device, &r.config);
            }
            WindowEvent::DroppedFile(p) => r.dropped(p),
            WindowEvent::MouseInput { state, button, .. } if !consumed => {
                r.drag = (state == ElementState::Pressed).then_some((button, r.cursor));
            }
            WindowEvent::MouseInput {
                state: ElementState::Released,
                ..
            } => r.drag = None,
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x, position.y);
                if let Some((button, last)) = r.drag {
                    let (dx, dy) = (p.0 - last.0, p.1 - last.1);
                    match button {
                        MouseButton::Left => r.orbit.turn(dx, dy),
                        MouseButton::Right => r.orbit.pan(dx, dy),
                        _ => {}
                    }
                    r.drag = Some((button, p));
                }
                r.cursor = p;
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y as f64,
                    MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                };
                r.orbit.zoom(lines);
            }
            WindowEvent::RedrawRequested => {
                if self.args.reload_test && r.frames == 1 && r.pending.is_none() {
                    let a = r.args.clone();
                    r.load(a, "reload test".into());
                }
                let reloaded = !self.args.reload_test || r.reloads_done > 0;
                let last = reloaded && self.args.frames.is_some_and(|n| r.frames + 1 >= n);
                let shot = if last {
                    self.args.screenshot.as_deref()
                } else {
                    None
                };
                if let Err(e) = r.frame(shot) {
                    self.error = Some(e);
                    event_loop.exit();
                    return;
                }
                if last {
                    if self.args.reload_test {
                        eprintln!(
                            "frames drawn while baking: {}, reloads: {}",
                            r.frames_while_baking, r.reloads_done
                        );
                    }
                    event_loop.exit();
                    return;
                }
                r.window.request_redraw();
            }
            _ => {}
        }
    }
}

pub fn run(args: ViewArgs) -> Result<()> {
    if args.screenshot.is_some() && args.frames.is_none() {
        anyhow::bail!("--screenshot needs --frames N");
    }
    let event_loop = EventLoop::new()
        .map_err(|e| anyhow!("cannot open a window ({e}); is there a display? (try xvfb-run)"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App {
        args,
        running: None,
        error: None,
    };
    event_loop.run_app(&mut app)?;
    if let Some(e) = app.error {
        return Err(e);
    }
    Ok(())
}
