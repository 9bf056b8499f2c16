#!/usr/bin/python3
"""layer_profiles.png of scripts/figures/paper_figures.py: a case whose analysis has no flow depth
(a run too short to flow) is left out, not an IndexError that ends the script, and so is a case
that failed (its files may be an earlier run's), and the figure of the others is drawn; --out is created when missing. A report into a directory that holds an earlier
report's figures leaves none of those it cannot draw itself. Run by ctest (tests/CMakeLists.txt)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

source = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
script = os.path.join(source, "scripts", "figures", "paper_figures.py")
analysis = os.path.join(source, "tests", "data", "quick", "gamma0_rpm10", "analysis.json")


def write_case(root, name, flow_depth):
    case = os.path.join(root, "cases", name)
    os.makedirs(os.path.join(case, "predict"))
    with open(analysis) as f:
        a = json.load(f)
    if not flow_depth:
        a["flow_depth"] = []
    with open(os.path.join(case, "analysis.json"), "w") as f:
        json.dump(a, f)
    s = np.linspace(-0.03, 0.03, 11)
    np.savetxt(os.path.join(case, "predict", "profile.csv"), np.column_stack([s, 0.004 + 0 * s]),
               delimiter=",", header="s,h", comments="")
    return {"directory": os.path.join("cases", name), "surface_tension": 0.0, "rpm": 10.0, "role": "train"}


def stale_figures_are_removed(root):
    """A wet report, then a dry one into the same directory: the 1/We figures of the wet runs
    must go, not stay beside a report.json that no longer holds them."""
    run = {"source": analysis, "omega_rpm": 10.0, "C_E": 1.2, "theta": 30.0, "h_max": 0.004, "h_max_d": 2.0,
           "alpha": None}
    out = os.path.join(root, "reports")
    for we_paper in (36.0, None):
        with open(os.path.join(root, "runs.json"), "w") as f:
            json.dump({"runs": [dict(run, gamma=0.0 if we_paper is None else 0.0365, We_paper=we_paper)],
                       "fits": {}}, f)
        done = subprocess.run([sys.executable, script, os.path.join(root, "runs.json"), "--out", out],
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        for name in ("theta_vs_inverse_We.png", "h_max_vs_We.png"):
            assert os.path.exists(os.path.join(out, name)) == (we_paper is not None), (name, we_paper, done.stderr)
    assert os.path.exists(os.path.join(out, "theta_vs_C_E.png"))  # drawn both times


def main():
    root = tempfile.mkdtemp(prefix="gb_paper_figures_")
    try:
        # a case that failed this time, beside the analysis and profile of an earlier run
        failed = dict(write_case(root, "failed", True), status="failed at analyze (exit 1): no surface")
        cases = [write_case(root, "flowing", True), write_case(root, "still", False), failed]
        with open(os.path.join(root, "report.json"), "w") as f:
            json.dump({"runs": [], "cases": cases}, f)
        out = os.path.join(root, "figures", "new")  # does not exist yet
        run = subprocess.run([sys.executable, script, os.path.join(root, "report.json"), "--out", out],
                             capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        png = os.path.join(out, "layer_profiles.png")
        assert os.path.getsize(png) > 1000, run.stderr
        import matplotlib.image
        image = matplotlib.image.imread(png)
        # one panel: the still and the failed case are left out, so the figure is one panel wide (4.2 in)
        assert image.shape[1] < 1.5 * image.shape[0] * 4.2 / 3.2, image.shape
        assert image[..., :3].std() > 0.01, "a blank image"
        print("layer_profiles.png drawn with one panel;", run.stderr.strip().replace("\n", "; "))
        stale_figures_are_removed(root)
    finally:
        shutil.rmtree(root)


if __name__ == "__main__":
    main()
