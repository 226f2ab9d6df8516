#!/usr/bin/env bash
# Frame and bake timings on a lent device machine (a real GPU): run there with the release
# binary built here carried along (target/release/glint), e.g. through the device tool's
# `carry`. Writes $OUT/frame.json (`glint bench frame --json`), $OUT/bake.json (the GPU
# bake and the CPU bake of the bundled map, wall seconds, same run) and $OUT/adapter.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-.}"
export NODEVICE_SELECT=1
bin=./target/release/glint
[ -x "$bin" ] || { echo "device-bench.sh: build first (cargo build --release)" >&2; exit 1; }
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader > "$out/adapter.txt" 2>/dev/null || true
"$bin" bench frame --json --frames 60 > "$out/frame.json"
cat "$out/frame.json"
# The bake: the bundled 1k map to the default bundle (256² cube, SH, DFG), on the GPU
# (--gpu: the SH projection and the prefilter as compute passes) and on the CPU, each
# twice, alternating; wall seconds of each run.
map=assets/venice_sunset_1k.hdr
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=()
for round in 1 2; do
  for mode in gpu cpu; do
    flag=(); [ "$mode" = gpu ] && flag=(--gpu)
    t0=$(date +%s.%N)
    "$bin" bake "$map" -o "$work/$mode" "${flag[@]}" > /dev/null
    t1=$(date +%s.%N)
    runs+=("{\"mode\": \"$mode\", \"round\": $round, \"seconds\": $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')}")
  done
done
(IFS=,; echo "{\"map\": \"$map\", \"runs\": [${runs[*]}]}") > "$out/bake.json"
cat "$out/bake.json"
