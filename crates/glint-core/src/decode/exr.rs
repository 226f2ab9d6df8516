//! OpenEXR decoding with the `exr` crate: the first valid layer at its largest
//! resolution; channels R, G, B (A ignored) or a single Y, in half, float or uint.
//! Every compression the crate decodes is accepted (none, RLE, ZIP, ZIPS, PIZ, PXR24,
//! B44, B44A, DWAA, DWAB); for any other the error names it.

use super::check_size;
use crate::{Error, Result, RgbImage};
use exr::prelude::*;
use std::path::Path;

pub(super) fn decode(path: &Path, bytes: &[u8]) -> Result<RgbImage> {
    // Read the header alone first: check channels and size before decoding pixels.
    let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false)
        .map_err(|e| Error::decode(path, format!("invalid OpenEXR header: {e}")))?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| Error::decode(path, "OpenEXR file has no layer"))?;
    if header.deep {
        return Err(Error::decode(path, "deep OpenEXR data is not supported"));
    }
    let size = header.layer_size;
    check_size(path, size.0 as u64, size.1 as u64)?;
    let names: Vec<String> = header
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    let has = |n: &str| names.iter().any(|c| c == n);
    let rgb = has("R") && has("G") && has("B");
    if !rgb && !has("Y") {
        return Err(Error::decode(
            path,
            format!(
                "OpenEXR file has no R,G,B or Y channels (channels: {})",
                names.join(",")
            ),
        ));
    }
    let compression = header.compression;

    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(|e| match e {
            exr::error::Error::NotSupported(msg) => Error::decode(
                path,
                format!("OpenEXR compression {compression:?} not supported: {msg}"),
            ),
            other => Error::decode(
                path,
                format!("cannot decode OpenEXR ({compression:?} compression): {other}"),
            ),
        })?;
    let layer = &image.layer_data;
    let (w, h) = (layer.size.0, layer.size.1);
    let channel = |name: &str| -> Option<Vec<f32>> {
        layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .map(|c| c.sample_data.values_as_f32().collect())
    };
    let mut img = RgbImage::new(w, h);
    if rgb {
        let (r, g, b) = (
            channel("R").unwrap_or_default(),
            channel("G").unwrap_or_default(),
            channel("B").unwrap_or_default(),
        );
        if r.len() != w * h || g.len() != w * h || b.len() != w * h {
            return Err(Error::decode(
                path,
                "OpenEXR channel is subsampled or has the wrong size",
            ));
        }
        for (i, p) in img.pixels.iter_mut().enumerate() {
            *p = [r[i], g[i], b[i]];
        }
    } else {
        let y = channel("Y").unwrap_or_default();
        if y.len() != w * h {
            return Err(Error::decode(
                path,
                "OpenEXR Y channel is subsampled or has the wrong size",
            ));
        }
        for (p, v) in img.pixels.iter_mut().zip(y) {
            *p = [v; 3];
        }
    }
    Ok(img)
}
