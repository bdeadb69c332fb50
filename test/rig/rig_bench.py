#!/usr/bin/env python3
"""Benchmarks on the rig (docs/rig.md), numbers printed, never asserted:

  1. latency from the last byte of a scan leaving the emulated URG-04LX to the arrival at the emulated drive
     of the first setpoint frame (RPDO1 of drive 1) of the service tick that read that scan, median and p99
     over --scans scans. The tick that read it is the first whose `now` (its candump stamp) is at or after
     the last byte; the arrival is the rig's receive time of that tick's frame (the rig waits in ppoll on the
     CAN socket, so it stamps frames as they come). A pessimistic variant attributes a scan to the tick after
     when its last byte left less than --pty-margin-ms before the tick's `now` (the pty may not have passed it
     on yet);
  2. the service's tick period as the drives see it (intervals between drive 1's setpoint frames), as a
     histogram, and the service's own health line (work time quantiles, overruns, lateness);
  3. the service's resident memory: VmRSS and VmHWM from /proc/PID/status, sampled every second, with the
     case base as the service loaded it at start-up: --cases N first makes a database of N synthetic cases
     (`robogame-tool db-fill`, --tool) for the service's [store] path, and the service's log must say that
     it loaded N cases.

usage: rig_bench.py --rig BIN --service BIN --work DIR [--preload LD_PRELOAD] [--scans N]
                    [--cases N --tool ROBOGAME_TOOL]"""
import bisect
import os
import re
import subprocess
import sys
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rig_harness as h  # noqa: E402


def quantile(sorted_values, q):
    if not sorted_values:
        return float("nan")
    i = min(len(sorted_values) - 1, max(0, int(round(q * (len(sorted_values) - 1)))))
    return sorted_values[i]


def memory(pid):
    out = {}
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith(("VmRSS:", "VmHWM:")):
                    k, v = line.split(":", 1)
                    out[k] = int(v.split()[0])  # kB
    except OSError:
        pass
    return out


def main():
    a = h.arguments(lambda ap: (ap.add_argument("--scans", type=int, default=1100),
                                ap.add_argument("--pty-margin-ms", type=float, default=1.0),
                                ap.add_argument("--cases", type=int, default=0)))
    work = h.fresh_dir(a.work)
    latency_log = os.path.join(work, "latency.log")
    store = os.path.join(os.path.abspath(work), "robogame.db")
    if a.cases > 0:
        if not a.tool:
            print("--cases needs --tool (robogame-tool, for db-fill)")
            return 2
        r = subprocess.run([a.tool, "db-fill", store, "--cases", str(a.cases)], capture_output=True, text=True)
        print(r.stdout.strip() or r.stderr.strip(), flush=True)
        if r.returncode != 0:
            return 1
    rig = h.Rig(a.rig, work, extra_rig='latency_log = "%s"\nstatus_interval_s = 10\nlaser_period_s = 0.1007' % latency_log,
                extra_service='store_path = "%s"' % store)
    rig.start()
    service = h.Service(a.service, rig.ready["service_config"], a.preload, os.path.join(work, "service.log"))
    service.start()
    if not service.wait_devices({"laser": "ok", "drives": "ok", "cup": "ok"}, 40.0):
        print("devices did not come up:", service.devices())
        service.terminate()
        rig.stop()
        return 1
    loaded = re.search(r"store: \S+: (\d+) cases loaded", service.text())
    loaded = int(loaded.group(1)) if loaded else None
    print("service: %s cases loaded at start-up (database made with %d)" % (loaded, a.cases), flush=True)
    if loaded != a.cases:
        print("the service did not load the cases it was given")
        service.terminate()
        rig.stop()
        return 1
    t0 = time.monotonic()
    print("streaming: %d scans at 10 Hz, about %.0f s" % (a.scans, a.scans / 10.0 + 2), flush=True)
    peak = {}
    while time.monotonic() - t0 < a.scans / 10.0 + 2.0 and service.running():
        m = memory(service.proc.pid)
        for k, v in m.items():
            peak[k] = max(peak.get(k, 0), v)
        time.sleep(1.0)
    last_mem = memory(service.proc.pid)
    health = service.health_line()
    service.terminate()
    rig.stop()

    scans, arrivals = [], []
    with open(latency_log) as f:
        for line in f:
            kind, ns = line.split()
            (scans if kind == "scan" else arrivals).append(int(ns) * 1e-9)
    scans.sort()
    arrivals.sort()
    ticks = sorted({t for t, node, _, _ in h.rpdo1(rig.can_log) if node == 1})
    scans = [s for s in scans if t0 <= s and ticks and s < ticks[-1] - 0.1]

    def latencies(margin):
        out = []
        for s in scans:
            i = bisect.bisect_left(ticks, s + margin)
            if i >= len(ticks):
                continue
            j = bisect.bisect_left(arrivals, ticks[i])
            if j < len(arrivals):
                out.append(arrivals[j] - s)
        return sorted(out)

    period = 0.02
    for name, margin in (("latency", 0.0), ("latency, pessimistic (%.1f ms pty margin)" % a.pty_margin_ms,
                                           a.pty_margin_ms * 1e-3)):
        lat = latencies(margin)
        print("%s: %d scans: median %.2f ms, p90 %.2f ms, p99 %.2f ms, max %.2f ms (target p99 <= %.1f ms)" %
              (name, len(lat), 1e3 * quantile(lat, 0.5), 1e3 * quantile(lat, 0.9), 1e3 * quantile(lat, 0.99),
               1e3 * (lat[-1] if lat else float("nan")), 1e3 * period + 1.0))
    # Frame arrival after the tick's `now`: the service's read-step-write time plus the socket.
    send = []
    for t in ticks:
        j = bisect.bisect_left(arrivals, t)
        if j < len(arrivals) and arrivals[j] - t < period:
            send.append(arrivals[j] - t)
    send.sort()
    print("tick start to drive 1's setpoint at the rig: median %.3f ms, p99 %.3f ms, max %.3f ms" %
          (1e3 * quantile(send, 0.5), 1e3 * quantile(send, 0.99), 1e3 * (send[-1] if send else float("nan"))))
    window = [t for t in ticks if t >= t0]
    intervals = [b - a_ for a_, b in zip(window, window[1:])]
    edges = [0, 18, 19, 19.5, 20.5, 21, 22, 25, 30, 40, 1e9]
    counts = [0] * (len(edges) - 1)
    for iv in intervals:
        ms = iv * 1e3
        for k in range(len(edges) - 1):
            if edges[k] <= ms < edges[k + 1]:
                counts[k] += 1
                break
    print("tick period at the drives (%d intervals):" % len(intervals))
    for k, c in enumerate(counts):
        hi = "inf" if edges[k + 1] > 1e8 else "%g" % edges[k + 1]
        print("  [%5g, %4s) ms  %6d  %s" % (edges[k], hi, c, "#" * min(60, c * 60 // max(1, len(intervals)))))
    print("service health at the end:", health)
    print("service memory with %s cases loaded: VmRSS %s kB at the end, peak sampled VmRSS %s kB, VmHWM %s kB "
          "(target <= 16384 kB)" % (loaded, last_mem.get("VmRSS"), peak.get("VmRSS"), peak.get("VmHWM")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
