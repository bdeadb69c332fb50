"""Shared helpers of the robogame-sim figure scripts (run with Debian's /usr/bin/python3 and python3-matplotlib)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def folder_from_argv():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.exit("usage: %s DATA_FOLDER" % os.path.basename(sys.argv[0]))
    return sys.argv[1]


def read_csv(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, body = rows[0], rows[1:]
    return [dict(zip(header, r)) for r in body]


def save(fig, folder, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(folder, "%s.%s" % (name, ext)), dpi=110, bbox_inches="tight")
    plt.close(fig)
    print("figure: %s/%s.png (and .svg)" % (folder, name))


def plot_cases(ax, rows, title):
    """Figure 6 style: every case an arrow at the person's position relative to the robot at (0, 0),
    along the person's heading, coloured by PSI."""
    import math

    xs = [float(r["x"]) for r in rows]
    ys = [float(r["y"]) for r in rows]
    hs = [float(r["heading"]) for r in rows]
    ps = [float(r["psi"]) for r in rows]
    u = [0.25 * math.cos(h) for h in hs]
    v = [0.25 * math.sin(h) for h in hs]
    ax.scatter(xs, ys, s=4, c="black", zorder=2)
    q = ax.quiver(xs, ys, u, v, ps, cmap="jet", clim=(0.0, 1.0), angles="xy", scale_units="xy", scale=1,
                  width=0.004, zorder=3)
    ax.plot([0], [0], marker="o", markersize=12, markerfacecolor="none", markeredgecolor="black")
    ax.annotate("robot", (0, 0), textcoords="offset points", xytext=(8, -12))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), robot frame: forward")
    ax.set_ylabel("y (m): left")
    mean = sum(ps) / len(ps) if ps else float("nan")
    ax.set_title("%s\n%d cases, mean PSI %.2f" % (title, len(ps), mean))
    ax.grid(alpha=0.3)
    return q
