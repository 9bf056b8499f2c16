#!/usr/bin/python3
"""Pareto figures of an accuracy-versus-cost study (`grainbridge study`).

Usage: study_figures.py STUDY.csv --out DIR

One figure per observable, pareto_OBSERVABLE.png: each level's difference from its knob's
reference level (absolute, or relative for relative observables) against its wall time, one line
per knob and case, the tolerance as a dashed line, the levels that no cheaper level beats
circled (the Pareto front of that observable).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    return float(text) if text not in ("", None) else None


def save(fig, out_dir, name):
    target = os.path.join(out_dir, name)
    tmp = os.path.join(out_dir, f".{name}.tmp.png")
    fig.savefig(tmp, dpi=150, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, target)  # readers see the old or the new figure, never half of one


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
    for (knob, case) in sorted({(r["knob"], r["case"]) for r in rows}):
        line = sorted((number(r["wall_time"]), scale * number(r["scaled_difference"]), r["value"])
                      for r in rows if r["knob"] == knob and r["case"] == case
                      and number(r["scaled_difference"]) is not None and number(r["wall_time"]))
        if not line:
            continue
        ax.plot([p[0] for p in line], [p[1] for p in line], "o-", label=f"{knob} ({case})")
        for cost, error, value in line:
            ax.annotate(f"{float(value):.3g}", (cost, error), fontsize=7, xytext=(3, 3), textcoords="offset points")
        points += [(p[0], p[1]) for p in line]
    if not points:
        plt.close(fig)
        print(f"study_figures: no measured differences for {observable}", file=sys.stderr)
        return
    front = pareto_front(points)
    ax.plot([p[0] for p in front], [p[1] for p in front], "o", mfc="none", mec="k", ms=11, label="Pareto front")
    ax.axhline(scale * float(rows[0]["tolerance"]), ls="--", c="gray", label="tolerance")
    ax.set_xscale("log")
    ax.set_xlabel("wall time (s, 2 cores)")
    ax.set_ylabel(f"|difference from reference| ({'%' if relative else 'deg' if 'theta' in observable or 'angle' in observable else 'abs'})")
    ax.set_title(f"{observable}: accuracy against cost")
    ax.legend(fontsize=7)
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
