// The Khronos glTF Sample Viewer's own code (@khronosgroup/gltf-viewer 1.1.0: its
// KtxDecoder, which uploads KTX2 files through KTX-Software's libktx WebAssembly build,
// and its GltfState defaults) against glint's `--target khronos` bundles (run by
// crates/glint/tests/engines.rs).
//
//   node khronos_check.mjs SPEC.json
//
// SPEC.json: { "map": { "u", "v" }, "bundles": [{ "dir", "format", "size", "levels",
//              "irradiance_size", "lut_size" }] }
// The map is black but for one small bright disc centred at lat-long (u, v). WebGL is
// replaced by a recorder (no GPU in node): the viewer's loader runs unchanged and every
// texImage2D it issues is captured. For every bundle:
// - KtxDecoder.loadKtxFromBuffer loads ggx.ktx2 and lambertian.ktx2 as cube maps (six
//   face targets per level, the level count and sizes of the file) and ggx_lut.ktx2 as a
//   2D texture, with the internal format, format and type the bundle's format calls for;
// - the disc lands where the viewer's own cubes put it: its panoramaToCubeMap shader
//   reads the panorama at dirToUV(c) = (½ + atan2(c.z, c.x)/2π, 1 − acos(c.y)/π) for cube
//   direction c, its face renderer (uvToXYZ with ±Y swapped for the framebuffer's
//   bottom-up rows) making that row acos(c.y)/π from the top of the panorama: the
//   brightest uploaded texel of ggx level 0 and of the Lambertian cube must face that c;
// - at the viewer's default GltfState environmentRotation, u_EnvRotation = rotateY(that)
//   (gl-matrix, as the viewer builds it) turns glint's direction of (u, v) onto c: the
//   viewer shows the map in glint's frame.
// Prints one JSON line per bundle; exits 1 if any check fails.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { mat3, mat4, vec3 } from 'gl-matrix';

globalThis.self = globalThis; // the viewer's TextEncoder polyfill looks for window or self
const require = createRequire(import.meta.url);
const viewerModule = require.resolve('@khronosgroup/gltf-viewer/dist/gltf-viewer.module.js');
const { GltfView, GltfState, ResourceLoader } = await import(viewerModule);
// libktx.js (shipped in the viewer's dist/libs) is an Emscripten script defining LIBKTX.
const libFile = path.join(path.dirname(viewerModule), 'libs/libktx.js');
const LIBKTX = new Function('require', '__dirname', '__filename', 'module', 'exports',
  readFileSync(libFile, 'utf8') + '\n;return LIBKTX;')(require, path.dirname(libFile), libFile, {}, {});

const spec = JSON.parse(readFileSync(process.argv[2], 'utf8'));
const GL = {
  VERSION: 0x1F02, TEXTURE_2D: 0x0DE1, CUBE_X: 0x8515, RGBA: 0x1908, RGB: 0x1907,
  HALF_FLOAT: 0x140B, FLOAT: 0x1406, RGBA16F: 0x881A, RGBA32F: 0x8814, RGB9_E5: 0x8C3D,
  R11F_G11F_B10F: 0x8C3A, UNSIGNED_INT_5_9_9_9_REV: 0x8C3E, UNSIGNED_INT_10F_11F_11F_REV: 0x8C3B,
};
// (internal format, format, type, bytes per texel) per glint format.
const formats = {
  rgba16f: [GL.RGBA16F, GL.RGBA, GL.HALF_FLOAT, 8],
  rgba32f: [GL.RGBA32F, GL.RGBA, GL.FLOAT, 16],
  rgb9e5: [GL.RGB9_E5, GL.RGB, GL.UNSIGNED_INT_5_9_9_9_REV, 4],
  r11g11b10f: [GL.R11F_G11F_B10F, GL.RGB, GL.UNSIGNED_INT_10F_11F_11F_REV, 4],
};

// A WebGL2 context that records texture uploads (the texel bytes copied out of libktx's
// heap) and answers what the viewer and libktx ask.
function recordingContext(uploads) {
  const fields = { ...GL, currentPixelUnpackBufferBinding: null, currentArrayBufferBinding: null,
    currentElementArrayBufferBinding: null, canvas: {} };
  return new Proxy(fields, {
    get(t, k) {
      if (k in t) return t[k];
      if (typeof k === 'symbol' || k === 'then') return undefined;
      return (...a) => {
        if (k === 'texImage2D') {
          const [target, level, internalFormat, width, height, , format, type, heap, offset] = a;
          const bpt = Object.values(formats).find((f) => f[0] === internalFormat)?.[3] ?? 8;
          const start = heap.byteOffset + offset * heap.BYTES_PER_ELEMENT;
          const bytes = new Uint8Array(heap.buffer.slice(start, start + width * height * bpt));
          uploads.push({ target, level, internalFormat, width, height, format, type, bytes });
        }
        if (k === 'getParameter') return a[0] === GL.VERSION ? 'WebGL 2.0' : 4;
        if (k === 'getSupportedExtensions') return [];
        if (k === 'createTexture') return {};
        if (k === 'getError') return 0;
        if (k === 'getContextAttributes') return {};
        return null;
      };
    },
  });
}

