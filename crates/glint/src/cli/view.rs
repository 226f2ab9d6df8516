//! `glint view`: the interactive viewer. A winit window drawn by the real-time renderer
//! (glint-gpu) with an egui panel: scene and environment choice (also by dropping a
//! .hdr/.exr/.pfm or .obj/.gltf/.glb on the window), environment rotation and exposure,
//! material parameters, toggles and a frame-time readout. Orbit camera: left-drag orbits,
//! the wheel zooms, right-drag pans. New maps and scenes are baked on a worker thread; the
//! old scene keeps drawing meanwhile, with a spinner in the panel. `--frames N
//! --screenshot F` draws N frames, writes the last one (panel included) and exits.

use crate::cli::render::SceneArgs;
use anyhow::{anyhow, Result};
use clap::Args;
use glam::DVec3;
use glint::realtime::Prepared;
use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::Material;
use glint_gpu::renderer::Renderer;
use glint_gpu::{Gpu, Tonemap};
use glint_scene::Camera;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver};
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

/// Metal presets (F0, linear sRGB; Hoffman, "Physics and math of shading", 2013).
const METALS: [(&str, [f64; 3]); 6] = [
    ("silver", [0.95, 0.93, 0.88]),
    ("gold", [1.0, 0.78, 0.34]),
    ("copper", [0.95, 0.64, 0.54]),
    ("aluminium", [0.91, 0.92, 0.92]),
    ("iron", [0.56, 0.57, 0.58]),
    ("dielectric 4%", [0.04, 0.04, 0.04]),
];

/// The viewer's point light, placed on a sphere around the orbit target.
struct LightControl {
    on: bool,
    intensity: f64,
    azimuth: f64,
    elevation: f64,
    distance: f64,
}

impl LightControl {
    fn light(&self, target: DVec3) -> Option<glint_core::brdf::shading::PointLight> {
        if !self.on {
            return None;
        }
        let (sa, ca) = self.azimuth.to_radians().sin_cos();
        let (se, ce) = self.elevation.to_radians().sin_cos();
        Some(glint_core::brdf::shading::PointLight {
            position: target + self.distance * DVec3::new(sa * ce, se, ca * ce),
            intensity: [self.intensity; 3],
        })
    }
}

/// Orbit camera around `target`.
struct Orbit {
    target: DVec3,
    yaw: f64,
    pitch: f64,
    distance: f64,
    base: Camera,
}

impl Orbit {
    /// An orbit that starts at camera `c`, turning about the point of its view axis
    /// nearest to `centre`.
    fn from_camera(c: &Camera, centre: DVec3) -> Orbit {
        let along = (centre - c.origin).dot(c.forward).max(1e-3);
        let target = c.origin + c.forward * along;
        let d = c.origin - target;
        let distance = d.length().max(1e-3);
        Orbit {
            target,
            yaw: d.x.atan2(d.z),
            pitch: (d.y / distance).clamp(-1.0, 1.0).asin(),
            distance,
            base: *c,
        }
    }

    fn camera(&self, w: usize, h: usize) -> Camera {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let origin = self.target + self.distance * DVec3::new(sy * cp, sp, cy * cp);
        Camera::look_at(origin, self.target, DVec3::Y, self.base.kind, w, h)
    }
}

struct Loaded {
    prepared: Prepared,
    label: String,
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
    let s: Vec<[f32; 4]> = p
        .scene
        .objects
        .iter()
        .map(glint_gpu::uniforms::bounding_sphere)
        .collect();
    if s.is_empty() {
        return DVec3::ZERO;
    }
    s.iter()
        .map(|b| DVec3::new(b[0] as f64, b[1] as f64, b[2] as f64))
        .sum::<DVec3>()
        / s.len() as f64
}

