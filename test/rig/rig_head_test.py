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
have reached the chip); SIGTERM leaves the chip in standby with the display dark.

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
