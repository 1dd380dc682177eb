#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The plot of `interlock diagnose`: drawbar pull and sinkage against slip (measured with its
spread, the baseline with its realisation noise, every candidate's chosen level, the named cause
drawn bold), and the normalised misfit chi2/n per mobility regime, baseline against the cause (or
the best candidate).

usage: plot_diagnosis.py DIAGNOSIS.json OUT.png
Uses Debian's python3-matplotlib (installed by setup.sh).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REGIMES = ["low", "intermediate", "high"]


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        sys.exit(2)
    with open(sys.argv[1]) as f:
        d = json.load(f)
    pts = d["baseline"]["points"]
    if not pts:
        sys.stderr.write("plot_diagnosis: error: %s has no baseline points\n" % sys.argv[1])
        sys.exit(2)
    s = [p["slip"] for p in pts]
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for k, (key, sd, scale, label) in enumerate(
        [("dp", "dp_sd_N", 1.0, "drawbar pull [N]"), ("sinkage", "sinkage_sd_m", 1e3, "sinkage [mm]")]
    ):
        meas = [p[key + ("_meas_N" if key == "dp" else "_meas_m")] * scale for p in pts]
        err = [p[sd] * scale for p in pts]
        ax[k].errorbar(s, meas, yerr=err, fmt="ko", capsize=3, label="measured ± sd", zorder=5)
        sim = [p[key + ("_sim_N" if key == "dp" else "_sim_m")] * scale for p in pts]
        simsd = [p[key + ("_sim_sd_N" if key == "dp" else "_sim_sd_m")] * scale for p in pts]
        ax[k].errorbar(s, sim, yerr=simsd, fmt="s-", color="tab:gray", lw=2, capsize=2, label="baseline")
        for c in d["candidates"]:
            if not c.get("complete"):
                continue
            cs = [q["slip"] for q in c["points"]]
            cv = [q["dp_sim_N" if key == "dp" else "sinkage_sim_m"] * scale for q in c["points"]]
            bold = c["name"] == d["cause"]
            ax[k].plot(cs, cv, "o-" if bold else ".--", lw=2.5 if bold else 1, alpha=1 if bold else 0.7,
                       label=c["name"] + (" (cause)" if bold else ""))
        for x in d["held_back_slips"]:
            ax[k].axvline(x, color="0.85", lw=6, zorder=0)
        ax[k].set_xlabel("slip")
        ax[k].set_ylabel(label)
        ax[k].grid(alpha=0.3)
    ax[0].legend(fontsize=7, loc="best")
    ax[0].set_title("grey bands: held-back slips", fontsize=9)
    # chi2/n per regime: baseline and the cause (else the candidate with the largest AIC gain).
    done = [c for c in d["candidates"] if c.get("complete")]
    named = [c for c in done if c["name"] == d["cause"]]
    best = named[0] if named else (max(done, key=lambda c: c["aic_gain"]) if done else None)
    regs = [r for r in REGIMES if r in d["baseline"]["by_regime"]]
    n = {r: 2 * len(d["baseline"]["by_regime"][r]["slips"]) for r in regs}
    x = range(len(regs))
    ax[2].bar([i - 0.2 for i in x], [max(1e-3, d["baseline"]["by_regime"][r]["chi2"] / n[r]) for r in regs], 0.4,
              color="tab:gray", label="baseline")
    if best is not None:
        ax[2].bar([i + 0.2 for i in x], [max(1e-3, best["by_regime"][r]["chi2"] / n[r]) for r in regs], 0.4,
                  color="tab:red" if best["name"] == d["cause"] else "tab:blue",
                  label=best["name"] + (" (cause)" if best["name"] == d["cause"] else " (best, not warranted)"))
    ax[2].axhline(1, color="k", lw=0.8, ls=":")
    ax[2].set_xticks(list(x))
    ax[2].set_xticklabels(regs)
    ax[2].set_yscale("log")
    ax[2].set_ylabel("chi2 / n (1 = within noise)")
    ax[2].legend(fontsize=8)
    ax[2].set_title(d["verdict"], fontsize=9)
    fig.suptitle("interlock diagnose: " + d["measured"], fontsize=10)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
