#!/usr/bin/env bash
# The test command: installs what the test suite needs on a fresh Debian 12 machine
# (scripts/packages.sh), then checks formatting, lints and API docs, runs every test (doctests
# included), runs the examples, and checks that a headless build links no window crate.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step prints the seconds since the start, so a slow CI run shows where time went.
step() { echo "== test.sh: $1 (at ${SECONDS} s)" >&2; }
step "packages"
source scripts/packages.sh

# node and npm for the engine tests (three.js, ktx-parse run in node:
# crates/glint/tests/engines.rs), and the npm packages pinned by tests/engines/package-lock.json.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "glint: node and npm are missing; run as root or install them" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm
fi
step "npm"
npm ci --prefix tests/engines --no-audit --no-fund --loglevel=error

step "fmt, clippy"
if cargo fmt --version >/dev/null 2>&1 && cargo clippy --version >/dev/null 2>&1; then
  cargo fmt --all --check
  cargo clippy --workspace --all-targets --locked -- -D warnings
else
  echo "skipping fmt and clippy: rustup components rustfmt/clippy are not installed" >&2
fi
# Every public item is documented (missing_docs in every library crate) and the docs'
# links resolve.
step "doc"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked

# Tests that read ../shared, or need a GPU adapter or xvfb-run, skip with a message when
# those are absent, except under CI=true, where they fail.
# Both tiers: the fast one (what plain `cargo test` runs) and the validation tier behind
# GLINT_SLOW_TESTS=1 (glint_core::testing::skip_slow_tests).
export GLINT_SLOW_TESTS=1
step "tests"
cargo test --release --workspace --locked "$@"
# The GPU tests again on wgpu's OpenGL backend (Mesa llvmpipe GL): the agreement test,
# coverage fallback, error capture, GPU bake (the CLI's OpenGL render is in
# crates/glint/tests/realtime.rs).
step "glint-gpu tests on OpenGL"
WGPU_BACKEND=gl cargo test --release -p glint-gpu --locked "$@"

# Bevy's own KTX2 loader on --target bevy bundles (tests/bevy: outside the workspace, its
# Bevy build is long): cube views, filterable formats, the mip chains bake.json lists.
step "Bevy's loader"
bevy_out=target/bevy-check
rm -rf "$bevy_out"
for format in rgba16f rgb9e5 r11g11b10f; do
  target/release/glint bake assets/venice_sunset_1k.hdr -o "$bevy_out/$format" \
    --target bevy --format "$format" --size 64 --samples 64 -q
done
cargo run --locked --manifest-path tests/bevy/Cargo.toml -- \
  "$bevy_out/rgba16f" "$bevy_out/rgb9e5" "$bevy_out/r11g11b10f"

# The examples of the front door (docs in crates/glint/examples/).
step "examples"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
cargo run --release --locked -q -p glint --example sh_lighting
cargo run --release --locked -q -p glint --example trace_scene -- paper-glass "$out/trace.exr"
if [ "${CI:-}" = "true" ] || cargo run --release --locked -q -p glint -- render --size 8x8 \
    --cube-size 4 --samples 1 -q -o "$out/probe.png" 2>/dev/null; then
  cargo run --release --locked -q -p glint --example render_realtime -- "$out/realtime.png"
else
  echo "skipping the render_realtime example: no GPU adapter"
fi

# The web page (crates/glint-web, docs/web.md): the .wasm and the site built by
# scripts/web.sh (it installs the wasm32 target and the matching wasm-bindgen-cli), then
# driven in Debian's chromium by tests/web/browser.mjs (playwright-core, pinned by
# tests/web/package-lock.json; python3's zipfile reads the downloaded .zip).
step "web page"
web_missing=()
for p in chromium python3; do
  dpkg -s "$p" >/dev/null 2>&1 || web_missing+=("$p")
done
if [ ${#web_missing[@]} -gt 0 ] && [ "$(id -u)" -eq 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${web_missing[@]}"
  web_missing=()
fi
if [ ${#web_missing[@]} -gt 0 ] && [ "${CI:-}" != "true" ]; then
  echo "skipping the web page test: ${web_missing[*]} missing (run as root to install)" >&2
else
  npm ci --prefix tests/web --no-audit --no-fund --loglevel=error
  bash scripts/web.sh --build
  node tests/web/browser.mjs
fi

step "headless dependency check"
# A headless build (no `viewer` feature) must not link winit or egui.
if cargo tree --locked -p glint --no-default-features -e normal | grep -E ' (winit|egui)' ; then
  echo "error: glint without the viewer feature still depends on a window crate" >&2
  exit 1
fi
step "done"
