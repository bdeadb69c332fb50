"""Harness of the rig tests: starts robogame-rig and the unchanged robogame service against it, sends
fault commands, and reads what happened from the rig's log (its own monotonic time stamps), the service's
log and the service's candump log of the CAN traffic.

Times: the rig's log lines, the candump stamps (the service loop's `now`) and time.monotonic() here are all
CLOCK_MONOTONIC, so they compare directly."""
import argparse
import os
import re
import shutil
import signal
import struct
import subprocess
import time

TICK_S = 0.02  # the service's period at 50 Hz


class Failure(Exception):
    pass


class Checks:
    """Collects named checks; each prints PASS/FAIL at once."""

    def __init__(self):
        self.failed = []
        self.passed = 0

    def check(self, name, ok, detail=""):
        if ok:
            self.passed += 1
            print("PASS", name, ("(" + detail + ")") if detail else "", flush=True)
        else:
            self.failed.append(name)
            print("FAIL", name + ":", detail, flush=True)
        return ok

    def exit_code(self):
        print("%d passed, %d failed%s" % (self.passed, len(self.failed),
                                          (": " + ", ".join(self.failed)) if self.failed else ""), flush=True)
        return 1 if self.failed else 0


def rpdo1(path, since=None):
    """[(stamp, node, controlword, target)] of every RPDO1 (0x201..0x203) the service sent, from a candump
    log, optionally from `since` on."""
    out = []
    if not os.path.exists(path):
        return out
    rx = re.compile(r"^\((\d+\.\d+)\) \S+ 20([123])#([0-9A-Fa-f]{12})\s*$")
    with open(path) as f:
        for line in f:
            m = rx.match(line)
            if m:
                t = float(m.group(1))
                if since is not None and t < since:
                    continue
                cw, target = struct.unpack("<Hi", bytes.fromhex(m.group(3)))
                out.append((t, int(m.group(2)), cw, target))
    return out


