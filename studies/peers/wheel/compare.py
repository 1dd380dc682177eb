#!/usr/bin/env python3
"""Side-by-side table of the interlock and LIGGGHTS single-wheel runs (issue #5 cross-check).

usage: compare.py --interlock DIR --liggghts DIR [DIR ...] [--out DIR] [--label TEXT]

--interlock DIR: an `interlock wheel` case folder (series.csv, summary.json).
--liggghts DIR:  the folder interlock-peer-export wrote and LIGGGHTS ran in (params.json,
                 surface.csv, wheel_mesh.stl, liggghts_series.txt, log.liggghts, wall_s.txt).
Both series are averaged over the same steady window, interlock's own (summary.json window_s:
the last steady_fraction of the samples at full speed), with the rig's autocorrelation-aware standard
errors (integrated autocorrelation time, wheel/series_stats.hpp). Sinkage is computed for both codes by one formula: the undisturbed
surface at the wheel's x (the rig's height map, surface.csv) minus the wheel's lowest point
(centre z + the lowest mesh vertex at the wheel's rotation angle); for interlock it is also
read from its own column as a check of the formula.
More than one LIGGGHTS folder: further realisations of the same case (another MPI decomposition
or neighbour skin changes the summation order, and the run diverges chaotically); the table then
adds the mean over the realisations with the between-run standard deviation, which (unlike the
SE of one run) measures run-to-run scatter of the transient.
Writes OUT/crosscheck.csv, OUT/crosscheck.md (and OUT/crosscheck.png when matplotlib is there).
"""
import argparse
import bisect
import csv
import json
import math
import os
import re


