//! Multi-channel EXR images as the references store them: R, G, B, SE.R, SE.G, SE.B,
//! N.X, N.Y, N.Z (written as float32; any channel subset read by name).

use crate::integrator::Rendered;
use crate::{Error, Result};
use exr::prelude::*;
use std::collections::HashMap;
use std::path::Path;

/// Named channels of one image.
pub struct Channels {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Channels by name, row-major.
    pub data: HashMap<String, Vec<f32>>,
}

impl Channels {
    /// A channel by name.
    pub fn get(&self, name: &str) -> Option<&[f32]> {
        self.data.get(name).map(|v| v.as_slice())
    }
    /// The three channels `prefix`R/G/B (or X/Y/Z) as triplets, if present.
    pub fn triplets(&self, names: [&str; 3]) -> Option<Vec<[f32; 3]>> {
        let (a, b, c) = (
            self.get(names[0])?,
            self.get(names[1])?,
            self.get(names[2])?,
        );
        Some((0..a.len()).map(|i| [a[i], b[i], c[i]]).collect())
    }
}

/// The channels of a render, as [`write_rendered`] stores them.
fn rendered_channels(r: &Rendered) -> Vec<(&'static str, Vec<f32>)> {
    let n = r.width * r.height;
    let chans: [(&str, &Vec<[f32; 3]>, usize); 9] = [
        ("R", &r.rgb, 0),
        ("G", &r.rgb, 1),
        ("B", &r.rgb, 2),
        ("SE.R", &r.se, 0),
        ("SE.G", &r.se, 1),
        ("SE.B", &r.se, 2),
        ("N.X", &r.normal, 0),
        ("N.Y", &r.normal, 1),
        ("N.Z", &r.normal, 2),
    ];
    chans
        .into_iter()
        .map(|(name, src, k)| (name, (0..n).map(|i| src[i][k]).collect()))
        .collect()
}

impl Channels {
    /// The channels of a render, in memory: what [`read_channels`] returns for the file
    /// [`write_rendered`] writes (float32, lossless).
    pub fn from_rendered(r: &Rendered) -> Channels {
        Channels {
            width: r.width,
            height: r.height,
            data: rendered_channels(r)
                .into_iter()
                .map(|(name, v)| (name.to_string(), v))
                .collect(),
        }
    }
}

/// Reads every channel of the first layer.
pub fn read_channels(path: &Path) -> Result<Channels> {
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| Error::decode(path, format!("cannot read EXR: {e}")))?;
    let layer = img.layer_data;
    let (w, h) = (layer.size.0, layer.size.1);
    let mut data = HashMap::new();
    for ch in &layer.channel_data.list {
        data.insert(
            ch.name.to_string(),
            ch.sample_data.values_as_f32().collect(),
        );
    }
    Ok(Channels {
        width: w,
        height: h,
        data,
    })
}

/// Writes a render with the reference channel names, atomically.
pub fn write_rendered(path: &Path, r: &Rendered) -> Result<()> {
    let mut list = smallvec::SmallVec::<[AnyChannel<FlatSamples>; 4]>::new();
    for (name, v) in rendered_channels(r) {
        list.push(AnyChannel::new(name, FlatSamples::F32(v)));
    }
    let layer = Layer::new(
        (r.width, r.height),
        LayerAttributes::named("glint"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(list),
    );
    let mut buf = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .non_parallel()
        .to_buffered(&mut buf)
        .map_err(|e| Error::Invalid(format!("{}: cannot encode EXR: {e}", path.display())))?;
    glint_core::encode::write_atomic(path, buf.get_ref())
}
