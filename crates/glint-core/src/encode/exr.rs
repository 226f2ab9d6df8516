//! OpenEXR writer: one layer, channels R, G, B as float32, ZIP compression.

use crate::{Error, Result, RgbImage};
use exr::prelude::*;

pub(super) fn encode_exr(img: &RgbImage) -> Result<Vec<u8>> {
    let (w, h) = (img.width, img.height);
    let channels = SpecificChannels::rgb(|pos: Vec2<usize>| {
        let p = img.pixels[pos.y() * w + pos.x()];
        (p[0], p[1], p[2])
    });
    let layer = Layer::new(
        (w, h),
        LayerAttributes::named("rgb"),
        Encoding {
            compression: Compression::ZIP16,
            ..Encoding::default()
        },
        channels,
    );
    let image = Image::from_layer(layer);
    let mut buf = std::io::Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut buf)
        .map_err(|e| Error::Invalid(format!("cannot encode OpenEXR: {e}")))?;
    Ok(buf.into_inner())
}
