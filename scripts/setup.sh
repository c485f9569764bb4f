#!/usr/bin/env bash
# Installs everything cylacc builds, tests, benchmarks and packages with (`cpack -G DEB` asks
# dpkg-shlibdeps, from dpkg-dev, and `file` for the tools' dependencies), on Debian 12, as root.
# Idempotent: a second run installs nothing new and finishes in seconds.
#   scripts/setup.sh            Debian packages + the Python test virtualenv (.venv)
#   scripts/setup.sh --no-venv  Debian packages only
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

packages=(
  build-essential cmake ninja-build pkg-config git
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libopenmesh-dev
  libembree-dev libtbb-dev libopenexr-dev libimath-dev
  zlib1g-dev libzstd-dev libxxhash-dev libpugixml-dev libpng-dev nlohmann-json3-dev
  libhdf5-dev libcgns-dev
  libfreetype-dev fonts-dejavu-core
  catch2
  mesa-vulkan-drivers libvulkan-dev glslc glslang-tools spirv-tools vulkan-tools vulkan-validationlayers
  python3 python3-venv python3-pip python3-dev
  clang libclang-rt-14-dev time valgrind
  dpkg-dev file
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm run the Kaitai Struct compiler; any install that provides both commands will do
# (Debian's nodejs and npm packages conflict with some other distributions of Node).
command -v node >/dev/null && command -v npm >/dev/null || missing+=(nodejs npm)
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup: Debian packages already installed"
fi

# The Kaitai Struct compiler (npm; JavaScript API only) turns schemas/cylacc.ksy into the
# third-party parser the tests check the archive against.
tools="$here/schemas/tools"
if [[ ! -f "$tools/node_modules/.cylacc-lock" ]] || ! cmp -s "$tools/package-lock.json" "$tools/node_modules/.cylacc-lock"; then
  echo "setup: installing the Kaitai Struct compiler into schemas/tools/node_modules"
  npm ci --prefix "$tools" --no-audit --no-fund --loglevel=error >/dev/null
  cp "$tools/package-lock.json" "$tools/node_modules/.cylacc-lock"
else
  echo "setup: Kaitai Struct compiler up to date"
fi

if [[ "${1:-}" != "--no-venv" ]]; then
  venv="$here/.venv"
  stamp="$venv/.cylacc-requirements"
  if [[ ! -f "$stamp" ]] || ! cmp -s "$here/scripts/requirements.txt" "$stamp"; then
    echo "setup: creating Python virtualenv $venv"
    /usr/bin/python3 -m venv "$venv"
    "$venv/bin/pip" install -q --upgrade pip
    "$venv/bin/pip" install -q -r "$here/scripts/requirements.txt"
    cp "$here/scripts/requirements.txt" "$stamp"
  else
    echo "setup: Python virtualenv up to date"
  fi
fi
