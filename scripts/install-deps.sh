#!/usr/bin/env bash
# Installs semex's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped; uses sudo only when not root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libsuitesparse-dev libopencv-dev libsvm-dev libceres-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev
  python3-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib  # the Python module (docs/python.md)
  chromium
  clang libclang-rt-14-dev  # libFuzzer and the sanitizers' runtimes (scripts/fuzz.sh)
)
# Node.js for the report's browser test (tools/report-check); a node already installed
# (e.g. from NodeSource, which bundles npm) is used as it is.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# playwright-core for the report's browser test, from the npm registry, at the version
# tools/report-check/package-lock.json pins.
install_report_check() {
  local dir
  dir="$(cd "$(dirname "$0")/.." && pwd)/tools/report-check"
  if [ ! -f "$dir/node_modules/playwright-core/package.json" ]; then
    echo "install-deps: npm ci in tools/report-check (playwright-core)"
    # Without the registry (offline, or TLS the machine's CA store does not trust) everything
    # else still works: only the report's browser test is skipped (ctest says so).
    if ! npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error; then
      rm -rf "$dir/node_modules"  # a failed install leaves empty package folders behind
      echo "install-deps: WARNING: could not install playwright-core from the npm registry;" \
           "the benchmark report's browser test (cli.ReportInChromium) will be skipped" >&2
    fi
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  install_report_check
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: not root and sudo is missing; install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_report_check
echo "install-deps: done"
