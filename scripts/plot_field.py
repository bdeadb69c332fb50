#!/usr/bin/python3
"""Figures 3 and 4: the person-centred potential field (field_psi*.csv) with the person at (0, 0) looking
along +x."""
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import simplot  # noqa: E402

folder = simplot.folder_from_argv()
for path in sorted(glob.glob(os.path.join(folder, "field_psi*.csv"))):
    with open(path) as f:
        meta = dict(kv.split("=") for kv in f.readline().lstrip("# ").split())
        grid = [[float(v) for v in line.split(",")] for line in f if line.strip()]
    x0, y0, step = float(meta["x0"]), float(meta["y0"]), float(meta["step"])
    nx, ny = int(meta["nx"]), int(meta["ny"])
    xs = [x0 + i * step for i in range(nx)]
    ys = [y0 + j * step for j in range(ny)]
    fig, ax = simplot.plt.subplots(figsize=(7, 5.5))
    cs = ax.contourf(xs, ys, grid, levels=30, cmap="jet")
    fig.colorbar(cs, ax=ax, label="f")
    ax.arrow(0, 0, 0.4, 0, width=0.03, color="white")
    ax.plot(0, 0, "wo", markersize=10)
    best = min((grid[j][i], xs[i], ys[j]) for j in range(ny) for i in range(nx))
    ax.plot(best[1], best[2], "kx", markersize=10, label="minimum (%.2f, %.2f)" % (best[1], best[2]))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), along the person's heading")
    ax.set_ylabel("y (m)")
    ax.legend(loc="lower left")
    psi = float(meta["psi"])
    ax.set_title("Potential field at PSI = %.2f (figure %s)" % (psi, "3" if psi < 0.5 else "4"))
    simplot.save(fig, folder, "field_psi%.2f" % psi)
