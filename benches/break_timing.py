#!/usr/bin/env python3
"""When and where a cut's bonds broke, against the cutter's depth at that moment.

Usage: benches/break_timing.py CUT_DIR [CUT_DIR ...]   (folders written by `rockcut cut`)

For each pass: its peak force and the depth it came at, and the bonds broken while the cutter
was going in (by its depth then) and while it was coming out, split by where they broke: left
of pass 1, under pass 1 (within 6 mm of its axis), between the grooves, under pass 2, right of
pass 2; with how far below the block's top each zone's breaks lay (median, 90th percentile,
deepest). Reads only what `rockcut cut` writes: cut.json, force_pass_1/2.csv and breaks.vtp.
Standard library only.
"""
import bisect
import csv
import json
import re
import statistics
import sys

# Upper edges of the depth bins; the last takes everything deeper.
DEPTH_BINS_MM = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0, float("inf")]
INSIDE_M = 0.006
ZONES = ("left of pass 1", "under pass 1", "between", "under pass 2", "right of pass 2")


def data_array(vtp, name):
    m = re.search(r'Name="%s"[^>]*>(.*?)</DataArray>' % name, vtp, re.S)
    return m.group(1).split()


def breaks(cut_dir):
    vtp = open(f"{cut_dir}/breaks.vtp").read()
    times = [float(v) for v in data_array(vtp, "time_s")]
    pts = re.search(r"<Points>.*?<DataArray[^>]*>(.*?)</DataArray>", vtp, re.S).group(1).split()
    return [(t, float(pts[3 * i]), float(pts[3 * i + 1])) for i, t in enumerate(times)]


def curve(cut_dir, k):
    rows = list(csv.DictReader(open(f"{cut_dir}/force_pass_{k}.csv")))
    return [(float(r["time_s"]), float(r["penetration_m"]), float(r["normal_force_n_per_m"]))
            for r in rows]


def percentile(values, q):
    ordered = sorted(values)
    return ordered[min(int(q * len(ordered)), len(ordered) - 1)]


def zone(x, x1, x2):
    if x < x1 - INSIDE_M:
        return ZONES[0]
    if x <= x1 + INSIDE_M:
        return ZONES[1]
    if x < x2 - INSIDE_M:
        return ZONES[2]
    if x <= x2 + INSIDE_M:
        return ZONES[3]
    return ZONES[4]


def report(cut_dir):
    cut = json.load(open(f"{cut_dir}/cut.json"))
    x1, x2 = (p["x_m"] for p in cut["passes"])
    print(f"{cut_dir}: p {1e3 * cut['penetration_m']:.1f} mm, s {1e3 * cut['spacing_m']:.1f} mm")
    all_breaks = breaks(cut_dir)
    curves = [curve(cut_dir, k) for k in (1, 2)]
    for k, c in enumerate(curves, start=1):
        times = [q[0] for q in c]
        deepest = max(range(len(c)), key=lambda i: c[i][1])
        peak = max(c, key=lambda q: q[2])
        print(f"  pass {k}: peak force {peak[2] / 1e3:.0f} kN/m at a depth of "
              f"{1e3 * peak[1]:.2f} mm")
        going_in = {z: [0] * len(DEPTH_BINS_MM) for z in ZONES}
        coming_out = {z: 0 for z in ZONES}
        below_top_mm = {z: [] for z in ZONES}
        for t, x, y in all_breaks:
            if not times[0] <= t <= times[-1]:
                continue
            z = zone(x, x1, x2)
            below_top_mm[z].append(-1e3 * y)  # the block's top is y = 0
            i = min(bisect.bisect_left(times, t), len(c) - 1)
            if i <= deepest:
                depth_mm = 1e3 * c[i][1]
                b = next(j for j, d in enumerate(DEPTH_BINS_MM) if depth_mm <= d)
                going_in[z][b] += 1
            else:
                coming_out[z] += 1
        for z in ZONES:
            n = going_in[z]
            if sum(n) + coming_out[z] == 0:
                continue
            bins = ", ".join(f"≤{d} mm: {v}" if d != float("inf") else f"deeper: {v}"
                             for d, v in zip(DEPTH_BINS_MM, n))
            below = below_top_mm[z]
            print(f"    {z:15}: going in {sum(n)} ({bins}); coming out {coming_out[z]}; "
                  f"below the top: median {statistics.median(below):.1f} mm, "
                  f"90 % within {percentile(below, 0.9):.1f} mm, deepest {max(below):.1f} mm")
    outside = [t for t, _, _ in all_breaks if not any(c[0][0] <= t <= c[-1][0] for c in curves)]
    print(f"  outside both passes: {len(outside)}")


for d in sys.argv[1:]:
    report(d.rstrip("/"))
