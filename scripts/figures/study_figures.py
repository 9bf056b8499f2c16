#!/usr/bin/python3
"""Pareto figures of an accuracy-versus-cost study (`grainbridge study`).

Usage: study_figures.py STUDY.csv --out DIR

One figure per observable, pareto_OBSERVABLE.png: each level's difference from its knob's
reference level (absolute, or relative for relative observables) against its wall time, one line
per knob and case, with the 95 % interval of the difference as an error bar, the tolerance as a
dashed line, and per knob and case the levels no cheaper level beats circled (its Pareto front;
knobs are not compared with each other, since each one's cost counts only the stages it acts on).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_files import save  # noqa: E402


def number(text):
    return float(text) if text not in ("", None) else None


def pareto_front(points):
    """Points (cost, error) that no other point beats in both."""
    front = []
    for cost, error in sorted(points):
        if not front or error < front[-1][1]:
            front.append((cost, error))
    return front


def draw(observable, rows, out_dir):
    relative = rows[0]["relative"] == "true"
    scale = 100.0 if relative else 1.0
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    points = []
    for index, (knob, case) in enumerate(sorted({(r["knob"], r["case"]) for r in rows})):
        line = []
        for r in rows:
            if r["knob"] != knob or r["case"] != case or number(r["scaled_difference"]) is None or not number(r["wall_time"]):
                continue
            spread = number(r["difference_error"])
            if spread is not None and relative:
                spread /= abs(number(r["reference"]))
            line.append((number(r["wall_time"]), scale * number(r["scaled_difference"]),
                         1.96 * scale * spread if spread is not None else 0.0, r["value"]))
        line.sort()
        if not line:
            continue
        bars = ax.errorbar([p[0] for p in line], [p[1] for p in line], yerr=[p[2] for p in line], fmt="o-",
                           capsize=2, elinewidth=0.6, color=plt.cm.tab20(index % 20), label=f"{knob} ({case})")
        for cost, error, _, value in line:
            ax.annotate(f"{float(value):.3g}", (cost, error), fontsize=7, xytext=(3, 3), textcoords="offset points")
        front = pareto_front([(p[0], p[1]) for p in line])
        ax.plot([p[0] for p in front], [p[1] for p in front], "o", mfc="none", mec=bars[0].get_color(), ms=10)
        points += [(p[0], p[1]) for p in line]
    if not points:
        plt.close(fig)
        print(f"study_figures: no measured differences for {observable}", file=sys.stderr)
        return
    ax.axhline(scale * float(rows[0]["tolerance"]), ls="--", c="gray", label="tolerance")
    ax.set_xscale("log")
    ax.set_xlabel("wall time (s, 2 cores)")
    ax.set_ylabel(f"|difference from reference| ({'%' if relative else 'deg' if 'theta' in observable or 'angle' in observable else 'abs'})")
    ax.set_title(f"{observable}: accuracy against cost")
    ax.set_yscale("symlog", linthresh=scale * float(rows[0]["tolerance"]))  # the tolerance linear, outliers compressed
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=6)
    save(fig, out_dir, f"pareto_{observable}.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study_csv")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    with open(args.study_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    for observable in sorted({r["observable"] for r in rows}):
        draw(observable, [r for r in rows if r["observable"] == observable], args.out)


if __name__ == "__main__":
    main()
