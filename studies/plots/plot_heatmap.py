#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Misfit heat map of a calibration grid (interlock calibrate's calibration.csv).

usage: plot_heatmap.py calibration.csv OUT.png

Colour: chi2 per residual over packing x friction; each cell is annotated with its value, the
best point is ringed, and points within delta chi2 = 2.30 of it are marked. Uses Debian's
python3-matplotlib (installed by setup.sh).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fail(msg):
    sys.stderr.write("plot_heatmap: error: " + msg + "\n")
    sys.exit(2)


def main(argv):
    if len(argv) != 3:
        fail(__doc__)
    try:
        with open(argv[1]) as f:
            rows = list(csv.DictReader(r for r in f if not r.startswith("#")))
    except OSError as e:
        fail(f"{argv[1]}: {e.strerror}")
    need = {"packing", "friction", "chi2", "chi2_per_n", "complete"}
    if not rows or not need <= set(rows[0].keys()):
        fail(f"{argv[1]}: header must contain {sorted(need)}")
    pts = [r for r in rows if r["complete"] == "1"]
    if not pts:
        fail(f"{argv[1]}: no finished grid point")
    P = sorted({float(r["packing"]) for r in rows})
    F = sorted({float(r["friction"]) for r in rows})
    Z = [[float("nan")] * len(P) for _ in F]
    chi = {}
    for r in pts:
        i, j = F.index(float(r["friction"])), P.index(float(r["packing"]))
        Z[i][j] = float(r["chi2_per_n"])
        chi[(i, j)] = float(r["chi2"])
    best = min(chi, key=chi.get)
    fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(P), 1.2 + 0.9 * len(F)))
    im = ax.imshow(Z, origin="lower", cmap="viridis_r", aspect="auto")
    for (i, j), c in chi.items():
        ax.text(j, i, f"{Z[i][j]:.2g}", ha="center", va="center", color="w" if Z[i][j] > 0.5 * max(
            v for row in Z for v in row if v == v) else "k", fontsize=8)
        if c <= chi[best] + 2.30 and (i, j) != best:
            ax.plot(j, i, "o", mfc="none", mec="orange", ms=22, mew=1.2)
    ax.plot(best[1], best[0], "o", mfc="none", mec="red", ms=26, mew=2, label="best")
    ax.set_xticks(range(len(P)), [f"{p:.3f}" for p in P])
    ax.set_yticks(range(len(F)), [f"{x:.2f}" for x in F])
    ax.set_xlabel("bed packing density (solid fraction)")
    ax.set_ylabel("inter-particle friction")
    ax.set_title("misfit chi2 / n (ringed: within delta chi2 = 2.30 of the best)", fontsize=9)
    fig.colorbar(im, ax=ax, label="chi2 / n")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)


if __name__ == "__main__":
    main(sys.argv)
