#!/usr/bin/env bash
# sim and fsw refuse a scenario with a misspelt key or table at start-up: exit status 2 (not a
# signal), the library's message naming the file, the table, the key and the nearest accepted
# name on stderr, and neither a socket opened nor a thread started (strace: no socket() and no
# clone() call), with the LCM URLs left at their udpm defaults so that a late check would show.
# usage: cli_rejects_unknown_keys.sh <bin dir> <scenario dir> <work dir>
set -u
bin=$1 scenarios=$2 work=$3
command -v strace >/dev/null 2>&1 || { echo "SKIP: strace not installed"; exit 77; }
rm -rf "$work" && mkdir -p "$work" || exit 1
# Under the asan preset LeakSanitizer's exit-time check clones a tracer task (and cannot ptrace
# under strace): leaks are the asan runs' business, not this test's.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_refused <name> <expected stderr text> <program> <args...>
expect_refused() {
  local name=$1 want=$2
  shift 2
  strace -f -qq -e trace=socket,clone,clone3 -o "$work/$name.strace" "$@" >"$work/$name.out" 2>"$work/$name.err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$name: exit status $rc, expected 2"
  grep -qF -- "$want" "$work/$name.err" || { fail "$name: stderr lacks '$want'"; cat "$work/$name.err"; }
  if grep -qE 'socket\(|clone3?\(' "$work/$name.strace"; then
    fail "$name: a socket was opened or a thread started before the refusal"
    cat "$work/$name.strace"
  fi
}

# A misspelt key of the fsw's table, and a misspelt table header.
key="$work/stale_limt.toml"
sed 's/^stale_limit = /stale_limt = /' "$scenarios/cho2013_sil.toml" >"$key"
table="$work/recofiguration.toml"
sed 's/^\[reconfiguration\]/[recofiguration]/' "$scenarios/yoshimura2018_case1_sil.toml" >"$table"
line_key=$(grep -n '^stale_limt = ' "$key" | cut -d: -f1)
line_table=$(grep -n '^\[recofiguration\]' "$table" | cut -d: -f1)
msg_key="$key: [fsw].stale_limt: unknown key (did you mean [fsw].stale_limit?) (line $line_key)"
msg_table="$table: [recofiguration]: unknown table (did you mean [reconfiguration]?) (line $line_table)"

expect_refused sim_key "sim: $msg_key" "$bin/sim" -s "$key" --can lcm --wait-fsw 0 --max-steps 1 -q
expect_refused sim_table "sim: $msg_table" "$bin/sim" -s "$table" --can lcm --wait-fsw 0 --max-steps 1 -q
expect_refused sim_print_followers "sim: $msg_key" "$bin/sim" -s "$key" --print-followers
expect_refused fsw_key "fsw: $msg_key" "$bin/fsw" -c "$key" --can lcm --max-ticks 1 -q
expect_refused fsw_table "fsw: $msg_table" "$bin/fsw" -c "$table" --can lcm --mode reconfig --max-ticks 1 -q

# The check can fail: the shipped file, same command, opens its sockets (LCM over udpm).
strace -f -qq -e trace=socket,clone,clone3 -o "$work/fsw_shipped.strace" timeout 5 "$bin/fsw" -c "$scenarios/cho2013_sil.toml" \
  --can lcm --max-ticks 1 -q >/dev/null 2>&1
grep -q 'socket(' "$work/fsw_shipped.strace" && grep -qE 'clone3?\(' "$work/fsw_shipped.strace" ||
  fail "fsw with the shipped file opened no socket or started no thread: the checks above prove nothing"

[ "$failures" -eq 0 ] && echo "cli_rejects_unknown_keys: 6 passed, 0 failed" && exit 0
echo "cli_rejects_unknown_keys: $failures failed"
exit 1
