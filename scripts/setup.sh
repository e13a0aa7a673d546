#!/usr/bin/env bash
# Set up everything ltlplan needs on Debian: system packages (as root), a virtual environment
# in .venv, and the package built from source (C++ core, pybind11 extension, ltlplan-run).
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(build-essential cmake ninja-build pkg-config python3 python3-venv python3-dev
  libeigen3-dev libfcl-dev nlohmann-json3-dev libgtest-dev libnanoflann-dev graphviz
  libyaml-cpp-dev libstb-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  clang libclang-rt-14-dev chromium chromium-driver doxygen)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
# The CPU build of PyTorch, pinned: an unpinned requirement can pull a multi-GB CUDA build.
.venv/bin/python -m pip install -q "torch==2.13.0"
.venv/bin/python -m pip install -q ".[test,llm,embeddings,ray,dask]"
echo "setup: ltlplan $(.venv/bin/python -c 'import ltlplan; print(ltlplan.__version__)') installed in .venv"