function ufloat(code, m) {
  const e = code >> m, f = (code & ((1 << m) - 1)) / (1 << m);
  return e === 0 ? f * 2 ** -14 : (1 + f) * 2 ** (e - 15);
}
function half(h) {
  const e = (h >> 10) & 31, f = (h & 1023) / 1024;
  return (h & 0x8000 ? -1 : 1) * (e === 0 ? f * 2 ** -14 : (1 + f) * 2 ** (e - 15));
}
function luminances(bytes, format) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength), out = [];
  const lum = (r, g, b) => 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const bpt = formats[format][3];
  for (let i = 0; i + bpt <= bytes.length; i += bpt) {
    if (format === 'rgba16f') out.push(lum(...[0, 2, 4].map((o) => half(dv.getUint16(i + o, true)))));
    else if (format === 'rgba32f') out.push(lum(...[0, 4, 8].map((o) => dv.getFloat32(i + o, true))));
    else {
      const v = dv.getUint32(i, true);
      if (format === 'rgb9e5') {
        const s = 2 ** ((v >>> 27) - 15 - 9);
        out.push(lum((v & 511) * s, ((v >>> 9) & 511) * s, ((v >>> 18) & 511) * s));
      } else out.push(lum(ufloat(v & 0x7ff, 6), ufloat((v >>> 11) & 0x7ff, 6), ufloat(v >>> 22, 5)));
    }
  }
  return out;
}
// OpenGL cube map texel (s, t) of face f → direction (OpenGL 4.6 §8.13, Table 8.19).
function glDirection(face, x, y, dim) {
  const a = (x + 0.5) * 2 / dim - 1, b = (y + 0.5) * 2 / dim - 1;
  const d = [[1, -b, -a], [-1, -b, a], [a, 1, b], [a, -1, -b], [a, -b, 1], [-a, -b, -1]][face];
  const l = Math.hypot(...d);
  return d.map((c) => c / l);
}
const degrees = (p, q) => Math.acos(Math.min(1, vec3.dot(vec3.normalize([], p), vec3.normalize([], q)))) * 180 / Math.PI;

// The viewer's cube direction of panorama (u, v): dirToUV inverted.
const { u, v } = spec.map;
const alpha = 2 * Math.PI * (u - 0.5), theta = Math.PI * v;
const disc = [Math.sin(theta) * Math.cos(alpha), Math.cos(theta), Math.sin(theta) * Math.sin(alpha)];
// glint's direction of (u, v) (docs/conventions.md).
const glint = [Math.sin(2 * Math.PI * u) * Math.sin(theta), Math.cos(theta), -Math.cos(2 * Math.PI * u) * Math.sin(theta)];

let failed = 0;
for (const b of spec.bundles) {
  const problems = [];
  const uploads = [];
  const gl = recordingContext(uploads);
  const view = new GltfView(gl);
  const state = new GltfState(view);
  new ResourceLoader(view).initKtxLib(LIBKTX);
  // u_EnvRotation as the viewer's renderer builds it.
  const rot4 = mat4.create();
  mat4.rotateY(rot4, rot4, state.renderingParameters.environmentRotation / 180.0 * Math.PI);
  const envRotation = mat3.fromMat4(mat3.create(), rot4);
  const viewerOfGlint = degrees(vec3.transformMat3([], glint, envRotation), disc);
  if (!(viewerOfGlint < 1e-6)) problems.push(`rotateY(${state.renderingParameters.environmentRotation}°) puts glint's direction ${viewerOfGlint}° from the viewer's`);
  const [ifmt, fmt, type] = formats[b.format];
  const report = { dir: b.dir, format: b.format, environmentRotation: state.renderingParameters.environmentRotation };
  for (const [file, cube, levels, size, want] of [
    ['ggx.ktx2', true, b.levels, b.size, [ifmt, fmt, type]],
    ['lambertian.ktx2', true, 1, b.irradiance_size, [ifmt, fmt, type]],
    ['ggx_lut.ktx2', false, 1, b.lut_size, [GL.RGBA16F, GL.RGBA, GL.HALF_FLOAT]],
  ]) {
    uploads.length = 0;
    const texture = await view.ktxDecoder.loadKtxFromBuffer(new Uint8Array(readFileSync(path.join(b.dir, file))));
    if (!texture) { problems.push(`${file}: the viewer's KtxDecoder returned no texture`); continue; }
    const targets = cube ? [0, 1, 2, 3, 4, 5].map((f) => GL.CUBE_X + f) : [GL.TEXTURE_2D];
    if (uploads.length !== targets.length * levels) problems.push(`${file}: ${uploads.length} uploads, expected ${targets.length * levels}`);
    uploads.forEach((up, i) => {
      const k = Math.floor(i / targets.length), target = targets[i % targets.length];
      const s = Math.max(1, size >> k);
      const got = [up.target, up.level, up.width, up.height, up.internalFormat, up.format, up.type];
      const exp = [target, k, s, s, ...want];
      if (got.some((g, j) => g !== exp[j])) problems.push(`${file} upload ${i}: ${got} expected ${exp}`);
    });
    if (cube) {
      // The brightest uploaded texel of level 0 faces the disc as the viewer's cubes hold it.
      let best = [-1, 0, 0, 0];
      uploads.filter((up) => up.level === 0).forEach((up) => {
        luminances(up.bytes, b.format).forEach((l, i) => { if (l > best[0]) best = [l, up.target - GL.CUBE_X, i % size, Math.floor(i / size)]; });
      });
      const peak = degrees(glDirection(best[1], best[2], best[3], size), disc);
      const texel = 90 / size;
      report[`${file}_peak_deg`] = +peak.toFixed(3);
      if (!(peak < 2 * texel)) problems.push(`${file}: brightest texel ${peak.toFixed(2)}° from the viewer's disc direction (texel ${texel.toFixed(2)}°)`);
    }
  }
  if (problems.length) failed++;
  console.log(JSON.stringify({ ...report, ok: problems.length === 0, problems }));
}
process.exit(failed ? 1 : 0);
