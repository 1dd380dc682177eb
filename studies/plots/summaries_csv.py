#!/usr/bin/env python3
"""One CSV row per finished wheel case: the steady means, their standard errors and what the rig's
statistics saw (bounce period, autocorrelation times, independent samples, steady and why).

usage: summaries_csv.py CASE_DIR_OR_SWEEP_DIR [...] > cases.csv
A sweep or wheel output folder is searched for case folders (each with summary.json)."""
import csv
import json
import os
import sys

FIELDS = ["slip", "dp_N", "dp_se_N", "sinkage_m", "sinkage_se_m", "torque_Nm", "torque_se_Nm", "fz_N", "load_N",
          "bounce_period_s", "tau_dp_s", "tau_sinkage_s", "n_eff_dp", "n_eff_sinkage", "samples", "steady",
          "steady_note"]


def cases(paths):
    for p in paths:
        if os.path.isfile(os.path.join(p, "summary.json")):
            yield os.path.join(p, "summary.json")
            continue
        if not os.path.isdir(p):
            sys.exit(f"summaries_csv: {p}: not a folder (give a case folder or a wheel/sweep output folder)")
        for root, _, files in sorted(os.walk(p)):
            if "summary.json" in files:
                yield os.path.join(root, "summary.json")


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(["case"] + FIELDS)
    for f in cases(argv[1:]):
        with open(f) as fh:
            j = json.load(fh)
        w.writerow([os.path.basename(os.path.dirname(f))] +
                   [("%.6g" % j[k]) if isinstance(j.get(k), float) else j.get(k, "") for k in FIELDS])


if __name__ == "__main__":
    main(sys.argv)
