//! `glint convert`: resample an environment map into another layout.

use crate::cli::sh::{LayoutArg, RowsArg};
use anyhow::{bail, Result};
use clap::Args;
use glint_core::encode::save;
use glint_core::envmap::Layout;
use std::path::PathBuf;

/// Arguments of `glint convert`.
#[derive(Args)]
pub struct ConvertArgs {
    /// Input map (any layout glint reads).
    pub input: PathBuf,
    /// Output: a .hdr/.exr/.pfm file; for --layout faces a path containing {face} or a directory (faces written as .hdr).
    pub output: PathBuf,
    /// Output layout.
    #[arg(long, value_enum)]
    pub layout: LayoutArg,
    /// Output size: lat-long width (height = width/2), probe edge, or cube face edge.
    #[arg(long)]
    pub size: usize,
    /// Input layout (default: detected).
    #[arg(long, value_enum)]
    pub in_layout: Option<LayoutArg>,
    /// Lat-long row placement, for input and output.
    #[arg(long, value_enum, default_value = "centre")]
    pub latlong_rows: RowsArg,
}

pub fn run(a: ConvertArgs) -> Result<()> {
    let rows = a.latlong_rows.into();
    let loaded = crate::cli::sh::load_input(
        &a.input,
        a.in_layout,
        a.latlong_rows,
        &indicatif::ProgressBar::hidden(),
    )?;
    let layout: Layout = a.layout.into();
    let out = loaded.env.convert(layout, a.size, rows)?;
    let files = out.to_files();
    if layout == Layout::Faces {
        let pattern = a.output.to_string_lossy().to_string();
        let pattern = if pattern.contains("{face}") {
            pattern
        } else if a.output.is_dir() {
            a.output.join("{face}.hdr").to_string_lossy().to_string()
        } else {
            bail!(
                "{}: for --layout faces give a directory or a path containing {{face}}",
                a.output.display()
            );
        };
        // Check the format once before writing any face.
        glint_core::encode::ImageFormat::from_path(std::path::Path::new(
            &pattern.replace("{face}", "px"),
        ))?;
        for (name, img) in files {
            let p = PathBuf::from(pattern.replace("{face}", name.unwrap_or("face")));
            save(&img, &p)?;
        }
    } else {
        save(&files[0].1, &a.output)?;
    }
    Ok(())
}
