#!/usr/bin/env bash
# Builds dist/cimpc-report.js, the single classic script that report.html inlines
# (include/cimpc/io/report.hpp): three.js + OrbitControls, uPlot and the page (src/), bundled
# with esbuild from the npm packages pinned in package-lock.json. Called by scripts/setup.sh.
# node and npm are optional: without them, or when the npm registry cannot be reached, this
# warns and exits 0; the programs then write no report.html (they say so) and the browser test
# reports a skip.
# Idempotent: a stamp of the inputs (lock file, sources, node version) skips `npm ci` and the
# bundling when nothing changed, so reruns take a fraction of a second.
set -euo pipefail
cd "$(dirname "$0")"

warn() { echo "report/build.sh: WARNING: $*; report.html will not be written" >&2; exit 0; }
command -v node >/dev/null 2>&1 || warn "node is not installed"
command -v npm >/dev/null 2>&1 || warn "npm is not installed"

bundle=dist/cimpc-report.js
stamp_file=dist/.stamp
stamp="$(cat package.json package-lock.json build.sh src/* | sha256sum | cut -d' ' -f1) node-$(node --version)"
if [[ -f "$bundle" && -f "$stamp_file" && "$(cat "$stamp_file")" == "$stamp" && -d node_modules ]]; then
  echo "report/build.sh: $bundle is up to date"
  exit 0
fi

echo "report/build.sh: npm ci (three, uplot, esbuild, playwright-core; pinned in package-lock.json)"
npm ci --no-audit --no-fund --loglevel=error --fetch-timeout=60000 --fetch-retries=1 || warn "npm ci failed"
mkdir -p dist
rm -f "$stamp_file"
# to a temporary file first, so that an interrupted build never leaves a truncated bundle
node_modules/.bin/esbuild src/entry.js --bundle --format=iife --minify --legal-comments=none \
  --loader:.css=text --target=es2020 --log-level=warning --outfile="$bundle.tmp" || warn "esbuild failed"
mv "$bundle.tmp" "$bundle"
echo "$stamp" >"$stamp_file"
echo "report/build.sh: wrote tools/report/$bundle ($(wc -c <"$bundle") bytes)"
