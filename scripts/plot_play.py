#!/usr/bin/python3
"""The play session: paths of the robot and the person coloured by time, and PSI, distance and the head's
expression over time (each change of expression marked on the timeline)."""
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

fig, (a1, a2, a3) = simplot.plt.subplots(3, 1, figsize=(10, 7), sharex=True,
                                         gridspec_kw={"height_ratios": [1, 1, 1.2]})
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
a2.grid(alpha=0.3)
a2.legend(loc="upper right")

# The head: one row per expression, a step line through the changes and a mark at each change.
face_path = os.path.join(folder, "play_face.csv")
changes = simplot.read_csv(face_path) if os.path.exists(face_path) else []
names = []
for r in changes:
    if r["expression"] not in names:
        names.append(r["expression"])
if changes:
    ct = [float(r["t"]) for r in changes] + [t[-1]]
    cy = [names.index(r["expression"]) for r in changes]
    a3.step(ct, cy + [cy[-1]], where="post", lw=0.8, color="0.5")
    a3.scatter(ct[:-1], cy, s=9, color="tab:red", zorder=3, label="expression changes (%d)" % len(changes))
    a3.set_yticks(range(len(names)))
    a3.set_yticklabels(names, fontsize=7)
    a3.set_ylim(-0.5, len(names) - 0.5)
    a3.legend(loc="upper right", fontsize=7)
a3.set_ylabel("face")
a3.set_xlabel("simulated time (s)")
a3.grid(alpha=0.3)
simplot.save(fig, folder, "play_psi_distance")
