//! Loading scenes and maps for the viewer: a worker thread bakes the new scene while the
//! old one keeps drawing; dropped files; the maps offered in the panel.

use super::{centre_of, Running};
use crate::cli::render::SceneArgs;
use anyhow::Result;
use glint::orbit::Orbit;
use glint::realtime::Prepared;
use glint_core::brdf::Material;
use std::path::PathBuf;
use std::sync::mpsc::channel;

/// A scene prepared on the worker thread.
pub(super) struct Loaded {
    pub prepared: Prepared,
    pub label: String,
}

impl Running {
    /// Starts loading `args` on a worker thread.
    pub(super) fn load(&mut self, args: SceneArgs, label: String) {
        let (tx, rx) = channel();
        let l = label.clone();
        std::thread::spawn(move || {
            let r = prepare(&args).map(|prepared| Loaded { prepared, label: l });
            let _ = tx.send(r);
        });
        self.pending = Some((rx, label));
    }

    pub(super) fn poll_pending(&mut self) {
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
                self.prepared.view.settings.exposure_ev = keep.settings.exposure_ev;
                self.prepared.view.settings.tonemap = keep.settings.tonemap;
                self.prepared.view.settings.specular = keep.settings.specular;
                self.prepared.view.settings.skybox = keep.settings.skybox;
                self.prepared.view.settings.diffuse = keep.settings.diffuse;
                self.message = l.label;
            }
            Err(e) => self.message = format!("error: {e}"),
        }
    }

    pub(super) fn dropped(&mut self, path: PathBuf) {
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
            "json" => args.source.scene = path.to_string_lossy().into_owned(),
            "obj" | "gltf" | "glb" => args.source.scene = path.to_string_lossy().into_owned(),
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
}

/// Loads and prepares the scene `args` describe (environment baked on the CPU).
pub(super) fn prepare(args: &SceneArgs) -> Result<Prepared> {
    let (request, settings) = args.settings()?;
    let mut settings = settings;
    // The self radiance holds for one rotation, set of lights and materials, all of which
    // the panel changes, and the occlusion without it (the albedo fill) measured worse
    // than none: the viewer draws without specular occlusion (docs/realtime.md).
    settings.frame.specular_occlusion = false;
    let p = glint::realtime::prepare(&request, &settings, None)?;
    crate::cli::print_warnings(&p.scene.warnings);
    Ok(p)
}

/// `args` under another map. Built-in and mesh scenes keep their scene; a scene file names
/// its own map, so it gives way to the default built-in scene.
pub(super) fn with_env(mut args: SceneArgs, map: PathBuf) -> SceneArgs {
    args.source.env = Some(map);
    if !glint_scene::SceneSource::from_name(&args.source.scene).takes_environment() {
        args.source.scene = "paper".into();
    }
    args
}

/// Environment maps (.hdr, .exr, .pfm) in the current map's directory and in
/// ../shared/data/hdr when it exists, sorted, at most 200.
pub(super) fn nearby_maps(a: &SceneArgs) -> Vec<PathBuf> {
    let current = a
        .source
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
        .filter(|p| glint_scene::builtin::is_environment_file(p))
        .collect();
    maps.sort();
    maps.dedup();
    maps.truncate(200);
    maps
}

pub(super) fn prepared_env_text(a: &SceneArgs) -> String {
    a.source
        .env
        .clone()
        .unwrap_or_else(glint_scene::builtin::default_environment_path)
        .display()
        .to_string()
}
