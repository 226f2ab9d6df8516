# Sourced by scripts/test.sh and scripts/run.sh: installs the Debian packages glint needs
# when they are missing (as root, with apt-get), and finds cargo.
#   gcc                          C compiler for crates that build C
#   mesa-vulkan-drivers, libvulkan1   Mesa's software Vulkan (llvmpipe) for wgpu
#   libegl1, libegl-mesa0, libgl1-mesa-dri   Mesa's OpenGL (llvmpipe) for wgpu's GL backend
#   xvfb, xauth                  a virtual display for the viewer test
APT_PACKAGES=(gcc mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri xvfb xauth)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "glint: missing Debian packages ${missing[*]}; run as root or install them" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
  if [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
  else
    echo "glint: cargo not found; install a Rust toolchain (1.85 or later) first" >&2
    exit 1
  fi
fi

# clippy and rustfmt for the test command's lint and format checks (rustup components).
for component in clippy rustfmt; do
  tool=$([ "$component" = clippy ] && echo "cargo clippy" || echo "cargo fmt")
  if ! $tool --version >/dev/null 2>&1 && command -v rustup >/dev/null 2>&1; then
    rustup component add "$component" >/dev/null 2>&1 || true
  fi
done

# Mesa's device-select layer warns about XDG_RUNTIME_DIR on headless machines; harmless.
export NODEVICE_SELECT=1
