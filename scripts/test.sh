#!/usr/bin/env bash
# Runs every test (GL tests carry the CTest label `gl` and start their own xvfb-run).
set -euo pipefail
cd "$(dirname "$0")/.."
cd build
ctest --output-on-failure -j "$(nproc)" "$@"
