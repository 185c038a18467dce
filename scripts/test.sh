#!/usr/bin/env bash
# The whole default test suite: installs what is missing, builds, runs CTest without the long labels.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
cd build && ctest --output-on-failure --progress -LE "stability|bench|slurm" -j 2
