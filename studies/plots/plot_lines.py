#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Line plot of one CSV: y against x, one line per group (e.g. packing vs friction per shape).

usage: plot_lines.py CSV OUT.png --x COL --y COL [--group COL] [--yerr COL] [--xlabel S]
                     [--ylabel S] [--title S] [--hline Y]
Uses Debian's python3-matplotlib (installed by setup.sh).
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--x", required=True)
    ap.add_argument("--y", required=True)
    ap.add_argument("--group")
    ap.add_argument("--yerr")
    ap.add_argument("--xlabel")
    ap.add_argument("--ylabel")
    ap.add_argument("--title", default="")
    ap.add_argument("--hline", type=float)
    a = ap.parse_args()
    with open(a.csv) as f:
        rows = list(csv.DictReader(r for r in f if not r.startswith("#")))
    if not rows:
        sys.stderr.write("plot_lines: error: %s has no data rows\n" % a.csv)
        sys.exit(2)
    for col in [a.x, a.y] + ([a.group] if a.group else []) + ([a.yerr] if a.yerr else []):
        if col not in rows[0]:
            sys.stderr.write("plot_lines: error: %s: no column '%s' (has %s)\n" % (a.csv, col, ", ".join(rows[0])))
            sys.exit(2)
    groups = {}
    for r in rows:
        groups.setdefault(r[a.group] if a.group else "", []).append(r)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for name, rs in groups.items():
        rs.sort(key=lambda r: float(r[a.x]))
        xs = [float(r[a.x]) for r in rs]
        ys = [float(r[a.y]) for r in rs]
        if a.yerr:
            ax.errorbar(xs, ys, yerr=[float(r[a.yerr]) for r in rs], marker="o", capsize=3, label=name or None)
        else:
            ax.plot(xs, ys, marker="o", label=name or None)
    if a.hline is not None:
        ax.axhline(a.hline, color="grey", lw=0.8, ls="--")
    ax.set_xlabel(a.xlabel or a.x)
    ax.set_ylabel(a.ylabel or a.y)
    ax.set_title(a.title)
    ax.grid(alpha=0.3)
    if a.group:
        ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
