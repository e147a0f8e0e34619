#!/usr/bin/env bash
# Installs what the build and tests need, only what is missing (Debian packages,
# Debian source packages for the wasm build, npm packages). Sourced by tools/run,
# tools/test and tools/bench; safe to run again.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"

APT_NATIVE=(cmake ninja-build g++ clang libclang-rt-14-dev pkg-config libsdl2-dev libglm-dev catch2 libtinyobjloader-dev libimgui-dev admesh libosd-dev nlohmann-json3-dev libfmt-dev libfast-float-dev lib3mf-dev libtinygltf-dev libstb-dev)
APT_WEB=(emscripten chromium python3)

apt_missing() {
  local missing=()
  for p in "$@"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
  echo "${missing[@]:-}"
}

SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
APT_UPDATED=0
apt_install() {
  local missing; missing=$(apt_missing "$@")
  [ -z "$missing" ] && return 0
  echo "== installing Debian packages: $missing"
  if [ $APT_UPDATED -eq 0 ]; then $SUDO apt-get update -qq; APT_UPDATED=1; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
}

# Sources of imgui and SDL2 for the wasm build, from Debian source packages, into build/deps/src.
fetch_sources() {
  local dst="$ROOT/build/deps/src"
  [ -f "$dst/imgui/imgui.cpp" ] && [ -f "$dst/sdl2/include/SDL.h" ] && return 0
  mkdir -p "$dst/dl"
  if ! ls /etc/apt/sources.list.d/*.sources 2>/dev/null | xargs grep -lq '^Types: deb-src' 2>/dev/null; then
    echo "== enabling deb-src (derived from the existing Debian entry)"
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources | $SUDO tee /etc/apt/sources.list.d/bricklayer-src.sources >/dev/null
    APT_UPDATED=0
  fi
  if [ $APT_UPDATED -eq 0 ]; then $SUDO apt-get update -qq; APT_UPDATED=1; fi
  apt_install dpkg-dev
  (cd "$dst/dl" && apt-get source -qq --download-only -o APT::Sandbox::User=root imgui libsdl2 >/dev/null)
  rm -rf "$dst/imgui" "$dst/sdl2"
  dpkg-source -q -x "$(ls "$dst"/dl/imgui_*.dsc | head -1)" "$dst/imgui" >/dev/null
  dpkg-source -q -x "$(ls "$dst"/dl/libsdl2_*.dsc | head -1)" "$dst/sdl2" >/dev/null
}

# One npm project for every test that needs Node: tests/package.json (Playwright, gltf-validator,
# three.js, whose loaders are independent readers of our exports).
npm_install() {
  if [ ! -d "$ROOT/tests/node_modules/playwright-core" ] || [ ! -d "$ROOT/tests/node_modules/gltf-validator" ] || [ ! -d "$ROOT/tests/node_modules/three" ]; then
    echo "== installing npm packages (tests/package.json)"
    (cd "$ROOT/tests" && { npm ci --no-audit --no-fund --silent 2>/dev/null || npm install --no-audit --no-fund --silent; })
  fi
}

deps_native() { apt_install "${APT_NATIVE[@]}"; }
deps_web() { apt_install "${APT_WEB[@]}"; fetch_sources; }
deps_all() { deps_native; deps_web; npm_install; }
