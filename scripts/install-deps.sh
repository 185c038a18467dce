#!/usr/bin/env bash
# Installs the Debian 12 packages Stribeck builds and tests with. Idempotent: when every package is
# already present it only runs dpkg-query and exits within a second.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev            # small dense blocks (3x3, 6x6, 12x12)
  libsuitesparse-dev       # CHOLMOD direct solver (AMD and METIS orderings)
  libopenblas0-serial      # single-threaded BLAS under CHOLMOD: threaded BLAS measured slower at these sizes (DESIGN §7)
  petsc-dev                # PETSc KSP iterative backend (issue 4)
  libhdf5-dev              # H5MD-style results
  catch2                   # unit tests (v2)
  libtoml11-dev            # scene files: a maintained TOML parser with line-accurate error messages
  libcli11-dev             # command line: subcommands and repeatable --set without hand-written parsing
  nlohmann-json3-dev       # summary.json: correct escaping and number formatting for free
  python3-h5py python3-matplotlib  # analysis and plotting scripts only (tools/), never the engine
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
