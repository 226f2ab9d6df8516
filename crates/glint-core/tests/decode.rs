//! Decoders and writers: round trips, every orientation and encoding, and bad input.

use glint_core::decode::{decode_bytes, MAX_TEXELS};
use glint_core::encode::{encode, encode_hdr, encode_pfm, ImageFormat};
use glint_core::{Error, RgbImage};
use std::path::Path;

fn p() -> &'static Path {
    Path::new("test.bin")
}

fn gradient(w: usize, h: usize) -> RgbImage {
    let mut img = RgbImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            *img.get_mut(x, y) = [
                x as f32 * 0.5 + 0.25,
                y as f32 * 2.0 + 1.0,
                (x * y) as f32 * 0.125 + 0.5,
            ];
        }
    }
    img
}

#[test]
fn hdr_round_trip_is_within_rgbe_precision() {
    for (w, h) in [(37, 5), (300, 7), (4, 3), (40000 / 100, 2)] {
        let img = gradient(w, h);
        let back = decode_bytes(p(), &encode_hdr(&img)).unwrap().image;
        assert_eq!((back.width, back.height), (w, h));
        for (a, b) in img.pixels.iter().zip(&back.pixels) {
            let m = a[0].max(a[1]).max(a[2]);
            for c in 0..3 {
                // RGBE: the largest channel's mantissa is in [128, 256), so the shared step
                // is at most m/127.5 (m may round up to 128 steps) and rounding errs by half a step.
                assert!((a[c] - b[c]).abs() <= m / 255.0, "{a:?} vs {b:?}");
            }
        }
    }
}

#[test]
fn rgbe_decodes_without_half_offset() {
    // m·2^(e−136): mantissa 128, exponent 129 → 128·2^-7 = 1.0 exactly.
    let mut f = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n".to_vec();
    f.extend_from_slice(&[128, 64, 0, 129, 0, 0, 0, 0]);
    let img = decode_bytes(p(), &f).unwrap().image;
    assert_eq!(img.pixels, vec![[1.0, 0.5, 0.0], [0.0, 0.0, 0.0]]);
}

/// Builds a flat .hdr with an arbitrary resolution line from a top-down image.
fn flat_hdr(img: &RgbImage, res: &str, order: impl Fn(usize) -> (usize, usize)) -> Vec<u8> {
    let mut f = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n{res}\n").into_bytes();
    for i in 0..img.pixels.len() {
        let (x, y) = order(i);
        let v = img.get(x, y)[0];
        f.extend_from_slice(&[v as u8, 0, 0, 136]); // value = m exactly
    }
    f
}

#[test]
fn every_orientation_of_the_resolution_line() {
    let (w, h) = (3usize, 2usize);
    let mut img = RgbImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            img.get_mut(x, y)[0] = (10 * y + x + 1) as f32;
        }
    }
    type Shape = Box<dyn Fn(usize) -> (usize, usize)>;
    let cases: Vec<(String, Shape)> = vec![
        (format!("-Y {h} +X {w}"), Box::new(move |i| (i % w, i / w))),
        (
            format!("+Y {h} +X {w}"),
            Box::new(move |i| (i % w, h - 1 - i / w)),
        ),
        (
            format!("-Y {h} -X {w}"),
            Box::new(move |i| (w - 1 - i % w, i / w)),
        ),
        (
            format!("+Y {h} -X {w}"),
            Box::new(move |i| (w - 1 - i % w, h - 1 - i / w)),
        ),
        (format!("+X {w} -Y {h}"), Box::new(move |i| (i / h, i % h))),
        (
            format!("-X {w} -Y {h}"),
            Box::new(move |i| (w - 1 - i / h, i % h)),
        ),
        (
            format!("+X {w} +Y {h}"),
            Box::new(move |i| (i / h, h - 1 - i % h)),
        ),
        (
            format!("-X {w} +Y {h}"),
            Box::new(move |i| (w - 1 - i / h, h - 1 - i % h)),
        ),
    ];
    for (res, order) in cases {
        let back = decode_bytes(p(), &flat_hdr(&img, &res, order))
            .unwrap()
            .image;
        assert_eq!((back.width, back.height), (w, h), "{res}");
        for y in 0..h {
            for x in 0..w {
                assert_eq!(back.get(x, y)[0], img.get(x, y)[0], "{res} at ({x},{y})");
            }
        }
    }
}

#[test]
fn old_style_rle_repeats_the_previous_texel() {
    let mut f = b"#?RADIANCE\n\n-Y 1 +X 5\n".to_vec();
    f.extend_from_slice(&[7, 0, 0, 136, 1, 1, 1, 3, 9, 0, 0, 136]);
    let img = decode_bytes(p(), &f).unwrap().image;
    assert_eq!(
        img.pixels.iter().map(|p| p[0]).collect::<Vec<_>>(),
        vec![7.0, 7.0, 7.0, 7.0, 9.0]
    );
}