def series_mean_se(y):
    """Mean and standard error of a correlated series, as the rig computes them
    (wheel/series_stats.cpp): SE = sd * sqrt(tau / n), tau from Geyer's initial monotone
    sequence of the biased autocovariances up to lag n/2, floored at 1. The rig no longer uses
    batches of a fixed count: they were shorter than the bounce)."""
    n = len(y)
    if n == 0:
        return float("nan"), float("nan")
    m = sum(y) / n
    if n < 2:
        return m, 0.0
    d = [v - m for v in y]
    sd = math.sqrt(sum(x * x for x in d) / (n - 1))
    tau = 1.0
    if n >= 4:
        g = [sum(d[i] * d[i + k] for i in range(n - k)) / n for k in range(n // 2 + 1)]
        if g[0] > 0:
            total, prev, k = 0.0, float("inf"), 0
            while 2 * k + 1 < len(g):
                G = g[2 * k] + g[2 * k + 1]
                if not G > 0:
                    break
                G = min(G, prev)
                total, prev, k = total + G, G, k + 1
            tau = max(1.0, (-g[0] + 2 * total) / g[0])
    return m, sd * math.sqrt(tau / n)


def read_stl_vertices(path):
    vs = []
    with open(path) as f:
        for line in f:
            t = line.split()
            if t and t[0] == "vertex":
                vs.append((float(t[1]), float(t[2]), float(t[3])))
    return vs


class Surface:
    def __init__(self, path):
        self.x, self.z = [], []
        with open(path) as f:
            for row in csv.reader(l for l in f if not l.startswith("#")):
                if row[0] == "x_m":
                    continue
                self.x.append(float(row[0]))
                self.z.append(float(row[1]))

    def __call__(self, x):
        k = bisect.bisect_left(self.x, x)
        if k <= 0:
            return self.z[0]
        if k >= len(self.x):
            return self.z[-1]
        a = (x - self.x[k - 1]) / (self.x[k] - self.x[k - 1])
        return self.z[k - 1] + a * (self.z[k] - self.z[k - 1])


def lowest(verts, theta):
    """Lowest z of the mesh (own frame) turned by theta about +y (+x goes towards -z)."""
    s, c = math.sin(theta), math.cos(theta)
    return min(-x * s + z * c for x, _, z in verts)


def angle_at(t, P):
    """Rotation angle of the rig's schedule: omega ramps linearly over the spin-up."""
    r = P["rig"]
    w, ta, ts = P["omega_rad_s"], r["ramp_time_s"], r["spinup_time_s"]
    if t <= ta:
        return 0.0
    if ts > 0 and t < ta + ts:
        return w * (t - ta) ** 2 / (2 * ts)
    return w * (0.5 * ts + (t - ta - ts))


def read_interlock(d):
    rows = []
    with open(os.path.join(d, "series.csv")) as f:
        for row in csv.DictReader(l for l in f if not l.startswith("#")):
            rows.append({k: float(v) for k, v in row.items()})
    with open(os.path.join(d, "summary.json")) as f:
        S = json.load(f)
    return rows, S


def read_liggghts(d):
    rows = []
    cols = None
    with open(os.path.join(d, "liggghts_series.txt")) as f:
        for line in f:
            if line.startswith("# TimeStep"):
                cols = line[2:].split()
                continue
            if line.startswith("#") or not line.strip():
                continue
            vals = [float(x) for x in line.split()]
            rows.append(dict(zip(cols, vals)))
    loop = None
    logp = os.path.join(d, "log.liggghts")
    if os.path.exists(logp):
        for line in open(logp):
            m = re.match(r"Loop time of ([0-9.eE+-]+) on (\d+) procs", line)
            if m:
                loop = (float(m.group(1)), int(m.group(2)))
    wall = None
    wp = os.path.join(d, "wall_s.txt")
    if os.path.exists(wp):
        wall = float(open(wp).read().split()[0])
    return rows, loop, wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--interlock", required=True)
    ap.add_argument("--liggghts", required=True, nargs="+")
    ap.add_argument("--out", default=None)
    ap.add_argument("--label", default="")
    a = ap.parse_args()
    extra = a.liggghts[1:]
    a.liggghts = a.liggghts[0]
    out = a.out or a.liggghts
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(a.liggghts, "params.json")) as f:
        P = json.load(f)
    surf = Surface(os.path.join(a.liggghts, "surface.csv"))
    verts = read_stl_vertices(os.path.join(a.liggghts, "wheel_mesh.stl"))
    h = P["output_interval_s"]

    I, S = read_interlock(a.interlock)
    t0, t1 = S["window_s"]
    eps = 1e-3 * h
    Iw = [r for r in I if r["driving"] > 0.5 and t0 - eps <= r["t_s"] <= t1 + eps]
    # Sinkage by the shared formula (interlock: at the sample instant, its actual angle).
    for r in Iw:
        r["sink2"] = surf(r["x_m"]) - (r["z_m"] + lowest(verts, r["angle_rad"]))

    dt = P["dt_s"]

    def liggghts_window(d):
        Lr, loop, lwall = read_liggghts(d)
        for r in Lr:
            r["t_s"] = r["TimeStep"] * dt
            tm = r["t_s"] - 0.5 * h  # x, z are interval means: take the angle at mid-interval
            r["sink"] = surf(r["v_xw"]) - (r["v_zw"] + lowest(verts, angle_at(tm, P)))
        return Lr, [r for r in Lr if t0 - eps <= r["t_s"] <= t1 + eps], loop, lwall

    Lr, Lw, loop, lwall = liggghts_window(a.liggghts)
    if not Lw:
        raise SystemExit("compare.py: no LIGGGHTS samples in interlock's window %.3f-%.3f s (did it run to the end?)"
                         % (t0, t1))

    qty = [  # name, unit, scale, interlock key, liggghts key
        ("DP", "N", 1.0, "dp_N", "v_dp"),
        ("sinkage", "mm", 1e3, "sinkage_m", "sink"),
        ("torque", "N m", 1.0, "torque_Nm", "v_tq"),
        ("Fz", "N", 1.0, "fz_N", "v_fzw"),
    ]
    table = []
    for name, unit, sc, ik, lk in qty:
        mi, si = series_mean_se([r[ik] * sc for r in Iw])
        ml, sl = series_mean_se([r[lk] * sc for r in Lw])
        diff = ml - mi
        sed = math.hypot(si, sl)
        rel = diff / abs(mi) if mi != 0 else float("nan")
        table.append(dict(quantity=name, unit=unit, interlock=mi, interlock_se=si, liggghts=ml, liggghts_se=sl,
                          diff=diff, diff_se=sed, rel_diff=rel, z=diff / sed if sed > 0 else float("nan")))
    # Further LIGGGHTS realisations: mean and between-run SD over all of them (the first included).
    reals = [Lw]
    for d in extra:
        reals.append(liggghts_window(d)[1])
    multi = []
    if extra:
        for (name, unit, sc, ik, lk), r in zip(qty, table):
            ms = [series_mean_se([x[lk] * sc for x in W])[0] for W in reals]
            n = len(ms)
            mean = sum(ms) / n
            sd = math.sqrt(sum((x - mean) ** 2 for x in ms) / (n - 1))
            multi.append(dict(quantity=name, unit=unit, runs=ms, mean=mean, sd=sd, interlock=r["interlock"],
                              rel=(mean - r["interlock"]) / abs(r["interlock"]) if r["interlock"] else float("nan"),
                              z=(r["interlock"] - mean) / (sd * math.sqrt(1 + 1.0 / n)) if sd > 0 else float("nan")))
    # Checks and context.
    mi2, _ = series_mean_se([r["sink2"] * 1e3 for r in Iw])
    vI = (Iw[-1]["x_m"] - Iw[0]["x_m"]) / (Iw[-1]["t_s"] - Iw[0]["t_s"])
    vL = (Lw[-1]["v_xw"] - Lw[0]["v_xw"]) / (Lw[-1]["t_s"] - Lw[0]["t_s"])
    zI = (Iw[-1]["z_m"] - Iw[0]["z_m"]) / (Iw[-1]["t_s"] - Iw[0]["t_s"])
    zL = (Lw[-1]["v_zw"] - Lw[0]["v_zw"]) / (Lw[-1]["t_s"] - Lw[0]["t_s"])

    with open(os.path.join(out, "crosscheck.csv"), "w", newline="") as f:
        w = csv.writer(f)
        if multi:
            w.writerow(["# LIGGGHTS realisations:"] + [a.liggghts] + extra)
        w.writerow(["quantity", "unit", "interlock", "interlock_se", "liggghts", "liggghts_se", "diff", "diff_se",
                    "rel_diff", "z"])
        for r in table:
            w.writerow([r["quantity"], r["unit"]] + ["%.6g" % r[k] for k in
                       ("interlock", "interlock_se", "liggghts", "liggghts_se", "diff", "diff_se", "rel_diff", "z")])
        for m in multi:
            w.writerow([m["quantity"] + " (realisations)", m["unit"], "%.6g" % m["interlock"], "", "%.6g" % m["mean"],
                        "%.6g" % m["sd"], "%.6g" % (m["mean"] - m["interlock"]), "", "%.6g" % m["rel"], "%.6g" % m["z"]])
    lines = []
    lines.append("# Single-wheel cross-check: interlock vs LIGGGHTS-PUBLIC 3.8.0%s\n" % (" — " + a.label if a.label else ""))
    lines.append("Slip %.2f, omega %.2f rad/s, load %.0f N, %d spheres of %.0f mm, dt %.3g s; window %.3f–%.3f s "
                 "(interlock %d samples, LIGGGHTS %d), SE from the integrated autocorrelation time.\n"
                 % (P["slip"], P["omega_rad_s"], P["rig"]["load_N"], P["grains"], 1e3 * P["grain_diameter_m"], dt,
                    t0, t1, len(Iw), len(Lw)))
    lines.append("| quantity | interlock | LIGGGHTS | LIGGGHTS − interlock | relative | diff / SE |")
    lines.append("|---|---|---|---|---|---|")
    for r in table:
        lines.append("| %s [%s] | %.3f ± %.3f | %.3f ± %.3f | %+.3f ± %.3f | %+.1f %% | %+.1f |"
                     % (r["quantity"], r["unit"], r["interlock"], r["interlock_se"], r["liggghts"], r["liggghts_se"],
                        r["diff"], r["diff_se"], 100 * r["rel_diff"], r["z"]))
    lines.append("")
    if multi:
        lines.append("LIGGGHTS realisations (%s): each run's window mean, their mean and between-run SD; z = "
                     "(interlock - mean) / (SD sqrt(1 + 1/n)), interlock taken as one more draw of the same scatter."
                     % ", ".join([os.path.basename(os.path.normpath(a.liggghts))] +
                                 [os.path.basename(os.path.normpath(d)) for d in extra]))
        lines.append("")
        lines.append("| quantity | interlock | LIGGGHTS runs | LIGGGHTS mean ± SD | mean vs interlock | z |")
        lines.append("|---|---|---|---|---|---|")
        for m in multi:
            lines.append("| %s [%s] | %.3f | %s | %.3f ± %.3f | %+.1f %% | %+.1f |"
                         % (m["quantity"], m["unit"], m["interlock"], ", ".join("%.2f" % x for x in m["runs"]),
                            m["mean"], m["sd"], 100 * m["rel"], m["z"]))
        lines.append("")
    lines.append("Checks: interlock sinkage from its own column %.3f mm, by the shared formula %.3f mm; "
                 "carriage speed in the window interlock %.4f m/s, LIGGGHTS %.4f m/s (set %.4f); "
                 "mean vertical speed interlock %+.2f mm/s, LIGGGHTS %+.2f mm/s."
                 % (table[1]["interlock"], mi2, vI, vL, P["rig"]["v_m_s"], 1e3 * zI, 1e3 * zL))
    iw = S.get("wall_s")
    lines.append("Wall time: interlock %s (%d steps), LIGGGHTS %s%s."
                 % ("%.1f s" % iw if iw is not None else "?", S.get("steps", 0),
                    "%.1f s process" % lwall if lwall is not None else "?",
                    " (loop %.1f s on %d MPI ranks)" % loop if loop else ""))
    md = "\n".join(lines) + "\n"
    with open(os.path.join(out, "crosscheck.md"), "w") as f:
        f.write(md)
    print(md)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except Exception:
        return
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    for k, (name, unit, sc, ik, lk) in enumerate(qty):
        ax[k].plot([r["t_s"] for r in I], [r[ik] * sc for r in I], lw=0.8, label="interlock")
        ax[k].plot([r["t_s"] for r in Lr], [r[lk] * sc for r in Lr], lw=0.8, label="LIGGGHTS")
        ax[k].axvspan(t0, t1, color="0.9")
        ax[k].set_ylabel("%s [%s]" % (name, unit))
    ax[0].legend()
    ax[-1].set_xlabel("t [s] (from wheel placement)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crosscheck.png"), dpi=110)


if __name__ == "__main__":
    main()
