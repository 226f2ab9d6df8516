//! `--target three`: a three.js `LightProbe` for the map, in three.js's frame.
//!
//! Followed (three.js r187): lightprobe.json is a three.js JSON object document, which
//! `new THREE.ObjectLoader().parse(json)` turns into a `LightProbe` (src/loaders/
//! ObjectLoader.js, `case 'LightProbe'`: `new SphericalHarmonics3().fromArray(data.sh)`,
//! `data.intensity`); `SphericalHarmonics3` holds
//! radiance coefficients in glint's basis and order (src/math/SphericalHarmonics3.js,
//! `getAt`, `getIrradianceAt`); a lat-long `scene.environment` is mapped by `equirectUv`
//! (u = 0.5 at +X), so the coefficients are rotated into that frame
//! ([`crate::sh::export::three_js`]). three.js builds its specular PMREM from the map
//! itself at run time, so no cube is written.

use crate::ibl::bundle::{finish_bundle, json_bytes, BakeJsonExtras, Bundle, FileSink, SourceInfo};
use crate::sh::export::three_js;
use crate::Result;
use serde::Serialize;
use web_time::Instant;

/// lightprobe.json: a three.js JSON object document holding one `LightProbe`.
#[derive(Serialize)]
struct LightProbeJson {
    metadata: Metadata,
    object: ProbeObject,
}

#[derive(Serialize)]
struct Metadata {
    version: f64,
    #[serde(rename = "type")]
    kind: &'static str,
    generator: &'static str,
}

#[derive(Serialize)]
struct ProbeObject {
    uuid: &'static str,
    #[serde(rename = "type")]
    kind: &'static str,
    name: &'static str,
    layers: u32,
    matrix: [f64; 16],
    up: [f64; 3],
    sh: Vec<f64>,
    intensity: f64,
    #[serde(rename = "userData")]
    user_data: UserData,
}

#[derive(Serialize)]
struct UserData {
    frame: &'static str,
}

pub(super) fn write(
    out_files: &mut dyn FileSink,
    bundle: &mut Bundle,
    source: &SourceInfo,
    started: Instant,
) -> Result<Vec<&'static str>> {
    let t = Instant::now();
    let identity = [
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ];
    let probe = LightProbeJson {
        metadata: Metadata {
            version: 4.7,
            kind: "Object",
            generator: "glint",
        },
        object: ProbeObject {
            uuid: "00000000-0000-4000-8000-000000000000",
            kind: "LightProbe",
            name: "glint environment",
            layers: 1,
            matrix: identity,
            up: [0.0, 1.0, 0.0],
            sh: three_js(&bundle.sh).to_vec(),
            intensity: 1.0,
            user_data: UserData {
                frame: "three.js world (equirectUv: u = 0.5 at +X); radiance coefficients",
            },
        },
    };
    out_files.put("lightprobe.json", &json_bytes(&probe)?)?;
    let extras = BakeJsonExtras {
        format: "json",
        diffuse: None,
        dfg_layout: None,
    };
    finish_bundle(
        out_files,
        bundle,
        source,
        extras,
        vec!["lightprobe.json"],
        (t, started),
    )
}
