#!/usr/bin/python3
"""Expected DEM speed per rank at 2 to 1,024 ranks (docs/parallel.md, "Scaling model").

Reads the measured halos (bench/results/halo_model.csv, from build/bench/halo_model) and models the
busiest rank's step as

  T = t_p (n_max + c_g g_max)                      compute, a ghost costing c_g of a particle
    + m alpha + 72 s_max / beta                    ghost refresh: one message per peer, 72 B a ghost
    + 3 alpha ceil(log2 P)                         the step's three all-reduces (rebuild due, worst
                                                   overlap, a bad particle)
    + P alpha / k                                  a rebuild every k steps: the migration's all-to-all

t_p is this machine's single-thread figure for the paper drum (rebuilds included); alpha and beta
are a cluster interconnect's (assumed, not measured here). Writes bench/results/parallel_model.csv.

  /usr/bin/python3 bench/parallel_model.py
"""
import csv
import math
import pathlib

RESULTS = pathlib.Path(__file__).resolve().parent / "results"

T_P = 1.0 / 7.5e6  # s per particle-step, paper drum, 1 rank x 1 thread (bench/results/parallel_speed.csv, 2026-12-24)
C_G = 0.5  # a ghost's pairs with owned particles are computed on both sides: about half a particle
K = 3000  # steps between rebuilds: the settled paper drum, turning, did not rebuild in 3,000 steps
ALPHA = 2e-6  # s per message (InfiniBand class interconnect)
BETA = 5e9  # B/s
GHOST_BYTES = 72


def model(row):
    p = int(row["ranks"])
    n, n_mean = float(row["most_owned"]), float(row["mean_owned"])
    g, s, m = float(row["most_ghosts"]), float(row["most_sent"]), float(row["most_peers"])
    compute = T_P * (n + C_G * g)
    halo = m * ALPHA + GHOST_BYTES * s / BETA
    sync = 3 * ALPHA * math.ceil(math.log2(p))
    rebuild = p * ALPHA / K
    total = compute + halo + sync + rebuild
    rate = n_mean / total
    return {
        "bed": row["bed"],
        "particles": row["particles"],
        "ranks": p,
        "owned_per_rank": round(n_mean, 1),
        "ghosts_per_owned": round(g / n, 3),
        "compute_us": round(1e6 * compute, 1),
        "communication_us": round(1e6 * (halo + sync + rebuild), 1),
        "particle_steps_per_s_per_rank_M": round(rate / 1e6, 3),
        "efficiency": round(rate * T_P, 3),
        "total_particle_steps_per_s_M": round(rate * p / 1e6, 1),
    }


def main():
    with open(RESULTS / "halo_model.csv") as f:
        rows = [model(r) for r in csv.DictReader(f)]
    with open(RESULTS / "parallel_model.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(",".join(str(v) for v in r.values()))


if __name__ == "__main__":
    main()
