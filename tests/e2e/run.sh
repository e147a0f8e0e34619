#!/usr/bin/env bash
# End-to-end tests of the web editor: serves build/web on a free 127.0.0.1 port and runs
# tests/e2e/*.test.mjs with node's test runner (Playwright + Debian's Chromium).
#   tests/e2e/run.sh [--no-build] [--only REGEX] [test files...]
#   tests/e2e/run.sh [--no-build] --script FILE.mjs   (runs one node script against the server:
#                                                       tools/screenshots)
# First brings build/web up to date (tools/lib/build-web.sh, incremental: seconds when nothing
# changed) unless --no-build is given. --only runs the files whose name matches REGEX (grep -E).
# Files run E2E_CONCURRENCY at a time (default 3: most of a browser test's time is spent waiting
# on frames and timers), the longest first so that the short ones fill in around them; each file
# has its own Chromium (helpers.mjs). Each file's wall time goes to artifacts/e2e-times.txt.
# Screenshots and downloads go to tests/e2e/artifacts/ (git-ignored).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
mkdir -p "$HERE/artifacts"
BUILD=1
ONLY=""
SCRIPT=""
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) BUILD=0 ;;
    --only) ONLY="$2"; shift ;;
    --script) SCRIPT="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"; shift ;;
    *) break ;;
  esac
  shift
done
if [ $BUILD -eq 1 ] || [ ! -f "$ROOT/build/web/bricklayer.wasm" ]; then
  bash "$ROOT/tools/lib/build-web.sh" >"$HERE/artifacts/build-web.log" 2>&1 || { cat "$HERE/artifacts/build-web.log"; exit 1; }
  tail -1 "$HERE/artifacts/build-web.log"
fi
if [ ! -d "$ROOT/tests/node_modules/playwright-core" ] || [ ! -d "$ROOT/tests/node_modules/gltf-validator" ]; then
  # shellcheck source=../../tools/lib/deps.sh
  source "$ROOT/tools/lib/deps.sh"
  npm_install
fi

# start_service NAME LOG PREFIX COMMAND...: starts COMMAND in the background (stopped when this
# script ends), waits up to 20 s for a line of LOG that begins with PREFIX, and sets STARTED to
# that line without the prefix.
PIDS=()
trap 'kill "${PIDS[@]}" 2>/dev/null || true' EXIT
start_service() {
  local name="$1" log="$2" prefix="$3"; shift 3
  "$@" >"$log" 2>&1 &
  PIDS+=($!)
  for _ in $(seq 200); do
    grep -q "^$prefix" "$log" 2>/dev/null && break
    sleep 0.1
  done
  STARTED="$(sed -n "s|^$prefix||p" "$log" | head -1)"
  [ -n "$STARTED" ] || { echo "run.sh: the $name did not start:"; cat "$log"; exit 1; }
}

start_service server "$HERE/artifacts/server.log" 'serving ' python3 "$ROOT/tools/lib/serve.py" "$ROOT/build/web" 0
URL="$STARTED"
echo "== e2e: serving build/web at $URL"

cd "$HERE"
if [ -n "$SCRIPT" ]; then BL_E2E_URL="$URL" node "$SCRIPT"; exit; fi
# The control walk's four files first, side by side and on their own (its files are long and
# wait on frames: together they take about the time of one), then the others E2E_CONCURRENCY at
# a time, the longest first so that the short ones fill in around them.
WALK=(controls-modelling-face.test.mjs controls-modelling-none.test.mjs controls-post-face.test.mjs controls-post-vertex.test.mjs)
LONG=(progress.test.mjs share.test.mjs offline.test.mjs)
if [ $# -gt 0 ]; then
  FILES=("$@")
else
  FILES=("${WALK[@]}" "${LONG[@]}")
  for f in *.test.mjs; do [[ " ${WALK[*]} ${LONG[*]} " == *" $f "* ]] || FILES+=("$f"); done
fi
if [ -n "$ONLY" ]; then
  mapfile -t FILES < <(printf '%s\n' "${FILES[@]}" | grep -E -- "$ONLY" || true)
  [ ${#FILES[@]} -gt 0 ] || { echo "run.sh: no browser test file matches '$ONLY'"; exit 0; }
fi
# One Chromium for all the files (helpers.mjs connects to it): see browser-server.mjs.
start_service browser "$HERE/artifacts/browser-server.log" 'ws://' node "$HERE/browser-server.mjs"
export BL_E2E_BROWSER="ws://$STARTED"
FIRST=() REST=()
for f in "${FILES[@]}"; do if [[ " ${WALK[*]} " == *" $f "* ]]; then FIRST+=("$f"); else REST+=("$f"); fi; done
: >artifacts/e2e-times.txt
status=0
run_files() {  # run_files CONCURRENCY FILE...
  local concurrency="$1"; shift
  [ $# -gt 0 ] || return 0
  echo "== e2e: $# files, $concurrency at a time"
  BL_E2E_URL="$URL" node --test --test-concurrency="$concurrency" --test-reporter=spec \
    --test-reporter-destination=stdout --test-reporter=./file-times.mjs \
    --test-reporter-destination=artifacts/e2e-times.part "$@" || status=1
  cat artifacts/e2e-times.part >>artifacts/e2e-times.txt
}
start=$SECONDS
run_files "${#FIRST[@]}" "${FIRST[@]}"
[ ${#FIRST[@]} -gt 0 ] && echo "== e2e: the control walk took $((SECONDS - start)) s"
run_files "${E2E_CONCURRENCY:-3}" "${REST[@]}"
exit $status
