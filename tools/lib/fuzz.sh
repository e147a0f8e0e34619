#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/*.cpp) with clang and runs each for a bounded time.
#   tools/lib/fuzz.sh [SECONDS]    (default 15 per target; FUZZ_TARGETS="stl gltf" picks some,
#                                  FUZZ_ONLY=REGEX those whose name matches, as tools/test --only)
# No CMake: the needed core + io sources are compiled directly into build/fuzz/.
# Beyond "no crash" the targets check that errors name the line and that accepted models
# survive write -> read and can be subdivided and exported (tests/fuzz/fuzz_common.h).
# Seeds: examples/ and tests/data/. Exits non-zero when a target crashes (the input that
# crashed is left in build/fuzz/artifacts/).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SECONDS_PER_TARGET="${1:-15}"
OUT="$ROOT/build/fuzz"
CXX="${FUZZ_CXX:-clang++}"
command -v "$CXX" >/dev/null || { echo "fuzz.sh: $CXX not found (Debian package clang)" >&2; exit 1; }
[ -f /usr/include/tiny_obj_loader.h ] || { echo "fuzz.sh: tiny_obj_loader.h missing (libtinyobjloader-dev)" >&2; exit 1; }
[ -f /usr/include/tiny_gltf.h ] || { echo "fuzz.sh: tiny_gltf.h missing (libtinygltf-dev)" >&2; exit 1; }
mkdir -p "$OUT/artifacts"

FLAGS=(-std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -DFMT_HEADER_ONLY -I"$ROOT/src")
# Every format file (the registry in io/formats.cpp names them all), and the core they use.
SOURCES=(core/types.cpp core/grid/cube_grid.cpp core/mesh/poly_mesh.cpp core/mesh/normals.cpp core/shell/shell.cpp
         core/subdiv/topology.cpp core/subdiv/rules.cpp core/subdiv/refine.cpp core/subdiv/subdivide.cpp
         core/base64.cpp core/look/atlas.cpp core/look/materials.cpp
         $(cd "$ROOT/src" && ls io/*.cpp))

TARGETS=(${FUZZ_TARGETS:-brl obj stl gltf})
if [ -n "${FUZZ_ONLY:-}" ]; then
  mapfile -t TARGETS < <(printf '%s\n' "${TARGETS[@]}" | grep -E -- "$FUZZ_ONLY" || true)
  [ ${#TARGETS[@]} -gt 0 ] || { echo "fuzz.sh: no target matches '$FUZZ_ONLY'"; exit 0; }
fi

# Compile the library sources once (objects without the fuzzer main), one per core at a time.
OBJS=()
JOBS="${FUZZ_JOBS:-$(nproc)}"
mkdir -p "$OUT/obj"
compiling=0
for s in "${SOURCES[@]}"; do
  o="$OUT/obj/${s//\//_}.o"
  if [ ! -f "$o" ] || [ -n "$(find "$ROOT/src/core" "$ROOT/src/io" -name '*.h' -newer "$o" -print -quit)" ] \
     || [ "$ROOT/src/$s" -nt "$o" ]; then
    echo "== compiling $s"
    rm -f "$o"
    nice "$CXX" "${FLAGS[@]/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,}" -c "$ROOT/src/$s" -o "$o.tmp" && mv "$o.tmp" "$o" &
    compiling=$((compiling + 1))
    if [ "$compiling" -ge "$JOBS" ]; then wait -n || true; compiling=$((compiling - 1)); fi
  fi
  OBJS+=("$o")
done
wait || true
for o in "${OBJS[@]}"; do [ -f "$o" ] || { echo "fuzz.sh: compiling $(basename "$o" .o) failed" >&2; exit 1; }; done

# Each target is linked again only when its source, the shared header or an object is newer.
for target in "${TARGETS[@]}"; do
  bin="$OUT/fuzz_$target"
  if [ ! -f "$bin" ] || [ "$ROOT/tests/fuzz/fuzz_$target.cpp" -nt "$bin" ] || [ "$ROOT/tests/fuzz/fuzz_common.h" -nt "$bin" ] \
     || [ -n "$(find "$OUT/obj" -name '*.o' -newer "$bin" -print -quit)" ]; then
    echo "== building fuzz_$target"
    nice "$CXX" "${FLAGS[@]}" "$ROOT/tests/fuzz/fuzz_$target.cpp" "${OBJS[@]}" -o "$bin"
  fi
  corpus="$OUT/corpus_$target"
  mkdir -p "$corpus"
  exts="$target"; [ "$target" = gltf ] && exts="gltf glb"
  for f in $(for e in $exts; do echo "$ROOT"/examples/*."$e" "$ROOT"/tests/data/*."$e"; done); do
    [ -f "$f" ] && cp -f "$f" "$corpus/seed_$(basename "$f")"
  done
  if [ "$target" = obj ]; then
    for f in "$ROOT"/tests/data/*.obj; do
      m="${f%.obj}.mtl"
      [ -f "$m" ] && { cat "$f"; printf '\n@@mtl\n'; cat "$m"; } > "$corpus/seed_$(basename "$f").withmtl"
    done
  fi
done

# The targets run side by side, FUZZ_JOBS at a time (default: one per core), each for its own
# SECONDS_PER_TARGET: the same fuzzing as one after the other, in a fraction of the time.
run_target() {
  local target="$1" bin="$OUT/fuzz_$1" corpus="$OUT/corpus_$1"
  if ! nice "$bin" "$corpus" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
        -max_len=65536 -print_final_stats=1 -artifact_prefix="$OUT/artifacts/${target}-" >"$OUT/fuzz_$target.out" 2>"$OUT/fuzz_$target.log"; then
    echo "fail" >"$OUT/fuzz_$target.status"
  else
    echo "ok" >"$OUT/fuzz_$target.status"
  fi
}
echo "== running ${TARGETS[*]} for ${SECONDS_PER_TARGET}s each, $JOBS at a time"
running=0
for target in "${TARGETS[@]}"; do
  rm -f "$OUT/fuzz_$target.status"
  run_target "$target" &
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then wait -n; running=$((running - 1)); fi
done
wait

status=0
for target in "${TARGETS[@]}"; do
  if [ "$(cat "$OUT/fuzz_$target.status" 2>/dev/null)" != ok ]; then
    echo "fuzz_$target FAILED (see $OUT/fuzz_$target.log):" >&2
    tail -40 "$OUT/fuzz_$target.log" >&2
    status=1
  else
    echo "fuzz_$target: $(grep -E "^stat::number_of_executed_units" "$OUT/fuzz_$target.log" | tr -d '\n') - no crash"
  fi
done
exit $status
