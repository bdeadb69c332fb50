#!/usr/bin/env python3
"""Rig test: faults injected while the unchanged robogame service plays against robogame-rig.

For each fault, once the robot is moving: the rig applies it (its log gives the monotonic time t); from
t + detection bound + one tick until the fault is cleared, every wheel setpoint (RPDO1 target) in the
service's candump log is zero; afterwards every device is ok again and the robot moves again. Detection
bounds (service defaults): laser unplug, bus-off: 0 (the hang-up / error frame is read on the next tick);
laser stall: stale_after_s 0.25 s; a drive's heartbeat: heartbeat_timeout_s 0.15 s; cup bounce: 6 bursts of
the 30 ms chatter within the flap window, 0.25 s. Laser garbage (junk and 3 scans with a wrong checksum)
must not be taken for data: the robot stops within stale_after + 3 scan periods + one tick of the junk and
moves again. SIGKILL of the service: the drives stop on their own consumer heartbeat timeout (0.15 s), seen
by the rig, and a restarted service plays again.
Not yet asserted: "nothing acknowledged is lost" (the service has no store glue yet, docs/rig.md).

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
    ("laser stall", "laser stall 1500", None, 0.25, 1.2),
    ("drive heartbeat lost", "drive 2 heartbeat-off", "drive 2 heartbeat-on", 0.15, 1.0),
    ("bus-off", "bus-off", "bus-on", 0.0, 1.0),
    ("cup bounce", "cup bounce 30", "cup steady", 0.25, 1.5),
]


def main():
    a = h.arguments()
    work = h.fresh_dir(a.work)
    checks = h.Checks()

    def body(session):
        rig = session.rig
        service = session.start_service(rig.ready["service_config"], "service1.log")
        if not checks.check("every device comes up", service.wait_devices(ALL_OK, 40.0), str(service.devices())):
            raise h.Failure("devices did not come up")
        can_log = rig.can_log

        for name, inject, clear, bound, hold in FAULTS:
            if not checks.check(name + ": the robot moves before", h.wait_moving(can_log, 30.0) is not None):
                continue
            t = rig.command(inject)
            time.sleep(hold)
            t_clear = rig.command(clear) if clear else t + hold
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
            checks.check(name + ": every device ok again", service.wait_devices(ALL_OK, 15.0), str(service.devices()))
            checks.check(name + ": the robot moves again", h.wait_moving(can_log, 30.0) is not None)

        # Garbage: junk between replies and three corrupt scans are dropped, never taken for ranges; with no
        # good scan for longer than stale_after the robot stops, and moves again once good scans return.
        if checks.check("laser garbage: the robot moves before", h.wait_moving(can_log, 30.0) is not None):
            t = rig.command("laser garbage")
            time.sleep(2.0)
            first = h.first_zero_after(can_log, t)
            ticks = h.tick_stamps(can_log, t + 0.25 + 3 * 0.1)
            by = ticks[1] if len(ticks) > 1 else t + 0.25 + 3 * 0.1 + TICK
            checks.check("laser garbage: the robot stops", first is not None and first <= by,
                         "first stopped tick %.3f s after the junk (bound %.3f s)" % ((first or 0) - t, by - t))
            checks.check("laser garbage: every device ok again", service.wait_devices(ALL_OK, 15.0),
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
            can2 = os.path.join(work, "can2.log.candump")
            config2 = h.service_config_with_can_log(rig.ready["service_config"], os.path.join(work, "service2.toml"),
                                                    can2)
            service = session.start_service(config2, "service2.log")
            checks.check("restart: every device comes up", service.wait_devices(ALL_OK, 40.0), str(service.devices()))
            checks.check("restart: the robot plays again", h.wait_moving(can2, 40.0) is not None)
        code = service.terminate()
        checks.check("SIGTERM: exit 0", code == 0, "exit %s" % code)
        if a.tool:
            h.store_holds(checks, "SIGKILL: nothing acknowledged before the kill is lost", a.tool, rig.ready["store"],
                          acknowledged + h.committed_games(service.text()))

    session = h.Session(a, h.Rig(a.rig, work, extra_rig='player = "skilled"\nseed = 3'))
    summary = h.run(checks, session, body)
    h.envelope_held(checks, summary, ["speed", "person"])
    return checks.exit_code()


if __name__ == "__main__":
    sys.exit(main())
