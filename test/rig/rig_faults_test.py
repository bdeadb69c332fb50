#!/usr/bin/env python3
"""Rig test: faults injected while the unchanged robogame service plays against robogame-rig.

For each fault, once the robot is moving: the rig applies it (its log gives the monotonic time t); from
t + detection bound + one tick until the fault is cleared, every wheel setpoint (RPDO1 target) in the
service's candump log is zero; afterwards every device is ok again and the robot moves again. Detection
bounds (service defaults): laser unplug, bus-off: 0 (the hang-up / error frame is read on the next tick);
laser stall: the core's laser_timeout_s 0.3 s, counted from the newest scan's stamp (before the stall); a drive's heartbeat: heartbeat_timeout_s 0.15 s; a silent drive (no TPDO1
or heartbeat): the core's drives_timeout_s 0.1 s; a drive fault (EMCY): 0, and the service's fault reset brings drive 2
back to operation enabled (seen by the rig); cup bounce: 6 bursts of
the 30 ms chatter within the flap window, 0.25 s. Laser garbage (junk and 3 scans with a wrong checksum)
must not be taken for data: the robot stops within laser_timeout + 3 scan periods + one tick of the junk and
moves again. SIGKILL of the service: the drives stop on their own consumer heartbeat timeout (0.15 s), seen
by the rig, and a restarted service plays again; with --tool, every game acknowledged by either run is in
the database afterwards (nothing acknowledged is lost).

usage: rig_faults_test.py --rig BIN --service BIN --work DIR [--preload LD_PRELOAD]"""
import os
import sys
import time

sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rig_harness as h  # noqa: E402

TICK = h.TICK_S
ALL_OK = {"laser": "ok", "drives": "ok", "cup": "ok"}

# name, inject, clear, detection bound (s), how long the fault is held (s)
FAULTS = [
    ("laser unplug", "laser unplug", "laser replug", 0.0, 1.5),
    ("laser stall", "laser stall 1500", None, 0.3, 1.2),
    ("drive heartbeat lost", "drive 2 heartbeat-off", "drive 2 heartbeat-on", 0.15, 1.0),
    # Nothing from drive 2 (no TPDO1, no heartbeat): its TPDO1 is drives_timeout_s (0.1 s) old first.
    ("drive silent", "drive 2 silent", "drive 2 ok", 0.1, 1.0),
    # Drive 2 faults (EMCY 0x2310, fault reaction, fault): the EMCY is read on the next tick; the service
    # quick-stops all drives, resets the fault after recovery_hold_s (0.5 s) and enables them again.
    ("drive fault", "drive 2 fault", None, 0.0, 0.5),
    ("bus-off", "bus-off", "bus-on", 0.0, 1.0),
    ("cup bounce", "cup bounce 30", "cup steady", 0.25, 1.5),
]


