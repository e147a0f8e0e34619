#!/usr/bin/env bash
# Builds the web editor into build/web/: a folder of static files (index.html, bricklayer.js,
# bricklayer.wasm, web/*.js, icons/, the service worker sw.js and its sw-version.js) that any
# static server can serve. Needs emscripten and the imgui + SDL2 sources
# (source tools/lib/deps.sh && deps_web). Usage: build-web.sh [Release|Debug]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_TYPE="${1:-Release}"
OUT="$ROOT/build/web"
# Debian's emcc needs node to find acorn etc. for -O1 and higher; keep Debian's frozen EM_CACHE.
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
JOBS="${BL_JOBS:-2}"

bash "$ROOT/tools/lib/build-sdl2-wasm.sh"

if [ ! -f "$OUT/build.ninja" ]; then
  echo "== configuring the web build ($BUILD_TYPE) in build/web"
  nice emcmake cmake -S "$ROOT" -B "$OUT" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" \
    -DBL_BUILD_TESTS=OFF -DBL_BUILD_APP=ON >/dev/null
fi
echo "== building the web editor"
nice cmake --build "$OUT" -j "$JOBS"

for f in index.html bricklayer.js bricklayer.wasm bricklayer-export.js bricklayer-export.wasm web/bricklayer-api.js sw.js sw-version.js manifest.webmanifest icons/icon-512.png; do
  [ -f "$OUT/$f" ] || { echo "build-web: $OUT/$f is missing" >&2; exit 1; }
done
wasm_gz=$(gzip -9c "$OUT/bricklayer.wasm" | wc -c)
js_gz=$(gzip -9c "$OUT/bricklayer.js" | wc -c)
echo "== build/web ready: bricklayer.wasm $(wc -c <"$OUT/bricklayer.wasm") B ($wasm_gz gzipped), bricklayer.js $(wc -c <"$OUT/bricklayer.js") B ($js_gz gzipped)"
