//! `glint compare`: two EXR images compared (bias, relative errors, RMSE, PSNR, z-scores),
//! with an optional heat map of the relative error.

use crate::cli::validate::percent;
use anyhow::Result;
use clap::Args;
use glint_trace::compare::{compare, mask_from_normals, Stats};
use glint_trace::exrio::read_channels;
use std::path::PathBuf;

/// Arguments of `glint compare`.
#[derive(Args)]
pub struct CompareArgs {
    /// The image to check.
    pub a: PathBuf,
    /// The reference.
    pub b: PathBuf,
    /// Compare only object pixels (|N| > 0.5 in the reference's N channels).
    #[arg(long)]
    pub mask_from_normals: bool,
    /// Write a PNG heat map of the relative error (0 black … ≥ 10% white).
    #[arg(long)]
    pub heatmap: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: CompareArgs) -> Result<()> {
    let ia = read_channels(&a.a)?;
    let ib = read_channels(&a.b)?;
    let mask = if a.mask_from_normals {
        Some(mask_from_normals(&ib).ok_or_else(|| {
            anyhow::anyhow!("{}: no N.X, N.Y, N.Z channels for the mask", a.b.display())
        })?)
    } else {
        None
    };
    let st = compare(&ia, &ib, mask.as_deref())?;
    if let Some(h) = &a.heatmap {
        let err = glint_trace::compare::relative_error_map(&ia, &ib, mask.as_deref());
        let mut png = Vec::new();
        let pixels = glint_trace::compare::heat_map_rgb8(&err, 0.1);
        image_png(&mut png, ia.width as u32, ia.height as u32, &pixels)?;
        glint_core::encode::write_atomic(h, &png)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&st)?);
    } else {
        print_stats(&st);
    }
    Ok(())
}

fn image_png(out: &mut Vec<u8>, w: u32, h: u32, rgb: &[u8]) -> Result<()> {
    glint_core::encode::encode_png_rgb8(out, w, h, rgb)?;
    Ok(())
}

fn print_stats(s: &Stats) {
    println!(
        "pixels {}  bias {:+.3}% (SE {})  mean rel err {:.3}% (reference noise {})  p95 {:.3}%  RMSE {:.4e}  PSNR {:.2} dB  z mean {}  z std {}  block L1 {:.3}%  fidelity {:.2} dB",
        s.pixels,
        100.0 * s.bias,
        percent(s.bias_se),
        100.0 * s.mean_rel_err,
        percent(s.ref_noise_rel),
        100.0 * s.p95_rel_err,
        s.rmse,
        s.psnr,
        s.z_mean.map(|v| format!("{v:+.3}")).unwrap_or("-".into()),
        s.z_std.map(|v| format!("{v:.3}")).unwrap_or("-".into()),
        100.0 * s.block_l1,
        s.fidelity_db
    );
}
