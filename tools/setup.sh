#!/usr/bin/env bash
# The README's two commands: installs the Debian packages knurl needs (only those missing),
# configures and builds into build/, then
#   tools/setup.sh render   renders the default scene to knurl.png
#   tools/setup.sh test     runs the whole test suite through CTest, then tools/sanitize.sh: the whole
#                           suite again built with clang's AddressSanitizer + UndefinedBehaviorSanitizer,
#                           and the ThreadSanitizer run of the raster tests. What .ci/run does.
#                           The ASan + UBSan build and run add about 8 minutes on 2 cores
#                           (README, Robustness).
# A fresh Debian 12 machine needs nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-build}
case "$mode" in
  build|render|test) ;;
  *) echo "usage: tools/setup.sh [build|render|test]" >&2; exit 2 ;;
esac

# clang and its sanitizer runtime (which clang only recommends): the ASan + UBSan build, the fuzzers.
packages=(
  cmake g++ clang libclang-rt-14-dev make pkg-config
  libglm-dev libopenimageio-dev openimageio-tools catch2 libhwy-dev libtbb-dev libbenchmark-dev
  libcli11-dev libtinyobjloader-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  fonts-dejavu-core
  libegl-dev libgl-dev libgl1-mesa-dri
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build_type=${KNURL_BUILD_TYPE:-Release}
cmake -S . -B build -DCMAKE_BUILD_TYPE="$build_type" >/dev/null
cmake --build build -j"$(nproc)"

case "$mode" in
  render)
    build/knurl render -o knurl.png
    echo "setup: wrote $(pwd)/knurl.png" ;;
  test)
    ctest --test-dir build --output-on-failure -j"$(nproc)"
    tools/sanitize.sh all ;;
esac
