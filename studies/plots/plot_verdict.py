#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The shape question on one figure: DP and sinkage versus slip per column (mean of the
realisations, bars +-2 SE; open markers: one realisation, SE from its own window only), and the
pairs' DP differences with their confidence intervals (`interlock verdict`'s verdict.json).

usage: plot_verdict.py OUT.png VERDICT.json
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        sys.exit(2)
    out, path = sys.argv[1], sys.argv[2]
    try:
        with open(path) as f:
            v = json.load(f)
    except (OSError, ValueError) as e:
        sys.stderr.write("plot_verdict: error: cannot read %s: %s\n" % (path, e))
        sys.exit(2)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for col in v.get("columns", []):
        pts = col.get("points", [])
        if not pts:
            continue
        s = [p["slip"] for p in pts]
        one = col.get("realisations", 1) < 2
        label = "%s (%d real.)" % (col["name"], col.get("realisations", 1))
        for a, key, f in ((ax[0], "dp_N", 1.0), (ax[1], "sinkage_m", 1e3)):
            m = [f * p[key]["mean"] for p in pts]
            e = [2 * f * p[key]["se"] for p in pts]
            a.errorbar(s, m, yerr=e, marker="o", capsize=3, label=label, mfc="none" if one else None)
    ax[0].set_ylabel("drawbar pull DP [N]")
    ax[1].set_ylabel("sinkage [mm]")
    for a in ax[:2]:
        a.set_xlabel("slip i")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[0].axhline(0, color="k", lw=0.6)
    lvl = 100 * v.get("level", 0.95)
    for k, pr in enumerate(v.get("pairs", [])):
        pts = pr.get("points", [])
        s = [p["slip"] + 0.012 * (k - 0.5) for p in pts]
        d = [p["dp_N"]["d"] for p in pts]
        lo = [p["dp_N"]["d"] - p["dp_N"]["lo"] for p in pts]
        hi = [p["dp_N"]["hi"] - p["dp_N"]["d"] for p in pts]
        ax[2].errorbar(s, d, yerr=[lo, hi], marker="s", capsize=3, ls="none", label="%s − %s" % (pr["a"], pr["b"]))
    ax[2].axhline(0, color="k", lw=0.6)
    ax[2].axvspan(-0.02, v.get("low_slip_max", 0.3) + 0.02, color="0.9", zorder=0)
    ax[2].set_xlabel("slip i")
    ax[2].set_ylabel("DP difference [N], %.0f %% interval" % lvl)
    ax[2].grid(alpha=0.3)
    ax[2].legend(fontsize=8)
    fig.suptitle(v.get("base", ""), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
