#!/usr/bin/env bash
# Builds dist/cimpc-three.js, the single-file three.js + OrbitControls bundle that replay.html
# inlines (cimpc/io/replay.hpp; examples/achilles/CMakeLists.txt passes its path as
# CIMPC_REPLAY_JS). Called by scripts/setup.sh. node and npm are optional: without them, or
# when the npm registry cannot be reached, this warns and exits 0, and the replay is skipped
# (achilles_walk writes no replay.html, tests/replay warns).
# Idempotent: a stamp of the inputs (lock file, entry, node version) skips `npm ci` and the
# bundling when nothing changed, so reruns take a fraction of a second.
set -euo pipefail
cd "$(dirname "$0")"

warn() { echo "replay/build.sh: WARNING: $*; replay.html will not be written" >&2; exit 0; }
command -v node >/dev/null 2>&1 || warn "node is not installed"
command -v npm >/dev/null 2>&1 || warn "npm is not installed"

bundle=dist/cimpc-three.js
stamp_file=dist/.stamp
stamp="$(cat package.json package-lock.json entry.js build.sh | sha256sum | cut -d' ' -f1) node-$(node --version)"
if [[ -f "$bundle" && -f "$stamp_file" && "$(cat "$stamp_file")" == "$stamp" ]]; then
  echo "replay/build.sh: $bundle is up to date"
  exit 0
fi

echo "replay/build.sh: npm ci (three, esbuild; versions pinned in package-lock.json)"
npm ci --no-audit --no-fund --loglevel=error --fetch-timeout=60000 --fetch-retries=1 || warn "npm ci failed"
mkdir -p dist
rm -f "$stamp_file"
# to a temporary file first, so that an interrupted build never leaves a truncated bundle
node_modules/.bin/esbuild entry.js --bundle --format=iife --minify --legal-comments=none \
  --target=es2020 --log-level=warning --outfile="$bundle.tmp" || warn "esbuild failed"
mv "$bundle.tmp" "$bundle"
echo "$stamp" >"$stamp_file"
echo "replay/build.sh: wrote tools/replay/$bundle ($(wc -c <"$bundle") bytes)"
