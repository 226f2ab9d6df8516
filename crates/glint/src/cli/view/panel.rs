//! The viewer's egui panel: adapter and frame time, scene and map choice, view settings,
//! lights and the selected object's material.

use super::loader::with_env;
use super::Running;
use crate::cli::render::SceneArgs;
use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::{Material, Scattering};
use glint_gpu::{Specular, Tonemap};
use std::path::PathBuf;

/// Metal presets (F0, linear sRGB; Hoffman, "Physics and math of shading", 2013).
const METALS: [(&str, [f64; 3]); 6] = [
    ("silver", [0.95, 0.93, 0.88]),
    ("gold", [1.0, 0.78, 0.34]),
    ("copper", [0.95, 0.64, 0.54]),
    ("aluminium", [0.91, 0.92, 0.92]),
    ("iron", [0.56, 0.57, 0.58]),
    ("dielectric 4%", [0.04, 0.04, 0.04]),
];

impl Running {
    /// Lays out the panel; returns (materials changed, scene to load).
    pub(super) fn ui(&mut self, ui: &mut egui::Ui) -> (bool, Option<SceneArgs>) {
        let mut materials_changed = false;
        let mut reload = None;
        let panel = egui::Panel::left("glint")
            .default_size(260.0)
            .show(ui, |ui| {
                self.status_ui(ui);
                ui.separator();
                reload = self.scene_ui(ui);
                ui.separator();
                self.view_ui(ui);
                if let Some(a) = self.lights_and_prt_ui(ui) {
                    reload = Some(a);
                }
                ui.separator();
                let n = self.prepared.scene.objects.len();
                if n > 0 {
                    self.selected = self.selected.min(n - 1);
                    object_choice(ui, &self.prepared.scene.objects, &mut self.selected);
                    let o = &mut self.prepared.scene.objects[self.selected];
                    materials_changed |= match &mut o.gltf {
                        Some(g) => {
                            let changed = gltf_material_ui(ui, g);
                            if changed {
                                o.material = g.factors();
                            }
                            changed
                        }
                        None => material_ui(ui, &mut o.material),
                    };
                }
            });
        let ppp = ui.ctx().pixels_per_point();
        self.panel_px = (panel.response.rect.right() * ppp).round().max(0.0) as u32;
        (materials_changed, reload)
    }

