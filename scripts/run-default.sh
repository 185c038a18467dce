#!/usr/bin/env bash
# Installs what is missing, builds, and runs the bundled default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
build/stribeck run cases/default.toml "$@"
