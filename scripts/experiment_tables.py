#!/usr/bin/python3
"""The tables of docs/experiments.md from the data files of scripts/experiments: writes each as
TABLES/NAME.md and copies it between the lines <!-- table:NAME --> and <!-- /table:NAME --> of the doc,
so that the doc's numbers are those files. Every table says when, from which commit and seed it came."""
import argparse
import csv
import datetime
import json
import os
import re
import statistics
import sys
import tomllib

PAPER_SIGMA = {0: (273, 0.00), 20: (248, 0.18), 40: (249, 0.23), 60: (259, 0.27), 80: (230, 0.29),
               100: (251, 0.38)}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def case_size(config_path):
    """The case resolution of a robogame.toml's [cbr] table, as the tables name it."""
    with open(config_path, "rb") as f:
        cbr = tomllib.load(f)["cbr"]
    return "%g m, %g deg" % (cbr["position_radius_m"], cbr["heading_radius_deg"])


def read_json(path):
    with open(path) as f:
        return json.load(f)


def f2(v):
    return "%.2f" % float(v)


def train_table(data):
    lines = ["| player | mean PSI, ours (first seed) | mean PSI, paper | cases | sigma | games with the ball back / games | "
             "periods |", "|---|---|---|---|---|---|---|"]
    for name in ("unskilled", "skilled"):
        j = read_json(os.path.join(data, "train_%s.json" % name))
        lines.append("| %s | %s | %s | %d | %s | %d / %d | %d |" % (
            name, f2(j["mean_psi"]), f2(j["paper_mean_psi"]), j["cases"], f2(j["sigma"]),
            j.get("games_positive", 0), j["games"], j.get("periods", 0)))
    return lines


def train_runs_table(data):
    lines = ["| player | mean PSI per seed | mean over the seeds | paper |", "|---|---|---|---|"]
    for name in ("unskilled", "skilled"):
        rows = read_csv(os.path.join(data, "train_%s_runs.csv" % name))
        j = read_json(os.path.join(data, "train_%s.json" % name))
        per = ", ".join("%s (seed %s)" % (f2(r["mean_psi"]), r["seed"]) for r in rows)
        lines.append("| %s | %s | %s | %s |" % (name, per, f2(j["mean_psi_runs"]), f2(j["paper_mean_psi"])))
    return lines


def adapt_table(data):
    j = read_json(os.path.join(data, "adapt.json"))
    lines = ["| run | mean PSI after training | after the second player, same id | cases | second player's own "
             "cases (own id): mean PSI, n | first person's cases untouched (own id) |",
             "|---|---|---|---|---|---|"]
    for run in ("unskilled_then_skilled", "skilled_then_unskilled"):
        own = run + "_two_ids"
        lines.append("| %s | %s | %s | %d | %s, %d | %s |" % (
            run.replace("_", " "), f2(j[run + "_mean_psi_before"]), f2(j[run + "_mean_psi_after"]),
            j[run + "_cases_after"], f2(j[own + "_second_person_mean_psi"]), j[own + "_second_person_cases"],
            "yes" if j[own + "_first_person_untouched"] else "NO"))
    return lines


def learning_rate_table(folder, label):
    rows = read_csv(os.path.join(folder, "learning_rate.csv"))
    lines = ["| L | n, ours (%s) | n, paper | sigma, ours (mean of %s runs) | min .. max | sigma, paper |"
             % (label, rows[0]["runs"]), "|---|---|---|---|---|---|"]
    for r in rows:
        L = int(r["L"])
        lines.append("| %d | %s | %d | %s | %s .. %s | %s |" % (
            L, r["n"], PAPER_SIGMA[L][0], f2(r["sigma"]), f2(r["sigma_min"]), f2(r["sigma_max"]),
            f2(PAPER_SIGMA[L][1])))
    return lines


def population_tables(folder):
    rows = read_csv(os.path.join(folder, "population.csv"))
    rules = []
    for r in rows:
        if r["rule"] not in rules:
            rules.append(r["rule"])
    summary = ["| rule | success rate in [0.4, 0.8] | median success rate | midway within 5 games | "
               "median games to midway (of those crossing) | sigma <= 0.15 | median sigma |", "|---|---|---|---|---|---|---|"]
    for rule in rules:
        sel = [r for r in rows if r["rule"] == rule]
        succ = [float(r["success_rate"]) for r in sel]
        mid = [int(r["games_to_midway"]) for r in sel]
        sig = [float(r["sigma"]) for r in sel]
        crossed = [m for m in mid if m > 0]
        summary.append("| %s | %d of %d | %.2f | %d of %d (%d never) | %s | %d of %d | %.2f |" % (
            rule, sum(1 for s in succ if 0.4 <= s <= 0.8), len(sel), statistics.median(succ),
            sum(1 for m in mid if 1 <= m <= 5), len(sel), sum(1 for m in mid if m <= 0),
            "%g" % statistics.median(crossed) if crossed else "-", sum(1 for s in sig if s <= 0.15), len(sel),
            statistics.median(sig)))
    head = "| player | skill | " + " | ".join(
        "success, %s | midway, %s | sigma, %s" % (r, r, r) for r in rules) + " |"
    detail = [head, "|" + "---|" * (2 + 3 * len(rules))]
    players = sorted(set(int(r["player"]) for r in rows))
    for p in players:
        cells = []
        skill = None
        for rule in rules:
            r = [x for x in rows if int(x["player"]) == p and x["rule"] == rule][0]
            skill = r["skill"]
            m = int(r["games_to_midway"])
            cells.append("%s | %s | %s" % (f2(r["success_rate"]), m if m > 0 else "-", f2(r["sigma"])))
        detail.append("| %d | %s | %s |" % (p, f2(skill), " | ".join(cells)))
    return summary, detail


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True)
    ap.add_argument("--seed", required=True)
    ap.add_argument("--commit", required=True)
    ap.add_argument("--wall-s", default="")
    ap.add_argument("--tables", required=True)
    ap.add_argument("--doc", required=True)
    a = ap.parse_args()
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    stamp = "(scripts/experiments, %s, commit %s, seed %s%s)" % (
        when, a.commit, a.seed, ", %s s wall for all the runs" % a.wall_s if a.wall_s else "")
    summary, detail = population_tables(os.path.join(a.data, "population"))
    tables = {
        "train": train_table(a.data),
        "train_runs": train_runs_table(a.data),
        "adapt": adapt_table(a.data),
        "table1": learning_rate_table(a.data, case_size("config/robogame.toml")),
        "table1_paper_n": learning_rate_table(os.path.join(a.data, "paper_n"),
                                              case_size(os.path.join(a.data, "paper_n", "robogame.toml"))),
        "population": summary,
        "population_players": detail,
    }
    os.makedirs(a.tables, exist_ok=True)
    with open(a.doc) as f:
        doc = f.read()
    for name, lines in tables.items():
        text = "\n".join(lines + ["", stamp]) + "\n"
        with open(os.path.join(a.tables, name + ".md"), "w") as f:
            f.write(text)
        pattern = re.compile(r"(<!-- table:%s -->\n).*?(<!-- /table:%s -->)" % (name, name), re.S)
        if not pattern.search(doc):
            sys.exit("%s: no <!-- table:%s --> ... <!-- /table:%s --> markers" % (a.doc, name, name))
        doc = pattern.sub(lambda m: m.group(1) + text + m.group(2), doc)
    with open(a.doc, "w") as f:
        f.write(doc)
    print("tables: %s/*.md, copied into %s %s" % (a.tables, a.doc, stamp))


main()
