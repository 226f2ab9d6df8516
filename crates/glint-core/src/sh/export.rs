//! Export of order-2 SH to other engines' conventions (docs/conventions.md §Export).
//!
//! - three.js (`SphericalHarmonics3`, `LightProbe`): 9 RGB radiance coefficients L_lm in
//!   glint's basis and order (three.js evaluates 0.282095, 0.488603·y, ... itself, and
//!   its `getIrradianceAt` applies A_l), in three.js's frame: three.js maps an
//!   equirectangular texture with u = atan2(d.z, d.x)/2π + 0.5 (`equirectUv`, shader chunk
//!   common.glsl), so the map's u = 0.5 faces +X where glint puts +Z. The light three.js
//!   shows from a lat-long file in direction d is glint's light in direction R_y(−90°)·d,
//!   and the coefficients are glint's rotated by R_y(+90°) ([`three_js`] does it). The 27
//!   numbers are `coefficients[i].x, .y, .z` in order, what `SphericalHarmonics3.fromArray`
//!   reads.
//! - Filament (`IndirectLight::Builder::irradiance(3, sh)`, cmgen's `sh.txt`):
//!   pre-scaled so that the shader's Σ sh_i·p_i(n), with p = (1, y, z, x, yx, yz,
//!   3z²−1, zx, x²−y²), gives E(n)/π, the Lambertian-diffuse radiance for albedo 1:
//!   sh_i = L_i · A_l/π · c_i with c_i the basis constant of p_i (0.282095, 0.488603,
//!   1.092548, 0.315392, 0.546274). Filament's internal Condon–Shortley signs cancel in
//!   this product, so no sign flips appear.

use super::basis::eval_order2;
use super::{cosine_lobe, Kind, ShCoeffs};

/// The basis constant c_i of each order-2 polynomial p_i.
pub const ORDER2_CONSTANTS: [f64; 9] = [
    0.282_094_791_773_878_14,
    0.488_602_511_902_919_9,
    0.488_602_511_902_919_9,
    0.488_602_511_902_919_9,
    1.092_548_430_592_079_2,
    1.092_548_430_592_079_2,
    0.315_391_565_252_520_05,
    1.092_548_430_592_079_2,
    0.546_274_215_296_039_6,
];

/// Band of each of the 9 order-2 coefficients.
const BAND: [usize; 9] = [0, 1, 1, 1, 2, 2, 2, 2, 2];

/// Rotation from glint's world frame to three.js's for lat-long maps: R_y(+90°) (module
/// doc; three.js direction = R_y(90°)·glint direction).
pub const THREE_JS_ROTATION_Y_DEG: f64 = 90.0;

/// The 27 numbers three.js `SphericalHarmonics3.fromArray` takes: radiance coefficients
/// of the map as three.js lights a scene whose `environment` is the same lat-long file
/// (converted to three.js's frame here; no flag needed).
pub fn three_js(radiance: &ShCoeffs) -> [f64; 27] {
    assert_eq!(radiance.kind, Kind::Radiance);
    assert!(radiance.order >= 2);
    let three = super::rotate::rotate(radiance, super::rotate::rotation_y(THREE_JS_ROTATION_Y_DEG));
    let mut out = [0.0; 27];
    for i in 0..9 {
        out[3 * i..3 * i + 3].copy_from_slice(&three.coeffs[i]);
    }
    out
}

/// [`three_js`] as the text `glint sh --format three` prints and the web page shows: a
/// JSON array of the 27 numbers, then a newline.
pub fn three_js_text(radiance: &ShCoeffs) -> String {
    let v = three_js(radiance).to_vec();
    serde_json::to_string(&v).expect("finite numbers encode") + "\n"
}

/// Filament's pre-scaled irradiance coefficients (see the module doc).
pub fn filament(radiance: &ShCoeffs) -> [[f64; 3]; 9] {
    assert_eq!(radiance.kind, Kind::Radiance);
    assert!(radiance.order >= 2);
    let mut out = [[0.0; 3]; 9];
    for i in 0..9 {
        let s = cosine_lobe(BAND[i]) / std::f64::consts::PI * ORDER2_CONSTANTS[i];
        for ch in 0..3 {
            out[i][ch] = radiance.coeffs[i][ch] * s;
        }
    }
    out
}

/// Filament's shader polynomial p_i(n).
pub fn filament_polynomials(n: [f64; 3]) -> [f64; 9] {
    let [x, y, z] = n;
    [
        1.0,
        y,
        z,
        x,
        y * x,
        y * z,
        3.0 * z * z - 1.0,
        z * x,
        x * x - y * y,
    ]
}

/// Text in the style of cmgen's sh.txt (one line per coefficient).
pub fn filament_text(radiance: &ShCoeffs) -> String {
    const NAMES: [&str; 9] = [
        "L00", "L1-1", "L10", "L11", "L2-2", "L2-1", "L20", "L21", "L22",
    ];
    let mut s = String::new();
    for (i, c) in filament(radiance).iter().enumerate() {
        s.push_str(&format!(
            "({:16.10}, {:16.10}, {:16.10}); // {}, irradiance, pre-scaled base\n",
            c[0], c[1], c[2], NAMES[i]
        ));
    }
    s
}

/// Evaluates three.js's `getAt` (radiance) for coefficients from [`three_js`].
pub fn three_js_radiance_at(sh: &[f64; 27], n: [f64; 3]) -> [f64; 3] {
    let y = eval_order2(n);
    let mut out = [0.0; 3];
    for i in 0..9 {
        for ch in 0..3 {
            out[ch] += sh[3 * i + ch] * y[i];
        }
    }
    out
}
