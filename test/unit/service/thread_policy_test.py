#!/usr/bin/python3
"""The policy of every thread of a running service (issue 16, item 4).

Runs `robogame --builtin-player` with [loop] realtime = true, started the way the old unit started it
(under SCHED_FIFO, as CPUSchedulingPolicy=fifo did), and reads /proc/PID/task/*/stat while it plays: the
loop's thread (the main thread) must be SCHED_FIFO at [loop] realtime_priority, every other thread
(logger, store writer, device opener, control server, signal reporter) SCHED_OTHER, and the memory locked
(VmLck > 0). A second run with realtime = false: every thread SCHED_OTHER, nothing locked. A third run
with realtime_required = true as user nobody with RLIMIT_RTPRIO 0 (SCHED_FIFO refused): the service must
exit 1 with the refusal and realtime_required in its log, before its loop runs.
Exit 77 (skipped) when this machine refuses SCHED_FIFO to the test itself. With --sanitized (an
AddressSanitizer build, whose runtime makes mlockall a no-op because of its shadow memory) VmLck is not
checked.

    thread_policy_test.py ROBOGAME_BINARY WORK_DIR [--sanitized]
"""
import os
import resource
import shutil
import subprocess
import sys
import time

SCHED_OTHER = 0
SCHED_FIFO = 1
PRIORITY = 7  # low: the test shares the machine


def fifo_allowed():
    try:
        pid = os.fork()
    except OSError:
        return False
    if pid == 0:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
            os._exit(0)
        except OSError:
            os._exit(1)
    _, status = os.waitpid(pid, 0)
    return os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0


def threads(pid):
    """{tid: (name, policy, rt_priority)} of the process's threads now."""
    out = {}
    task = "/proc/%d/task" % pid
    for tid in os.listdir(task):
        try:
            with open("%s/%s/stat" % (task, tid)) as f:
                stat = f.read()
        except OSError:
            continue  # the thread ended meanwhile
        name = stat[stat.index("(") + 1:stat.rindex(")")]
        fields = stat[stat.rindex(")") + 2:].split()
        # After the name: field 3 is fields[0]; rt_priority is field 40, policy field 41.
        out[int(tid)] = (name, int(fields[41 - 3]), int(fields[40 - 3]))
    return out


def locked_kib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmLck:"):
                return int(line.split()[1])
    return -1


NOBODY = 65534


def run_service(binary, work, realtime, start_fifo, required=False, unprivileged=False):
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    if unprivileged:
        os.chmod(work, 0o777)
    config = os.path.join(work, "robogame.toml")
    with open(config, "w") as f:
        f.write("[loop]\nrealtime = %s\nrealtime_priority = %d\nrealtime_required = %s\n" %
                ("true" if realtime else "false", PRIORITY, "true" if required else "false"))
        f.write('[store]\npath = "%s/robogame.db"\n' % work)
        f.write('[control]\nsocket = "%s/control.sock"\n' % work)
    env = dict(os.environ)
    env.pop("JOURNAL_STREAM", None)
    env.pop("NOTIFY_SOCKET", None)

    def as_unit_did():
        if start_fifo:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(PRIORITY))
        if unprivileged:
            # No CAP_SYS_NICE and no real-time allowance: SCHED_FIFO is refused.
            resource.setrlimit(resource.RLIMIT_RTPRIO, (0, 0))
            if os.geteuid() == 0:
                os.setgid(NOBODY)
                os.setgroups([])
                os.setuid(NOBODY)

    log_path = os.path.join(work, "service.log")
    log = open(log_path, "w")
    proc = subprocess.Popen([binary, "--config", config, "--builtin-player", "--duration", "4"], stdout=log,
                            stderr=subprocess.STDOUT, env=env, preexec_fn=as_unit_did)
    seen = {}
    locked = -1
    deadline = time.monotonic() + 20.0
    try:
        # Wait for the loop to run, then sample for a second and a half (threads may start late).
        while time.monotonic() < deadline and "loop: running" not in open(log_path).read():
            if proc.poll() is not None:
                break
            time.sleep(0.05)
        end = time.monotonic() + 1.5
        while time.monotonic() < end and proc.poll() is None:
            try:
                for tid, t in threads(proc.pid).items():
                    seen[tid] = t
                locked = max(locked, locked_kib(proc.pid))
            except OSError:
                break
            time.sleep(0.1)
        code = proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
    return proc.pid, code, seen, locked, open(log_path).read()


def main():
    binary, work = sys.argv[1], sys.argv[2]
    sanitized = "--sanitized" in sys.argv[3:]
    if not fifo_allowed():
        print("SKIP: this machine refuses SCHED_FIFO (no CAP_SYS_NICE, RLIMIT_RTPRIO 0)")
        return 77
    failures = []

    pid, code, seen, locked, log = run_service(binary, os.path.join(work, "realtime"), True, True, required=True)
    print("realtime = true, started under SCHED_FIFO: exit %d, VmLck %d kB" % (code, locked))
    for tid, (name, policy, prio) in sorted(seen.items()):
        print("  %d %-16s policy %d priority %d" % (tid, name, policy, prio))
    if code != 0:
        failures.append("realtime run exited %d:\n%s" % (code, log))
    if pid not in seen:
        failures.append("the loop's thread was never seen")
    elif seen[pid][1:] != (SCHED_FIFO, PRIORITY):
        failures.append("loop thread: policy %d priority %d, wanted SCHED_FIFO %d" % (seen[pid][1], seen[pid][2],
                                                                                     PRIORITY))
    helpers = {tid: t for tid, t in seen.items() if tid != pid}
    if len(helpers) < 4:
        failures.append("only %d helper threads seen (logger, store, opener, control, signals)" % len(helpers))
    for tid, (name, policy, prio) in helpers.items():
        if policy != SCHED_OTHER:
            failures.append("helper %d (%s): policy %d priority %d, wanted SCHED_OTHER" % (tid, name, policy, prio))
    if locked <= 0 and not sanitized:
        failures.append("memory not locked (VmLck %d kB)" % locked)
    elif sanitized:
        print("sanitized build: VmLck not checked (the sanitizer runtime ignores mlockall)")

    pid, code, seen, locked, log = run_service(binary, os.path.join(work, "normal"), False, False)
    print("realtime = false: exit %d, %d threads, VmLck %d kB" % (code, len(seen), locked))
    if code != 0:
        failures.append("normal run exited %d:\n%s" % (code, log))
    for tid, (name, policy, prio) in seen.items():
        if policy != SCHED_OTHER:
            failures.append("realtime = false, thread %d (%s): policy %d" % (tid, name, policy))
    if locked != 0:
        failures.append("realtime = false locked %d kB" % locked)

    pid, code, seen, locked, log = run_service(binary, os.path.join(work, "refused"), True, False, required=True,
                                               unprivileged=True)
    print("realtime_required = true, SCHED_FIFO refused: exit %d" % code)
    if code != 1:
        failures.append("a refused required real time: exit %d, wanted 1:\n%s" % (code, log))
    if "realtime_required = true: not running" not in log:
        failures.append("a refused required real time: the log does not name it:\n%s" % log)
    if "loop: running" in log:
        failures.append("a refused required real time: the loop ran anyway:\n%s" % log)

    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
