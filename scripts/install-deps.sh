#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build and test.
# Idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang clang-format
  libclang-rt-14-dev  # libFuzzer and the sanitizer runtimes for clang (only recommended by clang-14)
  libasio-dev
  libprotobuf-dev protobuf-compiler
  libglm-dev
  libspdlog-dev
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  libpng-dev
  libxxhash-dev
  libhwy-dev  # Highway: the SIMD noise kernel (common/noise/noise_batch.cpp), dynamic dispatch
  libmeshoptimizer-dev libzstd-dev  # the compressed chunk encoding (common/chunk/chunk_codec.h)
  nlohmann-json3-dev
  python3
  haproxy  # the balancer of scripts/cluster-local.sh and the cluster tests
  libcivetweb-dev  # cave-server's HTTP listener (/metrics, /healthz, /readyz)
  prometheus  # promtool and the server: the metrics tests scrape with a real Prometheus
  libyaml-cpp-dev  # the manifest tests parse docker/ and docker/k8s/
  nodejs  # the browser viewer's build (esbuild) and tests (client/web)
  chromium  # the viewer's end-to-end test: headless, driven by puppeteer-core
)
# Debian's nodejs needs its npm package; a Node.js that brings npm itself (NodeSource's
# build provides and conflicts with Debian's npm) does not.
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update
  $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi

# The viewer's npm packages, exactly as package-lock.json pins them; skipped when
# node_modules already matches the lock file (npm ci would delete and reinstall it).
web="$(dirname "$0")/../client/web"
if ! cmp -s "$web/package-lock.json" "$web/node_modules/.cave-lock"; then
  echo "install-deps: npm ci in client/web"
  (cd "$web" && npm ci --no-audit --no-fund && cp package-lock.json node_modules/.cave-lock)
fi
