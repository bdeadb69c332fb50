#!/usr/bin/env bash
# Checks config/robogame.service with systemd-analyze: `verify` must be clean and the offline security
# exposure at most 2.5. Usage: check_unit.sh UNIT_FILE ROBOGAME_BINARY
set -u
unit=$1
binary=$2
max_exposure=2.5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# verify resolves ExecStart, so point it at the binary just built.
sed "s#^ExecStart=/usr/bin/robogame#ExecStart=$binary#" "$unit" >"$tmp/robogame.service"
if ! systemd-analyze verify "$tmp/robogame.service" >"$tmp/verify" 2>&1; then
  cat "$tmp/verify"
  echo "FAIL: systemd-analyze verify"
  exit 1
fi
if grep -v -e '^$' "$tmp/verify" | grep -q .; then
  cat "$tmp/verify"
  echo "FAIL: systemd-analyze verify printed warnings"
  exit 1
fi
systemd-analyze security --offline=true "$tmp/robogame.service" >"$tmp/security" 2>&1
exposure=$(grep -oE 'Overall exposure level for robogame.service: [0-9.]+' "$tmp/security" | grep -oE '[0-9.]+$')
if [ -z "$exposure" ]; then
  cat "$tmp/security"
  echo "FAIL: no exposure level in systemd-analyze security output"
  exit 1
fi
echo "systemd-analyze security: exposure $exposure (at most $max_exposure)"
awk -v e="$exposure" -v m="$max_exposure" 'BEGIN { exit !(e <= m) }' || {
  grep -E '^✗' "$tmp/security" | head -40
  echo "FAIL: exposure $exposure above $max_exposure"
  exit 1
}
