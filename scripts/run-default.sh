#!/usr/bin/env bash
# Installs what is missing, builds, and runs the bundled default scene into a new directory
# runs/default-<date-time>/ (completed results are never overwritten, so each run gets its own).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
build/stribeck run cases/default.toml --set output.directory="runs/default-$(date +%Y%m%d-%H%M%S)" "$@"
