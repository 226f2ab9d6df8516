// The page: the panel, the orbit camera, dropped files, the bake download and the SH text,
// over glint-web's wasm (pkg/glint_web.js, written by scripts/web.sh). window.glint holds
// what the browser test reads (tests/web/browser.mjs): readiness, the first-frame time,
// messages, and helpers that draw and read back the canvas in the same task.
import init, { Viewer, provide_file, forget_dropped, bake_zip, sh_text, describe_map } from './pkg/glint_web.js';

const BUNDLED_MAP = 'assets/venice_sunset_1k.hdr';
const $ = (id) => document.getElementById(id);
const canvas = $('canvas');
const state = {
  viewer: null,
  environment: BUNDLED_MAP,
  meshScene: null,
  dirty: true,
  frameMs: [],
  busy: false,
};
const hooks = {
  ready: false,
  startedAt: performance.now(),
  firstFrameMs: null,
  messages: [],
  lastBake: null,
  // Milliseconds since the page started at each step of the start-up.
  timeline: {},
};
const mark = (step) => { hooks.timeline[step] = performance.now() - hooks.startedAt; };
window.glint = hooks;

function message(text, isError = false) {
  const m = $('message');
  m.textContent = text;
  m.className = isError ? 'error' : '';
  hooks.messages.push({ text, error: isError });
}

function errorText(e) {
  return e && e.message ? e.message : String(e);
}

/// The panel as glint-web's PageOptions (crates/glint-web/src/options.rs).
function options() {
  const ground = $('ground').value;
  return {
    scene: state.meshScene ?? $('scene').value,
    environment: state.environment,
    width: canvas.width,
    height: canvas.height,
    sh_order: Number($('sh_order').value),
    specular: $('specular').value,
    fis_samples: 64,
    extract_lights: $('extract_lights').value,
    shadows: $('shadows').checked,
    prt: $('prt').checked,
    ground: ground === '' ? null : Number(ground),
    exposure_ev: Number($('exposure_ev').value),
    tonemap: $('tonemap').value,
    skybox: $('skybox').checked,
    rotation_deg: Number($('rotation_deg').value),
    msaa: Number($('msaa').value),
  };
}

/// Settings in the page's address (?size=640x360&scene=paper-glass&msaa=1&prt=0&...):
/// the panel's fields by id, and the canvas size.
function fromAddress() {
  const q = new URLSearchParams(location.search);
  for (const [k, v] of q) {
    if (k === 'size') {
      const m = /^(\d+)x(\d+)$/.exec(v);
      if (m) { canvas.width = Number(m[1]); canvas.height = Number(m[2]); }
      continue;
    }
    const el = $(k);
    if (!el) continue;
    if (el.type === 'checkbox') el.checked = v === '1' || v === 'true'; else el.value = v;
  }
}

/// Runs `work` after the page has painted `label` (the bakes block the page's thread).
function busy(label, work) {
  if (state.busy) return Promise.resolve();
  state.busy = true;
  message(label);
  return new Promise((resolve) => {
    requestAnimationFrame(() => setTimeout(() => {
      try {
        work();
      } catch (e) {
        message(errorText(e), true);
      } finally {
        state.busy = false;
        state.dirty = true;
        resolve();
      }
    }, 0));
  });
}

function applyOptions(label) {
  return busy(label, () => {
    state.viewer.set_options(JSON.stringify(options()));
    describe();
    message('');
  });
}

