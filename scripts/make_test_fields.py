#!/usr/bin/python3
"""Copy a finished sweep's coarse-grained fields and analyses into a small test-data folder.

usage: make_test_fields.py SWEEP_DIR OUT_DIR [--lean] [--test-rpm W ...]

For every case in SWEEP_DIR/report.json (or, for a sweep stopped before its report, every
SWEEP_DIR/cases/<case>/ with an analysis.json, the role "test" for the --test-rpm speeds):
OUT_DIR/<case>/fields.h5 with the datasets calibration
reads (gzip with shuffle, float32 where the value is a measurement), and analysis.json (compact); plus
OUT_DIR/cases.json listing each case's surface tension, rpm, role, surface slope and h_max.
The fields' attributes are kept, so the files read like the originals. --lean leaves out the
total stress tensor (calibration then projects the capillary stress on its own shear direction).
"""
import json
import os
import sys

import h5py
import numpy as np

DATASETS = ["pressure", "pressure_error", "shear_stress", "shear_stress_error", "inertial_number", "solid_fraction",
            "shear_rate", "shear_strain_rate_paper", "velocity", "boundary_force", "stress", "stress_capillary"]


def copy_fields(src, dst, datasets):
    with h5py.File(src, "r") as fin, h5py.File(dst, "w") as fout:
        gin = fin["fields"]
        gout = fout.create_group("fields")
        for k, v in gin.attrs.items():
            gout.attrs[k] = v
        grid = gout.create_group("grid")
        for axis in ("x", "y"):
            grid.create_dataset(axis, data=gin["grid"][axis][()])
        for name in datasets:
            if name in gin:
                data = gin[name][()].astype(np.float32).astype(np.float64)
                gout.create_dataset(name, data=data, compression="gzip", compression_opts=6, shuffle=True)


def sweep_cases(sweep, test_rpm):
    path = os.path.join(sweep, "report.json")
    if os.path.exists(path):
        report = json.load(open(path))
        return report["name"], os.path.basename(report["base_scene"]), report["cases"]
    cases = []
    for name in sorted(os.listdir(os.path.join(sweep, "cases"))):
        analysis = os.path.join(sweep, "cases", name, "analysis.json")
        if not os.path.exists(analysis):
            continue
        a = json.load(open(analysis))
        cases.append({"directory": os.path.join("cases", name), "surface_tension": a["surface_tension"],
                      "rpm": a["omega_rpm"], "role": "test" if a["omega_rpm"] in test_rpm else "train"})
    return os.path.basename(os.path.normpath(sweep)), "", cases


def main():
    args = sys.argv[1:]
    lean = "--lean" in args
    args = [a for a in args if a != "--lean"]
    if len(args) < 2 or not os.path.isdir(args[0]):
        sys.exit("usage: make_test_fields.py SWEEP_DIR OUT_DIR [--lean] [--test-rpm W ...] (SWEEP_DIR: a sweep's --out)")
    sweep, out = args[0], args[1]
    test_rpm = [float(v) for v in args[3:]] if len(args) > 2 and args[2] == "--test-rpm" else []
    datasets = [d for d in DATASETS if not (lean and d == "stress")]
    name_of_sweep, base_scene, report_cases = sweep_cases(sweep, test_rpm)
    os.makedirs(out, exist_ok=True)
    cases = []
    for c in report_cases:
        src = os.path.join(sweep, c["directory"])
        name = os.path.basename(c["directory"])
        if not os.path.exists(os.path.join(src, "fields.h5")):
            continue
        os.makedirs(os.path.join(out, name), exist_ok=True)
        copy_fields(os.path.join(src, "fields.h5"), os.path.join(out, name, "fields.h5"), datasets)
        analysis = json.load(open(os.path.join(src, "analysis.json")))
        with open(os.path.join(out, name, "analysis.json"), "w") as f:  # the same content, without indentation
            json.dump(analysis, f, separators=(",", ":"))
        cases.append({"name": name, "surface_tension": c["surface_tension"], "rpm": c["rpm"], "role": c["role"],
                      "surface_slope_deg": analysis["surface_slope_deg"], "repose_angle_deg": analysis["repose_angle_deg"],
                      "h_max": analysis["h_max"]})
    json.dump({"sweep": name_of_sweep, "base_scene": base_scene, "cases": cases},
              open(os.path.join(out, "cases.json"), "w"), indent=2)


if __name__ == "__main__":
    main()
