#!/usr/bin/env python3
"""FILM's planning decision (FILM_SPEC §2.2-2.6) in NumPy/SciPy/scikit-fmm, timed on the map of
benchmarks/planning/bench_navigator.cpp (240x240, 14 boxes, walls; agent at (6 m, 6 m) facing +x),
next to film's navigator (film_bench_planning) in the same run.

usage: planning_numpy.py [--bench PATH/film_bench_planning] [--repeat 50]
"""
import argparse
import json
import math
import subprocess
import sys
import time

try:
    import numpy as np
    import scipy.ndimage as ndi
    import skfmm
except ImportError as e:
    print(f"skipping: {e}")
    sys.exit(77)


def make_map(n=240):
    obs = np.zeros((n, n), np.float32)
    for k in range(14):
        r, c = 5 + (37 * k + 11) % 200, 5 + (71 * k + 3) % 200
        obs[r:r + 12, c:c + 20] = 1
    obs[0, :] = obs[-1, :] = obs[:, 0] = obs[:, -1] = 1
    return obs


def decision(obs, goal, found, start, theta, visited, collision, step=5, stop_cells=11.000000000000002):
    n = obs.shape[0]
    # §2.2 traversible map
    grid = np.rint(obs)
    dil = ndi.binary_dilation(grid, structure=np.ones((4, 4), bool))
    trav = ~dil
    trav[collision == 1] = 0
    trav[visited == 1] = 1
    r, c = start
    trav[max(0, r - 1):r + 2, max(0, c - 1):c + 2] = 1
    trav = np.pad(trav, 1, constant_values=1)
    cross = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool)
    trav = ~ndi.binary_dilation(~trav, structure=cross)
    # §2.4 goal: component centres (+ region when found)
    g = np.pad(goal, 1)
    if g.sum() > 1:
        lab, k = ndi.label(g, structure=np.ones((3, 3)))
        cen = ndi.center_of_mass(g, lab, range(1, k + 1))
        tgt = np.zeros_like(g)
        for cr, cc in cen:
            tgt[int(round(cr)), int(round(cc))] = 1
        if found:
            tgt[g == 1] = 1
    else:
        tgt = g
    # §2.5 distance field as FILM calls scikit-fmm
    phi = np.ma.masked_values(trav * 1.0, 0)
    phi[tgt == 1] = 0
    dd = skfmm.distance(phi, dx=1)
    dist = np.ma.filled(dd, np.max(dd) + 1)
    # short-term goal over the 11x11 window, 9 candidates
    pad = np.pad(dist, step, constant_values=242 ** 2)
    sr, sc = r + 1 + step, c + 1 + step
    win = pad[sr - step:sr + step + 1, sc - step:sc + step + 1].copy()
    mask = np.full_like(win, 242.0 ** 2)
    ii, jj = np.meshgrid(np.arange(2 * step + 1), np.arange(2 * step + 1), indexing="ij")
    dmask = np.maximum(step, np.sqrt((ii + 0.5 - step) ** 2 + (jj + 0.5 - step) ** 2))
    for i in (0, step, 2 * step):
        for j in (0, step, 2 * step):
            mask[i, j] = 0
    win = win + mask
    stop = win[step, step] < stop_cells
    win = win - win[step, step]
    ratio = win / dmask
    win[ratio < -1.5] = 1
    si, sj = np.unravel_index(np.argmin(win), win.shape)
    stg = (si + r - step, sj + c - step)
    # §2.6 action
    if stop:
        return 0
    ang_g = math.degrees(math.atan2(stg[0] - r, stg[1] - c))
    rel = (theta - ang_g) % 360
    if rel > 180:
        rel -= 360
    return 3 if rel > 45 else (2 if rel < -45 else 1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", default="")
    ap.add_argument("--repeat", type=int, default=50)
    a = ap.parse_args()
    obs = make_map()
    n = obs.shape[0]
    visited = np.zeros((n, n), np.uint8)
    collision = np.zeros((n, n), np.uint8)
    rows = []
    for found in (0, 1):
        goal = np.zeros((n, n), np.uint8)
        if found:
            goal[50:70, 50:66] = 1
        else:
            goal[60, 60] = 1
        ts = []
        for _ in range(a.repeat):
            t = time.perf_counter()
            decision(obs, goal, found, (120, 120), 0.0, visited, collision)
            ts.append(time.perf_counter() - t)
        rows.append([("search goal" if not found else "object region"), float(np.median(ts)) * 1e3])
    # film_bench_planning: bm_decision/<goal>/<reuse>; reuse 0 = a fresh FMM solve per decision (what
    # this script does), 1 = the navigator's distance-field reuse on an unchanged map and pose.
    film_ms = {}
    if a.bench:
        r = subprocess.run([a.bench, "--benchmark_format=json", "--benchmark_repetitions=5",
                            "--benchmark_report_aggregates_only=true"], capture_output=True, text=True)
        for b in json.loads(r.stdout)["benchmarks"]:
            if b["name"].endswith("_median"):
                parts = b["name"][:-len("_median")].split("/")
                scale = 1e3 if b["time_unit"] == "us" else 1e6 if b["time_unit"] == "ns" else 1
                film_ms[(int(parts[1]), int(parts[2]) if len(parts) > 2 else 0)] = b["real_time"] / scale
    print("| decision (240², FILM_SPEC §2.2-2.6) | NumPy/SciPy/skfmm ms | film ms (fresh solve) | ratio "
          "| film ms (field reused) |")
    print("|---|---|---|---|---|")
    for k, (name, t) in enumerate(rows):
        f, g = film_ms.get((k, 0)), film_ms.get((k, 1))
        fs = f"{f:.3f} | {t / f:.1f}" if f else "- | -"
        gs = f"{g:.3f}" if g else "-"
        print(f"| {name} | {t:.2f} | {fs} | {gs} |")

if __name__ == "__main__":
    sys.exit(main())
