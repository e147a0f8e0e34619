#!/usr/bin/env bash
# End-to-end tests of the web editor: serves build/web on a free 127.0.0.1 port and runs
# tests/e2e/*.test.mjs with node's test runner (Playwright + Debian's Chromium).
#   tests/e2e/run.sh [--no-build] [test files...]
# First brings build/web up to date (tools/lib/build-web.sh, incremental: seconds when nothing
# changed) unless --no-build is given.
# Screenshots and downloads go to tests/e2e/artifacts/ (git-ignored).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
mkdir -p "$HERE/artifacts"
BUILD=1
if [ "${1:-}" = "--no-build" ]; then BUILD=0; shift; fi
if [ $BUILD -eq 1 ] || [ ! -f "$ROOT/build/web/bricklayer.wasm" ]; then
  bash "$ROOT/tools/lib/build-web.sh" >"$HERE/artifacts/build-web.log" 2>&1 || { cat "$HERE/artifacts/build-web.log"; exit 1; }
  tail -1 "$HERE/artifacts/build-web.log"
fi
if [ ! -d "$ROOT/tests/node_modules/playwright-core" ] || [ ! -d "$ROOT/tests/node_modules/gltf-validator" ]; then
  # shellcheck source=../../tools/lib/deps.sh
  source "$ROOT/tools/lib/deps.sh"
  npm_install
fi
mkdir -p "$HERE/artifacts"

LOG="$HERE/artifacts/server.log"
python3 "$ROOT/tools/lib/serve.py" "$ROOT/build/web" 0 >"$LOG" 2>&1 &
SERVER=$!
trap 'kill "$SERVER" 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  grep -q '^serving ' "$LOG" 2>/dev/null && break
  sleep 0.1
done
URL="$(sed -n 's/^serving //p' "$LOG" | head -1)"
[ -n "$URL" ] || { echo "run.sh: the server did not start:"; cat "$LOG"; exit 1; }
echo "== e2e: serving build/web at $URL"

cd "$HERE"
if [ $# -gt 0 ]; then FILES=("$@"); else FILES=(*.test.mjs); fi
BL_E2E_URL="$URL" node --test --test-concurrency=1 "${FILES[@]}"
