#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Triaxial curves per shape (cf. Johnson et al. 2015 Fig. 7): stress ratio sigma1/sigma3 and
volumetric strain against axial strain, one line per shape, from `interlock triaxial`'s CSV.

usage: plot_triaxial.py CURVES.csv OUT.png [--title S] [--lab LAB.csv]
  LAB.csv (optional, measured data): columns axial_strain,stress_ratio[,volumetric_strain]
  (strains as fractions), drawn as black points.
Uses Debian's python3-matplotlib (installed by setup.sh).
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NEED = ["shape", "axial_strain", "volumetric_strain", "stress_ratio"]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(r for r in f if not r.startswith("#")))
    if not rows:
        sys.stderr.write("plot_triaxial: error: %s has no data rows\n" % path)
        sys.exit(2)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--title", default="triaxial compression per grain shape (cf. Johnson et al. 2015 Fig. 7)")
    ap.add_argument("--lab")
    a = ap.parse_args()
    rows = read(a.csv)
    for col in NEED:
        if col not in rows[0]:
            sys.stderr.write("plot_triaxial: error: %s: no column '%s' (has %s)\n" % (a.csv, col, ", ".join(rows[0])))
            sys.exit(2)
    groups = {}
    for r in rows:
        groups.setdefault(r["shape"], []).append(r)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.4, 7.2), sharex=True)
    for name, rs in groups.items():
        rs.sort(key=lambda r: float(r["axial_strain"]))
        e1 = [100 * float(r["axial_strain"]) for r in rs]
        ax1.plot(e1, [float(r["stress_ratio"]) for r in rs], label=name)
        ax2.plot(e1, [100 * float(r["volumetric_strain"]) for r in rs], label=name)
    if a.lab:
        lab = read(a.lab)
        e1 = [100 * float(r["axial_strain"]) for r in lab]
        ax1.plot(e1, [float(r["stress_ratio"]) for r in lab], "ko", ms=3, label="lab")
        if "volumetric_strain" in lab[0]:
            ax2.plot(e1, [100 * float(r["volumetric_strain"]) for r in lab], "ko", ms=3, label="lab")
    ax1.set_ylabel("stress ratio $\\sigma_1/\\sigma_3$")
    ax1.set_title(a.title, fontsize=9)
    ax1.grid(alpha=0.3)
    ax1.legend()
    ax2.set_xlabel("axial strain $\\varepsilon_1$ [%]")
    ax2.set_ylabel("volumetric strain $\\varepsilon_v$ [%] (compression > 0)")
    ax2.axhline(0, color="k", lw=0.5)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
