#!/usr/bin/env bash
# The web page (crates/glint-web, docs/web.md): installs what the build needs (the wasm32
# target with rustup, wasm-bindgen-cli of the crate's wasm-bindgen version with cargo),
# builds the .wasm, writes the static site to target/web and serves it on
# http://localhost:${GLINT_WEB_PORT:-8080} (scripts/web-serve.mjs, node).
#   bash scripts/web.sh            build and serve
#   bash scripts/web.sh --build    build only (the browser test does this)
set -euo pipefail
cd "$(dirname "$0")/.."
# The wasm-bindgen of Cargo.lock; the CLI must be the same version.
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$version" ]; then
  # Not --locked: the CLI's own lock file names crates the registry mirror lags behind.
  cargo install wasm-bindgen-cli --version "=$version"
fi
cargo build --release --locked -p glint-web --target wasm32-unknown-unknown
site=target/web
rm -rf "$site.tmp"
mkdir -p "$site.tmp/assets"
wasm-bindgen --target web --no-typescript --out-dir "$site.tmp/pkg" \
  target/wasm32-unknown-unknown/release/glint_web.wasm
cp crates/glint-web/www/* "$site.tmp/"
cp assets/venice_sunset_1k.hdr "$site.tmp/assets/"
rm -rf "$site"
mv "$site.tmp" "$site"
echo "glint web: built $site ($(du -h "$site/pkg/glint_web_bg.wasm" | cut -f1) of wasm)" >&2
if [ "${1:-}" != "--build" ]; then
  exec node scripts/web-serve.mjs "$site" "${GLINT_WEB_PORT:-8080}"
fi
