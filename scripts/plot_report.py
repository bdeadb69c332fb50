#!/usr/bin/python3
"""Draws the caregiver's report figure for robogame-tool db report.

Run with Debian's interpreter (/usr/bin/python3 with python3-matplotlib); the python3 first on PATH may be
another one that does not see Debian's packages.

  plot_report.py GAMES.csv PATH.csv OUT.png TITLE

GAMES.csv: id,start_wall_ns,result,duration_s,distance_m,psi_start,psi_end (one row per game, oldest first)
PATH.csv:  t_s,person_x,person_y,robot_x,robot_y (the last game with a path; may have no rows)
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"positive": "tab:green", "negative": "tab:red", "abandoned": "tab:grey", "running": "tab:grey"}


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    if len(argv) != 5:
        sys.stderr.write(__doc__)
        return 2
    games = read_rows(argv[1])
    path = read_rows(argv[2])
    out, title = argv[3], argv[4]

    fig, (ax_psi, ax_time, ax_path) = plt.subplots(1, 3, figsize=(15, 4.5))
    fig.suptitle(f"robogame session report, {title}: {len(games)} games")

    numbers = list(range(1, len(games) + 1))
    psi_end = [float(g["psi_end"]) for g in games]
    ax_psi.plot(numbers, psi_end, "-", color="tab:blue", linewidth=1, label="PSI at the end of the game")
    for n, g, psi in zip(numbers, games, psi_end):
        ax_psi.plot(n, psi, "o", color=COLOURS.get(g["result"], "black"), markersize=4)
    ax_psi.set_ylim(0, 1)
    ax_psi.set_xlabel("game")
    ax_psi.set_ylabel("PSI (player skill indication)")
    ax_psi.set_title("PSI trend (green won, red lost, grey abandoned)")
    ax_psi.grid(True, alpha=0.3)

    minutes = [float(g["duration_s"]) / 60.0 for g in games]
    distance = [float(g["distance_m"]) for g in games]
    ax_time.bar(numbers, minutes, color=[COLOURS.get(g["result"], "black") for g in games], alpha=0.7)
    ax_time.set_xlabel("game")
    ax_time.set_ylabel("active minutes")
    ax_time.set_title(f"{sum(minutes):.1f} active minutes, {sum(distance):.0f} m walked")
    ax_walk = ax_time.twinx()
    ax_walk.plot(numbers, distance, "k.-", linewidth=1)
    ax_walk.set_ylabel("distance walked (m)")

    px = [float(p["person_x"]) for p in path if not math.isnan(float(p["person_x"]))]
    py = [float(p["person_y"]) for p in path if not math.isnan(float(p["person_y"]))]
    ax_path.plot(px, py, "-", color="tab:orange", label="person")
    ax_path.plot([float(p["robot_x"]) for p in path], [float(p["robot_y"]) for p in path], "-",
                 color="tab:blue", label="robot")
    ax_path.set_aspect("equal", adjustable="datalim")
    ax_path.set_xlabel("x (m)")
    ax_path.set_ylabel("y (m)")
    ax_path.set_title("paths in the last game")
    ax_path.legend(loc="best")
    ax_path.grid(True, alpha=0.3)

    fig.tight_layout()
    fig.savefig(out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