impl Running {
    fn new(event_loop: &ActiveEventLoop, args: &ViewArgs) -> Result<Running> {
        let attrs = Window::default_attributes()
            .with_title("glint")
            .with_inner_size(winit::dpi::PhysicalSize::new(1280u32, 720u32));
        let window = Arc::new(event_loop.create_window(attrs)?);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle(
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
        scene_args.size = Some(format!("{w}x{h}"));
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

    /// Starts loading `args` on a worker thread.
    fn load(&mut self, args: SceneArgs, label: String) {
        let (tx, rx) = channel();
        let l = label.clone();
        std::thread::spawn(move || {
            let r = prepare(&args).map(|prepared| Loaded { prepared, label: l });
            let _ = tx.send(r);
        });
        self.pending = Some((rx, label));
    }

    fn poll_pending(&mut self) {
        let Some((rx, _)) = &self.pending else { return };
        let Ok(result) = rx.try_recv() else { return };
        self.pending = None;
        let old = &self.prepared.scene;
        let carry: Option<Vec<Material>> = (old.objects.len()
            == result
                .as_ref()
                .map(|l| l.prepared.scene.objects.len())
                .unwrap_or(0)
            && result
                .as_ref()
                .is_ok_and(|l| l.prepared.scene.name == old.name))
        .then(|| old.objects.iter().map(|o| o.material.clone()).collect());
        match result.and_then(|mut l| {
            // Same scene reloaded (new map, PRT bake): keep the edited materials.
            if let Some(m) = &carry {
                for (o, m) in l.prepared.scene.objects.iter_mut().zip(m) {
                    o.material = m.clone();
                }
            }
            let r = l.prepared.renderer(&self.gpu)?;
            Ok((l, r))
        }) {
            Ok((l, r)) => {
                self.reloads_done += 1;
                let keep = self.prepared.view.clone();
                self.renderer = r;
                if l.prepared.scene.name != self.prepared.scene.name {
                    self.orbit =
                        Orbit::from_camera(&l.prepared.scene.camera, centre_of(&l.prepared));
                    self.selected = 0;
                }
                self.prepared = l.prepared;
                // Keep the user's view settings across reloads.
                self.prepared.view.exposure_ev = keep.exposure_ev;
                self.prepared.view.tonemap = keep.tonemap;
                self.prepared.view.specular = keep.specular;
                self.prepared.view.skybox = keep.skybox;
                self.prepared.view.diffuse = keep.diffuse;
                self.message = l.label;
            }
            Err(e) => self.message = format!("error: {e}"),
        }
    }

    fn dropped(&mut self, path: PathBuf) {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let mut args = self.args.clone();
        match ext.as_str() {
            "hdr" | "exr" | "pfm" => {
                args = with_env(args, path.clone());
            }
            "json" => args.scene = path.to_string_lossy().into_owned(),
            "obj" | "gltf" | "glb" => args.scene = path.to_string_lossy().into_owned(),
            _ => {
                self.message = format!(
                    "{}: not a map (.hdr .exr .pfm) or mesh (.obj .gltf .glb)",
                    path.display()
                );
                return;
            }
        }
        self.args = args.clone();
        self.load(args, format!("loaded {}", path.display()));
    }

    fn ui(&mut self, ui: &mut egui::Ui) -> (bool, Option<SceneArgs>) {
        let mut materials_changed = false;
        let mut reload = None;
        let ms: f64 = if self.frame_ms.is_empty() {
            0.0
        } else {
            self.frame_ms.iter().sum::<f64>() / self.frame_ms.len() as f64
        };
        let panel = egui::Panel::left("glint")
            .default_size(260.0)
            .show(ui, |ui| {
                ui.heading("glint");
                let (adapter, backend) = self.gpu.describe();
                ui.label(format!("{adapter} ({backend})"));
                ui.label(format!(
                    "{ms:.2} ms/frame  {:.1} FPS",
                    if ms > 0.0 { 1000.0 / ms } else { 0.0 }
                ));
                if let Some((_, label)) = &self.pending {
                    ui.horizontal(|ui| {
                        ui.spinner();
                        ui.label(format!("baking: {label}"));
                    });
                }
                ui.label(&self.message);
                ui.separator();
                ui.label("Scene");
                let mut scene = self.args.scene.clone();
                egui::ComboBox::from_id_salt("scene")
                    .selected_text(&scene)
                    .show_ui(ui, |ui| {
                        for s in glint_scene::builtin::BUILTIN_SCENES {
                            ui.selectable_value(&mut scene, s.to_string(), s);
                        }
                    });
                if scene != self.args.scene && self.pending.is_none() {
                    let mut a = self.args.clone();
                    a.scene = scene.clone();
                    a.cases = None;
                    a.case = None;
                    reload = Some(a);
                }
                ui.label("Environment map");
                let current = PathBuf::from(self.env_text.trim());
                let mut pick = None;
                egui::ComboBox::from_id_salt("maps")
                    .selected_text(
                        current
                            .file_name()
                            .map(|n| n.to_string_lossy().into_owned())
                            .unwrap_or_default(),
                    )
                    .show_ui(ui, |ui| {
                        for m in &self.maps {
                            let name = m.file_name().unwrap_or_default().to_string_lossy();
                            if ui.selectable_label(*m == current, name).clicked() {
                                pick = Some(m.clone());
                            }
                        }
                    });
                if let Some(m) = pick {
                    self.env_text = m.display().to_string();
                    if self.pending.is_none() {
                        reload = Some(with_env(self.args.clone(), m));
                    }
                }
                ui.horizontal(|ui| {
                    ui.text_edit_singleline(&mut self.env_text);
                    if ui.button("load").clicked() && self.pending.is_none() {
                        let m = PathBuf::from(self.env_text.trim());
                        reload = Some(with_env(self.args.clone(), m));
                    }
                });
                ui.label("Or drop a .hdr/.exr map or an .obj/.glb mesh on the window.");
                ui.separator();
                let v = &mut self.prepared.view;
                ui.add(
                    egui::Slider::new(&mut v.env_rotation_deg, -180.0..=180.0)
                        .text("env rotation °"),
                );
                ui.add(egui::Slider::new(&mut v.exposure_ev, -6.0..=6.0).text("exposure EV"));
                egui::ComboBox::from_id_salt("tonemap")
                    .selected_text(v.tonemap.name())
                    .show_ui(ui, |ui| {
                        for t in [Tonemap::Aces, Tonemap::Neutral, Tonemap::None] {
                            ui.selectable_value(&mut v.tonemap, t, t.name());
                        }
                    });
                ui.checkbox(&mut v.diffuse, "diffuse");
                ui.checkbox(&mut v.specular, "specular");
                ui.checkbox(&mut v.skybox, "skybox");
                ui.checkbox(&mut v.multiscatter, "multiple-scattering compensation");
                ui.add(egui::Slider::new(&mut v.ambient[0], 0.0..=2.0).text("ambient I_a"));
                v.ambient = [v.ambient[0]; 3];
                // The paper's point light: on a sphere around the orbit target.
                let l = &mut self.light;
                ui.checkbox(&mut l.on, "point light (1/r²)");
                if l.on {
                    ui.add(egui::Slider::new(&mut l.intensity, 0.0..=200.0).text("I (W/sr)"));
                    ui.add(egui::Slider::new(&mut l.azimuth, -180.0..=180.0).text("azimuth °"));
                    ui.add(egui::Slider::new(&mut l.elevation, -10.0..=89.0).text("elevation °"));
                    ui.add(egui::Slider::new(&mut l.distance, 0.5..=20.0).text("distance"));
                }
                let has_prt = self.prepared.transfers.iter().any(|t| t.is_some());
                ui.add_enabled_ui(has_prt, |ui| {
                    ui.checkbox(&mut v.prt, "PRT shadows (else SH)")
                });
                if !has_prt && self.pending.is_none() && ui.button("bake PRT shadows").clicked() {
                    let mut a = self.args.clone();
                    a.prt = true;
                    reload = Some(a);
                }
                ui.separator();
                let n = self.prepared.scene.objects.len();
                if n > 0 {
                    ui.add(egui::Slider::new(&mut self.selected, 0..=n - 1).text("object"));
                    let m = &mut self.prepared.scene.objects[self.selected.min(n - 1)].material;
                    materials_changed |= material_ui(ui, m);
                }
            });
        let ppp = ui.ctx().pixels_per_point();
        self.panel_px = (panel.response.rect.right() * ppp).round().max(0.0) as u32;
        (materials_changed, reload)
    }

    /// Draws one frame (scene and panel) to the window, or, with `shot`, to an offscreen
    /// texture of the window's format that is written to that PNG.
    fn frame(&mut self, shot: Option<&std::path::Path>) -> Result<()> {
        self.poll_pending();
        // The scene fills the window right of the panel (its width from the last frame).
        let px = self.panel_px.min(self.config.width - 1);
        let (w, h) = (
            (self.config.width - px) as usize,
            self.config.height as usize,
        );
        self.prepared.view.camera = self.orbit.camera(w, h);
        if let Some(l) = self.light.light(self.orbit.target) {
            // The panel's light replaces the command line's first light.
            let mut lights = self.args_lights.clone();
            if lights.is_empty() {
                lights.push(l);
            } else {
                lights[0] = l;
            }
            self.prepared.view.lights = lights;
        } else {
            self.prepared.view.lights = self.args_lights.clone();
        }
        let raw = self.egui_state.take_egui_input(&self.window);
        let mut changed = false;
        let mut reload = None;
        let out = self.egui_ctx.clone().run_ui(raw, |ui| {
            let (c, r) = self.ui(ui);
            changed |= c;
            if r.is_some() {
                reload = r;
            }
        });
        if changed {
            self.renderer.set_materials(&self.prepared.scene.objects);
        }
        if let Some(a) = reload {
            self.args = a.clone();
            self.load(a, "scene".into());
        }
        self.egui_state
            .handle_platform_output(&self.window, out.platform_output);
        let (frame, offscreen) = if shot.is_some() {
            let tex = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("screenshot"),
                size: wgpu::Extent3d {
                    width: self.config.width,
                    height: self.config.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: self.config.format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            (None, Some(tex))
        } else {
            match self.surface.get_current_texture() {
                wgpu::CurrentSurfaceTexture::Success(f)
                | wgpu::CurrentSurfaceTexture::Suboptimal(f) => (Some(f), None),
                _ => {
                    self.surface.configure(&self.gpu.device, &self.config);
                    return Ok(());
                }
            }
        };
        let target = match (&frame, &offscreen) {
            (Some(f), _) => f.texture.create_view(&Default::default()),
            (_, Some(t)) => t.create_view(&Default::default()),
            _ => unreachable!(),
        };
        let mut enc = self.gpu.device.create_command_encoder(&Default::default());
        self.renderer.encode(
            &mut enc,
            &self.prepared.view,
            Some(glint_gpu::renderer::Output {
                view: &target,
                format: self.config.format,
                offset: [self.panel_px.min(self.config.width - 1), 0],
            }),
        );
        let ppp = self.window.scale_factor() as f32;
        let jobs = self.egui_ctx.tessellate(out.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point: ppp,
        };
        for (id, deltas) in &out.textures_delta.set {
            for delta in deltas.iter() {
                self.egui_renderer
                    .update_texture(&self.gpu.device, &self.gpu.queue, *id, delta);
            }
        }
        let extra = self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            &mut enc,
            &jobs,
            &screen,
        );
        {
            let pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.egui_renderer
                .render(&mut pass.forget_lifetime(), &jobs, &screen);
        }
        for id in &out.textures_delta.free {
            self.egui_renderer.free_texture(id);
        }
        self.gpu
            .queue
            .submit(extra.into_iter().chain([enc.finish()]));
        if let Some(f) = frame {
            self.gpu.queue.present(f);
        }
        if let (Some(tex), Some(path)) = (&offscreen, shot) {
            let bytes = glint_gpu::renderer::read_texture(&self.gpu, tex, 4)?;
            let bgra = matches!(
                self.config.format,
                wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
            );
            let rgb: Vec<u8> = bytes
                .chunks_exact(4)
                .flat_map(|p| {
                    if bgra {
                        [p[2], p[1], p[0]]
                    } else {
                        [p[0], p[1], p[2]]
                    }
                })
                .collect();
            let mut png = vec![];
            glint_core::encode::encode_png_rgb8(
                &mut png,
                self.config.width,
                self.config.height,
                &rgb,
            )?;
            glint_core::encode::write_atomic(path, &png)?;
        }
        let now = Instant::now();
        self.frame_ms
            .push_back((now - self.last).as_secs_f64() * 1e3);
        if self.frame_ms.len() > 60 {
            self.frame_ms.pop_front();
        }
        self.last = now;
        self.frames += 1;
        if self.pending.is_some() {
            self.frames_while_baking += 1;
        }
        Ok(())
    }
}

/// Loads and prepares the scene `args` describe (environment baked on the CPU).
fn prepare(args: &SceneArgs) -> Result<Prepared> {
    let (request, settings) = args.settings()?;
    Ok(glint::realtime::prepare(&request, &settings, None)?)
}

/// `args` under another map. Built-in and mesh scenes keep their scene; a scene file names
/// its own map, so it gives way to the default built-in scene.
fn with_env(mut args: SceneArgs, map: PathBuf) -> SceneArgs {
    args.env = Some(map);
    if !glint_scene::SceneSource::from_name(&args.scene).takes_environment() {
        args.scene = "paper".into();
    }
    args
}

/// Environment maps (.hdr, .exr, .pfm) in the current map's directory and in
/// ../shared/data/hdr when it exists, sorted, at most 200.
fn nearby_maps(a: &SceneArgs) -> Vec<PathBuf> {
    let current = a
        .env
        .clone()
        .unwrap_or_else(glint_scene::builtin::default_environment_path);
    let mut dirs = vec![current
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_default()];
    dirs.push(PathBuf::from("../shared/data/hdr"));
    let mut maps: Vec<PathBuf> = dirs
        .iter()
        .filter_map(|d| std::fs::read_dir(d).ok())
        .flat_map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())))
        .filter(|p| {
            matches!(
                p.extension()
                    .and_then(|e| e.to_str())
                    .map(|e| e.to_ascii_lowercase())
                    .as_deref(),
                Some("hdr" | "exr" | "pfm")
            )
        })
        .collect();
    maps.sort();
    maps.dedup();
    maps.truncate(200);
    maps
}

