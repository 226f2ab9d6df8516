//! glint's KTX2 writer read back by the independent `ktx2` crate: header, levels, faces,
//! DFD, metadata and pixel values.

use glint_core::encode::ktx2::{encode_ktx2, pack_rgb9e5, unpack_rgb9e5, Ktx2Texture, TexelFormat};
use glint_core::RgbImage;

fn cube_levels(size: usize) -> Vec<Vec<RgbImage>> {
    let mut levels = vec![];
    let mut s = size;
    loop {
        let faces = (0..6)
            .map(|f| {
                let mut img = RgbImage::new(s, s);
                for (i, p) in img.pixels.iter_mut().enumerate() {
                    let v = (f * 1000 + i) as f32 * 0.01 + s as f32;
                    *p = [v, 0.5 * v, 2.0 * v + 0.125];
                }
                img
            })
            .collect();
        levels.push(faces);
        if s == 1 {
            break;
        }
        s /= 2;
    }
    levels
}

fn decode_texel(format: TexelFormat, b: &[u8]) -> [f32; 3] {
    match format {
        TexelFormat::Rgba16f => {
            let h = |k: usize| half::f16::from_le_bytes([b[2 * k], b[2 * k + 1]]).to_f32();
            [h(0), h(1), h(2)]
        }
        TexelFormat::Rgba32f => {
            let f = |k: usize| f32::from_le_bytes(b[4 * k..4 * k + 4].try_into().unwrap());
            [f(0), f(1), f(2)]
        }
        TexelFormat::Rgb9e5 => unpack_rgb9e5(u32::from_le_bytes(b[..4].try_into().unwrap())),
        TexelFormat::R11g11b10f => {
            let v = u32::from_le_bytes(b[..4].try_into().unwrap());
            [
                ufloat_value(v & 0x7ff, 6),
                ufloat_value((v >> 11) & 0x7ff, 6),
                ufloat_value(v >> 22, 5),
            ]
        }
    }
}

/// The value of an unsigned float code with a 5-bit exponent (bias 15) and `m` mantissa
/// bits (OpenGL 4.6 §2.3.4.3/4), written out here independently of the encoder.
fn ufloat_value(code: u32, m: u32) -> f32 {
    let (e, f) = (
        (code >> m) as i32,
        (code & ((1 << m) - 1)) as f64 / (1 << m) as f64,
    );
    (if e == 0 {
        f * 2f64.powi(-14)
    } else {
        (1.0 + f) * 2f64.powi(e - 15)
    }) as f32
}

#[test]
fn r11g11b10f_rounds_to_the_nearest_code() {
    use glint_core::encode::ktx2::pack_r11g11b10f;
    // Against the nearest of every finite code (exhaustive search), for values spread
    // over the whole range, denormals and the clamp included.
    let mut x = 0x1234_5678u32;
    let mut values = vec![
        0.0f32, 1e-9, 6.1e-5, 3.0e-6, 1.0, 0.5, 65024.0, 64512.0, 1e6,
    ];
    for _ in 0..4000 {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        let t = (x % 1_000_000) as f64 / 1_000_000.0;
        values.push((2f64.powi(-20) * (2f64.powi(38)).powf(t)) as f32);
    }
    for &v in &values {
        let packed = pack_r11g11b10f([v, v, v]);
        for (c, shift, m) in [(0, 0, 6), (1, 11, 6), (2, 22, 5)] {
            let mask = if m == 6 { 0x7ff } else { 0x3ff };
            let got = ufloat_value((packed >> shift) & mask, m);
            let best = (0..(31u32 << m))
                .map(|code| ufloat_value(code, m))
                .min_by(|a, b| {
                    ((*a as f64 - v as f64).abs())
                        .partial_cmp(&(*b as f64 - v as f64).abs())
                        .unwrap()
                })
                .unwrap();
            assert!(
                ((got as f64 - v as f64).abs() - (best as f64 - v as f64).abs()).abs()
                    <= 1e-12 * v as f64,
                "channel {c}: {v} packed to {got}, nearest code {best}"
            );
        }
    }
}