#[test]
fn pfm_both_byte_orders_grey_and_bottom_to_top() {
    let img = gradient(5, 3);
    let back = decode_bytes(p(), &encode_pfm(&img)).unwrap().image;
    assert_eq!(back, img);
    // Big-endian greyscale, written by hand: rows bottom to top.
    let mut f = b"Pf\n2 2\n1.0\n".to_vec();
    for v in [3.0f32, 4.0, 1.0, 2.0] {
        f.extend_from_slice(&v.to_be_bytes());
    }
    let g = decode_bytes(p(), &f).unwrap().image;
    assert_eq!(g.pixels, vec![[1.0; 3], [2.0; 3], [3.0; 3], [4.0; 3]]);
}

#[test]
fn exr_round_trip_is_exact() {
    let img = gradient(33, 17);
    let back = decode_bytes(p(), &encode(&img, ImageFormat::Exr).unwrap())
        .unwrap()
        .image;
    assert_eq!(back, img);
}

#[test]
fn png_is_srgb_decoded_to_linear() {
    let mut buf = std::io::Cursor::new(Vec::new());
    let png = image::RgbImage::from_raw(3, 1, vec![0, 0, 0, 255, 255, 255, 188, 188, 188]).unwrap();
    png.write_to(&mut buf, image::ImageFormat::Png).unwrap();
    let img = decode_bytes(p(), buf.get_ref()).unwrap().image;
    assert_eq!(img.pixels[0], [0.0; 3]);
    assert!((img.pixels[1][0] - 1.0).abs() < 1e-6);
    // sRGB 188/255 = 0.737 → ((0.737+0.055)/1.055)^2.4 = 0.503
    assert!(
        (img.pixels[2][0] - 0.5029).abs() < 1e-3,
        "{}",
        img.pixels[2][0]
    );
}

#[test]
fn nan_inf_and_negative_texels_are_zeroed_and_counted() {
    let mut img = gradient(4, 2);
    img.pixels[0] = [f32::NAN, 1.0, 1.0];
    img.pixels[3] = [1.0, f32::INFINITY, -2.0];
    img.pixels[5] = [-0.5, 0.0, 0.0];
    let d = decode_bytes(p(), &encode_pfm(&img)).unwrap();
    assert_eq!(d.invalid_texels, 3);
    assert_eq!(d.image.pixels[0], [0.0, 1.0, 1.0]);
    assert_eq!(d.image.pixels[3], [1.0, 0.0, 0.0]);
}

fn decode_err(bytes: &[u8]) -> String {
    match decode_bytes(Path::new("bad.hdr"), bytes) {
        Ok(_) => panic!("decoding should fail"),
        Err(e) => {
            let s = e.to_string();
            assert!(
                s.starts_with("bad.hdr: "),
                "message must name the file: {s}"
            );
            assert!(!s.contains('\n'), "one line: {s}");
            s
        }
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    assert!(decode_err(b"").contains("empty"));
    assert!(decode_err(b"GIF89a....").contains("wrong magic"));
    let header_only = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 64 +X 64\n";
    assert!(decode_err(header_only).contains("truncated"));
    let full = encode_hdr(&gradient(64, 64));
    assert!(decode_err(&full[..full.len() / 2]).contains("truncated"));
    let huge = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n";
    let e = decode_bytes(Path::new("bad.hdr"), huge).unwrap_err();
    assert!(matches!(e, Error::TooLarge { .. }), "{e}");
    assert!(
        e.to_string().contains("100000x100000") && e.to_string().contains(&MAX_TEXELS.to_string())
    );
    assert!(decode_err(b"#?RADIANCE\n\n-Y 2 +Z 2\n").contains("resolution"));
    assert!(decode_err(b"PF\n100000 100000\n-1.0\n").contains("exceeds"));
    assert!(decode_err(b"PF\n4 4\n-1.0\n\x00\x00").contains("truncated"));
    assert!(decode_err(b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 2 +X 2\n").contains("xyze"));
}

#[test]
fn exr_without_rgb_or_y_is_refused_naming_the_channels() {
    use exr::prelude::*;
    let layer = Layer::new(
        (4, 4),
        LayerAttributes::named("z"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(smallvec::smallvec![AnyChannel::new(
            "Z",
            FlatSamples::F32(vec![1.0; 16])
        )]),
    );
    let mut buf = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut buf)
        .unwrap();
    let s = decode_err(buf.get_ref());
    assert!(s.contains("no R,G,B or Y") && s.contains('Z'), "{s}");
}
