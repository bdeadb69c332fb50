#!/usr/bin/env bash
# Issue 16: the service (app/robogame/) names no CiA 402 object, controlword, statusword or drive frame;
# the drive protocol, the orderly stop's disable sequence included, is hal/drive's (DriveBus::stop_step).
# A second run on a probe file that does name one checks that the pattern still finds it.
#   service_speaks_no_drive_protocol.sh REPO_ROOT
set -euo pipefail
root="$1"
pattern='cia402|cia301|controlword|statusword|encode_rpdo|encode_sync|0x60[0-9A-Fa-f]{2}'
probe="$(mktemp)"
trap 'rm -f "$probe"' EXIT
echo 'send(encode_rpdo1(node, Rpdo1{controlword::kShutdown, 0}));' >"$probe"
if ! grep -Eiq "$pattern" "$probe"; then
  echo "the pattern no longer finds a controlword in the probe"
  exit 1
fi
if grep -EinH "$pattern" "$root"/app/robogame/*.cpp "$root"/app/robogame/*.hpp; then
  echo "app/robogame names the drive protocol (above); it belongs to hal/drive"
  exit 1
fi
echo "app/robogame names no drive protocol object"
