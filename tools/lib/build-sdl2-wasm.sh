#!/usr/bin/env bash
# Builds SDL2 (Debian source package, build/deps/src/sdl2) for WebAssembly into
# build/deps/sdl2-wasm/{libSDL2.a,include/}: compiles the sources directly with emcc and
# SDL's stock include/SDL_config_emscripten.h (~1 min on 2 cores; no CMake configure).
# Idempotent: does nothing when libSDL2.a exists. Needs emscripten and the source
# (source tools/lib/deps.sh && deps_web).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SRC="$ROOT/build/deps/src/sdl2"
OUT="$ROOT/build/deps/sdl2-wasm"
[ -f "$OUT/libSDL2.a" ] && exit 0
[ -f "$SRC/include/SDL.h" ] || { echo "build-sdl2-wasm: no SDL2 source in $SRC (run deps_web)" >&2; exit 1; }
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
JOBS="${BL_JOBS:-2}"

DIRS=". atomic audio audio/emscripten audio/disk audio/dummy cpuinfo dynapi events file
filesystem/emscripten haptic haptic/dummy hidapi joystick joystick/emscripten joystick/virtual
libm loadso/dlopen locale locale/emscripten misc misc/emscripten power power/emscripten render
render/* sensor sensor/dummy stdlib thread thread/generic timer timer/unix video video/emscripten
video/dummy video/offscreen video/yuv2rgb"

TMP="$OUT.tmp"
rm -rf "$TMP"; mkdir -p "$TMP/obj"
echo "== building SDL2 for wasm into $OUT"
start=$(date +%s)
(
  cd "$SRC/src"
  for d in $DIRS; do ls $d/*.c 2>/dev/null || true; done
) | sort -u > "$TMP/sources.txt"
# One object per source; names made unique from the path.
cd "$SRC/src"
xargs -P "$JOBS" -I{} sh -c 'o=$(echo "{}" | sed "s#^\./##; s#/#_#g; s#\.c\$#.o#"); nice emcc -O2 -w -I../include -idirafter video/khronos -c "{}" -o "'"$TMP"'/obj/$o"' < "$TMP/sources.txt"
emar rcs "$TMP/libSDL2.a" "$TMP"/obj/*.o
mkdir -p "$TMP/include"
cp "$SRC"/include/*.h "$TMP/include/"
cp "$SRC/include/SDL_config_emscripten.h" "$TMP/include/SDL_config.h"
rm -rf "$TMP/obj" "$OUT"
mv "$TMP" "$OUT"
echo "== SDL2 wasm: $(ls -s "$OUT/libSDL2.a" | cut -d' ' -f1) KB, $(( $(date +%s) - start )) s"
