#!/usr/bin/env python3
"""Rig test: the unchanged robogame service plays full games in real time against robogame-rig (the
simulator's room, a skilled simulated player, the emulated laser, drives and cup switch).

Asserts: the laser, drives and cup come up; at least --games games are played to the end (the player takes
the ball from the cup and hands it back, seen by the rig); the robot moved (non-zero setpoints in the
service's candump log); the service's loop overran on at most --max-overrun-share of its ticks (the
documented tolerance for this shared build machine, docs/rig.md); the rig's own envelope check saw no speed,
acceleration or person-distance violation; SIGTERM ends the service with exit 0; with --tool, every game
the service acknowledged (`committed game ID`) is in its database, at least --games. The rig simulates the
laser where config/rig.toml's [robot] defaults put it (0.12 m in front of the centre) and the service gets
that mount in its [perception] section.

usage: rig_games_test.py --rig BIN --service BIN --work DIR [--preload LD_PRELOAD] [--games N]"""
import os
import re
import sys
import time

sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rig_harness as h  # noqa: E402


def main():
    def extra(ap):
        ap.add_argument("--games", type=int, default=3)
        ap.add_argument("--play-timeout", type=float, default=200.0)
        ap.add_argument("--max-overrun-share", type=float, default=0.02)

    def body(session, a):
        rig, checks = session.rig, session.checks
        service = session.bring_up({"laser": "ok", "drives": "ok", "cup": "ok"}, "laser, drives and cup")
        with open(rig.ready["service_config"]) as f:
            mount = re.findall(r"(?m)^laser_(x_m|y_m|heading_deg) = (\S+)$", f.read())
        checks.check("the service's perception has the rig's laser mount, in front of the centre",
                     dict(mount).get("x_m") not in (None, "0") and float(dict(mount)["x_m"]) > 0, str(mount))
        t_up = time.monotonic()
        end = t_up + a.play_timeout
        done = []
        while time.monotonic() < end and service.running():
            done = rig.lines(r"^game: ball back in the cup \(game (\d+) done after ([\d.]+) s\)")
            if len(done) >= a.games:
                break
            time.sleep(0.5)
        started = rig.lines(r"^game: ball taken by the player \(game (\d+) starts\)")
        checks.check("%d full games played in real time" % a.games, len(done) >= a.games,
                     "%d started, %d done in %.0f s: %s" % (len(started), len(done), time.monotonic() - t_up,
                                                           [float(m.group(2)) for _, m in done]))
        checks.check("the robot moved", h.moving_since(rig.can_log, t_up), "")
        if a.tool:
            # The service ends a game once the cup's level has settled; give it that before stopping it.
            end = time.monotonic() + 10.0
            while time.monotonic() < end and len(h.committed_games(service.text())) < len(done):
                time.sleep(0.2)
        health = service.health()
        ticks, overruns = int(health.get("ticks", "0")), int(health.get("overruns", "0"))
        checks.check("overruns on at most %.1f %% of the ticks" % (100 * a.max_overrun_share),
                     ticks > 0 and overruns <= a.max_overrun_share * ticks, service.health_line())
        code = service.terminate()
        checks.check("SIGTERM: exit 0", code == 0, "exit %s" % code)
        if a.tool:
            h.store_holds(checks, "every acknowledged game is in the database, at least %d" % a.games, a.tool,
                          rig.ready["store"], h.committed_games(service.text()), a.games)

    return h.test_main(body, extra_rig='player = "skilled"\nseed = 7', extra_args=extra,
                       envelope=["speed", "accel", "person"])


if __name__ == "__main__":
    sys.exit(main())
