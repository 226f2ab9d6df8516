// The web page in a real browser (issue: glint in the browser). Debian's chromium, driven
// headless by playwright-core (pinned in package-lock.json; its own browser download is not
// used), with WebGPU on SwiftShader. Needs the site built (`bash scripts/web.sh --build`) and
// target/release/glint (the native CLI the page is compared with).
//
//   node tests/web/browser.mjs   (CHROMIUM=path overrides /usr/bin/chromium; GLINT_WEB_KEEP=1
//                                 keeps the downloaded and native bakes and names the folder)
//
// Checks: the page loads with no console errors; every target's bake downloaded from the
// page holds the files `glint bake` writes, byte for byte (bake.json apart from its
// wall-clock "timings"); the SH text equals `glint sh --format three|filament`; a bad file
// shows a message and leaves the page working; the WebGPU view draws the canvas and it
// agrees with `glint render` of the same scene, size and settings. Prints the budgets
// (wasm size gzip, time to the first frame, in-page bake against native) as JSON.
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync, writeFileSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync, inflateSync } from 'node:zlib';
import { serve } from '../../scripts/web-serve.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const site = join(root, 'target', 'web');
const glint = join(root, 'target', 'release', 'glint');
const MAP = 'assets/venice_sunset_1k.hdr';
const TARGETS = ['glint', 'bevy', 'khronos', 'filament', 'three'];
// The flags that give headless Chromium a WebGPU adapter on SwiftShader; the GPU watchdog
// would kill SwiftShader's long shader compiles.
const FLAGS = [
  '--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-watchdog', '--no-sandbox',
];

// The view compared with `glint render`: the paper scene's teapot, unshadowed SH diffuse,
// no MSAA, at a size SwiftShader draws in seconds. (SwiftShader compiles the glass balls'
// shader path for minutes, past any test's time: docs/web.md.) Tolerance: both sides are
// the same WGSL on two float implementations (Tint → SwiftShader against naga → lavapipe),
// tone-mapped and quantised to 8 bits; 0.5% is the bound.
const VIEW = { scene: 'paper-teapot', size: [320, 180], msaa: 1, prt: false, tolerance: 0.005 };

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

for (const need of [join(site, 'index.html'), join(site, 'pkg', 'glint_web_bg.wasm'), glint]) {
  if (!existsSync(need)) {
    console.error(`${need} is missing: run bash scripts/web.sh --build and cargo build --release -p glint`);
    process.exit(2);
  }
}

const work = mkdtempSync(join(tmpdir(), 'glint-web-'));
const server = await serve(site, 0);
const base = `http://127.0.0.1:${server.address().port}/`;
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: FLAGS,
});
const budgets = {};

/// A page at `query`, with its console errors and uncaught exceptions collected.
async function open(query) {
  const page = await browser.newPage({ acceptDownloads: true });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(base + query);
  await page.waitForFunction(() => window.glint && (window.glint.ready || window.glint.failed),
    null, { timeout: 600000 });
  return { page, errors };
}

/// The files of a stored .zip, read by Python's zipfile (an independent reader).
function unzip(bytes, into) {
  const zip = join(work, 'page.zip');
  writeFileSync(zip, bytes);
  rmSync(into, { recursive: true, force: true });
  execFileSync('python3', ['-c',
    'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); assert z.testzip() is None; z.extractall(sys.argv[2]); print("\\n".join(z.namelist()))',
    zip, into]);
  return readdirSync(into).sort();
}

/// The pixels of an 8-bit RGB or RGBA PNG (non-interlaced), as RGB: the five scanline
/// filters of the PNG specification, section 9.
function decodePng(buf) {
  let pos = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('latin1', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const [depth, colour, , , interlace] = data.subarray(8, 13);
      if (depth !== 8 || interlace !== 0 || (colour !== 2 && colour !== 6)) throw new Error(`PNG kind ${depth}/${colour}/${interlace}`);
      channels = colour === 2 ? 3 : 4;
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    pos += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = new Uint8Array(width * height * 3);
  let prev = new Uint8Array(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = new Uint8Array(stride);
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? cur[i - channels] : 0;
      const b = prev[i];
      const c = i >= channels ? prev[i - channels] : 0;
      let p = 0;
      if (filter === 1) p = a;
      else if (filter === 2) p = b;
      else if (filter === 3) p = (a + b) >> 1;
      else if (filter === 4) {
        const pa = Math.abs(b - c);
        const pb = Math.abs(a - c);
        const pc = Math.abs(a + b - 2 * c);
        p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[i] = (line[i] + p) & 0xff;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 3; k++) out[(y * width + x) * 3 + k] = cur[x * channels + k];
    }
    prev = cur;
  }
  return { width, height, rgb: out };
}