#[test]
fn cube_with_mips_round_trips_through_the_ktx2_crate() {
    let levels = cube_levels(16);
    for format in [
        TexelFormat::Rgba16f,
        TexelFormat::Rgba32f,
        TexelFormat::Rgb9e5,
        TexelFormat::R11g11b10f,
    ] {
        let bytes = encode_ktx2(&Ktx2Texture {
            format,
            levels: &levels,
            metadata: vec![
                ("glint.roughness".into(), "[0,0.25,0.5,0.75,1]".into()),
                ("KTXorientation".into(), "rd".into()),
            ],
        })
        .unwrap();
        let r = ktx2::Reader::new(&bytes[..]).expect("ktx2 crate parses the file");
        let h = r.header();
        assert_eq!(h.format.map(|f| f.value()), Some(format.vk_format()));
        assert_eq!((h.pixel_width, h.pixel_height, h.pixel_depth), (16, 16, 0));
        assert_eq!((h.face_count, h.layer_count, h.level_count), (6, 0, 5));
        assert!(h.supercompression_scheme.is_none());
        // DFD: one basic block, RGBSDA, BT.709, linear, one plane of the texel size.
        let blocks: Vec<_> = r.dfd_blocks().collect();
        assert_eq!(blocks.len(), 1);
        assert_eq!(blocks[0].header, ktx2::DfdHeader::BASIC);
        let basic = ktx2::DfdBlockBasic::parse(blocks[0].data).unwrap();
        assert_eq!(basic.header.color_model, Some(ktx2::ColorModel::RGBSDA));
        assert_eq!(
            basic.header.color_primaries,
            Some(ktx2::ColorPrimaries::BT709)
        );
        assert_eq!(
            basic.header.transfer_function,
            Some(ktx2::TransferFunction::Linear)
        );
        assert_eq!(basic.header.bytes_planes[0] as usize, format.texel_bytes());
        let samples: Vec<_> = basic.sample_information().collect();
        match format {
            TexelFormat::Rgb9e5 => {
                assert_eq!(samples.len(), 6);
                assert_eq!(
                    (samples[1].bit_offset, samples[1].bit_length.get()),
                    (27, 5)
                );
            }
            TexelFormat::R11g11b10f => {
                let layout: Vec<_> = samples
                    .iter()
                    .map(|s| (s.bit_offset, s.bit_length.get(), s.channel_type))
                    .collect();
                assert_eq!(layout, [(0, 11, 0), (11, 11, 1), (22, 10, 2)]);
                assert!(samples.iter().all(|s| s
                    .channel_type_qualifiers
                    .contains(ktx2::ChannelTypeQualifiers::FLOAT)
                    && !s
                        .channel_type_qualifiers
                        .contains(ktx2::ChannelTypeQualifiers::SIGNED)));
            }
            _ => {
                assert_eq!(samples.len(), 4);
                let bits = if format == TexelFormat::Rgba16f {
                    16
                } else {
                    32
                };
                for (c, s) in samples.iter().enumerate() {
                    assert_eq!(s.bit_offset as usize, c * bits);
                    assert_eq!(s.bit_length.get() as usize, bits);
                    assert!(s
                        .channel_type_qualifiers
                        .contains(ktx2::ChannelTypeQualifiers::FLOAT));
                }
                assert_eq!(samples[3].channel_type, 15, "alpha channel id");
            }
        }
        let kv: Vec<(String, Vec<u8>)> = r
            .key_value_data()
            .map(|(k, v)| (k.to_string(), v.to_vec()))
            .collect();
        assert!(kv
            .iter()
            .any(|(k, v)| k == "glint.roughness" && v.starts_with(b"[0,0.25")));
        assert!(kv.windows(2).all(|w| w[0].0 <= w[1].0), "keys sorted");
        // Levels: sizes and every texel of every face.
        let lv: Vec<_> = r.levels().collect();
        assert_eq!(lv.len(), 5);
        for (k, level) in lv.iter().enumerate() {
            let s = 16 >> k;
            assert_eq!(
                level.data.len(),
                6 * s * s * format.texel_bytes(),
                "level {k} length"
            );
            for f in 0..6 {
                for i in 0..s * s {
                    let off = (f * s * s + i) * format.texel_bytes();
                    let got = decode_texel(format, &level.data[off..off + format.texel_bytes()]);
                    let want = levels[k][f].pixels[i];
                    for c in 0..3 {
                        // half: 2⁻¹¹ relative; rgb9e5: half a step of the shared exponent.
                        let tol = match format {
                            TexelFormat::Rgba32f => 0.0,
                            TexelFormat::Rgba16f => want[c].abs() * 4.9e-4,
                            TexelFormat::Rgb9e5 => want[0].max(want[1]).max(want[2]) / 511.0,
                            // Half a mantissa step: 2⁻⁷ (R, G), 2⁻⁶ (B), relative.
                            TexelFormat::R11g11b10f => {
                                want[c].abs() * if c == 2 { 2f32.powi(-6) } else { 2f32.powi(-7) }
                            }
                        };
                        assert!(
                            (got[c] - want[c]).abs() <= tol,
                            "{format:?} level {k} face {f} texel {i}: {got:?} vs {want:?}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn two_d_texture_and_bad_input() {
    let img = RgbImage {
        width: 4,
        height: 2,
        pixels: (0..8).map(|i| [i as f32; 3]).collect(),
    };
    let bytes = encode_ktx2(&Ktx2Texture {
        format: TexelFormat::Rgba32f,
        levels: &[vec![img.clone()]],
        metadata: vec![],
    })
    .unwrap();
    let r = ktx2::Reader::new(&bytes[..]).unwrap();
    assert_eq!(
        (
            r.header().pixel_width,
            r.header().pixel_height,
            r.header().face_count
        ),
        (4, 2, 1)
    );
    // A level of the wrong size, and no data, are refused.
    let bad = vec![vec![img.clone()], vec![img]];
    assert!(encode_ktx2(&Ktx2Texture {
        format: TexelFormat::Rgba16f,
        levels: &bad,
        metadata: vec![]
    })
    .is_err());
    assert!(encode_ktx2(&Ktx2Texture {
        format: TexelFormat::Rgba16f,
        levels: &[],
        metadata: vec![]
    })
    .is_err());
}

#[test]
fn rgb9e5_packing() {
    assert_eq!(unpack_rgb9e5(pack_rgb9e5([0.0; 3])), [0.0; 3]);
    assert_eq!(
        unpack_rgb9e5(pack_rgb9e5([1.0, 0.5, 0.25])),
        [1.0, 0.5, 0.25]
    );
    let big = unpack_rgb9e5(pack_rgb9e5([1e9, 0.0, 0.0]));
    assert!(
        (big[0] - 65408.0).abs() < 1.0,
        "clamped to the format's maximum"
    );
    for v in [0.001f32, 0.37, 12.5, 60000.0] {
        let p = unpack_rgb9e5(pack_rgb9e5([v, v / 3.0, v / 7.0]));
        assert!((p[0] - v).abs() <= v / 511.0, "{v}: {p:?}");
    }
}
