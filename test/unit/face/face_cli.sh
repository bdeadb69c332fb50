#!/usr/bin/env bash
# Usage: face_cli.sh ROBOGAME_TOOL SHIPPED_FACE_FILE
# The command line contract of `robogame-tool face`: every expression drawn, every bad file named by
# FILE:LINE with exit 2.
set -u
tool=$1
shipped=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$tool" face check "$shipped" >"$tmp/out" 2>&1 || { cat "$tmp/out"; fail "shipped face file: exit $?"; }

# Every mapped expression draws: 8 rows of 16 per frame.
"$tool" face list >"$tmp/list" 2>&1 || fail "face list: exit $?"
names=$(awk '/^$/{exit} {print $1}' "$tmp/list")
[ "$(echo "$names" | wc -l)" -eq 11 ] || { cat "$tmp/list"; fail "expected 11 expressions"; }
for n in $names; do
  "$tool" face show "$n" >"$tmp/show" 2>&1 || { cat "$tmp/show"; fail "face show $n: exit $?"; }
  frames=$(grep -c '^  frame ' "$tmp/show")
  rows=$(grep -cE '^  \|[#.]{16}\|$' "$tmp/show")
  [ "$frames" -ge 1 ] && [ "$rows" -eq $((frames * 8)) ] || { cat "$tmp/show"; fail "$n: $frames frames, $rows rows"; }
done
"$tool" face show nosuch >"$tmp/out" 2>&1
[ $? -eq 2 ] || fail "unknown expression: expected exit 2"
grep -q "no expression 'nosuch'" "$tmp/out" || { cat "$tmp/out"; fail "unknown expression not named"; }

# One broken copy of the shipped file per problem: exactly one line FILE:LINE, exit 2.
check_bad() {  # NAME SED_SCRIPT EXPECTED_PATTERN
  sed "$2" "$shipped" >"$tmp/$1.txt"
  "$tool" face check "$tmp/$1.txt" >"$tmp/out" 2>&1
  rc=$?
  [ "$rc" -eq 2 ] || { cat "$tmp/out"; fail "$1: exit $rc, expected 2"; }
  grep -qE "^$tmp/$1.txt:[0-9]+: $3" "$tmp/out" || { cat "$tmp/out"; fail "$1: not named as '$3'"; }
  [ "$(wc -l <"$tmp/out")" -eq 1 ] || { cat "$tmp/out"; fail "$1: expected exactly one line"; }
  "$tool" face show all --frames "$tmp/$1.txt" >/dev/null 2>&1
  [ $? -eq 2 ] || fail "$1: show --frames: expected exit 2"
}
first_row=$(grep -n '^\.######\.\.######\.$' "$shipped" | head -1 | cut -d: -f1)
check_bad wrong_size "${first_row}s/\$/#/" "row 2 has 17 columns"
check_bad bad_char "${first_row}s/^\./o/" "bad character 'o' in column 1 of row 2"
check_bad unknown_name 's/^map fault fault$/map fault frowning/' "unknown expression 'frowning' for situation 'fault'"
echo "face_cli: ok"
