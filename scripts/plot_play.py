#!/usr/bin/python3
"""The play session: paths of the robot and the person coloured by time, and PSI and distance over time."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import simplot  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

folder = simplot.folder_from_argv()
rows = simplot.read_csv(os.path.join(folder, "play_trajectory.csv"))
t = [float(r["t"]) for r in rows]
fig, ax = simplot.plt.subplots(figsize=(7, 6))
for prefix, width in (("robot", 1.2), ("person", 2.0)):
    xs = [float(r[prefix + "_x"]) for r in rows]
    ys = [float(r[prefix + "_y"]) for r in rows]
    lc = LineCollection([[(xs[i], ys[i]), (xs[i + 1], ys[i + 1])] for i in range(len(xs) - 1)], cmap="jet",
                        linewidths=width, linestyles="solid" if prefix == "person" else "dashed")
    lc.set_array(t[:-1])
    ax.add_collection(lc)
ax.autoscale()
ax.set_aspect("equal")
ax.set_title("Session paths (person solid, robot dashed), coloured by time")
fig.colorbar(lc, ax=ax, label="time (s)")
ax.grid(alpha=0.3)
simplot.save(fig, folder, "play_paths")

fig, (a1, a2) = simplot.plt.subplots(2, 1, figsize=(10, 5), sharex=True)
a1.plot(t, [float(r["psi"]) for r in rows], lw=1)
a1.set_ylabel("PSI")
a1.set_ylim(0, 1)
a1.grid(alpha=0.3)
import math  # noqa: E402
d = [math.hypot(float(r["robot_x"]) - float(r["person_x"]), float(r["robot_y"]) - float(r["person_y"])) for r in rows]
a2.plot(t, d, lw=1)
held = [0.2 if r["ball_in_cup"] == "0" else None for r in rows]
a2.plot(t, held, lw=4, color="tab:orange", label="player holds the ball")
a2.set_ylabel("distance (m)")
a2.set_xlabel("simulated time (s)")
a2.grid(alpha=0.3)
a2.legend(loc="upper right")
simplot.save(fig, folder, "play_psi_distance")