function describe() {
  $('scene-text').textContent = state.viewer.describe_scene();
  $('map-name').textContent = 'map: ' + state.environment.replace(/^dropped\//, '');
}

function draw() {
  const ms = state.viewer.draw();
  state.frameMs.push(ms);
  if (state.frameMs.length > 30) state.frameMs.shift();
  const mean = state.frameMs.reduce((a, b) => a + b, 0) / state.frameMs.length;
  const d = state.viewer.resolution_divisor();
  $('frame-time').textContent = `${mean.toFixed(1)} ms/frame` + (d > 1 ? ` at 1/${d} resolution while moving` : '');
  if (hooks.firstFrameMs === null) hooks.firstFrameMs = performance.now() - hooks.startedAt;
}

function loop() {
  if (state.dirty && !state.busy) {
    state.dirty = false;
    try {
      draw();
    } catch (e) {
      message(errorText(e), true);
    }
  }
  requestAnimationFrame(loop);
}

/// Draws a frame and reads the canvas back in the same task (a WebGPU canvas is cleared
/// once the task that drew it ends): a PNG data URL.
hooks.drawAndRead = () => {
  draw();
  return canvas.toDataURL('image/png');
};
/// Drags the camera for `n` frames (5 px each), then releases it: the divisors the frames
/// were drawn at, the frame times, and the divisor of the frame after release.
hooks.dragFrames = async (n) => {
  const divisors = [];
  const times = [];
  state.viewer.set_moving(true);
  for (let i = 0; i < n; i++) {
    state.viewer.turn(5, 0);
    times.push(state.viewer.draw());
    divisors.push(state.viewer.resolution_divisor());
    await new Promise((r) => requestAnimationFrame(() => r()));
  }
  state.viewer.set_moving(false);
  state.viewer.draw();
  return { divisors, times, after: state.viewer.resolution_divisor() };
};
hooks.setOptions = (patch) => {
  for (const [k, v] of Object.entries(patch)) {
    const el = $(k);
    if (el.type === 'checkbox') el.checked = v; else el.value = String(v);
  }
  return applyOptions('preparing the scene…');
};
hooks.bake = (target) => {
  $('target').value = target;
  return bake();
};
hooks.drop = (files) => dropFiles(files);

function bake() {
  const target = $('target').value;
  return busy(`baking for ${target}… (single-threaded in the page)`, () => {
    const t0 = performance.now();
    const zip = bake_zip(state.environment, target);
    const ms = performance.now() - t0;
    const stem = state.environment.split('/').pop().replace(/\.[^.]*$/, '');
    const name = `${stem}-${target}.zip`;
    hooks.lastBake = { target, ms, name, bytes: zip };
    const url = URL.createObjectURL(new Blob([zip], { type: 'application/zip' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = name;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
    message(`baked ${name} in ${(ms / 1000).toFixed(1)} s`);
  });
}

function showSh(format) {
  try {
    $('sh-text').value = sh_text(state.environment, format);
  } catch (e) {
    message(errorText(e), true);
  }
}

const MAP = /\.(hdr|exr|pfm)$/i;
const MESH = /\.(obj|glb|gltf)$/i;

/// Provides every dropped file under dropped/ (a .gltf finds its .bin and textures
/// there), then loads the map and/or mesh among them; on an error the old scene stays.
async function dropFiles(files) {
  const list = Array.from(files);
  const map = list.find((f) => MAP.test(f.name));
  const mesh = list.find((f) => MESH.test(f.name));
  if (!map && !mesh) {
    message(`${list.map((f) => f.name).join(', ')}: not a map (.hdr, .exr, .pfm) or a mesh (.obj, .glb, .gltf)`, true);
    return;
  }
  const previous = { environment: state.environment, meshScene: state.meshScene };
  forget_dropped();
  for (const f of list) {
    provide_file('dropped/' + f.name, new Uint8Array(await f.arrayBuffer()));
  }
  if (map) state.environment = 'dropped/' + map.name;
  else if (previous.environment.startsWith('dropped/')) state.environment = BUNDLED_MAP;
  if (mesh) state.meshScene = 'dropped/' + mesh.name;
  else if (previous.meshScene) state.meshScene = null;
  await busy(`loading ${list.map((f) => f.name).join(', ')}…`, () => {
    try {
      if (map) hooks.mapInfo = describe_map(state.environment);
      if (state.viewer) {
        state.viewer.set_options(JSON.stringify(options()));
        describe();
      } else if (mesh) {
        throw new Error(`${mesh.name}: no WebGPU here to draw meshes (the map is still baked)`);
      } else {
        $('map-name').textContent = 'map: ' + hooks.mapInfo;
      }
      message(`loaded ${list.map((f) => f.name).join(', ')}`);
    } catch (e) {
      state.environment = previous.environment;
      state.meshScene = previous.meshScene;
      throw e;
    }
  });
}

/// The baker's controls: they work without WebGPU.
function wireBaker() {
  $('bake').addEventListener('click', bake);
  $('sh-three').addEventListener('click', () => showSh('three'));
  $('sh-filament').addEventListener('click', () => showSh('filament'));
  $('sh-copy').addEventListener('click', () => navigator.clipboard?.writeText($('sh-text').value));
  $('files').addEventListener('change', (e) => dropFiles(e.target.files));
  const stage = $('stage');
  stage.addEventListener('dragover', (e) => { e.preventDefault(); stage.classList.add('drop'); });
  stage.addEventListener('dragleave', () => stage.classList.remove('drop'));
  stage.addEventListener('drop', (e) => {
    e.preventDefault();
    stage.classList.remove('drop');
    dropFiles(e.dataTransfer.files);
  });
}

/// The 3D view's controls.
function wire() {
  for (const id of ['scene', 'sh_order', 'extract_lights', 'prt', 'ground', 'rotation_deg']) {
    $(id).addEventListener('change', () => {
      if (id === 'scene') state.meshScene = null;
      applyOptions('preparing the scene…');
    });
  }
  for (const id of ['specular', 'shadows', 'skybox', 'tonemap']) {
    $(id).addEventListener('change', () => applyOptions(''));
  }
  $('exposure_ev').addEventListener('input', () => applyOptions(''));
  let drag = null;
  // While the camera moves, frames hold 50 ms at a lower resolution; when it stops, one
  // full-resolution frame.
  let still = null;
  const moving = () => {
    state.viewer.set_moving(true);
    clearTimeout(still);
    still = setTimeout(() => { if (!drag) { state.viewer.set_moving(false); state.dirty = true; } }, 150);
  };
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
    state.viewer.set_moving(true);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag || state.busy) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) state.viewer.pan(dx, dy); else state.viewer.turn(dx, dy);
    state.dirty = true;
  });
  canvas.addEventListener('pointerup', () => {
    drag = null;
    state.viewer.set_moving(false);
    state.dirty = true;
  });
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    state.viewer.zoom(-e.deltaY / 100);
    moving();
    state.dirty = true;
  }, { passive: false });
}

