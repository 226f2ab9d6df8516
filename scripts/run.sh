#!/usr/bin/env bash
# The main job: installs what glint needs on a fresh Debian 12 machine
# (scripts/packages.sh), then renders the default scene (`paper`: the teapot and the glass
# balls under the bundled map) with the real-time renderer to glint.png. Arguments go to
# `glint render` (e.g. --scene paper-glass -o glass.png).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/packages.sh
cargo run --release --locked -- render "$@"