fn prepared_env_text(a: &SceneArgs) -> String {
    a.env
        .clone()
        .unwrap_or_else(glint_scene::builtin::default_environment_path)
        .display()
        .to_string()
}

/// Material controls; true when something changed.
fn material_ui(ui: &mut egui::Ui, m: &mut Material) -> bool {
    let before = m.clone();
    let color = |ui: &mut egui::Ui, label: &str, c: &mut [f64; 3]| {
        let mut f = [c[0] as f32, c[1] as f32, c[2] as f32];
        ui.horizontal(|ui| {
            ui.color_edit_button_rgb(&mut f);
            ui.label(label);
        });
        *c = [f[0] as f64, f[1] as f64, f[2] as f64];
    };
    let model_ui = |ui: &mut egui::Ui, model: &mut Distribution| {
        ui.horizontal(|ui| {
            ui.radio_value(model, Distribution::Beckmann, "Beckmann");
            ui.radio_value(model, Distribution::Ggx, "GGX");
        });
    };
    let presets = |ui: &mut egui::Ui, f0: &mut [f64; 3]| {
        ui.horizontal_wrapped(|ui| {
            for (name, v) in METALS {
                if ui.small_button(name).clicked() {
                    *f0 = v;
                }
            }
        });
    };
    match m {
        Material::Diffuse { albedo } => {
            ui.label("diffuse");
            color(ui, "albedo", albedo);
        }
        Material::CookTorrance { m: r, f0, model } => {
            ui.label("Cook–Torrance metal");
            color(ui, "F0", f0);
            presets(ui, f0);
            ui.add(egui::Slider::new(r, 0.02..=1.0).text("m"));
            model_ui(ui, model);
        }
        Material::Paper {
            kd,
            ks,
            m: r,
            f0,
            model,
        } => {
            ui.label("paper (ambient + Lambert + Cook–Torrance)");
            color(ui, "kd", kd);
            ui.add(egui::Slider::new(ks, 0.0..=1.0).text("ks"));
            color(ui, "F0", f0);
            presets(ui, f0);
            ui.add(egui::Slider::new(r, 0.02..=1.0).text("m"));
            model_ui(ui, model);
        }
        Material::Dielectric { ior } => {
            ui.label("glass");
            ui.add(egui::Slider::new(ior, 1.01..=2.5).text("IOR"));
        }
    }
    *m != before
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
                        MouseButton::Left => {
                            r.orbit.yaw -= dx * 0.01;
                            r.orbit.pitch = (r.orbit.pitch + dy * 0.01).clamp(-1.5, 1.5);
                        }
                        MouseButton::Right => {
                            let c = r.orbit.camera(1, 1);
                            let s = r.orbit.distance * 0.002;
                            r.orbit.target += (-dx * c.right + dy * c.up) * s;
                        }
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
                r.orbit.distance = (r.orbit.distance * (1.0 - 0.1 * lines)).clamp(0.05, 1e4);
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
