#!/usr/bin/env bash
# Installs every build, test and benchmark dependency of raystream from Debian 12 packages.
set -euo pipefail
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake ninja-build pkg-config git \
  libglm-dev libtinygltf-dev libopenexr-dev libgtest-dev libgmock-dev libembree-dev libtbb-dev \
  libcli11-dev libstb-dev libtinyobjloader-dev libbenchmark-dev nlohmann-json3-dev \
  clang libclang-rt-14-dev gnuplot-nox parallel \
  embree-tools  # Embree's tutorial `pathtracer`: only the benchmark's reference (bench section 9)