/// Draws the page's canvas and compares it with `glint render` of `scene` at the view's
/// size and settings (mean relative difference of the 8-bit channels).
async function compareWithNative(page, scene, label) {
  const [w, h] = VIEW.size;
  const t0 = Date.now();
  const url = await page.evaluate(() => window.glint.drawAndRead());
  budgets[`${label}_page_frame_and_readback_ms`] = Date.now() - t0;
  const pagePng = decodePng(Buffer.from(url.split(',')[1], 'base64'));
  const nativePath = join(work, 'native.png');
  const args = ['render', '--scene', scene, '--size', `${w}x${h}`, '--msaa', String(VIEW.msaa), '-o', nativePath, '--json'];
  if (!VIEW.prt) args.push('--no-prt');
  const summary = JSON.parse(execFileSync(glint, args, { cwd: root, env: { ...process.env, NODEVICE_SELECT: '1' } }).toString());
  budgets[`${label}_native_frame_ms`] = Math.round(summary.frame_ms);
  const nativePng = decodePng(readFileSync(nativePath));
  check(pagePng.width === w && pagePng.height === h, `${label}: the canvas is ${pagePng.width}x${pagePng.height}`);
  let diff = 0;
  let sum = 0;
  let worst = 0;
  for (let i = 0; i < nativePng.rgb.length; i++) {
    const d = Math.abs(pagePng.rgb[i] - nativePng.rgb[i]);
    diff += d;
    sum += nativePng.rgb[i];
    worst = Math.max(worst, d);
  }
  const rel = diff / sum;
  budgets[`${label}_canvas_vs_native_mean_rel`] = Number(rel.toExponential(3));
  budgets[`${label}_canvas_vs_native_worst_8bit`] = worst;
  if (process.env.GLINT_WEB_KEEP) writeFileSync(join(work, `${label}_page.png`), Buffer.from(url.split(',')[1], 'base64'));
  check(rel <= VIEW.tolerance, `${label}: the canvas agrees with glint render: mean relative difference ${(rel * 100).toFixed(3)}% (≤ ${VIEW.tolerance * 100}%), worst channel ${worst}/255`);
}

function withoutTimings(text) {
  const j = JSON.parse(text);
  delete j.timings;
  return JSON.stringify(j);
}

