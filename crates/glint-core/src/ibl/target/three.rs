//! `--target three`: a three.js `LightProbe` for the map, in three.js's frame.
//!
//! Followed (three.js r187): `LightProbe.fromJSON(json)` reads `json.intensity` and
//! `this.sh.fromArray(json.sh)` (src/lights/LightProbe.js); `SphericalHarmonics3` holds
//! radiance coefficients in glint's basis and order (src/math/SphericalHarmonics3.js,
//! `getAt`, `getIrradianceAt`); a lat-long `scene.environment` is mapped by `equirectUv`
//! (u = 0.5 at +X), so the coefficients are rotated into that frame
//! ([`crate::sh::export::three_js`]). three.js builds its specular PMREM from the map
//! itself at run time, so no cube is written.

use crate::encode::write_atomic;
use crate::ibl::bundle::{json_bytes, ms, BakeJson, Bundle, SourceInfo};
use crate::sh::export::three_js;
use crate::Result;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// lightprobe.json: what `new THREE.LightProbe().fromJSON(json)` reads.
#[derive(Serialize)]
struct LightProbeJson {
    sh: Vec<f64>,
    intensity: f64,
    frame: &'static str,
}

pub(super) fn write(
    dir: &Path,
    bundle: &mut Bundle,
    source: &SourceInfo,
    started: Instant,
) -> Result<Vec<&'static str>> {
    let t = Instant::now();
    let probe = LightProbeJson {
        sh: three_js(&bundle.sh).to_vec(),
        intensity: 1.0,
        frame: "three.js world (equirectUv: u = 0.5 at +X), radiance, SphericalHarmonics3 order",
    };
    write_atomic(&dir.join("lightprobe.json"), &json_bytes(&probe)?)?;
    bundle.timings.write_ms = ms(t);
    bundle.timings.total_ms = ms(started);
    let names = vec!["lightprobe.json", "bake.json"];
    let json = BakeJson::new(bundle, source, "json", None, None, names.clone());
    write_atomic(&dir.join("bake.json"), &json_bytes(&json)?)?;
    Ok(names)
}
