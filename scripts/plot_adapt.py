#!/usr/bin/python3
"""Figures 7 and 8: the mean PSI of the base after every lookup while a second player takes over, and the
base before and after."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import simplot  # noqa: E402

folder = simplot.folder_from_argv()
rows = simplot.read_csv(os.path.join(folder, "adapt_mean_psi.csv"))
runs = sorted(set(r["run"] for r in rows))
fig, axes = simplot.plt.subplots(len(runs), 1, figsize=(8, 3.2 * len(runs)), squeeze=False)
for ax, run in zip(axes[:, 0], runs):
    sel = [r for r in rows if r["run"] == run]
    for phase, colour, label in (("1", "tab:blue", "first player trains"), ("2", "tab:red", "second player plays")):
        pts = [r for r in sel if r["phase"] == phase]
        ax.plot([int(r["lookup"]) for r in pts], [float(r["mean_psi"]) for r in pts], color=colour, lw=1, label=label)
        # Under an id of their own the second player's cases are a base of their own within the base.
        if phase == "2" and run.endswith("_two_ids") and pts and "person_mean_psi" in pts[0]:
            ax.plot([int(r["lookup"]) for r in pts], [float(r["person_mean_psi"]) for r in pts], color="tab:orange",
                    lw=1, ls="--", label="second player's own cases")
    ax.set_ylim(0, 1)
    ax.set_xlabel("lookup in the case base")
    ax.set_ylabel("mean PSI of the base")
    ax.set_title(run.replace("_two_ids", ": second player under an id of their own").replace("_", " "))
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
fig.subplots_adjust(hspace=0.5)
fig.suptitle("Figure 8: mean PSI after every lookup (paper: 0.5 -> 0.25 with the unskilled player, then rising)")
simplot.save(fig, folder, "fig8_adapt_mean_psi")

for run in runs:
    fig, axes = simplot.plt.subplots(1, 2, figsize=(12, 5.5))
    q = None
    for ax, when in zip(axes, ("before", "after")):
        path = os.path.join(folder, "adapt_%s_%s_cases.csv" % (run, when))
        if os.path.exists(path):
            # The run's name goes into the figure's title: two subplot titles that long would overlap.
            q = simplot.plot_cases(ax, simplot.read_csv(path), "base %s the second player" % when)
    if q is not None:
        fig.colorbar(q, ax=axes, label="PSI")
    fig.suptitle("Figure 7: %s" % run.replace("_", " "))
    simplot.save(fig, folder, "fig7_adapt_%s" % run)
