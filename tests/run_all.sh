#!/usr/bin/env bash
# The whole test suite: installs what is missing, then builds and runs every test twice,
# once optimised (Release) and once under AddressSanitizer + UndefinedBehaviorSanitizer.
# Usage: tests/run_all.sh [release|asan ...]   (default: release asan)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake/install-deps.sh
presets=("$@")
[ ${#presets[@]} -eq 0 ] && presets=(release asan)
for p in "${presets[@]}"; do
  echo "=== workflow preset: $p ==="
  cmake --workflow --preset "$p"
done