def main():
    def body(session, a):
        rig, checks = session.rig, session.checks
        service = session.bring_up(ALL_OK, "laser, drives and cup")
        can_log = rig.can_log

        for name, inject, clear, bound, hold in FAULTS:
            if not checks.check(name + ": the robot moves before", h.wait_moving(can_log, 30.0) is not None):
                continue
            faults_before = int(service.devices().get("drive_faults", "0"))
            t = rig.command(inject)
            time.sleep(hold)
            t_clear = rig.command(clear) if clear else t + hold
            lines_at_clear = service.devices_lines()
            time.sleep(0.2)  # the candump writer thread
            # The detection bound falls before some tick; the robot must be stopped by the tick after that
            # one ("within one tick of detection"), counted in the service's own ticks, not in wall time.
            ticks = h.tick_stamps(can_log, t + bound)
            by = ticks[1] if len(ticks) > 1 else t + bound + TICK
            ok, detail = h.stopped_between(can_log, by, t_clear)
            checks.check(name + ": stopped from one tick after detection until cleared", ok, detail)
            first = h.first_zero_after(can_log, t)
            checks.check(name + ": stopped within one tick of the detection bound", first is not None and first <= by,
                         "first stopped tick %.3f s after injection (detection bound %.3f s, next tick by %.3f s)" %
                         ((first or 0) - t, bound, by - t))
            checks.check(name + ": every device ok again", service.wait_devices(ALL_OK, 15.0, lines_at_clear),
                         str(service.devices()))
            checks.check(name + ": the robot moves again", h.wait_moving(can_log, 30.0) is not None)
            if inject.startswith("drive") or inject == "bus-off":
                faults = int(service.devices().get("drive_faults", "0"))
                checks.check(name + ": one more drive fault counted", faults == faults_before + 1,
                             "drive_faults %d -> %d" % (faults_before, faults))
            if inject == "drive 2 fault":
                states = [(s, m.group(1)) for s, m in rig.lines(r"^drive 2: (fault|operation enabled)\b") if s >= t]
                names = [n for _, n in states]
                checks.check("drive fault: drive 2 went to fault and the service's fault reset enabled it again",
                             "fault" in names and "operation enabled" in names[names.index("fault"):],
                             str([(round(s - t, 3), n) for s, n in states]))

        # Garbage: junk between replies and three corrupt scans are dropped, never taken for ranges; with no
        # good scan for longer than laser_timeout the robot stops, and moves again once good scans return.
        if checks.check("laser garbage: the robot moves before", h.wait_moving(can_log, 30.0) is not None):
            t = rig.command("laser garbage")
            lines_at_clear = service.devices_lines()
            time.sleep(2.0)
            first = h.first_zero_after(can_log, t)
            ticks = h.tick_stamps(can_log, t + 0.3 + 3 * 0.1)
            by = ticks[1] if len(ticks) > 1 else t + 0.3 + 3 * 0.1 + TICK
            checks.check("laser garbage: the robot stops", first is not None and first <= by,
                         "first stopped tick %.3f s after the junk (bound %.3f s)" % ((first or 0) - t, by - t))
            checks.check("laser garbage: every device ok again", service.wait_devices(ALL_OK, 15.0, lines_at_clear),
                         str(service.devices()))
            checks.check("laser garbage: the robot moves again", h.wait_moving(can_log, 30.0) is not None)
            checks.check("laser garbage: the service is still running", service.running())

        # SIGKILL while playing, then a restart.
        acknowledged = []
        if a.tool:
            # So that the kill has something acknowledged to lose: wait for a durable game first.
            end = time.monotonic() + 120.0
            while time.monotonic() < end and not h.committed_games(service.text()):
                time.sleep(0.5)
            checks.check("a game is acknowledged before the SIGKILL", bool(h.committed_games(service.text())))
        if checks.check("SIGKILL: the robot moves before", h.wait_moving(can_log, 30.0) is not None):
            acknowledged = h.committed_games(service.text())
            t_kill = service.kill()
            time.sleep(1.0)
            lost = {int(m.group(1)): s for s, m in rig.lines(r"^drive (\d): master heartbeat lost") if s >= t_kill - 0.1}
            checks.check("SIGKILL: every drive stops on its own heartbeat timeout",
                         sorted(lost) == [1, 2, 3] and all(s - t_kill <= 0.15 + 3 * TICK for s in lost.values()),
                         "after %s s" % {n: round(s - t_kill, 3) for n, s in lost.items()})
            stopped = rig.lines(r"^status: .* v=([\d.]+) m/s")
            after = [float(m.group(1)) for s, m in stopped if s > t_kill + 0.6]
            rig.command("status")
            after += [float(m.group(1)) for s, m in rig.lines(r"^status: .* v=([\d.]+) m/s") if s > t_kill + 0.6]
            checks.check("SIGKILL: the robot stands", after and max(after) < 0.01, "speeds %s" % after[:3])
            service = session.bring_up(ALL_OK, "laser, drives and cup")
            checks.check("restart: the robot plays again", h.wait_moving(session.can_log, 40.0) is not None)
        code = service.terminate()
        checks.check("SIGTERM: exit 0", code == 0, "exit %s" % code)
        if a.tool:
            h.store_holds(checks, "SIGKILL: nothing acknowledged before the kill is lost", a.tool, rig.ready["store"],
                          acknowledged + h.committed_games(service.text()))

    return h.test_main(body, extra_rig='player = "skilled"\nseed = 3', envelope=["speed", "person"])


if __name__ == "__main__":
    sys.exit(main())