async function main() {
  fromAddress();
  await init();
  mark('wasm');
  const response = await fetch(BUNDLED_MAP);
  if (!response.ok) throw new Error(`${BUNDLED_MAP}: ${response.status} ${response.statusText}`);
  provide_file(BUNDLED_MAP, new Uint8Array(await response.arrayBuffer()));
  mark('map fetched');
  wireBaker();
  hooks.mapInfo = describe_map(BUNDLED_MAP);
  $('map-name').textContent = 'map: ' + hooks.mapInfo;
  // ?webgpu=0: the baker alone (also what a browser without WebGPU gets).
  const noView = new URLSearchParams(location.search).get('webgpu') === '0';
  if (noView || !navigator.gpu) {
    $('adapter').textContent = noView
      ? 'the 3D view is off (webgpu=0): baking and SH only'
      : 'this browser has no WebGPU: baking and SH only (use a recent Chrome, Edge or Firefox for the 3D view)';
    hooks.ready = true;
    hooks.view = false;
    return;
  }
  message('preparing the paper scene (bakes the map and the PRT transfer)…');
  await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
  state.viewer = await Viewer.create(canvas, JSON.stringify(options()));
  mark('prepared');
  $('adapter').textContent = state.viewer.adapter();
  hooks.timings = JSON.parse(state.viewer.timings_ms());
  describe();
  message('');
  wire();
  draw();
  mark('first frame recorded');
  await new Promise((r) => requestAnimationFrame(() => r()));
  mark('first frame presented');
  hooks.ready = true;
  hooks.view = true;
  requestAnimationFrame(loop);
}

main().catch((e) => {
  message(errorText(e), true);
  hooks.failed = errorText(e);
});
