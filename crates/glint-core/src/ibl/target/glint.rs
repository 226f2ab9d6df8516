//! `--target glint`: glint's own bundle — specular.ktx2 (the bake's model, linear ladder),
//! irradiance.ktx2 (E), dfg.ktx2 and dfg.exr, sh.json, optional EXR previews, bake.json
//! (docs/cli.md lists every file and field).

use crate::encode::ktx2::{encode_ktx2, Ktx2Texture, TexelFormat};
use crate::encode::{encode, ImageFormat};
use crate::envmap::{EnvMap, Layout};
use crate::ibl::bundle::{
    dfg_image, finish_bundle, json_bytes, metadata, write_files, BakeJsonExtras, Bundle, FileSink,
    SourceInfo, WriteSettings, BUNDLE_SH_ORDER, DFG_LAYOUT,
};
use crate::sh::json::{ShJson, BASIS, FRAME};
use crate::{Error, Result};
use web_time::Instant;

pub(super) fn write(
    out_files: &mut dyn FileSink,
    bundle: &mut Bundle,
    source: &SourceInfo,
    out: WriteSettings,
    started: Instant,
) -> Result<Vec<&'static str>> {
    let t = Instant::now();
    let model_name = bundle.settings.model.name();
    let ladder = bundle.settings.target.ladder();
    let rough_json = serde_json::to_string(&bundle.roughness)
        .map_err(|e| Error::Invalid(format!("JSON encoding failed: {e}")))?;
    let files: Vec<(&'static str, Vec<u8>)> = vec![
        (
            "specular.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: out.format,
                levels: &bundle.specular.levels,
                metadata: metadata(vec![
                    ("glint.roughness".into(), rough_json),
                    ("glint.model".into(), model_name.into()),
                    (
                        "glint.roughness_mapping".into(),
                        ladder.description().into(),
                    ),
                ]),
            })?,
        ),
        (
            "irradiance.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: out.format,
                levels: std::slice::from_ref(&bundle.irradiance),
                metadata: metadata(vec![(
                    "glint.content".into(),
                    "irradiance E(n) from order-2 SH, negative clamped to 0".into(),
                )]),
            })?,
        ),
        (
            "dfg.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: TexelFormat::Rgba32f,
                levels: &[vec![dfg_image(&bundle.dfg)]],
                metadata: metadata(vec![
                    ("glint.model".into(), model_name.into()),
                    ("glint.dfg_layout".into(), DFG_LAYOUT.into()),
                ]),
            })?,
        ),
        (
            "dfg.exr",
            encode(&dfg_image(&bundle.dfg), ImageFormat::Exr)?,
        ),
    ];
    let mut names = write_files(out_files, &files)?;
    let sh_json = ShJson {
        input: source.input.clone(),
        layout: source.layout.name(),
        width: source.width,
        height: source.height,
        order: BUNDLE_SH_ORDER,
        basis: BASIS,
        frame: FRAME,
        kind: "radiance",
        window: "none",
        coefficients: bundle.sh.coeffs.clone(),
        invalid_texels: source.invalid_texels,
        report: Some(bundle.sh_report.clone()),
        lights: None,
        report_without_extraction: None,
        chosen: None,
    };
    out_files.put("sh.json", &json_bytes(&sh_json)?)?;
    names.push("sh.json");
    if out.previews {
        for (k, level) in bundle.specular.levels.iter().enumerate() {
            let cube = EnvMap::cube(level.clone(), Layout::CrossHorizontal)?;
            let img = &cube.to_files()[0].1;
            out_files.put(
                &format!("preview_specular_{k}.exr"),
                &encode(img, ImageFormat::Exr)?,
            )?;
        }
        let cube = EnvMap::cube(bundle.irradiance.clone(), Layout::CrossHorizontal)?;
        out_files.put(
            "preview_irradiance.exr",
            &encode(&cube.to_files()[0].1, ImageFormat::Exr)?,
        )?;
        names.push("preview_*.exr");
    }
    let extras = BakeJsonExtras {
        format: out.format.name(),
        diffuse: Some("irradiance.ktx2: irradiance E(n), W/m² per unit radiance of the map"),
        dfg_layout: Some(DFG_LAYOUT),
    };
    finish_bundle(out_files, bundle, source, extras, names, (t, started))
}
