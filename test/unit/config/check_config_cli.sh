#!/usr/bin/env bash
# Usage: check_config_cli.sh ROBOGAME_BINARY SHIPPED_CONFIG
set -u
bin=$1
shipped=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$bin" --config "$shipped" --check-config >"$tmp/out" 2>&1
rc=$?
[ "$rc" -eq 0 ] || { cat "$tmp/out"; fail "shipped config: exit $rc, expected 0"; }

cat >"$tmp/bad.toml" <<'TOML'
[loop]
rate_hz = "fast"
health_interval_s = 99999
[robot]
modle = "robotino3"
TOML
"$bin" --config "$tmp/bad.toml" --check-config >"$tmp/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { cat "$tmp/out"; fail "bad config: exit $rc, expected 2"; }
grep -q 'bad.toml:2: loop.rate_hz: expected a number, got a string' "$tmp/out" || { cat "$tmp/out"; fail "type error not named"; }
grep -q 'bad.toml:3: loop.health_interval_s: 99999 is out of range' "$tmp/out" || { cat "$tmp/out"; fail "range error not named"; }
grep -q 'bad.toml:5: robot.modle: unknown key' "$tmp/out" || { cat "$tmp/out"; fail "unknown key not named"; }
[ "$(wc -l <"$tmp/out")" -eq 3 ] || { cat "$tmp/out"; fail "expected exactly one line per error"; }

"$bin" --config "$tmp/missing.toml" --check-config >"$tmp/missing.out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "missing file: exit $rc, expected 2"
grep -q 'missing.toml: <file>: cannot read' "$tmp/missing.out" || { cat "$tmp/missing.out"; fail "missing file not reported"; }
# The head's face file named in [head] frames is checked too, its errors named by the face file's line.
printf 'robogame-face 1\nexpression blank once\nframe 100\n' >"$tmp/face.txt"
printf '[head]\nframes = "%s"\n' "$tmp/face.txt" >"$tmp/head.toml"
"$bin" --config "$tmp/head.toml" --check-config >"$tmp/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { cat "$tmp/out"; fail "bad face file: exit $rc, expected 2"; }
grep -q "face.txt:3: frame has 0 rows" "$tmp/out" || { cat "$tmp/out"; fail "face file error not named"; }
# The leg classifier named in [perception] leg_model: a missing file and a damaged one (checksum) are refused.
printf '[perception]\nleg_model = "%s"\n' "$tmp/missing_model.txt" >"$tmp/model.toml"
"$bin" --config "$tmp/model.toml" --check-config >"$tmp/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { cat "$tmp/out"; fail "missing leg model: exit $rc, expected 2"; }
grep -q "perception.leg_model: cannot read leg model $tmp/missing_model.txt" "$tmp/out" || { cat "$tmp/out"; fail "missing leg model not named"; }
model_src="$(dirname "$shipped")/leg_model.txt"
sed 's/^bias \(.*\)$/bias 9\1/' "$model_src" >"$tmp/damaged_model.txt"
printf '[perception]\nleg_model = "%s"\n' "$tmp/damaged_model.txt" >"$tmp/model.toml"
"$bin" --config "$tmp/model.toml" --check-config >"$tmp/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { cat "$tmp/out"; fail "damaged leg model: exit $rc, expected 2"; }
grep -q "damaged_model.txt:.*checksum mismatch" "$tmp/out" || { cat "$tmp/out"; fail "damaged leg model not named"; }
printf '[perception]\nleg_model = "%s"\n' "$model_src" >"$tmp/model.toml"
"$bin" --config "$tmp/model.toml" --check-config >"$tmp/out" 2>&1 || { cat "$tmp/out"; fail "the shipped leg model file is refused"; }
# The command line itself: --help and --version exit 0 on stdout; a usage error is one line naming the
# option, exit 2, also together with --check-config (a bad --log-level is not only refused at start).
"$bin" --help >"$tmp/out" 2>&1 || { cat "$tmp/out"; fail "--help: exit $?, expected 0"; }
grep -q -- "--check-config" "$tmp/out" || { cat "$tmp/out"; fail "--help does not list --check-config"; }
"$bin" --version >"$tmp/out" 2>&1 || fail "--version: exit $?, expected 0"
grep -q '^robogame [0-9]' "$tmp/out" || { cat "$tmp/out"; fail "--version: no version line"; }
usage_error() {  # usage_error WORD_THE_LINE_NAMES ARGS...
  named=$1
  shift
  "$bin" "$@" >"$tmp/out" 2>&1
  rc=$?
  [ "$rc" -eq 2 ] || { cat "$tmp/out"; fail "$*: exit $rc, expected 2"; }
  grep -q -- "$named" "$tmp/out" || { cat "$tmp/out"; fail "$*: '$named' not named"; }
  [ "$(wc -l <"$tmp/out")" -eq 1 ] || { cat "$tmp/out"; fail "$*: expected one line"; }
}
usage_error "--log-level: 'loud' is not one of trace, debug, info, warn, error, critical, off" --config "$shipped" --check-config --log-level loud
usage_error "--config is required" --check-config
usage_error "--config" --config
usage_error "--duration: 'inf'" --config "$shipped" --duration inf
usage_error "--duration: 'nan'" --config "$shipped" --duration nan
usage_error "--duration: '1e308'" --config "$shipped" --duration 1e308
usage_error "--duration: '0'" --config "$shipped" --duration 0
usage_error "--duration: '5s'" --config "$shipped" --duration 5s
usage_error "--fast" --config "$shipped" --fast
# An option given twice keeps its last value, as before.
"$bin" --config "$tmp/bad.toml" --config "$shipped" --check-config >"$tmp/out" 2>&1 || { cat "$tmp/out"; fail "--config twice: the last one should win"; }
# A NUL in a path (TOML allows \u0000; a C call would stop there): one line, exit 2.
printf '[store]\npath = "/tmp/a\\u0000b.db"\n' >"$tmp/nul.toml"
"$bin" --config "$tmp/nul.toml" --check-config >"$tmp/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { cat "$tmp/out"; fail "NUL in a path: exit $rc, expected 2"; }
grep -q 'nul.toml:2: store.path: contains a NUL character' "$tmp/out" || { cat "$tmp/out"; fail "NUL in a path not named"; }
[ "$(wc -l <"$tmp/out")" -eq 1 ] || { cat "$tmp/out"; fail "NUL in a path: expected one line"; }
# A file that cannot be read is named with the system's reason.
grep -q 'missing.toml: <file>: cannot read the configuration file: No such file or directory' "$tmp/missing.out" ||
  { cat "$tmp/missing.out"; fail "missing file: the reason (strerror) is not given"; }
echo "check_config_cli: all cases pass"