    /// Adapter, frame time, the bake in progress and the last message.
    fn status_ui(&self, ui: &mut egui::Ui) {
        let ms: f64 = if self.frame_ms.is_empty() {
            0.0
        } else {
            self.frame_ms.iter().sum::<f64>() / self.frame_ms.len() as f64
        };
        ui.heading("glint");
        let (adapter, backend) = self.gpu.describe();
        ui.label(format!("{adapter} ({backend})"));
        ui.label(format!(
            "{ms:.2} ms/frame  {:.1} FPS",
            if ms > 0.0 { 1000.0 / ms } else { 0.0 }
        ));
        let d = self.resolution.divisor();
        if d > 1 {
            ui.label(format!("moving: drawn at 1/{d} resolution"));
        }
        if let Some((_, label)) = &self.pending {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!("baking: {label}"));
            });
        }
        ui.label(&self.message);
    }

    /// Scene and environment-map choice; the scene to load if one was picked.
    fn scene_ui(&mut self, ui: &mut egui::Ui) -> Option<SceneArgs> {
        let mut reload = None;
        ui.label("Scene");
        let mut scene = self.args.source.scene.clone();
        egui::ComboBox::from_id_salt("scene")
            .selected_text(&scene)
            .show_ui(ui, |ui| {
                for s in glint_scene::builtin::BUILTIN_SCENES {
                    ui.selectable_value(&mut scene, s.to_string(), s);
                }
            });
        if scene != self.args.source.scene && self.pending.is_none() {
            let mut a = self.args.clone();
            a.source.scene = scene.clone();
            a.source.cases = None;
            a.source.case = None;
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
        reload
    }

    /// Environment rotation, exposure, tone mapper, shading terms, ambient.
    fn view_ui(&mut self, ui: &mut egui::Ui) {
        let v = &mut self.prepared.view;
        ui.add(egui::Slider::new(&mut v.env_rotation_deg, -180.0..=180.0).text("env rotation °"));
        ui.add(egui::Slider::new(&mut v.settings.exposure_ev, -6.0..=6.0).text("exposure EV"));
        egui::ComboBox::from_id_salt("tonemap")
            .selected_text(v.settings.tonemap.name())
            .show_ui(ui, |ui| {
                for t in [Tonemap::Aces, Tonemap::Neutral, Tonemap::None] {
                    ui.selectable_value(&mut v.settings.tonemap, t, t.name());
                }
            });
        ui.checkbox(&mut v.settings.diffuse, "diffuse");
        ui.checkbox(&mut v.settings.skybox, "skybox");
        let mut multiple = v.settings.scattering == Scattering::Multiple;
        ui.checkbox(&mut multiple, "multiple scattering (energy compensation)");
        v.settings.scattering = if multiple {
            Scattering::Multiple
        } else {
            Scattering::Single
        };
        ui.checkbox(
            &mut v.settings.specular_aa,
            "specular antialiasing (meshes)",
        );
        let names = ["off", "split sum", "FIS"];
        let mut mode = match v.settings.specular {
            Specular::Off => 0,
            Specular::SplitSum => 1,
            Specular::Fis(_) => 2,
        };
        egui::ComboBox::from_id_salt("specular")
            .selected_text(format!("specular: {}", names[mode]))
            .show_ui(ui, |ui| {
                for (k, name) in names.iter().enumerate() {
                    ui.selectable_value(&mut mode, k, *name);
                }
            });
        v.settings.specular = match mode {
            0 => Specular::Off,
            1 => Specular::SplitSum,
            _ => {
                let mut k = match v.settings.specular {
                    Specular::Fis(k) => k,
                    _ => crate::cli::args::DEFAULT_FIS_SAMPLES,
                };
                ui.add(egui::Slider::new(&mut k, 1..=64).text("FIS samples"));
                Specular::Fis(k)
            }
        };
        // The quality mode for stills (docs/realtime.md, "Per-sample shading",
        // "Supersampling"); the renderer shades per pixel where the adapter cannot.
        ui.checkbox(
            &mut v.settings.sample_shading,
            "meshes shaded per MSAA sample",
        );
        ui.add(
            egui::Slider::new(
                &mut v.settings.supersample,
                1..=glint_gpu::frame::MAX_SUPERSAMPLE,
            )
            .text("supersample (K² cost)"),
        );
        ui.add(egui::Slider::new(&mut v.ambient[0], 0.0..=2.0).text("ambient I_a"));
        v.ambient = [v.ambient[0]; 3];
    }

    /// The paper's point light (on a sphere around the orbit target) and PRT; the scene
    /// to reload when a PRT bake is asked for.
    fn lights_and_prt_ui(&mut self, ui: &mut egui::Ui) -> Option<SceneArgs> {
        let l = &mut self.light;
        ui.checkbox(&mut l.on, "point light (1/r²)");
        if l.on {
            ui.add(egui::Slider::new(&mut l.intensity, 0.0..=200.0).text("I (W/sr)"));
            ui.add(egui::Slider::new(&mut l.azimuth, -180.0..=180.0).text("azimuth °"));
            ui.add(egui::Slider::new(&mut l.elevation, -10.0..=89.0).text("elevation °"));
            ui.add(egui::Slider::new(&mut l.distance, 0.5..=20.0).text("distance"));
        }
        let has_prt = self.prepared.transfers.iter().any(|t| t.is_some());
        let v = &mut self.prepared.view;
        ui.add_enabled_ui(has_prt, |ui| {
            ui.checkbox(&mut v.settings.prt, "PRT shadows (else SH)")
        });
        if !has_prt && self.pending.is_none() && ui.button("bake PRT shadows").clicked() {
            let mut a = self.args.clone();
            a.no_prt = false;
            return Some(a);
        }
        // The map's extracted lights (docs/realtime.md): on/off, shadows, the list.
        if let Some((lights, fraction)) = &self.prepared.extraction {
            let v = &mut self.prepared.view;
            let mut on = !v.distant_lights.is_empty();
            let label = format!(
                "extracted lights ({}, {:.0}% of the map's power)",
                lights.len(),
                100.0 * fraction
            );
            if ui.checkbox(&mut on, label).changed() {
                v.distant_lights = if on { lights.clone() } else { vec![] };
            }
            ui.add_enabled_ui(on, |ui| {
                ui.checkbox(&mut v.settings.shadows, "shadow maps (PCSS)")
            });
            for (i, l) in lights.iter().enumerate() {
                let w = l.rotated_y(v.env_rotation_deg);
                let d = w.direction;
                let e = w.irradiance();
                ui.label(format!(
                    "#{i}: elevation {:.1}°, azimuth {:.1}°, radius {:.2}°, E = ({:.3}, {:.3}, {:.3}); reflections: {}",
                    d[1].clamp(-1.0, 1.0).asin().to_degrees(),
                    d[0].atan2(-d[2]).to_degrees(),
                    l.angular_radius.to_degrees(),
                    e[0],
                    e[1],
                    e[2],
                    l.specular_reason()
                ));
            }
        } else if self.args.extract_lights == "off"
            && self.pending.is_none()
            && ui.button("extract lights (sun, lamps)").clicked()
        {
            let mut a = self.args.clone();
            a.extract_lights = "auto".into();
            return Some(a);
        }
        None
    }
}

