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

# One small panel per game (the rows up to its end), on the same room axes, so that no straight jumps join
# one game's path to the next and each game's path can be read on its own.
games = []
for r in rows:
    if not games or games[-1][0] != r["game"]:
        games.append((r["game"], []))
    games[-1][1].append(r)
games = [g for g in games if len(g[1]) > 1]  # the row after the last game ends is no game
longest = max(float(sel[-1]["t"]) - float(sel[0]["t"]) for _, sel in games) if games else 1.0
xs_all = [float(r[p + "_x"]) for r in rows for p in ("robot", "person")]
ys_all = [float(r[p + "_y"]) for r in rows for p in ("robot", "person")]
lims = ((min(xs_all) - 0.2, max(xs_all) + 0.2), (min(ys_all) - 0.2, max(ys_all) + 0.2))
cols = min(5, len(games))
nrows = (len(games) + cols - 1) // cols
fig, axes = simplot.plt.subplots(nrows, cols, figsize=(3.2 * cols, 3.0 * nrows + 0.6), squeeze=False)
lc = None
for ax, (game, sel) in zip(axes.flat, games):
    gt = [float(r["t"]) for r in sel]
    for prefix, width in (("robot", 1.0), ("person", 1.6)):
        xs = [float(r[prefix + "_x"]) for r in sel]
        ys = [float(r[prefix + "_y"]) for r in sel]
        lc = LineCollection([[(xs[i], ys[i]), (xs[i + 1], ys[i + 1])] for i in range(len(xs) - 1)], cmap="jet",
                            linewidths=width, linestyles="solid" if prefix == "person" else "dashed")
        lc.set_array([x - gt[0] for x in gt[:-1]])
        lc.set_clim(0.0, longest)
        ax.add_collection(lc)
    ax.set_xlim(*lims[0])
    ax.set_ylim(*lims[1])
    ax.set_aspect("equal")
    ax.set_title("game %s, %.0f s" % (game, gt[-1] - gt[0]), fontsize=9)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)
for ax in list(axes.flat)[len(games):]:
    ax.set_visible(False)
if lc is not None:
    fig.colorbar(lc, ax=axes.ravel().tolist(), label="time into the game (s)", shrink=0.8)
fig.suptitle("Paths per game (person solid, robot dashed), coloured by time")
simplot.save(fig, folder, "play_paths")

fig, (a1, a2, a3) = simplot.plt.subplots(3, 1, figsize=(10, 7), sharex=True,
                                         gridspec_kw={"height_ratios": [1, 1, 1.2]})
a1.plot(t, [float(r["psi"]) for r in rows], lw=0.8, color="tab:blue", label="per tick")
# PSI per evaluation period: the mean over the period's Evaluate rows, drawn over the period's span.
if "period" in rows[0]:
    spans = {}
    for r in rows:
        if r["state"] == "evaluate":
            key = (r["game"], r["period"])
            spans.setdefault(key, []).append((float(r["t"]), float(r["psi"])))
    first = True
    for pts in spans.values():
        mean = sum(p for _, p in pts) / len(pts)
        a1.plot([pts[0][0], pts[-1][0]], [mean, mean], lw=2.5, color="tab:red",
                label="mean per evaluation period" if first else None)
        first = False
a1.legend(loc="upper right", fontsize=7)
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
