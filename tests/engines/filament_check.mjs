// Filament's own code (the filament 1.53.4 npm package: its WebAssembly build of
// libs/image Ktx1Bundle and ktxreader, filament.js's createIblFromKtx1, and
// FIndirectLight's SH light estimate) against glint's `--target filament` bundles (run by
// crates/glint/tests/engines.rs).
//
//   node filament_check.mjs SPEC.json
//
// SPEC.json: { "map": { "u", "v", "sh_irradiance" }, "reference": glint bundle dir (rgba32f),
//              "bundles": [{ "dir", "format", "size", "levels" }] }
// The map is black but for one small disc of uniform radiance centred at lat-long (u, v),
// whose order-2 SH irradiance at the normal facing it is "sh_irradiance" (computed
// analytically by the caller). For every bundle:
// - Ktx1Bundle parses ibl.ktx and skybox.ktx: cube maps, the level count, the size, and
//   the texture format, pixel type and pixel format Filament's ktxreader gives them;
// - filament.js's createIblFromKtx1 (with the GPU parts stubbed: no WebGL in node) reads
//   the "sh" key into the same 27 numbers sh.txt holds, and warns about no format;
// - IndirectLight.getDirectionEstimate of those numbers points away from the disc as
//   cmgen would place it in its cube (a port of cmgen's equirectangularToCubemap and its
//   default mirror, cited below), and getColorEstimate (π·Σ Ld_i·sh_i, the SH irradiance
//   facing the light) gives "sh_irradiance";
// - the brightest texel of level 0 is the disc's direction, and level 0 equals glint's own
//   world-frame cube (reference/specular.ktx2, read with ktx-parse) within the format's
//   precision; skybox.ktx's level 0 is ibl.ktx's.
// Prints one JSON line per bundle; exits 1 if any check fails.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { read as readKtx2 } from 'ktx-parse';

const require = createRequire(import.meta.url);
const file = require.resolve('filament');
// filament.js is an Emscripten module whose `Filament.init` replaces its file-scope
// `Filament` with the instantiated module; run it in a function scope and read it back.
const current = new Function('require', '__dirname', '__filename', 'module', 'exports',
  readFileSync(file, 'utf8') + '\n;return () => Filament;')(require, path.dirname(file), file, {}, {});

const spec = JSON.parse(readFileSync(process.argv[2], 'utf8'));

// cmgen (tools/cmgen/src/cmgen.cpp, libs/ibl/src/CubemapUtils.cpp, Cubemap.h), ported:
// equirectangularToCubemap reads direction s at xf = (atan2(s.x, s.z)/π + 1)/2,
// yf = (1 − asin(s.y)·2/π)/2 of the map, and mirrorCubemap (on by default: "we mirror by
// default") fills direction N from (−N.x, N.y, N.z). So cmgen's cube shows the map's
// (u, v) at N with atan2(−N.x, N.z) = π(2u − 1), asin(N.y) = π(1/2 − v).
function cmgenDirection(u, v) {
  const phi = Math.PI * (2 * u - 1), lat = Math.PI * (0.5 - v);
  return [-Math.sin(phi) * Math.cos(lat), Math.sin(lat), Math.cos(phi) * Math.cos(lat)];
}
// Cubemap::getDirectionFor(face, x + 0.5, y + 0.5), faces in KTX order +X −X +Y −Y +Z −Z.
function texelDirection(face, x, y, dim) {
  const cx = (x + 0.5) * 2 / dim - 1, cy = 1 - (y + 0.5) * 2 / dim;
  const d = [[1, cy, -cx], [-1, cy, cx], [cx, 1, -cy], [cx, -1, cy], [cx, cy, 1], [-cx, cy, -1]][face];
  const l = Math.hypot(...d);
  return d.map((c) => c / l);
}

// Texel decoder (OpenGL 4.6 §2.3.4.3/4 unsigned 11/10-bit floats).
function ufloat(code, m) {
  const e = code >> m, f = (code & ((1 << m) - 1)) / (1 << m);
  return e === 0 ? f * 2 ** -14 : (1 + f) * 2 ** (e - 15);
}
function decode(bytes, format) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = [];
  if (format === 'r11g11b10f') {
    for (let i = 0; i < bytes.length; i += 4) {
      const v = dv.getUint32(i, true);
      out.push([ufloat(v & 0x7ff, 6), ufloat((v >>> 11) & 0x7ff, 6), ufloat(v >>> 22, 5)]);
    }
  } else {
    for (let i = 0; i < bytes.length; i += 12) out.push([0, 4, 8].map((o) => dv.getFloat32(i + o, true)));
  }
  return out;
}
const lum = (c) => 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const degrees = (a, b) => Math.acos(Math.min(1, dot(a, b) / Math.hypot(...a) / Math.hypot(...b))) * 180 / Math.PI;

