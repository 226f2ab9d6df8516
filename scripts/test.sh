#!/usr/bin/env bash
# The test command: installs what the test suite needs on a fresh Debian 12 machine
# (scripts/packages.sh), then runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/packages.sh

# Tests that read ../shared, or need a GPU adapter or xvfb-run, skip with a message when
# those are absent, except under CI=true, where they fail.
cargo test --release --workspace --locked "$@"
