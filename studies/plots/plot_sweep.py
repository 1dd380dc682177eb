#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""One plot per sweep: drawbar pull and sinkage versus slip from any number of wheel tables
(`interlock table` JSON: classical model or DEM) and, optionally, measured data.

usage: plot_sweep.py OUT.png TABLE.json [TABLE.json ...] [--measured FILE.csv] [--load N]

Measured CSV: studies/io/measured.hpp's format ('#' lines, then slip and any of dp_N|dp_kN,
sinkage_m|sinkage_mm with their _sd_ spreads). Uses Debian's python3-matplotlib (installed by
setup.sh). Beside OUT.png it writes OUT.png.json: every labelled series as drawn (read back from
the plot's own lines, in the axes' units: N and mm), so a test can check the plotted numbers.
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fail(msg):
    sys.stderr.write("plot_sweep: error: " + msg + "\n")
    sys.exit(2)


# Measured columns as studies/io/measured.hpp names them, with their factor to SI.
UNITS = {"dp_N": ("dp_N", 1.0), "dp_kN": ("dp_N", 1e3), "dp_sd_N": ("dp_sd_N", 1.0), "dp_sd_kN": ("dp_sd_N", 1e3),
         "sinkage_m": ("sinkage_m", 1.0), "sinkage_mm": ("sinkage_m", 1e-3), "sinkage_sd_m": ("sinkage_sd_m", 1.0),
         "sinkage_sd_mm": ("sinkage_sd_m", 1e-3), "torque_Nm": ("torque_Nm", 1.0), "torque_sd_Nm": ("torque_sd_Nm", 1.0),
         "slip": ("slip", 1.0)}


def read_measured(path):
    """Rows in SI (any subset of DP and sinkage, in any of the units measured.hpp accepts)."""
    try:
        with open(path) as f:
            rows = [r for r in f if not r.startswith("#") and r.strip()]
    except OSError as e:
        fail(f"{path}: cannot read measured data ({e.strerror})")
    rd = csv.DictReader(rows)
    names = set(rd.fieldnames or [])
    si = {UNITS[n][0] for n in names if n in UNITS}
    if "slip" not in si or not ({"dp_N", "sinkage_m"} & si):
        fail(f"{path}: header must contain slip and dp_N (or dp_kN) and/or sinkage_m (or sinkage_mm); got {rd.fieldnames}")
    out = []
    for k, r in enumerate(rd, start=2):
        try:
            out.append({UNITS[key][0]: float(v) * UNITS[key][1] for key, v in r.items() if key in UNITS and v not in (None, "")})
        except ValueError:
            fail(f"{path}: data row {k}: every field must be a number")
    return out


def main(argv):
    if len(argv) < 3:
        fail(__doc__)
    out, args = argv[1], argv[2:]
    measured, load, tables = None, None, []
    i = 0
    while i < len(args):
        if args[i] == "--measured":
            measured = read_measured(args[i + 1])
            i += 2
        elif args[i] == "--load":
            load = float(args[i + 1])
            i += 2
        else:
            tables.append(args[i])
            i += 1
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for t in tables:
        try:
            with open(t) as f:
                j = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            fail(f"{t}: cannot read the table ({e})")
        rows = [r for r in j["rows"] if load is None or abs(r["load_N"] - load) < 1e-9]
        rows.sort(key=lambda r: r["slip"])
        label = j["source"] + (f" ({j['soil']['name']})" if "soil" in j else "")
        s = [r["slip"] for r in rows]
        line = ax1.errorbar(s, [r["dp_N"] for r in rows], yerr=[r["dp_se_N"] for r in rows], marker="o", label=label)
        colour = line[0].get_color()
        ax2.errorbar(s, [1e3 * r["sinkage_m"] for r in rows], yerr=[1e3 * r["sinkage_se_m"] for r in rows],
                     marker="o", color=colour, label=label)
        # Points that are not steady (DEM: trend, Fz off the load, too few independent samples;
        # classical: outside the model's validity) are drawn hollow over the filled marker.
        bad = [r for r in rows if not r.get("valid", True)]
        if bad:
            for ax, key, k in ((ax1, "dp_N", 1.0), (ax2, "sinkage_m", 1e3)):
                ax.plot([r["slip"] for r in bad], [k * r[key] for r in bad], "o", mfc="white", mec=colour, ms=8, zorder=5,
                        label=label + ": not steady" if ax is ax1 else None)
    if measured:
        for ax, key, sd, k in ((ax1, "dp_N", "dp_sd_N", 1.0), (ax2, "sinkage_m", "sinkage_sd_m", 1e3)):
            pts = [r for r in measured if key in r]
            if pts:
                ax.errorbar([r["slip"] for r in pts], [k * r[key] for r in pts], yerr=[k * r.get(sd, 0) for r in pts],
                            fmt="ks", label="measured")
    ax1.set_xlabel("slip i")
    ax1.set_ylabel("drawbar pull (N), > 0 pulls forward")
    ax2.set_xlabel("slip i")
    ax2.set_ylabel("sinkage (mm)")
    for a in (ax1, ax2):
        a.grid(alpha=0.3)
        a.axhline(0, color="0.5", lw=0.5)
    ax1.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    drawn = []
    def series(label, ln):
        return {"label": label, "x": [float(v) for v in ln.get_xdata()], "y": [float(v) for v in ln.get_ydata()]}
    for ax in (ax1, ax2):
        # errorbar() labels its container, not its data line; plot() labels the line itself.
        lines = [series(c.get_label(), c.lines[0]) for c in ax.containers
                 if hasattr(c, "lines") and c.lines[0] is not None and not c.get_label().startswith("_")]
        lines += [series(ln.get_label(), ln) for ln in ax.get_lines() if not ln.get_label().startswith("_")]
        drawn.append({"ylabel": ax.get_ylabel(), "lines": lines})
    with open(out + ".json", "w") as f:
        json.dump({"axes": drawn}, f, indent=1)


if __name__ == "__main__":
    main(sys.argv)
