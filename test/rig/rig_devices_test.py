#!/usr/bin/env python3
"""Rig test: the unchanged robogame service against robogame-rig's emulated devices, the parts that do not
need the robot to move: the drives and cup come up; bus-off, a drive's lost heartbeat and a chattering cup
switch are detected and recovered from, with quick-stop setpoints (controlword 0x0002, target 0) in the
service's candump log from one tick after detection until the fault is cleared; SIGKILL of the service makes
the drives stop on their own heartbeat timeout and a restarted service brings them back; SIGTERM ends with
every drive disabled and exit 0.

usage: rig_devices_test.py --rig BIN --service BIN --work DIR [--preload LD_PRELOAD]"""
import os
import sys
import time

sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rig_harness as h  # noqa: E402

HEARTBEAT_TIMEOUT_S = 0.15  # [drives] heartbeat_timeout_s (default)
CONSUMER_TIMEOUT_S = 0.15   # [drives] drive_consumer_ms (default): the drives' own stop


def quick_stopped_from(checks, name, can_log, detect_bound, until):
    """Every RPDO1 from the second service tick after `detect_bound` (one tick after detection) up to
    `until` is a quick stop with target 0, and there are some."""
    ticks = h.tick_stamps(can_log, detect_bound)
    detect_by = ticks[1] if len(ticks) > 1 else detect_bound + h.TICK_S
    frames = [f for f in h.rpdo1(can_log, since=detect_by) if f[0] <= until]
    bad = [f for f in frames if f[2] != 0x0002 or f[3] != 0]
    return checks.check(name, frames and not bad,
                        "%d RPDO1 in [%.3f, %.3f], %d not quick stop/zero%s" %
                        (len(frames), detect_by, until, len(bad), (": first %s" % (bad[0],)) if bad else ""))


def first_stop_tick_is_whole(checks, name, can_log, since):
    """The first tick after `since` that quick-stops any drive quick-stops all three with target 0."""
    frames = h.rpdo1(can_log, since=since)
    first = next((f for f in frames if f[2] == 0x0002), None)
    if first is None:
        return checks.check(name, False, "no quick stop after %.3f" % since)
    tick = [f for f in frames if abs(f[0] - first[0]) < 1e-6]
    ok = sorted(f[1] for f in tick) == [1, 2, 3] and all(f[2] == 0x0002 and f[3] == 0 for f in tick)
    return checks.check(name, ok, "detected %.3f s after injection: %s" % (first[0] - since, tick))


def main():
    def body(session, a):
        rig, checks = session.rig, session.checks
        service = session.bring_up({"drives": "ok", "cup": "ok"}, "drives and cup")
        enabled = {int(m.group(1)) for _, m in rig.lines(r"^drive (\d): operation enabled")}
        checks.check("the rig sees all three drives enabled", enabled == {1, 2, 3}, str(sorted(enabled)))

        # Bus-off: the error frame is read on the next tick; that tick quick-stops every drive.
        t = rig.command("bus-off")
        time.sleep(1.0)
        t_clear = rig.command("bus-on")
        time.sleep(0.3)
        first_stop_tick_is_whole(checks, "bus-off: the detecting tick quick-stops all drives", rig.can_log, t)
        quick_stopped_from(checks, "bus-off: quick stop from one tick after detection until bus-on", rig.can_log,
                           t, t_clear)
        checks.check("bus-off: drives recover", service.wait_devices({"drives": "ok"}, 15.0), str(service.devices()))

        # A drive's heartbeat lost: detected once it is heartbeat_timeout old.
        time.sleep(1.0)
        t = rig.command("drive 2 heartbeat-off")
        time.sleep(1.0)
        t_clear = rig.command("drive 2 heartbeat-on")
        time.sleep(0.3)
        first_stop_tick_is_whole(checks, "heartbeat lost: the detecting tick quick-stops all drives", rig.can_log, t)
        quick_stopped_from(checks, "heartbeat lost: quick stop from one tick after detection until it is back",
                           rig.can_log, t + HEARTBEAT_TIMEOUT_S, t_clear)
        checks.check("heartbeat lost: drives recover", service.wait_devices({"drives": "ok"}, 15.0),
                     str(service.devices()))
        d = service.devices()
        checks.check("two drive faults and two recoveries counted",
                     d.get("drive_faults") == "2" and d.get("drive_recoveries") == "2", str(d))

        # A chattering cup switch is reported (the robot is then stopped by the core) and clears once quiet.
        rig.command("cup bounce 30")
        checks.check("cup bounce: the service reports the cup faulty", service.wait_devices({"cup": "fault"}, 5.0),
                     str(service.devices()))
        rig.command("cup steady")
        checks.check("cup bounce: the cup is ok again once quiet", service.wait_devices({"cup": "ok"}, 8.0),
                     str(service.devices()))

        # SIGKILL: the drives stop on their own once our heartbeat is consumer-timeout old.
        t_kill = service.kill()
        time.sleep(1.0)
        lost = {int(m.group(1)): s for s, m in rig.lines(r"^drive (\d): master heartbeat lost") if s >= t_kill - 0.05}
        late = {n: s - t_kill for n, s in lost.items() if s - t_kill > CONSUMER_TIMEOUT_S + 3 * h.TICK_S}
        checks.check("SIGKILL: every drive stops on its own heartbeat timeout",
                     sorted(lost) == [1, 2, 3] and not late,
                     "after %s s" % {n: round(s - t_kill, 3) for n, s in lost.items()})

        # Restart: a new service run (its own CAN log) brings the drives back.
        service = session.bring_up({"drives": "ok", "cup": "ok"}, "drives and cup")
        can2 = session.can_log
        runs = rig.lines(r"^service: CAN master connected \(run (\d+)\)")
        checks.check("restart: the rig saw a second service run", len(runs) == 2, str(len(runs)))

        # SIGTERM: exit 0, every drive sent disable operation and then shutdown.
        t_term = time.monotonic()
        code = service.terminate()
        frames = h.rpdo1(can2, since=t_term)
        seq = {n: [f[2] for f in frames if f[1] == n] for n in (1, 2, 3)}
        orderly = all(0x0007 in s and 0x0006 in s and s.index(0x0007) < len(s) - 1 - s[::-1].index(0x0006)
                      for s in seq.values())
        checks.check("SIGTERM: exit 0", code == 0, "exit %s" % code)
        checks.check("SIGTERM: every drive gets disable operation, then shutdown", orderly,
                     str({n: ["0x%04x" % c for c in s[-4:]] for n, s in seq.items()}))
        time.sleep(0.3)
        left = {int(m.group(1)) for s, m in rig.lines(r"^drive (\d): ready to switch on") if s >= t_term}
        checks.check("SIGTERM: the rig sees every drive in ready to switch on", left == {1, 2, 3}, str(sorted(left)))

    return h.test_main(body)


if __name__ == "__main__":
    sys.exit(main())
