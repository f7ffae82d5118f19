#!/usr/bin/env bash
# The whole test suite: installs what is missing, then configures, builds and tests each preset
# (cmake --workflow): Release runs every test; asan (AddressSanitizer + UndefinedBehaviorSanitizer)
# runs what the sanitizers can find bugs in, leaving the long runs, scenarios and benchmarks to
# Release (docs/testing.md). At the end: the wall time of each preset and the total, then ctest's
# summary line again (of the last preset run), so that the output ends with it.
# Stops at the first preset that fails, with its status.
# Usage: tests/run_all.sh [release|asan ...]   (default: release asan)
set -euo pipefail
cd "$(dirname "$0")/.."
t_start=$SECONDS
cmake/install-deps.sh
t_deps=$((SECONDS - t_start))
presets=("$@")
[ ${#presets[@]} -eq 0 ] && presets=(release asan)

log=$(mktemp)
trap 'rm -f "$log"' EXIT
declare -a done_names=() done_secs=()
summary=""
status=0
for p in "${presets[@]}"; do
  echo "=== workflow preset: $p ==="
  t0=$SECONDS
  set +e
  cmake --workflow --preset "$p" 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  set -e
  done_names+=("$p")
  done_secs+=($((SECONDS - t0)))
  line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1 || true)
  [ -n "$line" ] && summary=$line
  if [ "$status" -ne 0 ]; then
    [ -n "$line" ] || summary="preset $p failed before its tests ran (status $status)"
    break
  fi
done

mmss() { printf '%d:%02d' $(($1 / 60)) $(($1 % 60)); }
echo
echo "=== wall time per preset (configure + build + test) ==="
printf '  %-10s %8s\n' "deps" "$(mmss "$t_deps")"
for i in "${!done_names[@]}"; do
  printf '  %-10s %8s\n' "${done_names[$i]}" "$(mmss "${done_secs[$i]}")"
done
printf '  %-10s %8s\n' "total" "$(mmss $((SECONDS - t_start)))"
[ "$status" -ne 0 ] && echo "preset ${done_names[-1]} failed (status $status)"
echo
[ -n "$summary" ] && echo "$summary"
exit "$status"
