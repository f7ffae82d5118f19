#!/usr/bin/env bash
# keep-credentials (the demo's credential upkeep, ground/security/keep-credentials): a fresh set
# when there is none; an untouched set when it is usable; an expired CRL renewed with the same CA;
# a set of another format, and one whose operator certificate has expired, moved aside (kept
# byte for byte) and made again. Each case asserts the exit status, the message and the files.
set -u
here=$(cd "$(dirname "$0")" && pwd)
security="$here/../../ground/security"
work=$(mktemp -d /tmp/fsw-keep-credentials-XXXXXX)
trap 'rm -rf "$work"' EXIT
set="$work/set"
failures=0
check() {  # condition-status description
  if [ "$1" = 0 ]; then echo "ok: $2"; else echo "FAIL: $2"; failures=$((failures + 1)); fi
}
keep() { "$security/keep-credentials" "$set" >"$work/out" 2>&1; echo $? >"$work/rc"; }
rc() { cat "$work/rc"; }
said() { grep -qF -- "$1" "$work/out"; }
ca_sum() { md5sum <"$set/identity_ca.pem"; }
verifies() { openssl verify -crl_check -CAfile "$set/identity_ca.pem" -CRLfile "$set/crl.pem" "$set/operator/cert.pem" >/dev/null 2>&1; }
asides() { find "$work" -maxdepth 1 -name 'set.old-*' | wc -l; }

keep
[ "$(rc)" = 0 ] && said "fresh credentials in $set" && [ -f "$set/command_keys" ]; check $? "no set: a fresh one"
ca=$(ca_sum)

keep
[ "$(rc)" = 0 ] && [ ! -s "$work/out" ] && [ "$(ca_sum)" = "$ca" ]; check $? "a usable set: nothing said, nothing changed"

# An expired CRL, as a set made when the CRL lasted 30 days has after a month.
openssl ca -config "$set/ca/openssl.cnf" -gencrl -crl_lastupdate "$(date -u -d '-40 days' +%Y%m%d%H%M%SZ)" \
  -crl_nextupdate "$(date -u -d '-10 days' +%Y%m%d%H%M%SZ)" -out "$set/crl.pem" 2>/dev/null
! verifies; check $? "the expired CRL fails verification"
keep
[ "$(rc)" = 0 ] && said "ends within a day" && said "renewed" && verifies && [ "$(ca_sum)" = "$ca" ] && [ "$(asides)" = 0 ]
check $? "an expired CRL: renewed in the same set (same CA, nothing moved aside)"

# A set of another format: moved aside untouched, a fresh one made.
echo 1 >"$set/format"
keep
old=$(find "$work" -maxdepth 1 -name 'set.old-*' | head -1)
[ "$(rc)" = 0 ] && said "made by an older make-credentials: moved to $old" && [ "$(cat "$old/format")" = 1 ] &&
  [ "$(md5sum <"$old/identity_ca.pem")" = "$ca" ] && [ "$(ca_sum)" != "$ca" ]
check $? "another format: moved aside as it was, a fresh set with a new CA"

# The operator's certificate has expired: moved aside, a fresh set made.
"$security/make-credentials" "$set" --add late --role operator --expired >/dev/null 2>&1
cp "$set/late/cert.pem" "$set/operator/cert.pem"
keep
[ "$(rc)" = 0 ] && said "operator/cert.pem ends within a day" && [ "$(asides)" = 2 ] && verifies &&
  [ "$(cat "$old/format")" = 1 ]
check $? "an expired operator certificate: the set moved aside beside the first (untouched), a fresh one verifies"

echo "$failures failure(s)"
[ "$failures" = 0 ]
