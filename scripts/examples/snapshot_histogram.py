#!/usr/bin/env python3
"""Speed histogram of the last frame of a grainbridge snapshots.h5, saved as a PNG.

Usage:
    python3 snapshot_histogram.py out/drum/snapshots.h5 [--out speeds.png] [--bins 50]

Needs numpy, h5py and matplotlib. The file is opened in SWMR read mode, so this works on a
finished run, on a run that is still writing, and on a run that was killed (see
docs/snapshot-format.md: only frames whose commit step is >= 0 are complete).
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np


def last_complete_frame(particles):
    """Index of the last frame whose commit step (position/step) was written."""
    steps = particles["position/step"][:]
    complete = np.nonzero(steps >= 0)[0]
    if complete.size == 0:
        raise SystemExit("no complete frame in the file")
    return int(complete[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("snapshots", help="path to snapshots.h5")
    parser.add_argument("--out", default="speed_histogram.png", help="PNG to write (default: %(default)s)")
    parser.add_argument("--bins", type=int, default=50, help="number of histogram bins (default: %(default)s)")
    args = parser.parse_args()

    with h5py.File(args.snapshots, "r", swmr=True) as f:
        particles = f["particles/all"]
        frame = last_complete_frame(particles)
        velocity = particles["velocity/value"][frame]  # [N][3], m/s, particles in id order
        time = particles["position/time"][frame]       # s
    speed = np.linalg.norm(velocity, axis=1)

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(speed, bins=args.bins, color="tab:blue")
    ax.set_xlabel("speed |v| (m/s)")
    ax.set_ylabel("particles")
    ax.set_title(f"frame {frame}, t = {time:.4g} s, {speed.size} particles")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"{args.out}: speed histogram of frame {frame} (t = {time:.4g} s)")


if __name__ == "__main__":
    main()
