#!/usr/bin/env bash
# make-credentials on hostile ground (docs/ground.md "Credentials"): file modes under a
# permissive umask and in a folder that existed with a wider mode, a folder that already holds a
# set, one inside the repository, a run that fails half way, a participant revoked twice, the
# CRL's validity against the certificates', --renew-crl on an expired CRL, options out of range,
# a path with spaces. Each case asserts the exit status, the message and what is on disk.
set -u
here=$(cd "$(dirname "$0")" && pwd)
mc="$here/../../ground/security/make-credentials"
repo=$(cd "$here/../.." && pwd -P)
work=$(mktemp -d /tmp/fsw-make-credentials-XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
check() {  # condition-status description
  if [ "$1" = 0 ]; then echo "ok: $2"; else echo "FAIL: $2"; failures=$((failures + 1)); fi
}
run() { "$mc" "$@" >"$work/out" 2>"$work/err"; echo $? >"$work/rc"; }
rc() { cat "$work/rc"; }
said() { grep -qF -- "$1" "$work/err"; }

# A permissive umask and a folder that exists, empty, mode 0755.
mkdir -m 755 "$work/set"
(umask 000; run "$work/set")
check "$(rc)" "a fresh set in an empty folder"
[ "$(stat -c %a "$work/set")" = 700 ]; check $? "the set's folder is 0700 whatever it was ($(stat -c %a "$work/set"))"
wide=$(find "$work/set" \( -type d ! -perm 700 \) -o \( -type f ! -perm 600 \) | wc -l)
[ "$wide" = 0 ]; check $? "every folder 0700, every file 0600 under umask 000 ($wide others)"
keys=$(find "$work/set" -name '*.key' -o -name key.pem -o -name command_keys | wc -l)
[ "$keys" = 7 ]; check $? "the 7 private keys and command keys (2 CAs, 3 participants, the fsw's and the operator's command keys) are among them ($keys)"

# A folder that already holds a set: refused, nothing changed.
before=$(cd "$work/set" && find . -type f -exec md5sum {} + | sort)
run "$work/set"
[ "$(rc)" = 2 ] && said "is not empty"; check $? "a second set into the same folder is refused"
[ "$(cd "$work/set" && find . -type f -exec md5sum {} + | sort)" = "$before" ]; check $? "and the first set is untouched"

# Inside the repository: refused before anything is created.
run "$repo/build/make-credentials-refused-$$"
[ "$(rc)" = 2 ] && said "inside the repository"; check $? "a folder inside the repository is refused"
[ ! -e "$repo/build/make-credentials-refused-$$" ]; check $? "and not created"

# A run that fails half way (the 8th openssl call): nothing half-made is left.
mkdir "$work/bin"
cat >"$work/bin/openssl" <<FAKE
#!/usr/bin/env bash
n=\$(( \$(cat "$work/bin/count" 2>/dev/null || echo 0) + 1 )); echo \$n >"$work/bin/count"
[ \$n -lt "\$FAIL_AT" ] || { echo "openssl: injected failure" >&2; exit 1; }
exec $(command -v openssl) "\$@"
FAKE
chmod +x "$work/bin/openssl"
FAIL_AT=8 PATH="$work/bin:$PATH" run "$work/half"
[ "$(rc)" != 0 ] && said "removed the incomplete $work/half"; check $? "a failure half way says it removed the set"
[ ! -e "$work/half" ]; check $? "and no half-made set is left"
rm -f "$work/bin/count"
FAIL_AT=2 PATH="$work/bin:$PATH" run "$work/set" --add dave --role viewer
[ "$(rc)" != 0 ] && [ ! -e "$work/set/dave" ]; check $? "a failed --add leaves no half-made participant"

# Revocation: once; a second time is refused with the reason.
run "$work/set" --add carol --role operator
run "$work/set" --revoke carol
check "$(rc)" "carol revoked"
run "$work/set" --revoke carol
[ "$(rc)" = 2 ] && said "carol is already revoked"; check $? "revoking carol again says she already is"

# The CRL is valid as long as the certificates (it was 30 days against 365).
crl_end=$(date -d "$(openssl crl -in "$work/set/crl.pem" -noout -nextupdate | cut -d= -f2)" +%s)
cert_end=$(date -d "$(openssl x509 -in "$work/set/operator/cert.pem" -noout -enddate | cut -d= -f2)" +%s)
[ "$crl_end" -ge "$cert_end" ]; check $? "the CRL outlives no certificate: next update $(( (crl_end - $(date +%s)) / 86400 )) days, certificate $(( (cert_end - $(date +%s)) / 86400 )) days"
ca_end=$(date -d "$(openssl x509 -in "$work/set/identity_ca.pem" -noout -enddate | cut -d= -f2)" +%s)
[ "$cert_end" -le "$ca_end" ]; check $? "no certificate outlives the identity CA"

# An expired CRL (as an old set's would be): --renew-crl issues it again, revocations kept.
openssl ca -config "$work/set/ca/openssl.cnf" -gencrl -crl_lastupdate "$(date -u -d '-40 days' +%Y%m%d%H%M%SZ)" \
  -crl_nextupdate "$(date -u -d '-10 days' +%Y%m%d%H%M%SZ)" -out "$work/set/crl.pem" 2>/dev/null
! openssl verify -crl_check -CAfile "$work/set/identity_ca.pem" -CRLfile "$work/set/crl.pem" \
  "$work/set/operator/cert.pem" >/dev/null 2>&1; check $? "an expired CRL fails verification (as in Cyclone)"
run "$work/set" --renew-crl
check "$(rc)" "--renew-crl"
openssl verify -crl_check -CAfile "$work/set/identity_ca.pem" -CRLfile "$work/set/crl.pem" "$work/set/operator/cert.pem" >/dev/null 2>&1
check $? "after --renew-crl the operator's certificate verifies with the CRL"
out=$(openssl verify -crl_check -CAfile "$work/set/identity_ca.pem" -CRLfile "$work/set/crl.pem" "$work/set/carol/cert.pem" 2>&1)
grep -q "certificate revoked" <<<"$out"; check $? "and carol is still revoked"

# Options out of range: refused with the option's message, never a shell error.
for bad in "--days 0" "--days 3651" "--days 99999999999999999999" "--days -5" "--days" "--expired" "--role viewer"; do
  # shellcheck disable=SC2086
  run "$work/never" $bad
  [ "$(rc)" = 2 ] && grep -q "^make-credentials: " "$work/err" && ! grep -q "line [0-9]*:" "$work/err"
  check $? "'$bad' refused: $(head -1 "$work/err")"
done
[ ! -e "$work/never" ]; check $? "and no folder made for them"

# A path with spaces works; one with XML metacharacters is refused.
run "$work/with space"
check "$(rc)" "a folder with a space"
grep -qF "file:$work/with space/operator/key.pem" "$work/with space/operator/cyclonedds.xml"; check $? "its configuration names the path as it is"
run "$work/a&b"
[ "$(rc)" = 2 ] && said "use letters"; check $? "a path with '&' (XML) is refused"

echo "$failures failure(s)"
[ "$failures" = 0 ]
