#!/usr/bin/env python3
"""Rig test: the head's face follows a game. The unchanged robogame service plays against robogame-rig
(a skilled simulated player) with its head on the rig's emulated HT16K33 (DIR/head.sock); the rig decodes
the chip's display RAM back to the face file's expressions and logs each change (`head: expression NAME`).

Asserts: the head comes up with the devices (the service's devices line says head=ok) and the chip was set
up as the service's [head] section says (oscillator on, display on without blinking, dimming 9/16 from
brightness 8); once a game is played to the end, the decoded expressions hold, in this order, `looking`
(roaming), `surprised` (a person found), `offering` (driving to them with the ball), `taken` (the ball
picked up), `eager` or `watching` (evaluating a close or a far player) and `delighted` (the ball back),
then `looking` again; every expression decoded is one the face file knows (no frame the file does not
have reached the chip); `head unplug`: the service reports the head missing and the robot keeps moving,
stopped on no tick beyond its own loop overruns (a lost head is a warning, never a stop); `head replug`:
the head is ok again, the chip is set up anew and shows an expression again; SIGTERM leaves the chip in
standby with the display dark.

usage: rig_head_test.py --rig BIN --service BIN --work DIR [--preload LD_PRELOAD]"""
import os
import sys
import time

sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rig_harness as h  # noqa: E402

KNOWN = {"looking", "surprised", "offering", "taken", "eager", "watching", "delighted", "sad", "lonely",
         "fault", "sleeping"}
STORY = ["looking", "surprised", "offering", "taken", ("eager", "watching"), "delighted", "looking"]


def follows(sequence, story):
    """The index in `sequence` after the first run through `story` in order (gaps allowed), or -1."""
    i = 0
    for want in story:
        wants = want if isinstance(want, tuple) else (want,)
        while i < len(sequence) and sequence[i] not in wants:
            i += 1
        if i == len(sequence):
            return -1
        i += 1
    return i


def main():
    def extra(ap):
        ap.add_argument("--play-timeout", type=float, default=150.0)

    def body(session, a):
        rig, checks = session.rig, session.checks
        service = session.bring_up({"laser": "ok", "drives": "ok", "cup": "ok", "head": "ok"},
                                   "laser, drives, cup and head")
        setup = [m.group(0) for _, m in rig.lines(r"^head: oscillator (\w+), display (\w+), blink (\d), "
                                                   r"dimming (\d+)/16$")]
        checks.check("the chip is set up: oscillator and display on, no blink, dimming 9/16",
                     "head: oscillator on, display on, blink 0, dimming 9/16" in setup, str(setup))
        end = time.monotonic() + a.play_timeout
        names = []
        while time.monotonic() < end and service.running():
            names = [m.group(1) for _, m in rig.lines(r"^head: expression (\S+)$")]
            done = rig.lines(r"^game: ball back in the cup")
            if done and follows(names, STORY) >= 0:
                break
            time.sleep(0.5)
        print("decoded expressions:", " ".join(names), flush=True)
        checks.check("a game was played", len(rig.lines(r"^game: ball back in the cup")) >= 1, "")
        checks.check("the chip showed: " + " -> ".join(w if isinstance(w, str) else "|".join(w) for w in STORY),
                     follows(names, STORY) >= 0, " ".join(names))
        unknown = sorted(set(names) - KNOWN)
        checks.check("every frame on the chip is one of the face file's", not unknown, str(unknown))
        # The head goes away in the middle of play: a warning, never a stop.
        before, lines = service.devices(), service.devices_lines()
        overruns_before = int(service.health().get("overruns", "0"))
        t_unplug = rig.command("head unplug")
        gone = service.wait_devices({"head": "missing"}, 10.0, newer_than=lines)
        checks.check("head unplug: the service reports the head missing", gone, str(service.devices()))
        moving = h.wait_moving(session.can_log, 15.0)
        checks.check("head unplug: the robot keeps moving", moving is not None, "")
        after = service.devices()
        stopped = int(after.get("stopped_ticks", "0")) - int(before.get("stopped_ticks", "0"))
        overruns = int(service.health().get("overruns", "0")) - overruns_before
        checks.check("head unplug: no tick stopped beyond the loop's own overruns", stopped <= 2 * overruns,
                     "%d stopped ticks, %d overruns" % (stopped, overruns))
        lines = service.devices_lines()
        t_replug = rig.command("head replug")
        back = service.wait_devices({"head": "ok"}, 10.0, newer_than=lines)
        checks.check("head replug: the head is ok again", back, str(service.devices()))
        time.sleep(1.0)
        setups = [s for s, m in rig.lines(r"^head: oscillator on, display on, blink 0, dimming 9/16$")
                  if s > t_replug]
        shown = [s for s, m in rig.lines(r"^head: expression (\S+)$") if s > t_replug and m.group(1) in KNOWN]
        checks.check("head replug: the chip is set up anew and shows an expression", setups and shown,
                     "%d set-ups, %d expressions after the replug (unplugged at %.1f)" % (len(setups), len(shown),
                                                                                        t_unplug))
        code = service.terminate()
        checks.check("SIGTERM: exit 0", code == 0, "exit %s" % code)
        time.sleep(0.3)  # a rig tick or more: the last transactions are taken in
        last = rig.lines(r"^head: oscillator (\w+), display (\w+)")
        checks.check("after the stop the chip is in standby", bool(last) and last[-1][1].group(1) == "off",
                     last[-1][1].group(0) if last else "no head line")

    return h.test_main(body, extra_rig='player = "skilled"\nseed = 7', extra_args=extra,
                       envelope=["speed", "accel", "person"])


if __name__ == "__main__":
    sys.exit(main())
