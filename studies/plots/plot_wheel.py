#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Time series of one wheel run (interlock wheel series.csv) with the averaging window shaded.

usage: plot_wheel.py SERIES.csv SUMMARY.json OUT.png
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        sys.exit(2)
    with open(argv[1]) as f:
        rows = list(csv.DictReader(r for r in f if not r.startswith("#")))
    with open(argv[2]) as f:
        s = json.load(f)
    t = [float(r["t_s"]) for r in rows]
    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    series = [("dp_N", "drawbar pull [N]", 1, "dp_N", "dp_se_N"), ("sinkage_m", "sinkage [mm]", 1e3, "sinkage_m", "sinkage_se_m"),
              ("torque_Nm", "driving torque [N m]", 1, "torque_Nm", "torque_se_Nm"), ("fz_N", "vertical force [N]", 1, "fz_N", "fz_se_N")]
    t0, t1 = s["window_s"]
    for a, (col, label, k, mean, se) in zip(ax, series):
        a.plot(t, [k * float(r[col]) for r in rows], lw=0.8)
        a.axvspan(t0, t1, color="orange", alpha=0.15, label="averaging window")
        a.axhline(k * s[mean], color="k", lw=0.8, ls="--", label="mean %.3g +- %.2g" % (k * s[mean], k * s[se]))
        a.set_ylabel(label)
        a.grid(alpha=0.3)
        a.legend(loc="best", fontsize=8)
    ax[3].plot(t, [float(r["load_N"]) for r in rows], color="grey", lw=0.8, label="set load")
    ax[-1].set_xlabel("time [s]")
    ax[0].set_title("slip %.2f, omega %.1f rad/s, steady: %s" % (s["slip"], s["omega_rad_s"], "yes" if s["steady"] else "NO (" + s["steady_note"] + ")"), fontsize=9)
    fig.tight_layout()
    fig.savefig(argv[3], dpi=110)


if __name__ == "__main__":
    main(sys.argv)
