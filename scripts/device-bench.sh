#!/usr/bin/env bash
# Frame timings on a lent device machine (a real GPU): run there with the release binary
# built here carried along (target/release/glint), e.g. through the device tool's `carry`.
# Writes $OUT/frame.json (`glint bench frame --json`) and $OUT/adapter.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-.}"
export NODEVICE_SELECT=1
bin=./target/release/glint
[ -x "$bin" ] || { echo "device-bench.sh: build first (cargo build --release)" >&2; exit 1; }
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader > "$out/adapter.txt" 2>/dev/null || true
"$bin" bench frame --json --frames 60 > "$out/frame.json"
cat "$out/frame.json"
