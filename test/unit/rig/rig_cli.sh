#!/bin/sh
# The command line contract of robogame-rig: --help exits 0 and lists the fault commands; a missing or bad
# configuration exits 2 with one line per problem; nothing is created for a bad configuration.
set -u
rig="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$rig" --help >"$tmp/help" 2>&1 || fail "--help exited $?"
grep -q "laser unplug" "$tmp/help" || fail "--help does not list the fault commands"

"$rig" >"$tmp/out" 2>&1; code=$?
[ "$code" -eq 2 ] || fail "no --config: exit $code, expected 2"
grep -q -- "robogame-rig: --config is required" "$tmp/out" || { cat "$tmp/out"; fail "no --config: message missing"; }
[ "$(wc -l <"$tmp/out")" -eq 1 ] || { cat "$tmp/out"; fail "no --config: expected one line"; }
"$rig" --config >"$tmp/out" 2>&1; code=$?
[ "$code" -eq 2 ] || fail "--config without a value: exit $code, expected 2"
grep -q -- "--config" "$tmp/out" || fail "--config without a value: option not named"
"$rig" --config x --fast >"$tmp/out" 2>&1; code=$?
[ "$code" -eq 2 ] || fail "unknown option: exit $code, expected 2"
grep -q -- "--fast" "$tmp/out" || fail "unknown option: not named"

"$rig" --config "$tmp/none.toml" >"$tmp/out" 2>&1; code=$?
[ "$code" -eq 2 ] || fail "missing file: exit $code, expected 2"
grep -q "cannot read the rig configuration file" "$tmp/out" || fail "missing file: message missing"

printf '[rig]\ndir = "%s/dev"\ntick_s = 9\nspeed = 1\n' "$tmp" >"$tmp/bad.toml"
"$rig" --config "$tmp/bad.toml" >"$tmp/out" 2>&1; code=$?
[ "$code" -eq 2 ] || fail "bad file: exit $code, expected 2"
grep -q "bad.toml:3: rig.tick_s" "$tmp/out" || { cat "$tmp/out"; fail "bad file: tick_s not named with its line"; }
grep -q "bad.toml:4: rig.speed: unknown" "$tmp/out" || { cat "$tmp/out"; fail "bad file: unknown key not named"; }
[ ! -e "$tmp/dev" ] || fail "bad file: the device directory was created"

printf '[rig]\ndir = "%s/dev"\nscene = "%s/no-scene.toml"\n' "$tmp" "$tmp" >"$tmp/noscene.toml"
"$rig" --config "$tmp/noscene.toml" >"$tmp/out" 2>&1; code=$?
[ "$code" -eq 1 ] || fail "missing scene: exit $code, expected 1"
grep -q "no-scene.toml" "$tmp/out" || fail "missing scene: file not named"
echo "rig_cli: ok"