current().init([], () => {
  const F = current();
  const name = (E, v) => Object.keys(E).find((k) => E[k] === v);
  const want = {
    // Half a mantissa step of the coarsest channel (B: 5 bits).
    r11g11b10f: ['R11F_G11F_B10F', 'UINT_10F_11F_11F_REV', 'RGB', 2 ** -6],
    rgba32f: ['RGB32F', 'FLOAT', 'RGB', 1e-7],
  };
  // glint's own cube, level 0 (world frame, OpenGL faces).
  const ref = readKtx2(new Uint8Array(readFileSync(path.join(spec.reference, 'specular.ktx2'))));
  const refTexels = [];
  {
    const b = ref.levels[0].levelData, dv = new DataView(b.buffer, b.byteOffset, b.byteLength);
    for (let i = 0; i < b.length; i += 16) refTexels.push([0, 4, 8].map((o) => dv.getFloat32(i + o, true)));
  }
  const disc = cmgenDirection(spec.map.u, spec.map.v);
  let failed = 0;
  for (const b of spec.bundles) {
    const problems = [];
    const expect = (what, got, w) => { if (got !== w) problems.push(`${what}: ${got}, expected ${w}`); };
    const [fmt, type, pixfmt, precision] = want[b.format];
    const bytes = new Uint8Array(readFileSync(path.join(b.dir, 'ibl.ktx')));
    const sky = new F.Ktx1Bundle(F.Buffer(new Uint8Array(readFileSync(path.join(b.dir, 'skybox.ktx')))));
    const ibl = new F.Ktx1Bundle(F.Buffer(bytes));
    for (const [label, k, levels] of [['ibl', ibl, b.levels], ['skybox', sky, 1]]) {
      expect(`${label} isCubemap`, k.isCubemap(), true);
      expect(`${label} levels`, k.getNumMipLevels(), levels);
      expect(`${label} pixelWidth`, k.info().pixelWidth, b.size);
      expect(`${label} texture format`, name(F.Texture$InternalFormat, k.getInternalFormat(false)), fmt);
      expect(`${label} pixel type`, name(F.PixelDataType, k.getPixelDataType()), type);
      expect(`${label} pixel format`, name(F.PixelDataFormat, k.getPixelDataFormat()), pixfmt);
    }
    // filament.js createIblFromKtx1, the GPU parts stubbed.
    const warnings = [];
    const saved = [F._createTextureFromKtx1, F.IndirectLight.Builder, console.warn];
    F._createTextureFromKtx1 = () => ({});
    F.IndirectLight.Builder = () => ({ reflections() { return this; }, build() { return {}; } });
    console.warn = (m) => warnings.push(String(m));
    let sh;
    try {
      sh = F._createIblFromKtx1(F.Buffer(bytes), {}, {}).shfloats;
    } finally {
      [F._createTextureFromKtx1, F.IndirectLight.Builder, console.warn] = saved;
    }
    if (warnings.length) problems.push(`createIblFromKtx1 warned: ${warnings.join('; ')}`);
    const txt = readFileSync(path.join(b.dir, 'sh.txt'), 'utf8').trim().split('\n')
      .flatMap((l) => l.slice(l.indexOf('(') + 1, l.indexOf(')')).split(',').map(Number));
    expect('sh numbers', sh.length, 27);
    sh.forEach((v, i) => {
      if (!(Math.abs(v - txt[i]) <= 1e-6 * Math.abs(txt[i]) + 1e-9)) problems.push(`sh[${i}] ${v} vs sh.txt ${txt[i]}`);
    });
    // FIndirectLight: the dominant light of the SH.
    const shf = new Float32Array(sh);
    const travel = F.IndirectLight.getDirectionEstimate(shf);
    const towards = [-travel[0], -travel[1], -travel[2]];
    const estimate = F.IndirectLight.getColorEstimate(shf, travel);
    const intensity = lum(estimate) * estimate[3];
    const shAngle = degrees(towards, disc);
    if (!(shAngle < 1.0)) problems.push(`getDirectionEstimate points ${shAngle.toFixed(2)}° from the disc`);
    const irrErr = Math.abs(intensity / spec.map.sh_irradiance - 1);
    if (!(irrErr < 0.005)) problems.push(`getColorEstimate ${intensity} vs SH irradiance ${spec.map.sh_irradiance}`);
    // Level 0: the brightest texel is the disc; glint's world cube texel for texel.
    const level0 = ibl.getCubeBlob(0), texels = decode(level0, b.format);
    let best = 0;
    texels.forEach((c, i) => { if (lum(c) > lum(texels[best])) best = i; });
    const n = b.size * b.size;
    const peak = texelDirection(Math.floor(best / n), best % b.size, Math.floor((best % n) / b.size), b.size);
    const texelDeg = 90 / b.size;
    const peakAngle = degrees(peak, disc);
    if (!(peakAngle < 2 * texelDeg)) problems.push(`brightest texel ${peakAngle.toFixed(2)}° from the disc`);
    let worst = 0;
    if (refTexels.length !== texels.length) problems.push(`level 0 has ${texels.length} texels, glint's ${refTexels.length}`);
    else texels.forEach((c, i) => c.forEach((v, ch) => {
      const r = refTexels[i][ch];
      const err = Math.abs(v - r) / Math.max(Math.abs(r), 1e-4);
      worst = Math.max(worst, err);
    }));
    if (!(worst <= precision * 1.01)) problems.push(`level 0 differs from glint's cube by ${worst} relative`);
    const skyBlob = sky.getCubeBlob(0);
    if (skyBlob.length !== level0.length || skyBlob.some((v, i) => v !== level0[i])) problems.push('skybox level 0 differs from ibl level 0');
    if (problems.length) failed++;
    console.log(JSON.stringify({ dir: b.dir, format: b.format, ok: problems.length === 0, sh_direction_deg: +shAngle.toFixed(3),
      irradiance_error: +irrErr.toFixed(4), peak_deg: +peakAngle.toFixed(3), level0_worst_relative: worst, problems }));
  }
  process.exit(failed ? 1 : 0);
});
