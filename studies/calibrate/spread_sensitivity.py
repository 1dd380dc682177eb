#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""How a calibration's conclusions move with the measured data's assumed spread.

Lab data without a stated spread (studies/data/ding2011_*.csv) needs one assumed. This rescores
finished `interlock calibrate` runs (their cases' summary.json, nothing rerun) with the data's
spread multiplied by each factor: per calibration the best grid point, its fit chi2, and the
held-out prediction's chi2 with its p-value (chi2 with n degrees of freedom: the prediction is
not fitted), so that "the prediction agrees with the lab" can be read against the spread it
needs. With several calibrations (one per shape or wheel), which one predicts best at each
spread.

usage: spread_sensitivity.py [--scales 0.5,1,2,4] [--out FILE.md] LABEL=CALIB_DIR [...]
Each CALIB_DIR is an `interlock calibrate` output folder; its calibration.json names the
measured data. Residuals: DP and sinkage, each over sqrt(spread^2 + simulation SE^2), as
`interlock calibrate` scores them.
"""
import csv
import glob
import json
import math
import os
import sys


def fail(msg):
    sys.stderr.write("spread_sensitivity: error: " + msg + "\n")
    sys.exit(2)


def chi2_sf(x, k):
    """P(chi2_k > x): the regularized upper incomplete gamma Q(k/2, x/2)."""
    if x <= 0:
        return 1.0
    a, z = 0.5 * k, 0.5 * x
    if z < a + 1:  # series for P, then Q = 1 - P
        term = s = 1.0 / a
        n = a
        while abs(term) > 1e-15 * abs(s):
            n += 1
            term *= z / n
            s += term
        return max(0.0, 1 - s * math.exp(-z + a * math.log(z) - math.lgamma(a)))
    # Lentz's continued fraction for Q
    b, c, d = z + 1 - a, 1e300, 1 / (z + 1 - a)
    h = d
    for i in range(1, 500):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1 / d
        h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return h * math.exp(-z + a * math.log(z) - math.lgamma(a))


def read_measured(path):
    try:
        with open(path) as f:
            rows = [r for r in f if not r.startswith("#") and r.strip()]
    except OSError as e:
        fail("cannot read the measured data %s: %s" % (path, e))
    out = {}
    for r in csv.DictReader(rows):
        p = {"slip": float(r["slip"])}
        for q, unit in (("dp", "N"), ("sinkage", "m"), ("sinkage", "mm")):
            if q + "_" + unit in r and r[q + "_" + unit] != "":
                f = 1e-3 if unit == "mm" else 1.0
                p[q] = float(r[q + "_" + unit]) * f
                p[q + "_sd"] = float(r[q + "_sd_" + unit]) * f
        out[round(p["slip"], 9)] = p
    return out


def read_calibration(label, d):
    try:
        with open(os.path.join(d, "calibration.json")) as f:
            cal = json.load(f)
    except (OSError, ValueError) as e:
        fail("%s: no readable calibration.json in %s (%s): run interlock calibrate first" % (label, d, e))
    meas_path = cal["measured"]
    if not os.path.isabs(meas_path) and not os.path.exists(meas_path):
        fail("%s: the measured data %s named in calibration.json is not found from here" % (label, meas_path))
    grid = []
    for g in cal["grid"]:
        name = "p%.3f_mu%.2f" % (g["packing"], g["friction"])
        cases = {}
        for s in glob.glob(os.path.join(d, name, "slip_*", "summary.json")):
            with open(s) as f:
                j = json.load(f)
            cases[round(j["slip"], 9)] = j
        grid.append({"name": name, "packing": g["packing"], "friction": g["friction"], "cases": cases})
    fit = [round(s, 9) for s in cal.get("scored_fit_slips", cal["fit_slips"])]
    held = [round(s, 9) for s in cal.get("held_out_slips", [])]
    return {"label": label, "dir": d, "measured": read_measured(meas_path), "grid": grid, "fit": fit, "held": held}


def chi2(point, meas, slips, scale):
    c, n = 0.0, 0
    for s in slips:
        if s not in point["cases"] or s not in meas:
            continue
        k, m = point["cases"][s], meas[s]
        for q, se in (("dp", "dp_se_N"), ("sinkage", "sinkage_se_m")):
            if q not in m:
                continue
            sim = k["dp_N"] if q == "dp" else k["sinkage_m"]
            var = (scale * m[q + "_sd"]) ** 2 + k[se] ** 2
            c += (sim - m[q]) ** 2 / var
            n += 1
    return c, n


def main():
    args = sys.argv[1:]
    scales, out = [0.5, 1, 2, 4], None
    cals = []
    i = 0
    while i < len(args):
        if args[i] == "--scales":
            scales = [float(x) for x in args[i + 1].split(",")]
            i += 2
        elif args[i] == "--out":
            out = args[i + 1]
            i += 2
        elif "=" in args[i]:
            label, d = args[i].split("=", 1)
            cals.append(read_calibration(label, d))
            i += 1
        else:
            fail("unexpected argument '%s' (give LABEL=CALIB_DIR)" % args[i])
    if not cals:
        fail(__doc__)
    lines = ["| calibration | spread x | DP / sinkage spread | best friction | fit chi2 / n | prediction chi2 / n | "
             "prediction p |", "|---|---|---|---|---|---|---|"]
    best_at = {}
    for C in cals:
        m0 = next(iter(C["measured"].values()))
        for sc in scales:
            scored = [(chi2(g, C["measured"], C["fit"], sc), g) for g in C["grid"] if g["cases"]]
            if not scored:
                fail("%s: no finished grid point in %s" % (C["label"], C["dir"]))
            (cf, nf), g = min(scored, key=lambda t: t[0][0])
            cp, np_ = chi2(g, C["measured"], C["held"], sc)
            p = chi2_sf(cp, np_) if np_ else float("nan")
            lines.append("| %s | %g | %.1f N / %.1f mm | %.2f | %.1f / %d | %s | %s |" % (
                C["label"], sc, sc * m0.get("dp_sd", 0), 1e3 * sc * m0.get("sinkage_sd", 0), g["friction"], cf, nf,
                ("%.1f / %d" % (cp, np_)) if np_ else "–", ("%.3g" % p) if np_ else "–"))
            best_at.setdefault(sc, []).append((p if np_ else -1, C["label"]))
    if len(cals) > 1:
        lines.append("")
        for sc in scales:
            p, lab = max(best_at[sc])
            lines.append("- spread x %g: the closest prediction is %s (p = %.3g)" % (sc, lab, p))
    text = "\n".join(lines) + "\n"
    if out:
        with open(out, "w") as f:
            f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
