#!/usr/bin/python3
"""Figures 9 and 10: person and robot paths of one game, coloured by time (blue = start, red = end)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import simplot  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

folder = simplot.folder_from_argv()
titles = {"skilled_db": "Figure 9: base trained by a skilled player,\nplayed by one who tries sideways moves",
          "unskilled_db": "Figure 10: base trained by an unskilled player"}
for key, title in titles.items():
    path = os.path.join(folder, "trajectory_%s.csv" % key)
    if not os.path.exists(path):
        continue
    rows = simplot.read_csv(path)
    t = [float(r["t"]) for r in rows]
    fig, (ax, dax) = simplot.plt.subplots(2, 1, figsize=(7, 9), gridspec_kw={"height_ratios": [3, 1.3]})
    for prefix, marker, label in (("robot", "s", "robot"), ("person", "o", "person")):
        xs = [float(r[prefix + "_x"]) for r in rows]
        ys = [float(r[prefix + "_y"]) for r in rows]
        segs = [[(xs[i], ys[i]), (xs[i + 1], ys[i + 1])] for i in range(len(xs) - 1)]
        lc = LineCollection(segs, cmap="jet", linewidths=3 if prefix == "person" else 1.5,
                            linestyles="solid" if prefix == "person" else "dashed")
        lc.set_array(t[:-1])
        ax.add_collection(lc)
        ax.plot(xs[0], ys[0], marker=marker, color="black", markersize=8, label=label + " (start)", linestyle="none")
    taken = next((i for i, r in enumerate(rows) if r["ball_in_cup"] == "0"), None)
    if taken is not None:
        ax.plot(float(rows[taken]["person_x"]), float(rows[taken]["person_y"]), "k*", markersize=12, label="ball taken")
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.colorbar(lc, ax=ax, label="time (s)", shrink=0.85)
    ax.set_title(title + "\nperson: thick line, robot: dashed")

    # Below: the robot's distance to the person and PSI against time; grey where the player steps
    # sideways around the robot (section 5.3), so whether it gets nearer then can be read off.
    dist = [((float(r["robot_x"]) - float(r["person_x"])) ** 2 + (float(r["robot_y"]) - float(r["person_y"])) ** 2) ** 0.5
            for r in rows]
    dax.plot(t, dist, color="black", lw=1.2, label="robot to person (m)")
    side = [r.get("sideways", "0") == "1" for r in rows]
    start = None
    labelled = False
    for i, stepping in enumerate(side + [False]):
        if stepping and start is None:
            start = t[i]
        elif not stepping and start is not None:
            dax.axvspan(start, t[i - 1], color="0.8", label=None if labelled else "sideways steps")
            labelled = True
            start = None
    dax.set_xlabel("time (s)")
    dax.set_ylabel("distance (m)")
    dax.grid(alpha=0.3)
    pax = dax.twinx()
    pax.plot(t, [float(r["psi"]) for r in rows], color="tab:red", lw=1, label="PSI")
    pax.set_ylim(0, 1.05)
    pax.set_ylabel("PSI", color="tab:red")
    lines = dax.get_legend_handles_labels()
    plines = pax.get_legend_handles_labels()
    dax.legend(lines[0] + plines[0], lines[1] + plines[1], loc="upper right", fontsize=8)
    fig.tight_layout()
    simplot.save(fig, folder, "fig%s_trajectory_%s" % ("9" if key == "skilled_db" else "10", key))
