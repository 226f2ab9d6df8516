#!/usr/bin/env bash
# The test command: installs what the test suite needs on a fresh Debian 12 machine
# (as root, with apt-get, only for what is missing), then runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian packages the tests need: a C compiler, Mesa's software Vulkan (llvmpipe) for the
# wgpu renderer and GPU baking, and Xvfb for the viewer test.
APT_PACKAGES=(gcc mesa-vulkan-drivers libvulkan1 xvfb xauth)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "test.sh: missing Debian packages ${missing[*]}; run as root or install them" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
  if [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
  else
    echo "test.sh: cargo not found; install a Rust toolchain (1.85 or later) first" >&2
    exit 1
  fi
fi

# Mesa's device-select layer warns about XDG_RUNTIME_DIR on headless machines; harmless.
export NODEVICE_SELECT=1

# Tests that read ../shared, or need a GPU adapter or xvfb-run, skip with a message when
# those are absent, except under CI=true, where they fail.
cargo test --release --workspace --locked "$@"