try {
  // --- The baker (no WebGPU needed: ?webgpu=0) ---
  const { page, errors } = await open('?webgpu=0');
  check(await page.evaluate(() => window.glint.ready && !window.glint.failed), 'the page loads (baker)');
  for (const target of TARGETS) {
    const baked = await page.evaluate(async (t) => {
      await window.glint.bake(t);
      const b = window.glint.lastBake;
      let s = '';
      for (let i = 0; i < b.bytes.length; i += 0x8000) s += String.fromCharCode(...b.bytes.subarray(i, i + 0x8000));
      return { ms: b.ms, name: b.name, zip: btoa(s), message: window.glint.messages.at(-1) };
    }, target);
    const pageFiles = unzip(Buffer.from(baked.zip, 'base64'), join(work, 'page', target));
    const native = join(work, 'native', target);
    const t0 = performance.now();
    execFileSync(glint, ['bake', MAP, '-o', native, '--target', target, '-q'], { cwd: root });
    const nativeMs = performance.now() - t0;
    const nativeFiles = readdirSync(native).sort();
    check(JSON.stringify(pageFiles) === JSON.stringify(nativeFiles),
      `${target}: the page's .zip holds glint bake's files (${pageFiles.join(', ')})`);
    for (const f of nativeFiles) {
      const a = readFileSync(join(work, 'page', target, f));
      const b = readFileSync(join(native, f));
      const same = f === 'bake.json'
        ? withoutTimings(a.toString()) === withoutTimings(b.toString())
        : a.equals(b);
      check(same, `${target}/${f}: byte-identical${f === 'bake.json' ? ' (apart from its timings)' : ''}`);
    }
    budgets[`bake_${target}_page_ms`] = Math.round(baked.ms);
    budgets[`bake_${target}_native_ms`] = Math.round(nativeMs);
    budgets[`bake_${target}_ratio`] = Number((baked.ms / nativeMs).toFixed(2));
  }
  for (const format of ['three', 'filament']) {
    const text = await page.evaluate(async (f) => {
      document.getElementById(f === 'three' ? 'sh-three' : 'sh-filament').click();
      return document.getElementById('sh-text').value;
    }, format);
    const native = execFileSync(glint, ['sh', MAP, '--format', format], { cwd: root }).toString();
    check(text === native, `SH text for ${format} equals glint sh --format ${format}`);
  }
  // A bad map and a file of no known kind: a message, and the page still works.
  for (const [name, content] of [['broken.hdr', '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 9 +X 9\nshort'], ['notes.txt', 'hello']]) {
    const shown = await page.evaluate(async ([n, c]) => {
      await window.glint.drop([new File([c], n)]);
      const m = document.getElementById('message');
      return { text: m.textContent, error: m.className === 'error' };
    }, [name, content]);
    check(shown.error && shown.text.includes(name), `dropping ${name} shows an error naming it: "${shown.text}"`);
  }
  const stillWorks = await page.evaluate(() => {
    document.getElementById('sh-three').click();
    return document.getElementById('sh-text').value.startsWith('[');
  });
  check(stillWorks, 'after the bad files the page still computes (the bundled map stays)');
  check(errors.length === 0, `no console errors (baker): ${JSON.stringify(errors)}`);
  await page.close();

  // --- The WebGPU view against glint render (SwiftShader: see VIEW below) ---
  const [w, h] = VIEW.size;
  const view = await open(`?size=${w}x${h}&scene=${VIEW.scene}&msaa=${VIEW.msaa}&prt=${VIEW.prt ? 1 : 0}`);
  const state = await view.page.evaluate(() => ({ view: window.glint.view, failed: window.glint.failed,
    first: window.glint.firstFrameMs, timeline: window.glint.timeline, timings: window.glint.timings, adapter: document.getElementById('adapter').textContent }));
  check(state.view === true && !state.failed, `the WebGPU view starts (${state.adapter}${state.failed ? ': ' + state.failed : ''})`);
  if (state.view) {
    budgets.first_frame_ms = Math.round(state.first);
    budgets.page_startup_ms = state.timings;
    await compareWithNative(view.page, VIEW.scene, 'paper-teapot');
  }
  if (state.view) {
    // A drag on a slow adapter: the frames hold the 50 ms budget at a lower resolution,
    // and the frame after release is full resolution.
    // (The first frames return at once: the adapter queues up to two; a frame time
    // arrives once the queue is full.)
    const drag = await view.page.evaluate(() => window.glint.dragFrames(8));
    budgets.drag = drag;
    const firstSlow = drag.times.findIndex((t, i) => i > 0 && t > 50);
    const lowered = firstSlow < 0 || drag.divisors.slice(firstSlow + 1).some((d) => d > 1);
    check(lowered && firstSlow < drag.times.length - 1, `moving frames of ${drag.times.map((t) => t.toFixed(0)).join(', ')} ms drawn at 1/${drag.divisors.join(', 1/')} resolution`);
    check(drag.after === 1, 'the frame after the drag is full resolution');
  }
  if (state.view) {
    // A dropped .glb (textured: base colour, metallic-roughness, normal map) drawn as
    // `glint render` draws the file.
    const glb = 'tests/references/gltf/textured.glb';
    const loaded = await view.page.evaluate(async (b64) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      await window.glint.drop([new File([bytes], 'textured.glb')]);
      return document.getElementById('message').textContent;
    }, readFileSync(join(root, glb)).toString('base64'));
    check(loaded.startsWith('loaded textured.glb'), `dropping a .glb loads it: "${loaded}"`);
    await compareWithNative(view.page, glb, 'textured.glb');
  }
  check(view.errors.length === 0, `no console errors (view): ${JSON.stringify(view.errors)}`);
  await view.page.close();

  // --- Budgets that need no adapter ---
  const wasm = readFileSync(join(site, 'pkg', 'glint_web_bg.wasm'));
  budgets.wasm_bytes = wasm.length;
  budgets.wasm_gzip_bytes = gzipSync(wasm, { level: 9 }).length;
  check(budgets.wasm_gzip_bytes <= 10e6, `.wasm ${(budgets.wasm_gzip_bytes / 1e6).toFixed(2)} MB gzip (≤ 10 MB)`);
} finally {
  console.log('budgets ' + JSON.stringify(budgets));
  await browser.close();
  server.close();
  if (process.env.GLINT_WEB_KEEP) console.log(`kept ${work}`); else rmSync(work, { recursive: true, force: true });
}
if (failures > 0) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