class Rig:
    def __init__(self, rig_bin, work, extra_rig="", extra_service=""):
        self.bin = rig_bin
        work = os.path.abspath(work)  # the rig wants absolute paths: the service runs from elsewhere
        self.work = work
        self.dir = os.path.join(work, "dev")
        self.log_path = os.path.join(work, "rig.log")
        self.can_log = os.path.join(work, "can.log.candump")
        self.config = os.path.join(work, "rig.toml")
        with open(self.config, "w") as f:
            f.write('[rig]\ndir = "%s"\n%s\n[service]\ncan_log = "%s"\nhealth_interval_s = 1.0\n%s\n' %
                    (self.dir, extra_rig, self.can_log, extra_service))
        self.proc = None
        self.ready = {}

    def start(self, timeout=30.0):
        self.proc = subprocess.Popen([self.bin, "--config", self.config], stdout=open(self.log_path, "w"),
                                     stderr=subprocess.STDOUT)
        ready = os.path.join(self.dir, "ready")
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if os.path.exists(ready):
                with open(ready) as f:
                    self.ready = dict(l.strip().split("=", 1) for l in f if "=" in l)
                return
            if self.proc.poll() is not None:
                raise Failure("robogame-rig exited with %s: %s" % (self.proc.returncode, self.text()[-2000:]))
            time.sleep(0.05)
        raise Failure("robogame-rig did not write its ready file within %.0f s" % timeout)

    def text(self):
        with open(self.log_path) as f:
            return f.read()

    def lines(self, pattern):
        """[(stamp, match)] of rig log lines matching `pattern` (a regex over the text after the stamp)."""
        rx = re.compile(pattern)
        out = []
        for line in self.text().splitlines():
            stamp, _, rest = line.partition(" ")
            m = rx.search(rest)
            if m:
                try:
                    out.append((float(stamp), m))
                except ValueError:
                    pass
        return out

    def command(self, cmd, timeout=5.0):
        """Sends one command; returns the rig's monotonic time at which it applied it."""
        applied = lambda: [s for s, m in self.lines(r"^command: (.*)$") if m.group(1) == cmd]
        before = len(applied())
        with open(self.ready["control"], "w") as f:
            f.write(cmd + "\n")
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            hits = applied()
            if len(hits) > before:
                return hits[-1]
            time.sleep(0.02)
        raise Failure("the rig did not apply '%s' within %.0f s" % (cmd, timeout))

    def stop(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode if self.proc is not None else None

    def summary(self):
        hits = self.lines(r"^summary: (.*)$")
        if not hits:
            return {}
        return dict(kv.split("=", 1) for kv in hits[-1][1].group(1).split())


class Service:
    def __init__(self, service_bin, config, preload, log_path):
        self.bin = service_bin
        self.config = config
        self.preload = preload
        self.log_path = log_path
        self.proc = None

    def start(self):
        env = dict(os.environ)
        if self.preload:
            env["LD_PRELOAD"] = self.preload
        env.pop("JOURNAL_STREAM", None)
        env.pop("NOTIFY_SOCKET", None)
        env.setdefault("ASAN_OPTIONS", "detect_leaks=1")
        self.proc = subprocess.Popen([self.bin, "--config", self.config], env=env,
                                     stdout=open(self.log_path, "a"), stderr=subprocess.STDOUT)

    def text(self):
        with open(self.log_path) as f:
            return f.read()

    def _latest(self, tag):
        """The key=value fields of the latest log line with ` TAG: `, {} before the first."""
        last = None
        for line in self.text().splitlines():
            if " %s: " % tag in line:
                last = line
        if last is None:
            return {}
        return dict(kv.split("=", 1) for kv in last.split(" %s: " % tag, 1)[1].split() if "=" in kv)

    def devices(self):
        return self._latest("devices")

    def devices_lines(self):
        """How many devices lines the service has logged so far."""
        return self.text().count(" devices: ")

    def health_line(self):
        lines = [l for l in self.text().splitlines() if " health: " in l]
        return lines[-1].split(" health: ", 1)[1] if lines else ""

    def health(self):
        return self._latest("health")

    def wait_devices(self, want, timeout, newer_than=0):
        """Waits until the latest devices line, one of those after the first `newer_than` (devices_lines()
        before a fault: so that a line from before it does not count), has every key=value of `want`.
        Returns True when it did."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            d = self.devices() if self.devices_lines() > newer_than else {}
            if d and all(d.get(k) == v for k, v in want.items()):
                return True
            if self.proc.poll() is not None:
                return False
            time.sleep(0.1)
        return False

    def kill(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()
        return time.monotonic()

    def terminate(self, timeout=20):
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return None

    def running(self):
        return self.proc is not None and self.proc.poll() is None


def moving_since(can_log, since):
    """Whether any RPDO1 stamped after `since` has a non-zero target."""
    return any(f[3] != 0 for f in rpdo1(can_log, since=since))


def wait_moving(can_log, timeout, window=0.3):
    """Waits until the service has sent a non-zero setpoint within the last `window` seconds. Returns the
    time it did, or None."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        now = time.monotonic()
        if moving_since(can_log, now - window):
            return now
        time.sleep(0.1)
    return None


def stopped_between(can_log, t0, t1):
    """(ok, detail): every RPDO1 stamped in [t0, t1] has target 0, and there is at least one."""
    frames = [f for f in rpdo1(can_log, since=t0) if f[0] <= t1]
    moving = [f for f in frames if f[3] != 0]
    ok = bool(frames) and not moving
    return ok, "%d RPDO1 in [%.3f, %.3f] (%.3f s), %d non-zero%s" % (
        len(frames), t0, t1, t1 - t0, len(moving), (": first %s" % (moving[0],)) if moving else "")


def tick_stamps(can_log, since):
    """Sorted stamps (the loop's `now`) of the service ticks that sent RPDO1s after `since`."""
    return sorted({f[0] for f in rpdo1(can_log, since=since)})


def first_zero_after(can_log, since):
    """Stamp of the first tick after `since` whose RPDO1s all have target 0, or None."""
    ticks = {}
    for f in rpdo1(can_log, since=since):
        ticks.setdefault(f[0], []).append(f[3])
    for t in sorted(ticks):
        if all(v == 0 for v in ticks[t]):
            return t
    return None


def service_config_with_can_log(source, target, can_log):
    """Copies the rig's service configuration to `target` with another [can] log (a restarted service
    truncates its log file, so each run gets its own)."""
    with open(source) as f:
        text = f.read()
    with open(target, "w") as f:
        f.write(re.sub(r'(?m)^log = ".*"$', 'log = "%s"' % can_log, text))
    return target


def fresh_dir(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def arguments(extra=None):
    """The command line every rig test takes (--rig, --service, --work, --preload), plus `extra(parser)`."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--rig", required=True)
    ap.add_argument("--service", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--preload", default="")
    ap.add_argument("--tool", default="", help="robogame-tool: also check the service's database")
    if extra is not None:
        extra(ap)
    return ap.parse_args()


class Session:
    """The rig and the current service run of one test; `service` is replaced on a restart."""

    def __init__(self, args, rig, checks=None):
        self.args = args
        self.rig = rig
        self.checks = checks
        self.service = None
        self.runs = 0

    def start_service(self, config, log_name):
        self.service = Service(self.args.service, config, self.args.preload, os.path.join(self.args.work, log_name))
        self.service.start()
        self.runs += 1
        return self.service

    def bring_up(self, want, what, timeout=40.0):
        """Starts the service on the rig's configuration (the first run) or, after one, a restart with its own
        CAN log (a restarted service truncates its log file, so each run gets its own: WORK/canN.log.candump,
        serviceN.toml, serviceN.log). Checks that the devices in `want` reach their states within `timeout`
        (`what` names them in the check); raises Failure when they do not. Returns the service."""
        n = self.runs + 1
        config = self.rig.ready["service_config"]
        self.can_log = self.rig.can_log
        if n > 1:
            self.can_log = os.path.join(self.args.work, "can%d.log.candump" % n)
            config = service_config_with_can_log(config, os.path.join(self.args.work, "service%d.toml" % n),
                                                 self.can_log)
        service = self.start_service(config, "service%d.log" % n)
        up = service.wait_devices(want, timeout)
        self.checks.check(("restart: " if n > 1 else "") + what + " come up", up, str(service.devices()))
        if not up:
            raise Failure("devices did not come up")
        return service


def run(checks, session, body):
    """Starts the rig, runs body(session) (a Failure is a failed check), then stops the service and the rig
    (the rig must exit 0). Returns the rig's summary fields."""
    try:
        session.rig.start()
        body(session)
    except Failure as e:
        checks.check("harness", False, str(e))
    finally:
        if session.service is not None and session.service.running():
            session.service.terminate()
        code = session.rig.stop()
        checks.check("the rig exits 0", code == 0, "exit %s" % code)
    summary = session.rig.summary()
    print("rig summary:", " ".join("%s=%s" % kv for kv in summary.items()), flush=True)
    return summary


def test_main(body, extra_rig="", extra_args=None, envelope=None):
    """The frame of every rig test: the command line (arguments(extra_args)), a fresh work folder, the
    checks, the rig (with `extra_rig` lines in its [rig] section); runs body(session, args) inside run();
    then, when `envelope` lists kinds (speed, accel, person), checks the rig's envelope summary for them.
    Returns the process exit code (1 when any check failed)."""
    a = arguments(extra_args)
    fresh_dir(a.work)
    checks = Checks()
    session = Session(a, Rig(a.rig, a.work, extra_rig=extra_rig), checks)
    summary = run(checks, session, lambda s: body(s, a))
    if envelope:
        envelope_held(checks, summary, envelope)
    return checks.exit_code()


def envelope_held(checks, summary, kinds):
    """Checks that the rig's summary counts no violation of each of `kinds` (speed, accel, person)."""
    detail = {"speed": "speed %s (max %s m/s)" % (summary.get("speed_violations"), summary.get("max_speed")),
              "accel": "acceleration %s (max %s m/s^2)" % (summary.get("accel_violations"), summary.get("max_accel")),
              "person": "person %s (closest approach %s m)" % (summary.get("person_violations"),
                                                              summary.get("min_approach_distance"))}
    return checks.check("the rig's envelope check saw no %s violation" % "/".join(kinds),
                        bool(summary) and all(summary.get(k + "_violations") == "0" for k in kinds),
                        ", ".join(detail[k] for k in kinds))


def committed_games(log_text):
    """Game ids the service logged as durable (`committed game ID`), in order."""
    return [int(m.group(1)) for m in re.finditer(r"committed game (\d+)", log_text)]


def stored_games(tool, store_path):
    """{id: result} of the games table, read with `robogame-tool db export PATH --table games`; raises
    Failure when the tool fails."""
    r = subprocess.run([tool, "db", "export", store_path, "--table", "games"], capture_output=True, text=True)
    if r.returncode != 0:
        raise Failure("robogame-tool db export %s: exit %d: %s" % (store_path, r.returncode, r.stderr.strip()))
    rows = r.stdout.strip().splitlines()[1:]
    return {int(row.split(",")[0]): row.split(",")[5] for row in rows if row}


def store_holds(checks, name, tool, store_path, committed, at_least=0):
    """Checks that every game the service acknowledged is in the database (and at least `at_least`)."""
    games = stored_games(tool, store_path)
    missing = [g for g in committed if g not in games]
    return checks.check(name, not missing and len(committed) >= at_least,
                        "%d acknowledged, %d stored (%s), missing %s" %
                        (len(committed), len(games), ", ".join("%d %s" % kv for kv in sorted(games.items())),
                         missing))
