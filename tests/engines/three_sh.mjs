// three.js's own code against glint's three.js exports (run by crates/glint/tests/engines.rs).
//
//   node three_sh.mjs MAP.hdr GLINT_SH.json [LIGHTPROBE.json]
//
// MAP.hdr is decoded by three's HDRLoader; its radiance is projected onto order-2 SH in
// three's frame: each texel's direction is the inverse of three's `equirectUv`
// (u = atan(z, x)/2π + 0.5, v = asin(y)/π + 0.5, the texture flipped so the file's top row
// is v = 1), weighted by its exact solid angle, with three's own basis
// (SphericalHarmonics3.getBasisAt). GLINT_SH.json holds the 27 numbers of
// `glint sh --format three`. At 500 normals the irradiance three computes from both
// (SphericalHarmonics3.getIrradianceAt) must agree within 1%, relative to the mean.
// three's HDRLoader decodes an RGBE texel as m/255·2^(e−128) where glint (with Radiance's
// and Mitsuba's readers) uses m·2^(e−136) = m/256·2^(e−128): for .hdr maps glint's
// coefficients are scaled by that exact ratio, 256/255, before comparing (EXR maps decode
// the same in both). LIGHTPROBE.json (glint bake --target three) must load with THREE.ObjectLoader as a
// LightProbe with the same coefficients. Prints one JSON line; exits 1 on failure.
import * as THREE from 'three';
import { HDRLoader } from 'three/addons/loaders/HDRLoader.js';
import { EXRLoader } from 'three/addons/loaders/EXRLoader.js';
import { readFileSync } from 'node:fs';

const [mapPath, shPath, probePath] = process.argv.slice(2);
const buf = readFileSync(mapPath);
const isHdr = mapPath.toLowerCase().endsWith('.hdr');
const loader = isHdr ? new HDRLoader() : new EXRLoader();
loader.setDataType(THREE.FloatType);
const tex = loader.parse(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength));
const { width: W, height: H, data } = tex;

const projected = new THREE.SphericalHarmonics3();
const basis = new Array(9).fill(0);
const dir = new THREE.Vector3();
const color = new THREE.Vector3();
// HDRLoader keeps the file's top row first (and the texture is flipped on upload);
// EXRLoader writes the rows bottom-up (and does not flip): either way the file's top row
// is v = 1.
const bottomUp = !isHdr;
for (let j = 0; j < H; j++) {
  const v = bottomUp ? (j + 0.5) / H : 1 - (j + 0.5) / H;
  const lat = (v - 0.5) * Math.PI;
  const v0 = bottomUp ? j / H : 1 - j / H, v1 = bottomUp ? (j + 1) / H : 1 - (j + 1) / H;
  const omega = (2 * Math.PI / W) * Math.abs(Math.sin((v0 - 0.5) * Math.PI) - Math.sin((v1 - 0.5) * Math.PI));
  for (let i = 0; i < W; i++) {
    const u = (i + 0.5) / W;
    const phi = (u - 0.5) * 2 * Math.PI; // atan(z, x)
    dir.set(Math.cos(lat) * Math.cos(phi), Math.sin(lat), Math.cos(lat) * Math.sin(phi));
    THREE.SphericalHarmonics3.getBasisAt(dir, basis);
    const k = 4 * (j * W + i);
    // NaN, infinite and negative texels count as 0, as glint's decoders set them.
    const ok = (x) => (Number.isFinite(x) && x > 0 ? x : 0);
    color.set(ok(data[k]), ok(data[k + 1]), ok(data[k + 2]));
    for (let c = 0; c < 9; c++) {
      projected.coefficients[c].addScaledVector(color, basis[c] * omega);
    }
  }
}

const glintArray = JSON.parse(readFileSync(shPath, 'utf8'));
const decoderScale = isHdr ? 256 / 255 : 1;
const glint = new THREE.SphericalHarmonics3().fromArray(glintArray.map((x) => x * decoderScale));
const normals = [];
const n = 500;
for (let i = 0; i < n; i++) {
  const y = 1 - (2 * i + 1) / n;
  const r = Math.sqrt(1 - y * y);
  const a = i * Math.PI * (3 - Math.sqrt(5));
  normals.push(new THREE.Vector3(r * Math.cos(a), y, r * Math.sin(a)));
}
const lum = (c) => 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
let mean = 0;
const e3 = normals.map((nn) => projected.getIrradianceAt(nn, new THREE.Vector3()));
for (const e of e3) mean += lum(e) / n;
let worst = 0;
normals.forEach((nn, i) => {
  const eg = glint.getIrradianceAt(nn, new THREE.Vector3());
  const d = Math.max(Math.abs(eg.x - e3[i].x), Math.abs(eg.y - e3[i].y), Math.abs(eg.z - e3[i].z));
  worst = Math.max(worst, d / mean);
});
const out = { map: mapPath, normals: n, decoder_scale: decoderScale, worst_relative_to_mean: worst, ok: worst <= 0.01 };

if (probePath) {
  const probe = new THREE.ObjectLoader().parse(JSON.parse(readFileSync(probePath, 'utf8')));
  out.probe_is_light_probe = probe.isLightProbe === true;
  const exported = new THREE.SphericalHarmonics3().fromArray(glintArray);
  let diff = 0;
  for (let c = 0; c < 9; c++) diff = Math.max(diff, probe.sh.coefficients[c].distanceTo(exported.coefficients[c]));
  out.probe_max_coefficient_difference = diff;
  out.ok = out.ok && out.probe_is_light_probe && diff < 1e-6;
}
console.log(JSON.stringify(out));
process.exit(out.ok ? 0 : 1);
