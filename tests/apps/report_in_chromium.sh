#!/usr/bin/env bash
# semex bench's report.html in headless Chromium (tools/report-check): it loads, shows every
# table and plot, decodes every map and coverage picture, logs no console error and fetches nothing.
# Usage: report_in_chromium.sh SEMEX_BINARY. Exit 77 (skipped) when Chromium or playwright-core
# is missing (./scripts/install-deps.sh installs both).
set -euo pipefail
semex=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
check="$here/tools/report-check"
if [ ! -x "${CHROMIUM:-/usr/bin/chromium}" ] || [ ! -f "$check/node_modules/playwright-core/package.json" ] || ! command -v node >/dev/null; then
  echo "skipped: needs /usr/bin/chromium, node and $check/node_modules (./scripts/install-deps.sh)"
  exit 77
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$semex" bench --worlds two-rooms --out "$out" >/dev/null
node "$check/check_report.mjs" "$out/report.html"
