#!/usr/bin/env bash
# Builds the project (Release) and runs the formation-keeping paper's reference scenario,
# writing the time histories to a CSV file.
# Usage: sim/run_reference.sh [SCENARIO] [CSV]   SCENARIO: cho2013 (default), cho2013-uncontrolled,
#        cho2013-pd, cho2013-3c; CSV defaults to ./SCENARIO.csv
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
scenario="${1:-cho2013}"
csv="${2:-$PWD/$scenario.csv}"
"$root/cmake/install-deps.sh"
(cd "$root" && cmake --preset release > /dev/null && cmake --build --preset release --target formation-reference)
"$root/build/release/bin/formation-reference" --scenario "$scenario" --csv "$csv" --log-dt 10
echo "time histories written to $csv"
