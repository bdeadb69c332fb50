#!/usr/bin/python3
"""Figures 9 and 10: person and robot paths of one game, coloured by time (blue = start, red = end)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import simplot  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

folder = simplot.folder_from_argv()
titles = {"skilled_db": "Figure 9: base trained by a skilled player (player tries sideways moves)",
          "unskilled_db": "Figure 10: base trained by an unskilled player"}
for key, title in titles.items():
    path = os.path.join(folder, "trajectory_%s.csv" % key)
    if not os.path.exists(path):
        continue
    rows = simplot.read_csv(path)
    t = [float(r["t"]) for r in rows]
    fig, ax = simplot.plt.subplots(figsize=(7, 6))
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
    fig.colorbar(lc, ax=ax, label="time (s)")
    ax.set_title(title + "\nperson: thick line, robot: dashed")
    simplot.save(fig, folder, "fig%s_trajectory_%s" % ("9" if key == "skilled_db" else "10", key))