/// Material controls; true when something changed.
/// A name for object `i`: its glTF material's, else its shape and material kind.
fn object_label(i: usize, o: &glint_scene::Object) -> String {
    let what = match (&o.gltf, &o.shape) {
        (Some(g), _) => g.name.clone(),
        (None, glint_scene::Shape::Sphere(_)) => "sphere".into(),
        (None, glint_scene::Shape::Mesh { .. }) => "mesh".into(),
    };
    format!("{i}: {what}")
}

/// The object (and so the material) the panel edits, chosen by name from the scene's.
fn object_choice(ui: &mut egui::Ui, objects: &[glint_scene::Object], selected: &mut usize) {
    egui::ComboBox::from_label("object")
        .selected_text(object_label(*selected, &objects[*selected]))
        .show_ui(ui, |ui| {
            for (i, o) in objects.iter().enumerate() {
                ui.selectable_value(selected, i, object_label(i, o));
            }
        });
}

/// A glTF material's factors (its textures stay): base colour, metallic, roughness,
/// emissive, normal scale, occlusion strength, alpha cutoff; the textures it binds listed.
fn gltf_material_ui(
    ui: &mut egui::Ui,
    g: &mut std::sync::Arc<glint_scene::material::GltfMaterial>,
) -> bool {
    use glint_scene::material::AlphaMode;
    let mut m = (**g).clone();
    ui.label(format!("glTF material \"{}\"", m.name));
    let mut base = m.base_color_factor;
    ui.horizontal(|ui| {
        ui.color_edit_button_rgba_unmultiplied(&mut base);
        ui.label("base colour factor");
    });
    m.base_color_factor = base;
    ui.add(egui::Slider::new(&mut m.metallic_factor, 0.0..=1.0).text("metallic factor"));
    ui.add(egui::Slider::new(&mut m.roughness_factor, 0.0..=1.0).text("roughness factor"));
    let mut e = m.emissive_factor;
    ui.horizontal(|ui| {
        ui.color_edit_button_rgb(&mut e);
        ui.label("emissive factor");
    });
    m.emissive_factor = e;
    if m.normal_texture.is_some() {
        ui.add(egui::Slider::new(&mut m.normal_scale, 0.0..=2.0).text("normal scale"));
    }
    if m.occlusion_texture.is_some() {
        ui.add(egui::Slider::new(&mut m.occlusion_strength, 0.0..=1.0).text("occlusion strength"));
    }
    if let AlphaMode::Mask { cutoff } = &mut m.alpha_mode {
        ui.add(egui::Slider::new(cutoff, 0.0..=1.0).text("alpha cutoff"));
    }
    let textures: Vec<String> = m
        .textures()
        .map(|(slot, t)| format!("{slot}: {}×{}", t.texture.width, t.texture.height))
        .collect();
    if !textures.is_empty() {
        ui.label(textures.join("\n"));
    }
    let changed = m.base_color_factor != g.base_color_factor
        || m.metallic_factor != g.metallic_factor
        || m.roughness_factor != g.roughness_factor
        || m.emissive_factor != g.emissive_factor
        || m.normal_scale != g.normal_scale
        || m.occlusion_strength != g.occlusion_strength
        || m.alpha_mode != g.alpha_mode;
    if changed {
        *g = std::sync::Arc::new(m);
    }
    changed
}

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
        Material::Gltf {
            base_color,
            metallic,
            roughness,
        } => {
            ui.label("glTF metallic-roughness (factors)");
            color(ui, "base colour", base_color);
            ui.add(egui::Slider::new(metallic, 0.0..=1.0).text("metallic"));
            ui.add(egui::Slider::new(roughness, 0.0..=1.0).text("roughness"));
        }
    }
    *m != before
}
