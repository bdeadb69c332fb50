#!/usr/bin/python3
"""Section 5.4: table 1 (ours beside the paper's), figure 11 (PSI per case at L = 40 with a moving average)
and figure 12 (L = 0 and L = 100)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import simplot  # noqa: E402

PAPER = {0: (273, 0.00), 20: (248, 0.18), 40: (249, 0.23), 60: (259, 0.27), 80: (230, 0.29), 100: (251, 0.38)}

folder = simplot.folder_from_argv()
table = simplot.read_csv(os.path.join(folder, "learning_rate.csv"))
ls = [int(r["L"]) for r in table]
fig, (a1, a2) = simplot.plt.subplots(1, 2, figsize=(11, 4))
sig = [float(r["sigma"]) for r in table]
if "sigma_min" in table[0]:
    lo = [s - float(r["sigma_min"]) for s, r in zip(sig, table)]
    hi = [float(r["sigma_max"]) - s for s, r in zip(sig, table)]
    a1.errorbar(ls, sig, yerr=[lo, hi], fmt="o-", capsize=3,
                label="ours (mean of %s runs, min-max)" % table[0]["runs"])
else:
    a1.plot(ls, sig, "o-", label="ours")
a1.plot(sorted(PAPER), [PAPER[k][1] for k in sorted(PAPER)], "s--", label="paper")
a1.set_xlabel("learning rate L")
a1.set_ylabel("sigma of the cases' PSI")
a1.grid(alpha=0.3)
a1.legend()
a2.plot(ls, [int(r["n"]) for r in table], "o-", label="ours")
a2.plot(sorted(PAPER), [PAPER[k][0] for k in sorted(PAPER)], "s--", label="paper")
a2.set_xlabel("learning rate L")
a2.set_ylabel("cases in the base (n)")
a2.set_ylim(bottom=0)
a2.grid(alpha=0.3)
a2.legend()
cells = "\n".join("L=%3d  n=%4s (paper %d)  sigma=%.2f (paper %.2f)" % (
    int(r["L"]), r["n"], PAPER[int(r["L"])][0], float(r["sigma"]), PAPER[int(r["L"])][1]) for r in table)
fig.suptitle("Table 1: 50 scripted games (10 needing 4 periods, then 40 needing 1)")
fig.text(0.5, -0.22, cells, ha="center", family="monospace", fontsize=9)
simplot.save(fig, folder, "table1_learning_rate")


def per_case(L):
    path = os.path.join(folder, "learning_rate_L%d_cases.csv" % L)
    if not os.path.exists(path):
        return None
    return [float(r["psi"]) for r in simplot.read_csv(path)]


def moving_average(v, w=15):
    out = []
    for i in range(len(v)):
        lo = max(0, i - w // 2)
        hi = min(len(v), i + w // 2 + 1)
        out.append(sum(v[lo:hi]) / (hi - lo))
    return out


def per_lookup(L):
    path = os.path.join(folder, "learning_rate_L%d_lookups.csv" % L)
    if not os.path.exists(path):
        return None
    return simplot.read_csv(path)


# Figure 11: the paper's quantity, PSI as the game read it at each lookup (the data keep a row whenever the
# case looked up or its PSI changed), beside the cases' final PSI in the order they were made.
psi40 = per_case(40)
lookups40 = per_lookup(40)
if psi40 or lookups40:
    fig, (b1, b2) = simplot.plt.subplots(2, 1, figsize=(9, 6.5))
    if lookups40:
        v = [float(r["psi"]) for r in lookups40]
        x = [int(r["lookup"]) for r in lookups40]
        b1.plot(x, v, ".", ms=1.5, color="tab:blue", label="PSI at the lookup")
        b1.plot(x, moving_average(v, 101), lw=2, color="tab:red", label="moving average (101 rows)")
        b1.set_xlabel("lookup (Algorithm I, line 20)")
        b1.set_title("Figure 11: PSI at each lookup, L = 40 (the paper's quantity)")
    if psi40:
        b2.plot(range(1, len(psi40) + 1), psi40, ".-", lw=0.6, ms=3, color="tab:blue", label="PSI of case")
        b2.plot(range(1, len(psi40) + 1), moving_average(psi40), lw=2, color="tab:red",
                label="moving average (15)")
        b2.set_xlabel("case (in the order first observed)")
        b2.set_title("each case's PSI at the end, %d cases (paper: 249)" % len(psi40))
    for b in (b1, b2):
        b.set_ylim(0, 1)
        b.set_ylabel("PSI")
        b.grid(alpha=0.3)
        b.legend(loc="best", fontsize=8)
    fig.tight_layout()
    simplot.save(fig, folder, "fig11_psi_per_case_L40")

fig, ax = simplot.plt.subplots(figsize=(8, 3.5))
for L, colour in ((0, "tab:green"), (100, "tab:purple")):
    v = per_case(L)
    if v:
        ax.plot(range(1, len(v) + 1), v, ".-", lw=0.6, ms=3, color=colour, label="L = %d (%d cases)" % (L, len(v)))
ax.set_ylim(-0.02, 1.02)
ax.set_xlabel("case (in the order first observed)")
ax.set_ylabel("PSI")
ax.set_title("Figure 12: PSI per case, L = 0 and L = 100")
ax.grid(alpha=0.3)
ax.legend()
simplot.save(fig, folder, "fig12_psi_per_case_L0_L100")
