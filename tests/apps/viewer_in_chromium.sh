#!/usr/bin/env bash
# semex view's page in headless Chromium (tools/report-check/check_viewer.mjs): a small world
# explored, its viewer.html loaded from the file alone with nothing fetched, no console error,
# a node's images shown when it is clicked, the robot moved by the time slider; a screenshot
# for a person to look at. Usage: viewer_in_chromium.sh SEMEX_BINARY [SCREENSHOT.png]. Exit 77
# (skipped) when Chromium or playwright-core is missing (./scripts/install-deps.sh installs both).
set -euo pipefail
semex=$1
screenshot=${2:-}
here=$(cd "$(dirname "$0")/../.." && pwd)
check="$here/tools/report-check"
if [ ! -x "${CHROMIUM:-/usr/bin/chromium}" ] || [ ! -f "$check/node_modules/playwright-core/package.json" ] || ! command -v node >/dev/null; then
  echo "skipped: needs /usr/bin/chromium, node and $check/node_modules (./scripts/install-deps.sh)"
  exit 77
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
status=0
"$semex" explore two-rooms --seed 1 --out "$out/run" >/dev/null || status=$?
if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
  echo "semex explore failed with exit code $status"
  exit 1
fi
"$semex" view "$out/run"
node "$check/check_viewer.mjs" "$out/run/viewer.html" $screenshot
# Linked images: the page refers to them relative to its own folder.
mkdir -p "$out/pages"
"$semex" view "$out/run" --images link --out "$out/pages/viewer.html"
node "$check/check_viewer.mjs" "$out/pages/viewer.html"
