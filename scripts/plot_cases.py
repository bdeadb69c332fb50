#!/usr/bin/python3
"""Figure 6: the trained case bases (train_<player>_cases.csv in the folder) as arrows coloured by PSI."""
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import simplot  # noqa: E402

folder = simplot.folder_from_argv()
for path in sorted(glob.glob(os.path.join(folder, "train_*_cases.csv"))):
    player = os.path.basename(path)[len("train_"):-len("_cases.csv")]
    rows = simplot.read_csv(path)
    fig, ax = simplot.plt.subplots(figsize=(6.5, 5.5))
    q = simplot.plot_cases(ax, rows, "Case base trained by the %s player (figure 6)" % player)
    fig.colorbar(q, ax=ax, label="PSI")
    simplot.save(fig, folder, "fig6_train_%s" % player)
