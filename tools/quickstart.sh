#!/usr/bin/env bash
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
#
# The README's quick start on a fresh Debian 12 machine:
#   tools/quickstart.sh demo   install what is missing, build, render the
#                              default scene and a plug-in texture to out/
#   tools/quickstart.sh test   install what is missing, build, run every test
# Packages are installed with apt-get as root, or through sudo; the script
# names each package before it installs it.  The build goes to build/.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${GARDNER_BUILD:-$here/build}"
jobs="${GARDNER_JOBS:-2}"

# Debian 12 packages: the toolchain, OpenImageIO (library and oiiotool,
# iinfo, idiff, maketx, testtex), OpenColorIO, OpenEXR/Imath, GLM, Catch2,
# JSON, libnoise (the benchmark's peer), Debian's Python with numpy,
# OpenImageIO bindings and matplotlib (gardner-aa's plots) for the tools and
# the end-to-end tests, time (the setup benchmark), and Slurm with munge
# (tools/gardner-slurm, whose test starts a private single-node cluster),
# POV-Ray and Blender (Cycles) (the single- and multiple-scattering
# references of tools/gardner-povray),
# help2man (the build makes the programs' man pages from their --help,
# tools/man/) and man-db (test_man_pages renders them with man -l).
# tests/e2e/test_install_steps.py fails naming any
# package that a test, tool or build step uses and this list (or .ci/run's)
# does not bring.
packages=(
    cmake g++ make pkg-config git
    libopenimageio-dev openimageio-tools
    libopencolorio-dev opencolorio-tools libopenexr-dev libimath-dev
    libglm-dev catch2 nlohmann-json3-dev libnoise-dev
    python3 python3-numpy python3-openimageio python3-matplotlib time
    munge slurmctld slurmd slurm-client povray blender help2man man-db
)

usage() {
    echo "usage: $0 demo|test" >&2
    exit 2
}

install_packages() {
    local missing=()
    for p in "${packages[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null \
            | grep -q "install ok installed" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    local sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || {
            echo "quickstart: need root or sudo to install: ${missing[*]}" >&2
            exit 1
        }
        sudo=(sudo)
    fi
    echo "quickstart: installing Debian packages: ${missing[*]}"
    "${sudo[@]}" apt-get update -q
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q \
        --no-install-recommends "${missing[@]}"
}

# Configure and build in $build: every target, or only those named.
build_project() {
    echo "quickstart: building in $build${*:+ (targets: $*)}"
    # Configured once; later runs build incrementally (CMake reconfigures by
    # itself when a CMakeLists.txt changes).
    [ -f "$build/CMakeCache.txt" ] \
        || cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
    local targets=()
    for t in "$@"; do targets+=(--target "$t"); done
    cmake --build "$build" -j "$jobs" "${targets[@]}"
}

demo() {
    local out="$here/out"
    mkdir -p "$out"
    # The compositor's built-in default scene: a sky plane and a cumulus
    # group of ellipsoids under a sun.
    "$build/tools/gardner-composite/gardner-composite" --default-scene \
        -o "$out/clouds.exr" -o "$out/clouds.png"
    echo "quickstart: wrote $out/clouds.exr (composite, layers, Z) and" \
        "$out/clouds.png (sRGB display)"
    # The plug-in's plane view through oiiotool, and a preview: cloud colour
    # 0.55 + 0.45·T with opacity 1 - TR over a blue sky, in 8 bits.
    export OIIO_LIBRARY_PATH="$build/plugins${OIIO_LIBRARY_PATH:+:$OIIO_LIBRARY_PATH}"
    local name="gardner:res=1024x512:seed=3"
    oiiotool "$name" -d float -o "$out/sky.exr"
    oiiotool "$out/sky.exr" --ch "R=T,G=T,B=T" --mulc 0.45 --addc 0.55 \
        "$out/sky.exr" --ch "R=TR,G=TR,B=TR" --invert --mul \
        "$out/sky.exr" --ch "R=TR,G=TR,B=TR" --mulc 0.22,0.42,0.78 --add \
        -d uint8 -o "$out/sky.png"
    echo "quickstart: wrote $out/sky.exr (channels T, TR of $name) and" \
        "$out/sky.png"
}

[ $# -eq 1 ] || usage
case "$1" in
demo)
    install_packages
    build_project gardner-composite gardner.imageio  # what demo runs
    demo
    ;;
test)
    install_packages
    build_project
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
    ;;
*) usage ;;
esac
